"""Snakemake script: the theory of the polydisperse study -> results/polydisperse_theory.nc."""

from loosejam.io import rule_script
from loosejam.workflow.polydisperse import write_polydisperse_theory

with rule_script(snakemake):  # noqa: F821
    write_polydisperse_theory(snakemake.params.config, snakemake.output[0])  # noqa: F821
