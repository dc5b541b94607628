"""Viscous damping, F_i += -gamma v_i: the dissipation of a damped-dynamics scene.

Units: gamma in m / t0 (t0 = sqrt(m d_l^2 / eps)); with m = 1 the velocity decays as
exp(-gamma t) without contacts. Reference: the "fix viscous" term of LAMMPS; in the
velocity-Verlet kernel it acts on the half-step velocity (first-order in gamma dt).
Config: ``{"name": "viscous_damping", "gamma": 0.5}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from loosejam.dem.effects import EffectSpec, register_effect


class ViscousDamping(NamedTuple):
    """Damping coefficient gamma >= 0 (m / t0)."""

    gamma: float = 0.5


def from_config(config: Mapping[str, Any]) -> ViscousDamping:
    """Record from ``{"gamma": float}``; raises ValueError naming a bad key or value."""
    extra = set(config) - {"name", "gamma"}
    if extra:
        raise ValueError(f"viscous_damping: unknown keys {sorted(extra)}")
    gamma = float(config.get("gamma", ViscousDamping._field_defaults["gamma"]))
    if not np.isfinite(gamma) or gamma < 0.0:
        raise ValueError(f"viscous_damping: gamma must be finite and >= 0, got {gamma}")
    return ViscousDamping(gamma)


def particle_force(eff, i, x, v, f):
    f[i, 0] -= eff.gamma * v[i, 0]
    f[i, 1] -= eff.gamma * v[i, 1]
    f[i, 2] -= eff.gamma * v[i, 2]


register_effect(
    EffectSpec(
        name="viscous_damping",
        params_type=ViscousDamping,
        from_config=from_config,
        needs_velocities=True,
        dynamics_only=True,
        particle_force=particle_force,
    )
)
