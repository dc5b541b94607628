"""Shared synthetic systems for the DEM tests."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.dem import State, random_state


def binary(n: int, ratio: float = 0.714) -> np.ndarray:
    """Diameters: first half 1, second half ``ratio``."""
    return np.r_[np.ones(n // 2), np.full(n - n // 2, ratio)]


def polydisperse(n: int, rng: np.random.Generator, lo: float = 0.2) -> np.ndarray:
    """Uniform diameters in [lo, 1], largest exactly 1."""
    d = rng.uniform(lo, 1.0, n)
    d[0] = 1.0
    return d


def fcc(cells: int, a: float) -> tuple[np.ndarray, float]:
    """FCC lattice of cells^3 conventional cells with lattice constant a."""
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    g = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = (g[:, None, :] + basis[None, :, :]).reshape(-1, 3) * a
    return x, cells * a


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def small_binary() -> State:
    return random_state(binary(200), 0.62, 7)
