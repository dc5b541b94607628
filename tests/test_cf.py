"""The pipeline's datasets pass the CF-1.8 checker (compliance-checker --test=cf:1.8).

results/phi_rcp.nc, results/theory.nc and the packing files come from the reduced
workflow run (the session fixture ``ci_local_run``); results/accuracy_cost.nc from a
small accuracy study run through the same functions the Snakemake rules call. The
checker runs offline (its packaged CF standard-name table): the network is cut while
it runs, so a download attempt fails the test.
"""

from __future__ import annotations

import socket
from importlib.metadata import entry_points
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from compliance_checker.suite import CheckSuite

from loosejam.config import validate_config
from loosejam.io import (
    UNITS_CONVENTION,
    cf_encoding,
    history_line,
    provenance_attrs,
    write_dataset,
)
from loosejam.workflow.accuracy import aggregate_accuracy, jobs
from loosejam.workflow.job import run_job

CHECKER = "cf:1.8"
ERROR_WEIGHT = 3  # compliance-checker's "Errors" (BaseCheck.HIGH)


def _failed_messages(result) -> list[str]:
    if result.value[0] == result.value[1]:
        return []
    if result.children:
        return [m for child in result.children for m in _failed_messages(child)]
    return [f"{result.name}: {m}" for m in result.msgs] or [str(result.name)]


