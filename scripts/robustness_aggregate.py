"""Snakemake script: the robustness packings -> results/robustness.nc."""

import sys

from loosejam.analysis.robustness import write_robustness

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    write_robustness(list(snakemake.input), snakemake.params.config,  # noqa: F821
                     snakemake.output[0])  # noqa: F821
