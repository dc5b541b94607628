"""Snakemake script: results/accuracy_cost.nc -> figures/accuracy_cost.pdf/.png."""

import sys

from loosejam.figures import make_accuracy_figure

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    make_accuracy_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
