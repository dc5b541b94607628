"""FIRE 2.0 minimisation: hard starts, convergence rules, list reuse, reproducibility."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.dem import Scene, State, evaluate, minimise, random_state
from loosejam.dem.neighbours import build_list

from . import naive
from .conftest import binary

HERTZ = Scene.from_config({"law": "hertz", "skin": 0.2})


def test_heavy_overlap_start_at_phi_070_minimises_without_nan():
    s = random_state(binary(400), 0.70, 11)
    res = minimise(s, HERTZ, max_steps=20_000, force_tol=1e-6)
    assert np.all(np.isfinite(s.positions))
    assert np.isfinite(res.energy) and np.isfinite(res.pressure)
    assert res.converged and res.reason == "force"
    assert res.pressure > 0  # phi = 0.70 is above jamming: a jammed packing
    ev = evaluate(s.positions, s.diameters, s.box)
    assert ev.energy == pytest.approx(res.energy, rel=1e-12)
    assert np.max(np.linalg.norm(ev.forces, axis=1)) < 1e-6 * ev.mean_contact_force


def test_dilute_start_unjams_below_1e16_per_particle_within_1e4_steps():
    s = random_state(binary(400), 0.30, 5)
    res = minimise(s, HERTZ, max_steps=10_000)
    assert res.converged and res.reason == "energy"
    assert res.energy_per_particle < 1e-16
    assert res.steps < 10_000


def test_energy_decreases_from_random_start(small_binary):
    e0 = evaluate(small_binary.positions, small_binary.diameters, small_binary.box).energy
    res = minimise(small_binary, HERTZ, max_steps=500, force_tol=0.0, energy_tol=0.0)
    assert res.energy < 0.1 * e0
    assert res.steps == 500 and res.force_evaluations == 501
    assert res.reason == "max_steps" and not res.converged


def test_same_seed_gives_bit_identical_results():
    runs = []
    for _ in range(2):
        s = random_state(binary(300), 0.66, 20250722)
        res = minimise(s, HERTZ, max_steps=1500, force_tol=0.0, energy_tol=0.0)
        runs.append((s.positions.copy(), res.energy, res.pressure, res.n_rebuilds))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1:] == runs[1][1:]


def _list_contains_all_contacts(state: State) -> bool:
    cache = state._neighbours
    n = state.n
    rows = np.repeat(np.arange(n), np.diff(cache.start))
    a = cache.perm[rows]
    b = cache.perm[cache.idx[: cache.start[n]]]
    listed = set(zip(np.minimum(a, b).tolist(), np.maximum(a, b).tolist(), strict=True))
    i, j = naive.contacts(state.positions, state.diameters, state.box)
    return set(zip(i.tolist(), j.tolist(), strict=True)) <= listed


def test_repeated_growth_and_minimisation_stays_correct():
    s = random_state(binary(300), 0.58, 2)
    minimise(s, HERTZ, max_steps=5000, force_tol=1e-8)
    for _ in range(6):
        s.scale_diameters(1.004)
        res = minimise(s, HERTZ, max_steps=5000, force_tol=1e-8)
        assert _list_contains_all_contacts(s)
        ev = evaluate(s.positions, s.diameters, s.box)
        # wrapping positions into the box moves them by ~1 ulp: h ~ 1e-7 gives ~1e-9 rel.
        assert ev.energy == pytest.approx(res.energy, rel=1e-8, abs=1e-300)
    # growth beyond the skin (0.3 > 0.2) must force a rebuild and still be exact
    s.scale_diameters(1.3)
    res = minimise(s, HERTZ, max_steps=1, force_tol=0.0, energy_tol=0.0)
    assert res.n_rebuilds >= 1
    ev = evaluate(s.positions, s.diameters, s.box)
    assert ev.energy == pytest.approx(res.energy, rel=1e-12)


def test_neighbour_list_is_reused_across_calls_when_valid():
    s = random_state(binary(300), 0.64, 9)
    minimise(s, HERTZ, max_steps=20_000, force_tol=1e-9)
    res = minimise(s, HERTZ, max_steps=10, force_tol=0.0, energy_tol=0.0)
    assert res.n_rebuilds == 0


def test_positions_changed_outside_are_detected():
    s = random_state(binary(300), 0.64, 9)
    minimise(s, HERTZ, max_steps=200, force_tol=0.0, energy_tol=0.0)
    s.positions[:] = np.random.default_rng(0).random((s.n, 3)) * s.box
    res = minimise(s, HERTZ, max_steps=0)
    assert res.n_rebuilds == 1
    assert res.energy == pytest.approx(evaluate(s.positions, s.diameters, s.box).energy)


def test_uniaxial_box_change_rebuilds_and_stays_exact():
    s = random_state(binary(300), 0.60, 4)
    minimise(s, HERTZ, max_steps=3000, force_tol=1e-8)
    box = s.box.copy()
    box[2] *= 0.97
    s.set_box(box)
    res = minimise(s, HERTZ, max_steps=3000, force_tol=1e-8)
    assert res.n_rebuilds >= 1
    ev = evaluate(s.positions, s.diameters, s.box)
    # wrapping positions into the box moves them by ~1 ulp: h ~ 1e-7 gives ~1e-9 rel.
    assert ev.energy == pytest.approx(res.energy, rel=1e-8, abs=1e-300)
    np.testing.assert_allclose(res.stress, res.stress.T, rtol=0, atol=1e-15)


def test_absolute_force_tolerance_is_honoured():
    s = random_state(binary(200), 0.70, 3)
    res = minimise(s, HERTZ, max_steps=20_000, force_tol=1e-7, relative_force_tol=False)
    assert res.reason == "force" and res.max_force < 1e-7


def test_harmonic_law_minimises():
    s = random_state(binary(200), 0.70, 3)
    res = minimise(s, Scene.from_config({"law": "harmonic"}), max_steps=20_000, force_tol=1e-8)
    assert res.converged and res.pressure > 0


def test_minimise_keeps_velocities_unallocated(small_binary):
    minimise(small_binary, HERTZ, max_steps=10)
    assert small_binary.velocities is None


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"max_steps": -1}, "max_steps"), ({"force_tol": -1.0}, "force_tol")],
)
def test_bad_minimise_arguments_raise(kwargs, name, small_binary):
    with pytest.raises(ValueError, match=name):
        minimise(small_binary, HERTZ, **kwargs)


def test_build_list_of_sorted_state_is_consistent(small_binary):
    cache = build_list(small_binary.positions, small_binary.diameters, small_binary.box, 0.3)
    # sorted copy is a permutation of the input
    np.testing.assert_array_equal(np.sort(cache.perm), np.arange(small_binary.n))
    np.testing.assert_array_equal(cache.d, small_binary.diameters[cache.perm])
