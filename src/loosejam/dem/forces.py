"""Energy, forces and the virial stress of a configuration over a half Verlet list.

Sign conventions. r_ij = x_j - x_i (minimum image), F_ij = force on j exerted by i,
repulsive: F_ij = |F| r_ij / r. Virial stress, positive in compression:

    sigma_ab = (1/V) sum_{i<j} F_ij,a r_ij,b ,    p = tr(sigma)/3 = (1/(3V)) sum F_ij . r_ij

(Allen & Tildesley, *Computer Simulation of Liquids*, 2nd ed., Sec. 2.4, without the
kinetic term: T = 0.) Units: energy eps, force eps/d_l, stress and pressure eps/d_l^3.

Coincident centres (r = 0): the pair counts as a contact with h = 1 and its energy
V(1) ((2/5) eps for Hertz), but its force is zero: the direction is undefined and 0 is
the symmetric element of the subgradient of V(|r|) at r = 0. No NaN is produced.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from loosejam.dem.effects import apply_pair_forces, apply_particle_forces, has_pair_forces
from loosejam.dem.laws import DEFAULT_LAW, make_law, pair_energy_force
from loosejam.dem.neighbours import build_list, top_two
from loosejam.dem.state import as_box, as_diameters, as_positions, check_box_fits

__all__ = [
    "BUF_PAD",
    "NO_UPDATE",
    "PAIR_BLOCK",
    "Evaluation",
    "PassSums",
    "Update",
    "evaluate",
    "force_pass",
    "forces_of",
    "pair_block",
    "stress_pass",
    "update_range",
]

# Why a floor and not a branch: with r = 0 the separation is the zero vector, so
# F = c (0, 0, 0) with c finite (r floored) is exactly zero. 1e-150 keeps
# 1 / (r sigma) far from overflow for any eps / sigma below 1e150.
R_FLOOR = 1e-150

# Pairs per block of the force pass: the block's buffers (5 x 8 kB) stay in L1.
PAIR_BLOCK = 1024
# Each buffer row is padded by BUF_PAD doubles so that rows are not a multiple of
# 4 kB apart (4K aliasing of loads and stores between rows).
BUF_PAD = 8


@njit(cache=True, error_model="numpy")
def pair_block(law, nb, box, gx, gy, gz, gs, ge):
    """Vectorisable pair law over a block of nb pairs (branch-free, SIMD).

    In: gx, gy, gz the raw separations x_j - x_i, gs = sigma_ij. Out (in place):
    gx, gy, gz the force on j from i, gs = |F_ij| (0 if not in contact), ge = V_ij.
    One division gives 1/sigma and 1/r: q = 1/(r sigma), 1/sigma = r q, 1/r = sigma q.
    """
    lx, ly, lz = box[0], box[1], box[2]
    ilx, ily, ilz = 1.0 / lx, 1.0 / ly, 1.0 / lz
    for k in range(nb):
        dx = gx[k]
        dx -= lx * np.rint(dx * ilx)
        dy = gy[k]
        dy -= ly * np.rint(dy * ily)
        dz = gz[k]
        dz -= lz * np.rint(dz * ilz)
        sig = gs[k]
        r = max(np.sqrt(dx * dx + dy * dy + dz * dz), R_FLOOR)
        q = 1.0 / (r * sig)
        inv_sig = r * q
        h = max(1.0 - r * inv_sig, 0.0)
        e_ij, fn = pair_energy_force(law, h, inv_sig)
        c = fn * sig * q
        gx[k] = c * dx
        gy[k] = c * dy
        gz[k] = c * dz
        gs[k] = fn
        ge[k] = e_ij


class Update(NamedTuple):
    """The per-particle update fused into :func:`force_pass` (FIRE semi-implicit Euler).

    For each particle, before its first pair: x <- x - back v; v <- mix_a (keep v +
    dte F) + mix_b F; x <- x + dte v; F <- 0 (F the force of the previous pass).
    ``active`` False: no update (f must be zero on entry).
    """

    active: bool
    back: float
    keep: float
    mix_a: float
    mix_b: float
    dte: float


NO_UPDATE = Update(False, 0.0, 0.0, 0.0, 0.0, 0.0)


class PassSums(NamedTuple):
    """What one :func:`force_pass` returns: energy (eps), fsum = sum of contact force
    magnitudes (eps/d_l), ncont contacts, the FIRE sums p_fv = F.v, ff = F.F, vv = v.v,
    fmax2 = max |F_i|^2, and the update's a1 >= a2 (squared two largest displacements
    from xref) and v2max (largest v^2), 0 without an update."""

    energy: float
    fsum: float
    ncont: int
    p_fv: float
    ff: float
    vv: float
    fmax2: float
    a1: float
    a2: float
    v2max: float


@njit(cache=True, error_model="numpy")
def update_range(lo, hi, x, v, f, xref, upd, a1, a2, v2max):
    """Apply ``upd`` to particles lo..hi-1; return the updated (a1, a2, v2max).

    a1 >= a2: the two largest squared displacements from xref, v2max the largest v^2.
    """
    back, keep, mix_a, mix_b, dte = upd.back, upd.keep, upd.mix_a, upd.mix_b, upd.dte
    for i in range(lo, hi):
        fx, fy, fz = f[i, 0], f[i, 1], f[i, 2]
        vx, vy, vz = v[i, 0], v[i, 1], v[i, 2]
        px = x[i, 0] - back * vx
        py = x[i, 1] - back * vy
        pz = x[i, 2] - back * vz
        vx = mix_a * (keep * vx + dte * fx) + mix_b * fx
        vy = mix_a * (keep * vy + dte * fy) + mix_b * fy
        vz = mix_a * (keep * vz + dte * fz) + mix_b * fz
        px += dte * vx
        py += dte * vy
        pz += dte * vz
        x[i, 0], x[i, 1], x[i, 2] = px, py, pz
        v[i, 0], v[i, 1], v[i, 2] = vx, vy, vz
        f[i, 0] = 0.0
        f[i, 1] = 0.0
        f[i, 2] = 0.0
        ux = px - xref[i, 0]
        uy = py - xref[i, 1]
        uz = pz - xref[i, 2]
        a1, a2 = top_two(ux * ux + uy * uy + uz * uz, a1, a2)
        v2max = max(v2max, vx * vx + vy * vy + vz * vz)
    return a1, a2, v2max


@njit(cache=True, error_model="numpy")
def forces_of(nl, v, f, law, effects, buf, upd):
    """:func:`force_pass` over the list of a :class:`~loosejam.dem.neighbours.VerletArrays`
    record (all of its pairs); returns its :class:`PassSums`."""
    return force_pass(nl.x, nl.d, v, f, nl.xref, nl.rows, nl.idx, nl.start[nl.x.shape[0]],
                      nl.box, law, effects, buf, upd)


@njit(cache=True, error_model="numpy")
def force_pass(x, d, v, f, xref, rows, idx, m, box, law, effects, buf, upd):
    """Add contact (and effect) forces to f; return the energy and the FIRE sums.

    Returns :class:`PassSums` (energy, sum of contact force magnitudes, number of
    contacts, P = F.v, F.F, v.v, max |F_i|^2, a1, a2, v2max); the last three are those
    of :func:`update_range` if ``upd.active`` (else 0). v is only read by effects, the
    sums and the update. buf is a (5, PAIR_BLOCK + BUF_PAD) work array; (rows, idx, m) the flat
    list (see :mod:`~loosejam.dem.neighbours`). The list is processed in blocks of
    pairs: update the particles the block touches for the first time (j <= rows[1, k1
    - 1]: a particle is updated before any of its pairs, so f[i] of the previous pass
    is read there and then zeroed), gather separations (scalar), evaluate the law
    (SIMD, :func:`pair_block`), scatter forces (scalar), then finish the particles
    whose force is complete (rows only hold j > i: all i below the block's last row):
    effects and FIRE sums.
    """
    n = x.shape[0]
    nbuf = buf.shape[1] - BUF_PAD
    gx = buf[0]
    gy = buf[1]
    gz = buf[2]
    gs = buf[3]
    ge = buf[4]
    pi = rows[0]
    pmax = rows[1]
    lx, ly, lz = box[0], box[1], box[2]
    ilx, ily, ilz = 1.0 / lx, 1.0 / ly, 1.0 / lz
    energy = 0.0
    fsum = 0.0
    ncont = 0
    p_fv = 0.0
    ff = 0.0
    vv = 0.0
    fmax2 = 0.0
    a1 = 0.0
    a2 = 0.0
    v2max = 0.0
    done = 0
    moved = 0
    for k0 in range(0, m, nbuf):
        k1 = min(k0 + nbuf, m)
        nb = k1 - k0
        if upd.active:
            need = np.int64(pmax[k1 - 1]) + 1
            a1, a2, v2max = update_range(moved, need, x, v, f, xref, upd, a1, a2, v2max)
            moved = max(moved, need)
        for b in range(nb):
            i = pi[k0 + b]
            j = idx[k0 + b]
            gx[b] = x[j, 0] - x[i, 0]
            gy[b] = x[j, 1] - x[i, 1]
            gz[b] = x[j, 2] - x[i, 2]
            gs[b] = 0.5 * (d[i] + d[j])
        pair_block(law, nb, box, gx, gy, gz, gs, ge)
        for b in range(nb):
            i = pi[k0 + b]
            j = idx[k0 + b]
            fn = gs[b]
            fx, fy, fz = gx[b], gy[b], gz[b]
            if has_pair_forces(effects):
                if fn > 0.0:
                    dx = x[j, 0] - x[i, 0]
                    dx -= lx * np.rint(dx * ilx)
                    dy = x[j, 1] - x[i, 1]
                    dy -= ly * np.rint(dy * ily)
                    dz = x[j, 2] - x[i, 2]
                    dz -= lz * np.rint(dz * ilz)
                    r = np.sqrt(dx * dx + dy * dy + dz * dz)
                    px, py, pz = apply_pair_forces(
                        effects, i, j, dx, dy, dz, r, 0.5 * (d[i] + d[j]), x, v
                    )
                    fx += px
                    fy += py
                    fz += pz
            energy += ge[b]
            fsum += fn
            ncont += fn > 0.0
            f[i, 0] -= fx
            f[i, 1] -= fy
            f[i, 2] -= fz
            f[j, 0] += fx
            f[j, 1] += fy
            f[j, 2] += fz
        # f[i] is complete for every i below the last row of the block
        upto = np.int64(pi[k1 - 1]) if k1 < m else n
        p_fv, ff, vv, fmax2 = _finish(done, upto, x, v, f, effects, p_fv, ff, vv, fmax2)
        done = upto
    if upd.active:
        a1, a2, v2max = update_range(moved, n, x, v, f, xref, upd, a1, a2, v2max)
    p_fv, ff, vv, fmax2 = _finish(done, n, x, v, f, effects, p_fv, ff, vv, fmax2)
    return PassSums(energy, fsum, ncont, p_fv, ff, vv, fmax2, a1, a2, v2max)


@njit(cache=True, error_model="numpy")
def _finish(lo, hi, x, v, f, effects, p_fv, ff, vv, fmax2):
    """Particle effects and FIRE sums of the particles lo..hi-1 (forces complete)."""
    for i in range(lo, hi):
        apply_particle_forces(effects, i, x, v, f)
        fxi, fyi, fzi = f[i, 0], f[i, 1], f[i, 2]
        vx, vy, vz = v[i, 0], v[i, 1], v[i, 2]
        p_fv += fxi * vx + fyi * vy + fzi * vz
        f2 = fxi * fxi + fyi * fyi + fzi * fzi
        ff += f2
        vv += vx * vx + vy * vy + vz * vz
        fmax2 = max(fmax2, f2)
    return p_fv, ff, vv, fmax2


@njit(cache=True)
def stress_pass(x, d, start, idx, box, law, f, stress):
    """Contact-law energy, forces (into zeroed f) and virial sum into stress (3, 3).

    stress receives sum_{i<j} F_ij,a r_ij,b (not yet divided by V). Returns
    (energy, number of contacts, sum of contact force magnitudes).
    """
    n = x.shape[0]
    lx, ly, lz = box[0], box[1], box[2]
    ilx, ily, ilz = 1.0 / lx, 1.0 / ly, 1.0 / lz
    energy = 0.0
    fsum = 0.0
    ncont = 0
    for i in range(n):
        xi, yi, zi, di = x[i, 0], x[i, 1], x[i, 2], d[i]
        for k in range(start[i], start[i + 1]):
            j = idx[k]
            dx = x[j, 0] - xi
            dx -= lx * np.rint(dx * ilx)
            dy = x[j, 1] - yi
            dy -= ly * np.rint(dy * ily)
            dz = x[j, 2] - zi
            dz -= lz * np.rint(dz * ilz)
            r2 = dx * dx + dy * dy + dz * dz
            sig = 0.5 * (di + d[j])
            if r2 < sig * sig:
                r = np.sqrt(r2)
                inv_sig = 1.0 / sig
                e_ij, fn = pair_energy_force(law, 1.0 - r * inv_sig, inv_sig)
                energy += e_ij
                fsum += fn
                ncont += 1
                # r = 0: zero separation vector, so the force is exactly zero.
                c = fn / max(r, R_FLOOR)
                fx, fy, fz = c * dx, c * dy, c * dz
                f[i, 0] -= fx
                f[i, 1] -= fy
                f[i, 2] -= fz
                f[j, 0] += fx
                f[j, 1] += fy
                f[j, 2] += fz
                stress[0, 0] += fx * dx
                stress[0, 1] += fx * dy
                stress[0, 2] += fx * dz
                stress[1, 0] += fy * dx
                stress[1, 1] += fy * dy
                stress[1, 2] += fy * dz
                stress[2, 0] += fz * dx
                stress[2, 1] += fz * dy
                stress[2, 2] += fz * dz
    return energy, ncont, fsum


@dataclass(frozen=True)
class Evaluation:
    """Energy (eps), forces (N, 3; eps/d_l), pressure and stress (3, 3; eps/d_l^3).

    ``stress[a, b] = (1/V) sum_{i<j} F_ij,a r_ij,b`` (positive in compression),
    ``pressure = trace(stress)/3``; ``n_contacts`` counts pairs with r < sigma_ij;
    ``mean_contact_force`` is the mean |F_ij| over them (0 if none).
    """

    energy: float
    forces: np.ndarray
    pressure: float
    stress: np.ndarray
    n_contacts: int
    mean_contact_force: float


def evaluate_sorted(cache, law) -> Evaluation:
    """Evaluate the sorted configuration held by a valid neighbour cache."""
    n = cache.x.shape[0]
    f = np.zeros((n, 3))
    stress = np.zeros((3, 3))
    energy, ncont, fsum = stress_pass(
        cache.x, cache.d, cache.start, cache.idx, cache.box, law, f, stress
    )
    stress /= float(np.prod(cache.box))
    forces = np.empty_like(f)
    forces[cache.perm] = f
    return Evaluation(
        energy=float(energy),
        forces=forces,
        pressure=float(np.trace(stress) / 3.0),
        stress=stress,
        n_contacts=int(ncont),
        mean_contact_force=float(fsum / ncont) if ncont else 0.0,
    )


def evaluate(positions, diameters, box, law: str = DEFAULT_LAW, *, eps: float = 1.0) -> Evaluation:
    """Energy, forces, pressure and stress of a configuration, without moving anything.

    Units: d_l, eps. Contact law "hertz" (V = (2/5) eps h^(5/2)) or "harmonic"
    (V = (1/2) eps h^2), h = 1 - r/sigma_ij; see :mod:`loosejam.dem.laws` and, for the
    stress sign convention, :mod:`loosejam.dem.forces`. ``box`` is a cube side or 3
    sides; positions may lie anywhere (minimum image). Forces are in the input order.
    Raises ValueError (naming the argument) for wrong shapes, non-positive diameters
    or box sides, an unknown law, or a box side <= 2 max(d).
    """
    x = as_positions(positions)
    d = as_diameters(diameters, x.shape[0])
    b = as_box(box)
    law_rec = make_law(law, eps)
    if x.shape[0] == 0:
        return Evaluation(0.0, np.zeros((0, 3)), 0.0, np.zeros((3, 3)), 0, 0.0)
    check_box_fits(b, float(np.max(d)))
    cache = build_list(x, d, b, 0.0)
    return evaluate_sorted(cache, law_rec)
