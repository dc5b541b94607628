"""The accuracy study's statistics against a synthetic dataset with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loosejam.analysis.accuracy import (
    PAPER_DEPTH,
    accuracy_statistics,
    accuracy_summary,
    fit_power_law,
    protocol_error,
    seeds_for_n_sigma,
)

from ..accuracy_data import DELTA, N_VALUES, OMEGA, PHI_MONO, PREFACTOR, synthetic_runs


def test_power_law_fit_recovers_exponent_and_prefactor():
    n = np.array([500.0, 1000.0, 2000.0, 5000.0])
    w = 0.05 * n**-0.5
    omega, _, prefactor = fit_power_law(n, w, 0.1 * w)
    assert omega == pytest.approx(0.5, abs=1e-12)
    assert prefactor == pytest.approx(0.05, rel=1e-10)
    # The SE comes from the stated errors, not the residual: 10 % on each w.
    x = np.log(n)
    expected = 0.1 / math.sqrt(np.sum((x - x.mean()) ** 2))
    assert fit_power_law(n, w, 0.1 * w)[1] == pytest.approx(expected, rel=1e-10)


def test_power_law_fit_needs_two_points():
    assert math.isnan(fit_power_law([500.0], [1e-3], [1e-4])[0])
    omega, omega_err, _ = fit_power_law([500.0, 2000.0], [2e-3, 1e-3], [1e-4, 1e-4])
    assert omega == pytest.approx(0.5) and math.isnan(omega_err)


def test_seeds_for_n_sigma_value_sign_and_bad_arguments():
    assert PAPER_DEPTH == -1.7e-3  # the paper's Delta, one sign
    assert seeds_for_n_sigma(1e-3, 1.7e-3) == 4  # (3e-3/1.7e-3)^2 = 3.11 -> 4
    assert seeds_for_n_sigma(1e-3) == seeds_for_n_sigma(1e-3, 1.7e-3)  # |depth| counts
    assert seeds_for_n_sigma(1e-3, n_sigma=2.0) == 2  # (2e-3/1.7e-3)^2 = 1.38 -> 2
    for args, name in [((0.0,), "sd_delta"), ((1e-3, 0.0), "depth"),
                       ((1e-3, 1e-3, -1.0), "n_sigma")]:
        with pytest.raises(ValueError, match=name):
            seeds_for_n_sigma(*args)


def test_protocol_error_is_zero_at_the_reference_and_the_offset_elsewhere():
    runs = synthetic_runs()
    err = protocol_error(runs)
    assert np.all(err.sel(method_name="extrapolate", level=2).values == 0.0)
    assert np.allclose(err.sel(method_name="extrapolate", level=0).values, 1e-3, rtol=0, atol=1e-15)
    assert np.allclose(err.sel(method_name="bisect", level=0).values, 1e-3, rtol=0, atol=1e-15)
    assert err.sel(method_name="bisect", level=2).isnull().all()  # no such level


def test_statistics_recover_scatter_exponent_delta_and_seeds():
    stats = accuracy_statistics(synthetic_runs(), "extrapolate", 2)
    w = PREFACTOR * np.array(N_VALUES, dtype=float) ** -OMEGA * math.sqrt(4 / 3)
    sel = stats.sel(method_name="extrapolate", level=2)
    assert np.allclose(sel.phi_j_sd.isel(point=0).values, w, rtol=1e-9)
    assert np.allclose(stats.omega.values, OMEGA, atol=1e-9)
    assert np.allclose(sel.delta.isel(point=1).values, DELTA, rtol=1e-9)
    assert np.all(sel.delta.isel(point=0).values == 0.0)
    assert np.all(sel.delta_err.isel(point=0).values == 0.0)
    # Identical offsets per seed at both points: the paired error vanishes, the
    # independent one does not (the same seed carries the same sample noise).
    assert np.all(sel.delta_err_paired.isel(point=1).values < 1e-12)
    assert np.all(sel.delta_err.isel(point=1).values > 1e-5)
    sd_delta = np.hypot(w, w * (1 + DELTA)) / PHI_MONO
    expected = [max(2, math.ceil((3 * s / 1.7e-3) ** 2 - 1e-9)) for s in sd_delta]
    assert list(stats.seeds_for_3_sigma.values) == expected
    cost = 2 * 1e-2 * np.array(N_VALUES) * 3  # two points, level 2 costs 3e-2 N
    assert np.allclose(stats.cpu_hours_for_3_sigma.values, np.array(expected) * cost / 3600)


def test_statistics_reject_unknown_strategy():
    with pytest.raises(KeyError, match="nope"):
        accuracy_statistics(synthetic_runs(), "nope", 0)
    with pytest.raises(IndexError, match="no level 2"):
        accuracy_statistics(synthetic_runs(), "bisect", 2)


def test_summary_lines_are_name_value():
    lines = accuracy_summary(accuracy_statistics(synthetic_runs(), "extrapolate", 2))
    assert any(line.startswith("scatter_fit ") and "omega=0.50" in line for line in lines)
    assert any(line.startswith("seeds_for_3_sigma n=5000") for line in lines)
    assert all("=" in line for line in lines)
