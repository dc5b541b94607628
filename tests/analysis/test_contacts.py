"""Contact network: coordination, iterative rattler removal and the isostatic bound."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from loosejam.analysis import (
    backbone_contacts,
    coordination,
    fcc,
    isostatic_excess,
    rattlers_per_species,
    remove_rattlers,
    z_all,
    z_backbone,
)

from . import naive


@st.composite
def contact_graphs(draw):
    """Random simple graphs as (i, j, n) with i < j, dense enough to have a backbone."""
    n = draw(st.integers(min_value=0, max_value=25))
    all_pairs = [(a, b) for a in range(n) for b in range(a + 1, n)]
    chosen = draw(st.lists(st.sampled_from(all_pairs), unique=True)) if all_pairs else []
    i = np.array([p[0] for p in chosen], dtype=np.int64)
    j = np.array([p[1] for p in chosen], dtype=np.int64)
    return i, j, n


def _fcc_contacts():
    positions, box = fcc(3)
    i, j = naive.contacts(positions, np.full(positions.shape[0], 1.0 + 1e-6), box)
    return i, j, positions.shape[0]


@settings(max_examples=60, deadline=None)
@given(contact_graphs())
def test_coordination_matches_loop_twin(graph):
    i, j, n = graph
    assert np.array_equal(coordination(i, j, n), naive.coordination(i, j, n))


@settings(max_examples=60, deadline=None)
@given(contact_graphs(), st.integers(min_value=1, max_value=5))
def test_rattler_removal_matches_one_at_a_time_peeling(graph, min_contacts):
    i, j, n = graph
    backbone = remove_rattlers(i, j, n, min_contacts)
    assert np.array_equal(backbone, naive.remove_rattlers(i, j, n, min_contacts))
    # Invariant: every backbone particle keeps >= min_contacts backbone contacts.
    inside = backbone_contacts(i, j, backbone)
    assert np.all(coordination(i[inside], j[inside], n)[backbone] >= min_contacts)


def test_rattler_removal_cascades():
    # Particles 0..4 form K5 (4 contacts each, stable); 5 has no contact; 6 has 4
    # contacts, one of them with 7 (1 contact): once 7 goes, 6 has 3 and goes too.
    k5 = [(a, b) for a in range(5) for b in range(a + 1, 5)]
    extra = [(0, 6), (1, 6), (2, 6), (6, 7)]
    i, j = np.array(k5 + extra).T
    backbone = remove_rattlers(i, j, 8)
    assert backbone.tolist() == [True] * 5 + [False, False, False]


def test_touching_fcc_backbone_is_everything_with_z_twelve():
    i, j, n = _fcc_contacts()
    backbone = remove_rattlers(i, j, n)
    assert backbone.all()
    assert z_all(i, j, n) == 12.0
    assert z_backbone(i, j, backbone) == 12.0
    # 6N contacts against the bound 3(N - 1) + 1: excess 3N + 2.
    assert isostatic_excess(i, j, backbone) == 3 * n + 2


def test_isostatic_excess_counts_against_d_n_minus_one_plus_one():
    k5 = [(a, b) for a in range(5) for b in range(a + 1, 5)]
    i, j = np.array(k5).T
    backbone = np.ones(5, dtype=bool)
    assert isostatic_excess(i, j, backbone) == 10 - (3 * 4 + 1)
    assert isostatic_excess(i, j, backbone, dim=2) == 10 - (2 * 4 + 1)


def test_unjammed_packing_has_empty_backbone_nan_z_and_negative_excess():
    i = np.array([0, 1], dtype=np.int64)
    j = np.array([1, 2], dtype=np.int64)
    backbone = remove_rattlers(i, j, 4)
    assert not backbone.any()
    assert np.isnan(z_backbone(i, j, backbone))
    assert isostatic_excess(i, j, backbone) == -1
    assert z_all(i, j, 4) == 1.0


def test_no_contacts_is_handled_without_warnings():
    empty = np.zeros(0, dtype=np.int64)
    assert np.array_equal(coordination(empty, empty, 3), [0, 0, 0])
    assert not remove_rattlers(empty, empty, 3).any()
    assert z_all(empty, empty, 3) == 0.0
    assert np.isnan(z_all(empty, empty, 0))


def test_rattlers_are_counted_per_species():
    backbone = np.array([True, False, False, True, False])
    species = np.array([0, 0, 1, 1, 1])
    assert rattlers_per_species(backbone, species).tolist() == [1, 2]
    assert rattlers_per_species(backbone, species, n_species=3).tolist() == [1, 2, 0]


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: coordination([1], [0], 2), "i < j"),
        (lambda: coordination([0], [2], 2), "n_particles"),
        (lambda: coordination([0, 1], [1], 3), "i and j"),
        (lambda: coordination([0.0], [1.0], 2), "integer"),
        (lambda: coordination([0], [1], -1), "n_particles"),
        (lambda: remove_rattlers([0], [1], 2, min_contacts=0), "min_contacts"),
        (lambda: z_backbone([0], [1], np.array([1, 1])), "backbone"),
        (lambda: isostatic_excess([0], [1], np.ones(2, bool), dim=0), "dim"),
        (lambda: rattlers_per_species(np.ones(2, bool), [0, 2]), "n_species"),
        (lambda: rattlers_per_species(np.ones(2, bool), [0, 1, 1]), "species"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(call, name):
    with pytest.raises(ValueError, match=name):
        call()
