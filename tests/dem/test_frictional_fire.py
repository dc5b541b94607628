"""Frictional FIRE (loosejam.dem.frictional_fire): relaxation to mechanical balance."""

from __future__ import annotations

import numpy as np
import pytest

from loosejam.analysis.friction import frictional_contacts
from loosejam.dem import FireParams, Scene, minimise, random_state
from loosejam.dem.effects.friction import Friction
from loosejam.dem.frictional_fire import FireRigidState, fire_rigid_steps
from tests.dem.conftest import binary


def _scene(mu):
    effects = [{"name": "friction", "mu": mu}] if mu else []
    return Scene.from_config({"effects": effects})


def _compressed(n=150, seed=4, phi=0.66):
    st = random_state(binary(n, 0.8), phi, seed)
    minimise(st, Scene(), max_steps=4000, force_tol=1e-4)
    rng = np.random.default_rng(seed)
    # kick it out of balance: the relaxation has work to do, with sliding and sticking
    st.positions += rng.normal(size=st.positions.shape) * 2e-3
    return st


def _relax(st, mu, steps, chunk):
    fire = FireParams(dt_start=0.05)
    fs = FireRigidState(0.05, fire.alpha_start)
    out = None
    for _ in range(steps // chunk):
        out = fire_rigid_steps(st, _scene(mu), fire, fs, chunk)
    return out


def test_relaxes_a_frictional_packing_to_force_and_torque_balance():
    st = _compressed()
    # a small mu, so that the relaxation leaves some contacts at the Coulomb limit
    start = _relax(st.copy(), 0.05, 10, 10)
    res = _relax(st, 0.05, 4000, 200)
    mean = res.mean_contact_force
    assert np.max(np.linalg.norm(start.forces, axis=1)) > 1e-2 * mean
    assert np.max(np.linalg.norm(res.forces, axis=1)) < 1e-6 * mean
    assert np.max(np.linalg.norm(res.torques, axis=1) / st.diameters) < 1e-6 * mean
    assert res.kinetic_energy < 1e-12 * res.energy
    # the packing stays jammed, and some contacts hold at the Coulomb limit, some stick
    fc = frictional_contacts(st.positions, st.diameters, st.box, np.zeros(st.n, np.int64),
                             st.pair_state, Friction(0.05))
    assert res.pressure > 1e-3 and 0.0 < fc.sliding_fraction < 0.5 < fc.mobilisation


def test_chunks_do_not_change_the_relaxation():
    # the FIRE state (dt, alpha, P > 0 count) and the springs carry across calls
    a, b = _compressed(), _compressed()
    ra = _relax(a, 0.5, 600, 600)
    rb = _relax(b, 0.5, 600, 150)
    np.testing.assert_allclose(b.positions, a.positions, rtol=0, atol=1e-12)
    assert rb.pressure == pytest.approx(ra.pressure, rel=1e-9)


def test_without_friction_it_finds_the_minimum_fire_finds():
    # mu = 0: no tangential forces, no torques; the balanced state is an energy minimum,
    # so its energy and pressure agree with FIRE 2.0's to the tolerance
    a, b = _compressed(seed=7), _compressed(seed=7)
    res = _relax(a, 0.0, 4000, 200)
    ref = minimise(b, Scene(), max_steps=20000, force_tol=1e-9)
    assert not np.any(res.torques)
    assert res.energy == pytest.approx(ref.energy, rel=1e-6)
    assert res.pressure == pytest.approx(ref.pressure, rel=1e-6)


def test_rejects_a_negative_step_count():
    st = _compressed(n=40)
    with pytest.raises(ValueError, match="n_steps"):
        fire_rigid_steps(st, _scene(0.5), FireParams(), FireRigidState(0.05, 0.25), -1)
