"""Observables of a frictional packing: the frictional backbone and the sliding contacts.

Contacts are pairs with overlap h = 1 - r/sigma_ij > 0 (minimum image); Hertz normal
force F_n = (eps/sigma_ij) h^(3/2) and tangential force |F_t| = k_t |xi| with
k_t = stiffness_ratio (3/2) (eps/sigma_ij^2) h^(1/2) and xi the contact's stored
spring (the engine's model, :mod:`loosejam.dem.effects.friction`; a relaxed contact
has no slip, so the dashpot adds nothing).

The rattler rule for friction (docs/jamming.md, "The frictional protocol"): with
friction a sphere can be held by two contacts (force and torque balance need the two
forces along the chord of the contact points, inside both Coulomb cones), so the
iterative rule removes particles with fewer than 2 *load-bearing* contacts, those
carrying F_n >= ``force_fraction`` x the mean F_n. A particle whose contacts cannot
balance under the Coulomb limit ends a relaxation with (nearly) unloaded contacts,
so the force threshold is what keeps a lightly touching rattler out of the backbone.
Without friction (mu = 0) the frictionless rule applies (fewer than d + 1 = 4
contacts, any overlap), so that mu = 0 packings count as every other protocol's.
Units: d_l, eps.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import contacts as _contacts

#: |F_t| >= (1 - SLIDING_TOL) mu F_n counts a contact as sliding (at the Coulomb limit).
SLIDING_TOL = 1e-3
#: a contact is load-bearing for the frictional rattler rule above this fraction of <F_n>.
LOAD_FRACTION = 1e-3


class FrictionalContacts(NamedTuple):
    """The frictional observables of one packing.

    z_backbone: 2 x (load-bearing contacts among backbone particles) / n_backbone;
    n_backbone, n_rattlers (and per species, small then large); sliding_fraction:
    contacts at the Coulomb limit (within SLIDING_TOL) over all contacts (0 with no
    contacts or mu = 0); mobilisation: mean |F_t| / (mu F_n) over contacts (0 at mu = 0).
    """

    z_backbone: float
    n_backbone: int
    n_rattlers: int
    n_rattlers_small: int
    n_rattlers_large: int
    sliding_fraction: float
    mobilisation: float


def _separations(positions, box, i, j):
    dx = positions[j] - positions[i]
    dx -= box * np.round(dx / box)
    return dx


def frictional_contacts(positions, diameters, box, species, springs, friction,
                        force_fraction: float = LOAD_FRACTION,
                        sliding_tol: float = SLIDING_TOL) -> FrictionalContacts:
    """The frictional backbone and sliding contacts of a relaxed packing.

    positions (N, 3), diameters (N,), box (3,) in d_l; species (N,) 0 small / 1 large;
    ``springs``: the stored springs by particle ids, (i, j, values (M, 3)) as a
    :class:`loosejam.dem.PairState` (pairs absent from it have no spring), or None;
    ``friction``: the effect's record (:class:`loosejam.dem.effects.friction.Friction`:
    ``mu`` >= 0, ``stiffness_ratio`` > 0). Raises ValueError for mismatched shapes,
    negative mu or tolerances outside [0, 1).
    """
    if springs is None:
        springs = (np.empty(0, np.int64), np.empty(0, np.int64), np.empty((0, 3)))
    pair_i, pair_j, springs = springs
    mu, stiffness_ratio = float(friction.mu), float(friction.stiffness_ratio)
    positions = np.asarray(positions, float)
    diameters = np.asarray(diameters, float)
    n = positions.shape[0]
    springs = np.asarray(springs, float).reshape(-1, 3)
    pair_i = np.asarray(pair_i, np.int64)
    pair_j = np.asarray(pair_j, np.int64)
    if diameters.shape != (n,) or np.shape(species) != (n,):
        raise ValueError("diameters and species must have one entry per particle")
    if pair_i.shape != pair_j.shape or pair_i.shape[0] != springs.shape[0]:
        raise ValueError("pair_i, pair_j and springs must have one row per stored contact")
    if not (np.isfinite(mu) and mu >= 0.0):
        raise ValueError(f"mu must be finite and >= 0, got {mu}")
    for name, value in (("force_fraction", force_fraction), ("sliding_tol", sliding_tol)):
        if not 0.0 <= value < 1.0:
            raise ValueError(f"{name} must lie in [0, 1), got {value}")
    from ..dem import contacts

    ci, cj = contacts(positions, diameters, box)
    sigma = 0.5 * (diameters[ci] + diameters[cj])
    r = np.linalg.norm(_separations(positions, box, ci, cj), axis=1)
    h = np.clip(1.0 - r / sigma, 0.0, None)
    fn = h * np.sqrt(h) / sigma
    if mu == 0.0:
        backbone = _contacts.remove_rattlers(ci, cj, n, 4)
        carried = np.ones(ci.size, bool)
    else:
        carried = fn >= force_fraction * (fn.mean() if fn.size else 0.0)
        backbone = _contacts.remove_rattlers(ci[carried], cj[carried], n, 2)
    z = _contacts.z_backbone(ci[carried], cj[carried], backbone)
    small, large = _contacts.rattlers_per_species(backbone, np.asarray(species, np.int64), 2)
    sliding, mobilised = 0.0, 0.0
    if mu > 0.0 and ci.size:
        # |F_t| of each contact from its stored spring (keyed by the pair's ids)
        lo, hi = np.minimum(ci, cj), np.maximum(ci, cj)
        code = lo * n + hi
        stored = np.minimum(pair_i, pair_j) * n + np.maximum(pair_i, pair_j)
        xi = np.zeros(ci.size)
        if stored.size:
            order = np.argsort(stored)
            at = np.minimum(np.searchsorted(stored[order], code), stored.size - 1)
            found = stored[order][at] == code
            xi[found] = np.linalg.norm(springs[order][at[found]], axis=1)
        kt = stiffness_ratio * 1.5 * np.sqrt(h) / sigma**2
        ratio = kt * xi / np.where(fn > 0.0, mu * fn, np.inf)
        sliding = float(np.mean(ratio >= 1.0 - sliding_tol))
        mobilised = float(np.mean(np.minimum(ratio, 1.0)))
    return FrictionalContacts(float(z), int(backbone.sum()), int(n - backbone.sum()), int(small),
                              int(large), sliding, mobilised)
