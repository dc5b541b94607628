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
from loosejam.dem.forces import BUF_PAD, R_FLOOR, pair_block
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


# Pairs per block of the frictional pass: its 19 buffers (300 kB) stay in L2; the block
# sizes measured are in docs/dem.md ("Friction, against LAMMPS").
CONTACT_BLOCK = 2048
# Rows of the frictional pass's work array (see contact_pass).
CONTACT_ROWS = 19


@njit(cache=True, inline="always")
def _min_image(dx, dy, dz, box, ilx, ily, ilz):
    """Minimum image of a separation (ilx, ... = 1 / box sides), as the pair passes."""
    return (dx - box[0] * np.rint(dx * ilx), dy - box[1] * np.rint(dy * ily),
            dz - box[2] * np.rint(dz * ilz))


@njit(cache=True, error_model="numpy")
def contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, advance, final, stress):
    """Add contact forces and torques (and effects) to f and t over the list of ``nl``.

    s: per-contact state (K, len(idx)); ``advance``: update it (False in a run's opening
    and closing passes); ``final``: the closing pass, contact forces only (no particle
    effects) and the contact virial into stress (3, 3). buf: a (CONTACT_ROWS,
    CONTACT_BLOCK + BUF_PAD) work array. Returns (energy, contacts, sliding contacts).

    By blocks of pairs, like :func:`loosejam.dem.forces.force_pass`: gather (scalar)
    the separations and, with a tangential effect, v_i - v_j, w_i, w_j and the radii;
    the normal law (:func:`~loosejam.dem.forces.pair_block`, the frictionless pass's
    own SIMD loop, so the normal forces are those of the frictionless kernel bit for
    bit); with a tangential effect two branch-free loops over every pair of the block
    that vectorise (a pair not in contact gets zeros), the contact geometry and slip,
    then the effects' tangential forces; scatter (scalar). Two loops, not one: LLVM
    vectorises a loop only while it touches few enough arrays. An open contact
    forgets its state.
    """
    x, d, rows, idx, box = nl.x, nl.d, nl.rows, nl.idx, nl.box
    n = x.shape[0]
    m = nl.start[n]
    nbuf = buf.shape[1] - BUF_PAD
    gx, gy, gz, gs, ge = buf[0], buf[1], buf[2], buf[3], buf[4]
    # raw separations x_j - x_i, then the unit normal
    nx_, ny_, nz_ = buf[5], buf[6], buf[7]
    # v_i - v_j, then the slip u, then n x F_t
    qx_, qy_, qz_ = buf[8], buf[9], buf[10]
    # w_i, w_j; then kn_ holds dF_n/d(overlap) of a contact, -1 for any other pair
    wix, wiy, wiz = buf[11], buf[12], buf[13]
    wjx, wjy, wjz = buf[14], buf[15], buf[16]
    kn_ = buf[11]
    # R_i, R_j, then the branch lengths a_i, a_j
    ai_, aj_ = buf[17], buf[18]
    tangential = has_tangential_forces(effects)
    pi = rows[0]
    ilx, ily, ilz = 1.0 / box[0], 1.0 / box[1], 1.0 / box[2]
    energy = 0.0
    ncont = 0
    nslide = 0
    for k0 in range(0, m, nbuf):
        k1 = min(k0 + nbuf, m)
        nb = k1 - k0
        for b in range(nb):
            i = pi[k0 + b]
            j = idx[k0 + b]
            ex = x[j, 0] - x[i, 0]
            ey = x[j, 1] - x[i, 1]
            ez = x[j, 2] - x[i, 2]
            gx[b], gy[b], gz[b] = ex, ey, ez
            gs[b] = 0.5 * (d[i] + d[j])
            if tangential:
                nx_[b], ny_[b], nz_[b] = ex, ey, ez
                qx_[b] = v[i, 0] - v[j, 0]
                qy_[b] = v[i, 1] - v[j, 1]
                qz_[b] = v[i, 2] - v[j, 2]
                wix[b], wiy[b], wiz[b] = w[i, 0], w[i, 1], w[i, 2]
                wjx[b], wjy[b], wjz[b] = w[j, 0], w[j, 1], w[j, 2]
                ai_[b] = 0.5 * d[i]
                aj_[b] = 0.5 * d[j]
        pair_block(law, nb, box, gx, gy, gz, gs, ge)
        if tangential:
            for b in range(nb):
                dx, dy, dz = _min_image(nx_[b], ny_[b], nz_[b], box, ilx, ily, ilz)
                r = np.sqrt(dx * dx + dy * dy + dz * dz)
                # r = 0 (no contact direction): n = 0, so that the torque terms are 0
                inv_r = 1.0 / max(r, R_FLOOR)
                nx, ny, nz = dx * inv_r, dy * inv_r, dz * inv_r
                sig = ai_[b] + aj_[b]  # = 0.5 (d_i + d_j) exactly (halving is exact)
                delta = sig - r
                ai = ai_[b] - 0.5 * delta
                aj = aj_[b] - 0.5 * delta
                # u = v_i - v_j + (a_i w_i + a_j w_j) x n
                cx = ai * wix[b] + aj * wjx[b]
                cy = ai * wiy[b] + aj * wjy[b]
                cz = ai * wiz[b] + aj * wjz[b]
                qx_[b] = qx_[b] + (cy * nz - cz * ny)
                qy_[b] = qy_[b] + (cz * nx - cx * nz)
                qz_[b] = qz_[b] + (cx * ny - cy * nx)
                inv_sig = 1.0 / sig
                # h >= 0 for contacts; the clamp keeps other lanes' sqrt off libm (errno)
                kn = pair_stiffness(law, max(delta * inv_sig, 0.0), inv_sig)
                kn_[b] = kn if (gs[b] > 0.0) & (r > 0.0) else -1.0
                nx_[b], ny_[b], nz_[b] = nx, ny, nz
                ai_[b], aj_[b] = ai, aj
            for b in range(nb):
                nx, ny, nz = nx_[b], ny_[b], nz_[b]
                kn = kn_[b]
                # an unsigned index: no negative-index wraparound, so that numba's
                # address of s[c, k] stays affine in b and the loop vectorises
                ftx, fty, ftz, sliding = apply_tangential_forces(
                    effects, s, np.uint64(k0 + b), kn >= 0.0, nx, ny, nz, qx_[b], qy_[b],
                    qz_[b], gs[b], kn, dt, advance)
                nslide += sliding
                # force on j from i: the normal part less F_t (F_t acts on i)
                gx[b] -= ftx
                gy[b] -= fty
                gz[b] -= ftz
                # n x F_t; T_i = a_i n x F_t, T_j = a_j n x F_t
                qx_[b] = ny * ftz - nz * fty
                qy_[b] = nz * ftx - nx * ftz
                qz_[b] = nx * fty - ny * ftx
        if advance:
            for c in range(s.shape[0]):
                for b in range(nb):
                    # an open contact forgets its history
                    k = np.uint64(k0 + b)
                    s[c, k] = s[c, k] if gs[b] > 0.0 else 0.0
        for b in range(nb):
            i = pi[k0 + b]
            j = idx[k0 + b]
            fn = gs[b]
            fx, fy, fz = gx[b], gy[b], gz[b]
            if final and fn > 0.0:
                dx, dy, dz = _min_image(x[j, 0] - x[i, 0], x[j, 1] - x[i, 1],
                                        x[j, 2] - x[i, 2], box, ilx, ily, ilz)
                stress[0, 0] += fx * dx
                stress[0, 1] += fx * dy
                stress[0, 2] += fx * dz
                stress[1, 0] += fy * dx
                stress[1, 1] += fy * dy
                stress[1, 2] += fy * dz
                stress[2, 0] += fz * dx
                stress[2, 1] += fz * dy
                stress[2, 2] += fz * dz
            energy += ge[b]
            ncont += fn > 0.0
            f[i, 0] -= fx
            f[i, 1] -= fy
            f[i, 2] -= fz
            f[j, 0] += fx
            f[j, 1] += fy
            f[j, 2] += fz
            if tangential:
                ai, aj = ai_[b], aj_[b]
                qx, qy, qz = qx_[b], qy_[b], qz_[b]
                t[i, 0] += ai * qx
                t[i, 1] += ai * qy
                t[i, 2] += ai * qz
                t[j, 0] += aj * qx
                t[j, 1] += aj * qy
                t[j, 2] += aj * qz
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
        empty = np.zeros((carry_v.shape[1], nl.idx.shape[0]))
        nl, disp, n_rebuilds, s = rebuild_list_carrying(nl, v, w, empty, n_rebuilds)
    s = insert_pair_state(nl.start, nl.idx, nl.perm, carry_i, carry_j, carry_v)
    inv_m = np.empty(n)
    inv_i = np.empty(n)
    inverse_masses(nl.d, density, inv_m, inv_i)
    f[:, :] = 0.0
    t[:, :] = 0.0
    buf = np.empty((CONTACT_ROWS, CONTACT_BLOCK + BUF_PAD))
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
