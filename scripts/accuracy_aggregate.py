"""Snakemake script: the accuracy runs and their statistics -> results/accuracy_cost.nc."""

from loosejam.io import rule_script
from loosejam.workflow.accuracy import aggregate_accuracy

with rule_script(snakemake):  # noqa: F821
    aggregate_accuracy(snakemake.params.config, list(snakemake.input),  # noqa: F821
                       snakemake.output[0])  # noqa: F821
