"""Slow, obviously correct twins of the analysis functions (stumpy's tests/naive.py).

Everything here loops over particles or pairs in plain Python/numpy, with the
minimum image written out, so that the vectorised package code can be compared
against it on small systems. None of it imports the engine.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import lpmv


def minimum_image(d: np.ndarray, box: np.ndarray) -> np.ndarray:
    """Nearest periodic image of separation vectors d (any leading shape)."""
    return d - box * np.round(d / box)


def pairs_within(positions, box, cutoff):
    """All pairs i < j with minimum-image distance < cutoff: (i, j, rij = pos_j - pos_i)."""
    positions = np.asarray(positions, dtype=np.float64)
    box = np.broadcast_to(np.asarray(box, dtype=np.float64), (3,))
    i_list, j_list, r_list = [], [], []
    for a in range(positions.shape[0] - 1):
        d = minimum_image(positions[a + 1 :] - positions[a], box)
        k = np.nonzero(np.sqrt(np.sum(d * d, axis=1)) < cutoff)[0]
        i_list.append(np.full(k.size, a, dtype=np.int64))
        j_list.append(a + 1 + k)
        r_list.append(d[k])
    if not i_list:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3))
    return np.concatenate(i_list), np.concatenate(j_list), np.concatenate(r_list)


def contacts(positions, diameters, box):
    """Overlapping pairs i < j (h = 1 - r / sigma_ij > 0) by brute force."""
    diameters = np.asarray(diameters, dtype=np.float64)
    i, j, rij = pairs_within(positions, box, diameters.max())
    r = np.sqrt(np.sum(rij * rij, axis=1))
    keep = r < 0.5 * (diameters[i] + diameters[j])
    return i[keep], j[keep]


def coordination(i, j, n):
    """Contacts per particle by a Python loop."""
    z = [0] * n
    for a, b in zip(i, j, strict=True):
        z[a] += 1
        z[b] += 1
    return np.array(z, dtype=np.int64)


def remove_rattlers(i, j, n, min_contacts=4):
    """Backbone by peeling one under-coordinated particle at a time (the k-core)."""
    neighbours = [set() for _ in range(n)]
    for a, b in zip(i, j, strict=True):
        neighbours[a].add(int(b))
        neighbours[b].add(int(a))
    alive = set(range(n))
    changed = True
    while changed:
        changed = False
        for p in sorted(alive):
            if len(neighbours[p] & alive) < min_contacts:
                alive.discard(p)
                changed = True
                break
    return np.array([p in alive for p in range(n)])


def pair_histogram(positions, box, r_max, bin_width):
    """Ordered pair counts (i != j) in bins [k b, (k + 1) b) below r_max, by a double loop."""
    positions = np.asarray(positions, dtype=np.float64)
    box = np.broadcast_to(np.asarray(box, dtype=np.float64), (3,))
    n_bins = math.floor(r_max / bin_width + 1e-9)
    counts = np.zeros(n_bins, dtype=np.int64)
    for a in range(positions.shape[0]):
        d = minimum_image(positions - positions[a], box)
        r = np.sqrt(np.sum(d * d, axis=1))
        r = np.delete(r, a)
        for value in r:
            k = math.floor(value / bin_width)
            if k < n_bins:
                counts[k] += 1
    return counts


def pair_correlation(positions, box, r_max, bin_width):
    """Paper Eq. (14) from its ordered double sum, exact shells: (centres, g)."""
    positions = np.asarray(positions, dtype=np.float64)
    box = np.broadcast_to(np.asarray(box, dtype=np.float64), (3,))
    n = positions.shape[0]
    ordered = pair_histogram(positions, box, r_max, bin_width)
    lo = bin_width * np.arange(ordered.size)
    hi = lo + bin_width
    shell = 4.0 / 3.0 * np.pi * (hi**3 - lo**3)
    density = n / np.prod(box)
    return 0.5 * (lo + hi), ordered / (n * density * shell)


def ylm(degree, rij):
    """Y_lm(r_hat) from the associated Legendre function, (M, 2l+1), m = -l..l.

    Y_l^m = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m(cos theta) e^{i m phi} for m >= 0
    (P_l^m with the Condon-Shortley phase, as scipy's lpmv), and
    Y_l^{-m} = (-1)^m conj(Y_l^m).
    """
    rij = np.asarray(rij, dtype=np.float64)
    r = np.sqrt(np.sum(rij * rij, axis=1))
    cos_theta = rij[:, 2] / r
    phi = np.arctan2(rij[:, 1], rij[:, 0])
    out = np.zeros((rij.shape[0], 2 * degree + 1), dtype=np.complex128)
    for m in range(degree + 1):
        norm = math.sqrt(
            (2 * degree + 1)
            / (4 * math.pi)
            * math.factorial(degree - m)
            / math.factorial(degree + m)
        )
        y = norm * lpmv(m, degree, cos_theta) * np.exp(1j * m * phi)
        out[:, degree + m] = y
        out[:, degree - m] = (-1) ** m * np.conj(y)
    return out


def global_q(degree, rij):
    """Steinhardt Q_l by explicit sums over bonds and m."""
    y = ylm(degree, rij)
    total = 0.0
    for m in range(2 * degree + 1):
        q = sum(y[:, m]) / y.shape[0]
        total += abs(q) ** 2
    return math.sqrt(4 * math.pi / (2 * degree + 1) * total)
