"""The damped uniaxial compression (paper_md_*): detectors, counts, and the physics."""

import math

import numpy as np
import pytest

from loosejam.dem import Scene, State, evaluate, random_state
from loosejam.jamming import dynamic, jam_packing, run_protocol, settings_for
from loosejam.jamming.packing import composition, initial_state
from loosejam.jamming.protocols import Driver
from loosejam.jamming.protocols.paper_md import md_outcomes

FAST = {"max_force_evaluations": 3_000_000, "md_strain_rate": 1e-4, "md_probe_every": 4}


def test_contact_threshold_is_the_overlap_of_one_pair_holding_the_energy():
    for energy in (1e-16, 1e-12):
        h = dynamic.contact_threshold(energy, "hertz")
        assert 0.4 * h**2.5 == pytest.approx(energy, rel=1e-12)
        g = dynamic.contact_threshold(energy, "harmonic")
        assert 0.5 * g**2 == pytest.approx(energy, rel=1e-12)
    assert dynamic.contact_threshold(1e-16) == pytest.approx(5.74e-7, rel=1e-2)
    with pytest.raises(ValueError, match="law"):
        dynamic.contact_threshold(1e-16, "hooke")


def test_crossing_is_linear_between_the_samples_around_it():
    phi = np.array([0.60, 0.61, 0.62, 0.63])
    z = np.array([1.0, 4.0, 7.0, 8.0])
    assert dynamic.crossing_phi(phi, z, 6.0) == pytest.approx(0.61 + 0.01 * 2 / 3, abs=1e-15)
    assert dynamic.crossing_phi(phi, z, 0.5) == 0.60
    assert math.isnan(dynamic.crossing_phi(phi, z, 9.0))


def test_knee_is_the_end_of_the_steep_rise():
    # Z jumps between 0.630 and 0.631 (slope 5500), then rises as 4 sqrt(dphi):
    # slopes after the jump are ~4/(2 sqrt(dphi)) ~ 60 and below: the knee is 0.631.
    phi = np.round(np.arange(0.625, 0.640, 1e-3), 6)
    z = np.where(phi < 0.6305, 0.1, 5.6 + 4.0 * np.sqrt(np.clip(phi - 0.631, 0, None)))
    assert dynamic.knee_phi(phi, z, 0.1) == pytest.approx(0.631)
    # a smooth ramp whose slope halves every sample: the knee moves with the fraction
    ramp = np.cumsum(np.r_[0.0, 2.0 ** -np.arange(8)])
    x = np.arange(ramp.size) * 1.0
    assert dynamic.knee_phi(x, ramp, 0.3) == 2.0  # slopes 1, 1/2, 1/4 < 0.3
    assert dynamic.knee_phi(x, ramp, 0.1) == 4.0  # 1/16 < 0.1
    assert math.isnan(dynamic.knee_phi(x[:2], ramp[:2], 0.1))
    with pytest.raises(ValueError, match="fraction"):
        dynamic.knee_phi(x, ramp, 1.0)


def test_damped_relaxation_unjams_a_dilute_overlapping_state():
    state = random_state(np.ones(32), 0.3, 3)
    scene = Scene.from_config({"effects": [{"name": "viscous_damping", "gamma": 0.5}]})
    before = evaluate(state.positions, state.diameters, state.box).energy
    rel = dynamic.relax(state, scene, dt=0.1, energy_tol=1e-16, force_tol=1e-3,
                        max_steps=200_000)
    assert before > 1e-3 and rel.reason == "unjammed" and rel.energy / 32 < 1e-16


@pytest.fixture(scope="module")
def compression():
    settings = settings_for({"protocol": "paper_md_z6", **FAST})
    state = initial_state(composition(128, 1.0, 0.0), 3, settings.phi_start)
    driver = Driver(settings, progress=None)
    driver.minimise(state, decide=True)
    outcomes = md_outcomes(driver, state)
    return driver, outcomes


def test_compression_gives_both_stops_from_one_run(compression):
    driver, outcomes = compression
    trace = driver.md_trace
    z6, knee = outcomes["paper_md_z6"], outcomes["paper_md_knee"]
    assert z6.status == "ok" and knee.status == "ok"
    assert 0.60 < z6.phi_j < 0.70 and 0.60 < knee.phi_j < 0.70
    assert z6.phi_j == trace.z6() and knee.phi_j == trace.knee()
    # the relaxed probe used by the Z = 6 stop has Z (all particles, h > h_min) >= 6
    # and a pressure (at N = 128 and this fast rate p ~ 2e-5, largest h ~ 2e-3: 4x the
    # paper's 0.1 % of a radius, h = 5e-4; recorded, not hidden: max_overlap)
    _, _, h = dynamic.overlaps(z6.state)
    assert 2 * np.count_nonzero(h > driver.settings.md_h_min) / 128 >= 6.0
    assert 1e-7 < z6.final.pressure < 1e-3 and 0 < h.max() < 1e-2
    assert driver.force_evaluations >= trace.force_evaluations > 0


def test_naive_count_reaches_six_below_the_relaxed_one(compression):
    # The point: a compressed fluid carries its viscous stress through
    # rate-made overlaps, so counting every overlap of the moving state reaches Z = 6
    # before the packing is jammed; the relaxed probes there have no network.
    driver, outcomes = compression
    trace = driver.md_trace
    assert trace.z6("naive") < outcomes["paper_md_z6"].phi_j - 1e-3
    phi, z = trace.arrays("relaxed")
    below = phi < trace.z6("naive")
    assert below.any() and np.all(z[below] < 1.0)
    sens = trace.knee_sensitivity()
    assert all(math.isfinite(v) for v in sens.values())
    assert list(sens.values()) == sorted(sens.values(), reverse=True)


def test_paper_z6_follows_both_counts_and_the_threshold_count_is_later():
    result = jam_packing(1.0, 0.0, 7, 64, settings_for({"protocol": "paper_z6", **FAST}),
                         progress=None)
    rows = np.array(result.outcome.trace)
    assert result.outcome.status == "ok"
    assert np.all(rows[:, 2] <= rows[:, 1])  # h > h_min counts a subset of the overlaps
    assert rows[-1, 1] >= 6.0 and rows[-1, 2] >= 6.0
    above = jam_packing(1.0, 0.0, 7, 64, settings_for(
        {"protocol": "paper_z6", "paper_z6_count": "above_h_min", **FAST}), progress=None)
    assert above.outcome.phi_j >= result.outcome.phi_j


def test_md_protocol_runs_through_run_protocol():
    state = initial_state(composition(64, 0.9, 0.1), 2, 0.55)
    outcome, driver = run_protocol(settings_for({"protocol": "paper_md_knee", **FAST}), state,
                                   progress=None)
    assert outcome.status == "ok" and 0.6 < outcome.phi_j < 0.7
    assert isinstance(outcome.state, State) and driver.force_evaluations > 0
