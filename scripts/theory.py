"""Snakemake script: solve the theory on the configured grid -> results/theory.nc."""

import sys

from loosejam.workflow.grid import write_theory

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_theory(snakemake.params.config, snakemake.output[0])  # noqa: F821
