"""The effects registry: ``EffectSpec``, ``register_effect`` and the numba overloads that
expand a scene's effects inside the kernels (see :mod:`loosejam.dem.effects` for the
abstraction). Effect modules import it and register themselves; it imports none of
them, so the package has no import circle.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from numba import literal_unroll, types
from numba.extending import overload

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
]


@dataclass(frozen=True)
class EffectSpec:
    """Registration record of an effect (see the module docstring).

    ``needs_velocities``: the effect reads v; ``dynamics_only``: left out of
    minimisations (a minimum does not depend on it); ``conservative``: False for an
    effect with no energy (friction, damping): a minimiser refuses a scene with one
    that is not also ``dynamics_only``; ``rotates``: the scene needs angular
    velocities and torques; ``pair_state``: doubles kept per contact (>= 0).
    """

    name: str
    params_type: type
    from_config: Callable[[Mapping[str, Any]], Any]
    needs_velocities: bool = False
    dynamics_only: bool = False
    particle_force: Callable | None = None
    pair_force: Callable | None = None
    conservative: bool = True
    rotates: bool = False
    pair_state: int = 0
    tangential_force: Callable | None = None
    particle_torque: Callable | None = None


EFFECTS: dict[str, EffectSpec] = {}
_BY_TYPE: dict[type, EffectSpec] = {}


def register_effect(spec: EffectSpec) -> None:
    """Make an effect available to scenes under ``spec.name``.

    The record class must be importable by name (a module of a package, not
    ``__main__``): numba's on-disk cache index pickles the record types of all
    compiled specialisations, and every process that loads it must find them.
    Raises ValueError otherwise.
    """
    module = getattr(spec.params_type, "__module__", "__main__")
    if module == "__main__" or not module.startswith("loosejam."):
        raise ValueError(
            f"effect {spec.name!r}: record class must live in an importable loosejam "
            f"module, not {module!r} (numba's cache index pickles its type)"
        )
    EFFECTS[spec.name] = spec
    _BY_TYPE[spec.params_type] = spec


def make_effect(name: str, config: Mapping[str, Any]):
    """Build the parameter record of effect ``name`` from its config mapping.

    Raises ValueError (naming ``effects``) for an unknown effect name.
    """
    if name not in EFFECTS:
        raise ValueError(f"effects: unknown effect {name!r}, known: {sorted(EFFECTS)}")
    return EFFECTS[name].from_config(config)


def spec_of(record) -> EffectSpec:
    """The registration of an effect record."""
    return _BY_TYPE[type(record)]


def _spec_of_type(ty) -> EffectSpec | None:
    if isinstance(ty, types.BaseNamedTuple):
        return _BY_TYPE.get(ty.instance_class)
    return None


# The Python bodies of the stubs below serve NUMBA_DISABLE_JIT=1 runs; compiled
# kernels use the overloads, resolved from the record types at compile time.


def _particle_force(eff, i, x, v, f):
    hook = spec_of(eff).particle_force
    if hook is not None:
        hook(eff, i, x, v, f)


@overload(_particle_force)
def _ov_particle_force(eff, i, x, v, f):
    spec = _spec_of_type(eff)
    if spec is None:
        return None
    if spec.particle_force is None:
        return lambda eff, i, x, v, f: None
    return spec.particle_force


def apply_particle_forces(effects, i, x, v, f):
    """Add every effect's particle force to f[i]."""
    for eff in effects:
        _particle_force(eff, i, x, v, f)


@overload(apply_particle_forces)
def _ov_apply_particle_forces(effects, i, x, v, f):
    if not isinstance(effects, types.BaseTuple):
        return None
    if len(effects) == 0:
        return lambda effects, i, x, v, f: None

    def impl(effects, i, x, v, f):
        for eff in literal_unroll(effects):
            _particle_force(eff, i, x, v, f)

    return impl


def has_pair_forces(effects):
    """Compile-time constant: does any effect in the tuple define a pair force?"""
    return any(spec_of(e).pair_force is not None for e in effects)


@overload(has_pair_forces)
def _ov_has_pair_forces(effects):
    if not isinstance(effects, types.BaseTuple):
        return None
    flag = any((s := _spec_of_type(t)) is not None and s.pair_force is not None for t in effects)
    if flag:
        return lambda effects: True
    return lambda effects: False


def _pair_force(eff, i, j, dx, dy, dz, r, sigma, x, v):
    hook = spec_of(eff).pair_force
    if hook is None:
        return 0.0, 0.0, 0.0
    return hook(eff, i, j, dx, dy, dz, r, sigma, x, v)


@overload(_pair_force)
def _ov_pair_force(eff, i, j, dx, dy, dz, r, sigma, x, v):
    spec = _spec_of_type(eff)
    if spec is None:
        return None
    if spec.pair_force is None:
        return lambda eff, i, j, dx, dy, dz, r, sigma, x, v: (0.0, 0.0, 0.0)
    return spec.pair_force


def apply_pair_forces(effects, i, j, dx, dy, dz, r, sigma, x, v):
    """Sum of the effects' pair forces on j from i."""
    fx = fy = fz = 0.0
    for eff in effects:
        gx, gy, gz = _pair_force(eff, i, j, dx, dy, dz, r, sigma, x, v)
        fx += gx
        fy += gy
        fz += gz
    return fx, fy, fz


