"""Snakemake script: the valley verdict of results/phi_rcp.nc -> results/valley.nc."""

from loosejam.io import rule_script
from loosejam.workflow.grid import write_valley

with rule_script(snakemake):  # noqa: F821
    write_valley(snakemake.input[0], snakemake.output[0])  # noqa: F821
