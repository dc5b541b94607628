"""The robustness study as a table: ``robustness.csv``, one row per (point, protocol).

Columns: size_ratio, x_small, protocol, n_ok, phi_j_mean, phi_j_sd, delta, delta_err,
paper_depth_sigma, crystal_fraction_max, max_overlap_max, all read from
``results/robustness.nc`` (``loosejam.analysis.robustness``; Delta relative to the mono
point under the same protocol, its SE paired by seed). The two ``_max`` columns are the
largest value over the point's packings with status ok (max_overlap: h = 1 - r/sigma_ij).
Provenance and the dataset's ``summary`` attribute (one verdict line per protocol) go
into ``#`` lines above the header (``pandas.read_csv(comment="#")``). Fixed number
format: byte-stable reruns.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from .style import made_by_line, provenance_from_attrs, write_text_lines

COLUMNS = ("size_ratio", "x_small", "protocol", "n_ok", "phi_j_mean", "phi_j_sd", "delta",
           "delta_err", "paper_depth_sigma", "crystal_fraction_max", "max_overlap_max")


def _number(value: float) -> str:
    return "nan" if not np.isfinite(value) else f"{value:.6e}"


def _largest_ok(ds: xr.Dataset, name: str, k: int, q: int) -> float:
    values = ds[name].values[k, q][ds["status"].values[k, q] == 0]
    values = values[np.isfinite(values)]
    return float(values.max()) if values.size else float("nan")


def robustness_rows(ds: xr.Dataset) -> list[list[str]]:
    """The table's rows as strings: points in the dataset's order (mono first), the
    protocols of each point in theirs. Raises KeyError if a column's variable is missing.
    """
    rows = []
    for k in range(ds.sizes["point"]):
        for q, protocol in enumerate(ds["protocol"].values):
            rows.append([
                f"{float(ds['size_ratio'][k]):g}", f"{float(ds['x_small'][k]):g}",
                str(protocol), str(int(ds["n_ok"].values[k, q])),
                *(_number(float(ds[name].values[k, q])) for name in
                  ("phi_j_mean", "phi_j_sd", "delta", "delta_err", "paper_depth_sigma")),
                _number(_largest_ok(ds, "crystal_fraction", k, q)),
                _number(_largest_ok(ds, "max_overlap", k, q)),
            ])
    return rows


def write_robustness_csv(ds: xr.Dataset, path: str | Path,
                         provenance: Mapping[str, str] | None = None) -> Path:
    """Write the table of a robustness dataset to ``path`` atomically; returns the path.

    ``provenance``: git_commit and config_sha256 (default: from ``ds.attrs``, as the
    figure's). Raises KeyError as :func:`robustness_rows`.
    """
    provenance = provenance_from_attrs(ds.attrs) if provenance is None else provenance
    lines = ["# loosejam robustness study: Delta = (mean phi_J - mono mean)/mono mean per "
             "point under the same protocol; delta_err = SE paired by seed; "
             "paper_depth_sigma = (delta - paper)/delta_err",
             made_by_line(provenance),
             f"# config_sha256: {provenance.get('config_sha256', 'none')}",
             f"# n_particles: {ds.attrs.get('n_particles', 'unknown')}"]
    lines += [f"# {line}" for line in str(ds.attrs.get("summary", "")).splitlines()]
    lines.append(f"# paper: Delta = {float(ds.attrs.get('paper_delta', -1.7e-3)):g} with "
                 f"per-point s.d. {float(ds.attrs.get('paper_sd', 1.3e-4)):g} (5 seeds)")
    lines.append(",".join(COLUMNS))
    lines += [",".join(row) for row in robustness_rows(ds)]
    return write_text_lines(path, lines)


def make_robustness_table(path: str | Path, out: str | Path) -> Path:
    """Write ``out`` (robustness.csv) from the dataset file ``path``."""
    with xr.open_dataset(path) as f:
        ds = f.load()
    return write_robustness_csv(ds, out)
