"""Figures of the paper from the pipeline's datasets (no physics is recomputed here).

Modules: ``style`` (the one style and the byte-stable ``save``), ``fig1`` (Figure 1a:
Delta vs phi_s; 1b: Delta on the (R_r, X_s) plane with the Delta = 0 contours),
``fig2`` (Figure 2: seed-averaged p(r) of Eq. 14 and the third-peak position),
``valley_table`` (``valley.csv``), ``accuracy`` (the accuracy-cost figure),
``build`` (everything the Snakemake rule makes).
Imports run one way: figures -> analysis; never dem or theory (theory lines are read
from ``theory.nc``).
"""

from .accuracy import figure_accuracy_cost
from .build import make_accuracy_figure, make_figures
from .fig1 import figure_1a, figure_1b
from .fig2 import figure_2, pair_correlation_panels, seed_averaged_pair_correlation, shell_peaks
from .style import house_style, provenance_from_attrs, save
from .valley_table import write_valley_csv

__all__ = [
    "figure_1a",
    "figure_1b",
    "figure_2",
    "figure_accuracy_cost",
    "house_style",
    "make_accuracy_figure",
    "make_figures",
    "pair_correlation_panels",
    "provenance_from_attrs",
    "save",
    "seed_averaged_pair_correlation",
    "shell_peaks",
    "write_valley_csv",
]
