"""Continuous size distributions: moments, skewness, density and quantiles.

Every family is number-weighted, scaled to mean diameter <d> = 1, and labelled by
its polydispersity delta = s.d./mean of the diameter (delta = 0 is the mono packing
for every family). Because the mean is 1, the first three raw moments are

    M_1 = 1,  M_2 = 1 + delta^2,  M_3 = 1 + 3 delta^2 + S delta^3,

with S the skewness, so a family is fixed by S(delta). Parametrisations:

* ``lognormal``: ln d ~ Normal(mu, s^2), s^2 = ln(1 + delta^2), mu = -s^2/2;
  M_k = (1 + delta^2)^(k(k-1)/2), S = delta^3 + 3 delta. Any delta >= 0.
* ``gamma``: p(d) = d^(k-1) e^(-d/theta) / (Gamma(k) theta^k), shape k = 1/delta^2,
  scale theta = delta^2; M_3 = (1 + delta^2)(1 + 2 delta^2), S = 2 delta. Any
  delta >= 0 (for delta > 1 the density diverges at d -> 0, still integrable).
* ``uniform``: flat on [1 - sqrt(3) delta, 1 + sqrt(3) delta]; S = 0;
  0 <= delta <= 1/sqrt(3) (the lower end reaches d = 0 there).
* ``powerlaw``: p(d) = A d^-3 on [d_min, d_max], zero outside (the truncated power
  law of the swap-Monte-Carlo literature, Ninarello, Berthier & Coslovich, PRX 7,
  021039 (2017)). The truncation is the whole definition: the exponent stays -3, the
  ratio r = d_max/d_min = e^u is chosen so that the polydispersity is delta, and the
  scale so that the mean is 1. With x = u/2 this gives delta^2 = x coth(x) - 1,
  M_3 = cosh^2(x), d_min = (1 + e^-u)/2, d_max = d_min e^u; every delta >= 0 is
  reached (delta^2 ~ u/2 - 1 at large u).

Everything here is closed form except the inversion delta -> u of the power law (a
bracketed root of a monotone function). Near delta = 0 the cancellations are done by
series, so delta = 1e-8 is exact to round-off. Units: diameters in units of the mean.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import optimize, special

FAMILIES: tuple[str, ...] = ("lognormal", "gamma", "uniform", "powerlaw")
#: Largest polydispersity of the uniform family (its lower end reaches d = 0).
UNIFORM_DELTA_MAX = 1.0 / math.sqrt(3.0)

# x coth x - 1 = sum_{n>=1} c_n x^(2n), c_n = 2^(2n) B_(2n)/(2n)!; sinh^2 x =
# sum_{n>=1} s_n x^(2n), s_n = 2^(2n)/(2 (2n)!). Below x = 0.5 fourteen terms leave
# a relative error < 1e-18 (the terms fall like (x/pi)^(2n)).
_SERIES_X = 0.5
_N_TERMS = 14
_BERNOULLI = special.bernoulli(2 * _N_TERMS)
_COTH_SERIES = np.array([2.0 ** (2 * n) * _BERNOULLI[2 * n] / math.factorial(2 * n)
                         for n in range(1, _N_TERMS + 1)])
_SINH2_SERIES = np.array([2.0 ** (2 * n) / (2.0 * math.factorial(2 * n))
                          for n in range(1, _N_TERMS + 1)])


def check_family(family: str, polydispersity: float) -> float:
    """Validate (family, delta); return delta as a float.

    Raises:
        ValueError: an unknown family, a non-finite or negative delta, or a uniform
            delta above 1/sqrt(3) (each message names the value and the range).
    """
    if family not in FAMILIES:
        raise ValueError(f"family={family!r}: must be one of {FAMILIES}")
    delta = float(polydispersity)
    if not (math.isfinite(delta) and delta >= 0.0):
        raise ValueError(f"polydispersity={polydispersity!r}: must be a finite number >= 0")
    if family == "uniform" and delta > UNIFORM_DELTA_MAX * (1.0 + 1e-15):
        raise ValueError(f"polydispersity={delta!r}: the uniform family needs "
                         f"delta <= 1/sqrt(3) = {UNIFORM_DELTA_MAX:.6f}")
    return delta


def _xcothx_minus_1(x: float) -> float:
    if x < _SERIES_X:
        return float(np.polynomial.polynomial.polyval(x * x, np.r_[0.0, _COTH_SERIES]))
    return x / math.tanh(x) - 1.0


def _powerlaw_half_log_ratio(delta: float) -> float:
    """x = ln(d_max/d_min)/2 of the d^-3 law with polydispersity delta (delta > 0)."""
    target = delta * delta
    # x coth x - 1 >= x - 1, so x <= delta^2 + 1 brackets the root.
    hi = target + 1.0
    lo = 0.0
    return float(optimize.brentq(lambda x: _xcothx_minus_1(x) - target, lo, hi,
                                 xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=500))


def skewness(family: str, polydispersity: float) -> float:
    """Skewness S = <(d - <d>)^3>/sigma^3 of the family at polydispersity delta.

    Dimensionless; S = 0 at delta = 0 by continuity. Raises ValueError as
    ``check_family``.
    """
    delta = check_family(family, polydispersity)
    if family == "lognormal":
        return delta**3 + 3.0 * delta
    if family == "gamma":
        return 2.0 * delta
    if family == "uniform" or delta == 0.0:
        return 0.0
    x = _powerlaw_half_log_ratio(delta)
    if x < _SERIES_X:
        # sinh^2 x - 3 (x coth x - 1): the x^2 terms cancel exactly.
        third = float(np.polynomial.polynomial.polyval(
            x * x, np.r_[0.0, _SINH2_SERIES - 3.0 * _COTH_SERIES]))
    else:
        third = math.sinh(x) ** 2 - 3.0 * _xcothx_minus_1(x)
    return third / delta**3


def moments(family: str, polydispersity: float) -> tuple[float, float, float]:
    """Raw moments (M_1, M_2, M_3) of the family with mean 1 and polydispersity delta.

    M_1 = 1, M_2 = 1 + delta^2, M_3 = 1 + 3 delta^2 + S delta^3 (module docstring).
    Units: diameters in units of the mean. Raises ValueError as ``check_family``.
    """
    delta = check_family(family, polydispersity)
    if family == "lognormal":
        m3 = (1.0 + delta**2) ** 3
    elif family == "gamma":
        m3 = (1.0 + delta**2) * (1.0 + 2.0 * delta**2)
    elif family == "uniform" or delta == 0.0:
        m3 = 1.0 + 3.0 * delta**2
    else:
        m3 = math.cosh(_powerlaw_half_log_ratio(delta)) ** 2
    return 1.0, 1.0 + delta**2, m3


def support(family: str, polydispersity: float) -> tuple[float, float]:
    """The interval (d_min, d_max) holding the family's density (inf where unbounded).

    Raises ValueError as ``check_family``.
    """
    delta = check_family(family, polydispersity)
    if delta == 0.0:
        return 1.0, 1.0
    if family in ("lognormal", "gamma"):
        return 0.0, math.inf
    if family == "uniform":
        return max(0.0, 1.0 - math.sqrt(3.0) * delta), 1.0 + math.sqrt(3.0) * delta
    u = 2.0 * _powerlaw_half_log_ratio(delta)
    d_min = 0.5 * (1.0 + math.exp(-u))
    return d_min, d_min * math.exp(u)


def pdf(family: str, polydispersity: float, d: np.ndarray | float) -> np.ndarray:
    """Number density p(d) of the family (integrates to 1 over d). Units: 1/<d>.

    Raises ValueError as ``check_family`` and for delta = 0 (a delta function).
    """
    delta = check_family(family, polydispersity)
    if delta == 0.0:
        raise ValueError("polydispersity=0: the mono distribution has no density")
    d = np.asarray(d, dtype=float)
    lo, hi = support(family, delta)
    inside = (d > lo) & (d < hi)
    safe = np.where(inside, d, 1.0)
    if family == "lognormal":
        s2 = math.log1p(delta**2)
        z = (np.log(safe) + 0.5 * s2) / math.sqrt(s2)
        p = np.exp(-0.5 * z * z) / (safe * math.sqrt(2.0 * math.pi * s2))
    elif family == "gamma":
        k, theta = 1.0 / delta**2, delta**2
        p = np.exp((k - 1.0) * np.log(safe) - safe / theta - special.gammaln(k)
                   - k * math.log(theta))
    elif family == "uniform":
        p = np.full_like(safe, 1.0 / (hi - lo))
    else:
        p = 2.0 / (lo**-2 - hi**-2) * safe**-3
    return np.where(inside, p, 0.0)


def quantile(family: str, polydispersity: float, q: np.ndarray | float) -> np.ndarray:
    """Inverse cumulative distribution d(q) of the family, q in (0, 1).

    Units: diameters in units of the mean. Closed forms: lognormal
    exp(mu + s Phi^-1(q)), gamma theta P^-1(k, q) (regularised incomplete gamma),
    uniform linear, power law (d_min^-2 - q (d_min^-2 - d_max^-2))^(-1/2).

    Raises:
        ValueError: as ``check_family``, or some q outside (0, 1).
    """
    delta = check_family(family, polydispersity)
    q = np.asarray(q, dtype=float)
    if not np.all((q > 0.0) & (q < 1.0)):
        raise ValueError("quantile: every q must lie in (0, 1)")
    if delta == 0.0:
        return np.ones_like(q)
    if family == "lognormal":
        s2 = math.log1p(delta**2)
        return np.exp(-0.5 * s2 + math.sqrt(s2) * special.ndtri(q))
    if family == "gamma":
        return delta**2 * special.gammaincinv(1.0 / delta**2, q)
    lo, hi = support(family, delta)
    if family == "uniform":
        return lo + q * (hi - lo)
    return (lo**-2 - q * (lo**-2 - hi**-2)) ** -0.5


#: relative tolerance on sum(fractions) = 1
FRACTION_SUM_TOL = 1e-9


def mixture_species(
    diameters: Sequence[float] | np.ndarray, fractions: Sequence[float] | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Validate a discrete mixture; return (d, x) as float arrays, x summing to 1.

    Args:
        diameters: d_i > 0, one per species (any unit; repeats allowed).
        fractions: number fractions x_i >= 0, summing to 1 within 1e-9 (then
            renormalised to sum exactly 1).

    Raises:
        ValueError: different lengths, no species, a non-finite or non-positive
            diameter, a negative fraction, or a sum away from 1 (names the value).
    """
    d = np.asarray(diameters, dtype=float).reshape(-1)
    x = np.asarray(fractions, dtype=float).reshape(-1)
    if d.size == 0 or d.shape != x.shape:
        raise ValueError(f"diameters ({d.size}) and fractions ({x.size}) must be non-empty "
                         "and of the same length")
    if not np.all(np.isfinite(d) & (d > 0.0)):
        raise ValueError(f"diameters={d.tolist()}: each must be finite and > 0")
    if not np.all(np.isfinite(x) & (x >= 0.0)):
        raise ValueError(f"fractions={x.tolist()}: each must be finite and >= 0")
    total = float(x.sum())
    if abs(total - 1.0) > FRACTION_SUM_TOL:
        raise ValueError(f"fractions sum to {total!r}: number fractions must sum to 1")
    return d, x / total


