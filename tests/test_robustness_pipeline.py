"""`snakemake robustness` on a tiny design: the dataset's layout and its numbers."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import xarray as xr
import yaml

from loosejam.analysis.robustness import PAPER_DELTA

from .workflow_copy import ROOT, job_counts, snakemake, workflow_copy

CONFIGS = ["--configfile", "tests/config_ci.yaml", "tests/config_robustness_ci.yaml"]
LABELS = ["extrapolate", "paper_z6", "paper_md_z6", "paper_md_knee"]


@pytest.fixture(scope="module")
def robustness_run(tmp_path_factory):
    workdir = workflow_copy(tmp_path_factory.mktemp("robustness"))
    shutil.copy(ROOT / "tests" / "config_robustness_ci.yaml", workdir / "tests")
    done = snakemake(workdir, "robustness", "--cores", "2", *CONFIGS, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    return workdir


def _design() -> dict:
    return yaml.safe_load((ROOT / "tests" / "config_robustness_ci.yaml").read_text())[
        "robustness"]


def test_dataset_has_the_issue_layout(robustness_run):
    design = _design()
    with xr.open_dataset(robustness_run / "results_ci" / "robustness.nc") as ds:
        assert dict(ds.sizes) == {"point": 2, "protocol": 4, "seed": 2}
        assert list(ds.protocol.values) == LABELS
        assert list(ds.size_ratio.values) == [p["size_ratio"] for p in design["points"]]
        assert list(ds.x_small.values) == [p["x_small"] for p in design["points"]]
        for name in ("phi_j", "status", "z_all", "z_backbone", "q6", "crystal_fraction",
                     "max_overlap", "pressure", "cpu_seconds", "force_evaluations"):
            assert ds[name].dims == ("point", "protocol", "seed"), name
            assert ds[name].attrs["long_name"]
        for name in ("delta", "delta_err", "paper_depth_sigma"):
            assert ds[name].dims == ("point", "protocol")
        assert "paired by seed" in ds.delta_err.attrs["long_name"]
        assert ds.attrs["n_particles"] == design["n_particles"]
        assert ds.attrs["code_digest"] and ds.attrs["config_json"]


def test_dataset_numbers_follow_from_the_packings(robustness_run):
    with xr.open_dataset(robustness_run / "results_ci" / "robustness.nc") as ds:
        assert bool((ds.status == 0).all())
        phi = ds.phi_j.values
        assert np.all((phi > 0.55) & (phi < 0.72))
        # Delta and its paired SE recomputed by hand from phi_j
        for q in range(4):
            diff = (phi[1, q] - phi[0, q]) / phi[0, q].mean()
            assert ds.delta.values[1, q] == pytest.approx(diff.mean(), rel=1e-12)
            assert ds.delta_err.values[1, q] == pytest.approx(diff.std(ddof=1) / np.sqrt(2),
                                                              rel=1e-12)
            assert ds.paper_depth_sigma.values[1, q] == pytest.approx(
                (diff.mean() - PAPER_DELTA) / ds.delta_err.values[1, q], rel=1e-12)
        assert np.all(ds.delta.values[0] == 0.0)
        # the two damped-compression stops share one compression per packing
        md = ds.sel(protocol=["paper_md_z6", "paper_md_knee"])
        assert np.array_equal(md.force_evaluations.values[:, 0], md.force_evaluations.values[:, 1])
        # the Z = 6 stop's relaxed state has Z (rattlers included) >= 6 and keeps a
        # pressure; every state keeps overlaps far below the paper's 0.1 % of a radius
        z6 = ds.sel(protocol="paper_md_z6")
        assert np.all(z6.z_all.values >= 6.0 - 1e-12) and np.all(z6.pressure.values > 0)
        assert np.all(ds.max_overlap.values < 5e-3)


def test_rerun_keeps_finished_packings(robustness_run):
    files = sorted(f for f in (robustness_run / "results_ci" / "packings").rglob("n~64_*.nc"))
    assert len(files) == 2 * 4 * 2
    # An interrupted run: one packing and the aggregate not yet written. (Snakemake
    # does not remake a missing intermediate whose consumer is up to date.)
    victim = files[0]
    stamps = {f: f.stat().st_mtime_ns for f in files if f != victim}
    victim.unlink()
    (robustness_run / "results_ci" / "robustness.nc").unlink()
    done = snakemake(robustness_run, "robustness", "--cores", "2", *CONFIGS, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    assert victim.exists()
    assert all(f.stat().st_mtime_ns == t for f, t in stamps.items())


def test_tuning_the_damped_compression_reruns_only_its_packings(robustness_run):
    design = _design()
    design["protocol_settings"] = {**design["protocol_settings"], "md_relax_max_steps": 1234}
    tuned = robustness_run / "tests" / "md_tuned.yaml"
    tuned.write_text(yaml.safe_dump({"robustness": design}))
    done = snakemake(robustness_run, "robustness", "-n", *CONFIGS, "tests/md_tuned.yaml",
                     timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    jobs = job_counts(done.stdout + done.stderr)
    # the 2 x 2 compressions (each writes both md packings), then aggregate and figure
    assert jobs == {"jam_md": 4, "robustness_aggregate": 1, "robustness_figure": 1,
                    "robustness": 1}, done.stdout[-2000:]


def test_figure_and_table_exist(robustness_run):
    figures = robustness_run / "results_ci" / "figures"
    for ext in ("pdf", "png"):
        assert (figures / f"robustness.{ext}").stat().st_size > 1000
    # the table's rows are the dataset's Delta and SE, its head the verdict lines
    lines = (figures / "robustness.csv").read_text().splitlines()
    rows = [line.split(",") for line in lines if not line.startswith("#")][1:]
    with xr.open_dataset(robustness_run / "results_ci" / "robustness.nc") as ds:
        for line in ds.attrs["summary"].splitlines():
            assert f"# {line}" in lines
        assert [row[2] for row in rows[:4]] == LABELS
        for q, row in enumerate(rows[4:]):
            assert float(row[6]) == pytest.approx(float(ds.delta[1, q]), rel=1e-6)
            assert float(row[7]) == pytest.approx(float(ds.delta_err[1, q]), rel=1e-6)


def test_a_fresh_clone_keeps_the_committed_packings(robustness_run):
    # A clone has no Snakemake metadata and gives every file the clone's mtime, in no
    # particular order: the scripts may be newer than the committed packings. Neither
    # may make Snakemake rerun them (a script: rule would: "Code has changed").
    shutil.rmtree(robustness_run / ".snakemake" / "metadata", ignore_errors=True)
    (robustness_run / "scripts" / "jam.py").touch()
    done = snakemake(robustness_run, "robustness", "-n", *CONFIGS, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    jobs = job_counts(done.stdout + done.stderr)
    assert not {"jam", "jam_md"} & set(jobs), done.stdout[-2000:]
