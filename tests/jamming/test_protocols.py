"""Jamming protocols on small packings: physics, hard cases, reproducibility, CLI."""

import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from loosejam.analysis import fcc
from loosejam.dem import State, evaluate
from loosejam.jamming import (
    composition,
    initial_state,
    jam_dataset,
    jam_packing,
    protocols,
    run_protocol,
    settings_for,
)
from loosejam.jamming.packing import set_phi
from loosejam.jamming.protocols import DEFAULTS, extrapolate
from loosejam.jamming.protocols import driver as driver_module
from loosejam.jamming.protocols.paper_z6 import z_all_particles

FAST = {"max_force_evaluations": 3_000_000}
PHI_FCC = np.pi / np.sqrt(18.0)


def _jam(rr, xs, seed, n, **settings):
    return jam_packing(rr, xs, seed, n, settings_for({**FAST, **settings}), progress=None)


def test_rounding_of_small_sphere_number_is_half_up():
    assert composition(5000, 0.9, 1e-4).n_small == 1
    assert composition(5000, 0.9, 1e-5).n_small == 0
    assert composition(5000, 0.9, 0.1).n_small == 500
    assert composition(5000, 1.0, 0.3).is_mono and composition(100, 0.5, 1.0).is_mono
    assert not composition(5000, 0.9, 1e-4).is_mono


@pytest.mark.parametrize(
    ("args", "match"),
    [((1, 0.9, 0.1), "n_particles"), ((100, 0.0, 0.1), "size_ratio"),
     ((100, 1.2, 0.1), "size_ratio"), ((100, 0.9, -0.1), "x_small"),
     ((100, 0.9, 1.1), "x_small")],
)
def test_bad_composition_raises_naming_the_value(args, match):
    with pytest.raises(ValueError, match=match):
        composition(*args)


def test_unknown_protocol_raises_before_any_work():
    with pytest.raises(ValueError, match="protocol='anneal'"):
        settings_for({"protocol": "anneal"})


@pytest.fixture(scope="module")
def mono_small():
    return _jam(1.0, 0.0, 1, 64)


def test_mono_equivalent_points_give_identical_packings(mono_small):
    # X_s = 0, X_s = 1 and R_r = 1 are all the mono system: bit-identical phi_J.
    for rr, xs in [(0.8, 0.0), (0.8, 1.0), (1.0, 0.4)]:
        other = _jam(rr, xs, 1, 64)
        assert other.outcome.phi_j == mono_small.outcome.phi_j


def test_same_seed_same_result_bit_for_bit(mono_small):
    again = _jam(1.0, 0.0, 1, 64)
    assert again.outcome.phi_j == mono_small.outcome.phi_j
    assert again.force_evaluations == mono_small.force_evaluations
    np.testing.assert_array_equal(again.outcome.state.positions,
                                  mono_small.outcome.state.positions)


def test_final_state_is_isostatic_and_disordered(mono_small):
    obs = mono_small.observables
    assert mono_small.outcome.status == "ok"
    assert 0.58 < mono_small.outcome.phi_j < 0.68
    # Backbone of a jammed periodic packing: at least 3(N'-1)+1 contacts.
    assert obs.isostatic_excess >= 0
    assert obs.z_backbone >= 6 - 4 / obs.n_backbone - 1e-12
    assert abs(obs.z_backbone - 6) < 0.35  # N' ~ 60: 6 - 4/N' plus O(sqrt(p^(2/3)))
    assert mono_small.outcome.final.pressure <= 1.1 * DEFAULTS["pressure_floor"]


def test_one_small_sphere_runs_as_a_binary_packing():
    result = _jam(0.9, 0.01, 2, 64)  # floor(0.64 + 0.5) = 1 small sphere
    assert result.comp.n_small == 1 and result.outcome.status == "ok"
    diameters = result.outcome.state.diameters
    assert np.count_nonzero(diameters < diameters.max()) == 1


def test_very_small_spheres_rattle():
    result = _jam(0.3, 0.5, 3, 128)
    assert result.outcome.status == "ok"
    assert result.observables.n_rattlers_small > 10
    assert result.observables.n_rattlers_large < result.observables.n_rattlers_small


def test_sixteen_spheres_jam():
    result = _jam(1.0, 0.0, 4, 16)
    assert result.outcome.status == "ok" and 0.5 < result.outcome.phi_j < 0.75


@pytest.mark.parametrize("protocol", ["extrapolate", "bisect"])
def test_packing_jammed_from_the_start(protocol):
    result = _jam(1.0, 0.0, 5, 64, protocol=protocol, phi_start=0.72, quench_phi=0.72,
                  bisect_tol=1e-3)
    assert result.outcome.status == "ok" and result.outcome.phi_j < 0.70


