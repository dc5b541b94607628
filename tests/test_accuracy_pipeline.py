"""`snakemake accuracy` on the reduced CI config: the dataset and the figure from nothing."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
import yaml

from .workflow_copy import ROOT, snakemake, workflow_copy

CI = ["--configfile", "tests/config_ci.yaml"]


@pytest.fixture(scope="module")
def accuracy_run(tmp_path_factory):
    workdir = workflow_copy(tmp_path_factory.mktemp("accuracy"))
    done = snakemake(workdir, "accuracy", "--cores", "2", *CI)
    assert done.returncode == 0, done.stderr[-3000:]
    return workdir


def _design() -> dict:
    return yaml.safe_load((ROOT / "tests" / "config_ci.yaml").read_text())["accuracy"]


def test_accuracy_dataset_holds_every_designed_run(accuracy_run):
    design = _design()
    with xr.open_dataset(accuracy_run / "results_ci" / "accuracy_cost.nc") as ds:
        assert list(ds.method_name.values) == [m["name"] for m in design["methods"]]
        assert list(ds.theory_resolution.values) == design["theory_resolutions"]
        for m in design["methods"]:
            sel = ds.sel(method_name=m["name"], n_particles=m["n_particles"], seed=m["seeds"])
            levels = sel.level.values[: len(m["levels"])]
            assert list(ds.knob_value.sel(method_name=m["name"]).values[: len(levels)]) == \
                m["levels"]
            assert bool((sel.status.sel(level=levels) == 0).all())
            assert bool(sel.phi_j.sel(level=levels).notnull().all())
            # the reference level is its own reference
            assert bool((sel.protocol_error.sel(level=levels[-1]) == 0).all())
        for name in ("omega", "seeds_for_3_sigma", "cpu_hours_for_3_sigma", "delta",
                     "delta_err", "theory_contour_error"):
            assert name in ds and ds[name].attrs["long_name"]
        assert ds.attrs["code_digest"] and ds.attrs["config_json"]


def test_tighter_levels_cost_more_from_the_same_start(accuracy_run):
    with xr.open_dataset(accuracy_run / "results_ci" / "accuracy_cost.nc") as ds:
        # bisection levels come from one run watched along the way: a tighter bracket
        # is reached strictly later
        bisect = ds.force_evaluations.sel(method_name="bisect", n_particles=64, seed=[1, 2])
        assert bool((bisect.sel(level=1) > bisect.sel(level=0)).all())
        # decompressing to a lower pressure floor takes more minimisations
        floors = ds.force_evaluations.sel(method_name="extrapolate", seed=[1, 2, 3])
        assert bool((floors.sel(level=2) > floors.sel(level=0)).all())
        assert np.all(ds.theory_solve_seconds.values > 0)


def test_accuracy_figure_and_summary_exist(accuracy_run):
    figures = accuracy_run / "results_ci" / "figures"
    for ext in ("pdf", "png"):
        path = figures / f"accuracy_cost.{ext}"
        assert path.stat().st_size > 10_000
    assert b"code_digest" in (figures / "accuracy_cost.png").read_bytes()
    log = (accuracy_run / "results_ci" / "logs" / "accuracy_aggregate.log").read_text()
    assert "scatter_fit point=" in log and "seeds_for_3_sigma n=128" in log
    assert "0 runs missing" in log
