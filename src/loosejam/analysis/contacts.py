"""Contact network of a packing: coordination, rattlers, backbone and isostaticity.

A *contact* is an overlapping pair, h = 1 - r/sigma_ij > 0 with sigma_ij = (d_i + d_j)/2
(the DEM spec's Hertz law acts only for h > 0). Contacts arrive as two index arrays
``(i, j)`` with i < j, one entry per contact, as returned by ``loosejam.dem.contacts``.

A *rattler* is a particle that carries no load in the jammed network. Following
O'Hern et al., PRE 68, 011306 (2003), rattlers are removed iteratively: a particle with
fewer than d + 1 = 4 contacts (3-D) is removed together with its contacts, which can
leave a neighbour below 4, and so on until nothing changes. What remains is the
*backbone* (N' particles). A jammed periodic packing is at least isostatic on its
backbone: it has N_c' >= d (N' - 1) + 1 contacts (d(N'-1) non-trivial degrees of
freedom after removing the global translations, plus one for the pressure).

All functions are pure and vectorised; counts are dimensionless.
"""

from __future__ import annotations

import numpy as np

from ._checks import as_count, as_labels, as_mask, as_pairs


def coordination(i, j, n_particles: int) -> np.ndarray:
    """Number of contacts of each particle, shape (n_particles,), int64.

    ``i``, ``j``: contact index arrays (i < j). Raises ValueError on bad pairs.
    """
    i, j = as_pairs(i, j, n_particles)
    return np.bincount(i, minlength=n_particles) + np.bincount(j, minlength=n_particles)


def remove_rattlers(i, j, n_particles: int, min_contacts: int = 4) -> np.ndarray:
    """Backbone mask: True for particles that survive iterative rattler removal.

    A particle with fewer than ``min_contacts`` contacts among the surviving particles
    is a rattler; removal repeats until no particle is removed. ``min_contacts = d + 1``
    is the local mechanical stability count of a frictionless sphere in d dimensions:
    the default 4 is for 3-D (use 3 for discs). Reference: O'Hern et al., PRE 68,
    011306 (2003), Sec. III. The mask may be all False (an unjammed packing).

    Raises ValueError on bad pairs or ``min_contacts`` < 1.
    """
    i, j = as_pairs(i, j, n_particles)
    min_contacts = as_count(min_contacts, "min_contacts", minimum=1)
    backbone = np.ones(n_particles, dtype=bool)
    while True:
        alive = backbone[i] & backbone[j]
        counts = np.bincount(i[alive], minlength=n_particles) + np.bincount(
            j[alive], minlength=n_particles
        )
        rattlers = backbone & (counts < min_contacts)
        if not rattlers.any():
            return backbone
        backbone &= ~rattlers


def backbone_contacts(i, j, backbone) -> np.ndarray:
    """Boolean mask over contacts: True where both particles are in the backbone.

    Raises ValueError on bad pairs or a ``backbone`` that is not a boolean mask.
    """
    backbone = as_mask(backbone, None, "backbone")
    i, j = as_pairs(i, j, backbone.shape[0])
    return backbone[i] & backbone[j]


def z_all(i, j, n_particles: int) -> float:
    """Mean coordination number over all particles, Z = 2 N_c / N (rattlers included).

    This is the count the paper's stopping rule (Z = 6) uses. NaN for n_particles = 0.
    Raises ValueError on bad pairs.
    """
    i, _ = as_pairs(i, j, n_particles)
    if n_particles == 0:
        return float("nan")
    return 2.0 * i.size / n_particles


def z_backbone(i, j, backbone) -> float:
    """Mean coordination number of the backbone, Z' = 2 N_c' / N' (rattlers removed).

    N_c' counts contacts with both particles in the backbone. NaN when the backbone is
    empty (Z' is undefined for an unjammed packing; the dataset stores NaN).
    Raises ValueError on bad pairs or mask.
    """
    inside = backbone_contacts(i, j, backbone)
    n_backbone = int(np.count_nonzero(backbone))
    if n_backbone == 0:
        return float("nan")
    return float(2.0 * np.count_nonzero(inside) / n_backbone)


def rattlers_per_species(backbone, species, n_species: int = 2) -> np.ndarray:
    """Number of rattlers with each species label, shape (n_species,), int64.

    ``species``: integer label per particle (loosejam convention 0 = small, 1 = large).
    Raises ValueError if a label is >= ``n_species`` or the shapes disagree.
    """
    backbone = as_mask(backbone, None, "backbone")
    species = as_labels(species, backbone.shape[0])
    n_species = as_count(n_species, "n_species", minimum=1)
    if species.size and species.max() >= n_species:
        raise ValueError(f"species labels must be < n_species={n_species}, got {species.max()}")
    return np.bincount(species[~backbone], minlength=n_species)


def isostatic_excess(i, j, backbone, dim: int = 3) -> int:
    """Backbone contacts in excess of the jamming bound, N_c' - [d (N' - 1) + 1].

    A jammed periodic packing has an excess >= 0 (0 exactly at isostaticity; a few
    contacts above it at finite pressure). An empty backbone returns -1: at least one
    contact is needed to carry a pressure, so it counts as one contact short.
    Reference: Goodrich, Liu and Nagel, PRL 109, 095704 (2012) (the +1 for pressure in
    a periodic box); the DEM spec, "Locating phi_J".

    Raises ValueError on bad pairs, mask, or ``dim`` < 1.
    """
    dim = as_count(dim, "dim", minimum=1)
    inside = backbone_contacts(i, j, backbone)
    n_backbone = int(np.count_nonzero(backbone))
    if n_backbone == 0:
        return -1
    return int(np.count_nonzero(inside)) - (dim * (n_backbone - 1) + 1)
