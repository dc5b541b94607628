"""Snakemake script: results/finite_size.nc -> figures/finite_size.pdf/.png."""

import sys

from loosejam.figures.finite_size import make_finite_size_figure

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    make_finite_size_figure(snakemake.input[0], snakemake.params.stem)  # noqa: F821
