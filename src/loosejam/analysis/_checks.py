"""Argument checks shared by the analysis modules (validation at the edge).

Every public function of ``loosejam.analysis`` takes its pairs, boxes and label arrays
through these helpers, so that a bad argument fails with a ValueError that names it
and shows the offending value, instead of a broadcasting error deep in numpy.
"""

from __future__ import annotations

import numpy as np

# Boxes and positions are checked by the engine's own helpers, the one definition
# (analysis may import dem, never the other way).
from ..dem.state import as_box, as_positions

__all__ = ["as_box", "as_count", "as_labels", "as_mask", "as_pairs", "as_positions",
           "as_separations"]


def as_count(n, name: str, minimum: int = 0) -> int:
    """Return ``n`` as an int >= ``minimum``; ValueError naming ``name`` otherwise."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {n!r}")
    return int(n)


def as_pairs(i, j, n_particles: int) -> tuple[np.ndarray, np.ndarray]:
    """Return pair index arrays as int64, checking 0 <= i < j < n_particles.

    Raises ValueError naming ``i``/``j`` if the shapes differ, the arrays are not 1-D
    integers, or a pair is out of range or not ordered i < j (the engine's convention:
    each unordered pair appears exactly once).
    """
    n_particles = as_count(n_particles, "n_particles")
    i_arr = np.asarray(i)
    j_arr = np.asarray(j)
    if i_arr.ndim != 1 or j_arr.shape != i_arr.shape:
        raise ValueError(
            f"i and j must be 1-D arrays of equal length, got shapes {i_arr.shape}, {j_arr.shape}"
        )
    if i_arr.size == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    if not (np.issubdtype(i_arr.dtype, np.integer) and np.issubdtype(j_arr.dtype, np.integer)):
        raise ValueError(f"i and j must be integer arrays, got {i_arr.dtype}, {j_arr.dtype}")
    i_arr = i_arr.astype(np.int64)
    j_arr = j_arr.astype(np.int64)
    if i_arr.min() < 0 or j_arr.max() >= n_particles:
        raise ValueError(f"pair indices must lie in [0, n_particles={n_particles})")
    if np.any(i_arr >= j_arr):
        raise ValueError("pairs must be ordered with i < j (each pair once)")
    return i_arr, j_arr


def as_separations(rij, n_pairs: int) -> np.ndarray:
    """Return separation vectors as float64 (M, 3); ValueError naming ``rij`` otherwise."""
    arr = np.asarray(rij, dtype=np.float64)
    if n_pairs == 0 and arr.size == 0:
        return np.zeros((0, 3))
    if arr.shape != (n_pairs, 3):
        raise ValueError(f"rij must have shape ({n_pairs}, 3) to match i and j, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("rij must be finite")
    return arr


def as_mask(mask, n_particles: int | None, name: str) -> np.ndarray:
    """Return a boolean per-particle mask of length ``n_particles`` (any length if None).

    Raises ValueError naming ``name`` if it is not a 1-D boolean array of that length.
    """
    arr = np.asarray(mask)
    if n_particles is None and arr.ndim == 1:
        n_particles = arr.shape[0]
    if arr.shape != (n_particles,) or arr.dtype != np.bool_:
        raise ValueError(
            f"{name} must be a boolean array of shape ({n_particles},), "
            f"got {arr.dtype} with shape {arr.shape}"
        )
    return arr


def as_labels(labels, n_particles: int, name: str = "species") -> np.ndarray:
    """Return non-negative integer labels of length ``n_particles``; ValueError otherwise."""
    arr = np.asarray(labels)
    if arr.shape != (n_particles,):
        raise ValueError(f"{name} must have shape ({n_particles},), got {arr.shape}")
    if arr.size and (not np.issubdtype(arr.dtype, np.integer) or arr.min() < 0):
        raise ValueError(f"{name} must hold non-negative integer labels")
    return arr.astype(np.int64)
