"""What the theory's Delta = 0 contour costs: its error against grid resolution.

Figure 1b draws the valley's edge, the line X_s*(R_r) where Delta changes sign from
negative (the valley, at small X_s) to positive, by interpolating Delta on a grid.
``valley_boundary`` does what the contour does, linearly along X_s on each R_r row;
``contour_cost`` compares it with the exact root (Brent on the theory itself, inside
the grid's own sign-change bracket, so the exact root always exists) on n x n grids
of the fine-grid layout (R_r linear, X_s log-spaced), and times the grid solve.
Units: dimensionless; times in wall-clock seconds of one thread.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
from scipy.optimize import brentq

from .closures import Closure
from .grid import fine_axes
from .zaccone import PHI_CP_DEFAULT, Z_TARGET_DEFAULT, relative_excess


def valley_boundary(x_small, delta) -> tuple[np.ndarray, np.ndarray]:
    """First - to + sign change of each row of ``delta`` along ``x_small``.

    ``delta``: shape (n_rows, len(x_small)); the mono ends X_s = 0 and X_s = 1
    (Delta = 0 exactly there) are not edges and are skipped.
    Returns (x_star, bracket): the linearly interpolated X_s* per row (NaN where the
    row has no such change) and the index k of the bracket [x_k, x_k+1] (-1 if none).
    Raises ValueError for mismatched shapes.
    """
    x = np.asarray(x_small, dtype=float)
    d = np.asarray(delta, dtype=float)
    if d.ndim != 2 or d.shape[1] != x.size:
        raise ValueError(f"delta shape {d.shape} does not match {x.size} x_small values")
    x_star = np.full(d.shape[0], np.nan)
    bracket = np.full(d.shape[0], -1, dtype=int)
    for row in range(d.shape[0]):
        for k in range(x.size - 1):
            if x[k] <= 0.0 or x[k + 1] >= 1.0:
                continue
            if d[row, k] < 0.0 <= d[row, k + 1]:
                t = d[row, k] / (d[row, k] - d[row, k + 1])
                x_star[row] = x[k] + t * (x[k + 1] - x[k])
                bracket[row] = k
                break
    return x_star, bracket


def _exact_edges(closure, size_ratio, x_small_min, z_target, phi_cp, n_scan):
    """X_s* per R_r from a dense scan of the same layout, refined by Brent (1 if none)."""
    x_scan = fine_axes(3, n_scan, 0.5, x_small_min)[1]
    rr, xs = np.meshgrid(size_ratio, x_scan, indexing="ij")
    _, bracket = valley_boundary(x_scan, relative_excess(closure, rr, xs, z_target, phi_cp))
    exact = np.ones(len(size_ratio))
    for row, k in enumerate(bracket):
        if k < 0:
            continue

        def f(x, r=size_ratio[row]):
            return float(relative_excess(closure, r, x, z_target, phi_cp))

        lo, hi = x_scan[k], x_scan[k + 1]
        exact[row] = lo if f(lo) == 0.0 else brentq(f, lo, hi, xtol=1e-14, rtol=1e-12)
    return exact


def contour_cost(
    closure: Closure, resolutions: Sequence[int], size_ratio_min: float = 0.5,
    x_small_min: float = 1e-4, z_target: float = Z_TARGET_DEFAULT,
    phi_cp: float = PHI_CP_DEFAULT, repeats: int = 3, n_scan: int = 4001,
) -> dict[str, np.ndarray]:
    """Error of the interpolated Delta = 0 line and solve time per n x n grid.

    The error is compared on the R_r rows (< 1) of the coarsest grid, which every
    grid contains, so that only the resolution changes. A row without a valley edge
    (Delta < 0 up to the mono end X_s = 1) has X_s* = 1, so a grid that misses an
    edge, or invents one, counts the full distance. The exact edge comes from an
    ``n_scan``-point scan of X_s refined by Brent's method to 1e-14.

    Returns arrays over ``resolutions``: ``max_error`` (largest |X_s*_grid -
    X_s*_exact| over those rows), ``rows`` (how many rows), ``solve_seconds`` (median
    of ``repeats`` solves of the whole n x n grid). Raises ValueError for a resolution
    below 3, resolutions whose n - 1 is not a multiple of the coarsest one's, or
    ``repeats`` < 1.
    """
    if repeats < 1:
        raise ValueError(f"repeats={repeats!r}: need at least one timing")
    coarsest = min(int(n) for n in resolutions)
    if coarsest < 3 or any((int(n) - 1) % (coarsest - 1) for n in resolutions):
        raise ValueError(f"resolutions {list(resolutions)}: each n - 1 must be a multiple "
                         f"of the coarsest n - 1 (and n >= 3), e.g. 11, 21, 41, 81")
    common = fine_axes(coarsest, 3, size_ratio_min, x_small_min)[0]
    common = common[common < 1.0]
    exact = _exact_edges(closure, common, x_small_min, z_target, phi_cp, n_scan)
    out = {name: np.full(len(resolutions), np.nan) for name in
           ("max_error", "rows", "solve_seconds")}
    for i, n in enumerate(resolutions):
        size_ratio, x_small = fine_axes(int(n), int(n), size_ratio_min, x_small_min)
        rr, xs = np.meshgrid(size_ratio, x_small, indexing="ij")
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            delta = relative_excess(closure, rr, xs, z_target, phi_cp)
            times.append(time.perf_counter() - start)
        rows = [int(np.argmin(abs(size_ratio - r))) for r in common]
        x_star, _ = valley_boundary(x_small, delta[rows])
        x_star = np.where(np.isnan(x_star), 1.0, x_star)
        out["rows"][i] = len(rows)
        out["max_error"][i] = float(np.max(abs(x_star - exact)))
        out["solve_seconds"][i] = float(np.median(times))
    return out
