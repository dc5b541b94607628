"""Contact values g_ij(d_ij) of additive binary hard-sphere mixtures.

A *closure* here is a rule that gives the three contact values g_ss, g_ll, g_sl of
the partial radial distribution functions of a binary hard-sphere fluid as functions
of the packing fraction phi, the size ratio R_r = d_s / d_l and the mole fraction of
small spheres X_s. Three closures are provided:

* ``bmcsl``: Boublik-Mansoori-Carnahan-Starling-Leland (Boublik, J. Chem. Phys. 53,
  471 (1970); Mansoori et al., J. Chem. Phys. 54, 1523 (1971)),

      g_ij^B = 1/(1-xi3) + (3/2) xi2 D_ij/(1-xi3)^2 + (1/2) xi2^2 D_ij^2/(1-xi3)^3,

  D_ij = d_i d_j / d_ij; one species gives Carnahan-Starling (1 - phi/2)/(1 - phi)^3.
* ``bmcsl_modified``: the paper's Eqs. (9)-(11), BMCSL plus the consistency term of
  its Ref. [33], with the adjustable exponents (n_l, n_s) applied to the whole
  bracket. (1, 1) is the published modification.
* ``percus_yevick``: the Percus-Yevick/Lebowitz contact values, i.e. the first two
  BMCSL terms; one species gives (1 + phi/2)/(1 - phi)^2.

Units: lengths in units of d_l (``d_large`` rescales all diameters, which must not
change any result); everything returned is dimensionless. With the moments
M_n = X_s d_s^n + X_l d_l^n the reduced densities are xi_n = phi M_n / M_3 (paper
Eq. 12 with phi = (pi/6) rho M_3), so the number density never appears.

All functions broadcast over numpy arrays of phi, R_r and X_s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

ClosureKind = Literal["bmcsl", "bmcsl_modified", "percus_yevick"]
CLOSURE_KINDS: tuple[str, ...] = ("bmcsl", "bmcsl_modified", "percus_yevick")


@dataclass(frozen=True)
class Closure:
    """One closure for the contact values, with its exponents.

    Attributes:
        kind: one of ``CLOSURE_KINDS``.
        n_l, n_s: exponents of the added terms of Eqs. (9) and (10); used only by
            ``bmcsl_modified`` (must be > 0). The paper's fitted set is
            n_l = 0.40, n_s = 0.85 (Figure 1 caption; see docs/theory.md for why that
            assignment and not the swapped one of the results text).

    Raises:
        ValueError: unknown ``kind`` or a non-positive exponent.
    """

    kind: ClosureKind = "bmcsl_modified"
    n_l: float = 1.0
    n_s: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in CLOSURE_KINDS:
            raise ValueError(f"closure kind={self.kind!r}: must be one of {CLOSURE_KINDS}")
        for name in ("n_l", "n_s"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"closure {name}={value!r}: must be a finite number > 0")

    def attrs(self) -> dict[str, str | float]:
        """The closure's parameters as netCDF-safe attributes."""
        return {"closure_kind": self.kind, "n_l": float(self.n_l), "n_s": float(self.n_s)}


