"""Snakemake script: results/friction.nc -> figures/friction.pdf/.png."""

from loosejam.figures.friction import make_friction_figure
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    make_friction_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
