"""Slow, obviously correct numpy twins of the DEM kernels (brute-force O(N^2) pairs)."""

from __future__ import annotations

import numpy as np


def min_image(dx: np.ndarray, box: np.ndarray) -> np.ndarray:
    """Minimum-image separation vectors."""
    return dx - box * np.rint(dx / box)


def all_pairs(x: np.ndarray, box: np.ndarray):
    """Every pair i < j with its minimum-image separation x_j - x_i and distance."""
    n = x.shape[0]
    i, j = np.triu_indices(n, k=1)
    rij = min_image(x[j] - x[i], box)
    return i, j, rij, np.sqrt(np.sum(rij**2, axis=1))


def pairs_within(x, box, cutoff):
    """Pairs (i, j), i < j, with r < cutoff, sorted by (i, j)."""
    i, j, rij, r = all_pairs(np.asarray(x, float), np.asarray(box, float))
    keep = r < cutoff
    return i[keep], j[keep], rij[keep]


def contacts(x, d, box, tolerance=0.0):
    """Pairs (i, j), i < j, with r < sigma_ij (1 + tolerance)."""
    i, j, _, r = all_pairs(np.asarray(x, float), np.asarray(box, float))
    sig = 0.5 * (d[i] + d[j])
    keep = r < sig * (1.0 + tolerance)
    return i[keep], j[keep]


def verlet_pairs(x, d, box, skin):
    """Pairs with r < sigma_ij + skin (the Verlet list's content)."""
    i, j, _, r = all_pairs(np.asarray(x, float), np.asarray(box, float))
    keep = r < 0.5 * (d[i] + d[j]) + skin
    return i[keep], j[keep]


def evaluate(x, d, box, law="hertz", eps=1.0):
    """Energy, forces (N, 3), stress (3, 3) and contact count of a configuration.

    Hertz V = (2/5) eps h^(5/2), harmonic V = (1/2) eps h^2, h = 1 - r/sigma;
    stress_ab = (1/V) sum F_ij,a r_ij,b with F_ij the (repulsive) force on j.
    """
    x = np.asarray(x, float)
    box = np.asarray(box, float) * np.ones(3)
    i, j, rij, r = all_pairs(x, box)
    sig = 0.5 * (d[i] + d[j])
    keep = r < sig
    i, j, rij, r, sig = i[keep], j[keep], rij[keep], r[keep], sig[keep]
    h = 1.0 - r / sig
    if law == "hertz":
        energy = 0.4 * eps * h**2.5
        fmag = eps / sig * h**1.5
    else:
        energy = 0.5 * eps * h**2
        fmag = eps * h / sig
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = np.where(r[:, None] > 0, rij / r[:, None], 0.0)
    fij = fmag[:, None] * unit
    forces = np.zeros_like(x)
    np.add.at(forces, j, fij)
    np.add.at(forces, i, -fij)
    stress = np.einsum("ka,kb->ab", fij, rij) / np.prod(box)
    return float(np.sum(energy)), forces, stress, int(keep.sum())
