"""Species counts of a binary packing: the one rounding rule of loosejam.

n_small = floor(X_s N + 1/2) (round half up, at most N), n_large = N - n_small.
A composition is *mono-equivalent* when n_small = 0, n_large = 0 or R_r = 1: every
sphere then has one diameter (the box scale does not matter), so the pipeline
simulates it once per seed and its Delta is 0 by definition. The jamming layer
(``loosejam.jamming.packing``) and the valley verdict (``loosejam.analysis.valley``)
both count with these functions. Dimensionless; numpy arrays or scalars.
"""

from __future__ import annotations

import numpy as np


def small_count(n_particles, x_small):
    """Number of small spheres, floor(X_s N + 1/2) capped at N (int or int array)."""
    n = np.asarray(n_particles)
    count = np.minimum(n, np.floor(np.asarray(x_small, dtype=np.float64) * n + 0.5))
    return count.astype(np.int64) if count.ndim else int(count)


def is_mono_equivalent(n_particles, size_ratio, x_small):
    """True where the composition has one diameter: R_r = 1, no small or no large sphere."""
    n_small = small_count(n_particles, x_small)
    return (np.asarray(size_ratio) == 1.0) | (n_small == 0) | (n_small == np.asarray(n_particles))
