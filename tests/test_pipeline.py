"""The reduced workflow end to end (tests/config_ci.yaml), and its use cases.

The session fixture ``ci_local_run`` (conftest) runs ``snakemake --cores 2 --configfile
tests/config_ci.yaml`` once in a copy of the repository; the tests check the dataset it
produced and what a config edit, a kill or a non-converging packing do to the next run.
"""

from __future__ import annotations

import base64
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from .workflow_copy import CI, ROOT, job_counts, snakemake, workflow_copy


@pytest.fixture(scope="module")
def ci_run(ci_local_run):
    return ci_local_run.workdir  # the session's local run (conftest), shared with SLURM


def _ci_config() -> dict:
    return yaml.safe_load((ROOT / "tests" / "config_ci.yaml").read_text())


def test_dataset_has_schema_coordinates_and_provenance(ci_run):
    cfg = _ci_config()
    with xr.open_dataset(ci_run / "results_ci" / "phi_rcp.nc") as ds:
        assert list(ds.Rr.values) == cfg["grid"]["size_ratio"]
        assert list(ds.Xs.values) == cfg["grid"]["x_small"]
        assert list(ds.seed.values) == cfg["grid"]["seeds"]
        for name in ("Rr", "Xs", "seed"):
            assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"]
        for name in ("phi_j", "z_backbone", "q6", "cpu_seconds", "force_evaluations",
                     "phi_j_mean", "phi_j_sem", "delta", "delta_err", "status"):
            assert name in ds and "long_name" in ds[name].attrs
        assert ds.status.attrs["flag_meanings"] == "ok not_converged failed missing"
        for key in ("Conventions", "title", "references", "source", "code_digest",
                    "config_json", "library_versions"):
            assert ds.attrs[key]


def test_no_unexplained_nan_and_mono_points_share_one_simulation(ci_run):
    with xr.open_dataset(ci_run / "results_ci" / "phi_rcp.nc") as ds:
        ok = ds.status == 0
        assert bool(ds.phi_j.where(ok).notnull().sum() == ok.sum())
        assert bool(ds.phi_j.where(~ok).isnull().all())
        # (0.85, 0), (1, 0), (1, 0.1), (1, 0.5) are the mono packing: identical phi_J.
        mono = ds.phi_j.sel(Rr=1.0, Xs=0.0)
        for rr, xs in [(0.85, 0.0), (1.0, 0.1), (1.0, 0.5)]:
            np.testing.assert_array_equal(ds.phi_j.sel(Rr=rr, Xs=xs), mono)
        assert float(ds.delta.sel(Rr=0.85, Xs=0.0)) == 0.0
        # Jammed, isostatic, disordered (N = 256: wide bounds).
        assert bool(((ds.phi_j > 0.61) & (ds.phi_j < 0.67)).where(ok, True).all())
        assert bool((ds.z_backbone.where(ok) > 5.9).where(ok, True).all())
    packings = sorted((ci_run / "results_ci" / "packings").glob("*/*.nc"))
    assert len(packings) == 2 * 3  # mono + (0.85, 0.1) + (0.85, 0.5), two seeds
    # Names end in the packing's archive key (loosejam.archive): one file per packing.
    (keeps,) = (ci_run / "results_ci/packings").glob("*/n~256_Rr~0.85_Xs~0.1_seed~1_*.nc")
    with xr.open_dataset(keeps) as one:
        assert "positions" in one  # a Figure 2 point keeps its positions
    (lacks,) = (ci_run / "results_ci/packings").glob("*/n~256_Rr~0.85_Xs~0.5_seed~1_*.nc")
    with xr.open_dataset(lacks) as one:
        assert "positions" not in one


