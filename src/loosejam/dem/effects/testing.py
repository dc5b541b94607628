"""Two tiny effects used by the tests to show that an effect is one module.

They live in the package, not in the tests, because numba's on-disk cache index of a
kernel pickles the effect record *types* of every compiled specialisation: a record
class must be importable by name from any process (see ``register_effect``).

* ``test_push``: a constant force g (eps/d_l) on every particle along +x.
* ``test_pair_push``: an extra Hertz-like normal force a (eps/sigma) h^(3/2) per
  contact, so a = 1 doubles the contact force.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from loosejam.dem.effects.registry import EffectSpec, register_effect


class ConstantPush(NamedTuple):
    """Constant force g along +x (eps/d_l)."""

    g: float


class PairPush(NamedTuple):
    """Extra normal contact force, a times the Hertz force."""

    a: float


def _push(eff, i, x, v, f):
    f[i, 0] += eff.g


def _pair_push(eff, i, j, dx, dy, dz, r, sigma, x, v):
    h = 1.0 - r / sigma
    c = eff.a * h * np.sqrt(h) / sigma / r
    return c * dx, c * dy, c * dz


register_effect(
    EffectSpec(
        "test_push", ConstantPush, lambda c: ConstantPush(float(c["g"])), particle_force=_push
    )
)
register_effect(
    EffectSpec("test_pair_push", PairPush, lambda c: PairPush(float(c["a"])), pair_force=_pair_push)
)
