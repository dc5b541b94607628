"""Figure 2 of the paper: the pair correlation p(r) (Eq. 14) at R_r = 0.85 across X_s.

One panel per configured X_s (config ``simulation.save_positions``): p(r) against
r/d_l, averaged over the seeds' packings, with the peak positions of the paper's
three neighbour layers written on: the contact peak, both sub-peaks of the split
second layer (near sqrt(3) and 2 d_l, each labelled in every panel where it is a
maximum) and the third layer; the last panel is the third peak's position against
X_s with the paper's 2.56 d_l and 2.65 d_l as reference lines.

Drawing only: the workflow's ``pair_correlation`` step computes the data
(``loosejam.analysis.pair_correlation_panels``: p(r) per panel and its peaks, pairs
from the engine's cell list) into ``results/pair_correlation.nc``; ``figure_2`` draws
that Dataset. Lengths: r in units of the large diameter d_l of each packing (the
jamming protocol rescales all diameters, so d_l is the packing's largest diameter,
not 1).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from .style import COLUMN_WIDTH, FULL_WIDTH, LABELS, OKABE_ITO, PALETTE, house_style

#: the paper's third-peak positions (d_l): 2.65 (large spheres dominate the third
#: layer) and 2.56 (small spheres in it).
PAPER_THIRD_PEAK = (2.56, 2.65)


def _letter(k: int) -> str:
    return f"({chr(ord('a') + k)})"


def figure_2(data: xr.Dataset):
    """Draw ``loosejam.analysis.pair_correlation_panels``' Dataset (as in
    ``results/pair_correlation.nc``): p(r) panels and the third-peak panel.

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
        finite = data.pair_correlation.values[np.isfinite(data.pair_correlation.values)]
        beyond = data.pair_correlation.values[:, r > 1.3]
        beyond = beyond[np.isfinite(beyond)]
        top = 1.6 * float(beyond.max()) if beyond.size else 3.0
        for k in range(n):
            ax = flat[k]
            panel = data.isel(panel=k)
            g = panel.pair_correlation.values
            ax.plot(r, g, color=OKABE_ITO["blue"], lw=0.8)
            ax.axhline(1.0, color="0.6", lw=0.5, zorder=0)
            for shell, pos in zip(panel.shell.values, panel.peak_position.values, strict=True):
                if not np.isfinite(pos):
                    continue
                # above the curve's top near the peak (a smoothed peak sits below it)
                near = np.abs(r - pos) <= 0.05
                height = float(np.nanmax(g[near])) if near.any() else float(np.interp(pos, r, g))
                colour = OKABE_ITO["vermillion"] if shell == "third" else "k"
                if height > 0.85 * top:  # a clipped (contact) peak: label beside it
                    ax.text(pos + 0.06, 0.8 * top, f"{pos:.2f}", ha="left", va="center",
                            fontsize=6, color=colour)
                else:  # the two second-layer sub-peaks' labels lean apart
                    ha = {"second_sqrt3": "right", "second_2": "left"}.get(shell, "center")
                    ax.text(pos, height + 0.04 * top, f"{pos:.2f}", ha=ha,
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
        xs, third = data.Xs.values, data.peak_position.sel(shell="third").values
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
