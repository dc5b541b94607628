"""The benchmark outside the engine: its hand-written reference kernel runs the same
trajectory as the scene kernel, bit for bit, and ``main`` prints its name=value lines."""

from __future__ import annotations

import numpy as np

import loosejam.dem
from loosejam.bench import dem as bench
from loosejam.dem import minimise
from loosejam.dem.fire import (
    STOP_ENERGY,
    STOP_FORCE,
    STOP_MAX_STEPS,
    STOP_REASONS,
    STOP_UPHILL,
)


def test_handwritten_kernel_follows_the_scene_kernel_bit_for_bit():
    # 4000 FIRE steps from a random start at phi = 0.66 (heavy overlaps): many fused
    # steps, the separate update path before rebuilds, and several rebuilds.
    start = bench.standard_state(400, 0.66)
    scene = bench._fire_scene(0.2)
    a, b = start.copy(), start.copy()
    res = minimise(a, scene, max_steps=4000, force_tol=0.0, energy_tol=0.0)
    rebuilds = bench._run_handwritten(b, scene, 4000)
    assert res.reason == "max_steps" and res.steps == 4000
    assert rebuilds == res.n_rebuilds and rebuilds >= 3
    assert a.positions.tobytes() == b.positions.tobytes()
    assert not np.array_equal(a.positions, start.positions)


def test_stop_reasons_are_named_once():
    assert STOP_REASONS == {STOP_MAX_STEPS: "max_steps", STOP_FORCE: "force",
                            STOP_ENERGY: "energy", STOP_UPHILL: "uphill"}
    assert len(set(STOP_REASONS)) == 4


def test_main_prints_the_contract_lines(capsys):
    bench.main(["--n", "300", "--steps", "20", "--repeats", "1"])
    lines = capsys.readouterr().out.splitlines()
    values = dict(line.split("=", 1) for line in lines if " " not in line)
    for name in ("scene_fire_ns_per_particle_step", "handwritten_fire_ns_per_particle_step",
                 "scene_over_handwritten", "dynamics_ns_per_particle_step",
                 "damped_dynamics_ns_per_particle_step",
                 "friction_dynamics_ns_per_particle_step"):
        assert float(values[name]) > 0.0, name
    assert lines[-2].startswith("friction_dynamics_ns_per_particle_step=")
    assert "lammps_friction_ns_per_particle_step" not in values  # only with --lammps
    assert lines[-1].startswith("ns_per_particle_step=") and float(lines[-1].split("=")[1]) > 0
    assert float(values["rebuild_ns_per_particle"]) > 0.0
    assert values["diameters"] == "halves(1.0,0.85)"


def test_main_takes_a_size_distribution_and_refuses_an_unsupported_one(capsys):
    import pytest

    from loosejam.jamming.packing import diameters_for
    bench.main(["--n", "300", "--steps", "20", "--repeats", "1",
                "--distribution", "lognormal", "--polydispersity", "0.3"])
    lines = capsys.readouterr().out.splitlines()
    values = dict(line.split("=", 1) for line in lines if " " not in line)
    d_max = diameters_for(300, 0, distribution="lognormal", polydispersity=0.3).max()
    assert values["diameters"] == f"lognormal(delta=0.3,quantiles,d_max={d_max:.3f})"
    assert 1.5 < d_max < 3.5
    assert lines[-1].startswith("ns_per_particle_step=")
    # the same packing state the jam job would start from: the sizes of diameters_for
    state = bench.standard_state(300, 0.66, diameters_for(300, 0, distribution="lognormal",
                                                          polydispersity=0.3))
    assert np.isclose(state.diameters.mean(), 1.0) and state.diameters.max() == d_max
    for bad in (["--distribution", "lognormal"], ["--distribution", "lognormal",
                                                   "--polydispersity", "0.6"]):
        with pytest.raises(SystemExit) as err:
            bench.main(["--n", "300", "--steps", "20", *bad])
        assert err.value.code == 2


def test_engine_package_holds_no_benchmark():
    import pkgutil

    names = {m.name for m in pkgutil.iter_modules(loosejam.dem.__path__)}
    assert names == {"common", "dynamics", "effects", "fire", "forces", "frictional_fire",
                     "laws", "lbfgs", "neighbours", "rotation", "scene", "state"}


def test_lammps_data_file_holds_the_state_with_unit_masses(tmp_path):
    state = bench.minimised_start(bench.standard_state(200, 0.66), 0.2)
    bench.write_lammps_data(state, tmp_path / "s.data")
    text = (tmp_path / "s.data").read_text().splitlines()
    atoms = [line.split() for line in text[text.index("Atoms # sphere") + 2:] if line]
    assert len(atoms) == 200 and "2 atom types" in text
    d = np.array([float(a[2]) for a in atoms])
    rho = np.array([float(a[3]) for a in atoms])
    x = np.array([[float(c) for c in a[4:7]] for a in atoms])
    assert np.allclose(rho * np.pi / 6 * d**3, 1.0, rtol=1e-15)
    assert np.array_equal(x, state.positions) and np.array_equal(d, state.diameters)
    assert f"0 {float(state.box[0])!r} xlo xhi" in text
