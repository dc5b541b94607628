"""Bond order: Steinhardt Q6 of FCC/HCP/random and the ten Wolde crystal fraction."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.stats import chi2

from loosejam.analysis import (
    bond_coherence,
    bond_harmonics,
    crystal_fraction,
    crystal_like,
    fcc,
    global_bond_order,
    hcp,
    ideal_gas,
    local_bond_order,
    local_qlm,
)

from . import naive

# Perfect-lattice values with 12 nearest neighbours (Steinhardt et al., PRB 28, 784,
# 1983, Table I; the DEM spec rounds them to 0.575 / 0.485); we check 4 digits.
Q6_FCC = 0.57452
Q6_HCP = 0.48476
LATTICE_TOL = 5e-5
BOND_CUTOFF = 1.2  # between the first shell (1) and the second (sqrt 2)


def _bonds(positions, box, cutoff=BOND_CUTOFF):
    return naive.pairs_within(positions, box, cutoff)


def test_harmonics_match_legendre_twin():
    rij = np.random.default_rng(1).normal(size=(200, 3))
    assert np.allclose(bond_harmonics(rij), naive.ylm(6, rij), rtol=0, atol=1e-12)
    assert np.allclose(bond_harmonics(rij, degree=4), naive.ylm(4, rij), rtol=0, atol=1e-12)


def test_harmonics_obey_the_addition_theorem_sum_rule():
    # sum_m |Y_lm|^2 = (2l + 1) / (4 pi) for every direction.
    rij = np.random.default_rng(2).normal(size=(500, 3))
    total = np.sum(np.abs(bond_harmonics(rij)) ** 2, axis=1)
    assert np.allclose(total, 13.0 / (4.0 * np.pi), rtol=1e-12)


@pytest.mark.parametrize(("builder", "expected"), [(fcc, Q6_FCC), (hcp, Q6_HCP)])
def test_close_packed_crystals_have_reference_q6(builder, expected):
    positions, box = builder()
    _, _, rij = _bonds(positions, box)
    q6 = global_bond_order(rij)
    assert q6 == pytest.approx(expected, abs=LATTICE_TOL)
    assert q6 == pytest.approx(naive.global_q(6, rij), rel=1e-12)


def test_q6_is_rotation_invariant():
    positions, box = hcp()
    _, _, rij = _bonds(positions, box)
    rotated = Rotation.random(random_state=3).apply(rij)
    assert global_bond_order(rotated) == pytest.approx(global_bond_order(rij), rel=1e-12)


def test_bond_sign_does_not_matter_for_even_degree():
    positions, box = fcc(2)
    i, j, rij = _bonds(positions, box)
    n = positions.shape[0]
    assert np.allclose(local_qlm(i, j, rij, n), local_qlm(i, j, -rij, n), atol=1e-14)


def test_ideal_gas_q6_squared_scales_as_one_over_bond_count():
    # Isotropic, pairwise independent bonds: M Q6^2 is ~ chi2(26) / 26 (2 x 13 real
    # components of Q_6m, each of variance 1 / (4 pi M)). Accept its central 1 - 2e-4.
    positions, box = ideal_gas(1500, 11.0, np.random.default_rng(4))
    _, _, rij = _bonds(positions, box)
    m_q6_squared = rij.shape[0] * global_bond_order(rij) ** 2
    assert chi2.ppf(1e-4, 26) / 26 < m_q6_squared < chi2.isf(1e-4, 26) / 26
    assert global_bond_order(rij) < 0.05


def test_perfect_crystals_are_fully_crystal_like():
    for builder in (fcc, hcp):
        positions, box = builder()
        i, j, rij = _bonds(positions, box)
        n = positions.shape[0]
        assert crystal_fraction(i, j, rij, n) == 1.0
        # Every site of FCC or HCP sees the same q_6m: all bonds fully coherent.
        assert np.allclose(bond_coherence(local_qlm(i, j, rij, n), i, j), 1.0, atol=1e-12)


def test_fcc_local_q6_equals_global_everywhere():
    positions, box = fcc()
    i, j, rij = _bonds(positions, box)
    q6_local = local_bond_order(local_qlm(i, j, rij, positions.shape[0]))
    assert np.allclose(q6_local, Q6_FCC, atol=LATTICE_TOL)


def test_slightly_disordered_fcc_stays_crystal_like():
    positions, box = fcc(3)
    positions = positions + np.random.default_rng(5).normal(scale=0.03, size=positions.shape)
    i, j, rij = _bonds(positions, box)
    assert crystal_fraction(i, j, rij, positions.shape[0]) >= 0.95
    assert 0.5 < global_bond_order(rij) < Q6_FCC


def test_ideal_gas_has_almost_no_crystal_like_particles():
    positions, box = ideal_gas(1500, 11.0, np.random.default_rng(6))
    # Density 1.13: a 1.4 cutoff gives ~ 13 neighbours, as many as a dense first shell.
    i, j, rij = _bonds(positions, box, cutoff=1.4)
    assert crystal_fraction(i, j, rij, positions.shape[0]) < 0.01


def test_particle_without_bonds_has_zero_qlm_and_is_not_crystal_like():
    i, j = np.array([0]), np.array([1])
    rij = np.array([[0.0, 0.0, 1.0]])
    qlm = local_qlm(i, j, rij, 3)
    assert np.all(qlm[2] == 0.0)
    assert not crystal_like(i, j, rij, 3, min_bonds=1)[2]


def test_no_bonds_give_nan_q6_without_warnings():
    assert np.isnan(global_bond_order(np.zeros((0, 3))))
    empty = np.zeros(0, dtype=np.int64)
    assert crystal_fraction(empty, empty, np.zeros((0, 3)), 4) == 0.0


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: bond_harmonics(np.zeros((1, 3))), "rij"),
        (lambda: bond_harmonics(np.ones((2, 2))), "rij"),
        (lambda: bond_harmonics(np.ones((2, 3)), degree=-1), "degree"),
        (lambda: local_qlm([0], [1], np.ones((2, 3)), 2), "rij"),
        (lambda: crystal_fraction([0], [1], np.ones((1, 3)), 2, coherence=1.5), "coherence"),
        (lambda: crystal_fraction([0], [1], np.ones((1, 3)), 2, min_bonds=0), "min_bonds"),
        (lambda: bond_coherence(np.ones(13), [0], [1]), "qlm"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(call, name):
    with pytest.raises(ValueError, match=name):
        call()
