"""The friction figure (figures/friction.pdf/.png) from results/friction.nc.

Three panels, read from the dataset (nothing is computed here but the axis placement):

(a) mono phi_J(mu) and z_J(mu) (backbone, frictional rattler rule) +- 1 SE, with
    Silbert's Table I (Soft Matter 6, 2918 (2010));
(b) Delta(mu) +- 1 SE at the binary points with the paper's -1.7e-3;
(c) the theory, Zaccone's scheme with the measured mono z_J(mu) as its stopping contact
    number: mono phi_RCP(mu) beside the DEM's phi_J, and its Delta at the binary points
    (right axis).

mu = 0 is drawn at ``MU_ZERO`` on the logarithmic mu axis. Imports: matplotlib and
xarray only (figures import neither dem nor theory).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .style import FULL_WIDTH, PALETTE, house_style, provenance_from_attrs, save

MARKERS = "osD^v<>"
#: legends under their panels: every corner of every panel holds data.
BELOW = dict(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, frameon=False)
#: where mu = 0 sits on the logarithmic mu axis.
MU_ZERO = 1e-4


def _mu_axis(mu: np.ndarray) -> np.ndarray:
    return np.where(mu > 0, mu, MU_ZERO)


def figure_friction(ds: xr.Dataset):
    """The three-panel figure of a friction dataset (module docstring).

    Raises KeyError if a variable of the layout (phi_j_mean, phi_j_sem,
    z_backbone_mean, z_backbone_sem, silbert_phi_c, silbert_z_c, theory_phi_mono,
    delta, delta_err, theory_delta) is missing.
    """
    import matplotlib.pyplot as plt

    mu = _mu_axis(ds.mu.values.astype(float))
    mono = ds.isel(point=0)
    with house_style():
        fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(FULL_WIDTH, 0.46 * FULL_WIDTH))
        zx = ax.twinx()
        have = np.isfinite(mono.phi_j_mean.values)
        ax.errorbar(mu[have], mono.phi_j_mean.values[have], yerr=mono.phi_j_sem.values[have],
                    fmt="o", ms=3.5, capsize=2, lw=0.8, color=PALETTE[0], label=r"$\phi_J$ (DEM)")
        ax.plot(mu, ds.silbert_phi_c.values, "o", mfc="none", ms=5, color=PALETTE[0],
                label=r"$\phi_c$ Silbert 2010")
        zx.errorbar(mu[have], mono.z_backbone_mean.values[have],
                    yerr=mono.z_backbone_sem.values[have], fmt="s", ms=3.5, capsize=2,
                    lw=0.8, color=PALETTE[1], label=r"$z_J$ (DEM)")
        zx.plot(mu, ds.silbert_z_c.values, "s", mfc="none", ms=5, color=PALETTE[1],
                label=r"$z_c$ Silbert 2010")
        ax.set_xscale("log")
        ax.set_xlabel(r"friction coefficient $\mu$ ($\mu$ = 0 at left)")
        ax.set_ylabel(r"$\phi_J$", color=PALETTE[0])
        zx.set_ylabel(r"$z_J$ (backbone)", color=PALETTE[1])
        lines = ax.get_legend_handles_labels()
        zlines = zx.get_legend_handles_labels()
        ax.legend(lines[0] + zlines[0], lines[1] + zlines[1], fontsize="x-small", **BELOW)
        ax.set_title("(a) mono", loc="left")
        paper = float(ds.attrs.get("paper_delta", -1.7e-3))
        bx.axhspan(paper * 1.1, paper * 0.9, color="0.85", lw=0, label="paper's valley")
        bx.axhline(0.0, color="0.3", lw=0.6)
        for a in range(1, ds.sizes["point"]):
            p = ds.isel(point=a)
            ok = np.isfinite(p.delta.values)
            color, marker = PALETTE[(a + 1) % len(PALETTE)], MARKERS[a % len(MARKERS)]
            shift = 1.0 + 0.06 * (a - 1)
            label = f"({float(p.size_ratio):g}, {float(p.x_small):g})"
            bx.errorbar(mu[ok] * shift, p.delta.values[ok], yerr=p.delta_err.values[ok],
                        fmt=marker, ms=3.5, capsize=2, lw=0.8, color=color, label=label)
        bx.set_xscale("log")
        bx.set_xlabel(r"friction coefficient $\mu$")
        bx.set_ylabel(r"$\Delta$ $\pm$ 1 SE")
        bx.legend(fontsize="x-small", **BELOW)
        bx.set_title("(b) binary against mono", loc="left")
        theory = np.isfinite(ds.theory_phi_mono.values)
        cx.plot(mu[theory], ds.theory_phi_mono.values[theory], "-x", ms=4, lw=0.8,
                color=PALETTE[0], label=r"theory $\phi_{RCP}$, $z$ = measured $z_J$")
        cx.plot(mu[have], mono.phi_j_mean.values[have], "o", ms=3.5, color=PALETTE[0],
                label=r"DEM $\phi_J$")
        cx.set_xscale("log")
        cx.set_xlabel(r"friction coefficient $\mu$")
        cx.set_ylabel(r"mono $\phi$", color=PALETTE[0])
        dx = cx.twinx()
        for a in range(1, ds.sizes["point"]):
            p = ds.isel(point=a)
            ok = np.isfinite(p.theory_delta.values)
            dx.plot(mu[ok], p.theory_delta.values[ok], MARKERS[a % len(MARKERS)], mfc="none",
                    ms=4, color=PALETTE[(a + 1) % len(PALETTE)],
                    label=f"theory $\\Delta$ ({float(p.size_ratio):g}, {float(p.x_small):g})")
        dx.set_ylabel(r"theory $\Delta$")
        dx.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        handles = cx.get_legend_handles_labels()
        dhandles = dx.get_legend_handles_labels()
        cx.legend(handles[0] + dhandles[0], handles[1] + dhandles[1], fontsize="x-small",
                  **{**BELOW, "ncol": 1})
        cx.set_title("(c) theory with measured $z_J$", loc="left")
        fig.tight_layout()
    return fig


def make_friction_figure(path: str | Path, stem: str | Path) -> list[Path]:
    """Write ``stem``.pdf/.png: the friction figure of results/friction.nc."""
    with xr.open_dataset(path) as f:
        ds = f.load()
    return save(figure_friction(ds), stem, provenance_from_attrs(ds.attrs))
