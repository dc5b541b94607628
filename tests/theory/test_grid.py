"""The theory Dataset: layout, attributes, agreement with the scalar solver."""

import numpy as np
import pytest
import xarray as xr

from loosejam.io import write_dataset
from loosejam.theory import Closure, fine_axes, solve_rcp, theory_dataset
from loosejam.theory.rules import desmond_weeks_phi_rcp, santos_phi_j

CLOSURES = {"original": Closure("bmcsl_modified"), "fitted": Closure("bmcsl_modified", 0.4, 0.85)}


def test_dataset_matches_solver_and_roundtrips_netcdf(tmp_path):
    rr, xs = [0.8, 0.9, 1.0], [0.0, 0.05, 0.5, 1.0]
    ds = theory_dataset(rr, xs, CLOSURES, fine=fine_axes(5, 7))
    expected = solve_rcp(CLOSURES["fitted"], *np.meshgrid(rr, xs, indexing="ij"))
    np.testing.assert_array_equal(ds.phi_rcp.sel(closure="fitted").values, expected)
    assert ds.delta.dims == ("closure", "Rr", "Xs")
    assert ds.Xs_fine.values[0] == 0.0 and ds.Xs_fine.values[1] == pytest.approx(1e-4)
    path = write_dataset(ds, tmp_path / "theory.nc")
    with xr.open_dataset(path, engine="netcdf4") as back:
        xr.testing.assert_identical(back.load().drop_attrs(), ds.drop_attrs())
        assert back.n_l.sel(closure="fitted") == 0.4
        assert back.phi_s.attrs["long_name"].startswith("volume fraction")


def test_empty_axis_or_no_closure_is_rejected():
    with pytest.raises(ValueError, match="size_ratio"):
        theory_dataset([], [0.1], CLOSURES)
    with pytest.raises(ValueError, match="closures"):
        theory_dataset([0.9], [0.1], {})


def test_published_rules_predict_no_valley_and_mono_limits():
    rr, xs = np.meshgrid(np.linspace(0.5, 1, 21), np.linspace(0, 1, 21), indexing="ij")
    santos = santos_phi_j(rr, xs, 0.64)
    dw = desmond_weeks_phi_rcp(rr, xs)
    assert np.all(santos >= 0.64 - 1e-15) and np.all(dw >= 0.634 - 1e-15)
    np.testing.assert_allclose(santos[:, 0], 0.64, atol=1e-15)
    np.testing.assert_allclose(dw[-1, :], 0.634, atol=1e-15)
    # Desmond-Weeks: 50:50, R_r = 0.5 -> delta = 0.25/0.75 = 1/3, S = 0.
    assert float(desmond_weeks_phi_rcp(0.5, 0.5)) == pytest.approx(0.634 + 0.0658 / 3, 1e-14)
