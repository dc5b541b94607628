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

import numpy as np
from numba import njit

from loosejam.dem.effects import apply_pair_forces, apply_particle_forces, has_pair_forces
from loosejam.dem.laws import make_law, pair_energy_force
from loosejam.dem.neighbours import build_list
from loosejam.dem.state import as_box, as_diameters, as_positions, check_box_fits

__all__ = ["PAIR_BLOCK", "Evaluation", "evaluate", "force_pass", "pair_block", "stress_pass"]

# Why a floor and not a branch: with r = 0 the separation is the zero vector, so
# F = c (0, 0, 0) with c finite (r floored) is exactly zero. 1e-150 keeps
# 1 / (r sigma) far from overflow for any eps / sigma below 1e150.
R_FLOOR = 1e-150

# Pairs per block of the force pass: the block's buffers (5 x 8 kB) stay in L1.
PAIR_BLOCK = 1024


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


@njit(cache=True, error_model="numpy")
def force_pass(x, d, v, f, start, idx, box, law, effects, buf):
    """Add contact (and effect) forces to f (zero on entry); return the FIRE sums.

    Returns (energy, sum of contact force magnitudes, number of contacts,
    P = F.v, F.F, v.v, max |F_i|^2). v is only read by effects and the sums.
    buf is a (5, PAIR_BLOCK) work array. The list is processed in blocks of pairs:
    gather separations (scalar), evaluate the law (SIMD, :func:`pair_block`),
    scatter forces (scalar); a particle is finished (effects, FIRE sums) as soon as
    its row is complete, which with a half list ordered by i is after its row.
    """
    n = x.shape[0]
    m = start[n]
    nbuf = buf.shape[1]
    gx = buf[0]
    gy = buf[1]
    gz = buf[2]
    gs = buf[3]
    ge = buf[4]
    lx, ly, lz = box[0], box[1], box[2]
    ilx, ily, ilz = 1.0 / lx, 1.0 / ly, 1.0 / lz
    energy = 0.0
    fsum = 0.0
    ncont = 0
    p_fv = 0.0
    ff = 0.0
    vv = 0.0
    fmax2 = 0.0
    i_done = 0
    k0 = 0
    while i_done < n:
        k1 = min(k0 + nbuf, m)
        ii = i_done
        k = k0
        while k < k1:
            while start[ii + 1] <= k:
                ii += 1
            kend = min(start[ii + 1], k1)
            xi, yi, zi, hdi = x[ii, 0], x[ii, 1], x[ii, 2], 0.5 * d[ii]
            for kk in range(k, kend):
                j = idx[kk]
                b = kk - k0
                gx[b] = x[j, 0] - xi
                gy[b] = x[j, 1] - yi
                gz[b] = x[j, 2] - zi
                gs[b] = hdi + 0.5 * d[j]
            k = kend
        pair_block(law, k1 - k0, box, gx, gy, gz, gs, ge)
        k = k0
        while i_done < n:
            i = i_done
            kend = min(start[i + 1], k1)
            fxi, fyi, fzi = f[i, 0], f[i, 1], f[i, 2]
            for kk in range(k, kend):
                j = idx[kk]
                b = kk - k0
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
                fxi -= fx
                fyi -= fy
                fzi -= fz
                f[j, 0] += fx
                f[j, 1] += fy
                f[j, 2] += fz
            f[i, 0] = fxi
            f[i, 1] = fyi
            f[i, 2] = fzi
            k = kend
            if start[i + 1] > k1:
                break
            # f[i] is complete here: rows only hold j > i (see neighbours).
            apply_particle_forces(effects, i, x, v, f)
            fxi, fyi, fzi = f[i, 0], f[i, 1], f[i, 2]
            vx, vy, vz = v[i, 0], v[i, 1], v[i, 2]
            p_fv += fxi * vx + fyi * vy + fzi * vz
            f2 = fxi * fxi + fyi * fyi + fzi * fzi
            ff += f2
            vv += vx * vx + vy * vy + vz * vz
            fmax2 = max(fmax2, f2)
            i_done += 1
        k0 = k1
    return energy, fsum, ncont, p_fv, ff, vv, fmax2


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


def evaluate(positions, diameters, box, law: str = "hertz", *, eps: float = 1.0) -> Evaluation:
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
