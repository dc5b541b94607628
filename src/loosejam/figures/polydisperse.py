"""The polydisperse study's figure: phi_J against the polydispersity delta.

(a) phi_J: DEM mean +- SE per family; the theory (Zaccone scheme, one line style per
closure, one colour per family) and the published rules (Desmond & Weeks 2014,
Santos et al. 2014). (b) The same as Delta = phi/phi_mono - 1, each against its own
mono value, with the DEM's paired SE: the shape of the delta-dependence without the
offsets of the absolute values. Everything is read from results/polydisperse.nc
(no physics here).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr

from .style import FULL_WIDTH, OKABE_ITO, house_style, provenance_from_attrs, save

FAMILY_COLOURS = [OKABE_ITO[k] for k in ("blue", "vermillion", "bluish_green", "orange")]
CLOSURE_STYLES = {"bmcsl": "-", "percus_yevick": "--"}
CLOSURE_LABELS = {"bmcsl": "theory BMCSL", "percus_yevick": "theory PY"}


def figure_polydisperse(ds: xr.Dataset):
    """The two-panel figure of the module docstring from the study's dataset.

    Raises KeyError if a variable of results/polydisperse.nc is missing.
    """
    with house_style():
        fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(FULL_WIDTH, 2.9),
                                         constrained_layout=True)
        fine = ds.polydispersity_fine.values
        for k, family in enumerate(ds.family.values):
            colour = FAMILY_COLOURS[k % len(FAMILY_COLOURS)]
            point = ds.sel(family=family)
            x = point.realised_polydispersity_mean.values
            ax_a.errorbar(x, point.phi_j_mean.values, yerr=point.phi_j_sem.values, fmt="o",
                          color=colour, capsize=2, label=f"DEM {family}", zorder=3)
            ax_b.errorbar(x, point.delta.values, yerr=point.delta_err_paired.values, fmt="o",
                          color=colour, capsize=2, label=f"DEM {family}", zorder=3)
            for closure in ds.closure.values:
                style = CLOSURE_STYLES.get(str(closure), "-.")
                label = CLOSURE_LABELS.get(str(closure), str(closure)) if k == 0 else None
                ax_a.plot(fine, point.phi_rcp_fine.sel(closure=closure).values, style, color=colour,
                          lw=0.9, label=label)
                ax_b.plot(fine, point.theory_delta_fine.sel(closure=closure).values, style,
                          color=colour, lw=0.9, label=label)
            for ax, dw, santos in (
                (ax_a, point.desmond_weeks_phi_rcp_fine, point.santos_phi_j_fine),
                (ax_b, point.desmond_weeks_delta_fine, point.santos_delta_fine),
            ):
                ax.plot(fine, dw.values, ":", color=colour, lw=1.0,
                        label="Desmond & Weeks 2014" if k == 0 else None)
                ax.plot(fine, santos.values, linestyle=(0, (5, 1, 1, 1)), color=colour, lw=0.7,
                        alpha=0.7,
                        label="Santos et al. 2014" if k == 0 else None)
        ax_b.axhline(0.0, color=OKABE_ITO["black"], lw=0.6)
        ax_a.set_xlabel(r"polydispersity $\delta$ = s.d./mean of $d$")
        ax_b.set_xlabel(r"polydispersity $\delta$ = s.d./mean of $d$")
        ax_a.set_ylabel(r"$\phi_J$ (DEM), $\phi_{RCP}$ (theory, rules)")
        ax_b.set_ylabel(r"$\Delta = \phi/\phi_{\mathrm{mono}} - 1$")
        ax_a.set_title(f"(a) N = {ds.attrs.get('n_particles', '?')}, "
                       f"{ds.sizes['seed']} seeds, {ds.attrs.get('protocol', '')}", loc="left")
        ax_b.set_title("(b) relative to each one's mono value", loc="left")
        ax_b.legend(loc="best", ncol=2, fontsize=5.5,
                    title="colour: family; lines: theory and rules", title_fontsize=5.5)
    return fig


def make_polydisperse_figure(path: str | Path, stem: str | Path) -> list[Path]:
    """Write ``stem``.pdf/.png from results/polydisperse.nc at ``path``."""
    with xr.open_dataset(path) as f:
        ds = f.load()
    return save(figure_polydisperse(ds), stem, provenance_from_attrs(ds.attrs))
