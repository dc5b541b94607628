"""Snakemake script: the theory of the polydisperse study -> results/polydisperse_theory.nc."""

import sys

from loosejam.workflow.polydisperse import write_polydisperse_theory

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_polydisperse_theory(snakemake.params.config, snakemake.output[0])  # noqa: F821
