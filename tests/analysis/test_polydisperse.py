"""Statistics of the polydisperse study against brute-force sums."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from loosejam.analysis.polydisperse import MONO_POLYDISPERSITY, polydisperse_statistics
from loosejam.theory import phi_rcp_distribution, rules_for_distribution
from loosejam.theory.distributions import size_statistics
from loosejam.theory.polydisperse import polydisperse_theory_dataset


def _packings(phi, status=None):
    dims = ("family", "polydispersity", "seed")
    shape = phi.shape
    return xr.Dataset(
        {"phi_j": (dims, phi),
         "status": (dims, np.zeros(shape, np.int8) if status is None else status),
         "realised_polydispersity": (dims, np.zeros(shape)),
         "realised_skewness": (dims, np.zeros(shape))},
        coords={"family": ["lognormal", "gamma"], "polydispersity": [0.0, 0.1, 0.2],
                "seed": [1, 2, 3, 4]},
    )


def test_means_errors_and_the_paired_delta_by_hand():
    rng = np.random.default_rng(5)
    mono = 0.64 + 0.002 * rng.standard_normal(4)
    phi = np.empty((2, 3, 4))
    phi[:, 0] = mono
    phi[0, 1] = mono - 0.0015 + 1e-4 * rng.standard_normal(4)  # paired: a clear drop
    phi[0, 2] = mono + 0.001 * rng.standard_normal(4)
    phi[1, 1:] = 0.645 + 0.002 * rng.standard_normal((2, 4))
    ds = polydisperse_statistics(_packings(phi))
    for a in range(2):
        for b in range(3):
            x = phi[a, b]
            assert float(ds.phi_j_mean[a, b]) == pytest.approx(x.mean(), rel=1e-14)
            assert float(ds.phi_j_sem[a, b]) == pytest.approx(x.std(ddof=1) / 2, rel=1e-12)
            assert float(ds.delta[a, b]) == pytest.approx(x.mean() / mono.mean() - 1, abs=1e-15)
            ratio = x / mono - 1
            want = 0.0 if b == 0 else ratio.std(ddof=1) / 2
            assert float(ds.delta_err_paired[a, b]) == pytest.approx(want, abs=1e-15)
            se_m = mono.std(ddof=1) / 2
            indep = np.hypot(x.std(ddof=1) / 2, x.mean() / mono.mean() * se_m) / mono.mean()
            assert float(ds.delta_err[a, b]) == pytest.approx(0.0 if b == 0 else indep,
                                                              abs=1e-15)
    # the paired drop is far beyond 2 SE; the independent SE would not resolve it
    assert int(ds.below_mono_2se[0, 1]) == 1
    assert float(ds.delta[0, 1]) > -2 * float(ds.delta_err[0, 1])
    assert int(ds.below_mono_2se.sum()) == 1
    assert ds.delta_err.dims == ("family", "polydispersity")


def test_packings_not_ok_are_left_out():
    phi = np.full((2, 3, 4), 0.64)
    phi[1, 2] = [0.65, 0.66, 0.9, 0.67]
    status = np.zeros((2, 3, 4), np.int8)
    status[1, 2, 2] = 1
    ds = polydisperse_statistics(_packings(phi, status))
    assert int(ds.n_ok[1, 2]) == 3
    assert float(ds.phi_j_mean[1, 2]) == pytest.approx(0.66, rel=1e-14)
    with pytest.raises(ValueError, match="mono"):
        polydisperse_statistics(_packings(phi).sel(polydispersity=[0.1, 0.2]))


def test_the_skewness_of_one_size_is_zero_not_round_off():
    # the mono packings' diameters differ by ~1e-16: their sample skewness reads -1, 0, 1
    ds = _packings(np.full((2, 3, 4), 0.64))
    ds["realised_polydispersity"][:, 0] = [2.3e-15, 3.4e-15, 0.0, 2.1e-15]
    ds["realised_skewness"][:, 0] = [1.0, 1.0, 0.0, -1.0]
    ds["realised_polydispersity"][:, 1:] = 0.1
    ds["realised_skewness"][:, 1:] = 0.3
    out = polydisperse_statistics(ds)
    assert np.all(out.realised_skewness.sel(polydispersity=0.0) == 0.0)
    assert np.all(out.realised_skewness_mean.sel(polydispersity=0.0) == 0.0)
    assert np.all(out.realised_skewness_mean.sel(polydispersity=[0.1, 0.2]) == 0.3)
    assert out.realised_skewness.dims == ("family", "polydispersity", "seed")
    # what the packings store: one size in float64 gives round-off, not zero
    diameters = np.ones(5000)
    diameters[:3] = np.nextafter(1.0, 2.0)
    _, delta, skew = size_statistics(diameters)
    assert 0.0 < delta < MONO_POLYDISPERSITY and abs(skew) > 1.0


def test_theory_dataset_is_the_package_theory():
    ds = polydisperse_theory_dataset(["lognormal", "powerlaw"], [0.0, 0.1, 0.3], n_fine=7)
    assert ds.phi_rcp.dims == ("closure", "family", "polydispersity")
    for closure in ("bmcsl", "percus_yevick"):
        for family in ("lognormal", "powerlaw"):
            phi = ds.phi_rcp.sel(closure=closure, family=family).values
            np.testing.assert_allclose(
                phi, phi_rcp_distribution(family, [0.0, 0.1, 0.3], closure), atol=1e-14)
            assert float(ds.theory_delta.sel(closure=closure, family=family,
                                             polydispersity=0.0)) == 0.0
            fine = ds.phi_rcp_fine.sel(closure=closure, family=family)
            assert float(fine[-1]) == pytest.approx(phi[-1], abs=1e-14)
    santos, dw = rules_for_distribution("powerlaw", [0.0, 0.1, 0.3])
    np.testing.assert_allclose(ds.santos_phi_j.sel(family="powerlaw"), santos, atol=1e-15)
    np.testing.assert_allclose(ds.desmond_weeks_phi_rcp.sel(family="powerlaw"), dw, atol=1e-15)
    assert ds.polydispersity_fine.values.tolist() == pytest.approx(np.linspace(0, 0.3, 7))
