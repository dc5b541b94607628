"""Published empirical rules for phi_J of mixtures, drawn beside the theory.

Neither rule is fitted here; both predict Delta >= 0 over the paper's range of R_r
(no valley), which is the point of drawing them.

* Santos, Yuste, Lopez de Haro, Odriozola, Ogarko, PRE 89, 040302(R) (2014): phi_J
  of a mixture depends on the size distribution only through
  beta = M_2^2/(M_1 M_3) <= 1,  phi_J = phi_J1 / (phi_J1 + beta (1 - phi_J1)),
  phi_J1 the one-component value (the form of the mapping onto the one-component
  fluid; the paper's abstract confirms the dependence on M_1 M_3/M_2^2 only).
* Desmond & Weeks, PRE 90, 022204 (2014): phi_RCP = 0.634 + 0.0658 delta
  + 0.0857 S delta^2, with delta the radius polydispersity (number-weighted std/mean)
  and S its skewness.

Both rules take any size distribution: ``santos_phi_j_moments`` from its raw moments
M_1..M_3, ``desmond_weeks_phi_rcp_stats`` from its (delta, S) (``size_statistics``
computes them from a packing's diameters), ``rules_for_distribution`` for the
continuous families of ``loosejam.theory.distributions``. The binary forms below are
their two-species special cases.

Units: lengths in units of d_l; everything dimensionless. Inputs broadcast.
"""

from __future__ import annotations

import numpy as np

#: Mono value of the Desmond-Weeks fit.
DESMOND_WEEKS_MONO = 0.634


def _moments(size_ratio, x_small):
    size_ratio = np.asarray(size_ratio, dtype=float)
    x_small = np.asarray(x_small, dtype=float)
    x_large = 1.0 - x_small
    return [x_small * size_ratio**n + x_large for n in (1, 2, 3)]


def santos_phi_j(
    size_ratio: np.ndarray | float, x_small: np.ndarray | float, phi_mono: float = 0.64
) -> np.ndarray:
    """phi_J of a binary mixture by the Santos et al. (2014) rule.

    Args:
        size_ratio: R_r in (0, 1]; x_small: X_s in [0, 1].
        phi_mono: one-component jamming fraction phi_J1 in (0, 1).

    Raises:
        ValueError: phi_mono outside (0, 1).
    """
    if not (0.0 < phi_mono < 1.0):
        raise ValueError(f"phi_mono={phi_mono!r}: must lie in (0, 1)")
    m1, m2, m3 = _moments(size_ratio, x_small)
    beta = m2**2 / (m1 * m3)
    return phi_mono / (phi_mono + beta * (1.0 - phi_mono))


def desmond_weeks_phi_rcp(
    size_ratio: np.ndarray | float, x_small: np.ndarray | float
) -> np.ndarray:
    """phi_RCP of a binary mixture by the Desmond & Weeks (2014) fit.

    For two radii the skewness diverges as X_s -> 0, but S delta^2 does not:
    S delta^2 = mu_3 / (sigma mu^2) = (1 - R_r)^2 sqrt(X_s X_l) (X_s - X_l) / mean^2,
    which is the form evaluated here (finite everywhere, exact 0.634 for mono).
    """
    size_ratio = np.asarray(size_ratio, dtype=float)
    x_small = np.asarray(x_small, dtype=float)
    x_large = 1.0 - x_small
    mean = x_small * size_ratio + x_large
    spread = (1.0 - size_ratio) * np.sqrt(x_small * x_large)
    delta = spread / mean
    skew_delta2 = (1.0 - size_ratio) ** 2 * np.sqrt(x_small * x_large) * (x_small - x_large)
    skew_delta2 = skew_delta2 / mean**2
    return DESMOND_WEEKS_MONO + 0.0658 * delta + 0.0857 * skew_delta2


# --------------------------------------------------------------------------------------
# Any size distribution: the same two rules from the distribution's moments.
# --------------------------------------------------------------------------------------

def santos_phi_j_moments(
    m1: np.ndarray | float, m2: np.ndarray | float, m3: np.ndarray | float,
    phi_mono: float = 0.64,
) -> np.ndarray:
    """phi_J of any size distribution by the Santos et al. (2014) rule, from M_1..M_3.

    phi_J = phi_J1 / (phi_J1 + beta (1 - phi_J1)), beta = M_2^2/(M_1 M_3) (module
    docstring); the raw moments may be in any unit. Dimensionless.

    Raises:
        ValueError: phi_mono outside (0, 1) or non-positive moments.
    """
    if not (0.0 < phi_mono < 1.0):
        raise ValueError(f"phi_mono={phi_mono!r}: must lie in (0, 1)")
    m1, m2, m3 = (np.asarray(m, dtype=float) for m in (m1, m2, m3))
    if not (np.all(m1 > 0) and np.all(m2 > 0) and np.all(m3 > 0)):
        raise ValueError("santos_phi_j_moments: moments must be > 0")
    beta = m2**2 / (m1 * m3)
    return phi_mono / (phi_mono + beta * (1.0 - phi_mono))


def desmond_weeks_phi_rcp_stats(
    delta: np.ndarray | float, skewness: np.ndarray | float
) -> np.ndarray:
    """phi_RCP = 0.634 + 0.0658 delta + 0.0857 S delta^2 (Desmond & Weeks 2014).

    Args:
        delta: polydispersity s.d./mean (of radii or diameters: the same number), >= 0.
        skewness: S of the same distribution.

    Returns dimensionless phi_RCP. The fit was made for delta up to about 0.3 and
    |S| up to about 2-3; beyond that it is an extrapolation.

    Raises:
        ValueError: a negative or non-finite delta.
    """
    delta = np.asarray(delta, dtype=float)
    skewness = np.asarray(skewness, dtype=float)
    if not np.all(np.isfinite(delta) & (delta >= 0)):
        raise ValueError("desmond_weeks_phi_rcp_stats: delta must be finite and >= 0")
    return DESMOND_WEEKS_MONO + 0.0658 * delta + 0.0857 * skewness * delta**2


def rules_for_distribution(
    family: str, polydispersity: np.ndarray | float, phi_mono: float = 0.64
) -> tuple[np.ndarray, np.ndarray]:
    """(Santos phi_J, Desmond-Weeks phi_RCP) of a family of ``theory.distributions``.

    From the family's exact moments and skewness at each delta (mean 1). Both are
    dimensionless, with the shape of ``polydispersity``.

    Raises:
        ValueError: as ``distributions.check_family`` or the rules.
    """
    from . import distributions

    deltas = np.asarray(polydispersity, dtype=float)
    flat = deltas.reshape(-1)
    m = np.array([distributions.moments(family, v) for v in flat]).reshape(-1, 3)
    s = np.array([distributions.skewness(family, v) for v in flat])
    santos = santos_phi_j_moments(m[:, 0], m[:, 1], m[:, 2], phi_mono)
    dw = desmond_weeks_phi_rcp_stats(flat, s)
    return santos.reshape(deltas.shape), dw.reshape(deltas.shape)
