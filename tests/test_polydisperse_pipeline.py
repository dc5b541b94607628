"""`snakemake polydisperse` on a tiny config (N = 64, 2 seeds, 2 deltas): dataset and figure."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import xarray as xr

from loosejam.theory import phi_rcp_distribution, rules_for_distribution

from .workflow_copy import ROOT, snakemake, workflow_copy

CI = ["--configfile", "tests/config_ci.yaml", "tests/config_polydisperse_ci.yaml"]


@pytest.fixture(scope="module")
def poly_run(tmp_path_factory):
    workdir = workflow_copy(tmp_path_factory.mktemp("polydisperse"))
    shutil.copy(ROOT / "tests" / "config_polydisperse_ci.yaml", workdir / "tests")
    done = snakemake(workdir, "polydisperse", "--cores", "2", *CI)
    assert done.returncode == 0, done.stderr[-3000:]
    return workdir


def test_polydisperse_dataset(poly_run):
    with xr.open_dataset(poly_run / "results_ci" / "polydisperse.nc") as ds:
        assert dict(ds.sizes)["family"] == 2 and ds.sizes["seed"] == 2
        assert list(ds.family.values) == ["lognormal", "gamma"]
        assert list(ds.polydispersity.values) == [0.0, 0.1]
        for name in ("phi_j", "status", "z_backbone", "crystal_fraction",
                     "realised_polydispersity", "realised_skewness"):
            assert ds[name].dims == ("family", "polydispersity", "seed"), name
        for name in ("phi_j_mean", "phi_j_sem", "delta", "delta_err", "delta_err_paired"):
            assert ds[name].dims == ("family", "polydispersity"), name
            assert ds[name].attrs["long_name"]
        assert bool((ds.status == 0).all())
        assert np.all(np.isfinite(ds.phi_j)) and bool(((ds.phi_j > 0.55) & (ds.phi_j < 0.72)).all())
        # the mono packings are shared: both families hold the same numbers at delta = 0
        mono = ds.phi_j.sel(polydispersity=0.0)
        np.testing.assert_array_equal(mono.sel(family="lognormal"), mono.sel(family="gamma"))
        assert np.all(ds.delta.sel(polydispersity=0.0) == 0.0)
        # quantile sizes at N = 64: the realised delta sits 1 % below the asked 0.1 (tails cut)
        real = ds.realised_polydispersity.sel(polydispersity=0.1)
        assert bool((abs(real - 0.1) < 0.002).all())
        assert np.all(ds.realised_polydispersity.sel(polydispersity=0.0) == 0.0)
        # skewness of the quantile set: 0.26 (lognormal, exact 0.301) and 0.175 (gamma, 0.2)
        skew = ds.realised_skewness.sel(polydispersity=0.1).mean("seed")
        assert float(skew.sel(family="lognormal")) > float(skew.sel(family="gamma")) > 0.1
        # Delta is the ratio of the means minus one
        for family in ds.family.values:
            p = ds.sel(family=family)
            assert float(p.delta.sel(polydispersity=0.1)) == pytest.approx(
                float(p.phi_j_mean.sel(polydispersity=0.1) / p.phi_j_mean.sel(polydispersity=0))
                - 1, rel=1e-12)
        # the theory in the dataset is the package's
        for family in ds.family.values:
            for closure in ds.closure.values:
                assert float(ds.phi_rcp.sel(closure=closure, family=family,
                                            polydispersity=0.1)) == pytest.approx(
                    phi_rcp_distribution(str(family), 0.1, str(closure)), abs=1e-12)
            _, dw = rules_for_distribution(str(family), 0.1)
            assert float(ds.desmond_weeks_phi_rcp.sel(family=family, polydispersity=0.1)) == \
                pytest.approx(float(dw), abs=1e-14)
        assert ds.sizes["polydispersity_fine"] == 11
        # the theory of the 64 quantile sizes (tails cut) lies just below the family's
        cut = ds.phi_rcp_sizes.sel(polydispersity=0.1) - ds.phi_rcp.sel(polydispersity=0.1)
        assert bool(((cut < 0) & (cut > -1e-4)).all())
        assert bool((abs(ds.phi_rcp_sizes.sel(polydispersity=0.0) - ds.phi_rcp_mono)
                     < 1e-14).all())
        assert ds.attrs["code_digest"] and ds.attrs["config_json"]


def test_polydisperse_figure_and_log(poly_run):
    figures = poly_run / "results_ci" / "figures"
    for ext in ("pdf", "png"):
        assert (figures / f"polydisperse.{ext}").stat().st_size > 10_000
    assert b"code_digest" in (figures / "polydisperse.png").read_bytes()
    log = (poly_run / "results_ci" / "logs" / "polydisperse_aggregate.log").read_text()
    assert log.count("polydisperse family=") == 4
    assert "below the mono phi_J by more than 2 SE" in log
