"""Snakemake script: Figure 2's p(r) from the packings -> results/pair_correlation.nc."""

from loosejam.io import rule_script
from loosejam.workflow.grid import write_pair_correlation

with rule_script(snakemake):  # noqa: F821
    write_pair_correlation(list(snakemake.input.packings), snakemake.params.panels,  # noqa: F821
                           snakemake.output[0])  # noqa: F821
