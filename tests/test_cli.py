"""The one CLI: bad input stops before any work, jam is the workflow's job, plain help."""

import io
import re
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from loosejam.__main__ import main
from loosejam.config import validate_config
from loosejam.workflow.grid import aggregate
from loosejam.workflow.job import run_jam_job

JAM = ["jam", "--size-ratio", "1.0", "--x-small", "0.0", "--n", "32"]


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "loosejam", *args], capture_output=True,
                          text=True, timeout=120)


def test_huge_seed_is_one_line_error_naming_the_range(tmp_path):
    out = tmp_path / "p.nc"
    start = time.perf_counter()
    result = _cli(*JAM, "--seed", "99999999999999999999999", "--out", str(out))
    assert result.returncode == 2 and not out.exists()
    lines = result.stderr.strip().splitlines()
    assert lines == [
        "loosejam jam: error: --seed: 99999999999999999999999 is greater than the maximum "
        "of 2147483647 (allowed: minimum=0, maximum=2147483647, type=integer)"]
    # before any work: no kernel ran (a 32-sphere packing alone takes longer cold)
    assert time.perf_counter() - start < 60


def test_negative_seed_and_n_name_their_flags(tmp_path, capsys):
    assert main([*JAM[:-2], "--n", "1", "--seed", "1", "--out", str(tmp_path / "a.nc")]) == 2
    assert "--n: 1 is less than the minimum of 2" in capsys.readouterr().err
    assert main([*JAM, "--seed", "-1", "--out", str(tmp_path / "a.nc")]) == 2
    assert "--seed: -1 is less than the minimum of 0" in capsys.readouterr().err


