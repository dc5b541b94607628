"""Snakemake script: the study's packings and theory -> results/polydisperse.nc."""

import sys

from loosejam.workflow.polydisperse import write_polydisperse

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_polydisperse(snakemake.params.config, list(snakemake.input.packings),  # noqa: F821
                       snakemake.input.theory, snakemake.output[0])  # noqa: F821
