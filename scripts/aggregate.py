"""Snakemake script: combine the packings into results/phi_rcp.nc."""

import sys

from loosejam.workflow import aggregate

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    aggregate(snakemake.params.config, list(snakemake.input), snakemake.output[0])  # noqa: F821
