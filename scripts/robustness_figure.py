"""Snakemake script: results/robustness.nc -> figures/robustness.pdf/.png and .csv."""

from loosejam.figures.robustness import make_robustness_figure
from loosejam.figures.robustness_table import make_robustness_table
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    make_robustness_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
    make_robustness_table(snakemake.input[0], snakemake.output.csv)  # noqa: F821
