"""The accuracy-cost figure draws from a synthetic dataset and writes both files."""

from __future__ import annotations

import pytest

from loosejam.analysis.accuracy import accuracy_statistics
from loosejam.figures import figure_accuracy_cost, save

from ..accuracy_data import synthetic_runs


def test_accuracy_figure_has_six_panels_and_saves(tmp_path):
    stats = accuracy_statistics(synthetic_runs(), "extrapolate", 2)
    fig = figure_accuracy_cost(stats)
    assert len(fig.axes) >= 6  # six panels (+ the theory twin axis when present)
    labels = [ax.get_title(loc="left") for ax in fig.axes[:6]]
    assert labels == ["(a)", "(b)", "(c)", "(d)", "(e)", "(f)"]
    # panel (b): each point's fit line names the point it fits (their Omega may agree)
    fits = [t.get_text() for t in fig.axes[1].get_legend().get_texts() if "fit" in t.get_text()]
    assert len(fits) == stats.point.size and fits[0].startswith("mono fit")
    paths = save(fig, tmp_path / "accuracy_cost", {"git_commit": "x", "config_sha256": "y"})
    assert all(p.stat().st_size > 1000 for p in paths)


def test_accuracy_figure_rejects_other_datasets():
    with pytest.raises(KeyError, match="not an accuracy_cost dataset"):
        figure_accuracy_cost(synthetic_runs())