def cf_check(path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[list[str], list[str]]:
    """(errors, checker exceptions) of the CF-1.8 checker on ``path``, with no network."""

    def no_network(*args, **kwargs):
        raise OSError("tests/test_cf.py: the CF checker must not use the network")

    # Only the CF-1.8 checker (what `compliance-checker --test=cf:1.8` runs); loading all
    # would also load the deprecated IOOS SOS checkers, which warn.
    CheckSuite._load_checkers(
        [e for e in entry_points(group="compliance_checker.suites") if e.name == "cf-1.8"])
    suite = CheckSuite()
    ds = suite.load_dataset(str(path))
    try:
        with monkeypatch.context() as m:
            m.setattr(socket.socket, "connect", no_network)
            groups, exceptions = suite.run_all(ds, [CHECKER], [], [])[CHECKER]
    finally:
        ds.close()
    errors = [msg for r in groups if r.weight == ERROR_WEIGHT for msg in _failed_messages(r)]
    return errors, [f"{name}: {exc}" for name, exc in dict(exceptions).items()]


def assert_cf_clean(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    errors, exceptions = cf_check(path, monkeypatch)
    assert errors == [], f"{path.name}: {errors}"
    assert exceptions == [], f"{path.name}: the checker failed in {exceptions}"
    with xr.open_dataset(path) as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert "loosejam" in ds.attrs["history"]
        for name, var in ds.variables.items():
            assert var.dtype != np.int64, name
            if "reduced_units" in var.attrs:
                assert var.attrs["units"] == "1" and ds.attrs["units_convention"]


def test_checker_reports_what_the_issue_found(tmp_path, monkeypatch):
    """The check can fail: a plain to_netcdf of a packing-like dataset has the errors."""
    ds = xr.Dataset(
        {"energy": (("Rr", "seed"), np.ones((2, 2)), {"units": "eps", "long_name": "E"}),
         "pressure": (("Rr", "seed"), np.ones((2, 2)), {"units": "eps d_l-3",
                                                         "long_name": "P"})},
        coords={"Rr": ("Rr", [0.8, 0.9], {"units": "1", "long_name": "R_r"}),
                "seed": ("seed", np.array([1, 2], dtype=np.int64),
                         {"units": "1", "long_name": "seed"})},
        attrs={"Conventions": "CF-1.8"},
    )
    ds.to_netcdf(tmp_path / "raw.nc", engine="netcdf4")
    errors, exceptions = cf_check(tmp_path / "raw.nc", monkeypatch)
    text = "\n".join(errors)
    assert "seed failed because the datatype is int64" in text
    assert "'Rr' must not have the _FillValue attribute" in text
    assert 'units for energy, "eps" are not recognized by UDUNITS' in text
    assert 'units for pressure, "eps d_l-3" are not recognized by UDUNITS' in text
    assert len(errors) == 4 and exceptions == []


def test_reduced_run_datasets_are_cf_clean(ci_local_run, monkeypatch):
    out = ci_local_run.workdir / "results_ci"
    (with_positions,) = (out / "packings").glob("*/n~256_Rr~0.85_Xs~0.1_seed~1_*.nc")
    (without,) = (out / "packings").glob("*/n~256_Rr~0.85_Xs~0.5_seed~1_*.nc")
    for path in (out / "phi_rcp.nc", out / "theory.nc", with_positions, without):
        assert_cf_clean(path, monkeypatch)
    with xr.open_dataset(with_positions) as ds:
        assert ds.positions.attrs["reduced_units"] == "d_l"
        assert ds.pressure.attrs["reduced_units"] == "eps d_l-3"
        assert ds.energy.attrs["reduced_units"] == "eps"
        assert ds.attrs["units_convention"] == UNITS_CONVENTION
        assert ds.seed.dtype == np.int32
    with xr.open_dataset(out / "theory.nc") as ds:
        assert list(ds.closure.values) == ["original", "fitted", "bmcsl", "percus_yevick"]
        assert float(ds.phi_rcp.sel(closure="fitted", Rr=1.0, Xs=0.0)) == pytest.approx(
            float(ds.phi_rcp_mono.sel(closure="fitted")), abs=1e-12)


def test_accuracy_cost_is_cf_clean(tmp_path, monkeypatch):
    """A small accuracy study (N = 32, two seeds, two levels) through the rules' functions."""
    config = validate_config({
        "accuracy": {
            "methods": [{"name": "extrapolate", "protocol": "extrapolate",
                         "knob": "pressure_floor", "levels": [1.0e-4, 1.0e-5],
                         "n_particles": [32], "seeds": [1, 2]}],
            "strategy": {"method": "extrapolate", "level": 1},
            "theory_resolutions": [11, 21],
        },
        "theory": {"fine_grid": {"n_size_ratio": 11, "n_x_small": 11}},
    })
    files = [run_job(job.spec, [tmp_path / f"run{k}.nc"], summary=())[0]
             for k, job in enumerate(jobs(config))]
    assert len(files) == 4  # mono and (0.9, 0.1), two seeds
    path = aggregate_accuracy(config, files, tmp_path / "accuracy_cost.nc")
    for file in (*files, path):
        assert_cf_clean(file, monkeypatch)
    with xr.open_dataset(path) as ds:
        assert list(ds.method_name.values) == ["extrapolate"]
        assert ds.method_name.dtype.kind in "OU"  # char labels in the file, strings here
        assert bool((ds.status == 0).all())
        assert bool((ds.protocol_error.sel(level=1) == 0).all())


def test_encoding_keeps_the_data_and_rejects_what_cf_cannot_hold(tmp_path):
    ds = xr.Dataset(
        {"force_evaluations": (("seed",), np.array([7, 2**31 - 1], dtype=np.int64)),
         "knob": (("method_name",), np.array(["pressure_floor"], dtype=object))},
        coords={"seed": np.array([1, 2], dtype=np.int64), "method_name": ["extrapolate"],
                "Rr": [0.85, 1.0]},
    )
    ds.attrs.update(provenance_attrs("test"))
    path = write_dataset(ds, tmp_path / "a.nc")
    write_dataset(xr.open_dataset(path).load(), tmp_path / "b.nc")
    with xr.open_dataset(tmp_path / "b.nc") as back:
        assert back.equals(ds)
        assert back.force_evaluations.dtype == np.int32 and back.seed.dtype == np.int32
        assert back.method_name.values.tolist() == ["extrapolate"]
        assert "_FillValue" not in back.Rr.encoding
        lines = back.attrs["history"].splitlines()
        assert [line.split(": wrote ")[1] for line in lines] == ["a.nc", "b.nc"]
    too_big = ds.assign(force_evaluations=(("seed",), np.array([1, 2**31], dtype=np.int64)))
    with pytest.raises(OverflowError, match="force_evaluations"):
        cf_encoding(too_big)
    with pytest.raises(ValueError, match="coordinate 'Rr' has NaN"):
        cf_encoding(ds.assign_coords(Rr=[0.85, np.nan]))


def test_history_time_is_source_date_epoch_when_set(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1767225600")
    assert history_line("x/phi_rcp.nc").startswith("2026-01-01T00:00:00Z loosejam ")
    assert history_line("x/phi_rcp.nc").endswith(": wrote phi_rcp.nc")