def mono_contact_value(closure: Closure, phi: np.ndarray | float) -> np.ndarray:
    """Contact value g(d) of the one-species fluid for ``closure``.

    Units: dimensionless. Carnahan-Starling (1 - phi/2)/(1 - phi)^3 for both BMCSL
    closures (the added terms vanish for one species), Percus-Yevick
    (1 + phi/2)/(1 - phi)^2.
    """
    phi = np.asarray(phi, dtype=float)
    if closure.kind == "percus_yevick":
        return (1.0 + 0.5 * phi) / (1.0 - phi) ** 2
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def species_diameters(
    size_ratio: np.ndarray | float, d_large: float = 1.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Diameters (d_s, d_l, d_sl) for size ratio R_r = d_s/d_l.

    Units: lengths in units of d_l times ``d_large``; d_sl = (d_s + d_l)/2.
    """
    size_ratio = np.asarray(size_ratio, dtype=float)
    d_l = np.full_like(size_ratio, float(d_large))
    d_s = size_ratio * d_large
    return d_s, d_l, 0.5 * (d_s + d_l)


def contact_values(
    closure: Closure,
    phi: np.ndarray | float,
    size_ratio: np.ndarray | float,
    x_small: np.ndarray | float,
    d_large: float = 1.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Contact values (g_ss, g_ll, g_sl) of a binary hard-sphere mixture.

    Args:
        closure: which closure and exponents.
        phi: packing fraction, 0 <= phi < 1.
        size_ratio: R_r = d_s/d_l in (0, 1].
        x_small: mole fraction X_s of small spheres in [0, 1].
        d_large: diameter of the large spheres (scale; results do not depend on it).

    Returns:
        Three arrays broadcast over the inputs, dimensionless.

    Equations: BMCSL as in the module docstring; modified BMCSL paper Eqs. (9)-(11)
    with A = xi1 xi2/(1-xi3)^2 (d_l - d_s)/d_sl.

    Raises:
        AssertionError: a negative base under a fractional exponent, which can only
            come from R_r > 1 or X_s outside [0, 1] reaching this function (callers
            validate at the edge; this is an invariant, not input validation).
    """
    phi, size_ratio, x_small = np.broadcast_arrays(
        np.asarray(phi, dtype=float),
        np.asarray(size_ratio, dtype=float),
        np.asarray(x_small, dtype=float),
    )
    x_large = 1.0 - x_small
    d_s, d_l, d_sl = species_diameters(size_ratio, d_large)
    m1 = x_small * d_s + x_large * d_l
    m2 = x_small * d_s**2 + x_large * d_l**2
    m3 = x_small * d_s**3 + x_large * d_l**3
    xi1 = phi * m1 / m3
    xi2 = phi * m2 / m3
    one_minus = 1.0 - phi  # xi3 = phi

    def bmcsl_like(d_ij_reduced: np.ndarray) -> np.ndarray:
        # d_ij_reduced is D_ij = d_i d_j / d_ij; PY keeps the first two terms only.
        y = xi2 * d_ij_reduced
        g = 1.0 / one_minus + 1.5 * y / one_minus**2
        if closure.kind != "percus_yevick":
            g = g + 0.5 * y**2 / one_minus**3
        return g

    g_ss = bmcsl_like(d_s)
    g_ll = bmcsl_like(d_l)
    g_sl = bmcsl_like(d_s * d_l / d_sl)
    if closure.kind != "bmcsl_modified":
        return g_ss, g_ll, g_sl

    a_term = xi1 * xi2 / one_minus**2 * (d_l - d_s) / d_sl
    base_ll = 0.25 * x_small * a_term * d_l**2 * d_s
    base_ss = 0.25 * x_large * a_term * d_s**2 * d_l
    # The brackets are >= 0 for R_r <= 1 and X_s in [0, 1]; a negative base would make
    # the fractional power NaN. Clipping would hide a caller's bug, so assert instead.
    assert np.all(base_ll >= 0.0) and np.all(base_ss >= 0.0), "negative modified-BMCSL base"
    g_ll = g_ll + base_ll**closure.n_l
    g_ss = g_ss + base_ss**closure.n_s
    g_sl = g_sl + 0.25 * a_term * d_l * d_s**3 / d_sl
    return g_ss, g_ll, g_sl


def bmcsl_compressibility(
    phi: np.ndarray | float, size_ratio: np.ndarray | float, x_small: np.ndarray | float
) -> np.ndarray:
    """Compressibility factor Z = p/(rho k T) by the virial route with BMCSL contacts.

    Units: dimensionless. Z = 1 + 4 phi sum_ij x_i x_j d_ij^3 g_ij^B / M_3, which
    equals the BMCSL equation of state; a cross-check of the closure.
    """
    closure = Closure("bmcsl")
    g_ss, g_ll, g_sl = contact_values(closure, phi, size_ratio, x_small)
    x_small = np.asarray(x_small, dtype=float)
    x_large = 1.0 - x_small
    d_s, d_l, d_sl = species_diameters(np.asarray(size_ratio, dtype=float))
    m3 = x_small * d_s**3 + x_large * d_l**3
    total = (
        x_small**2 * d_s**3 * g_ss
        + x_large**2 * d_l**3 * g_ll
        + 2.0 * x_small * x_large * d_sl**3 * g_sl
    )
    return 1.0 + 4.0 * np.asarray(phi, dtype=float) * total / m3
