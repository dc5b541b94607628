"""Reference for the benchmark: FIRE 2.0 hand-written for the frictionless Hertz scene.

Same algorithm, blocking, fusion and numerics as
:func:`loosejam.dem.fire.fire_kernel` (flat pair list, update fused into the force
pass when the speed bound allows, the engine's one rebuild step
:func:`loosejam.dem.neighbours.rebuild_list`), but with the Hertz law written out and
no effect hooks at all; the benchmark (:mod:`loosejam.bench.dem`) compares the
scene-assembled kernel against it. Not used by the engine. Keep it in step with
``dem/fire.py`` / ``dem/forces.py`` by hand; a test checks that both give the same
trajectory bit for bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loosejam.dem.fire import may_fuse
from loosejam.dem.forces import (
    BUF_PAD,
    NO_UPDATE,
    PAIR_BLOCK,
    R_FLOOR,
    PassSums,
    Update,
    update_range,
)
from loosejam.dem.neighbours import (
    Displacements,
    displacements_since_build,
    must_rebuild,
    rebuild_list,
)

__all__ = ["fire_hertz_handwritten"]


@njit(cache=True, error_model="numpy")
def _hertz_block(nb, box, gx, gy, gz, gs, ge):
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
        h32 = h * np.sqrt(h)
        fn = inv_sig * h32
        c = fn * sig * q
        gx[k] = c * dx
        gy[k] = c * dy
        gz[k] = c * dz
        gs[k] = fn
        ge[k] = 0.4 * h * h32


@njit(cache=True, error_model="numpy")
def _hertz_forces(x, d, v, f, xref, rows, idx, m, box, buf, upd):
    n = x.shape[0]
    nbuf = buf.shape[1] - BUF_PAD
    gx = buf[0]
    gy = buf[1]
    gz = buf[2]
    gs = buf[3]
    ge = buf[4]
    pi = rows[0]
    pmax = rows[1]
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
        _hertz_block(nb, box, gx, gy, gz, gs, ge)
        for b in range(nb):
            i = pi[k0 + b]
            j = idx[k0 + b]
            fn = gs[b]
            fx, fy, fz = gx[b], gy[b], gz[b]
            energy += ge[b]
            fsum += fn
            ncont += fn > 0.0
            f[i, 0] -= fx
            f[i, 1] -= fy
            f[i, 2] -= fz
            f[j, 0] += fx
            f[j, 1] += fy
            f[j, 2] += fz
        upto = np.int64(pi[k1 - 1]) if k1 < m else n
        for i in range(done, upto):
            fxi, fyi, fzi = f[i, 0], f[i, 1], f[i, 2]
            vx, vy, vz = v[i, 0], v[i, 1], v[i, 2]
            p_fv += fxi * vx + fyi * vy + fzi * vz
            f2 = fxi * fxi + fyi * fyi + fzi * fzi
            ff += f2
            vv += vx * vx + vy * vy + vz * vz
            fmax2 = max(fmax2, f2)
        done = upto
    if upd.active:
        a1, a2, v2max = update_range(moved, n, x, v, f, xref, upd, a1, a2, v2max)
    for i in range(done, n):
        fxi, fyi, fzi = f[i, 0], f[i, 1], f[i, 2]
        vx, vy, vz = v[i, 0], v[i, 1], v[i, 2]
        p_fv += fxi * vx + fyi * vy + fzi * vz
        f2 = fxi * fxi + fyi * fyi + fzi * fzi
        ff += f2
        vv += vx * vx + vy * vy + vz * vz
        fmax2 = max(fmax2, f2)
    return PassSums(energy, fsum, ncont, p_fv, ff, vv, fmax2, a1, a2, v2max)


@njit(cache=True, error_model="numpy")
def _hertz_forces_of(nl, v, f, buf, upd):
    return _hertz_forces(nl.x, nl.d, v, f, nl.xref, nl.rows, nl.idx, nl.start[nl.x.shape[0]],
                         nl.box, buf, upd)


@njit(cache=True)
def fire_hertz_handwritten(nl, v, f, fc, max_steps, rebuild_first):
    """FIRE 2.0 with tolerances 0 for max_steps steps on the record ``nl`` (a
    :class:`~loosejam.dem.neighbours.VerletArrays`); returns (nl, rebuilds, energy)."""
    n = nl.x.shape[0]
    n_rebuilds = 0
    disp = displacements_since_build(nl)
    if rebuild_first or must_rebuild(disp, nl.skin):
        nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
    v[:, :] = 0.0
    f[:, :] = 0.0
    buf = np.empty((5, PAIR_BLOCK + BUF_PAD))
    sums = _hertz_forces_of(nl, v, f, buf, NO_UPDATE)
    dt = fc.dt_start
    alpha = fc.alpha_start
    n_pos = 0
    n_neg = 0
    dt_prev = 0.0
    vmax = 0.0
    for step in range(max_steps):
        fmax = np.sqrt(sums.fmax2)
        if sums.p_fv > 0.0:
            n_pos += 1
            n_neg = 0
            if n_pos > fc.n_delay:
                dt = min(dt * fc.f_inc, fc.dt_max)
                alpha *= fc.f_alpha
            reset = False
        else:
            n_pos = 0
            n_neg += 1
            if n_neg > fc.max_uphill:
                break
            if not (fc.initial_delay and step < fc.n_delay):
                if dt * fc.f_dec >= fc.dt_min:
                    dt *= fc.f_dec
                alpha = fc.alpha_start
            reset = True
        pfv, ff, vv = sums.p_fv, sums.ff, sums.vv
        fnorm = np.sqrt(ff)
        inv_fnorm = 1.0 / fnorm if fnorm > 0.0 else 0.0
        if reset:
            vb = dt * fmax
        else:
            vpost = np.sqrt(max(vv + 2.0 * dt * pfv + dt * dt * ff, 0.0))
            vb = (1.0 - alpha) * (vmax + dt * fmax) + alpha * vpost * fmax * inv_fnorm
        dte = dt
        if vb * dt > fc.max_displacement:
            dte = fc.max_displacement / vb
        if reset:
            vpost = dte * fnorm
        else:
            vpost = np.sqrt(max(vv + 2.0 * dte * pfv + dte * dte * ff, 0.0))
        back = 0.5 * dt_prev if reset else 0.0
        upd = Update(True, back, 0.0 if reset else 1.0, 1.0 - alpha, alpha * vpost * inv_fnorm, dte)
        dt_prev = dte
        if may_fuse(disp, back * vmax + dte * vb, nl.skin):
            sums = _hertz_forces_of(nl, v, f, buf, upd)
            vmax = np.sqrt(sums.v2max)
            disp = Displacements(sums.a1, sums.a2, disp.growth)
            if must_rebuild(disp, nl.skin):
                nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
                f[:, :] = 0.0
                sums = _hertz_forces_of(nl, v, f, buf, NO_UPDATE)
        else:
            a1, a2, v2max = update_range(0, n, nl.x, v, f, nl.xref, upd, 0.0, 0.0, 0.0)
            vmax = np.sqrt(v2max)
            disp = Displacements(a1, a2, disp.growth)
            if must_rebuild(disp, nl.skin):
                nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
            sums = _hertz_forces_of(nl, v, f, buf, NO_UPDATE)
    return nl, n_rebuilds, sums.energy
