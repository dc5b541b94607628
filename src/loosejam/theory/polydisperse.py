"""The theory side of the polydisperse study: phi_RCP(delta) per family and closure.

One small xarray Dataset on (closure, family, polydispersity) at the simulated deltas
and on (closure, family, polydispersity_fine) for smooth curves, with the published
rules beside it; the figure reads it from the study's dataset (figures never import
the theory).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from . import distributions
from .mixture import phi_rcp_distribution, phi_rcp_mono
from .rules import DESMOND_WEEKS_MONO, rules_for_distribution
from .zaccone import PHI_CP_DEFAULT, Z_TARGET_DEFAULT


def polydisperse_theory_dataset(
    families: Sequence[str],
    polydispersity: Sequence[float],
    closures: Sequence[str] = ("bmcsl", "percus_yevick"),
    n_fine: int = 61,
    phi_cp: float = PHI_CP_DEFAULT,
    z_target: float = Z_TARGET_DEFAULT,
    rules_phi_mono: float = 0.64,
) -> xr.Dataset:
    """phi_RCP and Delta of every (closure, family) at the asked deltas and on a fine grid.

    Args:
        families: families of ``theory.distributions``.
        polydispersity: the simulated deltas (>= 0).
        closures: ``bmcsl`` and/or ``percus_yevick`` (any number of species).
        n_fine: points of the fine grid, linear from 0 to max(polydispersity) (>= 2).
        phi_cp, z_target: g0 normalisation and RCP condition.
        rules_phi_mono: phi_J1 of the Santos et al. rule.

    Returns:
        Dataset with ``phi_rcp``, ``theory_delta`` (closure, family, polydispersity),
        their ``*_fine`` counterparts, ``phi_rcp_mono`` (closure), ``skewness``,
        ``santos_phi_j``, ``santos_delta``, ``desmond_weeks_phi_rcp``,
        ``desmond_weeks_delta`` (family, polydispersity) and fine counterparts; all
        dimensionless.

    Raises:
        ValueError: empty families/closures/deltas, n_fine < 2, or a bad family/delta.
    """
    families, closures = list(families), list(closures)
    deltas = np.asarray(polydispersity, dtype=float)
    if not families or not closures or deltas.ndim != 1 or deltas.size == 0:
        raise ValueError("families, closures and polydispersity must be non-empty lists")
    if int(n_fine) < 2:
        raise ValueError(f"n_fine={n_fine!r}: need at least 2 points")
    fine = np.linspace(0.0, float(deltas.max()), int(n_fine))

    def solve(axis):
        return np.array([[phi_rcp_distribution(f, axis, c, phi_cp, z_target) for f in families]
                         for c in closures])

    mono = np.array([phi_rcp_mono(c, phi_cp, z_target) for c in closures])
    phi, phi_fine = solve(deltas), solve(fine)
    rules = [rules_for_distribution(f, deltas, rules_phi_mono) for f in families]
    rules_fine = [rules_for_distribution(f, fine, rules_phi_mono) for f in families]
    skew = np.array([[distributions.skewness(f, v) for v in deltas] for f in families])
    skew_fine = np.array([[distributions.skewness(f, v) for v in fine] for f in families])
    santos = np.array([r[0] for r in rules])
    dw = np.array([r[1] for r in rules])
    santos_fine = np.array([r[0] for r in rules_fine])
    dw_fine = np.array([r[1] for r in rules_fine])
    dims = ("closure", "family", "polydispersity")
    fdims = ("closure", "family", "polydispersity_fine")
    rel = mono[:, None, None]
    ds = xr.Dataset(
        {
            "phi_rcp": (dims, phi),
            "theory_delta": (dims, phi / rel - 1.0),
            "phi_rcp_fine": (fdims, phi_fine),
            "theory_delta_fine": (fdims, phi_fine / rel - 1.0),
            "phi_rcp_mono": ("closure", mono),
            "skewness": (dims[1:], skew),
            "skewness_fine": (fdims[1:], skew_fine),
            "santos_phi_j": (dims[1:], santos),
            "santos_delta": (dims[1:], santos / rules_phi_mono - 1.0),
            "santos_phi_j_fine": (fdims[1:], santos_fine),
            "santos_delta_fine": (fdims[1:], santos_fine / rules_phi_mono - 1.0),
            "desmond_weeks_phi_rcp": (dims[1:], dw),
            "desmond_weeks_delta": (dims[1:], dw / DESMOND_WEEKS_MONO - 1.0),
            "desmond_weeks_phi_rcp_fine": (fdims[1:], dw_fine),
            "desmond_weeks_delta_fine": (fdims[1:], dw_fine / DESMOND_WEEKS_MONO - 1.0),
        },
        coords={"closure": closures, "family": families, "polydispersity": deltas,
                "polydispersity_fine": fine},
    )
    ds.attrs.update({"phi_cp": float(phi_cp), "z_target": float(z_target),
                     "rules_phi_mono": float(rules_phi_mono)})
    return ds
