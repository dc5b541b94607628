"""Scenes: the plain description of one simulation, built from a config mapping.

A scene names the contact law, the Verlet skin, the FIRE parameters and the list of
optional effects (see :mod:`loosejam.dem.effects`); the particles and box live in a
:class:`loosejam.dem.State`. The engine compiles its step from exactly the named
effects: ``Scene.law_record()`` and ``Scene.effect_records()`` are the typed records
passed to the kernels, and their *types* select the kernel specialisation.

Config (all keys optional; units d_l, eps, t0 = sqrt(m d_l^2/eps))::

    law: hertz            # or harmonic
    eps: 1.0
    skin: 0.3             # Verlet skin, d_l (spec default)
    mass: unit            # unit (m = 1) or density (m = (d/d_l)^3); I = m d^2 / 10
    effects: []           # e.g. [viscous_damping] or [{name: viscous_damping, gamma: 0.5}],
                          # [{name: friction, mu: 0.5}]
    fire: {dt_start: 0.02, dt_max: 0.2, dt_min: 4e-4, n_delay: 20, f_inc: 1.1,
           f_dec: 0.5, alpha_start: 0.25, f_alpha: 0.99, max_uphill: 2000,
           initial_delay: true, max_displacement: 0.1}
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any, NamedTuple

import numpy as np

from loosejam.dem.effects import EFFECTS, make_effect, spec_of
from loosejam.dem.laws import DEFAULT_LAW, LAWS, make_law

__all__ = ["MASSES", "FireParams", "Scene"]

#: the ``mass`` key's values: m = 1 for every sphere, or m = (d / d_l)^3 (uniform density).
MASSES = ("unit", "density")


class FireConstants(NamedTuple):
    """FIRE parameters with defaults resolved, as passed to the kernel."""

    dt_start: float
    dt_max: float
    dt_min: float
    n_delay: int
    f_inc: float
    f_dec: float
    alpha_start: float
    f_alpha: float
    max_uphill: int
    initial_delay: bool
    max_displacement: float


@dataclass(frozen=True)
class FireParams:
    """FIRE 2.0 parameters (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)).

    Defaults are LAMMPS's ``min_style fire``: dt_max = 10 dt_start, dt_min =
    0.02 dt_start, N_delay = 20, f_inc = 1.1, f_dec = 0.5, alpha_0 = 0.25,
    f_alpha = 0.99, at most 2000 consecutive uphill (P <= 0) steps, no dt decrease
    during the first N_delay steps. ``max_displacement`` (d_l) caps the step so that
    no particle moves further per step (LAMMPS ``dmax``), which keeps heavy-overlap
    starts stable. Times in t0. Raises ValueError naming the offending field.
    """

    dt_start: float = 0.02
    dt_max: float | None = None
    dt_min: float | None = None
    n_delay: int = 20
    f_inc: float = 1.1
    f_dec: float = 0.5
    alpha_start: float = 0.25
    f_alpha: float = 0.99
    max_uphill: int = 2000
    initial_delay: bool = True
    max_displacement: float = 0.1

    def __post_init__(self) -> None:
        positive = ["dt_start", "f_inc", "max_displacement"]
        for name in positive:
            val = getattr(self, name)
            if not np.isfinite(val) or val <= 0:
                raise ValueError(f"fire.{name} must be finite and > 0, got {val}")
        for name in ("dt_max", "dt_min"):
            val = getattr(self, name)
            if val is not None and (not np.isfinite(val) or val <= 0):
                raise ValueError(f"fire.{name} must be finite and > 0, got {val}")
        for name in ("f_dec", "alpha_start", "f_alpha"):
            val = getattr(self, name)
            if not 0.0 < val <= 1.0:
                raise ValueError(f"fire.{name} must be in (0, 1], got {val}")
        for name in ("n_delay", "max_uphill"):
            val = getattr(self, name)
            if int(val) != val or val < 0:
                raise ValueError(f"fire.{name} must be an integer >= 0, got {val}")

    def constants(self) -> FireConstants:
        """Resolved constants for the kernel."""
        dt_max = 10.0 * self.dt_start if self.dt_max is None else self.dt_max
        dt_min = 0.02 * self.dt_start if self.dt_min is None else self.dt_min
        return FireConstants(
            float(self.dt_start),
            float(dt_max),
            float(dt_min),
            int(self.n_delay),
            float(self.f_inc),
            float(self.f_dec),
            float(self.alpha_start),
            float(self.f_alpha),
            int(self.max_uphill),
            bool(self.initial_delay),
            float(self.max_displacement),
        )


def _effect_entry(entry: Any):
    if isinstance(entry, str):
        return make_effect(entry, {})
    if isinstance(entry, Mapping) and "name" in entry:
        return make_effect(str(entry["name"]), entry)
    raise ValueError(f"effects: each entry is a name or a mapping with 'name', got {entry!r}")


@dataclass(frozen=True)
class Scene:
    """Contact law, skin, masses, FIRE parameters and effects of one simulation.

    ``effects`` holds the effects' parameter records (NamedTuples), in order; ``mass``
    is "unit" (m = 1, the default) or "density" (m = d^3 in units of d_l), moments of
    inertia I = m d^2 / 10 (solid spheres). Build it with :meth:`from_config`.
    Raises ValueError naming the offending key.
    """

    law: str = DEFAULT_LAW
    eps: float = 1.0
    skin: float = 0.3
    effects: tuple = ()
    fire: FireParams = field(default_factory=FireParams)
    mass: str = "unit"

    def __post_init__(self) -> None:
        if self.law not in LAWS:
            raise ValueError(f"law must be one of {sorted(LAWS)}, got {self.law!r}")
        make_law(self.law, self.eps)
        if not np.isfinite(self.skin) or self.skin <= 0.0:
            raise ValueError(f"skin must be finite and > 0, got {self.skin}")
        if self.mass not in MASSES:
            raise ValueError(f"mass must be one of {list(MASSES)}, got {self.mass!r}")
        names = [spec_of(e).name for e in self.effects]
        if len(set(names)) != len(names):
            raise ValueError(f"effects: each effect may be named once, got {names}")

    @classmethod
    def from_config(cls, config: Mapping[str, Any] | None = None) -> Scene:
        """Scene from a mapping with keys law, eps, skin, mass, effects, fire (all optional)."""
        config = dict(config or {})
        allowed = {"law", "eps", "skin", "mass", "effects", "fire"}
        extra = set(config) - allowed
        if extra:
            raise ValueError(f"scene: unknown keys {sorted(extra)}, allowed {sorted(allowed)}")
        fire_cfg = dict(config.get("fire") or {})
        fire_names = {f.name for f in fields(FireParams)}
        bad = set(fire_cfg) - fire_names
        if bad:
            raise ValueError(f"fire: unknown keys {sorted(bad)}, allowed {sorted(fire_names)}")
        effects = tuple(_effect_entry(e) for e in (config.get("effects") or ()))
        return cls(
            law=str(config.get("law", cls.law)),
            eps=float(config.get("eps", cls.eps)),
            skin=float(config.get("skin", cls.skin)),
            effects=effects,
            fire=FireParams(**fire_cfg),
            mass=str(config.get("mass", cls.mass)),
        )

    @property
    def effect_names(self) -> tuple[str, ...]:
        """Names of the effects, in order."""
        return tuple(spec_of(e).name for e in self.effects)

    @property
    def needs_velocities(self) -> bool:
        """Whether any named effect needs (persistent) particle velocities."""
        return any(spec_of(e).needs_velocities for e in self.effects)

    @property
    def rotates(self) -> bool:
        """Whether the scene integrates rotation (an effect with torques: friction)."""
        return any(spec_of(e).rotates for e in self.effects)

    @property
    def pair_state_size(self) -> int:
        """Doubles of per-contact state the scene's effects keep (0: frictionless)."""
        return sum(spec_of(e).pair_state for e in self.effects)

    @property
    def rigid_body(self) -> bool:
        """Whether the dynamics needs the rigid-body kernel (rotation or masses != 1)."""
        return self.rotates or self.mass != "unit" or self.pair_state_size > 0

    def law_record(self):
        """The typed law record passed to the kernels."""
        return make_law(self.law, self.eps)

    def effect_records(self, *, minimisation: bool = False) -> tuple:
        """The typed effect records passed to the kernels.

        With ``minimisation`` the dynamics-only effects (damping) are left out: FIRE
        provides its own dissipation, and a minimum does not depend on them.
        """
        if minimisation:
            return tuple(e for e in self.effects if not spec_of(e).dynamics_only)
        return tuple(self.effects)


def known_effects() -> list[str]:
    """Names of the registered effects."""
    return sorted(EFFECTS)
