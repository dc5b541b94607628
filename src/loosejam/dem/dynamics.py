"""Damped dynamics: velocity Verlet with the scene's effects (e.g. viscous damping).

A scene that rotates (friction) or whose masses are not 1 runs the rigid-body kernel
of :mod:`loosejam.dem.rotation` instead (translation and rotation, per-contact state);
the kernel below is the frictionless unit-mass one and takes none of that.

Scheme: leapfrog form of velocity Verlet (Allen & Tildesley, 2nd ed., Sec. 3.2),
m = 1: v <- v + dt F / 2 (first step only), then per step x <- x + dt v, forces,
v <- v + dt F (the closing and the next opening half kick fused), and a final
v <- v - dt F / 2 to report full-step velocities. Velocity-dependent effects
(damping) see the half-step velocity, as LAMMPS ``fix viscous``: first order in
gamma dt. One force pass and one update pass per step, like FIRE.
Units: dt in t0 = sqrt(m d_l^2 / eps), energies eps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from loosejam.dem.common import first_pass, prepare_cache
from loosejam.dem.forces import NO_UPDATE, evaluate_sorted, forces_of
from loosejam.dem.neighbours import Displacements, must_rebuild, rebuild_list, top_two
from loosejam.dem.rotation import rigid_dynamics_kernel
from loosejam.dem.scene import Scene
from loosejam.dem.state import PairState, State

__all__ = ["DynamicsResult", "dynamics_kernel", "run_dynamics"]


@njit(cache=True)
def dynamics_kernel(nl, v, f, law, effects, dt, n_steps, rebuild_first):
    """Run n_steps of velocity Verlet on the cell-sorted record ``nl`` (a
    :class:`~loosejam.dem.neighbours.VerletArrays`; v, f (N, 3) in its order).

    Returns (nl, rebuilds, potential energy, kinetic energy); nl's idx and rows may be
    reallocated by a rebuild.
    """
    x, xref = nl.x, nl.xref
    n = x.shape[0]
    nl, disp, n_rebuilds, buf, sums = first_pass(nl, v, f, law, effects, rebuild_first)
    energy = sums.energy
    for step in range(n_steps):
        kick = 0.5 * dt if step == 0 else dt
        a1 = 0.0
        a2 = 0.0
        for i in range(n):
            vx = v[i, 0] + kick * f[i, 0]
            vy = v[i, 1] + kick * f[i, 1]
            vz = v[i, 2] + kick * f[i, 2]
            px = x[i, 0] + dt * vx
            py = x[i, 1] + dt * vy
            pz = x[i, 2] + dt * vz
            x[i, 0], x[i, 1], x[i, 2] = px, py, pz
            v[i, 0], v[i, 1], v[i, 2] = vx, vy, vz
            f[i, 0] = 0.0
            f[i, 1] = 0.0
            f[i, 2] = 0.0
            ux = px - xref[i, 0]
            uy = py - xref[i, 1]
            uz = pz - xref[i, 2]
            a1, a2 = top_two(ux * ux + uy * uy + uz * uz, a1, a2)
        disp = Displacements(a1, a2, disp.growth)
        if must_rebuild(disp, nl.skin):
            nl, disp, n_rebuilds = rebuild_list(nl, v, n_rebuilds)
        energy = forces_of(nl, v, f, law, effects, buf, NO_UPDATE).energy
    ekin = 0.0
    if n_steps > 0:
        for i in range(n):
            for a in range(3):
                v[i, a] += 0.5 * dt * f[i, a]
                ekin += 0.5 * v[i, a] * v[i, a]
    else:
        for i in range(n):
            for a in range(3):
                ekin += 0.5 * v[i, a] * v[i, a]
    return nl, n_rebuilds, energy, ekin


@dataclass(frozen=True)
class DynamicsResult:
    """Outcome of :func:`run_dynamics`.

    potential_energy (contact law, eps), kinetic_energy (translational, eps),
    rotational_kinetic_energy (sum I w^2 / 2, eps; 0 without rotation), pressure and
    stress (virial of the full contact force, normal and tangential, eps/d_l^3,
    positive in compression), steps, n_rebuilds (Verlet), n_contacts (pairs with
    r < sigma_ij), sliding_fraction (contacts at the Coulomb limit / contacts; 0 without
    friction or contacts), forces and torques (N, 3; contact forces and torques of the
    final configuration, effects such as damping excluded, in eps/d_l and eps; torques
    None unless the scene rotates): e.g. max_i |T_i| / d_i for a stability test.
    """

    potential_energy: float
    kinetic_energy: float
    pressure: float
    stress: np.ndarray
    steps: int
    n_rebuilds: int
    rotational_kinetic_energy: float = 0.0
    sliding_fraction: float = 0.0
    n_contacts: int = 0
    forces: np.ndarray | None = None
    torques: np.ndarray | None = None


def run_dynamics(state: State, scene: Scene, *, n_steps: int, dt: float) -> DynamicsResult:
    """Advance ``state`` by n_steps of velocity Verlet with the scene's effects.

    Units: dt in t0. Creates ``state.velocities`` (zeros) if absent, and for a scene
    that rotates (friction) ``state.angular_velocities``; positions, velocities,
    angular velocities and the per-contact state (``state.pair_state``) are updated in
    place. Damping is an effect of the scene, e.g.
    ``Scene.from_config({"effects": [{"name": "viscous_damping", "gamma": 0.5}]})``;
    friction ``{"name": "friction", "mu": 0.5}`` (:mod:`loosejam.dem.rotation`).
    Between calls the box and diameters may change (``State.set_box``,
    ``State.scale_diameters``): the contacts' springs are kept by particle ids.
    Time step with friction: resolve the normal, tangential and rotational contact
    frequencies (docs/dem.md, "Friction").
    Raises ValueError (naming the argument) for n_steps < 0, dt <= 0, or a box side
    <= 2 max(d).
    """
    if int(n_steps) != n_steps or n_steps < 0:
        raise ValueError(f"n_steps must be an integer >= 0, got {n_steps}")
    if not np.isfinite(dt) or dt <= 0.0:
        raise ValueError(f"dt must be finite and > 0, got {dt}")
    cache, rebuild_first = prepare_cache(state, scene.skin)
    if state.velocities is None:
        state.velocities = np.zeros((state.n, 3))
    if scene.rigid_body:
        return _run_rigid(state, scene, cache, rebuild_first, int(n_steps), float(dt))
    v = np.ascontiguousarray(state.velocities[cache.perm])
    f = np.zeros((state.n, 3))
    law = scene.law_record()
    nl, n_rebuilds, _, ekin = dynamics_kernel(cache.arrays(), v, f, law, scene.effect_records(),
                                              float(dt), int(n_steps), rebuild_first)
    cache.adopt(nl)
    cache.store(state.positions)
    state.velocities[cache.perm] = v
    state._neighbours = cache
    ev = evaluate_sorted(cache, law)
    return DynamicsResult(
        potential_energy=ev.energy,
        kinetic_energy=float(ekin),
        pressure=ev.pressure,
        stress=ev.stress,
        steps=int(n_steps),
        n_rebuilds=int(n_rebuilds),
        n_contacts=ev.n_contacts,
        forces=ev.forces,
    )


def _run_rigid(state: State, scene: Scene, cache, rebuild_first: bool, n_steps: int,
               dt: float) -> DynamicsResult:
    perm = cache.perm
    v = np.ascontiguousarray(state.velocities[perm])
    if scene.rotates:
        if state.angular_velocities is None:
            state.angular_velocities = np.zeros((state.n, 3))
        w = np.ascontiguousarray(state.angular_velocities[perm])
    else:
        w = np.zeros((state.n, 3))
    size = scene.pair_state_size
    carry = PairState.carried(state, size)
    f = np.zeros((state.n, 3))
    t = np.zeros((state.n, 3))
    stress = np.zeros((3, 3))
    law = scene.law_record()
    nl, n_rebuilds, energy, ekin, erot, ncont, nslide, ci, cj, cv = rigid_dynamics_kernel(
        cache.arrays(), v, w, f, t, law, scene.effect_records(), scene.mass == "density", dt,
        n_steps, rebuild_first, carry.i, carry.j, np.ascontiguousarray(carry.values), stress)
    cache.adopt(nl)
    cache.store(state.positions)
    perm = cache.perm  # the kernel's rebuilds re-sort in place
    state.velocities[perm] = v
    if scene.rotates:
        state.angular_velocities[perm] = w
    state.pair_state = PairState(ci, cj, cv) if size else None
    state._neighbours = cache
    stress /= state.volume
    forces = np.empty_like(f)
    forces[perm] = f
    torques = None
    if scene.rotates:
        torques = np.empty_like(t)
        torques[perm] = t
    return DynamicsResult(
        potential_energy=float(energy),
        kinetic_energy=float(ekin),
        pressure=float(np.trace(stress) / 3.0),
        stress=stress,
        steps=n_steps,
        n_rebuilds=int(n_rebuilds),
        rotational_kinetic_energy=float(erot),
        sliding_fraction=float(nslide / ncont) if ncont else 0.0,
        n_contacts=int(ncont),
        forces=forces,
        torques=torques,
    )
