"""Composition and random initial state of one binary packing.

Rounding (``loosejam.analysis.composition``, its one place): the number of small
spheres is n_small = floor(X_s N + 1/2) (round half up), n_large = N - n_small. So X_s = 1e-4
at N = 5000 gives exactly one small sphere, and X_s = 1e-5 gives none (mono).

A packing is *mono-equivalent* when n_small = 0, n_large = 0 or R_r = 1: all spheres
then have one diameter, d = 1 (the box scale does not matter), and the pipeline
simulates it once per seed.

Units: lengths in d_l = 1; small diameter R_r.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis.composition import is_mono_equivalent, small_count
from ..dem import State, random_state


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


def initial_state(comp: Composition, seed: int, phi: float) -> State:
    """Uniformly random positions at packing fraction ``phi`` (an infinitely fast quench).

    The positions are the first draw of ``numpy.random.default_rng(seed)``
    (``rng.random((N, 3)) * L``), so the same seed gives the same start for every
    composition. Raises ValueError for phi outside (0, 1) or a negative seed.
    """
    if not (0.0 < phi < 1.0):
        raise ValueError(f"phi={phi!r}: must lie in (0, 1)")
    if int(seed) != seed or seed < 0:
        raise ValueError(f"seed={seed!r}: must be an integer >= 0")
    return random_state(comp.diameters(), phi, int(seed))


def set_phi(state: State, phi: float) -> None:
    """Scale all diameters in place so that the packing fraction becomes ``phi``."""
    state.scale_diameters((phi / state.phi) ** (1.0 / 3.0))