def test_fcc_lattice_jams_at_close_packing_with_twelve_contacts():
    positions, box = fcc(3, nn_distance=1.0)
    state = State(positions, np.ones(len(positions)), box)
    settings = settings_for({"phi_start": 0.7445, "quench_phi": 0.7445, **FAST})
    outcome, _ = run_protocol(settings, state, progress=None)
    assert abs(outcome.phi_j - PHI_FCC) < 1e-5
    assert abs(z_all_particles(outcome.state) - 12.0) < 1e-12


def test_budget_exhaustion_is_a_status_not_an_exception():
    result = _jam(1.0, 0.0, 6, 64, max_force_evaluations=2000)
    assert result.outcome.status == "not converged"
    assert np.isnan(result.outcome.phi_j) and "budget" in result.outcome.reason
    ds = jam_dataset(result)
    assert ds.status.item() == 1 and np.isnan(ds.phi_j.item())


def test_paper_rule_stops_within_the_strain_step_where_z_reaches_six():
    # The rule's phi is interpolated in Z inside the last strain step, so it lies
    # between the last two states, and the final state has Z (rattlers included)
    # >= 6. No sign against the default is asserted: measured at N = 500-5000 the
    # rule lies 5-8e-3 below it (README), at N = 64 the sign varies by seed.
    settings = {"protocol": "paper_z6", "strain_step": 2e-4}
    paper = _jam(1 / 1.4, 0.5, 7, 64, **settings)
    outcome = paper.outcome
    assert outcome.status == "ok"
    assert paper.observables.z_all >= 6.0 - 1e-12
    last_step = 2.0 * outcome.phi_j_err
    assert 0 < last_step <= outcome.state.phi * 10 * settings["strain_step"] * 1.01
    assert outcome.state.phi - last_step <= outcome.phi_j <= outcome.state.phi
    assert 0.60 < outcome.phi_j < 0.70


def test_bisection_brackets_its_answer_to_the_tolerance():
    result = _jam(1.0, 0.0, 8, 64, protocol="bisect", bisect_tol=1e-4)
    assert result.outcome.status == "ok"
    assert 0 < result.outcome.phi_j_err <= 0.5e-4 + 1e-15


def test_harmonic_and_hertz_jam_at_the_same_mean_phi():
    seeds = range(10, 18)
    hertz = np.array([_jam(1.0, 0.0, s, 64).outcome.phi_j for s in seeds])
    harmonic = np.array([_jam(1.0, 0.0, s, 64, law="harmonic").outcome.phi_j for s in seeds])
    # phi_J does not depend on the exponent (O'Hern 2003). The per-seed scatter at
    # N = 64 is ~4e-3, so the means may differ by sampling: allow 3 standard errors,
    # which still catches a wrong floor or fit exponent (those shift phi_J by ~1e-2).
    sem = np.hypot(hertz.std(ddof=1), harmonic.std(ddof=1)) / np.sqrt(len(seeds))
    assert abs(hertz.mean() - harmonic.mean()) < 3 * sem
    assert np.all((hertz > 0.6) & (hertz < 0.67) & (harmonic > 0.6) & (harmonic < 0.67))


def _cli(out, **flags):
    args = {"size-ratio": "0.85", "x-small": "0.1", "seed": "3", "n": "32", **flags}
    cmd = [sys.executable, "-m", "loosejam", "jam", "--out", str(out)]
    for key, value in args.items():
        cmd += [f"--{key}"] + ([] if value is None else [value])
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def test_cli_writes_dataset_with_units_and_positions_on_request(tmp_path):
    out = tmp_path / "p.nc"
    done = _cli(out, **{"save-positions": None})
    assert done.returncode == 0, done.stderr
    assert "[jam" in done.stderr
    with xr.open_dataset(out) as ds:
        for name in ("phi_j", "phi_j_err", "pressure", "energy", "z_all", "z_backbone",
                     "n_rattlers", "max_overlap", "q6", "crystal_fraction",
                     "force_evaluations", "cpu_seconds", "status"):
            assert name in ds and "long_name" in ds[name].attrs and "units" in ds[name].attrs
        assert ds.positions.shape == (32, 3) and ds.status.item() == 0


@pytest.mark.parametrize(
    ("flag", "value"),
    [("n", "1"), ("size-ratio", "1.5"), ("x-small", "-0.2"), ("protocol", "anneal")],
)
def test_cli_rejects_bad_input_before_any_work(tmp_path, flag, value):
    out = tmp_path / "bad.nc"
    done = _cli(out, **{flag: value})
    assert done.returncode == 2 and value in done.stderr
    assert not out.exists()