@overload(apply_pair_forces)
def _ov_apply_pair_forces(effects, i, j, dx, dy, dz, r, sigma, x, v):
    if not isinstance(effects, types.BaseTuple):
        return None
    if len(effects) == 0:
        return lambda effects, i, j, dx, dy, dz, r, sigma, x, v: (0.0, 0.0, 0.0)

    def impl(effects, i, j, dx, dy, dz, r, sigma, x, v):
        fx = 0.0
        fy = 0.0
        fz = 0.0
        for eff in literal_unroll(effects):
            gx, gy, gz = _pair_force(eff, i, j, dx, dy, dz, r, sigma, x, v)
            fx += gx
            fy += gy
            fz += gz
        return fx, fy, fz

    return impl


def _particle_torque(eff, i, w, t):
    hook = spec_of(eff).particle_torque
    if hook is not None:
        hook(eff, i, w, t)


@overload(_particle_torque)
def _ov_particle_torque(eff, i, w, t):
    spec = _spec_of_type(eff)
    if spec is None:
        return None
    if spec.particle_torque is None:
        return lambda eff, i, w, t: None
    return spec.particle_torque


def apply_particle_torques(effects, i, w, t):
    """Add every effect's particle torque to t[i]."""
    for eff in effects:
        _particle_torque(eff, i, w, t)


@overload(apply_particle_torques)
def _ov_apply_particle_torques(effects, i, w, t):
    if not isinstance(effects, types.BaseTuple):
        return None
    if len(effects) == 0:
        return lambda effects, i, w, t: None

    def impl(effects, i, w, t):
        for eff in literal_unroll(effects):
            _particle_torque(eff, i, w, t)

    return impl


def has_tangential_forces(effects):
    """Compile-time constant: does any effect in the tuple define a tangential force?"""
    return any(spec_of(e).tangential_force is not None for e in effects)


@overload(has_tangential_forces)
def _ov_has_tangential_forces(effects):
    if not isinstance(effects, types.BaseTuple):
        return None
    flag = any((s := _spec_of_type(t)) is not None and s.tangential_force is not None
               for t in effects)
    if flag:
        return lambda effects: True
    return lambda effects: False


def _state_size(eff):
    return spec_of(eff).pair_state


@overload(_state_size)
def _ov_state_size(eff):
    spec = _spec_of_type(eff)
    if spec is None:
        return None
    size = int(spec.pair_state)
    return lambda eff: size


def pair_state_size(effects):
    """Compile-time constant: doubles of per-contact state the effects keep in all."""
    return sum(spec_of(e).pair_state for e in effects)


@overload(pair_state_size)
def _ov_pair_state_size(effects):
    if not isinstance(effects, types.BaseTuple):
        return None
    size = sum(int(s.pair_state) for t in effects if (s := _spec_of_type(t)) is not None)
    return lambda effects: size


def _tangential(eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance):
    hook = spec_of(eff).tangential_force
    if hook is None:
        return 0.0, 0.0, 0.0, False
    return hook(eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance)


# inlined into the caller's loop (numba IR), so that the frictional block vectorises
@overload(_tangential, inline="always")
def _ov_tangential(eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance):
    spec = _spec_of_type(eff)
    if spec is None:
        return None
    if spec.tangential_force is None:
        return lambda eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance: (
            0.0, 0.0, 0.0, False)
    return spec.tangential_force


def apply_tangential_forces(effects, s, k, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt,
                            advance):
    """Sum of the effects' tangential forces on i at listed pair k, and whether any slides.

    Each effect reads its own rows of the per-contact state ``s`` (K, len(idx)) (offsets
    in the order of the tuple); ``touching`` False: no force, state kept."""
    ftx = fty = ftz = 0.0
    sliding = False
    c0 = 0
    for eff in effects:
        gx, gy, gz, g_sl = _tangential(eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn,
                                       kn, dt, advance)
        ftx += gx
        fty += gy
        ftz += gz
        sliding = sliding | g_sl
        c0 += _state_size(eff)
    return ftx, fty, ftz, sliding


@overload(apply_tangential_forces, inline="always")
def _ov_apply_tangential_forces(effects, s, k, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt,
                                advance):
    if not isinstance(effects, types.BaseTuple):
        return None
    # One statement per effect with its state offset as a constant (literal_unroll
    # cannot be inlined): the whole sum is inlined into the caller's loop.
    args = "s, k, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance"
    lines = [f"def impl(effects, {args}):", "    ftx = 0.0", "    fty = 0.0", "    ftz = 0.0",
             "    sliding = False"]
    c0 = 0
    for q, ty in enumerate(effects):
        spec = _spec_of_type(ty)
        lines += [f"    gx, gy, gz, g_sl = _tangential(effects[{q}], s, k, {c0}, touching, nx, ny,"
                  " nz, ux, uy, uz, fn, kn, dt, advance)",
                  "    ftx += gx", "    fty += gy", "    ftz += gz", "    sliding = sliding | g_sl"]
        c0 += int(spec.pair_state) if spec is not None else 0
    lines.append("    return ftx, fty, ftz, sliding")
    scope = {"_tangential": _tangential}
    exec("\n".join(lines), scope)
    return scope["impl"]


