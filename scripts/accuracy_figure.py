"""Snakemake script: results/accuracy_cost.nc -> figures/accuracy_cost.pdf/.png."""

from loosejam.figures import make_accuracy_figure
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    make_accuracy_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
