"""Relaxing a frictional packing to mechanical equilibrium: FIRE on translation and rotation.

A frictional packing has no energy to minimise (the tangential springs carry history
and the Coulomb limit dissipates), so :func:`loosejam.dem.minimise` refuses it. Damped
dynamics does relax it, but the soft modes of a packing near jamming are overdamped
at any damping that also quiets the stiff ones: a relaxation then takes 1e5-1e6 steps
(docs/jamming.md, "The frictional protocol"). FIRE's inertial relaxation (Bitzek et
al., PRL 97, 170201 (2006)) needs no damping: the dynamics of the frictional contacts
(the rigid-body kernel's contact pass, :func:`loosejam.dem.rotation.contact_pass`,
springs advanced with the slip of each step) with FIRE's velocity mixing and its
stop on P <= 0.

Scheme, per step, on the 6N generalised velocities (v, w) and forces (F, T), mixed in
mass-weighted coordinates (sqrt(m) v, sqrt(I) w; F / sqrt(m), T / sqrt(I)) so that
translation and rotation count alike:

* P = sum F.v + T.w (the power of the contact forces and torques);
* P > 0: after ``n_delay`` such steps in a row, dt <- min(f_inc dt, dt_max),
  alpha <- f_alpha alpha; P <= 0: dt <- max(f_dec dt, dt_min), alpha <- alpha_0,
  v = w = 0. There is no half step back (FIRE 2.0 steps back the positions, but a
  step back would leave the springs advanced by the step that is undone);
* kick v <- v + dt F/m, w <- w + dt T/I; mix v <- (1 - alpha) v + alpha (|v~|/|F~|) F/m
  and the same for w with T/I (|.~| the mass-weighted norms); drift x <- x + dt v with
  dt capped so that no particle moves more than ``max_displacement``;
* the contact pass at the new positions advances the springs with u_t dt.

The FIRE state (dt, alpha, steps with P > 0) is carried between calls, so a relaxation
run in chunks is the same as one run in one call. Units: d_l, eps, m = 1 (or d^3),
I = m d^2 / 10, t0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from loosejam.dem.common import prepare_cache
from loosejam.dem.forces import BUF_PAD, evaluate_sorted
from loosejam.dem.neighbours import (
    Displacements,
    displacements_since_build,
    extract_pair_state,
    insert_pair_state,
    must_rebuild,
    rebuild_list_carrying,
    top_two,
)
from loosejam.dem.rotation import CONTACT_BLOCK, CONTACT_ROWS, contact_pass, inverse_masses
from loosejam.dem.scene import FireParams, Scene
from loosejam.dem.state import PairState, State

__all__ = ["FireRigidState", "RelaxStep", "fire_rigid_kernel", "fire_rigid_steps"]


@njit(cache=True)
def fire_rigid_kernel(nl, v, w, f, t, law, effects, density, fc, dt, alpha, n_pos, n_steps,
                      rebuild_first, carry_i, carry_j, carry_v, stress):
    """Run n_steps of frictional FIRE (module docstring) on the cell-sorted record ``nl``.

    v, w: (N, 3) velocities and angular velocities in its order (kept from the previous
    call); f, t: work arrays; ``fc``: ``FireParams.constants()``; (dt, alpha, n_pos):
    the FIRE state; (carry_i, carry_j, carry_v): the per-contact state by particle ids
    at the start. A closing pass leaves in f, t the contact forces and torques at the
    final positions and in stress their virial (not divided by V). Returns (nl,
    rebuilds, dt, alpha, n_pos, energy, contacts, sliding contacts, the id-keyed state,
    sum of the normal contact force magnitudes).
    """
    x, xref = nl.x, nl.xref
    n = x.shape[0]
    n_rebuilds = 0
    disp = displacements_since_build(nl)
    if rebuild_first or must_rebuild(disp, nl.skin):
        empty = np.zeros((carry_v.shape[1], nl.idx.shape[0]))
        nl, disp, n_rebuilds, s = rebuild_list_carrying(nl, v, w, empty, n_rebuilds)
        x, xref = nl.x, nl.xref
    s = insert_pair_state(nl.start, nl.idx, nl.perm, carry_i, carry_j, carry_v)
    inv_m = np.empty(n)
    inv_i = np.empty(n)
    inverse_masses(nl.d, density, inv_m, inv_i)
    buf = np.empty((CONTACT_ROWS, CONTACT_BLOCK + BUF_PAD))
    f[:, :] = 0.0
    t[:, :] = 0.0
    energy, ncont, nslide = contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, False,
                                         False, stress)
    for _step in range(n_steps):
        power = 0.0
        for i in range(n):
            for a in range(3):
                power += f[i, a] * v[i, a] + t[i, a] * w[i, a]
        if power > 0.0:
            n_pos += 1
            if n_pos > fc.n_delay:
                dt = min(dt * fc.f_inc, fc.dt_max)
                alpha *= fc.f_alpha
        else:
            n_pos = 0
            dt = max(dt * fc.f_dec, fc.dt_min)
            alpha = fc.alpha_start
            v[:, :] = 0.0
            w[:, :] = 0.0
        vv = 0.0
        ff = 0.0
        for i in range(n):
            mi = 1.0 / inv_m[i]
            ii = 1.0 / inv_i[i]
            for a in range(3):
                v[i, a] += dt * f[i, a] * inv_m[i]
                w[i, a] += dt * t[i, a] * inv_i[i]
                vv += mi * v[i, a] * v[i, a] + ii * w[i, a] * w[i, a]
                ff += f[i, a] * f[i, a] * inv_m[i] + t[i, a] * t[i, a] * inv_i[i]
        c = alpha * np.sqrt(vv / ff) if ff > 0.0 else 0.0
        v2max = 0.0
        for i in range(n):
            for a in range(3):
                v[i, a] = (1.0 - alpha) * v[i, a] + c * f[i, a] * inv_m[i]
                w[i, a] = (1.0 - alpha) * w[i, a] + c * t[i, a] * inv_i[i]
            v2max = max(v2max, v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2])
        dte = dt
        if v2max > 0.0 and dt * np.sqrt(v2max) > fc.max_displacement:
            dte = fc.max_displacement / np.sqrt(v2max)
        a1 = 0.0
        a2 = 0.0
        for i in range(n):
            px = x[i, 0] + dte * v[i, 0]
            py = x[i, 1] + dte * v[i, 1]
            pz = x[i, 2] + dte * v[i, 2]
            x[i, 0], x[i, 1], x[i, 2] = px, py, pz
            ux = px - xref[i, 0]
            uy = py - xref[i, 1]
            uz = pz - xref[i, 2]
            a1, a2 = top_two(ux * ux + uy * uy + uz * uz, a1, a2)
        disp = Displacements(a1, a2, disp.growth)
        if must_rebuild(disp, nl.skin):
            nl, disp, n_rebuilds, s = rebuild_list_carrying(nl, v, w, s, n_rebuilds)
            x, xref = nl.x, nl.xref
            inverse_masses(nl.d, density, inv_m, inv_i)
        f[:, :] = 0.0
        t[:, :] = 0.0
        energy, ncont, nslide = contact_pass(nl, s, v, w, f, t, law, effects, buf, dte, True,
                                             False, stress)
    f[:, :] = 0.0
    t[:, :] = 0.0
    stress[:, :] = 0.0
    energy, ncont, nslide = contact_pass(nl, s, v, w, f, t, law, effects, buf, dt, False,
                                         True, stress)
    ci, cj, cv = extract_pair_state(nl.start, nl.idx, nl.perm, s)
    return nl, n_rebuilds, dt, alpha, n_pos, energy, ncont, nslide, ci, cj, cv


@dataclass
class FireRigidState:
    """FIRE's own state between chunks: time step (t0), mixing alpha, steps with P > 0."""

    dt: float
    alpha: float
    n_pos: int = 0