def test_each_packing_leaves_one_summary_line_on_the_terminal_and_in_its_log(ci_local_run):
    # snakemake shows a script's stdout on the terminal: one line per finished packing
    import re

    lines = [x for x in ci_local_run.stdout.splitlines() if x.startswith("[jam] ")]
    points = [re.match(r"\[jam\] Rr=(\S+) Xs=(\S+) seed=(\d+) N=256: (ok|not converged) "
                       r"phi_J=\S+ \+- \S+ cpu=\S+s evals=\d+", x) for x in lines]
    assert all(points), lines
    assert len(lines) == 6 and len({m.groups()[:3] for m in points}) == 6
    with xr.open_dataset(ci_local_run.workdir / "results_ci" / "phi_rcp.nc") as ds:
        for m in points:
            phi = float(ds.phi_j.sel(Rr=float(m[1]), Xs=float(m[2]), seed=int(m[3])))
            assert f"phi_J={phi:.7f}" in m[0]
    logs = ci_local_run.workdir / "results_ci/logs/jam"
    (log,) = logs.glob("*/n~256_Rr~0.85_Xs~0.1_seed~1_*.log")
    assert log.read_text().splitlines()[-1].startswith("[jam] Rr=0.8500 Xs=0.1000 seed=1 ")
    # the same lines, one per packing, in the file `tail -f` follows
    progress = (ci_local_run.workdir / "results_ci/logs/progress.log").read_text()
    assert sorted(progress.splitlines()) == sorted(lines)


def _write_config(workdir: Path, name: str, **changes) -> list[str]:
    cfg = _ci_config()
    for section, values in changes.items():
        if isinstance(values, dict):
            cfg.setdefault(section, {}).update(values)
        else:
            cfg[section] = values
    (workdir / "tests" / name).write_text(yaml.safe_dump(cfg))
    return ["--configfile", f"tests/{name}"]


def test_adding_an_x_small_value_plans_only_the_new_jobs(ci_run):
    config = _write_config(ci_run, "more.yaml", grid={"x_small": [0.0, 0.1, 0.3, 0.5]})
    done = snakemake(ci_run, "--cores", "2", "-n", *config)
    assert done.returncode == 0, done.stderr
    planned = job_counts(done.stdout + done.stderr)
    assert planned.get("jam") == 2  # (0.85, 0.3) for two seeds; (1, 0.3) is mono
    assert set(planned) <= {"jam", "aggregate", "theory", "valley", "pair_correlation",
                            "figures", "all"}
    assert "Rr~0.85_Xs~0.3_seed~1" in done.stdout + done.stderr


def _incomplete_outputs(workdir: Path) -> set[str]:
    """Outputs Snakemake marks incomplete (.snakemake/incomplete: one file per output,
    named by the url-safe base64 of its path, long names split into '@' folders)."""
    root = workdir / ".snakemake" / "incomplete"
    names = set()
    for marker in root.rglob("*"):
        if marker.is_file() and marker.name != "migration_underway":
            parts = marker.relative_to(root).parts
            encoded = "".join(part.lstrip("@") for part in parts)
            names.add(base64.urlsafe_b64decode(encoded).decode())
    return names


