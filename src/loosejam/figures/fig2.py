"""Figure 2 of the paper: the pair correlation p(r) (Eq. 14) at R_r = 0.85 across X_s.

One panel per configured X_s (config ``simulation.save_positions``): p(r) against
r/d_l, averaged over the seeds' packings, with the peak positions of the paper's
three neighbour layers written on: the contact peak, both sub-peaks of the split
second layer (near sqrt(3) and 2 d_l, each labelled in every panel where it is a
maximum) and the third layer; the last panel is the third peak's position against
X_s with the paper's 2.56 d_l and 2.65 d_l as reference lines.

Data and drawing are separate: ``pair_correlation_panels`` turns packing datasets
into one Dataset (p(r) per panel and its peaks) with the package's analysis
(``loosejam.analysis.pair_correlation_of_positions``, pairs from the engine's cell
list); ``figure_2`` draws that Dataset. Lengths: r in units of the large diameter
d_l of each packing (the jamming protocol rescales all diameters, so d_l is the
packing's largest diameter, not 1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..analysis import pair_correlation_of_positions, peak_positions
from .style import COLUMN_WIDTH, FULL_WIDTH, LABELS, OKABE_ITO, PALETTE, house_style

#: r/d_l windows of the peaks labelled and the smoothing used in each (d_l): the
#: contact peak is a near-delta at sigma_ij (no smoothing); the outer layers are broad
#: and noisy at small N. The second layer is split (jammed packings: sub-peaks at
#: sqrt(3) and 2 sigma), and its two sub-peaks have windows of their own, cut at
#: 1.85 d_l, so that every panel labels the same two features (one window for the
#: whole layer labelled whichever sub-peak happened to be higher). In each window the
#: highest maximum is the peak.
SHELLS = ((0.7, 1.3, 0.0), (1.5, 1.85, 0.03), (1.85, 2.25, 0.03), (2.3, 3.05, 0.05))
#: the names of the SHELLS windows (the ``shell`` coordinate of the panels' Dataset).
SHELL_NAMES = ("contact", "second_sqrt3", "second_2", "third")
#: the paper's third-peak positions (d_l): 2.65 (large spheres dominate the third
#: layer) and 2.56 (small spheres in it).
PAPER_THIRD_PEAK = (2.56, 2.65)


def seed_averaged_pair_correlation(packings: Sequence[xr.Dataset], r_max: float,
                                   bin_width: float) -> tuple[np.ndarray, np.ndarray]:
    """p(r) of Eq. (14) pooled over packings, ``(r, g)`` with r in units of d_l.

    Each packing is scaled to its own d_l = max(diameters); g is the pair-count
    weighted mean sum_s w_s g_s / sum_s w_s with w_s = N_s^2/V_s (the pooled histogram
    divided by the pooled ideal-gas count). Raises ValueError for no packings or an
    r_max beyond half the shortest scaled box edge.
    """
    if not packings:
        raise ValueError("packings must hold at least one packing dataset")
    total, weight, r = None, 0.0, None
    for ds in packings:
        d_l = float(ds.diameters.max())
        box = ds.box.values / d_l
        r, g = pair_correlation_of_positions(ds.positions.values / d_l, box, r_max, bin_width)
        w = ds.sizes["particle"] ** 2 / float(np.prod(box))
        total = w * g if total is None else total + w * g
        weight += w
    return r, total / weight


def largest_r_max(packings: Sequence[xr.Dataset], r_max: float) -> float:
    """min(r_max, half the shortest box edge in units of d_l over the packings)."""
    half = [0.5 * float(ds.box.min()) / float(ds.diameters.max()) for ds in packings]
    return float(min([r_max, *half]))


def shell_peaks(r, g, shells=SHELLS, min_prominence: float = 0.02) -> np.ndarray:
    """Position of the highest maximum of p(r) in each shell window (d_l), NaN if none.

    Peaks come from ``loosejam.analysis.peak_positions`` (parabolic refinement) on
    the part of (r, g) inside the window, smoothed as the window says.
    """
    r, g = np.asarray(r, float), np.asarray(g, float)
    out = np.full(len(shells), np.nan)
    for k, (lo, hi, smoothing) in enumerate(shells):
        inside = (r >= lo) & (r <= hi)
        if inside.sum() < 5:
            continue
        found = peak_positions(r[inside], g[inside], n_peaks=20, smoothing=smoothing,
                               min_prominence=min_prominence)
        found = found[np.isfinite(found)]
        if found.size:
            out[k] = found[np.argmax(np.interp(found, r[inside], g[inside]))]
    return out


def pair_correlation_panels(
    panels: Sequence[tuple[float, float]],
    packings: Mapping[tuple[float, float], Sequence[xr.Dataset]],
    r_max: float = 3.2,
    bin_width: float = 0.02,
) -> xr.Dataset:
    """Seed-averaged p(r) and its three shell peaks for each Figure 2 panel.

    ``panels``: (R_r, X_s) of each panel in order; ``packings``: panel -> the packing
    datasets (with ``positions``, ``diameters``, ``box``) of its seeds; a panel without
    packings is NaN. ``r_max`` is lowered to half the shortest box edge (d_l) if
    needed. Returns a Dataset with ``p`` (panel, r), ``peak`` (panel, shell),
    ``n_packings`` (panel) and coordinates ``Rr``, ``Xs`` on panel, ``shell`` =
    ``SHELL_NAMES``.
    """
    if not panels:
        raise ValueError("panels must name at least one (R_r, X_s)")
    available = [ds for key in panels for ds in packings.get(tuple(key), ())]
    r_max = largest_r_max(available, r_max) if available else r_max
    r = None
    curves, peaks, counts = [], [], []
    for key in panels:
        group = list(packings.get(tuple(key), ()))
        counts.append(len(group))
        if group:
            r, g = seed_averaged_pair_correlation(group, r_max, bin_width)
            curves.append(g)
            peaks.append(shell_peaks(r, g))
        else:
            curves.append(None)
            peaks.append(np.full(len(SHELLS), np.nan))
    if r is None:
        n_bins = int(np.floor(r_max / bin_width + 1e-9))
        r = bin_width * (np.arange(n_bins) + 0.5)
    curves = [np.full(r.size, np.nan) if c is None else c for c in curves]
    return xr.Dataset(
        {"p": (("panel", "r"), np.array(curves)),
         "peak": (("panel", "shell"), np.array(peaks)),
         "n_packings": ("panel", np.array(counts))},
        coords={"r": r, "shell": list(SHELL_NAMES),
                "Rr": ("panel", [float(k[0]) for k in panels]),
                "Xs": ("panel", [float(k[1]) for k in panels])},
        attrs={"r_max": r_max, "bin_width": bin_width},
    )


def _letter(k: int) -> str:
    return f"({chr(ord('a') + k)})"


def figure_2(data: xr.Dataset):
    """Draw ``pair_correlation_panels``' Dataset: p(r) panels and the third-peak panel.

    Returns the matplotlib Figure.
    """
    n = data.sizes["panel"]
    ncols = min(3, n + 1)
    nrows = int(np.ceil((n + 1) / ncols))
    width = FULL_WIDTH if ncols == 3 else COLUMN_WIDTH
    with house_style():
        fig, axes = plt.subplots(nrows, ncols, figsize=(width, 2.0 * nrows + 0.2),
                                 layout="constrained", squeeze=False)
        flat = axes.ravel()
        r = data.r.values
        finite = data.p.values[np.isfinite(data.p.values)]
        beyond = data.p.values[:, r > 1.3]
        beyond = beyond[np.isfinite(beyond)]
        top = 1.6 * float(beyond.max()) if beyond.size else 3.0
        for k in range(n):
            ax = flat[k]
            panel = data.isel(panel=k)
            g = panel.p.values
            ax.plot(r, g, color=OKABE_ITO["blue"], lw=0.8)
            ax.axhline(1.0, color="0.6", lw=0.5, zorder=0)
            for shell, pos in zip(panel.shell.values, panel.peak.values, strict=True):
                if not np.isfinite(pos):
                    continue
                height = float(np.interp(pos, r, g))
                colour = OKABE_ITO["vermillion"] if shell == "third" else "k"
                if height > 0.85 * top:  # a clipped (contact) peak: label beside it
                    ax.text(pos + 0.06, 0.8 * top, f"{pos:.2f}", ha="left", va="center",
                            fontsize=6, color=colour)
                else:
                    ax.text(pos, height + 0.04 * top, f"{pos:.2f}", ha="center",
                            va="bottom", fontsize=6, color=colour)
            peak = float(np.nanmax(g)) if finite.size and np.isfinite(g).any() else np.nan
            title = (rf"{_letter(k)} $R_r = {float(panel.Rr):g}$, $X_s = {float(panel.Xs):g}$"
                     f", {int(panel.n_packings)} seeds")
            ax.set_title(title, loc="left", fontsize=7)
            if np.isfinite(peak) and peak > top:
                ax.text(0.98, 0.95, f"contact peak {peak:.0f} (clipped)", transform=ax.transAxes,
                        ha="right", va="top", fontsize=5.5, color="0.3")
            ax.set_xlim(0.0, float(data.attrs["r_max"]))
            ax.set_ylim(0.0, top)
            ax.set_xlabel(LABELS["r"])
            ax.set_ylabel(LABELS["p"])
        ax = flat[n]
        xs, third = data.Xs.values, data.peak.sel(shell="third").values
        order = np.argsort(xs)
        ax.plot(xs[order], third[order], "o-", color=OKABE_ITO["vermillion"], mfc="white",
                label="DEM, third peak")
        for value, style in zip(PAPER_THIRD_PEAK, ("--", ":"), strict=True):
            ax.axhline(value, color=PALETTE[-1], ls=style, lw=0.8,
                       label=rf"paper ${value}\,d_l$")
        ax.set_xlabel(LABELS["Xs"])
        ax.set_ylabel(r"third peak $r/d_l$")
        ax.set_title(f"{_letter(n)} third-layer peak", loc="left", fontsize=7)
        values = np.concatenate([third[np.isfinite(third)], PAPER_THIRD_PEAK])
        ax.set_ylim(values.min() - 0.08, values.max() + 0.08)
        ax.legend(loc="best", fontsize=6)
        for extra in flat[n + 1:]:
            extra.set_axis_off()
    return fig
