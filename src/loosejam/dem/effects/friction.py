"""Coulomb friction with a tangential spring per contact (Cundall & Strack 1979).

Model (the engine's one frictional contact, docs/dem.md "Friction"). For a contact of
i and j with unit normal n (i to j), overlap delta and normal force magnitude F_n:

* slip of i against j at the contact point: u (the rigid-body kernel,
  :mod:`loosejam.dem.rotation`, computes it with the branch vectors
  a_i = (R_i - delta/2) n, a_j = -(R_j - delta/2) n), tangential part
  u_t = u - (u.n) n;
* the stored spring xi (3 doubles per contact) is first rotated into the current
  tangent plane, xi <- xi - (xi.n) n, and rescaled to its previous length
  (objectivity; Luding, Granular Matter 10, 235 (2008)), then xi <- xi + u_t dt;
* F_t = -k_t xi - gamma_t u_t on i (-F_t on j), with k_t = stiffness_ratio * dF_n/d(delta)
  at the current overlap (Hertz: (3/2) (eps/sigma^2) h^(1/2), so k_t follows the contact
  radius, a Mindlin-type no-slip stiffness);
* Coulomb: if |F_t| > mu F_n then F_t <- mu F_n F_t / |F_t| and the spring holds what
  the limit allows, xi <- -(F_t + gamma_t u_t) / k_t (the contact is *sliding*);
* a pair that opens forgets xi (the kernel zeroes it).

Parameters: ``mu`` >= 0 (Coulomb coefficient), ``stiffness_ratio`` > 0 (default 2/7:
Silbert et al., PRE 64, 051302 (2001) and Silbert, Soft Matter 6, 2918 (2010) use
k_t = (2/7) k_n; for a homogeneous sphere with Poisson ratio ~ 0.3 the Mindlin ratio
k_t/k_n = 2(1 - nu)/(2 - nu) is ~0.82, and 2/7 makes the tangential and normal
oscillations of a contact of equal frequency for solid spheres: a time step that
resolves one resolves both), ``gamma_t`` >= 0 (tangential damping, m/t0, default 0).
Units: eps, d_l, t0. Config: ``{"name": "friction", "mu": 0.5}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from loosejam.dem.effects import EffectSpec, register_effect


class Friction(NamedTuple):
    """Coulomb coefficient mu, k_t / (dF_n/d delta) and tangential damping gamma_t (m/t0)."""

    mu: float = 0.5
    stiffness_ratio: float = 2.0 / 7.0
    gamma_t: float = 0.0


def from_config(config: Mapping[str, Any]) -> Friction:
    """Record from ``{"mu", "stiffness_ratio", "gamma_t"}`` (all optional).

    Raises ValueError (naming the key and the allowed range) for an unknown key, a
    negative or non-finite ``mu`` or ``gamma_t``, or a ``stiffness_ratio`` <= 0.
    """
    allowed = ("mu", "stiffness_ratio", "gamma_t")
    extra = set(config) - {"name", *allowed}
    if extra:
        raise ValueError(f"friction: unknown keys {sorted(extra)}, allowed {list(allowed)}")
    d = Friction._field_defaults
    mu = float(config.get("mu", d["mu"]))
    ratio = float(config.get("stiffness_ratio", d["stiffness_ratio"]))
    gamma_t = float(config.get("gamma_t", d["gamma_t"]))
    if not np.isfinite(mu) or mu < 0.0:
        raise ValueError(f"friction: mu must be finite and >= 0, got {mu}")
    if not np.isfinite(ratio) or ratio <= 0.0:
        raise ValueError(f"friction: stiffness_ratio must be finite and > 0, got {ratio}")
    if not np.isfinite(gamma_t) or gamma_t < 0.0:
        raise ValueError(f"friction: gamma_t must be finite and >= 0, got {gamma_t}")
    return Friction(mu, ratio, gamma_t)


def tangential_force(eff, s, k, c0, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance):
    """Tangential force on i of contact k (the module docstring's model); updates the
    spring s[k, c0:c0+3] when ``advance``. Returns (F_t, sliding)."""
    xx = s[k, c0]
    xy = s[k, c0 + 1]
    xz = s[k, c0 + 2]
    un = ux * nx + uy * ny + uz * nz
    utx = ux - un * nx
    uty = uy - un * ny
    utz = uz - un * nz
    old2 = xx * xx + xy * xy + xz * xz
    if old2 > 0.0:
        xn = xx * nx + xy * ny + xz * nz
        xx -= xn * nx
        xy -= xn * ny
        xz -= xn * nz
        new2 = xx * xx + xy * xy + xz * xz
        # a spring along n has no tangential part left: nothing to rescale
        scale = np.sqrt(old2 / new2) if new2 > 0.0 else 0.0
        xx *= scale
        xy *= scale
        xz *= scale
    if advance:
        xx += utx * dt
        xy += uty * dt
        xz += utz * dt
    kt = eff.stiffness_ratio * kn
    g = eff.gamma_t
    ftx = -kt * xx - g * utx
    fty = -kt * xy - g * uty
    ftz = -kt * xz - g * utz
    ft2 = ftx * ftx + fty * fty + ftz * ftz
    limit = eff.mu * fn
    sliding = ft2 > limit * limit
    if sliding:
        c = limit / np.sqrt(ft2)
        ftx *= c
        fty *= c
        ftz *= c
        inv_kt = 1.0 / kt
        xx = -(ftx + g * utx) * inv_kt
        xy = -(fty + g * uty) * inv_kt
        xz = -(ftz + g * utz) * inv_kt
    if advance:
        s[k, c0] = xx
        s[k, c0 + 1] = xy
        s[k, c0 + 2] = xz
    return ftx, fty, ftz, sliding


register_effect(
    EffectSpec(
        name="friction",
        params_type=Friction,
        from_config=from_config,
        needs_velocities=True,
        conservative=False,
        rotates=True,
        pair_state=3,
        tangential_force=tangential_force,
    )
)