def test_killed_run_loses_nothing_finished_and_completes(ci_run):
    config = _write_config(ci_run, "kill.yaml", grid={"seeds": [1, 2, 3, 4]})
    packings = ci_run / "results_ci" / "packings"
    before = {p.name: p.stat().st_mtime_ns for p in packings.glob("*/*.nc")}
    proc = subprocess.Popen(
        [sys.executable, "-m", "snakemake", "--cores", "1", *config],
        cwd=ci_run, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline:
        if len(list(packings.glob("*/*seed~3_*.nc"))) >= 1:
            break
        time.sleep(0.5)
    # Stop the run as a user's Ctrl-C / a batch system's TERM does; if Snakemake is
    # still waiting on its job after 30 s, kill the whole group the hard way and
    # unlock, as a user would after a power loss.
    try:
        os.kill(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        assert snakemake(ci_run, "--unlock", *config).returncode == 0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    # A file renamed into place by a job that TERM stopped before it exited is one
    # Snakemake recorded as incomplete: the rerun may redo it (same key, same values).
    # Every packing whose job Snakemake saw finish must survive untouched.
    incomplete = _incomplete_outputs(ci_run)
    finished = {p.name: p.stat().st_mtime_ns for p in packings.glob("*/*.nc")
                if str(p.relative_to(ci_run)) not in incomplete}
    assert len(finished) > len(before)
    done = snakemake(ci_run, "--cores", "2", "--rerun-incomplete", *config)
    assert done.returncode == 0, done.stderr[-3000:]
    after = {p.name: p.stat().st_mtime_ns for p in packings.glob("*/*.nc")}
    assert len(after) == 3 * 4
    for name, stamp in finished.items():
        assert after[name] == stamp, f"{name} was redone"


def test_truncated_packing_is_reported_removed_and_only_it_recomputed(ci_run):
    packings = ci_run / "results_ci" / "packings"
    (victim,) = packings.glob("*/n~256_Rr~0.85_Xs~0.5_seed~2_*.nc")
    data = victim.read_bytes()
    victim.write_bytes(data[: len(data) // 2])  # a full disk or an interrupted copy
    before = {p.name: p.stat().st_mtime_ns for p in packings.glob("*/*.nc") if p != victim}
    done = snakemake(ci_run, "--cores", "2", *CI)
    output = done.stdout + done.stderr
    assert done.returncode != 0
    assert (f"aggregate: error: 1 unreadable packing file(s) removed: "
            f"{victim.relative_to(ci_run)}; rerun snakemake") in output
    assert "HDF" not in output and not victim.exists()
    again = snakemake(ci_run, "--cores", "2", *CI)
    assert again.returncode == 0, again.stderr[-3000:]
    assert job_counts(again.stdout + again.stderr).get("jam") == 1 and victim.exists()
    assert {p.name: p.stat().st_mtime_ns for p in packings.glob("*/*.nc")
            if p != victim} == before  # nothing else lost or redone
    with xr.open_dataset(ci_run / "results_ci" / "phi_rcp.nc") as ds:
        assert bool((ds.status == 0).all())


def test_non_converging_packings_end_as_status_and_still_aggregate(tmp_path):
    workdir = workflow_copy(tmp_path)
    config = _write_config(
        workdir, "budget.yaml", output_dir="results_budget",
        grid={"size_ratio": [0.85, 1.0], "x_small": [0.0, 0.1], "seeds": [1]},
        simulation={"n_particles": 64, "protocol_settings": {"max_force_evaluations": 3000}},
    )
    done = snakemake(workdir, "--cores", "2", *config)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "not ok" in done.stdout + done.stderr  # the count is printed at the end
    with xr.open_dataset(workdir / "results_budget" / "phi_rcp.nc") as ds:
        assert bool((ds.status == 1).all()) and bool(ds.phi_j.isnull().all())
        assert "budget" in str(ds.status_reason.values.ravel()[0])


def test_lint_is_clean_and_full_grid_dry_runs(tmp_path):
    workdir = workflow_copy(tmp_path)
    done = snakemake(workdir, "--lint", timeout=120)
    # The one lint accepted: rules declare no conda: env (by design, envs/loosejam.yaml).
    lints = re.findall(r"^\s*\* (.+?):?$", done.stdout + done.stderr, re.MULTILINE)
    assert set(lints) <= {"Specify a conda environment or container for each rule."}, \
        done.stdout + done.stderr
    assert done.returncode == (1 if lints else 0), done.stdout + done.stderr
    done = snakemake(workdir, "-n", "--cores", "2", timeout=120)
    assert done.returncode == 0, done.stderr
    # 6 x 10 grid, 5 seeds: 41 distinct compositions (mono once) x 5 = 205 jam jobs.
    assert job_counts(done.stdout + done.stderr)["jam"] == 205
