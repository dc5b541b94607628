"""The friction study end to end on a reduced design (N = 128, mu = 0 and 1).

Checks the plumbing: the dataset's statistics follow from its own per-packing values,
Silbert's table and the theory with the measured z_J are in it, and the figure is
written. The physics at N = 128 is the protocol tests' (tests/jamming).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import xarray as xr

from loosejam.config import closures_from_config, load_config
from loosejam.theory.zaccone import relative_excess, solve_rcp_mono

from .workflow_copy import ROOT, job_counts, snakemake, workflow_copy

CONFIGS = ["--configfile", "tests/config_ci.yaml", "tests/config_friction_ci.yaml"]


@pytest.fixture(scope="module")
def friction_run(tmp_path_factory):
    workdir = workflow_copy(tmp_path_factory.mktemp("friction"))
    shutil.copy(ROOT / "tests" / "config_friction_ci.yaml", workdir / "tests")
    done = snakemake(workdir, "friction", "--cores", "2", *CONFIGS, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    # mono at mu = 0, 1 (2 seeds), (0.9, 0.1) at mu = 1 (2 seeds), and the two variants
    # of config.yaml and the CI config at mu = 1 (2 seeds each): 10 packings
    assert job_counts(done.stdout + done.stderr).get("jam") == 10
    return workdir


def test_dataset_follows_from_the_packings(friction_run):
    with xr.open_dataset(friction_run / "results_ci" / "friction.nc") as ds:
        assert dict(ds.sizes) == {"point": 2, "mu": 2, "seed": 2, "variant": 2}
        assert list(ds.mu.values) == [0.0, 1.0]
        # (0.9, 0.1) is not asked for at mu = 0: missing, not run
        assert set(np.unique(ds.status.sel(mu=0.0).isel(point=1).values)) == {3}
        ok = ds.status == 0
        phi = ds.phi_j.where(ok)
        np.testing.assert_allclose(ds.phi_j_mean, phi.mean("seed"), rtol=1e-14)
        paired = (phi.isel(point=1) - phi.isel(point=0)) / phi.isel(point=0)
        np.testing.assert_allclose(ds.delta.isel(point=1).sel(mu=1.0),
                                   paired.sel(mu=1.0).mean("seed"), rtol=1e-12)
        shift = ds.variant_phi_j - phi.isel(point=0)
        np.testing.assert_allclose(ds.variant_shift.sel(mu=1.0), shift.sel(mu=1.0).mean("seed"),
                                   rtol=1e-12)
        assert float(ds.silbert_phi_c.sel(mu=1.0)) == 0.556
        assert float(ds.silbert_z_c.sel(mu=0.0)) == 5.96
        # the theory with the measured z_J, recomputed here
        closure = closures_from_config(load_config(ROOT / "config.yaml")["theory"])["original"]
        z = float(ds.z_backbone_mean.isel(point=0).sel(mu=1.0))
        assert float(ds.theory_phi_mono.sel(mu=1.0)) == pytest.approx(
            solve_rcp_mono(closure, z_target=z, phi_cp=0.74), rel=1e-12)
        assert float(ds.theory_delta.isel(point=1).sel(mu=1.0)) == pytest.approx(
            float(relative_excess(closure, 0.9, 0.1, z_target=z, phi_cp=0.74)), rel=1e-9)
        # friction lowers phi_J and z_J
        assert float(ds.phi_j_mean.isel(point=0).sel(mu=0.0)) - float(
            ds.phi_j_mean.isel(point=0).sel(mu=1.0)) > 0.04
        assert "friction Rr=1 Xs=0 mu=1" in ds.attrs["summary"]
    for ext in ("pdf", "png"):
        assert (friction_run / "results_ci" / "figures" / f"friction.{ext}").stat().st_size
