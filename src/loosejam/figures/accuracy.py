"""The accuracy-cost figure (figures/accuracy_cost.pdf/.png) from results/accuracy_cost.nc.

Six panels, all read from the dataset (no statistic is computed here):

(a) protocol error |phi_J - phi_J(reference)| against CPU seconds per sample, one
    curve per method and N (mean +- SE over starts);
(b) sample scatter w(N) with its fit w = A N^-Omega (error bars: SE of an s.d.);
(c) the standard error of Delta against total CPU time: "more seeds" along each
    line (one per N), "larger N" across them at five seeds (open markers), with the
    paper's |Delta| = 1.7e-3 and the 3-sigma line (1.7e-3 / 3);
(d) Delta at the binary point(s) under each method at its reference level, against
    N: only a composition-dependent protocol offset would change it;
(e) the finite-size shift of the mean phi_J(N) (mean +- SE), the rest of (b);
(f) the theory: error of the interpolated Delta = 0 line and solve time per grid.

Panels (a)-(d) are the issue's (a)-(d); (e) completes (b); (f) is the theory's cost.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .style import FULL_WIDTH, OKABE_ITO, PALETTE, house_style

MARKERS = "osD^v<>"


def _log_ticks_at(ax, values, axis: str = "x") -> None:
    """Log axis labelled at exactly ``values`` (N or grid sizes), no minor labels."""
    from matplotlib.ticker import FixedLocator, NullFormatter, NullLocator

    target = ax.xaxis if axis == "x" else ax.yaxis
    target.set_major_locator(FixedLocator([float(v) for v in values]))
    target.set_major_formatter(lambda v, _pos: f"{v:g}")
    target.set_minor_locator(NullLocator())
    target.set_minor_formatter(NullFormatter())


def _levels(stats: xr.Dataset, method: str) -> int:
    return int(stats.knob_value.sel(method_name=method).notnull().sum())


def _panel_protocol_error(ax, stats: xr.Dataset) -> None:
    k = 0
    for m, method in enumerate(stats.method_name.values):
        last = _levels(stats, method) - 1
        knob = str(stats.knob.sel(method_name=method).item())
        for n in stats.n_particles.values:
            sel = {"method_name": method, "n_particles": n, "level": slice(0, last)}
            cpu = stats.cpu_seconds_mean.sel(sel).values
            err = stats.protocol_error_abs_mean.sel(sel).values
            sem = stats.protocol_error_abs_sem.sel(sel).values
            good = np.isfinite(cpu) & np.isfinite(err) & (err > 0)
            if not good.any():
                continue
            lower = np.minimum(np.nan_to_num(sem[good]), 0.9 * err[good])
            ax.errorbar(cpu[good], err[good], yerr=[lower, np.nan_to_num(sem[good])],
                        fmt=MARKERS[m % len(MARKERS)] + "-", color=PALETTE[k % len(PALETTE)],
                        ms=3, lw=0.8, capsize=1.5, label=f"{method} ({knob}), N={n}")
            k += 1
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU time per sample (s)")
    ax.set_ylabel(r"$|\phi_J - \phi_J^{\rm ref}|$ (same start)")
    # 1.5 decades of room below the data for the legend, which would hide points elsewhere
    low, high = ax.get_ylim()
    ax.set_ylim(low / 30, high)
    ax.legend(loc="lower left", fontsize=5, frameon=False)


def _point_label(stats: xr.Dataset, p: int) -> str:
    rr, xs = float(stats.point_size_ratio[p]), float(stats.point_x_small[p])
    return "mono" if p == 0 else f"$R_r$={rr:g}, $X_s$={xs:g}"


def _strategy(stats: xr.Dataset) -> dict:
    return {"method_name": stats.attrs["strategy_method"], "level": stats.attrs["strategy_level"]}


def _panel_scatter(ax, stats: xr.Dataset) -> None:
    pick = _strategy(stats)
    n = stats.n_particles.values.astype(float)
    for p in stats.point.values:
        w = stats.phi_j_sd.sel(pick).isel(point=p).values
        dw = stats.phi_j_sd_err.sel(pick).isel(point=p).values
        colour = PALETTE[p % len(PALETTE)]
        ax.errorbar(n, w, yerr=dw, fmt=MARKERS[p % len(MARKERS)], color=colour, ms=3,
                    capsize=1.5, lw=0.8, label=_point_label(stats, p))
        omega, prefactor = float(stats.omega[p]), float(stats.scatter_prefactor[p])
        if np.isfinite(omega):
            grid = np.geomspace(n.min(), n.max(), 50)
            ax.plot(grid, prefactor * grid**-omega, "--", color=colour, lw=0.8,
                    label=rf"{_point_label(stats, p)} fit: $\Omega$ = {omega:.2f} "
                    rf"$\pm$ {float(stats.omega_err[p]):.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    _log_ticks_at(ax, stats.n_particles.values)
    ax.set_xlabel("$N$")
    ax.set_ylabel(r"scatter $w$ = s.d. of $\phi_J$")
    ax.legend(loc="best", fontsize=5, frameon=False)


def _panel_mean(ax, stats: xr.Dataset) -> None:
    pick = _strategy(stats)
    n = stats.n_particles.values.astype(float)
    for p in stats.point.values:
        sel = stats.sel(pick).isel(point=p)
        ax.errorbar(n, sel.phi_j_mean.values, yerr=sel.phi_j_sem.values,
                    fmt=MARKERS[p % len(MARKERS)] + "-", color=PALETTE[p % len(PALETTE)],
                    ms=3, capsize=1.5, lw=0.8, label=_point_label(stats, p))
    ax.set_xscale("log")
    _log_ticks_at(ax, stats.n_particles.values)
    ax.set_xlabel("$N$")
    ax.set_ylabel(r"mean $\phi_J$")
    ax.legend(loc="best", fontsize=5, frameon=False)


def _panel_strategies(ax, stats: xr.Dataset, paper_seeds: int = 5) -> None:
    pick = _strategy(stats)
    depth = abs(float(stats.attrs["paper_depth"]))
    seeds = np.arange(2, 401)
    paper_x, paper_y = [], []
    for k, n in enumerate(stats.n_particles.values):
        sd = stats.delta_sd_per_seed.sel(pick).sel(n_particles=n).isel(point=slice(1, None))
        sd = float(sd.max())
        pair_cost = float(stats.cpu_seconds.sel(pick).sel(n_particles=n).mean("seed")
                          .sum("point"))
        if not (np.isfinite(sd) and np.isfinite(pair_cost)):
            continue
        colour = PALETTE[k % len(PALETTE)]
        ax.plot(seeds * pair_cost, sd / np.sqrt(seeds), "-", color=colour, lw=0.9,
                label=f"N={n}, more seeds")
        # the per-seed s.d. is itself estimated from the study's seeds: +-1 SE band
        used = int(stats.n_ok.sel(pick).sel(n_particles=n).min())
        if used >= 2:
            band = sd / np.sqrt(2.0 * (used - 1))
            ax.fill_between(seeds * pair_cost, (sd - band) / np.sqrt(seeds),
                            (sd + band) / np.sqrt(seeds), color=colour, alpha=0.15, lw=0)
        paper_x.append(paper_seeds * pair_cost)
        paper_y.append(sd / np.sqrt(paper_seeds))
        ax.plot(paper_x[-1], paper_y[-1], "o", mfc="none", color=colour, ms=4)
    if paper_x:
        ax.plot(paper_x, paper_y, ":", color=OKABE_ITO["black"], lw=0.8,
                label=f"larger N, {paper_seeds} seeds")
    ax.axhline(depth, color=OKABE_ITO["vermillion"], lw=0.8, ls="--",
               label=r"paper $|\Delta|$ = 1.7e-3")
    ax.axhline(depth / 3, color=OKABE_ITO["vermillion"], lw=0.8,
               label=r"3$\sigma$: SE = 1.7e-3/3")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("total CPU time for one $\\Delta$ (s)")
    ax.set_ylabel(r"SE of $\Delta$")
    ax.legend(loc="lower left", fontsize=5, frameon=False)


def _panel_delta(ax, stats: xr.Dataset) -> None:
    n = stats.n_particles.values.astype(float)
    spread = np.linspace(-0.04, 0.04, max(stats.sizes["method_name"], 2))
    for m, method in enumerate(stats.method_name.values):
        last = _levels(stats, method) - 1
        for p in stats.point.values[1:]:
            sel = stats.sel(method_name=method, level=last).isel(point=p)
            d, e = sel.delta.values, sel.delta_err.values
            good = np.isfinite(d)
            if not good.any():
                continue
            ax.errorbar(n[good] * (1 + spread[m]), d[good], yerr=e[good],
                        fmt=MARKERS[m % len(MARKERS)], color=PALETTE[m % len(PALETTE)], ms=3,
                        capsize=1.5, lw=0.8, label=f"{method}, {_point_label(stats, p)}")
    ax.axhline(0.0, color=OKABE_ITO["black"], lw=0.5)
    ax.axhline(-abs(float(stats.attrs["paper_depth"])), color=OKABE_ITO["vermillion"], lw=0.8,
               ls="--", label="paper, -1.7e-3")
    ax.set_xscale("log")
    _log_ticks_at(ax, stats.n_particles.values)
    ax.set_xlabel("$N$")
    ax.set_ylabel(r"$\Delta$ at the reference level")
    ax.legend(loc="best", fontsize=5, frameon=False)


def _panel_theory(ax, stats: xr.Dataset) -> None:
    if "theory_resolution" not in stats.dims:
        ax.set_axis_off()
        return
    res = stats.theory_resolution.values
    ax.plot(res, stats.theory_contour_error.values, "o-", color=PALETTE[0], ms=3, lw=0.8,
            label=r"max error of $X_s^*$ ($\Delta$ = 0)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    _log_ticks_at(ax, res)
    ax.set_xlabel("theory grid $n$ ($n \\times n$)")
    ax.set_ylabel(r"error of the $\Delta$ = 0 line in $X_s$")
    twin = ax.twinx()
    twin.plot(res, stats.theory_solve_seconds.values, "s--", color=PALETTE[1], ms=3, lw=0.8,
              label="solve time")
    twin.set_yscale("log")
    twin.set_ylabel("solve time (s)", color=PALETTE[1])
    lines = ax.get_lines() + twin.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="center left", fontsize=5,
              frameon=False)


def figure_accuracy_cost(stats: xr.Dataset):
    """The six-panel accuracy-cost figure; returns the matplotlib Figure.

    ``stats``: results/accuracy_cost.nc (``loosejam.workflow.aggregate_accuracy``).
    Raises KeyError if the dataset lacks the statistics (not an accuracy dataset).
    """
    import matplotlib.pyplot as plt

    for name in ("protocol_error_abs_mean", "phi_j_sd", "delta_sd_per_seed", "omega"):
        if name not in stats:
            raise KeyError(f"{name!r} missing: not an accuracy_cost dataset")
    with house_style():
        fig, axes = plt.subplots(2, 3, figsize=(FULL_WIDTH, 4.6), layout="constrained")
        panels = (_panel_protocol_error, _panel_scatter, _panel_strategies, _panel_delta,
                  _panel_mean, _panel_theory)
        for k, (ax, panel) in enumerate(zip(axes.flat, panels, strict=True)):
            panel(ax, stats)
            ax.set_title(f"({'abcdef'[k]})", loc="left")
    return fig
