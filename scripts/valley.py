"""Snakemake script: the valley verdict of results/phi_rcp.nc -> results/valley.nc."""

import sys

from loosejam.workflow.grid import write_valley

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_valley(snakemake.input[0], snakemake.output[0])  # noqa: F821