def size_statistics(
    diameters: np.ndarray, fractions: np.ndarray | None = None
) -> tuple[float, float, float]:
    """(mean, delta, S) of a number distribution of diameters: mean, s.d./mean, skewness.

    Args:
        diameters: d_i > 0 (any unit), e.g. one per sphere of a packing.
        fractions: number weights x_i (summing to 1); None weighs every d_i equally.

    Central moments are summed about the mean (no raw-moment cancellation), so a
    nearly mono set gives delta and S to round-off. S = 0 where delta = 0. Dimensionless
    apart from the mean (units of d).

    Raises:
        ValueError: no diameters, a non-positive one, or weights of another length,
            negative, or not summing to 1 within 1e-9.
    """
    d = np.asarray(diameters, dtype=float).reshape(-1)
    x = np.full(d.size, 1.0 / max(d.size, 1)) if fractions is None else (
        np.asarray(fractions, dtype=float).reshape(-1))
    if d.size == 0 or x.shape != d.shape:
        raise ValueError("size_statistics: need as many weights as diameters (at least 1)")
    if not np.all(np.isfinite(d) & (d > 0)) or not np.all(np.isfinite(x) & (x >= 0)):
        raise ValueError("size_statistics: diameters must be > 0 and weights >= 0")
    if abs(float(x.sum()) - 1.0) > 1e-9:
        raise ValueError(f"size_statistics: weights sum to {float(x.sum())!r}, not 1")
    mean = float(x @ d)
    c = d - mean
    var = float(x @ c**2)
    if var <= (1e-15 * mean) ** 2:
        return mean, 0.0, 0.0
    sd = math.sqrt(var)
    return mean, sd / mean, float(x @ c**3) / sd**3
