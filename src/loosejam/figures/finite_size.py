"""The finite-size figure (figures/finite_size.pdf/.png) from results/finite_size.nc.

Three panels, read from the dataset (the fits are the aggregate's, nothing is fitted
here):

(a) mean phi_J +- 1 SE against N^(-omega) per point, with the fitted
    phi_inf - a N^(-omega) lines and O'Hern et al.'s N -> infinity values (PRE 68,
    011306 (2003): 0.639 mono, 0.648 for the 50:50 1:1.4 mixture);
(b) the per-seed s.d. of phi_J against N (log-log) with the fitted A N^(-nu) and the
    paper's stated 1.3e-4;
(c) the median CPU seconds and force evaluations of one phi_J against N (log-log),
    with the fitted exponents.

Imports: matplotlib and xarray only (figures import neither dem nor theory).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .style import FULL_WIDTH, PALETTE, house_style, provenance_from_attrs, save

MARKERS = "osD^v<>"
#: O'Hern et al. 2003, N -> infinity: (size ratio, x_small) -> phi*
OHERN = {(1.0, 0.0): 0.639, (round(1 / 1.4, 6), 0.5): 0.648}


def _label(ds: xr.Dataset, k: int) -> str:
    return f"({float(ds.size_ratio[k]):.3g}, {float(ds.x_small[k]):g})"


def figure_finite_size(ds: xr.Dataset):
    """The three-panel figure of a finite-size dataset (module docstring).

    Raises KeyError if a variable of the layout (phi_j_mean, phi_j_sem, phi_j_sd,
    phi_inf, finite_size_coefficient, shift_exponent, sd_prefactor, sd_exponent,
    cpu_seconds_median, force_evaluations_median and their exponents) is missing.
    """
    import matplotlib.pyplot as plt

    n = ds.n_particles.values.astype(float)
    omega = float(ds.shift_exponent)
    fine = np.geomspace(n.min(), 1e8, 200)
    with house_style():
        fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(FULL_WIDTH, 0.36 * FULL_WIDTH))
        for k in range(ds.sizes["point"]):
            color, marker = PALETTE[k % len(PALETTE)], MARKERS[k % len(MARKERS)]
            ax.errorbar(n ** -omega, ds.phi_j_mean.values[k], yerr=ds.phi_j_sem.values[k],
                        fmt=marker, ms=3, capsize=2, lw=0.8, color=color, label=_label(ds, k))
            ax.plot(fine ** -omega, float(ds.phi_inf[k])
                    - float(ds.finite_size_coefficient[k]) * fine ** -omega, color=color, lw=0.7)
            ref = OHERN.get((round(float(ds.size_ratio[k]), 6), float(ds.x_small[k])))
            if ref is not None:
                ax.plot([0.0], [ref], "*", ms=7, color=color, mec="0.2", mew=0.4)
            bx.errorbar(n, ds.phi_j_sd.values[k],
                        yerr=ds.phi_j_sd.values[k] / np.sqrt(2 * np.maximum(
                            ds.n_ok.values[k] - 1, 1)),
                        fmt=marker, ms=3, capsize=2, lw=0.8, color=color)
            bx.plot(fine, float(ds.sd_prefactor[k]) * fine ** -float(ds.sd_exponent[k]),
                    color=color, lw=0.7)
        ax.plot([], [], "*", color="0.4", ms=6, label="O'Hern 2003, N -> inf")
        ax.set_xlabel(rf"$N^{{-\omega}}$, $\omega$ = {omega:.2f}")
        ax.set_ylabel(r"$\phi_J$ $\pm$ 1 SE")
        ax.set_xlim(left=-0.002)
        ax.legend(fontsize="x-small", frameon=False)
        ax.set_title("(a)", loc="left")
        bx.axhline(float(ds.attrs.get("paper_sd", 1.3e-4)), color="0.2", ls="--", lw=0.8,
                   label="paper's s.d.")
        bx.set_xscale("log")
        bx.set_yscale("log")
        bx.set_xlim(n.min() / 1.5, 1e7)
        bx.set_xlabel("N")
        bx.set_ylabel(r"per-seed s.d. of $\phi_J$")
        bx.legend(fontsize="x-small", frameon=False)
        bx.set_title("(b)", loc="left")
        for q, (name, label) in enumerate((("cpu_seconds", "CPU s"),
                                           ("force_evaluations", "force evaluations"))):
            y = ds[f"{name}_median"].values
            slope = float(ds[f"{name}_exponent"])
            line = y[0] * (n / n[0]) ** slope
            cx.plot(n, y, MARKERS[q], ms=3, color=PALETTE[q],
                    label=f"{label} ~ N^{slope:.2f}")
            cx.plot(n, line, color=PALETTE[q], lw=0.6, ls=":")
        cx.set_xscale("log")
        cx.set_yscale("log")
        cx.set_xlabel("N")
        cx.set_ylabel(r"median cost of one $\phi_J$")
        cx.legend(fontsize="x-small", frameon=False)
        cx.set_title("(c)", loc="left")
        fig.tight_layout()
    return fig


def make_finite_size_figure(path: str | Path, stem: str | Path) -> list[Path]:
    """Write ``stem``.pdf/.png: the finite-size figure of results/finite_size.nc."""
    with xr.open_dataset(path) as f:
        ds = f.load()
    return save(figure_finite_size(ds), stem, provenance_from_attrs(ds.attrs))
