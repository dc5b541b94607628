"""Pair correlation p(r) of Eq. (14): ideal gas, FCC shells, brute-force twin, peaks."""

import numpy as np
import pytest
from scipy.stats import chi2

from loosejam.analysis import (
    cumulative_coordination,
    fcc,
    ideal_gas,
    pair_correlation,
    pair_correlation_of_positions,
    pair_counts,
    partial_pair_correlation,
    peak_positions,
    shell_edges,
    shell_volumes,
)

from . import naive

# Chi-square / z-score tolerance: a correct code fails a given seed with probability
# ~ 1e-4 (chi-square) and ~ 3e-4 (max |z| over 50 bins at 4.5 sigma, two-sided).
P_FALSE_ALARM = 1e-4
Z_MAX = 4.5


def _g(positions, box, r_max, bin_width):
    i, j, rij = naive.pairs_within(positions, box, r_max)
    return pair_correlation(i, j, rij, positions.shape[0], box, r_max, bin_width)


def test_ideal_gas_is_flat_within_poisson_error_bin_by_bin():
    n, length, r_max, width = 2000, 10.0, 5.0, 0.1
    positions, box = ideal_gas(n, length, np.random.default_rng(7))
    i, j, rij = naive.pairs_within(positions, box, r_max)
    edges, counts = pair_counts(i, j, rij, n, box, r_max, width)
    # On a torus the separations of distinct pairs are pairwise independent and uniform,
    # so the unordered count in a shell is binomial, ~ Poisson with this mean:
    expected = 0.5 * n * (n - 1) * shell_volumes(edges) / length**3
    z = (counts - expected) / np.sqrt(expected)
    assert np.sum(z**2) < chi2.isf(P_FALSE_ALARM, counts.size)
    assert np.max(np.abs(z)) < Z_MAX
    # And g itself: the finite-N ideal gas value (N - 1)/N, within 4 sigma per bin.
    _, g = pair_correlation(i, j, rij, n, box, r_max, width)
    assert np.all(np.abs(g - (n - 1) / n) < Z_MAX * (n - 1) / n / np.sqrt(expected))


def test_fcc_shells_hold_12_6_24_12_neighbours():
    positions, box = fcc(4)  # L = 5.66, r_max up to 2.83
    density = positions.shape[0] / np.prod(box)
    r, g = _g(positions, box, 2.4, 0.02)  # below the next shell, sqrt 6
    n_of_r = cumulative_coordination(r, g, density)
    windows = {1.0: 12, np.sqrt(2.0): 6, np.sqrt(3.0): 24, 2.0: 12, np.sqrt(5.0): 24}
    for shell, expected in windows.items():
        inside = (r > shell - 0.1) & (r < shell + 0.1)
        lo, hi = np.flatnonzero(inside)[[0, -1]]
        assert n_of_r[hi] - n_of_r[lo - 1] == pytest.approx(expected, rel=1e-12)
    # Nothing between the shells.
    gaps = np.all([np.abs(r - s) > 0.1 for s in windows], axis=0)
    assert np.all(g[gaps] == 0.0)


def test_histogram_equals_ordered_double_sum_twin():
    positions, box = ideal_gas(300, [6.0, 6.5, 7.0], np.random.default_rng(8))
    r, g = _g(positions, box, 3.0, 0.05)
    r_twin, g_twin = naive.pair_correlation(positions, box, 3.0, 0.05)
    assert np.allclose(r, r_twin, rtol=1e-14)
    assert np.allclose(g, g_twin, rtol=1e-12, atol=0.0)


def test_partials_recombine_into_total_and_are_symmetric():
    n = 400
    positions, box = ideal_gas(n, 7.0, np.random.default_rng(9))
    species = (np.random.default_rng(10).random(n) < 0.3).astype(np.int64)
    i, j, rij = naive.pairs_within(positions, box, 3.0)
    _, g = pair_correlation(i, j, rij, n, box, 3.0, 0.1)
    x = np.bincount(species, minlength=2) / n
    total = np.zeros_like(g)
    for a in (0, 1):
        for b in (0, 1):
            _, g_ab = partial_pair_correlation(i, j, rij, species, box, 3.0, 0.1, a, b)
            total += x[a] * x[b] * g_ab
    assert np.allclose(total, g, rtol=1e-12, atol=1e-14)
    _, g01 = partial_pair_correlation(i, j, rij, species, box, 3.0, 0.1, 0, 1)
    _, g10 = partial_pair_correlation(i, j, rij, species, box, 3.0, 0.1, 1, 0)
    assert np.array_equal(g01, g10)


