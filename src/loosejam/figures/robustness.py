"""The robustness figure (figures/robustness.pdf/.png) from results/robustness.nc.

Two panels, read from the dataset (no statistic is computed here):

(a) Delta per binary point and protocol with +-1 SE bars (paired by seed), the
    paper's valley depth -1.7e-3 with its stated s.d. 1.3e-4 (band), and zero;
(b) the per-packing crystal-like fraction of the mono packings against the binary
    ones, per protocol: an ordered mono reference is the one mechanism that would
    make near-mono binaries look looser.

One legend above both panels names the protocols (their colours are shared), the
paper's band and the two markers of (b).

Imports: matplotlib and xarray only (figures import neither dem nor theory).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .style import FULL_WIDTH, PALETTE, house_style, provenance_from_attrs, save

MARKERS = "osD^v<>"


def figure_robustness(ds: xr.Dataset):
    """The two-panel figure of a robustness dataset (see the module docstring).

    Raises KeyError if a variable of the layout (delta, delta_err, crystal_fraction,
    status, size_ratio, x_small) is missing.
    """
    import matplotlib.pyplot as plt

    paper = float(ds.attrs.get("paper_delta", -1.7e-3))
    paper_sd = float(ds.attrs.get("paper_sd", 1.3e-4))
    protocols = [str(p) for p in ds["protocol"].values]
    points = list(range(1, ds.sizes["point"]))
    with house_style():
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(FULL_WIDTH, 0.46 * FULL_WIDTH))
        width = 0.8 / max(len(protocols), 1)
        for q, protocol in enumerate(protocols):
            x = np.arange(len(points)) + (q - 0.5 * (len(protocols) - 1)) * width
            y = ds["delta"].values[points, q]
            err = np.nan_to_num(ds["delta_err"].values[points, q])
            ax.errorbar(x, y, yerr=err, fmt=MARKERS[q % len(MARKERS)], ms=3.5, capsize=2,
                        lw=0.9, color=PALETTE[q % len(PALETTE)], label=protocol)
        ax.axhline(0.0, color="0.3", lw=0.7)
        ax.axhspan(paper - paper_sd, paper + paper_sd, color="0.85", lw=0)
        ax.axhline(paper, color="0.2", ls="--", lw=0.8,
                   label=f"paper, {paper:g} $\\pm$ {paper_sd:g}")
        ax.set_xticks(np.arange(len(points)))
        ax.set_xticklabels([f"({float(ds['size_ratio'][k]):g}, {float(ds['x_small'][k]):g})"
                            for k in points])
        ax.set_xlabel(r"$(R_r, X_s)$")
        ax.set_ylabel(r"$\Delta\bar{\phi}^b_{RCP}$ $\pm$ 1 SE (paired by seed)")
        ax.set_title("(a)", loc="left")
        ok = ds["status"].values == 0
        frac = np.where(ok, ds["crystal_fraction"].values, np.nan)
        for q in range(len(protocols)):
            mono = frac[0, q]
            binary = frac[1:, q].reshape(-1)
            color = PALETTE[q % len(PALETTE)]
            bx.plot(np.full(mono.shape, q - 0.15), mono, MARKERS[0], ms=3, color=color,
                    mfc="none")
            bx.plot(np.full(binary.shape, q + 0.15), binary, MARKERS[1], ms=3, color=color)
        bx.plot([], [], "o", mfc="none", color="0.3", ms=3, label="mono")
        bx.plot([], [], "s", color="0.3", ms=3, label="binary points")
        bx.set_xticks(np.arange(len(protocols)))
        bx.set_xticklabels(protocols, rotation=20, fontsize="small")
        bx.set_ylabel("crystal-like fraction per packing")
        bx.set_title("(b)", loc="left")
        # One legend above both panels: inside either axes it covers error bars or
        # points wherever the data put them.
        handles, labels = ax.get_legend_handles_labels()
        order = [*range(1, len(handles)), 0]  # the protocols first, then the paper
        more = bx.get_legend_handles_labels()
        fig.legend([handles[i] for i in order] + more[0], [labels[i] for i in order] + more[1],
                   loc="upper center", ncol=len(handles) + len(more[0]), fontsize="x-small",
                   frameon=False, handletextpad=0.4, columnspacing=1.2)
        fig.tight_layout(rect=(0, 0, 1, 0.92))
    return fig


def make_robustness_figure(path: str | Path, stem: str | Path) -> list[Path]:
    """Write ``stem``.pdf/.png: the robustness figure of results/robustness.nc."""
    with xr.open_dataset(path) as f:
        ds = f.load()
    return save(figure_robustness(ds), stem, provenance_from_attrs(ds.attrs))
