"""Everything the ``figures`` rule makes, from the datasets it is given.

``make_figures`` opens ``phi_rcp.nc``, ``theory.nc``, ``valley.nc`` (the verdict, from
the workflow's ``valley`` step) and ``pair_correlation.nc`` (Figure 2's p(r) and peaks,
from its ``pair_correlation`` step) and writes fig1a/fig1b/fig2 (.pdf and .png) and
valley.csv under one output folder. Nothing is computed here but the drawing.
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from .fig1 import figure_1a, figure_1b
from .fig2 import figure_2
from .style import provenance_from_attrs, save
from .valley_table import write_valley_csv


def _load(path: str | Path) -> xr.Dataset:
    with xr.open_dataset(path) as f:
        return f.load()


def make_figures(
    phi_rcp_path: str | Path,
    theory_path: str | Path,
    valley_path: str | Path,
    pair_correlation_path: str | Path,
    out_dir: str | Path,
) -> list[Path]:
    """Write fig1a, fig1b, fig2 (.pdf, .png) and valley.csv into ``out_dir``.

    ``valley_path``: ``loosejam.analysis.valley_dataset`` as written by
    ``loosejam.workflow.write_valley`` (its ``summary`` attribute heads valley.csv);
    ``pair_correlation_path``: ``loosejam.analysis.pair_correlation_panels`` as written
    by ``loosejam.workflow.write_pair_correlation`` (its panels are Figure 1b's orange
    circles). Provenance of every file: the attributes of ``phi_rcp.nc``. Returns the
    written paths. Raises ValueError if phi_rcp.nc lacks the provenance attributes.
    """
    out = Path(out_dir)
    phi_rcp, theory = _load(phi_rcp_path), _load(theory_path)
    verdict, pair_correlation = _load(valley_path), _load(pair_correlation_path)
    provenance = provenance_from_attrs(phi_rcp.attrs)
    written = [write_valley_csv(verdict, out / "valley.csv", provenance,
                                str(verdict.attrs.get("summary", "")))]
    points = [(float(rr), float(xs)) for rr, xs in zip(pair_correlation.Rr.values,
                                                       pair_correlation.Xs.values, strict=True)]
    written += save(figure_1a(phi_rcp, theory), out / "fig1a", provenance)
    written += save(figure_1b(phi_rcp, theory, verdict, points), out / "fig1b", provenance)
    written += save(figure_2(pair_correlation), out / "fig2", provenance)
    return written


def make_accuracy_figure(accuracy_path: str | Path, stem: str | Path) -> list[Path]:
    """Write ``stem``.pdf/.png: the accuracy-cost figure of results/accuracy_cost.nc."""
    from .accuracy import figure_accuracy_cost

    stats = _load(accuracy_path)
    return save(figure_accuracy_cost(stats), stem, provenance_from_attrs(stats.attrs))
