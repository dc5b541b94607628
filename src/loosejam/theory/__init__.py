"""Theory: Zaccone's contact-number scheme for binary mixtures (paper Eqs. 1-13).

``closures`` gives the contact values g_ij (BMCSL, modified BMCSL, Percus-Yevick),
``zaccone`` the coordination number Z(phi) of Eq. (4) and the RCP solver,
``rules`` the published empirical rules (Santos et al. 2014, Desmond & Weeks 2014),
``grid`` the xarray Dataset on an (R_r, X_s) grid.
"""

from .closures import CLOSURE_KINDS, Closure, bmcsl_compressibility, contact_values
from .grid import fine_axes, theory_dataset
from .rules import desmond_weeks_phi_rcp, santos_phi_j
from .zaccone import (
    coordination_number,
    normalisation_g0,
    relative_excess,
    solve_rcp,
    solve_rcp_mono,
    volume_fraction_small,
)

__all__ = [
    "CLOSURE_KINDS",
    "Closure",
    "bmcsl_compressibility",
    "contact_values",
    "coordination_number",
    "desmond_weeks_phi_rcp",
    "fine_axes",
    "normalisation_g0",
    "relative_excess",
    "santos_phi_j",
    "solve_rcp",
    "solve_rcp_mono",
    "theory_dataset",
    "volume_fraction_small",
]
