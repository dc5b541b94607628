"""Snakemake script: the friction study's packings -> results/friction.nc."""

from loosejam.analysis.friction_study import write_friction
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    write_friction(snakemake.params.config, list(snakemake.input),  # noqa: F821
                   snakemake.output[0])  # noqa: F821
