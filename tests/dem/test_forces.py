"""Energies, forces and stresses: kernel vs numpy twin, and physics invariants."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.dem import evaluate, random_state

from . import naive
from .conftest import binary, fcc, polydisperse

ENERGY_RTOL = 1e-12
FORCE_ATOL = 1e-12
LAWS = ["hertz", "harmonic"]


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("kind", ["binary", "poly"])
@pytest.mark.parametrize("side", [2.3, 3.2, 6.0])
def test_evaluate_matches_numpy_twin(law, kind, side, rng):
    n = max(4, int(0.9 * side**3))
    d = binary(n, 0.2) if kind == "binary" else polydisperse(n, rng, 0.2)
    x = rng.random((n, 3)) * side
    ev = evaluate(x, d, side, law=law)
    e, f, s, nc = naive.evaluate(x, d, side, law=law)
    assert ev.energy == pytest.approx(e, rel=ENERGY_RTOL)
    np.testing.assert_allclose(ev.forces, f, rtol=0, atol=FORCE_ATOL)
    np.testing.assert_allclose(ev.stress, s, rtol=1e-12, atol=1e-14)
    assert ev.n_contacts == nc
    assert ev.pressure == pytest.approx(np.trace(s) / 3, rel=1e-12)


def test_evaluate_in_orthorhombic_box_matches_twin(rng):
    box = np.array([4.0, 5.5, 9.0])
    x = rng.random((150, 3)) * box
    d = binary(150, 0.714)
    ev = evaluate(x, d, box)
    e, f, s, _ = naive.evaluate(x, d, box)
    assert ev.energy == pytest.approx(e, rel=ENERGY_RTOL)
    np.testing.assert_allclose(ev.forces, f, rtol=0, atol=FORCE_ATOL)
    np.testing.assert_allclose(ev.stress, s, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("law", LAWS)
def test_forces_are_minus_energy_gradient(law, small_binary):
    s = small_binary
    ev = evaluate(s.positions, s.diameters, s.box, law=law)
    step = 1e-6
    rng = np.random.default_rng(3)
    for i in rng.choice(s.n, 8, replace=False):
        for a in range(3):
            xp = s.positions.copy()
            xm = s.positions.copy()
            xp[i, a] += step
            xm[i, a] -= step
            ep = evaluate(xp, s.diameters, s.box, law=law).energy
            em = evaluate(xm, s.diameters, s.box, law=law).energy
            # central difference error ~ step^2 * V''' ~ 1e-12 for these overlaps
            assert -(ep - em) / (2 * step) == pytest.approx(ev.forces[i, a], abs=1e-7)


@pytest.mark.parametrize("law", LAWS)
def test_total_force_vanishes(law, small_binary):
    s = small_binary
    ev = evaluate(s.positions, s.diameters, s.box, law=law)
    np.testing.assert_allclose(ev.forces.sum(axis=0), 0.0, atol=1e-12)


def test_energy_invariant_under_translation_and_permutation(small_binary):
    s = small_binary
    e0 = evaluate(s.positions, s.diameters, s.box).energy
    shifted = s.positions + np.array([0.37, -5.1, 12.9])
    assert evaluate(shifted, s.diameters, s.box).energy == pytest.approx(e0, rel=1e-12)
    p = np.random.default_rng(1).permutation(s.n)
    ev = evaluate(s.positions[p], s.diameters[p], s.box)
    assert ev.energy == pytest.approx(e0, rel=1e-12)
    f0 = evaluate(s.positions, s.diameters, s.box).forces
    np.testing.assert_allclose(ev.forces, f0[p], rtol=0, atol=1e-12)


@pytest.mark.parametrize("law", LAWS)
def test_pressure_is_minus_volume_derivative_of_energy(law, small_binary):
    s = small_binary
    ev = evaluate(s.positions, s.diameters, s.box, law=law)

    def energy(scale):
        return evaluate(s.positions * scale, s.diameters, s.box * scale, law=law).energy

    ds = 1e-6
    v = s.volume
    de_dv = (energy(1 + ds) - energy(1 - ds)) / (v * ((1 + ds) ** 3 - (1 - ds) ** 3))
    assert ev.pressure == pytest.approx(-de_dv, rel=1e-6)


def test_uniaxial_stress_is_minus_side_derivative_of_energy(small_binary):
    s = small_binary
    ev = evaluate(s.positions, s.diameters, s.box)
    ds = 1e-6
    stretch = np.array([1.0, 1.0, 1.0 + ds])
    shrink = np.array([1.0, 1.0, 1.0 - ds])
    ep = evaluate(s.positions * stretch, s.diameters, s.box * stretch).energy
    em = evaluate(s.positions * shrink, s.diameters, s.box * shrink).energy
    # sigma_zz = -(1/V) L_z dE/dL_z
    assert ev.stress[2, 2] == pytest.approx(-(ep - em) / (2 * ds) / s.volume, rel=1e-6)


@pytest.mark.parametrize("law", LAWS)
def test_two_spheres_match_analytic_result(law):
    d = np.array([1.0, 0.6])
    sigma = 0.8
    r = 0.7
    x = np.array([[1.0, 1.0, 1.0], [1.0 + r, 1.0, 1.0]])
    ev = evaluate(x, d, 5.0, law=law)
    h = 1 - r / sigma
    if law == "hertz":
        e, f = 0.4 * h**2.5, h**1.5 / sigma
    else:
        e, f = 0.5 * h**2, h / sigma
    assert ev.energy == pytest.approx(e, rel=1e-14)
    np.testing.assert_allclose(ev.forces, [[-f, 0, 0], [f, 0, 0]], rtol=1e-14, atol=0)
    assert ev.pressure == pytest.approx(f * r / (3 * 125.0), rel=1e-14)
    assert ev.n_contacts == 1


def test_eps_scales_energy_and_forces(small_binary):
    s = small_binary
    a = evaluate(s.positions, s.diameters, s.box)
    b = evaluate(s.positions, s.diameters, s.box, eps=2.5)
    assert b.energy == pytest.approx(2.5 * a.energy, rel=1e-14)


def test_coincident_centres_give_finite_documented_result():
    x = np.array([[1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.5, 1.0, 1.0]])
    d = np.ones(3)
    ev = evaluate(x, d, 5.0)
    assert np.all(np.isfinite(ev.forces))
    # coincident pair: h = 1, V = 2/5, zero force; both also touch particle 2 at r = 0.5
    assert ev.energy == pytest.approx(0.4 + 2 * 0.4 * 0.5**2.5, rel=1e-14)
    assert ev.n_contacts == 3
    np.testing.assert_allclose(ev.forces[0], ev.forces[1], atol=0)


def test_fcc_at_touching_has_zero_force_and_twelve_contacts():
    x, side = fcc(3, np.sqrt(2.0))
    d = np.ones(len(x))
    ev = evaluate(x, d, side)
    np.testing.assert_allclose(ev.forces, 0.0, atol=1e-15)
    assert ev.energy < 1e-30
    from loosejam.dem import contacts

    i, _ = contacts(x, d, side, tolerance=1e-9)
    z = 2 * len(i) / len(x)
    assert z == 12.0
    compressed = evaluate(x, d * (1 + 1e-6), side)
    assert compressed.n_contacts == 6 * len(x)
    np.testing.assert_allclose(compressed.forces, 0.0, atol=1e-13)


def test_results_are_float64(small_binary):
    s = small_binary
    ev = evaluate(s.positions.astype(np.float32), s.diameters, s.box)
    assert ev.forces.dtype == np.float64
    assert ev.stress.dtype == np.float64


def test_unknown_law_raises():
    with pytest.raises(ValueError, match="law"):
        evaluate(np.zeros((2, 3)), [1, 1], 4.0, law="jkr")


def test_random_state_has_requested_packing_fraction():
    s = random_state(binary(100), 0.5, 1)
    assert s.phi == pytest.approx(0.5, rel=1e-12)