def test_each_decide_chunk_takes_its_time_step_from_the_contact_forces(monkeypatch):
    # A random start at phi = 0.70 (above phi_J) relaxes for thousands of FIRE steps;
    # chunks of 300 steps force several of them. The first chunk has no force hint
    # (the start's dt); every further one must use the mean contact force of the
    # chunk before it, or a packing that jams from an unjammed start keeps a dt
    # ~30x too small near p ~ 1e-6 (the paper rule's hour-long stall at N = 5000).
    settings = settings_for({"max_steps": 300, "max_force_evaluations": 10**6})
    driver = protocols.Driver(settings, progress=None)
    state = initial_state(composition(64, 1.0, 0.0), 3, 0.70)
    hints, results = [], []
    scene_for, minimise_chunk = driver._scene_for, driver_module.minimise

    def spy_scene(force_hint):
        hints.append(force_hint)
        return scene_for(force_hint)

    def spy_minimise(*args, **kwargs):
        results.append(minimise_chunk(*args, **kwargs))
        return results[-1]

    monkeypatch.setattr(driver, "_scene_for", spy_scene)
    monkeypatch.setattr(driver_module, "minimise", spy_minimise)
    final = driver.minimise(state, decide=True)
    assert final.converged and len(results) >= 3
    assert hints[0] is None
    assert hints[1:] == [r.mean_contact_force for r in results[:-1]]
    # A jammed packing: its contacts carry force, so the hints are real and the
    # scene's dt follows them (dt ~ f^(-1/6) for Hertz).
    assert all(h > 0 for h in hints[1:])
    assert driver._scene_for(hints[-1]).fire.dt_start != driver.scene.fire.dt_start


@pytest.mark.parametrize("coarse", [0.0, 0.25, 1.0, 3.0])
def test_rung_ladder_ends_on_the_floor_and_fits_the_window_rungs(coarse):
    # Follow the ladder from a quench-like pressure, landing exactly on every target:
    # each target lies below the pressure it starts from, the last is the floor, the
    # window (lowest fit_decades) holds steps_per_decade * fit_decades + 1 rungs, and
    # coarse rungs above it are spaced 10^(1/coarse) (straight to the top when < 1).
    s = settings_for({"rungs": True, "coarse_steps_per_decade": coarse})
    floor, top = s.pressure_floor, s.pressure_floor * 10.0**s.fit_decades
    p, visited = 2.2e-3, []
    while p > floor * 10 ** (0.5 / s.steps_per_decade):
        target = extrapolate._rung_target(s, p)
        assert target < p
        visited.append(target)
        p = target
    assert visited[-1] == pytest.approx(floor, rel=1e-12)
    window = [v for v in visited if v <= top * 1.0001]
    expected = floor * 10.0 ** (np.arange(3, -1, -1) / 3)
    np.testing.assert_allclose(window, expected, rtol=1e-11)  # rungs have 12 digits
    above = np.array(sorted([top, *[v for v in visited if v > top * 1.0001]], reverse=True))
    spacing = np.log10(above[:-1] / above[1:]) if above.size > 1 else np.array([])
    per_decade = coarse or s.steps_per_decade
    if per_decade >= 1:
        np.testing.assert_allclose(spacing, 1 / per_decade, rtol=1e-9)
    else:
        assert above.size == 1  # from 2.2e-3 straight to the window's top
    # a narrower fit window follows the same ladder (the precision notch only fits less)
    narrow, p = [], 2.2e-3
    while p > floor * 10 ** (0.5 / s.steps_per_decade):
        p = extrapolate._rung_target(s.with_(fit_decades=0.5), p)
        narrow.append(p)
    assert narrow == visited
    # the floor two rungs lower (the precision notch floor/4.6, window widened to keep the
    # top) takes the default's ladder bit for bit down to the default's floor, then two
    # more rungs
    lower = s.with_(pressure_floor=floor * 10 ** (-2 / 3), fit_decades=s.fit_decades + 2 / 3)
    deeper, p = [], 2.2e-3
    while p > lower.pressure_floor * 10 ** (0.5 / s.steps_per_decade):
        p = extrapolate._rung_target(lower, p)
        deeper.append(p)
    assert deeper[:len(visited)] == visited and len(deeper) == len(visited) + 2
    # a landing a few per cent above a rung is that rung: no tiny extra step to it
    assert extrapolate._rung_target(s, 1.05 * expected[1]) == pytest.approx(expected[2])
    assert extrapolate._rung_target(s, 1.05 * floor * 10 ** (1 / 3)) == pytest.approx(floor)


