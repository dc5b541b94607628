"""Zaccone's scheme for any number of species and for continuous size distributions.

The binary Eq. (4) (``zaccone``) is the two-species case of

    Z(phi) = 24 phi g0 sum_ij x_i x_j d_ij^3 g_ij / M_3,   d_ij = (d_i + d_j)/2,

x_i the number fractions, M_k = sum_i x_i d_i^k, g0 = 1/(2 phi_CP g(phi_CP)) as for
the binary (mono Z(phi_CP) = 12). Multicomponent contact values (Boublik; Mansoori,
Carnahan, Starling & Leland, J. Chem. Phys. 54, 1523 (1971)):

    g_ij = 1/(1 - phi) + 3 xi_2 D_ij/(1 - phi)^2 + 2 xi_2^2 D_ij^2/(1 - phi)^3,

D_ij = d_i d_j/(d_i + d_j), xi_2 = phi M_2/M_3 (``bmcsl``); Percus-Yevick/Lebowitz
drops the last term (``percus_yevick``). With d_ij^3 = (d_i+d_j)^3/8,
d_ij^3 D_ij = d_i d_j (d_i+d_j)^2/8 and d_ij^3 D_ij^2 = d_i^2 d_j^2 (d_i+d_j)/8 the
double sum is exact in the first three moments:

    sum_ij x_i x_j d_ij^3 g_ij = [a (M_3 + 3 M_1 M_2) + b (M_1 M_3 + M_2^2) + c M_2 M_3]/4,

a = 1/(1-phi), b = 3 xi_2/(1-phi)^2, c = 2 xi_2^2/(1-phi)^3 (0 for PY). So a
continuous distribution needs M_1, M_2, M_3 only (no quadrature), and a discrete
mixture of any size costs the same as a binary. The modified BMCSL of paper
Eqs. (9)-(11) is defined for two species only and goes through ``zaccone.solve_rcp``.

References: A. Zaccone, PRL 128, 028002 (2022); Anzivino, Casiulis, Zhang, Moussa,
Martiniani & Zaccone, J. Chem. Phys. 158, 044901 (2023) (the same scheme for
polydisperse mixtures). Units: diameters in any unit (results are scale free).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.optimize import elementwise

from . import distributions
from .closures import Closure
from .distributions import mixture_species
from .zaccone import (
    PHI_BRACKET,
    PHI_CP_DEFAULT,
    PHI_XATOL,
    Z_TARGET_DEFAULT,
    normalisation_g0,
    solve_rcp,
)

#: closures defined for any number of species
MIXTURE_CLOSURES: tuple[str, ...] = ("bmcsl", "percus_yevick")


def _closure(closure: str | Closure) -> Closure:
    if isinstance(closure, Closure):
        return closure
    return Closure(str(closure))


def mixture_moments(
    diameters: Sequence[float] | np.ndarray, fractions: Sequence[float] | np.ndarray
) -> tuple[float, float, float]:
    """(M_1, M_2, M_3) = sum_i x_i d_i^k of a discrete mixture, in units of d^k.

    Raises ValueError as ``mixture_species``.
    """
    d, x = mixture_species(diameters, fractions)
    return float(x @ d), float(x @ d**2), float(x @ d**3)


def _crowding(phi, m1, m2, m3, kind):
    """sum_ij x_i x_j d_ij^3 g_ij / M_3 from the moments (module docstring)."""
    one_minus = 1.0 - phi
    xi2 = phi * m2 / m3
    a = 1.0 / one_minus
    b = 3.0 * xi2 / one_minus**2
    total = a * (m3 + 3.0 * m1 * m2) + b * (m1 * m3 + m2 * m2)
    if kind == "bmcsl":
        total = total + 2.0 * xi2 * xi2 / one_minus**3 * m2 * m3
    return 0.25 * total / m3


def coordination_number_moments(
    closure: str | Closure,
    phi: np.ndarray | float,
    m1: np.ndarray | float,
    m2: np.ndarray | float,
    m3: np.ndarray | float,
    phi_cp: float = PHI_CP_DEFAULT,
) -> np.ndarray:
    """Z(phi) of any mixture or distribution from its moments (module docstring).

    Args:
        closure: ``bmcsl`` or ``percus_yevick`` (a Closure of those kinds also works).
        phi: packing fraction in [0, 1).
        m1, m2, m3: raw moments of the number distribution of diameters (any unit).
        phi_cp: close-packing fraction fixing g0.

    Returns:
        Z, dimensionless, broadcast over the inputs.

    Raises:
        ValueError: a closure not defined for many species.
    """
    c = _closure(closure)
    if c.kind not in MIXTURE_CLOSURES:
        raise ValueError(f"closure {c.kind!r}: for moments only {MIXTURE_CLOSURES} are defined")
    g0 = normalisation_g0(c, phi_cp)
    phi = np.asarray(phi, dtype=float)
    return 24.0 * phi * g0 * _crowding(phi, m1, m2, m3, c.kind)


def mixture_contact_values(
    closure: str | Closure,
    phi: float,
    diameters: Sequence[float] | np.ndarray,
    fractions: Sequence[float] | np.ndarray,
) -> np.ndarray:
    """Matrix g_ij (n, n) of multicomponent BMCSL or PY contact values at ``phi``.

    The species-by-species form (module docstring), the twin of the moment algebra.
    Dimensionless. Raises ValueError as ``mixture_species`` or for another closure.
    """
    c = _closure(closure)
    if c.kind not in MIXTURE_CLOSURES:
        raise ValueError(f"closure {c.kind!r}: for many species only {MIXTURE_CLOSURES}")
    d, x = mixture_species(diameters, fractions)
    xi2 = phi * (x @ d**2) / (x @ d**3)
    red = np.outer(d, d) / np.add.outer(d, d)
    one_minus = 1.0 - phi
    g = 1.0 / one_minus + 3.0 * xi2 * red / one_minus**2
    if c.kind == "bmcsl":
        g = g + 2.0 * xi2**2 * red**2 / one_minus**3
    return g


def coordination_number_mixture(
    closure: str | Closure,
    phi: float,
    diameters: Sequence[float] | np.ndarray,
    fractions: Sequence[float] | np.ndarray,
    phi_cp: float = PHI_CP_DEFAULT,
) -> float:
    """Z(phi) = 24 phi g0 sum_ij x_i x_j d_ij^3 g_ij / M_3 by the explicit double sum.

    Dimensionless. O(n^2) in the number of species; ``phi_rcp_mixture`` uses the
    equivalent moment form. Raises ValueError as ``mixture_contact_values``.
    """
    c = _closure(closure)
    g = mixture_contact_values(c, phi, diameters, fractions)
    d, x = mixture_species(diameters, fractions)
    d_ij = 0.5 * np.add.outer(d, d)
    crowd = float(x @ (d_ij**3 * g) @ x)
    return 24.0 * phi * normalisation_g0(c, phi_cp) * crowd / float(x @ d**3)


def solve_rcp_moments(
    closure: str | Closure,
    m1: np.ndarray | float,
    m2: np.ndarray | float,
    m3: np.ndarray | float,
    z_target: float = Z_TARGET_DEFAULT,
    phi_cp: float = PHI_CP_DEFAULT,
) -> np.ndarray:
    """phi_RCP: root of Z(phi; M_1, M_2, M_3) = z_target, vectorised over the moments.

    Same bracket and tolerance as ``zaccone.solve_rcp`` ([1e-9, 1 - 1e-12], Z
    increasing from 0 to infinity; |dphi| < 1e-15). Moments are divided by M_1^k first
    (scale freedom), so any unit of length works.

    Raises:
        ValueError: a closure other than bmcsl/percus_yevick, non-positive or
            non-finite moments, z_target <= 0, or a point without a root.
    """
    c = _closure(closure)
    if c.kind not in MIXTURE_CLOSURES:
        raise ValueError(f"closure {c.kind!r}: for moments only {MIXTURE_CLOSURES} are defined")
    m1, m2, m3 = np.broadcast_arrays(*(np.asarray(m, dtype=float) for m in (m1, m2, m3)))
    if not np.all(np.isfinite(m1) & np.isfinite(m2) & np.isfinite(m3)
                  & (m1 > 0) & (m2 > 0) & (m3 > 0)):
        raise ValueError("moments M_1, M_2, M_3 must be finite and > 0")
    if not (math.isfinite(z_target) and z_target > 0):
        raise ValueError(f"z_target={z_target!r}: must be a finite number > 0")
    u2 = m2 / m1**2
    u3 = m3 / m1**3
    g0 = normalisation_g0(c, phi_cp)

    def residual(phi, a2, a3):
        return 24.0 * phi * g0 * _crowding(phi, 1.0, a2, a3, c.kind) - z_target

    lo, hi = PHI_BRACKET
    result = elementwise.find_root(
        residual, (np.full(u2.shape, lo), np.full(u2.shape, hi)), args=(u2, u3),
        tolerances={"xatol": PHI_XATOL, "xrtol": 0.0, "fatol": 0.0, "frtol": 0.0},
    )
    phi = np.asarray(result.x, dtype=float)
    failed = ~(np.asarray(result.success) & np.isfinite(phi))
    if np.any(failed):
        i = tuple(np.argwhere(failed)[0])
        raise ValueError(f"no root of Z = {z_target} at moments "
                         f"({m1[i]!r}, {m2[i]!r}, {m3[i]!r}); status {result.status[i]}")
    return phi


def phi_rcp_mixture(
    diameters: Sequence[float] | np.ndarray,
    fractions: Sequence[float] | np.ndarray,
    closure: str | Closure = "bmcsl",
    phi_cp: float = PHI_CP_DEFAULT,
    z_target: float = Z_TARGET_DEFAULT,
) -> float:
    """phi_RCP of a discrete mixture of any number of species (Zaccone scheme).

    Args:
        diameters: d_i > 0 (any unit; the result is scale free).
        fractions: number fractions x_i >= 0 summing to 1.
        closure: ``bmcsl`` or ``percus_yevick`` for any number of species;
            ``bmcsl_modified`` (a string, with n_l = n_s = 1, or a Closure with its
            exponents) for at most two distinct diameters, solved by the binary
            ``zaccone.solve_rcp`` (paper Eqs. 9-11).
        phi_cp: close-packing fraction fixing g0 (Z = 12 at phi_CP).
        z_target: the RCP condition Z = z_target.

    Returns:
        phi_RCP, dimensionless.

    Raises:
        ValueError: a bad mixture (``mixture_species``), ``bmcsl_modified`` with
            more than two distinct diameters, or no root.
    """
    c = _closure(closure)
    d, x = mixture_species(diameters, fractions)
    if c.kind == "bmcsl_modified":
        sizes = np.unique(d)
        if sizes.size > 2:
            raise ValueError(f"closure 'bmcsl_modified' (paper Eqs. 9-11) is defined for two "
                             f"species only, got {sizes.size} distinct diameters")
        d_l = float(sizes[-1])
        x_small = float(x[d < d_l].sum())
        return float(solve_rcp(c, float(sizes[0]) / d_l, x_small, z_target, phi_cp))
    m1, m2, m3 = float(x @ d), float(x @ d**2), float(x @ d**3)
    return float(solve_rcp_moments(c, m1, m2, m3, z_target, phi_cp))


def phi_rcp_distribution(
    family: str,
    polydispersity: np.ndarray | float,
    closure: str | Closure = "bmcsl",
    phi_cp: float = PHI_CP_DEFAULT,
    z_target: float = Z_TARGET_DEFAULT,
) -> np.ndarray | float:
    """phi_RCP of a continuous (untruncated) size distribution, exact from its moments.

    Args:
        family: ``lognormal``, ``gamma``, ``uniform`` or ``powerlaw``, number-weighted
            with mean 1 (parametrisations in ``loosejam.theory.distributions``; the
            power law is the d^-3 law truncated to the range that gives delta).
        polydispersity: delta = s.d./mean of the diameter, >= 0 (scalar or array).
        closure: ``bmcsl`` or ``percus_yevick``.
        phi_cp, z_target: as ``phi_rcp_mixture``.

    Returns:
        phi_RCP (float for a scalar delta, else an array of its shape). A DEM packing's
        own diameters (finite, perhaps truncated) go through ``phi_rcp_mixture``.

    Raises:
        ValueError: as ``distributions.check_family`` or ``solve_rcp_moments``.
    """
    deltas = np.asarray(polydispersity, dtype=float)
    m = np.array([distributions.moments(family, v) for v in deltas.reshape(-1)])
    if m.size == 0:
        return np.empty(deltas.shape)
    phi = solve_rcp_moments(closure, m[:, 0], m[:, 1], m[:, 2], z_target, phi_cp)
    phi = phi.reshape(deltas.shape)
    return float(phi) if deltas.ndim == 0 else phi


def phi_rcp_mono(
    closure: str | Closure = "bmcsl", phi_cp: float = PHI_CP_DEFAULT,
    z_target: float = Z_TARGET_DEFAULT,
) -> float:
    """phi_RCP^m of one species with the closure's one-species contact value.

    Units: dimensionless. Raises ValueError for a bad closure or parameters.
    """
    return phi_rcp_mixture([1.0], [1.0], closure, phi_cp, z_target)
