"""The robustness statistics: per-point means and the per-protocol verdict lines."""

from __future__ import annotations

import numpy as np
import xarray as xr

from loosejam.analysis.robustness import PAPER_DELTA, summarise, summary_lines


def _dataset(phi: np.ndarray, status: np.ndarray, protocols: list[str]) -> xr.Dataset:
    ds = xr.Dataset(coords={"protocol": np.array(protocols, dtype=object)})
    for name, values in summarise(phi, status).items():
        ds[name] = (("point", "protocol"), values)
    return ds


def test_mean_and_scatter_leave_out_failed_packings():
    phi = np.array([[[0.640, 0.642, 0.700]], [[0.641, 0.643, 0.500]]])
    status = np.array([[[0, 0, 1]], [[0, 0, 0]]])
    out = summarise(phi, status)
    np.testing.assert_allclose(out["phi_j_mean"][0, 0], 0.641, rtol=1e-12)
    np.testing.assert_allclose(out["phi_j_mean"][1, 0], (0.641 + 0.643 + 0.5) / 3)
    np.testing.assert_allclose(out["phi_j_sd"][0, 0], np.std([0.640, 0.642], ddof=1))
    # paired by seed: seed 3 has no ok mono packing, so Delta uses seeds 1-2 only
    np.testing.assert_allclose(out["delta"][1, 0], 1e-3 / 0.641, rtol=1e-12)
    assert out["n_ok"].tolist() == [[2], [3]]


def test_summary_counts_only_differences_beyond_two_standard_errors():
    rng = np.random.default_rng(4)
    mono = 0.640 + 2e-4 * rng.standard_normal(10)
    # protocol a: one point 3e-3 looser than mono (resolved), one at zero (not);
    # protocol b: one point denser by 3e-3 (resolved the other way)
    noise = 1e-4 * rng.standard_normal((2, 2, 10))
    phi = np.stack([np.stack([mono, mono]),
                    np.stack([mono * (1 - 3e-3), mono * (1 + 3e-3)]) + noise[0],
                    np.stack([mono, mono]) + noise[1]])
    ds = _dataset(phi, np.zeros(phi.shape, dtype=int), ["a", "b"])
    a, b = summary_lines(ds)
    assert a.startswith("a: 10 seeds per point ok; Delta < -2 SE at 1 and > +2 SE at 0 of 2")
    assert b.startswith("b: 10 seeds per point ok; Delta < -2 SE at 0 and > +2 SE at 1 of 2")
    sigma = ds["paper_depth_sigma"].values[1:, 1]
    assert f"{sigma.min():.1f} to {sigma.max():.1f} SE" in b
    assert f"paper's {PAPER_DELTA:g}" in a


def test_summary_reads_na_without_two_paired_seeds():
    phi = np.full((2, 1, 2), 0.64)
    ds = _dataset(phi, np.array([[[0, 1]], [[0, 1]]]), ["x"])
    (line,) = summary_lines(ds)
    assert "lies n/a SE" in line and "s.d. n/a" in line
