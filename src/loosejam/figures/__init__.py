"""Figures of the paper, drawn from the pipeline's datasets; nothing is computed here.

The numbers come from the workflow's analysis steps: ``phi_rcp.nc`` (aggregate),
``theory.nc`` (theory lines), ``valley.nc`` (the verdict: Welch tests, |Delta| > 2 SE;
``loosejam.analysis.valley_dataset``) and ``pair_correlation.nc`` (Figure 2's
seed-averaged p(r) and its peaks; ``loosejam.analysis.pair_correlation_panels``).

Modules: ``style`` (the one style and the byte-stable ``save``), ``fig1`` (Figure 1a:
Delta vs phi_s; 1b: Delta on the (R_r, X_s) plane with the Delta = 0 contours),
``fig2`` (Figure 2: p(r) panels and the third-peak position), ``valley_table``
(``valley.csv``), ``robustness`` and ``robustness_table`` (the robustness study's figure
and ``robustness.csv``), ``accuracy`` (the accuracy-cost figure), ``build`` (everything the
Snakemake rule makes). This package imports none of loosejam's other subpackages
(no dem, theory or analysis): a test renders every figure in a fresh interpreter and
checks ``sys.modules``.
"""

from .accuracy import figure_accuracy_cost
from .build import make_accuracy_figure, make_figures
from .fig1 import figure_1a, figure_1b
from .fig2 import figure_2
from .robustness_table import write_robustness_csv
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
    "provenance_from_attrs",
    "save",
    "write_robustness_csv",
    "write_valley_csv",
]
