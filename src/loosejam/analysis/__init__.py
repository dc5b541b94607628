"""Observables of one periodic packing: contacts, rattlers, bond order, pair correlation.

Inputs are plain arrays in units of d_l = 1: positions (N, 3), diameters (N,), a box
(a length or 3 lengths; periodic, orthorhombic), and pairs ``(i, j[, rij])`` with i < j
and rij = pos_j - pos_i in the minimum image, as the engine's ``loosejam.dem.contacts``
and ``loosejam.dem.pairs_within`` return them. Every function here is pure; only the
``*_of_positions`` / ``packing_observables`` conveniences call the engine, lazily.

Modules: ``contacts`` (Z, rattlers, isostaticity), ``order`` (Steinhardt Q6, crystal
fraction), ``pair_correlation`` (paper Eq. 14, Figure 2), ``observables`` (everything
per packing in one dataclass), ``lattices`` (FCC, HCP, ideal gas for tests),
``valley`` (the verdict on Delta < 0 from the aggregate dataset: standard errors,
Welch t-tests, seeds needed). Figure 2's p(r) panels and the valley verdict are
computed here, by the workflow's ``pair_correlation`` and ``valley`` steps; the
figures only draw the datasets they write.
"""

from .accuracy import seeds_for_n_sigma
from .contacts import (
    backbone_contacts,
    coordination,
    isostatic_excess,
    rattlers_per_species,
    remove_rattlers,
    z_all,
    z_backbone,
)
from .lattices import fcc, hcp, ideal_gas
from .observables import (
    PackingObservables,
    observables_from_pairs,
    packing_observables,
    species_from_diameters,
)
from .order import (
    bond_coherence,
    bond_harmonics,
    crystal_fraction,
    crystal_like,
    global_bond_order,
    local_bond_order,
    local_qlm,
)
from .pair_correlation import (
    SHELL_NAMES,
    SHELLS,
    cumulative_coordination,
    largest_r_max,
    pair_correlation,
    pair_correlation_of_positions,
    pair_correlation_panels,
    pair_counts,
    partial_pair_correlation,
    peak_positions,
    seed_averaged_pair_correlation,
    shell_edges,
    shell_peaks,
    shell_volumes,
)
from .valley import (
    ValleyMinimum,
    deepest_point,
    mono_equivalent,
    pooled_sd,
    valley_dataset,
    valley_verdict,
    verdict_summary,
)

__all__ = [
    "SHELLS",
    "SHELL_NAMES",
    "PackingObservables",
    "ValleyMinimum",
    "backbone_contacts",
    "bond_coherence",
    "bond_harmonics",
    "coordination",
    "crystal_fraction",
    "crystal_like",
    "cumulative_coordination",
    "deepest_point",
    "fcc",
    "global_bond_order",
    "hcp",
    "ideal_gas",
    "isostatic_excess",
    "largest_r_max",
    "local_bond_order",
    "local_qlm",
    "mono_equivalent",
    "observables_from_pairs",
    "packing_observables",
    "pair_correlation",
    "pair_correlation_of_positions",
    "pair_correlation_panels",
    "pair_counts",
    "partial_pair_correlation",
    "peak_positions",
    "pooled_sd",
    "rattlers_per_species",
    "remove_rattlers",
    "seed_averaged_pair_correlation",
    "seeds_for_n_sigma",
    "shell_edges",
    "shell_peaks",
    "shell_volumes",
    "species_from_diameters",
    "valley_dataset",
    "valley_verdict",
    "verdict_summary",
    "z_all",
    "z_backbone",
]
