"""The valley verdict on a synthetic aggregate with a known answer, and the seed count."""

import numpy as np
import pytest

from loosejam.analysis import (
    deepest_point,
    mono_equivalent,
    pooled_sd,
    seeds_for_n_sigma,
    valley_verdict,
    verdict_summary,
)

from .synthetic import NOISE, PHI_MONO, SHIFT, SHIFTED_POINT, SMALL_SHIFT, phi_rcp_dataset


def test_shifted_point_has_the_known_delta_and_is_significant():
    verdict = valley_verdict(phi_rcp_dataset())
    at = verdict.sel(Rr=SHIFTED_POINT[0], Xs=SHIFTED_POINT[1])
    expected = SHIFT / (PHI_MONO + NOISE.mean())
    assert float(at.delta) == pytest.approx(expected, rel=1e-12)
    assert bool(at.significant)
    sd0, sd1 = np.std(NOISE, ddof=1), 1.5 * np.std(NOISE, ddof=1)
    welch_t = SHIFT / np.sqrt((sd0**2 + sd1**2) / 5)  # Welch: (m1 - m0)/sqrt(s1^2/n + s0^2/n)
    assert float(at.t_stat) == pytest.approx(welch_t, rel=1e-9)
    assert float(at.p_value) < 1e-3
    assert int(at.n_seeds) == 5


def test_points_inside_their_scatter_are_not_significant():
    verdict = valley_verdict(phi_rcp_dataset())
    at = verdict.sel(Rr=0.85, Xs=0.5)
    assert float(at.delta) == pytest.approx(SMALL_SHIFT / PHI_MONO, rel=1e-9)
    assert not bool(at.significant) and float(at.p_value) > 0.5


def test_mono_points_have_zero_delta_and_no_test():
    ds = phi_rcp_dataset()
    verdict = valley_verdict(ds)
    mono = mono_equivalent(ds)
    assert mono.sel(Rr=1.0).all() and mono.sel(Xs=0.0).all()
    assert int(mono.sum()) == 5
    assert bool((verdict.delta.where(mono) == 0.0).sum() == 5)
    assert bool(verdict.p_value.where(mono).isnull().all())
    assert not bool(verdict.significant.where(mono, False).any())


def test_deepest_point_and_pooled_scatter():
    verdict = valley_verdict(phi_rcp_dataset())
    low = deepest_point(verdict)
    assert (low.size_ratio, low.x_small) == SHIFTED_POINT and low.significant
    sd_mono, sd_binary = np.std(NOISE, ddof=1), 1.5 * np.std(NOISE, ddof=1)
    expected = np.sqrt((4 * sd_mono**2 + 4 * 4 * sd_binary**2) / 20)  # mono once + 4
    assert pooled_sd(verdict) == pytest.approx(expected, rel=1e-9)
    text = verdict_summary(verdict)
    assert "significant at 2 SE" in text and "-1.7e-03" in text


def test_all_failed_aggregate_gives_an_empty_verdict_not_an_error():
    verdict = valley_verdict(phi_rcp_dataset(all_failed=True))
    assert deepest_point(verdict) is None
    assert not bool(verdict.significant.any())
    assert "none converged" in verdict_summary(verdict)


@pytest.mark.parametrize(("depth", "sd", "phi"), [(1.7e-3, 2e-3, 0.64), (-1.7e-3, 1.3e-4, 0.64),
                                                  (5e-4, 3.5e-3, 0.639)])
def test_seeds_for_n_sigma_is_the_smallest_n_that_resolves_the_depth(depth, sd, phi):
    # two independent means of n seeds at per-seed scatter sd: sd_Delta = sqrt(2) sd/phi
    n = seeds_for_n_sigma(np.sqrt(2.0) * sd / phi, depth)
    resolved = 3.0 * sd * np.sqrt(2.0 / n) / phi
    assert resolved <= abs(depth) * (1 + 1e-12)
    if n > 2:
        assert 3.0 * sd * np.sqrt(2.0 / (n - 1)) / phi > abs(depth)


def test_seeds_for_n_sigma_value_in_the_verdict_summary():
    # n = 2 (3 * 2e-3 / (0.64 * 1.7e-3))^2 = 60.8 -> 61
    assert seeds_for_n_sigma(np.sqrt(2.0) * 2e-3 / 0.64, -1.7e-3) == 61