def test_convenience_wrapper_matches_pair_input():
    positions, box = ideal_gas(200, 5.0, np.random.default_rng(11))
    r, g = pair_correlation_of_positions(positions, box, 2.5, 0.1, pair_finder=naive.pairs_within)
    r_ref, g_ref = _g(positions, box, 2.5, 0.1)
    assert np.array_equal(r, r_ref)
    assert np.array_equal(g, g_ref)


def test_pairs_beyond_r_max_and_empty_bins_are_harmless():
    empty = np.zeros(0, dtype=np.int64)
    r, g = pair_correlation(empty, empty, np.zeros((0, 3)), 5, 10.0, 5.0, 0.5)
    assert r.size == 10
    assert np.all(g == 0.0)
    far = pair_correlation([0], [1], [[0.0, 0.0, 4.9]], 2, 10.0, 4.0, 0.5)[1]
    assert np.all(far == 0.0)


def test_shell_edges_stop_at_r_max_and_volumes_are_exact():
    edges = shell_edges(1.0, 0.3)
    assert np.allclose(edges, [0.0, 0.3, 0.6, 0.9])
    assert shell_edges(1.0, 0.1).size == 11  # 1.0 / 0.1 is 9.999...: still 10 bins
    assert shell_volumes([1.0, 2.0])[0] == pytest.approx(4.0 / 3.0 * np.pi * 7.0, rel=1e-15)


def _gaussians(r, centres, heights, width=0.05):
    return 1.0 + sum(
        h * np.exp(-0.5 * ((r - c) / width) ** 2) for c, h in zip(centres, heights, strict=True)
    )


def test_peak_positions_refine_between_bins():
    r = 0.8 + 0.02 * np.arange(120) + 0.01
    centres = [1.003, np.sqrt(3.0), 2.0]
    g = _gaussians(r, centres, [3.0, 0.8, 0.6])
    # Parabolic vertex on a Gaussian of width 2.5 bins: error well below a tenth of a bin.
    assert np.allclose(peak_positions(r, g), centres, atol=0.002)


def test_peak_positions_survive_noise_with_smoothing():
    r = 0.8 + 0.02 * np.arange(120) + 0.01
    centres = [1.0, np.sqrt(3.0), 2.0]
    clean = _gaussians(r, centres, [3.0, 0.8, 0.6])
    noisy = clean + np.random.default_rng(12).normal(scale=0.05, size=r.size)
    found = peak_positions(r, noisy, smoothing=0.03)
    assert np.allclose(found, centres, atol=0.02)  # one bin


def test_missing_peaks_are_nan_padded():
    r = 0.01 + 0.02 * np.arange(100)
    g = _gaussians(r, [1.0], [2.0])
    out = peak_positions(r, g, n_peaks=3)
    assert out[0] == pytest.approx(1.0, abs=0.002)
    assert np.all(np.isnan(out[1:]))
    assert np.all(np.isnan(peak_positions(r, np.ones_like(r))))


def test_r_min_skips_early_peaks():
    r = 0.01 + 0.02 * np.arange(150)
    g = _gaussians(r, [1.0, 1.73, 2.0], [3.0, 0.8, 0.6])
    assert peak_positions(r, g, n_peaks=1, r_min=1.5)[0] == pytest.approx(1.73, abs=0.002)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: pair_correlation([0], [1], [[1.0, 0, 0]], 2, 4.0, 2.5, 0.1), "r_max"),
        (lambda: pair_correlation([0], [1], [[1.0, 0, 0]], 2, 4.0, 1.0, 0.0), "bin_width"),
        (lambda: pair_correlation([0], [1], [[1.0, 0, 0]], 2, 4.0, 0.05, 0.1), "r_max"),
        (lambda: pair_correlation([0], [1], [[1.0, 0, 0]], 0, 4.0, 1.0, 0.1), "n_particles"),
        (lambda: pair_correlation([0], [1], [[1.0, 0]], 2, 4.0, 1.0, 0.1), "rij"),
        (lambda: pair_correlation([0], [1], [[1.0, 0, 0]], 2, [4.0, 4.0], 1.0, 0.1), "box"),
        (
            lambda: partial_pair_correlation([0], [1], [[1, 0, 0]], [0, 0], 4.0, 1.0, 0.1, 0, 1),
            "species",
        ),
        (lambda: peak_positions([0.0, 0.1, 0.3], [1.0, 2.0, 1.0]), "uniformly"),
        (lambda: peak_positions([0.0, 0.1], [1.0]), "shape"),
        (lambda: peak_positions([0.0, 0.1, 0.2], [1, 2, 1], smoothing=-1.0), "smoothing"),
        (lambda: peak_positions([0.0, 0.1, 0.2], [1, 2, 1], n_peaks=0), "n_peaks"),
        (lambda: cumulative_coordination([0.1], [1.0], 1.0), "r must"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(call, name):
    with pytest.raises(ValueError, match=name):
        call()
