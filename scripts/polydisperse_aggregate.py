"""Snakemake script: the study's packings and theory -> results/polydisperse.nc."""

from loosejam.io import rule_script
from loosejam.workflow.polydisperse import write_polydisperse

with rule_script(snakemake):  # noqa: F821
    write_polydisperse(snakemake.params.config, list(snakemake.input.packings),  # noqa: F821
                       snakemake.input.theory, snakemake.output[0])  # noqa: F821
