"""Figure 1 of the paper: the relative packing factor Delta (Eq. 13), theory and DEM.

(a) Delta against phi_s = X_s R_r^3/(X_s R_r^3 + X_l) for each simulated R_r < 1:
DEM means with standard-error bars, the theory with the original exponents
(n_l = n_s = 1, dashed) and the fitted ones (solid), the published rules of Santos
et al. (2014, dotted) and Desmond & Weeks (2014, dash-dotted), and an inset on
phi_s -> 0 where the valley would be.

(b) The simulated Delta on the (R_r, X_s) plane (diverging map centred on 0), its
Delta = 0 contour (dotted) where it is resolved, and the theory's (original dashed,
fitted solid) on the fine grid; grid points filled where |Delta| > 2 SE, the Figure 2
points as a dotted circle. X_s on a square-root axis so that the small-X_s corner is
visible. The simulated contour is interpolated linearly between grid points, so
each piece of it lies on a grid edge between two points of opposite sign; it is
drawn only where at least one of the two has |Delta| > 2 SE
(:func:`resolved_zero_lines`): a sign change between two points within their
noise is not a line the data resolve (it closed loops around single noisy cells).

Inputs are the datasets (``phi_rcp.nc``, ``theory.nc``, the valley verdict); every
theory line is read from ``theory.nc``, never recomputed here. Units: all 1.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.lines import Line2D

from .style import (
    COLUMN_WIDTH,
    DIVERGING_CMAP,
    LABELS,
    OKABE_ITO,
    PALETTE,
    house_style,
    symmetric_norm,
)

#: theory closures drawn, with their line styles (paper: dashed (1, 1), solid fitted).
THEORY_LINES = {"original": ("--", r"theory $n_l = n_s = 1$"),
                "fitted": ("-", r"theory fitted $n_l, n_s$")}
RULE_LINES = {"santos_delta_fine": (":", "Santos et al. 2014"),
              "desmond_weeks_delta_fine": ("-.", "Desmond & Weeks 2014")}
XS_TICKS = (0.0, 0.01, 0.05, 0.2, 0.5, 1.0)
XS_MINOR = (0.02, 0.1, 0.3, 0.4, 0.6, 0.7, 0.8, 0.9)


def _theory_label(theory: xr.Dataset, closure: str) -> str:
    label = THEORY_LINES[closure][1]
    if closure == "fitted" and "n_l" in theory:
        n_l, n_s = (float(theory[k].sel(closure=closure)) for k in ("n_l", "n_s"))
        return rf"theory $n_l = {n_l:.2f}$, $n_s = {n_s:.2f}$"
    return label


def simulated_size_ratios(phi_rcp: xr.Dataset) -> list[float]:
    """The simulated R_r < 1 (R_r = 1 is the mono packing, Delta = 0 by definition)."""
    return [float(r) for r in phi_rcp.Rr.values if r < 1.0]


def _theory_curves(theory: xr.Dataset, size_ratio: float):
    """(phi_s, {name: Delta}) on the fine grid at the fine R_r nearest ``size_ratio``."""
    row = theory.sel(Rr_fine=size_ratio, method="nearest")
    curves = {}
    for closure in THEORY_LINES:
        if closure in theory.closure.values:
            curves[closure] = row.delta_fine.sel(closure=closure).values
    for name in RULE_LINES:
        if name in theory:
            curves[name] = row[name].values
    return row.phi_s_fine.values, curves, float(row.Rr_fine)


def figure_1a(phi_rcp: xr.Dataset, theory: xr.Dataset, inset_phi_s: float = 0.1):
    """Delta vs phi_s: DEM (mean +- SE), theory (original dashed, fitted solid), rules.

    Returns the matplotlib Figure. ``inset_phi_s``: upper phi_s of the inset (> 0).
    Raises ValueError if ``inset_phi_s`` is not in (0, 1].
    """
    if not 0.0 < inset_phi_s <= 1.0:
        raise ValueError(f"inset_phi_s must be in (0, 1], got {inset_phi_s!r}")
    with house_style():
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 3.5), layout="constrained")
        # The curves are lowered into the bottom half (see the y limits below) so that
        # the inset sits above them and hides no data.
        inset = ax.inset_axes([0.53, 0.58, 0.44, 0.34])
        size_ratios = simulated_size_ratios(phi_rcp)
        inset_values = []
        for k, rr in enumerate(size_ratios):
            colour = PALETTE[k % len(PALETTE)]
            x_fine, curves, _ = _theory_curves(theory, rr)
            zoom = x_fine <= inset_phi_s
            for name, y in curves.items():
                if name in THEORY_LINES:
                    style, width, alpha = THEORY_LINES[name][0], 1.0, 1.0
                    inset_values.append(y[zoom])
                else:
                    style, width, alpha = RULE_LINES[name][0], 0.6, 0.7
                for target in (ax, inset):
                    target.plot(x_fine, y, style, color=colour, lw=width, alpha=alpha)
            sim = phi_rcp.sel(Rr=rr)
            x, y, err = (sim[v].values for v in ("phi_s", "delta", "delta_err"))
            good = np.isfinite(y)
            for target in (ax, inset):
                target.errorbar(x[good], y[good], yerr=np.nan_to_num(err[good]), fmt="o",
                                color=colour, mfc="white", mew=0.9, ms=3.5, capsize=1.5,
                                elinewidth=0.7, zorder=3)
            inset_values.append(y[good & (x <= inset_phi_s)])
        ax.axhline(0.0, color=OKABE_ITO["black"], lw=0.5, zorder=0)
        inset.axhline(0.0, color=OKABE_ITO["black"], lw=0.5, zorder=0)
        ax.set_xlim(0.0, 1.0)
        ax.set_xlabel(LABELS["phi_s"])
        ax.set_ylabel(LABELS["delta"])
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        inset.set_xlim(0.0, inset_phi_s)
        values = np.concatenate(inset_values) if inset_values else np.zeros(1)
        values = values[np.isfinite(values)]
        if values.size:
            lo, hi = float(values.min()), float(values.max())
            pad = 0.1 * max(hi - lo, 1e-5)
            inset.set_ylim(min(lo, 0.0) - pad, hi + pad)
        inset.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        inset.tick_params(labelsize=5.5, length=2)
        inset.yaxis.get_offset_text().set_fontsize(5.5)
        inset.set_title(rf"$\phi_s \leq {inset_phi_s:g}$", fontsize=6, pad=2)
        colour_handles = [
            Line2D([], [], color=PALETTE[k % len(PALETTE)], marker="o", mfc="white", lw=1.0,
                   label=rf"$R_r = {rr:g}$")
            for k, rr in enumerate(size_ratios)
        ]
        style_handles = [Line2D([], [], color="0.3", marker="o", mfc="white", ls="none",
                                label="DEM (mean $\\pm$ SE)")]
        for closure, (style, _) in THEORY_LINES.items():
            if closure in theory.closure.values:
                style_handles.append(Line2D([], [], color="0.3", ls=style,
                                            label=_theory_label(theory, closure)))
        for name, (style, label) in RULE_LINES.items():
            if name in theory:
                style_handles.append(Line2D([], [], color="0.3", ls=style, lw=0.6, label=label))
        ax.legend(handles=colour_handles, loc="upper left", handlelength=1.6,
                  borderaxespad=0.3)
        fig.legend(handles=style_handles, loc="outside lower center", ncols=2,
                   handlelength=2.2, columnspacing=1.0, fontsize=5.5)
        low, top = ax.get_ylim()
        top = max(top, 1e-4)
        ax.set_ylim(low, low + 2.1 * (top - low))
    return fig


def _edges(values, transform=None, inverse=None, low=None, high=None):
    """Cell edges around sorted grid values: midpoints in the transformed space."""
    v = np.asarray(values, dtype=float)
    t = transform(v) if transform else v
    half = np.diff(t) / 2.0 if t.size > 1 else np.array([0.05])
    edges = np.concatenate([[t[0] - half[0]], t[:-1] + half[: t.size - 1], [t[-1] + half[-1]]])
    if low is not None:
        edges = np.maximum(edges, low)
    if high is not None:
        edges = np.minimum(edges, high)
    return inverse(edges) if inverse else edges


def _sqrt(x):
    return np.sqrt(np.clip(x, 0.0, None))


def _square(x):
    return np.square(x)


def _zero_contour(ax, x, y, z, **style):
    """Delta = 0 contour of z(y, x), drawn only where z changes sign (else None)."""
    z = np.asarray(z, dtype=float)
    finite = z[np.isfinite(z)]
    if z.shape[0] < 2 or z.shape[1] < 2 or finite.size == 0:
        return None
    if not (finite.min() < 0.0 < finite.max()):
        return None
    return ax.contour(x, y, np.ma.masked_invalid(z), levels=[0.0], **style)


def _crossed_edges(vertex, xs, rr, z, tol):
    """The grid edges (node pairs, (a, b) indices into (rr, xs)) that a contour vertex
    lies on and across which z changes sign. A crossing close to a node lies on
    several edges within ``tol``; the sign change picks the one that was crossed."""
    x, y = vertex
    edges = []
    for a in np.flatnonzero(np.abs(rr - y) <= tol[1]):
        for b in range(xs.size - 1):
            if xs[b] - tol[0] <= x <= xs[b + 1] + tol[0]:
                edges.append(((int(a), b), (int(a), b + 1)))
    for b in np.flatnonzero(np.abs(xs - x) <= tol[0]):
        for a in range(rr.size - 1):
            if rr[a] - tol[1] <= y <= rr[a + 1] + tol[1]:
                edges.append(((a, int(b)), (a + 1, int(b))))
    return [e for e in edges if (z[e[0]] < 0.0) != (z[e[1]] < 0.0)]


def resolved_zero_lines(xs, rr, z, significant) -> list[np.ndarray]:
    """Pieces of the Delta = 0 contour of z(rr, xs) that the data resolve.

    The contour (marching squares, linear interpolation between grid points, as
    ``matplotlib.axes.Axes.contour``) puts every vertex on a grid edge between two
    points of opposite sign. A vertex is resolved when at least one of those two
    points is ``significant`` (|Delta| > 2 SE); a segment is kept when both its ends
    are. Returns the kept polylines, each an (n, 2) array of (X_s, R_r), n >= 2; empty
    when z has no sign change or none is resolved. ``xs``, ``rr``: ascending grid
    coordinates; ``z``, ``significant``: shape (len(rr), len(xs)). Raises ValueError
    on mismatched shapes.
    """
    xs, rr = np.asarray(xs, dtype=float), np.asarray(rr, dtype=float)
    z = np.asarray(z, dtype=float)
    significant = np.asarray(significant, dtype=bool)
    if z.shape != (rr.size, xs.size) or significant.shape != z.shape:
        raise ValueError(f"z and significant must have shape {(rr.size, xs.size)}, "
                         f"got {z.shape} and {significant.shape}")
    finite = z[np.isfinite(z)]
    if z.shape[0] < 2 or z.shape[1] < 2 or not (finite.min() < 0.0 < finite.max()
                                                if finite.size else False):
        return []
    fig = plt.figure()
    try:
        paths = fig.add_subplot().contour(xs, rr, np.ma.masked_invalid(z), levels=[0.0])
        paths = paths.get_paths()
    finally:
        plt.close(fig)
    tol = (1e-9 * max(float(np.ptp(xs)), 1.0), 1e-9 * max(float(np.ptp(rr)), 1.0))
    lines: list[np.ndarray] = []
    for path in paths:
        if path.codes is None:
            pieces = [path.vertices]
        else:  # a MOVETO starts each line; CLOSEPOLY repeats its first vertex
            starts = np.flatnonzero(path.codes == path.MOVETO)
            pieces = np.split(path.vertices, starts[1:])
        for vertices in pieces:
            ok = []
            for vertex in vertices:
                edges = _crossed_edges(vertex, xs, rr, z, tol)
                ok.append(any(significant[n] for edge in edges for n in edge))
            run: list[np.ndarray] = []
            for k in range(len(vertices)):
                if ok[k]:
                    run.append(vertices[k])
                    continue
                if len(run) >= 2:
                    lines.append(np.array(run))
                run = []
            if len(run) >= 2:
                lines.append(np.array(run))
    return lines


def _interior(x, y, z):
    """Drop the mono edges of the theory grid (X_s = 0, X_s = 1, R_r = 1): Delta is 0
    there up to round-off, whose sign would draw contours along the axes."""
    x, y = np.asarray(x), np.asarray(y)
    keep_x = (x > 0.0) & (x < 1.0)
    keep_y = y < 1.0
    return x[keep_x], y[keep_y], np.asarray(z)[np.ix_(keep_y, keep_x)]


def figure_1b(
    phi_rcp: xr.Dataset,
    theory: xr.Dataset,
    verdict: xr.Dataset,
    figure2_points: Sequence[tuple[float, float]] = (),
):
    """Simulated Delta on (R_r, X_s) with the Delta = 0 contours of DEM and theory.

    ``verdict``: ``loosejam.analysis.valley_verdict(phi_rcp)`` (its ``significant`` and
    ``is_mono`` mark the grid points). ``figure2_points``: (R_r, X_s) of Figure 2's
    panels, drawn as a dotted circle. Returns the matplotlib Figure.
    """
    with house_style():
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.8), layout="constrained")
        rr = phi_rcp.Rr.values.astype(float)
        xs = phi_rcp.Xs.values.astype(float)
        delta = phi_rcp.delta.transpose("Rr", "Xs").values
        norm = symmetric_norm(delta)
        x_edges = _edges(xs, _sqrt, _square, low=0.0, high=1.0)
        y_edges = _edges(rr)
        mesh = ax.pcolormesh(x_edges, y_edges, np.ma.masked_invalid(delta),
                             cmap=DIVERGING_CMAP, norm=norm, shading="flat", rasterized=True)
        bar = fig.colorbar(mesh, ax=ax, pad=0.02, fraction=0.06)
        bar.set_label(LABELS["delta"] + " (DEM)")
        bar.formatter.set_powerlimits((-2, 2))
        bar.ax.tick_params(labelsize=6)
        bar.ax.yaxis.get_offset_text().set_fontsize(6)
        handles = []
        # Mono-equivalent points are Delta = 0 exactly; counted as just outside the
        # valley, the contour closes along the axes around a valley that touches them.
        outside = np.where(verdict.is_mono.transpose("Rr", "Xs").values,
                           1e-9 * norm.vmax, delta)
        resolved = resolved_zero_lines(xs, rr, outside,
                                       verdict.significant.transpose("Rr", "Xs").values)
        for line in resolved:
            ax.plot(line[:, 0], line[:, 1], color=OKABE_ITO["black"], ls=":", lw=1.2)
        handles.append(Line2D([], [], color="k", ls=":", lw=1.2,
                              label=r"$\Delta = 0$ DEM" + (r" (beside $|\Delta| > 2$ SE)"
                                                           if resolved else " (not resolved)")))
        for closure, (style, _) in THEORY_LINES.items():
            if closure not in theory.closure.values:
                continue
            z = theory.delta_fine.sel(closure=closure).transpose("Rr_fine", "Xs_fine").values
            drawn = _zero_contour(ax, *_interior(theory.Xs_fine.values, theory.Rr_fine.values, z),
                                  colors=OKABE_ITO["black"], linestyles=style, linewidths=1.0)
            label = r"$\Delta = 0$ " + _theory_label(theory, closure)
            handles.append(Line2D([], [], color="k", ls=style, lw=1.0,
                                  label=label + ("" if drawn else " (none)")))
        binary = ~verdict.is_mono.values
        sig = verdict.significant.values
        grid_x, grid_y = np.meshgrid(xs, rr)
        kw = {"s": 12, "linewidths": 0.7, "zorder": 4, "clip_on": False}
        ax.scatter(grid_x[binary & ~sig], grid_y[binary & ~sig], facecolors="white",
                   edgecolors="k", **kw)
        ax.scatter(grid_x[binary & sig], grid_y[binary & sig], facecolors="k",
                   edgecolors="k", **kw)
        ax.scatter(grid_x[~binary], grid_y[~binary], marker="+", color="0.35", s=10,
                   linewidths=0.6, zorder=4, clip_on=False)
        handles += [
            Line2D([], [], ls="none", marker="o", mfc="white", mec="k", ms=3.5,
                   label=r"DEM point, $|\Delta| \leq 2$ SE"),
            Line2D([], [], ls="none", marker="o", mfc="k", mec="k", ms=3.5,
                   label=r"DEM point, $|\Delta| > 2$ SE"),
            Line2D([], [], ls="none", marker="+", color="0.35", ms=3.5,
                   label="mono-equivalent"),
        ]
        if len(figure2_points):
            pts = np.asarray(figure2_points, dtype=float).reshape(-1, 2)
            ax.scatter(pts[:, 1], pts[:, 0], s=70, facecolors="none",
                       edgecolors=OKABE_ITO["orange"], linewidths=1.1, zorder=5, clip_on=False)
            ax.scatter(pts[:, 1], pts[:, 0], s=4, color=OKABE_ITO["orange"], zorder=5,
                       clip_on=False)
            handles.append(Line2D([], [], ls="none", marker="o", mfc="none", ms=6.5,
                                  mec=OKABE_ITO["orange"], mew=1.1, label="Figure 2 panels"))
        ax.set_xscale("function", functions=(_sqrt, _square))
        ax.set_xticks(XS_TICKS, [f"{t:g}" for t in XS_TICKS])
        ax.set_xticks(XS_MINOR, minor=True)
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(y_edges[0], 1.0)
        ax.set_xlabel(LABELS["Xs"] + r"  (square-root axis)")
        ax.set_ylabel(LABELS["Rr"])
        fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=5.5,
                   handlelength=2.0, columnspacing=1.0)
    return fig
