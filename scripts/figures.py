"""Snakemake script: Figures 1a, 1b, 2 and valley.csv from the datasets -> figures/."""

from loosejam.figures import make_figures
from loosejam.io import rule_script

with rule_script(snakemake):  # noqa: F821
    make_figures(
        snakemake.input.phi_rcp, snakemake.input.theory,  # noqa: F821
        snakemake.input.valley, snakemake.input.pair_correlation,  # noqa: F821
        snakemake.params.out_dir,  # noqa: F821
    )
