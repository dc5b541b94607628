"""Zaccone's crowding scheme for binary mixtures: Z(phi) and the RCP condition.

The mean contact number of a binary packing is (paper Eq. 4 with the weights of
Eq. 8, g~_ss = X_s, g~_ll = X_l, g~_sl = 2 X_s X_l, and 4 pi rho = 24 phi / M_3):

    Z(phi) = 24 phi g0 [X_s^2 d_s^3 g_ss + X_l^2 d_l^3 g_ll + 2 X_s X_l d_sl^3 g_sl] / M_3.

g0 is fixed by mono close packing, Z = 12 at phi_CP: g0 = 1/(2 phi_CP g(phi_CP)) with
g the same closure's one-species contact value. phi_RCP^b(R_r, X_s) solves
Z(phi) = Z_target (6 by default, isostaticity of frictionless spheres) and
Delta = (phi_RCP^b - phi_RCP^m)/phi_RCP^m (paper Eq. 13), phi_RCP^m the one-species
root with the same closure and g0.

References: A. Zaccone, PRL 128, 028002 (2022); the paper, Eqs. (1)-(13).
Units: lengths in units of d_l; all results dimensionless.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import elementwise

from .closures import Closure, contact_values, mono_contact_value, species_diameters

#: Default close-packing fraction of the g0 normalisation (the paper's "about 0.74").
PHI_CP_DEFAULT = 0.74
#: Default target contact number (isostatic frictionless spheres).
Z_TARGET_DEFAULT = 6.0
#: Bracket of the root: Z(0) = 0 < target and Z -> infinity as phi -> 1.
PHI_BRACKET = (1e-9, 1.0 - 1e-12)
#: Absolute tolerance on the root; far below any physical question (1e-12 asked).
PHI_XATOL = 1e-15


def normalisation_g0(closure: Closure, phi_cp: float = PHI_CP_DEFAULT) -> float:
    """Normalisation g0 = 1/(2 phi_CP g(phi_CP)) so that mono Z(phi_CP) = 12.

    Units: dimensionless. Raises ValueError unless 0 < phi_cp < 1.
    """
    if not (0.0 < phi_cp < 1.0):
        raise ValueError(f"phi_cp={phi_cp!r}: must lie in (0, 1)")
    return float(1.0 / (2.0 * phi_cp * mono_contact_value(closure, phi_cp)))


def coordination_number(
    closure: Closure,
    phi: np.ndarray | float,
    size_ratio: np.ndarray | float,
    x_small: np.ndarray | float,
    phi_cp: float = PHI_CP_DEFAULT,
    d_large: float = 1.0,
) -> np.ndarray:
    """Mean contact number Z(phi; R_r, X_s) of paper Eq. (4).

    Args:
        closure: contact-value closure.
        phi: packing fraction in [0, 1).
        size_ratio: R_r = d_s/d_l in (0, 1].
        x_small: X_s in [0, 1].
        phi_cp: close-packing fraction fixing g0.
        d_large: scale of all diameters (the result does not depend on it).

    Returns:
        Z, dimensionless, broadcast over the inputs.
    """
    g0 = normalisation_g0(closure, phi_cp)
    phi, size_ratio, x_small = np.broadcast_arrays(
        np.asarray(phi, dtype=float),
        np.asarray(size_ratio, dtype=float),
        np.asarray(x_small, dtype=float),
    )
    return _coordination(phi, size_ratio, x_small, closure, g0, d_large)


def _coordination(phi, size_ratio, x_small, closure, g0, d_large=1.0):
    g_ss, g_ll, g_sl = contact_values(closure, phi, size_ratio, x_small, d_large)
    x_large = 1.0 - x_small
    d_s, d_l, d_sl = species_diameters(size_ratio, d_large)
    m3 = x_small * d_s**3 + x_large * d_l**3
    crowding = (
        x_small**2 * d_s**3 * g_ss
        + x_large**2 * d_l**3 * g_ll
        + 2.0 * x_small * x_large * d_sl**3 * g_sl
    )
    return 24.0 * phi * g0 * crowding / m3


def _check_composition(size_ratio: np.ndarray, x_small: np.ndarray) -> None:
    if not np.all((size_ratio > 0.0) & (size_ratio <= 1.0)):
        bad = size_ratio[~((size_ratio > 0.0) & (size_ratio <= 1.0))].ravel()[0]
        raise ValueError(f"size_ratio={bad!r}: R_r must lie in (0, 1]")
    if not np.all((x_small >= 0.0) & (x_small <= 1.0)):
        bad = x_small[~((x_small >= 0.0) & (x_small <= 1.0))].ravel()[0]
        raise ValueError(f"x_small={bad!r}: X_s must lie in [0, 1]")


def solve_rcp(
    closure: Closure,
    size_ratio: np.ndarray | float,
    x_small: np.ndarray | float,
    z_target: float = Z_TARGET_DEFAULT,
    phi_cp: float = PHI_CP_DEFAULT,
    d_large: float = 1.0,
) -> np.ndarray:
    """phi_RCP^b: the root of Z(phi; R_r, X_s) = z_target, for a whole grid at once.

    Vectorised Chandrupatla bracketing (scipy.optimize.elementwise.find_root) on
    [1e-9, 1 - 1e-12], which always brackets the root because Z is increasing with
    Z(0) = 0 and Z -> infinity at phi -> 1. Converged to |dphi| < 1e-15.

    Args:
        closure: contact-value closure.
        size_ratio, x_small: R_r in (0, 1] and X_s in [0, 1], broadcastable arrays.
        z_target: target contact number (> 0).
        phi_cp: close-packing fraction fixing g0.
        d_large: scale of all diameters (the result does not depend on it).

    Returns:
        phi_RCP, dimensionless, with the broadcast shape of the inputs.

    Raises:
        ValueError: inputs outside their ranges (the message names the value), or a
            point where no root was found (names the offending (R_r, X_s)).
    """
    size_ratio, x_small = np.broadcast_arrays(
        np.asarray(size_ratio, dtype=float), np.asarray(x_small, dtype=float)
    )
    _check_composition(size_ratio, x_small)
    if not (np.isfinite(z_target) and z_target > 0):
        raise ValueError(f"z_target={z_target!r}: must be a finite number > 0")
    g0 = normalisation_g0(closure, phi_cp)

    def residual(phi, rr, xs):
        return _coordination(phi, rr, xs, closure, g0, d_large) - z_target

    lo, hi = PHI_BRACKET
    result = elementwise.find_root(
        residual,
        (np.full(size_ratio.shape, lo), np.full(size_ratio.shape, hi)),
        args=(size_ratio, x_small),
        tolerances={"xatol": PHI_XATOL, "xrtol": 0.0, "fatol": 0.0, "frtol": 0.0},
    )
    phi = np.asarray(result.x, dtype=float)
    failed = ~(np.asarray(result.success) & np.isfinite(phi))
    if np.any(failed):
        index = tuple(np.argwhere(failed)[0])
        raise ValueError(
            f"no root of Z = {z_target} at (R_r, X_s) = "
            f"({size_ratio[index]!r}, {x_small[index]!r}); status {result.status[index]}"
        )
    return phi


def solve_rcp_mono(
    closure: Closure, z_target: float = Z_TARGET_DEFAULT, phi_cp: float = PHI_CP_DEFAULT
) -> float:
    """phi_RCP^m: the one-species root of Z(phi) = z_target with the same closure and g0.

    Units: dimensionless. Raises ValueError as ``solve_rcp``.
    """
    return float(solve_rcp(closure, 1.0, 0.0, z_target=z_target, phi_cp=phi_cp))


def relative_excess(
    closure: Closure,
    size_ratio: np.ndarray | float,
    x_small: np.ndarray | float,
    z_target: float = Z_TARGET_DEFAULT,
    phi_cp: float = PHI_CP_DEFAULT,
) -> np.ndarray:
    """Delta = (phi_RCP^b - phi_RCP^m)/phi_RCP^m, paper Eq. (13). Dimensionless."""
    phi_mono = solve_rcp_mono(closure, z_target, phi_cp)
    return (solve_rcp(closure, size_ratio, x_small, z_target, phi_cp) - phi_mono) / phi_mono


def volume_fraction_small(
    size_ratio: np.ndarray | float, x_small: np.ndarray | float
) -> np.ndarray:
    """Volume fraction of the small species phi_s = X_s R_r^3 / (X_s R_r^3 + X_l)."""
    size_ratio = np.asarray(size_ratio, dtype=float)
    x_small = np.asarray(x_small, dtype=float)
    v_small = x_small * size_ratio**3
    return v_small / (v_small + (1.0 - x_small))
