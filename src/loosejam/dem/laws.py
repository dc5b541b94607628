"""Normal contact laws between frictionless spheres.

A contact law is a small parameter record (a ``NamedTuple``) plus one pair function
``pair_energy_force(law, h, inv_sigma) -> (V, |F|)`` of the dimensionless overlap
h = 1 - r / sigma_ij (sigma_ij = (d_i + d_j) / 2, contact when h > 0).

* Hertz (the paper's): V = (2/5) eps h^(5/2), |F| = -dV/dr = (eps / sigma_ij) h^(3/2),
  computed as h * sqrt(h) (no ``pow``). Johnson, *Contact Mechanics* (1985) with the
  stiffness absorbed in eps; O'Hern et al., PRE 68, 011306 (2003), Eq. (1) with
  alpha = 5/2.
* Harmonic: V = (eps/2) h^2, |F| = eps h / sigma_ij (alpha = 2 in O'Hern 2003).

Units: eps = 1 is the energy unit, d_l = 1 the length unit.

Kernels never branch on the law at run time: ``pair_energy_force`` is a numba
``@overload`` that resolves the implementation from the *type* of ``law`` while the
calling kernel is compiled, so each law gets its own machine code specialisation.
A new law is one ``NamedTuple`` class plus ``register_law(name, cls, impl)``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numba import types
from numba.extending import overload

__all__ = ["DEFAULT_LAW", "LAWS", "Harmonic", "Hertz", "make_law", "pair_energy_force",
           "pair_stiffness", "register_law"]

#: The engine's contact law when none is named (the paper's). The config schema's
#: simulation.law default is checked against it by a test.
DEFAULT_LAW = "hertz"


class Hertz(NamedTuple):
    """Hertz law, V = (2/5) eps h^(5/2). eps in energy units (default 1)."""

    eps: float = 1.0


class Harmonic(NamedTuple):
    """Harmonic law, V = (1/2) eps h^2. eps in energy units (default 1)."""

    eps: float = 1.0


def _hertz(law, h, inv_sigma):
    sh = np.sqrt(h)
    h32 = h * sh
    return 0.4 * law.eps * h * h32, law.eps * inv_sigma * h32


def _hertz_stiffness(law, h, inv_sigma):
    return 1.5 * law.eps * inv_sigma * inv_sigma * np.sqrt(h)


def _harmonic(law, h, inv_sigma):
    return 0.5 * law.eps * h * h, law.eps * inv_sigma * h


def _harmonic_stiffness(law, h, inv_sigma):
    return law.eps * inv_sigma * inv_sigma


LAWS: dict[str, type] = {}
_IMPLS: dict[type, Callable] = {}
_STIFFNESS: dict[type, Callable] = {}


def register_law(name: str, cls: type, impl: Callable, stiffness: Callable | None = None) -> None:
    """Register a law: ``impl(law, h, inv_sigma) -> (energy, force magnitude)`` and,
    for tangential effects, ``stiffness(law, h, inv_sigma) -> dF_n/d(overlap)``.

    Both are plain Python that numba compiles inline into each kernel using them.
    """
    LAWS[name] = cls
    _IMPLS[cls] = impl
    if stiffness is not None:
        _STIFFNESS[cls] = stiffness


register_law(DEFAULT_LAW, Hertz, _hertz, _hertz_stiffness)
register_law("harmonic", Harmonic, _harmonic, _harmonic_stiffness)


def make_law(name: str, eps: float = 1.0):
    """The parameter record of the law called ``name`` ("hertz" or "harmonic").

    Raises ValueError (naming ``law``) for an unknown name or ``eps`` for eps <= 0.
    """
    if name not in LAWS:
        raise ValueError(f"law must be one of {sorted(LAWS)}, got {name!r}")
    if not np.isfinite(eps) or eps <= 0.0:
        raise ValueError(f"eps must be finite and > 0, got {eps}")
    return LAWS[name](float(eps))


def pair_energy_force(law, h, inv_sigma):
    """Pair energy and force magnitude for overlap h >= 0, by the law's type.

    Inside kernels numba resolves this at compile time (the overload below); the
    Python body serves ``NUMBA_DISABLE_JIT=1`` runs (coverage, readable tracebacks).
    """
    return _IMPLS[type(law)](law, h, inv_sigma)


@overload(pair_energy_force)
def _ov_pair_energy_force(law, h, inv_sigma):
    if isinstance(law, types.BaseNamedTuple):
        return _IMPLS.get(law.instance_class)
    return None


def pair_stiffness(law, h, inv_sigma):
    """Incremental normal stiffness dF_n/d(delta) at overlap h = delta / sigma (eps/d_l^2).

    Hertz: (3/2) (eps / sigma^2) h^(1/2); harmonic: eps / sigma^2. The tangential spring
    of friction is a multiple of it (:mod:`loosejam.dem.effects.friction`). Resolved
    at compile time from the law's type like :func:`pair_energy_force`.
    """
    return _STIFFNESS[type(law)](law, h, inv_sigma)


@overload(pair_stiffness)
def _ov_pair_stiffness(law, h, inv_sigma):
    if isinstance(law, types.BaseNamedTuple):
        return _STIFFNESS.get(law.instance_class)
    return None
