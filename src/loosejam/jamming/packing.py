"""Composition and random initial state of one packing: binary, discrete or continuous.

Rounding (``loosejam.analysis.composition``, its one place): the number of small
spheres is n_small = floor(X_s N + 1/2) (round half up), n_large = N - n_small. So X_s = 1e-4
at N = 5000 gives exactly one small sphere, and X_s = 1e-5 gives none (mono).

A packing is *mono-equivalent* when n_small = 0, n_large = 0 or R_r = 1: all spheres
then have one diameter, d = 1 (the box scale does not matter), and the pipeline
simulates it once per seed.

Any size distribution (``diameters_for``): a continuous family of
``loosejam.theory.distributions`` (log-normal, Gamma, uniform, d^-3 power law; mean
diameter 1, polydispersity delta = s.d./mean) or a discrete mixture (diameters and
number fractions). Sizes are placed at quantiles by default: sphere i gets
d_i = Q((i + 1/2)/N), Q the inverse cumulative distribution, then all are scaled to
mean 1. Why quantiles and not random draws: the size set is then the family's best
N-point approximation for every seed, so the seed-to-seed scatter of phi_J comes
from the positions only (random draws add the scatter of the sample's delta, ~delta
/ sqrt(2N) relative, and of its largest spheres, which set the tails); and, because
the positions are the same first draw of the seed for every size set, phi_J(delta) -
phi_J(0) of one seed is a paired difference. The price is a truncation: the tails
beyond the 1/(2N) quantiles are missing, so the realised delta is slightly below
the asked one (log-normal delta = 0.3 realises 0.2996 at N = 1000, 0.2999 at N = 5000); jam_dataset
stores the realised delta and skewness. ``placement="random"`` draws them from the
seed instead (a stream independent of the positions). A discrete mixture gets
n_i = x_i N spheres rounded by largest remainders (ties to the first species).

Supported size spread: d_max <= ``MAX_DMAX_OVER_MEAN`` = 3.5 mean diameters. The
cell list's cells are max(d) + skin wide, so the candidates a list build scans grow
like (d_max + skin)^3 per particle, while the per-step force loop runs over the Verlet
list, which does not grow (the measured costs: docs/jamming.md, "Measurements behind
the code's choices"). Small spheres cost nothing extra, so d_min has no bound.
Log-normal sizes pass up to delta = 0.35 at N = 5000 (0.3 at N = 20000), Gamma up to
0.4, uniform and the power law up to 0.5. The box must also exceed twice d_max up to
phi = 0.74 (minimum image). Beyond either, ``check_sizes`` raises ValueError before
any work.

Units: lengths in d_l = 1 (binary) or the mean diameter (distributions); small
diameter R_r.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis.composition import is_mono_equivalent, small_count
from ..dem import State, random_state
from ..theory import distributions

#: Largest d_max/<d> accepted: it sets the cell width (log-normal delta = 0.3 at
#: N = 5000 has 2.85).
MAX_DMAX_OVER_MEAN = 3.5
#: Densest packing fraction at which the box must still hold 2 d_max.
PHI_BOX_CHECK = 0.74
PLACEMENTS = ("quantile", "random")


@dataclass(frozen=True)
class Composition:
    """Numbers and sizes of the two species of one packing.

    Attributes: n_particles N >= 2, size_ratio R_r in (0, 1], x_small X_s in [0, 1],
    n_small, n_large (from the rounding of the module docstring).
    """

    n_particles: int
    size_ratio: float
    x_small: float
    n_small: int
    n_large: int

    @property
    def is_mono(self) -> bool:
        """True when every sphere has the same diameter."""
        return bool(is_mono_equivalent(self.n_particles, self.size_ratio, self.x_small))

    def diameters(self) -> np.ndarray:
        """Diameters (N,): the first n_small are R_r, the rest 1 (all 1 if mono)."""
        d = np.ones(self.n_particles)
        if not self.is_mono:
            d[: self.n_small] = self.size_ratio
        return d


def composition(n_particles: int, size_ratio: float, x_small: float) -> Composition:
    """Validate (N, R_r, X_s) and round X_s N to a number of small spheres.

    Raises:
        ValueError: N < 2 or not an integer, R_r outside (0, 1], X_s outside [0, 1]
            (each message names the value).
    """
    if isinstance(n_particles, bool) or int(n_particles) != n_particles or n_particles < 2:
        raise ValueError(f"n_particles={n_particles!r}: must be an integer >= 2")
    if not (math.isfinite(size_ratio) and 0.0 < size_ratio <= 1.0):
        raise ValueError(f"size_ratio={size_ratio!r}: R_r must lie in (0, 1]")
    if not (math.isfinite(x_small) and 0.0 <= x_small <= 1.0):
        raise ValueError(f"x_small={x_small!r}: X_s must lie in [0, 1]")
    n = int(n_particles)
    n_small = small_count(n, x_small)
    return Composition(n, float(size_ratio), float(x_small), n_small, n - n_small)


def initial_state(
    comp: Composition, seed: int, phi: float, diameters: np.ndarray | None = None
) -> State:
    """Uniformly random positions at packing fraction ``phi`` (an infinitely fast quench).

    The positions are the first draw of ``numpy.random.default_rng(seed)``
    (``rng.random((N, 3)) * L``), so the same seed gives the same start for every
    composition. ``diameters`` (N,), e.g. from ``diameters_for``, replaces the
    composition's two sizes. Raises ValueError for phi outside (0, 1), a negative
    seed, or diameters of another length than N.
    """
    if not (0.0 < phi < 1.0):
        raise ValueError(f"phi={phi!r}: must lie in (0, 1)")
    if int(seed) != seed or seed < 0:
        raise ValueError(f"seed={seed!r}: must be an integer >= 0")
    if diameters is None:
        diameters = comp.diameters()
    elif np.shape(diameters) != (comp.n_particles,):
        raise ValueError(f"diameters: shape {np.shape(diameters)}, need ({comp.n_particles},)")
    return random_state(diameters, phi, int(seed))


def check_sizes(diameters: np.ndarray) -> np.ndarray:
    """Check that the engine supports this size set; return it as a float array.

    Raises:
        ValueError: a non-positive or non-finite diameter, d_max/<d> above
            ``MAX_DMAX_OVER_MEAN``, or a box at phi = 0.74 not larger than 2 d_max (too
            few spheres for the spread; each message names the numbers).
    """
    d = np.asarray(diameters, dtype=float).reshape(-1)
    if d.size < 2 or not np.all(np.isfinite(d) & (d > 0.0)):
        raise ValueError("diameters: need at least 2, each finite and > 0")
    spread = float(d.max() / d.mean())
    if spread > MAX_DMAX_OVER_MEAN:
        raise ValueError(f"size spread d_max/<d> = {spread:.3g} exceeds the supported "
                         f"{MAX_DMAX_OVER_MEAN:g} (the cell list's cells are max(d) wide)")
    side = (math.pi / 6.0 * float(np.sum(d**3)) / PHI_BOX_CHECK) ** (1.0 / 3.0)
    if side <= 2.0 * float(d.max()):
        raise ValueError(f"N = {d.size} spheres with d_max/<d> = {spread:.3g}: the box "
                         f"side {side:.3g} at phi = {PHI_BOX_CHECK} must exceed 2 d_max; "
                         "use more spheres or a narrower distribution")
    return d


def discrete_counts(fractions: np.ndarray, n_particles: int) -> np.ndarray:
    """Numbers n_i of spheres of each species: x_i N rounded by largest remainders.

    sum n_i = N exactly; ties of the remainders go to the earlier species.
    """
    exact = np.asarray(fractions, dtype=float) * n_particles
    counts = np.floor(exact).astype(np.int64)
    left = int(n_particles - counts.sum())
    order = np.argsort(-(exact - counts), kind="stable")
    counts[order[:left]] += 1
    return counts


def diameters_for(
    n: int,
    seed: int,
    distribution: str | None = None,
    polydispersity: float | None = None,
    diameters=None,
    fractions=None,
    placement: str = "quantile",
) -> np.ndarray:
    """The N diameters of a packing from a size distribution (the module docstring).

    Either ``distribution`` (a family of ``loosejam.theory.distributions``) with
    ``polydispersity`` delta >= 0, or ``diameters`` with number ``fractions`` (a
    discrete mixture, e.g. the CLI's ``--diameters 1,0.9,0.8 --fractions 0.5,0.3,0.2``).

    Args:
        n: number of spheres N >= 2.
        seed: the packing's seed (>= 0); used by ``placement="random"`` only
            (``numpy.random.default_rng((seed, 1))``, independent of the positions).
        placement: ``quantile`` (default: d_i = Q((i + 1/2)/N)) or ``random``.

    Returns:
        Diameters (N,), sorted ascending for quantiles, scaled to mean 1 (the discrete
        mixture keeps its own unit).

    Raises:
        ValueError: both or neither kind of specification, a bad family or delta
            (``distributions.check_family``), a bad mixture, or a size set the engine
            does not support (``check_sizes``).
    """

    if isinstance(n, bool) or int(n) != n or n < 2:
        raise ValueError(f"n={n!r}: must be an integer >= 2")
    if int(seed) != seed or seed < 0:
        raise ValueError(f"seed={seed!r}: must be an integer >= 0")
    if placement not in PLACEMENTS:
        raise ValueError(f"placement={placement!r}: must be one of {PLACEMENTS}")
    n = int(n)
    continuous = distribution is not None or polydispersity is not None
    discrete = diameters is not None or fractions is not None
    if continuous == discrete:
        raise ValueError("give either distribution and polydispersity, or diameters and "
                         "fractions")
    if continuous:
        if distribution is None or polydispersity is None:
            raise ValueError("distribution and polydispersity go together")
        delta = distributions.check_family(distribution, polydispersity)
        if placement == "quantile":
            q = (np.arange(n) + 0.5) / n
        else:
            q = np.random.default_rng((int(seed), 1)).random(n)
            q = np.clip(q, 0.5 / n, 1.0 - 0.5 / n)  # the same tails as the quantiles
        d = distributions.quantile(distribution, delta, q)
        d = d / d.mean()
    else:
        if diameters is None or fractions is None:
            raise ValueError("diameters and fractions go together")
        sizes, x = distributions.mixture_species(diameters, fractions)
        counts = discrete_counts(x, n)
        d = np.repeat(sizes, counts)
        if placement == "random":
            d = np.random.default_rng((int(seed), 1)).permutation(d)
    return check_sizes(d)


def set_phi(state: State, phi: float) -> None:
    """Scale all diameters in place so that the packing fraction becomes ``phi``."""
    state.scale_diameters((phi / state.phi) ** (1.0 / 3.0))
