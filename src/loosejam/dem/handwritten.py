"""Reference for the benchmark: FIRE 2.0 hand-written for the frictionless Hertz scene.

Same algorithm, blocking and numerics as :func:`loosejam.dem.fire.fire_kernel`, but
with the Hertz law written out and no effect hooks at all; the benchmark compares the
scene-assembled kernel against it (``python -m loosejam.dem.bench --compare``). Not
used by the engine. Keep it in step with ``fire.py`` / ``forces.py`` by hand.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loosejam.dem.fire import _max_disp2, _max_growth
from loosejam.dem.forces import PAIR_BLOCK, R_FLOOR
from loosejam.dem.neighbours import rebuild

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
def _hertz_forces(x, d, v, f, start, idx, box, buf):
    n = x.shape[0]
    m = start[n]
    nbuf = buf.shape[1]
    gx = buf[0]
    gy = buf[1]
    gz = buf[2]
    gs = buf[3]
    ge = buf[4]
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
        _hertz_block(k1 - k0, box, gx, gy, gz, gs, ge)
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
def fire_hertz_handwritten(
    x, d, v, f, xref, dref, perm, start, idx, box, skin, fc, max_steps, rebuild_first
):
    """FIRE 2.0 with tolerances 0 for max_steps steps; returns (idx, rebuilds, energy)."""
    n = x.shape[0]
    n_rebuilds = 0
    growth = _max_growth(d, dref)
    if rebuild_first or 2.0 * np.sqrt(_max_disp2(x, xref)) + growth >= skin:
        idx = rebuild(x, d, v, xref, dref, perm, box, skin, start, idx)
        n_rebuilds += 1
        growth = 0.0
    v[:, :] = 0.0
    f[:, :] = 0.0
    buf = np.empty((5, PAIR_BLOCK))
    energy, _, _, pfv, ff, vv, fmax2 = _hertz_forces(x, d, v, f, start, idx, box, buf)
    dt = fc.dt_start
    alpha = fc.alpha_start
    n_pos = 0
    n_neg = 0
    dt_prev = 0.0
    vmax = 0.0
    for step in range(max_steps):
        fmax = np.sqrt(fmax2)
        if pfv > 0.0:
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
        mix_a = 1.0 - alpha
        mix_b = alpha * vpost * inv_fnorm
        back = 0.5 * dt_prev if reset else 0.0
        keep = 0.0 if reset else 1.0
        u2max = 0.0
        v2max = 0.0
        for i in range(n):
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
            u2max = max(u2max, ux * ux + uy * uy + uz * uz)
            v2max = max(v2max, vx * vx + vy * vy + vz * vz)
        dt_prev = dte
        vmax = np.sqrt(v2max)
        if 2.0 * np.sqrt(u2max) + growth >= skin:
            idx = rebuild(x, d, v, xref, dref, perm, box, skin, start, idx)
            n_rebuilds += 1
            growth = 0.0
        energy, _, _, pfv, ff, vv, fmax2 = _hertz_forces(x, d, v, f, start, idx, box, buf)
    return idx, n_rebuilds, energy
