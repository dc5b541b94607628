"""Per-packing observables in one call: the numbers the DEM spec asks for per packing.

``packing_observables`` finds all pairs closer than ``neighbour_factor`` times the
largest sigma once, then derives from them

* contacts: pairs with h = 1 - r/sigma_ij > 0, sigma_ij = (d_i + d_j)/2 (the Hertz law
  acts only there; an exactly touching pair, h = 0, carries no force and is no contact);
* Z, the backbone, rattlers and the isostatic excess (``loosejam.analysis.contacts``);
* max_overlap, the largest h: dimensionless, relative to sigma_ij (an overlap of 0.1 %
  of a radius between equal spheres is h = 5e-4);
* Q6 and the crystal fraction (``loosejam.analysis.order``) over *near-contact* bonds,
  r < neighbour_factor * sigma_ij with default 1.2. Why 1.2: contacts alone give Z ~ 6
  bonds per particle at jamming, too few for the 7-coherent-bond criterion and a noisy
  Q6; 1.2 sigma keeps the gaps of the first coordination shell (jammed packings have a
  near-contact excess of g(r) right above sigma) while staying clear of the second
  FCC/HCP shell at sqrt(2) sigma = 1.41 sigma (a margin of 0.2 sigma for thermal or
  strain disorder), so a crystal keeps exactly its 12 neighbours and Q6 its reference
  values (FCC 0.5745, HCP 0.4848). Cut-offs of 1.2-1.4 sigma are the common choice.

Species labels: 0 = small, 1 = large (d_l = 1, d_s = R_r d_l).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import contacts as _contacts
from . import order as _order
from ._checks import as_box, as_count, as_labels, as_pairs, as_positions, as_separations

SMALL, LARGE = 0, 1
NEIGHBOUR_FACTOR = 1.2


@dataclass(frozen=True)
class PackingObservables:
    """Observables of one packing (counts dimensionless; see module docstring).

    z_all: 2 N_c / N, rattlers included. z_backbone: 2 N_c' / N' (NaN if N' = 0).
    isostatic_excess: N_c' - [3 (N' - 1) + 1] (>= 0 when jammed). max_overlap: largest
    h = 1 - r/sigma_ij (0 without contacts). q6: global Steinhardt Q6 over near-contact
    bonds (NaN without bonds). crystal_fraction: ten Wolde-Frenkel crystal-like share.
    """

    n_particles: int
    n_contacts: int
    z_all: float
    z_backbone: float
    n_backbone: int
    n_rattlers: int
    n_rattlers_small: int
    n_rattlers_large: int
    isostatic_excess: int
    max_overlap: float
    q6: float
    crystal_fraction: float


def species_from_diameters(diameters) -> np.ndarray:
    """Label each particle 1 (large, the largest diameter) or 0 (small), int64.

    Labels compare diameters relative to the largest (rtol 1e-9), so a uniformly
    rescaled packing keeps its labels; a mono packing is all large. Raises ValueError
    if ``diameters`` holds more than two distinct sizes or a non-positive size.
    """
    d = _diameters(diameters)
    large = np.isclose(d, d.max(), rtol=1e-9, atol=0.0)
    small = d[~large]
    if small.size and not np.allclose(small, small.max(), rtol=1e-9, atol=0.0):
        raise ValueError("diameters must hold at most two distinct sizes for species labels")
    return large.astype(np.int64)


def _diameters(diameters, n: int | None = None) -> np.ndarray:
    d = np.asarray(diameters, dtype=np.float64)
    if d.ndim != 1 or d.size == 0 or (n is not None and d.size != n):
        want = "(N,)" if n is None else f"({n},)"
        raise ValueError(f"diameters must have shape {want}, got {d.shape}")
    if not np.all(np.isfinite(d)) or np.any(d <= 0.0):
        raise ValueError("diameters must be positive and finite")
    return d


def packing_observables(
    positions,
    diameters,
    box,
    species=None,
    *,
    neighbour_factor: float = NEIGHBOUR_FACTOR,
    min_contacts: int = 4,
    pair_finder=None,
) -> PackingObservables:
    """Contacts, Z, rattlers, overlap and order of one periodic packing (units d_l).

    ``species``: labels 0 = small, 1 = large (default: from ``diameters``).
    ``pair_finder(positions, box, cutoff) -> (i, j, rij)`` defaults to
    ``loosejam.dem.pairs_within`` (imported lazily: analysis does not need the engine
    to import). Raises ValueError on bad arguments, ``neighbour_factor`` < 1, or a box
    shorter than twice the neighbour cutoff (the minimum image would miss bonds).
    """
    positions = as_positions(positions)
    n = positions.shape[0]
    d = _diameters(diameters, n)
    box_arr = as_box(box)
    species = species_from_diameters(d) if species is None else as_labels(species, n)
    if not (np.isfinite(neighbour_factor) and neighbour_factor >= 1.0):
        raise ValueError(f"neighbour_factor must be >= 1, got {neighbour_factor!r}")
    min_contacts = as_count(min_contacts, "min_contacts", minimum=1)
    cutoff = neighbour_factor * d.max()
    if 2.0 * cutoff > box_arr.min():
        raise ValueError(
            f"box {box_arr} is shorter than twice the neighbour cutoff {cutoff}; "
            "lower neighbour_factor or use a larger packing"
        )
    if pair_finder is None:
        from loosejam.dem import pairs_within as pair_finder
    i, j, rij = pair_finder(positions, box_arr, cutoff)
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    rij = np.asarray(rij, dtype=np.float64).reshape(-1, 3)
    return observables_from_pairs(
        i, j, rij, d, species, neighbour_factor=neighbour_factor, min_contacts=min_contacts
    )


def observables_from_pairs(
    i,
    j,
    rij,
    diameters,
    species,
    *,
    neighbour_factor: float = NEIGHBOUR_FACTOR,
    min_contacts: int = 4,
) -> PackingObservables:
    """``packing_observables`` from precomputed pairs (i < j, rij = minimum image).

    The pairs must include every pair closer than ``neighbour_factor`` times its
    sigma_ij; farther pairs are ignored. Raises ValueError on bad arguments.
    """
    d = _diameters(diameters)
    n = d.size
    species = as_labels(species, n)
    if species.size and species.max() > LARGE:
        raise ValueError(f"species labels must be 0 (small) or 1 (large), got {species.max()}")
    i, j = as_pairs(i, j, n)
    rij = as_separations(rij, i.size)
    r = np.sqrt(np.einsum("ij,ij->i", rij, rij))
    sigma = 0.5 * (d[i] + d[j])
    h = 1.0 - r / sigma
    touching = h > 0.0
    bonded = r < neighbour_factor * sigma
    ci, cj = i[touching], j[touching]
    backbone = _contacts.remove_rattlers(ci, cj, n, min_contacts)
    rattlers = _contacts.rattlers_per_species(backbone, species, n_species=2)
    bi, bj, brij = i[bonded], j[bonded], rij[bonded]
    return PackingObservables(
        n_particles=n,
        n_contacts=int(ci.size),
        z_all=_contacts.z_all(ci, cj, n),
        z_backbone=_contacts.z_backbone(ci, cj, backbone),
        n_backbone=int(np.count_nonzero(backbone)),
        n_rattlers=int(rattlers.sum()),
        n_rattlers_small=int(rattlers[SMALL]),
        n_rattlers_large=int(rattlers[LARGE]),
        isostatic_excess=_contacts.isostatic_excess(ci, cj, backbone),
        max_overlap=float(h[touching].max()) if ci.size else 0.0,
        q6=_order.global_bond_order(brij),
        crystal_fraction=_order.crystal_fraction(bi, bj, brij, n),
    )
