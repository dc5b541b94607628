"""Snakemake script: results/finite_size.nc -> figures/finite_size.pdf/.png."""

from loosejam.figures.finite_size import make_finite_size_figure
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    make_finite_size_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
