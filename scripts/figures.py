"""Snakemake script: Figures 1a, 1b, 2 and valley.csv from the datasets -> figures/."""

import sys

from loosejam.figures import make_figures

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    make_figures(
        snakemake.input.phi_rcp, snakemake.input.theory,  # noqa: F821
        snakemake.input.valley, snakemake.input.pair_correlation,  # noqa: F821
        snakemake.params.out_dir,  # noqa: F821
    )
