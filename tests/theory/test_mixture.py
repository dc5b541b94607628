"""phi_RCP of any mixture and any size distribution (loosejam.theory.mixture)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from loosejam.theory import (
    Closure,
    coordination_number,
    coordination_number_mixture,
    coordination_number_moments,
    desmond_weeks_phi_rcp,
    desmond_weeks_phi_rcp_stats,
    mixture_moments,
    phi_rcp_distribution,
    phi_rcp_mixture,
    phi_rcp_mono,
    rules_for_distribution,
    santos_phi_j,
    santos_phi_j_moments,
    size_statistics,
    solve_rcp,
)
from loosejam.theory import distributions as dist

BINARY = [(0.8, 0.3), (0.5, 0.9), (0.95, 0.02), (0.3, 0.5)]
DELTAS = [0.05, 0.1, 0.2, 0.3, 0.5]


@pytest.mark.parametrize(("size_ratio", "x_small"), BINARY)
@pytest.mark.parametrize("kind", ["bmcsl", "percus_yevick", "bmcsl_modified"])
def test_binary_through_the_mixture_api_is_the_binary_solver(size_ratio, x_small, kind):
    closure = Closure(kind, 0.4, 0.85) if kind == "bmcsl_modified" else Closure(kind)
    binary = float(solve_rcp(closure, size_ratio, x_small))
    # species in either order, large first or small first
    for d, x in (([1.0, size_ratio], [1 - x_small, x_small]),
                 ([size_ratio, 1.0], [x_small, 1 - x_small])):
        assert phi_rcp_mixture(d, x, closure) == pytest.approx(binary, abs=1e-12)


@pytest.mark.parametrize("kind", ["bmcsl", "percus_yevick"])
def test_moment_algebra_equals_the_double_sum(kind):
    # Z from M_1..M_3 is the species-by-species double sum for any mixture.
    rng = np.random.default_rng(3)
    for n in (1, 2, 5, 40):
        d = rng.uniform(0.2, 3.0, n)
        x = rng.random(n)
        x /= x.sum()
        m = mixture_moments(d, x)
        for phi in (0.1, 0.5, 0.7, 0.95):
            twin = coordination_number_mixture(kind, phi, d, x)
            assert float(coordination_number_moments(kind, phi, *m)) == pytest.approx(
                twin, rel=1e-13)


@pytest.mark.parametrize(("size_ratio", "x_small"), BINARY)
def test_two_species_double_sum_is_the_binary_eq4(size_ratio, x_small):
    for kind in ("bmcsl", "percus_yevick"):
        z2 = float(coordination_number(Closure(kind), 0.6, size_ratio, x_small))
        zn = coordination_number_mixture(kind, 0.6, [size_ratio, 1.0], [x_small, 1 - x_small])
        assert zn == pytest.approx(z2, rel=1e-14)


def test_splitting_a_species_changes_nothing():
    d, x = [1.0, 0.7, 0.45], [0.5, 0.3, 0.2]
    for kind in ("bmcsl", "percus_yevick"):
        whole = phi_rcp_mixture(d, x, kind)
        split = phi_rcp_mixture([1.0, 0.7, 0.7, 0.45, 0.45], [0.5, 0.1, 0.2, 0.15, 0.05], kind)
        assert split == pytest.approx(whole, abs=1e-14)
    # the binary-only closure too: a split binary is still two distinct diameters
    closure = Closure("bmcsl_modified", 0.4, 0.85)
    assert phi_rcp_mixture([1.0, 1.0, 0.8], [0.3, 0.4, 0.3], closure) == pytest.approx(
        phi_rcp_mixture([1.0, 0.8], [0.7, 0.3], closure), abs=1e-14)


def test_modified_bmcsl_is_binary_only():
    with pytest.raises(ValueError, match="two species only"):
        phi_rcp_mixture([1.0, 0.8, 0.6], [0.3, 0.3, 0.4], "bmcsl_modified")
    with pytest.raises(ValueError, match="for moments only"):
        phi_rcp_distribution("lognormal", 0.1, "bmcsl_modified")


def test_mono_values_and_scale_invariance():
    assert phi_rcp_mono("bmcsl") == pytest.approx(0.6767954977554, abs=1e-12)
    assert phi_rcp_mono("percus_yevick", phi_cp=math.pi / math.sqrt(18)) == pytest.approx(
        0.6589629962259, abs=1e-12)
    d, x = np.array([1.0, 0.6, 0.35, 2.2]), [0.1, 0.4, 0.3, 0.2]
    for kind in ("bmcsl", "percus_yevick"):
        ref = phi_rcp_mixture(d, x, kind)
        for scale in (1e-3, 0.37, 12.0, 1e4):
            assert phi_rcp_mixture(scale * d, x, kind) == pytest.approx(ref, abs=1e-12)
    closure = Closure("bmcsl_modified")
    ref = phi_rcp_mixture([1.0, 0.8], [0.6, 0.4], closure)
    assert phi_rcp_mixture([50.0, 40.0], [0.6, 0.4], closure) == pytest.approx(ref, abs=1e-12)


@pytest.mark.parametrize("family", dist.FAMILIES)
@pytest.mark.parametrize("kind", ["bmcsl", "percus_yevick"])
def test_delta_to_zero_is_mono_and_phi_rises(family, kind):
    mono = phi_rcp_mono(kind)
    assert phi_rcp_distribution(family, 0.0, kind) == pytest.approx(mono, abs=1e-14)
    # phi_RCP - mono = O(delta^2): at delta = 1e-6 the difference is ~1e-13
    assert phi_rcp_distribution(family, 1e-6, kind) == pytest.approx(mono, abs=1e-11)
    phi = phi_rcp_distribution(family, [0.0, *DELTAS[:4]], kind)
    assert np.all(np.diff(phi) > 0)  # Anzivino et al. 2023: monotone in delta


def test_distribution_equals_its_mixture_of_many_species():
    # A fine quantile discretisation of the family converges on the exact moments.
    for family in dist.FAMILIES:
        q = (np.arange(200_000) + 0.5) / 200_000
        d = dist.quantile(family, 0.2, q)
        x = np.full(d.size, 1.0 / d.size)
        exact = phi_rcp_distribution(family, 0.2)
        assert phi_rcp_mixture(d, x) == pytest.approx(exact, abs=2e-5)


def test_hard_cases_are_finite():
    # a trace species, an extreme size ratio and very wide distributions, warning-free
    # (pytest turns warnings into errors)
    mono = phi_rcp_mono()
    assert phi_rcp_mixture([1.0, 0.5], [1 - 1e-12, 1e-12]) == pytest.approx(mono, abs=1e-11)
    assert np.isfinite(phi_rcp_mixture([1.0, 1e-6], [0.5, 0.5]))
    assert np.isfinite(phi_rcp_mixture([1.0, 1e-3, 1e3], [0.4, 0.3, 0.3], "percus_yevick"))
    for family in ("lognormal", "gamma", "powerlaw"):
        for delta in (3.0, 10.0):
            phi = phi_rcp_distribution(family, delta)
            assert np.isfinite(phi) and 0.0 < phi < 1.0
    assert np.isfinite(phi_rcp_distribution("uniform", dist.UNIFORM_DELTA_MAX))


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="sum to"):
        phi_rcp_mixture([1.0, 0.8], [0.5, 0.6])
    with pytest.raises(ValueError, match="diameters"):
        phi_rcp_mixture([1.0, -0.8], [0.5, 0.5])
    with pytest.raises(ValueError, match="same length"):
        phi_rcp_mixture([1.0, 0.8], [1.0])
    with pytest.raises(ValueError, match="family"):
        phi_rcp_distribution("weibull", 0.1)
    with pytest.raises(ValueError, match="1/sqrt"):
        phi_rcp_distribution("uniform", 0.6)
    with pytest.raises(ValueError, match="polydispersity"):
        phi_rcp_distribution("gamma", -0.1)


# ----------------------------------------------------------------------------------
# The families: moments and skewness against numerical quadrature of their density.
# ----------------------------------------------------------------------------------

def _quad_moment(family, delta, k):
    lo, hi = dist.support(family, delta)
    value, _ = integrate.quad(lambda d: d**k * float(dist.pdf(family, delta, d)), lo, hi,
                              limit=400, epsabs=0.0, epsrel=1e-12)
    return value


@pytest.mark.parametrize("family", dist.FAMILIES)
@pytest.mark.parametrize("delta", [0.05, 0.3, 0.55])
def test_family_moments_by_quadrature(family, delta):
    q = [_quad_moment(family, delta, k) for k in range(4)]
    assert q[0] == pytest.approx(1.0, rel=1e-9)
    m1, m2, m3 = dist.moments(family, delta)
    assert (q[1], q[2], q[3]) == pytest.approx((m1, m2, m3), rel=1e-9)
    assert math.sqrt(q[2] - q[1] ** 2) == pytest.approx(delta, rel=1e-7)
    third = q[3] - 3 * q[1] * q[2] + 2 * q[1] ** 3
    assert dist.skewness(family, delta) == pytest.approx(third / delta**3, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("family", dist.FAMILIES)
def test_quantiles_invert_the_cumulative(family):
    delta = 0.25
    lo, _ = dist.support(family, delta)
    for qv in (0.01, 0.3, 0.5, 0.9, 0.999):
        d = float(dist.quantile(family, delta, qv))
        cdf, _ = integrate.quad(lambda t: float(dist.pdf(family, delta, t)), lo, d,
                                limit=200, epsabs=1e-13)
        assert cdf == pytest.approx(qv, rel=1e-8)


def test_small_delta_series_are_smooth():
    # the power law's x coth x - 1 and skewness switch to series below x = 0.5: the two
    # forms must join (S/delta is smooth through the switch, ~3.6 for small delta)
    deltas = np.linspace(0.27, 0.31, 41)  # x = 0.5 is delta = 0.2846
    s = np.array([dist.skewness("powerlaw", v) for v in deltas])
    assert np.all(np.abs(np.diff(s, 2)) < 1e-5)
    assert dist.skewness("powerlaw", 1e-7) / 1e-7 == pytest.approx(
        dist.skewness("powerlaw", 1e-3) / 1e-3, rel=1e-5)
    for v in (1e-8, 1e-4, 0.2846, 0.29, 1.0):
        m1, m2, _ = dist.moments("powerlaw", v)
        lo, hi = dist.support("powerlaw", v)
        assert m2 - m1**2 == pytest.approx(v * v, rel=1e-12)
        assert hi >= lo


# ----------------------------------------------------------------------------------
# Published rules for any distribution, from its moments.
# ----------------------------------------------------------------------------------

def test_desmond_weeks_hand_values():
    # gamma delta = 0.1, S = 2 delta = 0.2: 0.634 + 0.00658 + 0.0857*0.2*0.01
    assert float(desmond_weeks_phi_rcp_stats(0.1, 0.2)) == pytest.approx(0.6407514, abs=1e-12)
    # lognormal delta = 0.3, S = 0.3^3 + 0.9 = 0.927:
    # 0.634 + 0.01974 + 0.0857*0.927*0.09 = 0.634 + 0.01974 + 0.007149951
    _, dw = rules_for_distribution("lognormal", 0.3)
    assert float(dw) == pytest.approx(0.660889951, abs=1e-12)
    _, dw = rules_for_distribution("uniform", 0.2)
    assert float(dw) == pytest.approx(0.634 + 0.01316, abs=1e-12)


def test_santos_hand_values():
    # lognormal: beta = M2^2/(M1 M3) = 1/(1 + delta^2); delta = 0.1 -> beta = 1/1.01,
    # phi = 0.64/(0.64 + 0.36/1.01) = 0.6464/(0.6464 + 0.36) = 0.6464/1.0064
    santos, _ = rules_for_distribution("lognormal", 0.1, phi_mono=0.64)
    assert float(santos) == pytest.approx(0.6464 / 1.0064, abs=1e-12)
    # gamma: beta = (1 + d^2)/(1 + 2 d^2); delta = 0.2 -> 1.04/1.08
    santos, _ = rules_for_distribution("gamma", 0.2, phi_mono=0.64)
    assert float(santos) == pytest.approx(0.64 / (0.64 + 0.36 * 1.04 / 1.08), abs=1e-12)


def test_rules_for_any_mixture_reduce_to_the_binary_forms():
    rr, xs = 0.7, 0.3
    d, x = np.array([rr, 1.0]), np.array([xs, 1 - xs])
    m = mixture_moments(d, x)
    assert float(santos_phi_j_moments(*m, 0.64)) == pytest.approx(
        float(santos_phi_j(rr, xs, 0.64)), abs=1e-14)
    _, delta, skew = size_statistics(d, x)
    assert float(desmond_weeks_phi_rcp_stats(delta, skew)) == pytest.approx(
        float(desmond_weeks_phi_rcp(rr, xs)), abs=1e-14)


def test_size_statistics_of_drawn_samples():
    rng = np.random.default_rng(7)
    d = rng.gamma(1 / 0.04, 0.04, 400_000)  # delta = 0.2, S = 0.4
    mean, delta, skew = size_statistics(d)
    assert mean == pytest.approx(1.0, abs=2e-3)
    assert delta == pytest.approx(0.2, rel=1e-2)
    assert skew == pytest.approx(0.4, abs=0.03)
    assert size_statistics(np.full(10, 0.7)) == (pytest.approx(0.7), 0.0, 0.0)
