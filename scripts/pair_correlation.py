"""Snakemake script: Figure 2's p(r) from the packings -> results/pair_correlation.nc."""

import sys

from loosejam.workflow.grid import write_pair_correlation

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_pair_correlation(list(snakemake.input.packings), snakemake.params.panels,  # noqa: F821
                           snakemake.output[0])  # noqa: F821
