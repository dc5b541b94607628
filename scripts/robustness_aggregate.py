"""Snakemake script: the robustness packings -> results/robustness.nc."""

from loosejam.analysis.robustness import write_robustness
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    write_robustness(list(snakemake.input), snakemake.params.config,  # noqa: F821
                     snakemake.output[0])  # noqa: F821
