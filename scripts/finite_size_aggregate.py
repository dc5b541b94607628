"""Snakemake script: the finite-size study's packings -> results/finite_size.nc."""

from loosejam.io import rule_script
from loosejam.workflow.finite_size import write_finite_size

with rule_script(snakemake):  # noqa: F821
    write_finite_size(snakemake.params.config, list(snakemake.input),  # noqa: F821
                      snakemake.output[0])  # noqa: F821
