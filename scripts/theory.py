"""Snakemake script: solve the theory on the configured grid -> results/theory.nc."""

from loosejam.io import rule_script
from loosejam.workflow.grid import write_theory

with rule_script(snakemake):  # noqa: F821
    write_theory(snakemake.params.config, snakemake.output[0])  # noqa: F821