@dataclass(frozen=True)
class RelaxStep:
    """What one chunk of :func:`fire_rigid_steps` ends with.

    energy (eps, the normal contact law's), pressure and stress (virial of the full
    contact force, eps/d_l^3), n_contacts, sliding_fraction (contacts at the Coulomb
    limit / contacts), forces and torques (N, 3; contact forces eps/d_l and torques
    eps, original order), kinetic energy (translational plus rotational, eps), mean
    normal contact force (eps/d_l, from a frictionless evaluation of the positions;
    0 without contacts), steps, rebuilds.
    """

    energy: float
    pressure: float
    stress: np.ndarray
    n_contacts: int
    sliding_fraction: float
    forces: np.ndarray
    torques: np.ndarray
    kinetic_energy: float
    mean_contact_force: float
    steps: int
    n_rebuilds: int


def fire_rigid_steps(state: State, scene: Scene, fire: FireParams, fire_state: FireRigidState,
                     n_steps: int) -> RelaxStep:
    """Advance ``state`` by ``n_steps`` of frictional FIRE (module docstring), in place.

    ``scene``: the contact law, skin, masses and effects (friction; damping would be
    applied as well, so leave it out); ``fire``: dt_max, dt_min, n_delay, f_inc, f_dec,
    alpha_0, f_alpha, max_displacement (its dt_start is not read: ``fire_state`` holds
    the current dt); ``fire_state`` is updated in place. Velocities, angular velocities
    and springs are kept on the state (created as zeros if absent). Raises ValueError
    for n_steps < 0 or a box side <= 2 max(d).
    """
    if int(n_steps) != n_steps or n_steps < 0:
        raise ValueError(f"n_steps must be an integer >= 0, got {n_steps}")
    cache, rebuild_first = prepare_cache(state, scene.skin)
    if state.velocities is None:
        state.velocities = np.zeros((state.n, 3))
    if state.angular_velocities is None:
        state.angular_velocities = np.zeros((state.n, 3))
    perm = cache.perm
    v = np.ascontiguousarray(state.velocities[perm])
    w = np.ascontiguousarray(state.angular_velocities[perm])
    size = scene.pair_state_size
    carry = PairState.carried(state, size)
    f = np.zeros((state.n, 3))
    t = np.zeros((state.n, 3))
    stress = np.zeros((3, 3))
    law = scene.law_record()
    nl, n_rebuilds, dt, alpha, n_pos, energy, ncont, nslide, ci, cj, cv = fire_rigid_kernel(
        cache.arrays(), v, w, f, t, law, scene.effect_records(), scene.mass == "density",
        fire.constants(), float(fire_state.dt), float(fire_state.alpha), int(fire_state.n_pos),
        int(n_steps), rebuild_first, carry.i, carry.j, np.ascontiguousarray(carry.values),
        stress)
    fire_state.dt, fire_state.alpha, fire_state.n_pos = float(dt), float(alpha), int(n_pos)
    cache.adopt(nl)
    cache.store(state.positions)
    perm = cache.perm
    state.velocities[perm] = v
    state.angular_velocities[perm] = w
    state.pair_state = PairState(ci, cj, cv) if size else None
    state._neighbours = cache
    stress /= state.volume
    forces = np.empty_like(f)
    forces[perm] = f
    torques = np.empty_like(t)
    torques[perm] = t
    mass = state.diameters**3 if scene.mass == "density" else np.ones(state.n)
    inertia = mass * state.diameters**2 / 10.0
    kinetic = 0.5 * float(np.sum(mass[:, None] * state.velocities**2)
                          + np.sum(inertia[:, None] * state.angular_velocities**2))
    normal = evaluate_sorted(cache, law)
    return RelaxStep(
        energy=float(energy), pressure=float(np.trace(stress) / 3.0), stress=stress,
        n_contacts=int(ncont), sliding_fraction=float(nslide / ncont) if ncont else 0.0,
        forces=forces, torques=torques, kinetic_energy=kinetic,
        mean_contact_force=float(normal.mean_contact_force), steps=int(n_steps),
        n_rebuilds=int(n_rebuilds),
    )