def test_capped_minimisations_are_counted_and_reported(monkeypatch):
    # Brute force twin: count the Driver's minimisations that came back stopped at
    # max_steps (a decide chunk that is continued comes back converged).
    reasons, real = [], protocols.Driver.minimise

    def spy(self, *args, **kwargs):
        result = real(self, *args, **kwargs)
        reasons.append(result.reason)
        return result

    monkeypatch.setattr(protocols.Driver, "minimise", spy)
    result = _jam(1.0, 0.0, 1, 64, max_steps=300)
    capped = reasons.count("max_steps")
    assert capped > 0 and result.outcome.capped_minimisations == capped
    assert result.outcome.reason.startswith(f"{capped} of ")  # of all FIRE runs
    assert jam_dataset(result).capped_minimisations.item() == capped
    reasons.clear()
    default = _jam(1.0, 0.0, 1, 64)
    assert default.outcome.capped_minimisations == 0 and "max_steps" not in reasons
    assert jam_dataset(default).capped_minimisations.item() == 0


@pytest.mark.parametrize("seed", [1, 2])
def test_fit_agrees_with_a_bisection_on_its_own_branch(seed):
    # The extrapolated phi_J against the branch itself: from the final state at the
    # floor, a state 2e-5 above the fit is still jammed and one 5e-5 below it has
    # unjammed (E/N < energy_tol). Measured at N = 64 (seeds 1, 2): the branch unjams
    # between 2e-5 and 5e-6 below the fit (the fit of p^(2/3) over the lowest decade
    # is that close to the branch's own bisection).
    settings = settings_for(FAST)
    state = initial_state(composition(64, 1.0, 0.0), seed, settings.phi_start)
    outcome, _ = run_protocol(settings, state, progress=None)
    assert outcome.status == "ok" and outcome.capped_minimisations == 0
    assert 0 < outcome.state.phi - outcome.phi_j < 1e-3
    for offset, jammed in ((2e-5, True), (-5e-5, False)):
        trial = outcome.state.copy()
        set_phi(trial, outcome.phi_j + offset)
        driver = protocols.Driver(settings, progress=None)
        assert driver.jammed(driver.minimise(trial, decide=True)) is jammed, offset


def test_each_minimisation_takes_the_tolerance_of_its_stage(monkeypatch):
    # The quench's state, the steps above the fine rungs (they carry the branch) and the
    # steps onto the fine rungs (the fitted points) each have their own force tolerance;
    # the precision notch force_tol/10 tightens only the last. Distinct values here, so
    # that every minimisation's stage can be read off its tolerance.
    calls, real = [], protocols.Driver.minimise

    def spy(self, state, *args, **kwargs):
        result = real(self, state, *args, **kwargs)
        calls.append((kwargs.get("force_tol"), result.pressure))
        return result

    monkeypatch.setattr(protocols.Driver, "minimise", spy)
    tols = {"quench_force_tol": 3e-3, "carry_force_tol": 2e-3, "window_force_tol": 5e-4}
    result = _jam(1.0, 0.0, 1, 64, **tols)
    assert result.outcome.status == "ok"
    s = result.settings
    top = s.pressure_floor * 10.0 ** s.fit_decades
    used = [t for t, _ in calls]
    assert used[0] is None  # the start: decided on energy, at force_tol
    assert used[1] == tols["quench_force_tol"]
    carry = [p for t, p in calls[2:] if t == tols["carry_force_tol"]]
    window = [p for t, p in calls[2:] if t == tols["window_force_tol"]]
    assert len(carry) + len(window) == len(calls) - 2 and carry and len(window) >= 4
    # a carry step aims above the top fine rung, a window step at or below it (each
    # lands within a factor 2 of its target)
    assert min(carry) > top / 2 and max(window) < 2 * top
    fitted = extrapolate.fit_points(s, np.array(result.outcome.trace))[:, 1]
    assert set(fitted) <= set(window)


def test_handoff_runs_fire_then_lbfgs_and_keeps_the_books():
    # A jammed state: FIRE stops at the handoff tolerance, L-BFGS takes it to the
    # tolerance (brute-force forces), and the Driver counts both minimisations and all
    # their force evaluations. An unjammed state is not polished.
    settings = settings_for({"max_force_evaluations": 10**6})
    driver = protocols.Driver(settings, progress=None)
    state = initial_state(composition(128, 1.0, 0.0), 3, 0.70)
    result = driver.minimise(state, force_tol=1e-6, handoff_tol=1e-2)
    assert result.converged and result.reason == "force" and driver.minimisations == 2
    assert result.force_evaluations == driver.force_evaluations
    ev = evaluate(state.positions, state.diameters, state.box)
    assert np.max(np.linalg.norm(ev.forces, axis=1)) < 1e-6 * ev.mean_contact_force
    dilute = protocols.Driver(settings, progress=None)
    loose = initial_state(composition(128, 1.0, 0.0), 3, 0.40)
    assert dilute.minimise(loose, force_tol=1e-6, handoff_tol=1e-2).reason == "energy"
    assert dilute.minimisations == 1
