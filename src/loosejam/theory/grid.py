"""phi_RCP of the Zaccone scheme on an (R_r, X_s) grid, as an xarray Dataset.

The coarse grid is the simulation grid (same coordinates as results/phi_rcp.nc, so
theory minus simulation is one xarray subtraction); the fine grid (dimensions
``Rr_fine``, ``Xs_fine``) is for contours and is log-dense near X_s = 0, where the
fractional exponents make d(Delta)/dX_s infinite.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from .closures import Closure
from .rules import DESMOND_WEEKS_MONO, desmond_weeks_phi_rcp, santos_phi_j
from .zaccone import (
    PHI_CP_DEFAULT,
    Z_TARGET_DEFAULT,
    solve_rcp,
    solve_rcp_mono,
    volume_fraction_small,
)


def fine_axes(
    n_size_ratio: int = 201,
    n_x_small: int = 201,
    size_ratio_min: float = 0.5,
    x_small_min: float = 1e-4,
) -> tuple[np.ndarray, np.ndarray]:
    """Axes of the fine grid: R_r linear in [size_ratio_min, 1]; X_s = 0 then log-spaced.

    Raises ValueError for fewer than 3 points or bounds outside (0, 1).
    """
    if n_size_ratio < 3 or n_x_small < 3:
        raise ValueError(f"fine grid {n_size_ratio} x {n_x_small}: need at least 3 x 3 points")
    if not (0.0 < size_ratio_min < 1.0):
        raise ValueError(f"size_ratio_min={size_ratio_min!r}: must lie in (0, 1)")
    if not (0.0 < x_small_min < 1.0):
        raise ValueError(f"x_small_min={x_small_min!r}: must lie in (0, 1)")
    size_ratio = np.linspace(size_ratio_min, 1.0, n_size_ratio)
    x_small = np.concatenate([[0.0], np.geomspace(x_small_min, 1.0, n_x_small - 1)])
    return size_ratio, x_small


def _solve_on(closures, size_ratio, x_small, z_target, phi_cp):
    rr, xs = np.meshgrid(size_ratio, x_small, indexing="ij")
    phi = np.stack([solve_rcp(c, rr, xs, z_target, phi_cp) for c in closures.values()])
    mono = np.array([solve_rcp_mono(c, z_target, phi_cp) for c in closures.values()])
    return rr, xs, phi, mono


def theory_dataset(
    size_ratio: Sequence[float],
    x_small: Sequence[float],
    closures: Mapping[str, Closure],
    z_target: float = Z_TARGET_DEFAULT,
    phi_cp: float = PHI_CP_DEFAULT,
    fine: tuple[np.ndarray, np.ndarray] | None = None,
    rules_phi_mono: float = 0.64,
) -> xr.Dataset:
    """Solve phi_RCP^b and Delta for every closure on the coarse (and fine) grid.

    Args:
        size_ratio, x_small: coarse grid axes, R_r in (0, 1], X_s in [0, 1].
        closures: label -> Closure; the labels become the ``closure`` coordinate.
        z_target, phi_cp: RCP condition Z = z_target and g0 normalisation.
        fine: (R_r axis, X_s axis) of the fine grid, or None to skip it.
        rules_phi_mono: the one-component phi_J1 used by the Santos et al. rule.

    Returns:
        Dataset with ``phi_rcp``, ``delta`` (closure, Rr, Xs), ``phi_rcp_mono``
        (closure), ``phi_s`` (Rr, Xs), the per-closure exponents, the published rules,
        and the ``*_fine`` counterparts; all dimensionless.

    Raises:
        ValueError: empty axes or closures, values out of range, or no root.
    """
    if not closures:
        raise ValueError("closures: at least one closure is needed")
    axes = {"size_ratio": np.asarray(size_ratio, float), "x_small": np.asarray(x_small, float)}
    for name, axis in axes.items():
        if axis.ndim != 1 or axis.size == 0:
            raise ValueError(f"{name}: must be a non-empty 1-D list of numbers")
    names = list(closures)
    rr, xs, phi, mono = _solve_on(closures, axes["size_ratio"], axes["x_small"], z_target, phi_cp)
    dims = ("closure", "Rr", "Xs")
    santos = santos_phi_j(rr, xs, rules_phi_mono)
    dw = desmond_weeks_phi_rcp(rr, xs)
    data = {
        "phi_rcp": (dims, phi),
        "phi_rcp_mono": ("closure", mono),
        "delta": (dims, (phi - mono[:, None, None]) / mono[:, None, None]),
        "phi_s": (("Rr", "Xs"), volume_fraction_small(rr, xs)),
        "closure_kind": ("closure", [closures[n].kind for n in names]),
        "n_l": ("closure", [float(closures[n].n_l) for n in names]),
        "n_s": ("closure", [float(closures[n].n_s) for n in names]),
        "santos_phi_j": (("Rr", "Xs"), santos),
        "santos_delta": (("Rr", "Xs"), santos / rules_phi_mono - 1.0),
        "desmond_weeks_phi_rcp": (("Rr", "Xs"), dw),
        "desmond_weeks_delta": (("Rr", "Xs"), dw / DESMOND_WEEKS_MONO - 1.0),
    }
    coords = {"closure": names, "Rr": axes["size_ratio"], "Xs": axes["x_small"]}
    if fine is not None:
        rr_f, xs_f, phi_f, mono_f = _solve_on(closures, fine[0], fine[1], z_target, phi_cp)
        fdims = ("closure", "Rr_fine", "Xs_fine")
        data["phi_rcp_fine"] = (fdims, phi_f)
        data["delta_fine"] = (fdims, (phi_f - mono_f[:, None, None]) / mono_f[:, None, None])
        data["phi_s_fine"] = (("Rr_fine", "Xs_fine"), volume_fraction_small(rr_f, xs_f))
        data["santos_delta_fine"] = (
            ("Rr_fine", "Xs_fine"), santos_phi_j(rr_f, xs_f, rules_phi_mono) / rules_phi_mono - 1,
        )
        data["desmond_weeks_delta_fine"] = (
            ("Rr_fine", "Xs_fine"), desmond_weeks_phi_rcp(rr_f, xs_f) / DESMOND_WEEKS_MONO - 1,
        )
        coords["Rr_fine"] = np.asarray(fine[0], float)
        coords["Xs_fine"] = np.asarray(fine[1], float)
    ds = xr.Dataset(data, coords=coords)
    for var in ("phi_rcp", "delta"):
        bad = ~np.isfinite(ds[var])
        if bool(bad.any()):
            where = ds[var].where(bad, drop=True)
            raise ValueError(f"{var} has NaN at {where.coords}")
    ds.attrs.update(
        {"z_target": float(z_target), "phi_cp": float(phi_cp),
         "rules_phi_mono": float(rules_phi_mono)}
    )
    return ds
