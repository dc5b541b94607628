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


def frictional_run(x, d, box, v, w, *, mu, ratio=2.0 / 7.0, gamma_t=0.0, gamma=0.0,
                   gamma_rot=None, dt, steps, density=False, eps=1.0):
    """Twin of the rigid-body kernel (Hertz + friction + damping), all pairs per step.

    Springs in a dict keyed by (i, j), i < j (i's against j). Returns final x, v, w,
    the contact forces and torques at the end (no damping), the contact virial
    sum F_ij (x) r_ij / V, and the springs.
    """
    x, v, w = (np.array(a, dtype=float) for a in (x, v, w))
    d = np.asarray(d, float)
    box = np.asarray(box, float) * np.ones(3)
    gamma_rot = gamma if gamma_rot is None else gamma_rot
    m = d**3 if density else np.ones_like(d)
    inertia = m * d**2 / 10.0
    springs: dict = {}

    def forces(advance, with_damping):
        f = np.zeros_like(x)
        t = np.zeros_like(x)
        stress = np.zeros((3, 3))
        for i in range(len(d)):
            for j in range(i + 1, len(d)):
                rij = min_image(x[j] - x[i], box)
                r = np.linalg.norm(rij)
                sig = 0.5 * (d[i] + d[j])
                if r >= sig:
                    if advance:
                        springs.pop((i, j), None)
                    continue
                n = rij / r
                delta = sig - r
                h = delta / sig
                fn = eps / sig * h**1.5
                kn = 1.5 * eps / sig**2 * np.sqrt(h)
                ai = (d[i] / 2 - delta / 2) * n
                aj = -(d[j] / 2 - delta / 2) * n
                u = (v[i] + np.cross(w[i], ai)) - (v[j] + np.cross(w[j], aj))
                ut = u - (u @ n) * n
                xi = springs.get((i, j), np.zeros(3))
                if xi @ xi > 0:
                    rot = xi - (xi @ n) * n
                    xi = rot * np.linalg.norm(xi) / np.linalg.norm(rot)
                if advance:
                    xi = xi + ut * dt
                kt = ratio * kn
                ft = -kt * xi - gamma_t * ut
                if np.linalg.norm(ft) > mu * fn:
                    ft = mu * fn * ft / np.linalg.norm(ft)
                    xi = -(ft + gamma_t * ut) / kt
                if advance:
                    springs[(i, j)] = xi
                fij = fn * n - ft  # on j from i
                f[i] -= fij
                f[j] += fij
                t[i] += np.cross(ai, ft)
                t[j] += np.cross(aj, -ft)
                stress += np.outer(fij, rij)
        if with_damping:
            f -= gamma * v
            t -= gamma_rot * w
        return f, t, stress / np.prod(box)

    f, t, _ = forces(False, True)
    for step in range(steps):
        kick = 0.5 * dt if step == 0 else dt
        v += kick * f / m[:, None]
        w += kick * t / inertia[:, None]
        x += dt * v
        f, t, _ = forces(True, True)
    v += 0.5 * dt * f / m[:, None]
    w += 0.5 * dt * t / inertia[:, None]
    f, t, stress = forces(False, False)
    return x, v, w, f, t, stress, springs
