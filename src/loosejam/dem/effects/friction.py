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

from loosejam.dem.effects.registry import EffectSpec, register_effect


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


def tangential_force(eff, s, k, c0, touching, nx, ny, nz, ux, uy, uz, fn, kn, dt, advance):
    """Tangential force on i of listed pair k (the module docstring's model) and whether
    it slides; when ``advance`` and ``touching`` the spring s[c0:c0+3, k] is updated.

    Branch-free (selects, no ``if``), so that the kernel's loop over a block of pairs
    vectorises: it is evaluated for every listed pair, and a pair not ``touching``
    gets (0, 0, 0, False) and keeps its spring. Divisions by zero there (no contact,
    or a spring along n) give inf or nan in lanes that the selects discard.
    """
    sx = s[c0, k]
    sy = s[c0 + 1, k]
    sz = s[c0 + 2, k]
    un = ux * nx + uy * ny + uz * nz
    utx = ux - un * nx
    uty = uy - un * ny
    utz = uz - un * nz
    old2 = sx * sx + sy * sy + sz * sz
    xn = sx * nx + sy * ny + sz * nz
    px = sx - xn * nx
    py = sy - xn * ny
    pz = sz - xn * nz
    new2 = px * px + py * py + pz * pz
    # a spring along n has no tangential part left: nothing to rescale
    scale = np.sqrt(old2 / new2) if new2 > 0.0 else 0.0
    rotate = old2 > 0.0
    xx = px * scale if rotate else sx
    xy = py * scale if rotate else sy
    xz = pz * scale if rotate else sz
    xx = xx + utx * dt if advance else xx
    xy = xy + uty * dt if advance else xy
    xz = xz + utz * dt if advance else xz
    kt = eff.stiffness_ratio * kn
    g = eff.gamma_t
    ftx = -kt * xx - g * utx
    fty = -kt * xy - g * uty
    ftz = -kt * xz - g * utz
    ft2 = ftx * ftx + fty * fty + ftz * ftz
    limit = eff.mu * fn
    sliding = touching & (ft2 > limit * limit)
    c = limit / np.sqrt(ft2)
    inv_kt = 1.0 / kt
    ftx = ftx * c if sliding else ftx
    fty = fty * c if sliding else fty
    ftz = ftz * c if sliding else ftz
    xx = -(ftx + g * utx) * inv_kt if sliding else xx
    xy = -(fty + g * uty) * inv_kt if sliding else xy
    xz = -(ftz + g * utz) * inv_kt if sliding else xz
    keep = advance & touching
    s[c0, k] = xx if keep else sx
    s[c0 + 1, k] = xy if keep else sy
    s[c0 + 2, k] = xz if keep else sz
    return (ftx if touching else 0.0), (fty if touching else 0.0), \
        (ftz if touching else 0.0), sliding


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
