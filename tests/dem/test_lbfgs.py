"""L-BFGS polish: the minimum FIRE finds, its force rule, rebuilds, budget, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.dem import Scene, State, evaluate, minimise, random_state
from loosejam.dem.lbfgs import polish

from .conftest import binary

HERTZ = Scene.from_config({"law": "hertz", "skin": 0.2})


def _jammed(n: int = 300, phi: float = 0.66, seed: int = 2, tol: float = 1e-3) -> State:
    s = random_state(binary(n), phi, seed)
    minimise(s, HERTZ, max_steps=50_000, force_tol=tol)
    return s


def test_polish_reaches_the_minimum_fire_reaches():
    start = _jammed()
    by_fire, by_lbfgs = start.copy(), start.copy()
    fire = minimise(by_fire, HERTZ, max_steps=200_000, force_tol=1e-9)
    lbfgs = polish(by_lbfgs, HERTZ, max_steps=200_000, force_tol=1e-9)
    assert lbfgs.converged and lbfgs.reason == "force"
    # from a state at 1e-3 both descend into the same basin: same energy and pressure
    assert lbfgs.energy == pytest.approx(fire.energy, rel=1e-9)
    assert lbfgs.pressure == pytest.approx(fire.pressure, rel=1e-7)
    assert lbfgs.force_evaluations < fire.force_evaluations


def test_polish_honours_the_relative_force_rule_by_brute_force():
    s = _jammed(seed=5)
    res = polish(s, HERTZ, max_steps=100_000, force_tol=1e-7)
    ev = evaluate(s.positions, s.diameters, s.box)
    assert res.reason == "force"
    assert np.max(np.linalg.norm(ev.forces, axis=1)) < 1e-7 * ev.mean_contact_force
    assert ev.energy == pytest.approx(res.energy, rel=1e-9)
    assert ev.pressure == pytest.approx(res.pressure, rel=1e-9)


def test_energy_never_rises_along_the_polish():
    s = _jammed(seed=7)
    energies = [evaluate(s.positions, s.diameters, s.box).energy]
    for _ in range(20):  # ten accepted steps at a time: Armijo makes each one downhill
        polish(s, HERTZ, max_steps=10, force_tol=0.0, energy_tol=0.0)
        energies.append(evaluate(s.positions, s.diameters, s.box).energy)
    assert np.all(np.diff(energies) <= 1e-15 * energies[0])
    assert energies[-1] < energies[0]


def test_unjammed_state_stops_on_energy():
    s = random_state(binary(200), 0.40, 3)
    res = polish(s, HERTZ, max_steps=20_000, max_move=0.05)
    assert res.converged and res.reason == "energy"
    assert res.energy_per_particle < 1e-16


def test_rebuilds_during_the_polish_keep_forces_exact():
    # a far start and a thin skin: particles cross the skin, the list is rebuilt
    thin = Scene.from_config({"law": "hertz", "skin": 0.02})
    s = random_state(binary(200), 0.70, 9)
    res = polish(s, thin, max_steps=50_000, force_tol=1e-6, max_move=0.01)
    assert res.n_rebuilds > 1 and res.reason == "force"
    ev = evaluate(s.positions, s.diameters, s.box)
    assert np.max(np.linalg.norm(ev.forces, axis=1)) < 1e-6 * ev.mean_contact_force


def test_step_budget_stops_unconverged():
    s = _jammed(seed=3)
    res = polish(s, HERTZ, max_steps=4, force_tol=0.0, energy_tol=0.0)
    assert res.reason == "max_steps" and not res.converged and res.steps == 4


def test_same_start_gives_bit_identical_polish():
    start = _jammed(seed=4)
    a, b = start.copy(), start.copy()
    ra = polish(a, HERTZ, max_steps=300, force_tol=0.0, energy_tol=0.0)
    rb = polish(b, HERTZ, max_steps=300, force_tol=0.0, energy_tol=0.0)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert ra.energy == rb.energy


def test_harmonic_law_polishes():
    harmonic = Scene.from_config({"law": "harmonic", "skin": 0.2})
    s = random_state(binary(200), 0.70, 3)
    minimise(s, harmonic, max_steps=50_000, force_tol=1e-2)
    res = polish(s, harmonic, max_steps=50_000, force_tol=1e-8)
    assert res.reason == "force" and res.pressure > 0


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"max_steps": -1}, "max_steps"), ({"force_tol": -1.0}, "force_tol"),
     ({"memory": 0}, "memory"), ({"max_move": 0.0}, "max_move")],
)
def test_bad_polish_arguments_raise(kwargs, name, small_binary):
    with pytest.raises(ValueError, match=name):
        polish(small_binary, HERTZ, **kwargs)
