"""Everything the ``figures`` rule makes, from the files it is given.

``make_figures`` opens ``phi_rcp.nc``, ``theory.nc`` and the packings with positions,
computes the valley verdict and the Figure 2 pair correlations, and writes
fig1a/fig1b/fig2 (.pdf and .png) and valley.csv under one output folder.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import xarray as xr

from ..analysis import valley_verdict, verdict_summary
from .fig1 import figure_1a, figure_1b
from .fig2 import figure_2, pair_correlation_panels
from .style import provenance_from_attrs, save
from .valley_table import write_valley_csv


def _load_packings(files: Sequence[str | Path]) -> dict[tuple[float, float], list[xr.Dataset]]:
    grouped: dict[tuple[float, float], list[xr.Dataset]] = {}
    for file in sorted(str(f) for f in files):
        with xr.open_dataset(file) as ds:
            if "positions" not in ds:
                continue
            key = (float(ds.Rr[0]), float(ds.Xs[0]))
            grouped.setdefault(key, []).append(ds[["positions", "diameters", "box"]].load())
    return grouped


def make_figures(
    phi_rcp_path: str | Path,
    theory_path: str | Path,
    packing_files: Sequence[str | Path],
    figure2_panels: Sequence[Mapping[str, float]],
    out_dir: str | Path,
    r_max: float = 3.2,
    bin_width: float = 0.02,
) -> list[Path]:
    """Write fig1a, fig1b, fig2 (.pdf, .png) and valley.csv into ``out_dir``.

    ``figure2_panels``: one mapping per panel with ``size_ratio``, ``x_small`` (what
    the panel shows) and ``packing`` = [R_r, X_s] of the simulated (canonical) point
    whose packing files hold it (mono-equivalent points share the mono packings).
    Prints the valley summary to stderr. Returns the written paths.
    """
    out = Path(out_dir)
    with xr.open_dataset(phi_rcp_path) as f:
        phi_rcp = f.load()
    with xr.open_dataset(theory_path) as f:
        theory = f.load()
    provenance = provenance_from_attrs(phi_rcp.attrs)
    verdict = valley_verdict(phi_rcp)
    summary = verdict_summary(verdict)
    print(summary, file=sys.stderr)
    written = [write_valley_csv(verdict, out / "valley.csv", provenance, summary)]
    points = [(float(p["size_ratio"]), float(p["x_small"])) for p in figure2_panels]
    written += save(figure_1a(phi_rcp, theory), out / "fig1a", provenance)
    written += save(figure_1b(phi_rcp, theory, verdict, points), out / "fig1b", provenance)
    simulated = _load_packings(packing_files)
    packings = {(float(p["size_ratio"]), float(p["x_small"])):
                simulated.get(tuple(float(v) for v in p["packing"]), [])
                for p in figure2_panels}
    data = pair_correlation_panels(points, packings, r_max=r_max, bin_width=bin_width)
    for k in range(data.sizes["panel"]):
        peaks = ", ".join(f"{v:.3f}" for v in data.peak.values[k])
        print(f"fig2: R_r = {points[k][0]:g}, X_s = {points[k][1]:g}: "
              f"{int(data.n_packings[k])} packings, peaks at r/d_l = {peaks}", file=sys.stderr)
    written += save(figure_2(data), out / "fig2", provenance)
    return written


def make_accuracy_figure(accuracy_path: str | Path, stem: str | Path) -> list[Path]:
    """Write ``stem``.pdf/.png: the accuracy-cost figure of results/accuracy_cost.nc."""
    from .accuracy import figure_accuracy_cost

    with xr.open_dataset(accuracy_path) as f:
        stats = f.load()
    return save(figure_accuracy_cost(stats), stem, provenance_from_attrs(stats.attrs))
