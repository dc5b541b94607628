"""Viscous damping, F_i += -gamma v_i (and T_i += -gamma_rot w_i when the scene rotates).

Units: gamma in m / t0 (t0 = sqrt(m d_l^2 / eps)); with m = 1 the velocity decays as
exp(-gamma t) without contacts. gamma_rot in m d_l^2 / t0 (a torque per angular
velocity); it defaults to the number gamma, and acts only in a scene that integrates
rotation (one with friction). Reference: LAMMPS ``fix viscous`` (translation) and
``fix viscous/sphere`` (rotation, T = -gamma w); in the velocity-Verlet kernels it acts
on the half-step velocities (first-order in gamma dt).
Config: ``{"name": "viscous_damping", "gamma": 0.5, "gamma_rot": 0.5}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from loosejam.dem.effects.registry import EffectSpec, register_effect


class ViscousDamping(NamedTuple):
    """Damping coefficients gamma >= 0 (m / t0) and gamma_rot >= 0 (m d_l^2 / t0)."""

    gamma: float = 0.5
    gamma_rot: float = 0.5


def from_config(config: Mapping[str, Any]) -> ViscousDamping:
    """Record from ``{"gamma": float, "gamma_rot": float}`` (gamma_rot defaults to gamma).

    Raises ValueError naming a bad key or value.
    """
    extra = set(config) - {"name", "gamma", "gamma_rot"}
    if extra:
        raise ValueError(f"viscous_damping: unknown keys {sorted(extra)}, allowed "
                         f"['gamma', 'gamma_rot']")
    gamma = float(config.get("gamma", ViscousDamping._field_defaults["gamma"]))
    if not np.isfinite(gamma) or gamma < 0.0:
        raise ValueError(f"viscous_damping: gamma must be finite and >= 0, got {gamma}")
    gamma_rot = config.get("gamma_rot")
    gamma_rot = gamma if gamma_rot is None else float(gamma_rot)
    if not np.isfinite(gamma_rot) or gamma_rot < 0.0:
        raise ValueError(f"viscous_damping: gamma_rot must be finite and >= 0, got {gamma_rot}")
    return ViscousDamping(gamma, gamma_rot)


def particle_force(eff, i, x, v, f):
    f[i, 0] -= eff.gamma * v[i, 0]
    f[i, 1] -= eff.gamma * v[i, 1]
    f[i, 2] -= eff.gamma * v[i, 2]


def particle_torque(eff, i, w, t):
    t[i, 0] -= eff.gamma_rot * w[i, 0]
    t[i, 1] -= eff.gamma_rot * w[i, 1]
    t[i, 2] -= eff.gamma_rot * w[i, 2]


register_effect(
    EffectSpec(
        name="viscous_damping",
        params_type=ViscousDamping,
        from_config=from_config,
        needs_velocities=True,
        dynamics_only=True,
        particle_force=particle_force,
        conservative=False,
        particle_torque=particle_torque,
    )
)
