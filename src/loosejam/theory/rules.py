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
