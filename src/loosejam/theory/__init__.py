"""Theory: Zaccone's contact-number scheme for binary mixtures (paper Eqs. 1-13).

``closures`` gives the contact values g_ij (BMCSL, modified BMCSL, Percus-Yevick),
``zaccone`` the coordination number Z(phi) of Eq. (4) and the RCP solver,
``rules`` the published empirical rules (Santos et al. 2014, Desmond & Weeks 2014),
``grid`` the xarray Dataset on an (R_r, X_s) grid; ``mixture`` the scheme for any
number of species and for continuous size distributions (``distributions``: log-normal,
Gamma, uniform, truncated power law, by their moments).
"""

from .closures import CLOSURE_KINDS, Closure, bmcsl_compressibility, contact_values
from .distributions import size_statistics
from .grid import fine_axes, theory_dataset
from .mixture import (
    MIXTURE_CLOSURES,
    coordination_number_mixture,
    coordination_number_moments,
    mixture_moments,
    phi_rcp_distribution,
    phi_rcp_mixture,
    phi_rcp_mono,
    solve_rcp_moments,
)
from .rules import (
    desmond_weeks_phi_rcp,
    desmond_weeks_phi_rcp_stats,
    rules_for_distribution,
    santos_phi_j,
    santos_phi_j_moments,
)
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
    "MIXTURE_CLOSURES",
    "Closure",
    "bmcsl_compressibility",
    "contact_values",
    "coordination_number",
    "coordination_number_mixture",
    "coordination_number_moments",
    "desmond_weeks_phi_rcp",
    "desmond_weeks_phi_rcp_stats",
    "fine_axes",
    "mixture_moments",
    "normalisation_g0",
    "phi_rcp_distribution",
    "phi_rcp_mixture",
    "phi_rcp_mono",
    "relative_excess",
    "rules_for_distribution",
    "santos_phi_j",
    "santos_phi_j_moments",
    "size_statistics",
    "solve_rcp",
    "solve_rcp_moments",
    "solve_rcp_mono",
    "theory_dataset",
    "volume_fraction_small",
]
