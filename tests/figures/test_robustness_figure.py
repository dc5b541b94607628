"""The robustness figure draws the dataset's numbers and keeps its legend off the data."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from loosejam.analysis.robustness import PAPER_DELTA, PAPER_SD, summarise
from loosejam.figures.robustness import figure_robustness
from loosejam.figures.robustness_table import COLUMNS, write_robustness_csv

PROTOCOLS = ["extrapolate", "paper_z6", "paper_md_z6", "paper_md_knee"]


def robustness_like(seed: int = 0) -> xr.Dataset:
    """A (point, protocol, seed) dataset with the layout of results/robustness.nc."""
    rng = np.random.default_rng(seed)
    shape = (3, len(PROTOCOLS), 5)
    phi = 0.64 + 5e-4 * rng.standard_normal(shape)
    status = np.zeros(shape, dtype=np.int8)
    dims = ("point", "protocol", "seed")
    ds = xr.Dataset(
        {"phi_j": (dims, phi), "status": (dims, status),
         "crystal_fraction": (dims, rng.uniform(0.0, 0.012, shape))},
        coords={"point": np.arange(3), "protocol": np.array(PROTOCOLS, dtype=object),
                "seed": np.arange(1, 6), "size_ratio": ("point", [1.0, 0.9, 0.95]),
                "x_small": ("point", [0.0, 0.1, 0.02])},
    )
    for name, values in summarise(phi, status).items():
        ds[name] = (("point", "protocol"), values)
    ds.attrs.update(paper_delta=PAPER_DELTA, paper_sd=PAPER_SD)
    return ds


def test_error_bars_are_the_datasets_delta_and_standard_error():
    ds = robustness_like()
    fig = figure_robustness(ds)
    ax = fig.axes[0]
    try:
        for q, container in enumerate(ax.containers):
            _, y = container.lines[0].get_data()
            np.testing.assert_allclose(y, ds["delta"].values[1:, q])
            bars = container.lines[2][0].get_segments()
            spans = np.array([seg[1, 1] - seg[0, 1] for seg in bars])
            np.testing.assert_allclose(spans, 2 * ds["delta_err"].values[1:, q], rtol=1e-12)
        assert len(ax.containers) == len(PROTOCOLS)
    finally:
        plt.close(fig)


def test_legend_sits_outside_both_panels_and_names_the_papers_band():
    fig = figure_robustness(robustness_like(1))
    try:
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        assert all(a.get_legend() is None for a in fig.axes)
        (legend,) = fig.legends
        box = legend.get_window_extent(renderer)
        for a in fig.axes:
            assert not box.overlaps(a.get_window_extent(renderer))
        labels = [t.get_text() for t in legend.get_texts()]
        assert labels[:len(PROTOCOLS)] == PROTOCOLS
        assert f"{PAPER_DELTA:g}" in labels[len(PROTOCOLS)]
        assert f"{PAPER_SD:g}" in labels[len(PROTOCOLS)]
    finally:
        plt.close(fig)


def test_table_holds_the_datasets_numbers_per_point_and_protocol(tmp_path):
    ds = robustness_like(2)
    ds["max_overlap"] = (("point", "protocol", "seed"), np.full(ds["phi_j"].shape, 3e-4))
    ds["status"][1, 2, 0] = 1  # a failed packing's crystal fraction is not in the max
    ds["crystal_fraction"][1, 2, 0] = 0.5
    for name, values in summarise(ds["phi_j"].values, ds["status"].values).items():
        ds[name] = (("point", "protocol"), values)
    ds.attrs["summary"] = "extrapolate: line one\npaper_z6: line two"
    path = write_robustness_csv(ds, tmp_path / "robustness.csv",
                                {"git_commit": "abc", "config_sha256": "def"})
    lines = path.read_text().splitlines()
    comments = [line for line in lines if line.startswith("#")]
    assert "# extrapolate: line one" in comments and "# git_commit: abc" in comments
    header, *rows = [line.split(",") for line in lines if not line.startswith("#")]
    assert header == list(COLUMNS)
    assert len(rows) == ds.sizes["point"] * len(PROTOCOLS)
    for row in rows:
        values = dict(zip(header, row, strict=True))
        k = int(np.flatnonzero((ds["size_ratio"].values == float(values["size_ratio"]))
                               & (ds["x_small"].values == float(values["x_small"])))[0])
        q = PROTOCOLS.index(values["protocol"])
        for name in ("delta", "delta_err", "phi_j_sd", "phi_j_mean"):
            expected = ds[name].values[k, q]
            if np.isfinite(expected):
                assert float(values[name]) == pytest.approx(expected, rel=1e-6)
            else:
                assert values[name] == "nan"
        ok = ds["status"].values[k, q] == 0
        assert float(values["crystal_fraction_max"]) == pytest.approx(
            ds["crystal_fraction"].values[k, q][ok].max(), rel=1e-6)
        assert int(values["n_ok"]) == ok.sum()
