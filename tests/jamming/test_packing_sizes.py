"""Packings from any size distribution: loosejam.jamming.packing.diameters_for."""

from __future__ import annotations

import time

import numpy as np
import pytest

from loosejam.jamming import jam_dataset, jam_packing, settings_for
from loosejam.jamming.packing import (
    MAX_DMAX_OVER_MEAN,
    check_sizes,
    composition,
    diameters_for,
    discrete_counts,
    initial_state,
)
from loosejam.theory import distributions as dist
from loosejam.theory import size_statistics


@pytest.mark.parametrize("family", dist.FAMILIES)
def test_quantile_sizes_are_the_distribution_for_every_seed(family):
    n, delta = 5000, 0.2
    d = diameters_for(n, 1, family, delta)
    assert d.shape == (n,)
    assert np.array_equal(d, diameters_for(n, 7, family, delta))  # no seed dependence
    assert np.all(np.diff(d) >= 0)
    assert d.mean() == pytest.approx(1.0, abs=1e-14)
    # sphere i sits at the (i + 1/2)/N quantile (up to the common scale to mean 1)
    q = dist.quantile(family, delta, (np.arange(n) + 0.5) / n)
    np.testing.assert_allclose(d, q / q.mean(), rtol=1e-13)
    _, realised, skew = size_statistics(d)
    # truncating the tails beyond the 1/(2N) quantiles lowers delta by < 0.3 %
    assert realised == pytest.approx(delta, rel=3e-3)
    assert realised <= delta * (1 + 1e-12)
    assert skew == pytest.approx(dist.skewness(family, delta), abs=0.02)


def test_random_placement_is_reproducible_from_the_seed():
    a = diameters_for(4000, 3, "gamma", 0.15, placement="random")
    assert np.array_equal(a, diameters_for(4000, 3, "gamma", 0.15, placement="random"))
    b = diameters_for(4000, 4, "gamma", 0.15, placement="random")
    assert not np.array_equal(a, b)
    for sample in (a, b):
        _, delta, _ = size_statistics(sample)
        # delta of 4000 draws scatters by ~delta sqrt((kurtosis - 1)/4N) ~ 1.2 %
        assert delta == pytest.approx(0.15, rel=0.06)


def test_mono_limit_and_discrete_mixture():
    assert np.array_equal(diameters_for(100, 1, "lognormal", 0.0), np.ones(100))
    d = diameters_for(20, 1, diameters=[1.0, 0.9, 0.8], fractions=[0.5, 0.3, 0.2])
    assert sorted(d.tolist()) == sorted([1.0] * 10 + [0.9] * 6 + [0.8] * 4)
    # largest remainders: 1/3 of 100 each -> 34, 33, 33 (the tie goes to the first)
    assert discrete_counts(np.full(3, 1 / 3), 100).tolist() == [34, 33, 33]
    counts = discrete_counts(np.array([0.123, 0.456, 0.421]), 5000)
    assert counts.sum() == 5000 and counts.tolist() == [615, 2280, 2105]
    # a binary through the discrete path has the binary composition's counts
    comp = composition(5000, 0.85, 0.1)
    d = diameters_for(5000, 1, diameters=[0.85, 1.0], fractions=[0.1, 0.9])
    assert int((d == 0.85).sum()) == comp.n_small
    shuffled = diameters_for(40, 2, diameters=[1.0, 0.5], fractions=[0.5, 0.5],
                             placement="random")
    assert sorted(shuffled.tolist()) == [0.5] * 20 + [1.0] * 20
    assert shuffled.tolist() != sorted(shuffled.tolist())


def test_unsupported_spreads_fail_fast():
    start = time.perf_counter()
    with pytest.raises(ValueError, match="exceeds the supported"):
        diameters_for(5000, 1, "lognormal", 0.4)  # d_max = 3.89 <d>
    assert diameters_for(5000, 1, "lognormal", 0.35).max() < MAX_DMAX_OVER_MEAN
    assert diameters_for(5000, 1, "gamma", 0.4).max() < MAX_DMAX_OVER_MEAN
    big = np.ones(2000)
    big[0] = 1.01 * MAX_DMAX_OVER_MEAN * (1999 / (2000 - 1.01 * MAX_DMAX_OVER_MEAN))
    with pytest.raises(ValueError, match="exceeds the supported"):
        check_sizes(big)
    big[0] *= 0.98
    check_sizes(big)
    # tiny spheres cost nothing: no bound on d_min
    check_sizes(np.r_[np.full(1000, 1e-3), np.ones(1000)])
    with pytest.raises(ValueError, match="must exceed 2 d_max"):
        diameters_for(64, 1, "lognormal", 0.3)
    assert time.perf_counter() - start < 5.0  # an error, never a hang
    with pytest.raises(ValueError, match="either"):
        diameters_for(100, 1, "gamma", 0.1, diameters=[1.0], fractions=[1.0])
    with pytest.raises(ValueError, match="either"):
        diameters_for(100, 1)
    with pytest.raises(ValueError, match="go together"):
        diameters_for(100, 1, "gamma")
    with pytest.raises(ValueError, match="family"):
        diameters_for(100, 1, "cauchy", 0.1)
    with pytest.raises(ValueError, match="placement"):
        diameters_for(100, 1, "gamma", 0.1, placement="sobol")
    with pytest.raises(ValueError, match="sum to"):
        diameters_for(100, 1, diameters=[1.0, 0.8], fractions=[0.5, 0.4])


def test_initial_state_takes_the_sizes_and_keeps_the_seeds_positions():
    comp = composition(500, 1.0, 0.0)
    d = diameters_for(500, 1, "uniform", 0.2)
    state = initial_state(comp, 5, 0.3, d)
    mono = initial_state(comp, 5, 0.3)
    assert state.phi == pytest.approx(0.3, rel=1e-12)
    # the same first draw of the seed, in a box scaled by (M_3)^(1/3)
    np.testing.assert_allclose(state.positions / state.box, mono.positions / mono.box,
                               rtol=1e-12)
    with pytest.raises(ValueError, match="shape"):
        initial_state(comp, 5, 0.3, d[:-1])


def test_jam_packing_with_a_distribution_stores_its_realised_sizes():
    n = 128
    d = diameters_for(n, 1, "lognormal", 0.15)
    settings = settings_for({"pressure_floor": 1e-5})
    result = jam_packing(1.0, 0.0, 2, n, settings, progress=None, diameters=d)
    ds = jam_dataset(result, save_positions=True)
    assert ds.status.item() == 0 and 0.55 < ds.phi_j.item() < 0.75
    _, delta, skew = size_statistics(d)
    assert ds.realised_polydispersity.item() == pytest.approx(delta, rel=1e-12)
    assert ds.realised_skewness.item() == pytest.approx(skew, rel=1e-10)
    stored = ds.diameters.values
    # the protocol rescales all diameters by one factor: the shape of the set is kept
    np.testing.assert_allclose(stored / stored.mean(), d / d.mean(), rtol=1e-12)
    assert ds.positions.shape == (n, 3)
    # a binary packing records its own (two-size) polydispersity
    binary = jam_dataset(jam_packing(0.8, 0.5, 2, n, settings, progress=None))
    _, delta2, _ = size_statistics(composition(n, 0.8, 0.5).diameters())
    assert binary.realised_polydispersity.item() == pytest.approx(delta2, rel=1e-12)
