"""Scenes compile exactly the named effects; damped dynamics behaves physically."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.dem import Scene, minimise, random_state, run_dynamics
from loosejam.dem.dynamics import dynamics_kernel
from loosejam.dem.effects.viscous_damping import ViscousDamping
from loosejam.dem.fire import fire_kernel

from .conftest import binary


def test_scene_from_config_reads_law_skin_effects_and_fire():
    sc = Scene.from_config(
        {
            "law": "harmonic",
            "skin": 0.25,
            "effects": [{"name": "viscous_damping", "gamma": 0.3}],
            "fire": {"dt_start": 0.01, "n_delay": 10},
        }
    )
    assert sc.law == "harmonic" and sc.skin == 0.25
    assert sc.effects == (ViscousDamping(0.3, 0.3),)  # gamma_rot defaults to gamma
    c = sc.fire.constants()
    assert c.dt_max == pytest.approx(0.1) and c.dt_min == pytest.approx(2e-4)
    assert c.n_delay == 10 and c.f_inc == 1.1 and c.alpha_start == 0.25


@pytest.mark.parametrize(
    ("config", "name"),
    [
        ({"lawx": "hertz"}, "unknown keys"),
        ({"law": "jkr"}, "law"),
        ({"skin": -1}, "skin"),
        ({"effects": ["gravityx"]}, "effects"),
        ({"fire": {"dt": 1}}, "fire"),
        ({"fire": {"f_dec": 2.0}}, "f_dec"),
        ({"effects": [{"name": "viscous_damping", "gamma": -1}]}, "gamma"),
    ],
)
def test_bad_scene_config_raises_naming_key(config, name):
    with pytest.raises(ValueError, match=name):
        Scene.from_config(config)


def test_frictionless_scene_kernel_is_specialised_without_effects(small_binary):
    """The jamming scene's kernel is the Tuple(()) specialisation: no effect code."""
    sc = Scene.from_config({})
    assert sc.effect_records(minimisation=True) == ()
    minimise(small_binary, sc, max_steps=5)
    sigs = [str(s) for s in fire_kernel.signatures]
    assert any("Hertz(float64 x 1), Tuple(())," in s for s in sigs)
    # no velocity or per-contact state is allocated on the state
    assert small_binary.velocities is None
    assert small_binary.angular_velocities is None and small_binary.pair_state is None
    assert set(vars(small_binary)) == {"positions", "diameters", "box", "velocities",
                                       "angular_velocities", "pair_state", "_neighbours"}


def test_damped_scene_compiles_its_own_specialisation(small_binary):
    sc = Scene.from_config({"effects": [{"name": "viscous_damping", "gamma": 1.0}]})
    run_dynamics(small_binary, sc, n_steps=3, dt=0.01)
    sigs = [str(s) for s in dynamics_kernel.signatures]
    assert any("UniTuple(ViscousDamping(float64 x 2), 1)" in s for s in sigs)


# The test effects live in the package (importable by numba's cache index).
import loosejam.dem.effects.testing  # noqa: E402, F401


def test_new_effect_is_one_registration_without_kernel_edits():
    # one particle, no contacts: x(t) = g t^2 / 2 under a constant push
    s = random_state(np.ones(1), 0.01, 0)
    x0 = s.positions.copy()
    sc = Scene.from_config({"effects": [{"name": "test_push", "g": 2.0}]})
    run_dynamics(s, sc, n_steps=100, dt=0.01)
    u = (s.positions - x0 + s.box / 2) % s.box - s.box / 2
    assert u[0, 0] == pytest.approx(0.5 * 2.0 * 1.0**2, rel=1e-12)
    assert s.velocities[0, 0] == pytest.approx(2.0, rel=1e-12)


def test_pair_effect_adds_to_contact_forces(small_binary):
    a = small_binary.copy()
    b = small_binary.copy()
    plain = Scene.from_config({})
    doubled = Scene.from_config({"effects": [{"name": "test_pair_push", "a": 1.0}]})
    # with the pair effect the contact force is doubled: one step of dynamics moves
    # every particle exactly twice as far from rest
    run_dynamics(a, plain, n_steps=1, dt=1e-3)
    run_dynamics(b, doubled, n_steps=1, dt=1e-3)

    def disp(s):
        u = s.positions - small_binary.positions
        return u - s.box * np.rint(u / s.box)

    np.testing.assert_allclose(disp(b), 2 * disp(a), rtol=1e-9, atol=1e-15)


def test_viscous_damping_decays_velocity_exponentially():
    s = random_state(np.ones(1), 0.01, 0)
    s.velocities = np.array([[1.0, 0.0, 0.0]])
    gamma, dt, n = 0.5, 1e-3, 2000
    sc = Scene.from_config({"effects": [{"name": "viscous_damping", "gamma": gamma}]})
    res = run_dynamics(s, sc, n_steps=n, dt=dt)
    assert s.velocities[0, 0] == pytest.approx(np.exp(-gamma * n * dt), rel=1e-3)
    assert res.kinetic_energy == pytest.approx(0.5 * s.velocities[0, 0] ** 2, rel=1e-12)


def test_undamped_dynamics_conserves_energy():
    s = random_state(binary(200), 0.60, 8)
    minimise(s, Scene(), max_steps=200, force_tol=0, energy_tol=0)
    s.velocities = np.random.default_rng(1).normal(0, 0.01, (s.n, 3))
    sc = Scene.from_config({})
    r0 = run_dynamics(s, sc, n_steps=0, dt=0.01)
    r1 = run_dynamics(s, sc, n_steps=2000, dt=0.01)
    e0 = r0.potential_energy + r0.kinetic_energy
    e1 = r1.potential_energy + r1.kinetic_energy
    assert e1 == pytest.approx(e0, rel=1e-3)


def test_damped_dynamics_relaxes_overlaps():
    s = random_state(binary(300), 0.70, 3)
    sc = Scene.from_config({"effects": [{"name": "viscous_damping", "gamma": 1.0}]})
    r0 = run_dynamics(s, sc, n_steps=0, dt=0.05)
    r1 = run_dynamics(s, sc, n_steps=3000, dt=0.05)
    assert np.all(np.isfinite(s.positions)) and np.all(np.isfinite(s.velocities))
    assert r1.potential_energy < 0.05 * r0.potential_energy
    assert r1.kinetic_energy < 1e-3 * r0.potential_energy


def test_run_dynamics_rejects_bad_dt(small_binary):
    with pytest.raises(ValueError, match="dt"):
        run_dynamics(small_binary, Scene(), n_steps=1, dt=0.0)