def test_quench_below_start_is_rejected_naming_both_values(tmp_path, capsys):
    out = tmp_path / "p.nc"
    assert main([*JAM, "--seed", "1", "--out", str(out), "--set", "quench_phi=0.3"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and not out.exists()
    assert "--set quench_phi: quench_phi=0.3 is below phi_start=0.55" in err
    assert main([*JAM, "--seed", "1", "--out", str(out), "--set", "skin=-1"]) == 2
    assert "--set skin: -1 is less than or equal to the minimum of 0" in capsys.readouterr().err


def test_cli_jam_is_the_workflow_job(tmp_path, capsys):
    # One function: the CLI's file and the workflow's file of the same packing agree
    # bit for bit (CPU seconds and provenance aside).
    cli, job = tmp_path / "cli.nc", tmp_path / "job.nc"
    assert main([*JAM, "--seed", "2", "--out", str(cli), "--set", "pressure_floor=1.0e-5"]) == 0
    line = capsys.readouterr().out.strip()
    assert re.fullmatch(r"\[jam\] Rr=1\.0000 Xs=0\.0000 seed=2 N=32: ok phi_J=0\.\d{7} "
                        r"\+- \S+ cpu=\S+s evals=\d+ capped=0", line), line
    config = validate_config({"simulation": {"n_particles": 32,
                                             "protocol_settings": {"pressure_floor": 1.0e-5}}})
    run_jam_job(1.0, 0.0, 2, config["simulation"], False, job, summary=())
    with xr.open_dataset(cli) as a, xr.open_dataset(job) as b:
        assert a.drop_vars("cpu_seconds").equals(b.drop_vars("cpu_seconds"))
        assert a.attrs["settings_json"] == b.attrs["settings_json"]
        assert f"{a.phi_j.values.item():.7f}" in line


def test_help_is_plain_text():
    for args in (["--help"], ["jam", "--help"], ["warm", "--help"], ["bench", "--help"],
                 ["bench", "jam", "--help"], ["bench", "theory", "--help"],
                 ["bench", "dem", "--help"]):
        result = _cli(*args)
        assert result.returncode == 0, (args, result.stderr)
        assert "usage:" in result.stdout and "``" not in result.stdout, args


def test_bench_dispatches_to_each_benchmark(capsys):
    from loosejam.bench import module_for

    assert module_for("dem").__name__ == "loosejam.bench.dem"
    assert main(["bench", "theory", "--n", "11", "--repeats", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-2] == "grid_points=121" and lines[-1].startswith("grid_solve_seconds=")
    assert main(["bench", "nope"]) == 2
    assert "must be one of ['dem', 'jam', 'md', 'theory']" in capsys.readouterr().err


def test_no_library_module_imports_the_cli():
    import pathlib

    import loosejam

    root = pathlib.Path(loosejam.__file__).parent
    for path in root.rglob("*.py"):
        text = path.read_text()
        assert "__main__ import" not in text and "from loosejam.__main__" not in text, path


def test_progress_goes_to_stderr_as_it_is_at_call_time(monkeypatch):
    from loosejam.jamming import jam_packing

    buffer = io.StringIO()
    monkeypatch.setattr(sys, "stderr", buffer)  # after loosejam was imported
    jam_packing(1.0, 0.0, 1, 32)
    assert "[jam Rr=1.0 Xs=0.0 seed=1] start" in buffer.getvalue()


def test_truncated_packing_is_removed_and_named_before_anything_is_written(tmp_path, capsys):
    from loosejam.workflow.grid import UnreadablePackings

    config = validate_config({"grid": {"size_ratio": [1.0], "x_small": [0.0], "seeds": [1, 2]},
                              "simulation": {"n_particles": 32}})
    files = [tmp_path / f"seed{s}.nc" for s in (1, 2)]
    for seed, file in zip((1, 2), files, strict=True):
        run_jam_job(1.0, 0.0, seed, config["simulation"], False, file, summary=())
    data = files[1].read_bytes()
    files[1].write_bytes(data[: len(data) // 2])  # a full disk or an interrupted copy
    with pytest.raises(UnreadablePackings) as info:
        aggregate(config, files, tmp_path / "phi_rcp.nc")
    message = str(info.value)
    assert len(message.splitlines()) == 1 and str(files[1]) in message
    assert str(files[0]) not in message and "rerun snakemake" in message
    assert f"aggregate: {files[1]} is unreadable" in capsys.readouterr().err
    assert not files[1].exists() and files[0].exists()  # the rerun recomputes only it
    assert not (tmp_path / "phi_rcp.nc").exists()
    # once recomputed, the aggregate is whole again
    run_jam_job(1.0, 0.0, 2, config["simulation"], False, files[1], summary=())
    aggregate(config, files, tmp_path / "phi_rcp.nc")
    with xr.open_dataset(tmp_path / "phi_rcp.nc") as ds:
        assert ds.status.sel(Rr=1.0, Xs=0.0).values.tolist() == [0, 0]


@pytest.mark.parametrize("junk", [b"", b"not a netCDF file at all"])
def test_unreadable_packing_of_any_kind_is_removed(tmp_path, capsys, junk):
    from loosejam.workflow.grid import read_packing

    file = tmp_path / "x.nc"
    file.write_bytes(junk)
    assert read_packing(file) is None and not file.exists()
    assert str(file) in capsys.readouterr().err


def test_jam_of_a_distribution_stores_the_asked_sizes(tmp_path, capsys):
    from loosejam.jamming import diameters_for

    out = tmp_path / "lognormal.nc"
    assert main(["jam", "--distribution", "lognormal", "--polydispersity", "0.1", "--seed", "3",
                 "--n", "64", "--out", str(out), "--save-positions"]) == 0
    assert capsys.readouterr().out.startswith("[jam] Rr=1.0000 Xs=0.0000 seed=3 N=64: ok")
    expected = diameters_for(64, 3, distribution="lognormal", polydispersity=0.1)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["size_distribution"] == "lognormal"
        assert ds.attrs["polydispersity_asked"] == 0.1
        # quantile placement: the stored diameters are the asked N-point set (up to the
        # common scale that sets phi), whose s.d./mean is within 2 % of delta at N = 64
        d = np.sort(ds.diameters.values)
        assert d / d[-1] == pytest.approx(np.sort(expected) / expected.max(), rel=1e-12)
        realised = float(ds.realised_polydispersity.values.item())
        assert realised == pytest.approx(expected.std() / expected.mean(), rel=1e-12)
        assert realised == pytest.approx(0.1, rel=0.02)


def test_jam_of_a_discrete_mixture_places_the_fractions(tmp_path, capsys):
    out = tmp_path / "mix.nc"
    assert main(["jam", "--diameters", "1,0.9,0.8", "--fractions", "0.5,0.3,0.2", "--seed", "1",
                 "--n", "50", "--out", str(out), "--save-positions"]) == 0
    with xr.open_dataset(out) as ds:
        d = ds.diameters.values / ds.diameters.values.max()  # phi sets the common scale
        assert [int(np.isclose(d, v, rtol=1e-12).sum()) for v in (1.0, 0.9, 0.8)] == [25, 15, 10]
        assert ds.attrs["mixture_fractions"] == "0.5,0.3,0.2"


@pytest.mark.parametrize("flags, message", [
    (["--distribution", "lognormal"], "--distribution and --polydispersity go together"),
    (["--distribution", "gamma", "--polydispersity", "0.1", "--size-ratio", "0.9",
      "--x-small", "0.1"], "give exactly one of"),
    (["--diameters", "1,x", "--fractions", "0.5,0.5"], "--diameters '1,x': expected a comma"),
    (["--size-ratio", "0.9"], "--size-ratio and --x-small go together"),
    (["--distribution", "lognormal", "--polydispersity", "2"], "exceeds the supported"),
])
def test_bad_size_flags_are_one_line_errors(tmp_path, capsys, flags, message):
    out = tmp_path / "x.nc"
    assert main(["jam", *flags, "--seed", "1", "--n", "64", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and not out.exists()
