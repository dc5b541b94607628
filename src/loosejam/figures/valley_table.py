"""The valley verdict as a table: ``valley.csv``, one row per (R_r, X_s) grid point.

Columns: Rr, Xs, phi_s, n_seeds, delta, delta_err, t_stat, p_value, significant
(see ``loosejam.analysis.valley``); provenance (git commit, config hash) and the
summary in ``#`` comment lines above the header (``pandas.read_csv(comment="#")``).
Numbers in a fixed format, so the file is byte-stable across reruns.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from .style import made_by_line, write_text_lines

COLUMNS = ("Rr", "Xs", "phi_s", "n_seeds", "delta", "delta_err", "t_stat", "p_value",
           "significant")


def _number(value: float) -> str:
    return "nan" if not np.isfinite(value) else f"{value:.6e}"


def valley_rows(verdict: xr.Dataset) -> list[list[str]]:
    """The table's rows as strings, in grid order (R_r outer, X_s inner)."""
    rows = []
    for rr in verdict.Rr.values:
        for xs in verdict.Xs.values:
            at = verdict.sel(Rr=rr, Xs=xs)
            rows.append([
                f"{float(rr):g}", f"{float(xs):g}", _number(float(at.phi_s)),
                str(int(at.n_seeds)), _number(float(at.delta)), _number(float(at.delta_err)),
                _number(float(at.t_stat)), _number(float(at.p_value)),
                "true" if bool(at.significant) else "false",
            ])
    return rows


def write_valley_csv(verdict: xr.Dataset, path: str | Path, provenance: Mapping[str, str],
                     summary: str = "") -> Path:
    """Write the verdict table to ``path`` atomically; returns the path."""
    lines = ["# loosejam valley verdict: Delta = (phi_J - phi_J^mono)/phi_J^mono (Eq. 13) "
             "per grid point; SE from the seeds; Welch t-test against the mono packings; "
             "significant = |Delta| > 2 SE",
             made_by_line(provenance),
             f"# config_sha256: {provenance.get('config_sha256', 'none')}"]
    lines += [f"# {line}" for line in summary.splitlines()]
    lines.append(",".join(COLUMNS))
    lines += [",".join(row) for row in valley_rows(verdict)]
    return write_text_lines(path, lines)
