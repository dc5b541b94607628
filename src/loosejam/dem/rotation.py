"""Rigid-body dynamics of spheres: translation, rotation and contacts with torques.

The kernel a scene runs when it rotates (friction) or when its masses are not 1
(``mass: density``); the frictionless unit-mass scene runs
:func:`loosejam.dem.dynamics.dynamics_kernel`, which has none of this.

Scheme: velocity Verlet for v and w as LAMMPS ``fix nve/sphere`` (the same leapfrog
form as :mod:`loosejam.dem.dynamics`): v <- v + (dt/2) F/m, w <- w + (dt/2) T/I on the
first step, then per step x <- x + dt v, forces and torques, v <- v + dt F/m,
w <- w + dt T/I (closing and next opening half kicks fused), and a closing half kick
to report full-step velocities. Velocity-dependent forces (damping, the slip of a
contact) see the half-step velocities, as in LAMMPS. m = 1 or d^3, I = m d^2 / 10.
With unit masses and no tangential force (mu = 0) the arithmetic of the translation is
that of the frictionless kernel, so its trajectory is the same bit for bit.

Contact geometry (the contact-point convention). For a contact of i and j, n = (x_j
- x_i)/r (minimum image), delta = sigma_ij - r, branch vectors to the contact point
a_i = (R_i - delta/2) n and a_j = -(R_j - delta/2) n: both reach the same point,
x_i + a_i = x_j + a_j, the middle of the overlap lens. The slip of i against j there
is u = (v_i + w_i x a_i) - (v_j + w_j x a_j); a tangential force F_t on i (from the
effect, :mod:`loosejam.dem.effects.friction`) gives T_i = a_i x F_t and
T_j = a_j x (-F_t). Since a_i - a_j = r n is the separation itself, the torques and
forces of a contact have zero total moment about any point: angular momentum
(orbital plus spin) is conserved to round-off (LAMMPS' granular pair styles take
arms R_i - delta/2 scaled by the radii instead, differing at O(delta)).

History. Every force pass of a run updates the springs except the opening one (as
LAMMPS does at setup), so that splitting a run into calls does not advance a spring
twice at one configuration. The per-contact state is carried through rebuilds by
:func:`loosejam.dem.neighbours.rebuild_list_carrying`.

Stress: with ``virial`` the pass adds sum_{i<j} F_ij,a r_ij,b of the full contact force
(normal and tangential) into ``stress``. Units: eps, d_l, t0.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loosejam.dem.effects import (
    apply_particle_forces,
    apply_particle_torques,
    apply_tangential_forces,
    has_tangential_forces,
)
from loosejam.dem.forces import BUF_PAD, PAIR_BLOCK, pair_block
from loosejam.dem.laws import pair_stiffness
from loosejam.dem.neighbours import (
    Displacements,
    displacements_since_build,
    extract_pair_state,
    insert_pair_state,
    must_rebuild,
    rebuild_list_carrying,
    top_two,
)

__all__ = ["contact_pass", "inverse_masses", "rigid_dynamics_kernel"]


@njit(cache=True)
def inverse_masses(d, density, inv_m, inv_i):
    """1/m and 1/I of solid spheres of diameters d (m = 1, or d^3 with ``density``;
    I = m d^2 / 10), into inv_m, inv_i (N,)."""
    for i in range(d.shape[0]):
        m = d[i] * d[i] * d[i] if density else 1.0
        inv_m[i] = 1.0 / m
        inv_i[i] = 10.0 / (m * d[i] * d[i])


@njit(cache=True, error_model="numpy")
def contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, advance, final, stress):
    """Add contact forces and torques (and effects) to f and t over the list of ``nl``.

    s: per-contact state (len(idx), K); ``advance``: update it (False in a run's opening
    and closing passes); ``final``: the closing pass, contact forces only (no particle
    effects) and the contact virial into stress (3, 3). Normal forces are
    evaluated by blocks exactly as :func:`loosejam.dem.forces.force_pass` does. Returns
    (energy, contacts, sliding contacts).
    """
    x, d, rows, idx, box = nl.x, nl.d, nl.rows, nl.idx, nl.box
    n = x.shape[0]
    m = nl.start[n]
    nbuf = buf.shape[1] - BUF_PAD
    gx = buf[0]
    gy = buf[1]
    gz = buf[2]
    gs = buf[3]
    ge = buf[4]
    pi = rows[0]
    lx, ly, lz = box[0], box[1], box[2]
    ilx, ily, ilz = 1.0 / lx, 1.0 / ly, 1.0 / lz
    energy = 0.0
    ncont = 0
    nslide = 0
    for k0 in range(0, m, nbuf):
        k1 = min(k0 + nbuf, m)
        nb = k1 - k0
        for b in range(nb):
            i = pi[k0 + b]
            j = idx[k0 + b]
            gx[b] = x[j, 0] - x[i, 0]
            gy[b] = x[j, 1] - x[i, 1]
            gz[b] = x[j, 2] - x[i, 2]
            gs[b] = 0.5 * (d[i] + d[j])
        pair_block(law, nb, box, gx, gy, gz, gs, ge)
        for b in range(nb):
            k = k0 + b
            i = pi[k]
            j = idx[k]
            fn = gs[b]
            fx, fy, fz = gx[b], gy[b], gz[b]
            if fn > 0.0:
                dx = x[j, 0] - x[i, 0]
                dx -= lx * np.rint(dx * ilx)
                dy = x[j, 1] - x[i, 1]
                dy -= ly * np.rint(dy * ily)
                dz = x[j, 2] - x[i, 2]
                dz -= lz * np.rint(dz * ilz)
                r = np.sqrt(dx * dx + dy * dy + dz * dz)
                if has_tangential_forces(effects) and r > 0.0:
                    inv_r = 1.0 / r
                    nx, ny, nz = dx * inv_r, dy * inv_r, dz * inv_r
                    sig = 0.5 * (d[i] + d[j])
                    delta = sig - r
                    ai = 0.5 * d[i] - 0.5 * delta
                    aj = 0.5 * d[j] - 0.5 * delta
                    # u = v_i - v_j + (a_i w_i + a_j w_j) x n
                    cx = ai * w[i, 0] + aj * w[j, 0]
                    cy = ai * w[i, 1] + aj * w[j, 1]
                    cz = ai * w[i, 2] + aj * w[j, 2]
                    ux = v[i, 0] - v[j, 0] + (cy * nz - cz * ny)
                    uy = v[i, 1] - v[j, 1] + (cz * nx - cx * nz)
                    uz = v[i, 2] - v[j, 2] + (cx * ny - cy * nx)
                    inv_sig = 1.0 / sig
                    kn = pair_stiffness(law, delta * inv_sig, inv_sig)
                    ftx, fty, ftz, sliding = apply_tangential_forces(
                        effects, s, k, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance)
                    nslide += sliding
                    # force on j from i: the normal part less F_t (F_t acts on i)
                    fx -= ftx
                    fy -= fty
                    fz -= ftz
                    # n x F_t; T_i = a_i n x F_t, T_j = a_j n x F_t
                    qx = ny * ftz - nz * fty
                    qy = nz * ftx - nx * ftz
                    qz = nx * fty - ny * ftx
                    t[i, 0] += ai * qx
                    t[i, 1] += ai * qy
                    t[i, 2] += ai * qz
                    t[j, 0] += aj * qx
                    t[j, 1] += aj * qy
                    t[j, 2] += aj * qz
                if final:
                    stress[0, 0] += fx * dx
                    stress[0, 1] += fx * dy
                    stress[0, 2] += fx * dz
                    stress[1, 0] += fy * dx
                    stress[1, 1] += fy * dy
                    stress[1, 2] += fy * dz
                    stress[2, 0] += fz * dx
                    stress[2, 1] += fz * dy
                    stress[2, 2] += fz * dz
            elif advance:
                for c in range(s.shape[1]):
                    s[k, c] = 0.0  # an open contact forgets its history
            energy += ge[b]
            ncont += fn > 0.0
            f[i, 0] -= fx
            f[i, 1] -= fy
            f[i, 2] -= fz
            f[j, 0] += fx
            f[j, 1] += fy
            f[j, 2] += fz
    if not final:
        for i in range(n):
            apply_particle_forces(effects, i, x, v, f)
            apply_particle_torques(effects, i, w, t)
    return energy, ncont, nslide


@njit(cache=True)
def rigid_dynamics_kernel(nl, v, w, f, t, law, effects, density, dt, n_steps, rebuild_first,
                          carry_i, carry_j, carry_v, stress):
    """Run n_steps of velocity Verlet for translation and rotation (module docstring) on
    the cell-sorted record ``nl``; v, w, f, t (N, 3) in its order.

    (carry_i, carry_j, carry_v): the per-contact state by particle ids
    (:class:`~loosejam.dem.state.PairState`) at the start. At the end, a closing pass
    at the final positions and full-step velocities leaves in f, t the contact forces
    and torques alone and in stress (3, 3) their virial (not divided by V). Returns (nl,
    rebuilds, potential energy, kinetic energy, rotational kinetic energy, contacts,
    sliding contacts, and the id-keyed state at the end).
    """
    x, xref = nl.x, nl.xref
    n = x.shape[0]
    n_rebuilds = 0
    disp = displacements_since_build(nl)
    if rebuild_first or must_rebuild(disp, nl.skin):
        # the springs come from the id-keyed carry below, not from the old list
        empty = np.zeros((nl.idx.shape[0], carry_v.shape[1]))
        nl, disp, n_rebuilds, s = rebuild_list_carrying(nl, v, w, empty, n_rebuilds)
    s = insert_pair_state(nl.start, nl.idx, nl.perm, carry_i, carry_j, carry_v)
    inv_m = np.empty(n)
    inv_i = np.empty(n)
    inverse_masses(nl.d, density, inv_m, inv_i)
    f[:, :] = 0.0
    t[:, :] = 0.0
    buf = np.empty((5, PAIR_BLOCK + BUF_PAD))
    energy, ncont, nslide = contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, False,
                                         False, stress)
    for step in range(n_steps):
        kick = 0.5 * dt if step == 0 else dt
        a1 = 0.0
        a2 = 0.0
        for i in range(n):
            vx = v[i, 0] + kick * (f[i, 0] * inv_m[i])
            vy = v[i, 1] + kick * (f[i, 1] * inv_m[i])
            vz = v[i, 2] + kick * (f[i, 2] * inv_m[i])
            px = x[i, 0] + dt * vx
            py = x[i, 1] + dt * vy
            pz = x[i, 2] + dt * vz
            x[i, 0], x[i, 1], x[i, 2] = px, py, pz
            v[i, 0], v[i, 1], v[i, 2] = vx, vy, vz
            kr = kick * inv_i[i]
            w[i, 0] += kr * t[i, 0]
            w[i, 1] += kr * t[i, 1]
            w[i, 2] += kr * t[i, 2]
            f[i, 0] = 0.0
            f[i, 1] = 0.0
            f[i, 2] = 0.0
            t[i, 0] = 0.0
            t[i, 1] = 0.0
            t[i, 2] = 0.0
            ux = px - xref[i, 0]
            uy = py - xref[i, 1]
            uz = pz - xref[i, 2]
            a1, a2 = top_two(ux * ux + uy * uy + uz * uz, a1, a2)
        disp = Displacements(a1, a2, disp.growth)
        if must_rebuild(disp, nl.skin):
            nl, disp, n_rebuilds, s = rebuild_list_carrying(nl, v, w, s, n_rebuilds)
            inverse_masses(nl.d, density, inv_m, inv_i)
        energy, ncont, nslide = contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, True,
                                             False, stress)
    ekin = 0.0
    erot = 0.0
    half = 0.5 * dt if n_steps > 0 else 0.0
    for i in range(n):
        for a in range(3):
            v[i, a] += half * (f[i, a] * inv_m[i])
            w[i, a] += half * inv_i[i] * t[i, a]
            ekin += 0.5 * v[i, a] * v[i, a] / inv_m[i]
            erot += 0.5 * w[i, a] * w[i, a] / inv_i[i]
    f[:, :] = 0.0
    t[:, :] = 0.0
    stress[:, :] = 0.0
    energy, ncont, nslide = contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, False,
                                         True, stress)
    ci, cj, cv = extract_pair_state(nl.start, nl.idx, nl.perm, s)
    return nl, n_rebuilds, energy, ekin, erot, ncont, nslide, ci, cj, cv
