"""Per-packing observables: contacts, rattlers by species, overlap and order in one call."""

import dataclasses
import importlib
import importlib.util

import numpy as np
import pytest

from loosejam.analysis import (
    PackingObservables,
    fcc,
    hcp,
    ideal_gas,
    observables_from_pairs,
    packing_observables,
    species_from_diameters,
)

from . import naive

Q6_FCC = 0.57452
Q6_HCP = 0.48476


def _observe(positions, diameters, box, **kwargs):
    return packing_observables(positions, diameters, box, pair_finder=naive.pairs_within, **kwargs)


def test_swollen_fcc_is_a_rattler_free_z12_crystal():
    positions, box = fcc(3)
    n = positions.shape[0]
    obs = _observe(positions, np.full(n, 1.001), box)
    assert obs.n_particles == n
    assert obs.n_contacts == 6 * n
    assert obs.z_all == obs.z_backbone == 12.0
    assert obs.n_backbone == n
    assert obs.n_rattlers == obs.n_rattlers_small == obs.n_rattlers_large == 0
    assert obs.isostatic_excess == 6 * n - (3 * (n - 1) + 1)
    assert obs.max_overlap == pytest.approx(1.0 - 1.0 / 1.001, rel=1e-9)
    assert obs.q6 == pytest.approx(Q6_FCC, abs=5e-5)
    assert obs.crystal_fraction == 1.0


def test_crystal_with_tiny_gaps_has_no_contacts_but_keeps_its_order():
    # h < 0 carries no force: no contact. Near-contact bonds still see the lattice.
    # (Exactly touching, h = 0, is not testable: rounding makes h = +-1e-16.)
    positions, box = hcp()
    n = positions.shape[0]
    obs = _observe(positions, np.full(n, 1.0 - 1e-9), box)
    assert obs.n_contacts == 0
    assert obs.n_rattlers == n
    assert np.isnan(obs.z_backbone)
    assert obs.isostatic_excess == -1
    assert obs.max_overlap == 0.0
    assert obs.q6 == pytest.approx(Q6_HCP, abs=5e-5)


def test_shrunk_particles_in_fcc_are_small_rattlers():
    positions, box = fcc(3)
    n = positions.shape[0]
    diameters = np.full(n, 1.001)
    small = np.arange(0, n, 9)  # sparse: every large particle keeps >= 4 large contacts
    diameters[small] = 0.7
    obs = _observe(positions, diameters, box)
    assert obs.n_rattlers_small == small.size
    assert obs.n_rattlers_large == 0
    assert obs.n_rattlers == small.size
    assert obs.n_backbone == n - small.size


def test_explicit_species_override_diameter_labels():
    positions, box = fcc(3)
    n = positions.shape[0]
    diameters = np.full(n, 1.001)
    diameters[:3] = 0.5
    species = np.ones(n, dtype=np.int64)  # call them all large
    obs = _observe(positions, diameters, box, species=species)
    assert obs.n_rattlers_small == 0
    assert obs.n_rattlers_large == 3


def test_ideal_gas_is_disordered():
    positions, box = ideal_gas(800, 9.0, np.random.default_rng(13))
    obs = _observe(positions, np.ones(800), box)
    assert obs.q6 < 0.05
    assert obs.crystal_fraction < 0.01


def test_pairs_beyond_the_neighbour_cutoff_are_ignored():
    diameters = np.ones(2)
    species = np.ones(2, dtype=np.int64)
    far = observables_from_pairs([0], [1], [[1.5, 0.0, 0.0]], diameters, species)
    assert far.n_contacts == 0
    assert np.isnan(far.q6)
    near = observables_from_pairs([0], [1], [[1.1, 0.0, 0.0]], diameters, species)
    assert near.n_contacts == 0
    assert near.q6 == pytest.approx(1.0)  # one bond direction: perfectly ordered


def test_observables_are_a_frozen_dataclass_that_serialises_to_a_dict():
    positions, box = fcc(3)
    obs = _observe(positions, np.full(positions.shape[0], 1.001), box)
    assert isinstance(obs, PackingObservables)
    with pytest.raises(dataclasses.FrozenInstanceError):
        obs.q6 = 0.0
    assert set(dataclasses.asdict(obs)) >= {"z_all", "z_backbone", "n_rattlers", "q6"}


def test_species_labels_from_diameters():
    assert species_from_diameters([1.0, 0.7, 1.0, 0.7]).tolist() == [1, 0, 1, 0]
    assert species_from_diameters([0.5, 0.5]).tolist() == [1, 1]  # mono: all large
    assert species_from_diameters([1.3, 0.91]).tolist() == [1, 0]  # rescaled packing
    with pytest.raises(ValueError, match="two distinct"):
        species_from_diameters([1.0, 0.8, 0.7])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"neighbour_factor": 0.9}, "neighbour_factor"),
        ({"neighbour_factor": 3.0}, "box"),
        ({"min_contacts": 0}, "min_contacts"),
        ({"diameters": np.ones(3)}, "diameters"),
        ({"diameters": -np.ones(108)}, "diameters"),
        ({"species": np.ones(5, dtype=np.int64)}, "species"),
        ({"positions": np.zeros((108, 2))}, "positions"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(kwargs, name):
    positions, box = fcc(3)
    args = {"positions": positions, "diameters": np.ones(108), "box": box}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        _observe(**args)


def test_species_labels_above_large_are_rejected():
    with pytest.raises(ValueError, match="species"):
        observables_from_pairs([0], [1], [[1.0, 0, 0]], np.ones(2), np.array([0, 2]))


def _engine(name):
    """The engine's ``name`` from loosejam.dem, else from loosejam.dem.neighbours, else skip.

    Imported here, not at the top, so that an engine in flux fails only these tests.
    """
    import loosejam.dem

    function = getattr(loosejam.dem, name, None)
    if function is None and importlib.util.find_spec("loosejam.dem.neighbours") is not None:
        function = getattr(importlib.import_module("loosejam.dem.neighbours"), name, None)
    if function is None:
        pytest.skip(f"loosejam.dem.{name} does not exist yet (engine under construction)")
    return function


def _pair_set(i, j):
    return set(zip(np.asarray(i).tolist(), np.asarray(j).tolist(), strict=True))


def test_engine_pairs_within_matches_brute_force():
    pairs_within = _engine("pairs_within")
    positions, box = ideal_gas(600, [7.0, 7.5, 8.0], np.random.default_rng(14))
    i, j, rij = pairs_within(positions, box, 1.5)
    i_ref, j_ref, rij_ref = naive.pairs_within(positions, box, 1.5)
    assert _pair_set(i, j) == _pair_set(i_ref, j_ref)
    order, order_ref = np.lexsort((j, i)), np.lexsort((j_ref, i_ref))
    assert np.allclose(np.asarray(rij)[order], rij_ref[order_ref], rtol=0, atol=1e-12)


def test_engine_contacts_match_brute_force():
    contacts = _engine("contacts")
    positions, box = ideal_gas(600, 8.0, np.random.default_rng(15))
    diameters = np.where(np.arange(600) % 2 == 0, 1.0, 0.714)
    assert _pair_set(*contacts(positions, diameters, box)) == _pair_set(
        *naive.contacts(positions, diameters, box)
    )
