"""Synthetic systems with known answers: FCC and HCP crystals and the ideal gas.

Like freud's ``freud.data``, these live in the package so that every test (analysis,
engine, protocols) builds its reference systems the same way. Lengths are in units
of d_l; a crystal with ``nn_distance = 1`` and unit diameters is touching
(Z = 12, phi = pi / sqrt(18) = 0.7405) only up to rounding: h = 1 - r/sigma is
+-1e-16 pair by pair, so whether it "overlaps" is noise. Scale the diameters by
(1 + 1e-6) for 12 clean contacts per particle, or by (1 - 1e-6) for none.

Every function returns ``(positions, box)``: positions (N, 3) float64 wrapped into
[0, L), box a float64 array of 3 edge lengths (orthorhombic, periodic).
"""

from __future__ import annotations

import numpy as np

from ._checks import as_box, as_count

FCC_DENSITY_AT_TOUCHING = np.pi / np.sqrt(18.0)


def _cells(n_cells, name: str = "n_cells") -> np.ndarray:
    arr = np.asarray(n_cells)
    if arr.ndim == 0:
        arr = np.full(3, arr)
    if arr.shape != (3,) or not np.issubdtype(arr.dtype, np.integer) or np.any(arr < 1):
        raise ValueError(
            f"{name} must be a positive integer or 3 positive integers, got {n_cells!r}"
        )
    return arr.astype(np.int64)


def _replicate(basis: np.ndarray, cell: np.ndarray, n_cells: np.ndarray) -> np.ndarray:
    grid = np.stack(np.meshgrid(*(np.arange(k) for k in n_cells), indexing="ij"), axis=-1).reshape(
        -1, 3
    )
    positions = (grid[:, None, :] + basis[None, :, :]) * cell
    return positions.reshape(-1, 3)


def _check_nn(nn_distance: float) -> float:
    if not (np.isfinite(nn_distance) and nn_distance > 0.0):
        raise ValueError(f"nn_distance must be positive and finite, got {nn_distance!r}")
    return float(nn_distance)


def fcc(n_cells=3, nn_distance: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Face-centred cubic crystal of n_x n_y n_z conventional cells (4 particles each).

    Cubic cell side a = sqrt(2) * nn_distance; shells at nn_distance * (1, sqrt 2,
    sqrt 3, 2) hold (12, 6, 24, 12) neighbours. Raises ValueError on bad arguments.
    """
    n_cells = _cells(n_cells)
    a = np.sqrt(2.0) * _check_nn(nn_distance)
    basis = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]])
    cell = np.full(3, a)
    return _replicate(basis, cell, n_cells), cell * n_cells


def hcp(n_cells=(4, 2, 2), nn_distance: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Hexagonal close-packed crystal in an orthorhombic periodic box (ABAB stacking).

    Orthorhombic cell (a, sqrt(3) a, c) with a = nn_distance and the ideal
    c = sqrt(8/3) a, 4 particles per cell (two per close-packed layer). Every particle
    has 12 neighbours at nn_distance (6 in plane, 3 above, 3 below). The default
    (4, 2, 2) cells give a near-cubic box (4, 3.46, 3.27) a with 64 particles.
    Raises ValueError on bad arguments.
    """
    n_cells = _cells(n_cells)
    a = _check_nn(nn_distance)
    cell = np.array([a, np.sqrt(3.0) * a, np.sqrt(8.0 / 3.0) * a])
    basis = np.array(
        [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.5, 1.0 / 6.0, 0.5],
            [0.0, 2.0 / 3.0, 0.5],
        ]
    )
    return _replicate(basis, cell, n_cells), cell * n_cells


def ideal_gas(n: int, box, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``n`` independent uniform points in the periodic box (the ideal gas, g(r) = 1).

    ``rng`` is a numpy Generator (pass ``np.random.default_rng(seed)``); ``box`` a
    length or 3 lengths. Raises ValueError if ``n`` < 1, ``box`` is bad, or ``rng`` is
    not a Generator.
    """
    n = as_count(n, "n", minimum=1)
    box = as_box(box)
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    return rng.uniform(0.0, 1.0, size=(n, 3)) * box, box
