"""Snakemake script: the accuracy runs and their statistics -> results/accuracy_cost.nc."""

import sys

from loosejam.workflow.accuracy import aggregate_accuracy

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    aggregate_accuracy(snakemake.params.config, list(snakemake.input),  # noqa: F821
                       snakemake.output[0])  # noqa: F821
