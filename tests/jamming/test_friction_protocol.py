"""The frictional jamming protocol (loosejam.jamming.protocols.friction) at small N."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loosejam.dem import FireParams, MinimiseResult
from loosejam.dem.frictional_fire import FireRigidState, fire_rigid_steps
from loosejam.jamming import settings_for
from loosejam.jamming.job import jam_dataset, jam_packing
from loosejam.jamming.protocols import Outcome, protocol_knobs
from loosejam.jamming.protocols.friction import lowest_rung_if_collapsed

# a fast compression: at N = 128 the rate changes phi_J by less than the seed scatter
FAST = {"friction_rate": 1.0e-4}


@pytest.fixture(scope="module")
def packings():
    out = {}
    for mu in (0.0, 1.0):
        s = settings_for({"protocol": "friction", "friction_mu": mu, **FAST})
        out[mu] = jam_packing(1.0, 0.0, 1, 128, s, progress=None)
    return out


def test_friction_lowers_phi_j_and_the_contact_number(packings):
    # Silbert (2010): phi_c 0.639 -> 0.556 and z_c 5.96 -> 3.98 from mu = 0 to 1; a
    # 128-sphere packing scatters by ~5e-3 in phi_J and ~0.2 in z
    loose, dense = packings[1.0], packings[0.0]
    assert loose.outcome.status == dense.outcome.status == "ok"
    assert dense.outcome.phi_j - loose.outcome.phi_j > 0.04
    z = {mu: jam_dataset(r).z_backbone.item() for mu, r in packings.items()}
    assert z[1.0] < 4.8 < 5.7 < z[0.0] < 6.4
    assert 0.54 < loose.outcome.phi_j < 0.57 and 0.62 < dense.outcome.phi_j < 0.65


def test_the_final_state_is_mechanically_stable_by_the_stated_criteria(packings):
    result = packings[1.0]
    s = result.settings
    st = result.outcome.state.copy()
    scene = s.contact_scene()
    step = fire_rigid_steps(st, scene, FireParams(), FireRigidState(0.1, 0.1), 0)
    mean = step.mean_contact_force
    assert mean > 0
    assert np.max(np.linalg.norm(step.forces, axis=1)) < s.friction_force_tol * mean
    torque = np.linalg.norm(step.torques, axis=1) / st.diameters
    assert np.max(torque) < s.friction_force_tol * mean
    ds = jam_dataset(result)
    assert 0.0 <= ds.sliding_fraction.item() <= ds.mobilisation.item() <= 1.0
    assert ds.phi_onset.item() == pytest.approx(result.outcome.phi_j, abs=5e-3)
    # bisected to the tolerance, or to one time step's growth if that is coarser
    one_step = 3.0 * s.friction_rate * s.friction_dt * ds.phi_onset.item()
    assert 0 < ds.phi_onset_err.item() <= max(0.5 * s.friction_bisect_tol, one_step)


def test_frictionless_packings_have_no_friction_observables(packings):
    ds = jam_dataset(packings[0.0])
    assert ds.sliding_fraction.item() == 0.0 == ds.mobilisation.item()
    assert packings[0.0].outcome.state.pair_state is None


def test_the_knobs_are_those_the_protocol_reads():
    at_zero = protocol_knobs("friction", "hertz", {"friction_mu": 0.0})
    assert "friction_stiffness_ratio" not in at_zero
    with_mu = protocol_knobs("friction", "hertz", {"friction_mu": 0.5, "quench_phi": 0.7})
    assert with_mu["friction_stiffness_ratio"] == pytest.approx(2 / 7)
    assert "quench_phi" not in with_mu and "preparation" not in with_mu
    with pytest.raises(ValueError, match="friction_rate"):
        settings_for({"protocol": "friction", "friction_rate": -1.0})


def _outcome(phi, pressure, fitted):
    final = MinimiseResult(energy=1.0, energy_per_particle=1.0, pressure=pressure,
                           stress=np.zeros((3, 3)), max_force=0.0, mean_contact_force=1.0,
                           n_contacts=10, steps=1, force_evaluations=1, n_rebuilds=0,
                           converged=True, reason="stable")

    class _S:
        phi = 0.0
    state = _S()
    state.phi = phi
    return Outcome(fitted, 1e-7, state, final)


def test_a_ladder_that_collapses_reports_its_lowest_stable_rung():
    s = settings_for({"protocol": "friction"})
    floor = s.law_pressure_floor
    kept = lowest_rung_if_collapsed(s, _outcome(0.5601, floor * 1.1, 0.5600))
    assert kept.phi_j == 0.5600 and kept.reason == ""
    ended = lowest_rung_if_collapsed(s, _outcome(0.5601, floor * 30, 0.5580))
    assert ended.phi_j == 0.5601
    assert ended.phi_j_err == pytest.approx(0.0021)
    assert "collapsed" in ended.reason and "rung" in ended.reason
    onset = lowest_rung_if_collapsed(s, _outcome(0.5601, floor * 30, 0.5580), 0.5590, 1e-5)
    assert (onset.phi_j, onset.phi_j_err) == (0.5590, 1e-5) and "onset" in onset.reason
    nan_fit = lowest_rung_if_collapsed(s, _outcome(0.5601, floor * 30, math.nan))
    assert nan_fit.phi_j == 0.5601 and math.isnan(nan_fit.phi_j_err)
