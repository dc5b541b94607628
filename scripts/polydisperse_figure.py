"""Snakemake script: results/polydisperse.nc -> figures/polydisperse.pdf/.png."""

from loosejam.figures.polydisperse import make_polydisperse_figure
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    make_polydisperse_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
