"""Synthetic systems: the FCC, HCP and ideal-gas builders give their textbook geometry."""

import numpy as np
import pytest

from loosejam.analysis import fcc, hcp, ideal_gas, packing_observables
from loosejam.analysis.lattices import FCC_DENSITY_AT_TOUCHING

from . import naive

TIGHT = 1e-12


def _distances(positions, box):
    i, j, rij = naive.pairs_within(positions, box, 0.5 * np.min(box))
    return np.sqrt(np.sum(rij * rij, axis=1)), i, j


@pytest.mark.parametrize("builder", [fcc, hcp])
@pytest.mark.parametrize("nn", [1.0, 0.7])
def test_close_packed_lattices_have_twelve_neighbours_at_nn_distance(builder, nn):
    positions, box = builder(nn_distance=nn)
    r, i, j = _distances(positions, box)
    n = positions.shape[0]
    assert r.min() == pytest.approx(nn, rel=TIGHT)
    first = np.abs(r - nn) < 1e-9 * nn
    assert np.all(naive.coordination(i[first], j[first], n) == 12)


def test_fcc_second_shell_holds_six_at_sqrt2():
    positions, box = fcc(4)
    r, i, j = _distances(positions, box)
    shell = np.abs(r - np.sqrt(2.0)) < 1e-9
    assert np.all(naive.coordination(i[shell], j[shell], positions.shape[0]) == 6)


def test_fcc_size_and_box():
    positions, box = fcc((2, 3, 4), nn_distance=1.0)
    assert positions.shape == (4 * 24, 3)
    assert np.allclose(box, np.sqrt(2.0) * np.array([2, 3, 4]), rtol=TIGHT)
    assert np.all((positions >= 0.0) & (positions < box))


def test_touching_fcc_packs_at_pi_over_sqrt18():
    positions, box = fcc(3)
    phi = positions.shape[0] * np.pi / 6.0 / np.prod(box)
    assert phi == pytest.approx(np.pi / np.sqrt(18.0), rel=TIGHT)
    assert pytest.approx(0.74048, abs=1e-5) == FCC_DENSITY_AT_TOUCHING


def test_slightly_swollen_fcc_has_z_twelve_and_no_rattlers():
    positions, box = fcc(3)
    diameters = np.full(positions.shape[0], 1.0 + 1e-6)
    obs = packing_observables(positions, diameters, box, pair_finder=naive.pairs_within)
    assert obs.z_all == 12.0
    assert obs.z_backbone == 12.0
    assert obs.n_rattlers == 0


def test_hcp_box_is_orthorhombic_with_ideal_c_over_a():
    positions, box = hcp((2, 2, 3), nn_distance=2.0)
    assert positions.shape == (48, 3)
    assert np.allclose(box, [4.0, 4.0 * np.sqrt(3.0), 6.0 * np.sqrt(8.0 / 3.0)], rtol=TIGHT)


def test_ideal_gas_is_uniform_in_the_box():
    positions, box = ideal_gas(4000, [2.0, 3.0, 4.0], np.random.default_rng(0))
    assert positions.shape == (4000, 3)
    assert np.all((positions >= 0.0) & (positions < box))
    # Mean of U(0, L) is L/2 with standard error L / sqrt(12 n): allow 4 standard errors.
    assert np.allclose(positions.mean(axis=0), box / 2, atol=4 * box.max() / np.sqrt(12 * 4000))


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: fcc(0), "n_cells"),
        (lambda: fcc((1, 2)), "n_cells"),
        (lambda: fcc(2.5), "n_cells"),
        (lambda: hcp(nn_distance=-1.0), "nn_distance"),
        (lambda: ideal_gas(0, 1.0, np.random.default_rng()), "n"),
        (lambda: ideal_gas(5, -1.0, np.random.default_rng()), "box"),
        (lambda: ideal_gas(5, 1.0, 42), "rng"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(call, name):
    with pytest.raises(ValueError, match=name):
        call()
