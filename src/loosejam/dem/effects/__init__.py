"""Optional effects: what a scene may add to the bare contact-law step.

Abstraction. An *effect* is a module that defines

1. a parameter record, a ``typing.NamedTuple`` subclass (its fields are the effect's
   parameters and, if it needs any, its state arrays);
2. ``from_config(dict) -> record``, validating its keys;
3. plain-Python hook implementations that numba compiles into the kernels:

   * ``particle_force(eff, i, x, v, f)``: add a force to ``f[i]`` once the contact
     forces on particle i are complete (damping, gravity, walls);
   * ``pair_force(eff, i, j, dx, dy, dz, r, sigma, x, v) -> (fx, fy, fz)``: an extra
     central-or-not force on j from i (on i the opposite) for every pair in contact
     (r < sigma), with (dx, dy, dz) = x_j - x_i (minimum image), no state;
   * ``tangential_force(eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt,
     advance) -> (ftx, fty, ftz, sliding)``: a force on i acting at the contact point of
     the listed pair k (its opposite on j; the rigid-body kernel of
     :mod:`loosejam.dem.rotation` turns it into torques on both), from the unit normal
     n (i to j), the slip velocity u of i against j at the contact point, the normal
     force magnitude fn and the law's incremental stiffness kn = dF_n/d(overlap). The
     effect's per-contact state is ``s[c0:c0 + pair_state, k]`` (k unsigned); it may
     update it only when ``advance`` (not in the opening pass of a run) and
     ``touching``. ``sliding``: at a Coulomb-type limit. The kernel calls it for every
     listed pair of a block in one vectorised loop (the hook is inlined): it must be
     branch-free (selects, not ``if``) and, for a pair not ``touching`` (whose other
     arguments may be meaningless), return (0, 0, 0, False) and keep the state;
   * ``particle_torque(eff, i, w, t)``: add a torque to ``t[i]`` from the angular
     velocity ``w[i]`` (rotational damping), in the rigid-body kernel only;

4. one call ``register_effect(EffectSpec(...))``, and one import line in this file.

How the engine specialises. The kernels take the scene's effects as a tuple of these
records. ``apply_particle_forces(effects, ...)`` and ``apply_pair_forces(...)`` are
numba ``@overload`` functions, resolved while the kernel is compiled from the *types*
in the tuple: for the empty tuple (the frictionless jamming scene) they expand to
nothing, and ``has_pair_forces(effects)`` is the compile-time constant False, so the
pair branch is folded away by LLVM. A scene's kernel is therefore a separate
specialisation (visible in ``kernel.signatures``, e.g. ``Tuple(())`` vs.
``UniTuple(ViscousDamping(float64 x 2), 1)``) that contains exactly the named effects,
and is cached on disk by numba (``cache=True``) like any other signature.

Per-contact state. An effect declares ``pair_state`` (doubles kept per contact) in its
``EffectSpec``; the neighbour list keeps the scene's total, one row per listed pair,
and carries it through every Verlet rebuild (spatial re-sort included) and between
runs (stored on the state by particle ids, so that box and diameter changes keep it;
:mod:`loosejam.dem.neighbours`). The state of a pair is taken as i's against j and
antisymmetric under exchange (a relative displacement): when a rebuild lists the pair
the other way round, its state is negated. The frictionless kernels never see any of
it: a scene without such an effect runs the kernels of :mod:`loosejam.dem.dynamics`
and :mod:`loosejam.dem.fire`, which take no per-contact arrays.

Energies report the contact law alone (a tangential spring's energy is not included);
with a tangential effect the pressure and stress are the virial of the full contact
force (:mod:`loosejam.dem.rotation`).
"""

from loosejam.dem.effects.registry import (
    EFFECTS,
    EffectSpec,
    apply_pair_forces,
    apply_particle_forces,
    apply_particle_torques,
    apply_tangential_forces,
    has_pair_forces,
    has_tangential_forces,
    make_effect,
    pair_state_size,
    register_effect,
    spec_of,
)

__all__ = [
    "EFFECTS",
    "EffectSpec",
    "apply_pair_forces",
    "apply_particle_forces",
    "apply_particle_torques",
    "apply_tangential_forces",
    "has_pair_forces",
    "has_tangential_forces",
    "make_effect",
    "pair_state_size",
    "register_effect",
    "spec_of",
]

# Built-in effects register themselves on import; a new effect adds one line here.
from loosejam.dem.effects import friction, viscous_damping  # noqa: F401
