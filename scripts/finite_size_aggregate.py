"""Snakemake script: the finite-size study's packings -> results/finite_size.nc."""

import sys

from loosejam.workflow.finite_size import write_finite_size

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_finite_size(snakemake.params.config, list(snakemake.input),  # noqa: F821
                      snakemake.output[0])  # noqa: F821
