"""Snakemake script: results/polydisperse.nc -> figures/polydisperse.pdf/.png."""

import sys

from loosejam.figures.polydisperse import make_polydisperse_figure

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    make_polydisperse_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
