"""The cell list and Verlet list find exactly the pairs brute force finds."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.dem import contacts, pairs_within
from loosejam.dem.neighbours import build_list

from . import naive
from .conftest import binary, polydisperse


def _pairset(i, j):
    return set(zip(i.tolist(), j.tolist(), strict=True))


def _list_pairs(cache):
    n = cache.x.shape[0]
    rows = np.repeat(np.arange(n), np.diff(cache.start))
    a = cache.perm[rows]
    b = cache.perm[cache.idx[: cache.start[n]]]
    return set(zip(np.minimum(a, b).tolist(), np.maximum(a, b).tolist(), strict=True))


# (box side, particle count, diameters kind): 1, 2, 3 and many cells per side.
CASES = [
    (2.2, 3, "mono"),
    (2.3, 8, "poly"),
    (3.0, 12, "binary"),
    (3.5, 20, "poly"),
    (4.5, 40, "binary"),
    (6.0, 150, "poly"),
    (9.0, 500, "binary"),
]


def _system(side, n, kind, rng):
    if kind == "mono":
        d = np.ones(n)
    elif kind == "binary":
        d = binary(n, 0.2)
    else:
        d = polydisperse(n, rng, 0.2)
    x = rng.random((n, 3)) * side
    return x, d


@pytest.mark.parametrize(("side", "n", "kind"), CASES)
@pytest.mark.parametrize("skin", [0.0, 0.3])
def test_verlet_list_equals_brute_force(side, n, kind, skin, rng):
    x, d = _system(side, n, kind, rng)
    box = np.full(3, side)
    cache = build_list(x, d, box, skin)
    assert _list_pairs(cache) == _pairset(*naive.verlet_pairs(x, d, box, skin))


@pytest.mark.parametrize(("side", "n", "kind"), CASES)
def test_contacts_equal_brute_force(side, n, kind, rng):
    x, d = _system(side, n, kind, rng)
    i, j = contacts(x, d, side)
    assert np.all(i < j)
    assert _pairset(i, j) == _pairset(*naive.contacts(x, d, np.full(3, side)))


def test_orthorhombic_box_with_one_cell_along_one_side(rng):
    box = np.array([2.1, 5.0, 7.5])
    x = rng.random((60, 3)) * box
    d = polydisperse(60, rng, 0.2)
    i, j = contacts(x, d, box)
    assert _pairset(i, j) == _pairset(*naive.contacts(x, d, box))


def test_particles_exactly_on_box_faces(rng):
    side = 4.0
    x = rng.random((40, 3)) * side
    x[:10, 0] = 0.0
    x[10:20, 1] = side
    x[20:25] = side
    x[25:30] = 0.0
    x[30:35, 2] = -side  # an image of the face, outside the box
    d = binary(40, 0.5)
    i, j = contacts(x, d, side)
    assert _pairset(i, j) == _pairset(*naive.contacts(x, d, np.full(3, side)))


@pytest.mark.parametrize("cutoff", [0.5, 1.0, 1.5, 2.5])
def test_pairs_within_equals_brute_force(cutoff, rng):
    box = np.array([5.0, 6.0, 7.0])
    x = rng.random((120, 3)) * box - 2.0  # positions outside the box are allowed
    i, j, rij = pairs_within(x, box, cutoff)
    ni, nj, nrij = naive.pairs_within(x, box, cutoff)
    np.testing.assert_array_equal(i, ni)
    np.testing.assert_array_equal(j, nj)
    np.testing.assert_allclose(rij, nrij, rtol=0, atol=1e-12)


def test_pairs_within_rejects_cutoff_above_half_box():
    with pytest.raises(ValueError, match="cutoff"):
        pairs_within(np.zeros((2, 3)), 4.0, 2.5)


def test_contacts_reject_box_below_two_diameters():
    with pytest.raises(ValueError, match="box"):
        contacts(np.zeros((2, 3)), [1.0, 1.0], 1.9)


@pytest.mark.parametrize(
    ("args", "name"),
    [
        ((np.zeros((2, 2)), [1, 1], 4.0), "positions"),
        ((np.zeros((2, 3)), [1, -1], 4.0), "diameters"),
        ((np.zeros((2, 3)), [1, 1, 1], 4.0), "diameters"),
        ((np.zeros((2, 3)), [1, 1], -4.0), "box"),
        ((np.zeros((2, 3)), [1, 1], [4.0, 4.0]), "box"),
    ],
)
def test_bad_input_raises_value_error_naming_argument(args, name):
    with pytest.raises(ValueError, match=name):
        contacts(*args)


def test_flat_rows_match_csr_list(rng):
    from loosejam.dem.neighbours import build_list as _build

    x, d = _system(9.0, 500, "binary", rng)
    cache = _build(x, d, np.full(3, 9.0), 0.3)
    n, m = 500, int(cache.start[500])
    rows = np.repeat(np.arange(n), np.diff(cache.start))
    np.testing.assert_array_equal(cache.rows[0, :m], rows)
    np.testing.assert_array_equal(cache.rows[1, :m], np.maximum.accumulate(cache.idx[:m]))


def test_rebuild_rule_uses_the_two_largest_displacements():
    from loosejam.dem.neighbours import largest_displacements, needs_rebuild

    xref = np.zeros((4, 3))
    x = xref.copy()
    x[1, 0] = 0.12
    x[3, 1] = -0.05
    x[2, 2] = 0.07
    a1, a2 = largest_displacements(x, xref)
    assert (a1, a2) == pytest.approx((0.12**2, 0.07**2))
    # 0.12 + 0.07 < 0.2 although 2 * 0.12 > 0.2; growth adds to the left side
    assert not needs_rebuild(a1, a2, 0.0, 0.2)
    assert needs_rebuild(a1, a2, 0.011, 0.2)
