"""Snakemake script: results/robustness.nc -> figures/robustness.pdf/.png."""

import sys

from loosejam.figures.robustness import make_robustness_figure

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    make_robustness_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
