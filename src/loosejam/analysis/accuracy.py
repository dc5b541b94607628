"""Statistics of the accuracy study (results/accuracy_cost.nc): what accuracy costs.

Input: the per-run dataset of ``loosejam.workflow.aggregate_accuracy`` with
dimensions (method_name, level, n_particles, point, seed) and variables phi_j,
cpu_seconds, force_evaluations, status, knob_value(method_name, level); point 0 is
the mono packing, the others binary. Everything here is a pure function of it. (The
dimension is ``method_name``, not ``method``: ``Dataset.sel(method=...)`` is
xarray's fill-method keyword.)

Four error sources, four statistics:

* protocol error: phi_J at a level minus phi_J at the method's reference level (its
  last) on the same start, against CPU seconds per sample;
* sample scatter w(N) = sd of phi_J over seeds, fitted as w = A N^-Omega;
* the finite-size shift of the mean phi_J(N);
* the standard error of Delta = (phi_b - phi_m)/phi_m from n seeds per point,
  sqrt(w_b^2 + w_m^2)/(phi_m sqrt(n)) for independent samples, and its cost
  n (c_b + c_m) CPU seconds: how many seeds make |Delta| = 1.7e-3 (the paper's claim)
  a 3-sigma result at each N.

All phi quantities are dimensionless; times are CPU seconds of one thread.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

#: The paper's valley depth: Delta = (phi_J^b - phi_J^m)/phi_J^m = -1.7e-3 (Figure 1b;
#: negative: the binary packing is looser than the mono one). The one constant of
#: loosejam; resolving the valley means resolving |PAPER_DEPTH|.
PAPER_DEPTH = -1.7e-3


def reference_level(knob_value: xr.DataArray) -> xr.DataArray:
    """Index of each method's last (tightest) level: levels are NaN-padded per method."""
    return (knob_value.notnull().sum("level") - 1).astype(int)


def protocol_error(runs: xr.Dataset) -> xr.DataArray:
    """phi_J(level) - phi_J(reference level), per start (method_name, level, N, point, seed).

    NaN where either run did not converge or the level does not exist.
    """
    ok = runs.phi_j.where(runs.status == 0)
    reference = ok.isel(level=reference_level(runs.knob_value))
    return (ok - reference).where(runs.knob_value.notnull())


def _sem(values: xr.DataArray, dims) -> xr.DataArray:
    n = values.notnull().sum(dims)
    return (values.std(dims, ddof=1) / np.sqrt(n)).where(n >= 2)


def fit_power_law(n_particles, scatter, scatter_err) -> tuple[float, float, float]:
    """Weighted least squares of log w = log A - Omega log N -> (Omega, its SE, A).

    ``scatter_err``: standard errors of w (for a sample sd of n values,
    w/sqrt(2(n-1))), so log w has error scatter_err/scatter. NaN when fewer than two
    finite points; the SE is NaN with exactly two.
    """
    n = np.asarray(n_particles, dtype=float)
    w = np.asarray(scatter, dtype=float)
    dw = np.asarray(scatter_err, dtype=float)
    good = np.isfinite(w) & np.isfinite(dw) & (w > 0) & (dw > 0) & (n > 0)
    if good.sum() < 2:
        return math.nan, math.nan, math.nan
    x, y, sigma = np.log(n[good]), np.log(w[good]), dw[good] / w[good]
    weight = 1.0 / sigma**2
    design = np.column_stack([np.ones_like(x), -x])
    normal = design.T @ (design * weight[:, None])
    coef = np.linalg.solve(normal, design.T @ (weight * y))
    omega_err = math.nan
    if good.sum() > 2:
        omega_err = float(math.sqrt(np.linalg.inv(normal)[1, 1]))
    return float(coef[1]), omega_err, float(math.exp(coef[0]))


def seeds_for_n_sigma(sd_delta: float, depth: float = PAPER_DEPTH, n_sigma: float = 3.0) -> int:
    """Seeds per point that make a valley of depth ``depth`` an ``n_sigma`` result.

    ``sd_delta``: per-seed standard deviation of Delta (sqrt(w_b^2 + w_m^2)/phi_m for
    independent samples of scatter w_b, w_m; sqrt(2) w/phi_m for equal scatter). The
    standard error of Delta from n seeds is sd_delta/sqrt(n), so
    n = (n_sigma sd_delta/|depth|)^2, rounded up, at least 2 (the fewest with a
    scatter). ``depth``: Delta of the valley (its sign does not matter).
    Raises ValueError unless sd_delta, n_sigma > 0 and depth != 0 (all finite).
    """
    for name, v in (("sd_delta", sd_delta), ("n_sigma", n_sigma)):
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be positive and finite, got {v!r}")
    if not (np.isfinite(depth) and depth != 0.0):
        raise ValueError(f"depth must be finite and non-zero, got {depth!r}")
    return max(2, math.ceil((n_sigma * sd_delta / abs(depth)) ** 2 - 1e-9))


def accuracy_statistics(runs: xr.Dataset, strategy_method: str, strategy_level: int) -> xr.Dataset:
    """Every derived quantity of the study, added to ``runs`` (see the module docstring).

    ``strategy_method``/``strategy_level``: the protocol and level whose scatter and
    cost decide the seeds-versus-N strategies (the pipeline's default protocol).
    Raises KeyError for an unknown method, IndexError for a level it does not have.
    """
    out = runs.copy()
    ok = runs.phi_j.where(runs.status == 0)
    err = protocol_error(runs)
    out["protocol_error"] = err
    out["protocol_error_abs_mean"] = abs(err).mean(("point", "seed"))
    out["protocol_error_abs_sem"] = _sem(abs(err), ("point", "seed"))
    out["cpu_seconds_mean"] = runs.cpu_seconds.mean(("point", "seed"))
    out["cpu_seconds_sem"] = _sem(runs.cpu_seconds, ("point", "seed"))
    n_ok = ok.notnull().sum("seed")
    out["n_ok"] = n_ok.astype(np.int32)
    out["phi_j_mean"] = ok.mean("seed")
    out["phi_j_sd"] = ok.std("seed", ddof=1).where(n_ok >= 2)
    out["phi_j_sd_err"] = out.phi_j_sd / np.sqrt(2.0 * (n_ok.where(n_ok >= 2) - 1))
    out["phi_j_sem"] = out.phi_j_sd / np.sqrt(n_ok.where(n_ok >= 2))

    mono = out.phi_j_mean.isel(point=0)
    is_mono = xr.DataArray(np.arange(runs.sizes["point"]) == 0, dims="point")
    out["delta"] = xr.where(is_mono, 0.0, (out.phi_j_mean - mono) / mono).where(
        out.phi_j_mean.notnull())
    # As the pipeline's aggregate: first-order propagation for independent samples.
    independent = np.sqrt(out.phi_j_sem**2
                          + (out.phi_j_mean / mono) ** 2 * out.phi_j_sem.isel(point=0) ** 2)
    out["delta_err"] = xr.where(is_mono, 0.0, independent / mono).where(out.delta.notnull())
    # The same seed gives every composition the same random positions: the paired
    # estimate uses that correlation, if any survives the protocol.
    paired = (ok - ok.isel(point=0)) / mono
    out["delta_err_paired"] = _sem(paired, "seed")
    out["delta_sd_per_seed"] = np.hypot(out.phi_j_sd, out.phi_j_sd.isel(point=0)) / mono

    if strategy_method not in runs.method_name.values:
        raise KeyError(f"strategy method {strategy_method!r} not among "
                       f"{list(runs.method_name.values)}")
    pick = {"method_name": strategy_method, "level": strategy_level}
    if not bool(runs.knob_value.sel(pick).notnull()):
        raise IndexError(f"method {strategy_method!r} has no level {strategy_level}")
    sd = out.delta_sd_per_seed.sel(pick).isel(point=slice(1, None)).max("point")
    out["omega"] = xr.DataArray(np.full(runs.sizes["point"], np.nan), dims="point")
    out["omega_err"] = xr.full_like(out.omega, np.nan)
    out["scatter_prefactor"] = xr.full_like(out.omega, np.nan)
    for p in range(runs.sizes["point"]):
        w = out.phi_j_sd.sel(pick).isel(point=p)
        omega, omega_err, prefactor = fit_power_law(
            runs.n_particles.values, w.values, out.phi_j_sd_err.sel(pick).isel(point=p).values)
        out["omega"][p], out["omega_err"][p], out["scatter_prefactor"][p] = (
            omega, omega_err, prefactor)
    seeds = [seeds_for_n_sigma(float(s)) if np.isfinite(s) and s > 0 else -1 for s in sd.values]
    out["seeds_for_3_sigma"] = (("n_particles",), np.array(seeds, dtype=np.int32))
    # Delta needs the mono and the binary point: each seed costs both.
    pair_cost = runs.cpu_seconds.sel(pick).mean("seed").sum("point")
    out["cpu_hours_for_3_sigma"] = (out.seeds_for_3_sigma.where(out.seeds_for_3_sigma > 0)
                                    * pair_cost / 3600.0)
    out.attrs.update({"strategy_method": strategy_method, "strategy_level": int(strategy_level),
                      "paper_depth": PAPER_DEPTH})
    return out


def accuracy_summary(stats: xr.Dataset) -> list[str]:
    """name=value lines of the numbers docs/accuracy.md quotes (printed by the aggregate)."""
    lines = []
    for method in stats.method_name.values:
        knob = str(stats.knob.sel(method_name=method).item())
        last = int(reference_level(stats.knob_value).sel(method_name=method))
        for level in range(last + 1):
            for n in stats.n_particles.values:
                sel = {"method_name": method, "level": level, "n_particles": n}
                cpu = float(stats.cpu_seconds_mean.sel(sel))
                if not np.isfinite(cpu):
                    continue
                value = float(stats.knob_value.sel(method_name=method, level=level))
                lines.append(
                    f"protocol_error method={method} {knob}={value:g} n={n}: "
                    f"mean_abs={float(stats.protocol_error_abs_mean.sel(sel)):.2e} "
                    f"sem={float(stats.protocol_error_abs_sem.sel(sel)):.1e} "
                    f"cpu_seconds={cpu:.2f}"
                )
    pick = {"method_name": stats.attrs["strategy_method"], "level": stats.attrs["strategy_level"]}
    for p in stats.point.values:
        label = f"Rr={float(stats.point_size_ratio[p]):g},Xs={float(stats.point_x_small[p]):g}"
        for n in stats.n_particles.values:
            sel = {**pick, "n_particles": n, "point": p}
            lines.append(
                f"scatter point={label} n={n}: phi_j_mean={float(stats.phi_j_mean.sel(sel)):.5f} "
                f"sem={float(stats.phi_j_sem.sel(sel)):.1e} sd={float(stats.phi_j_sd.sel(sel)):.2e}"
                f" +- {float(stats.phi_j_sd_err.sel(sel)):.1e} seeds={int(stats.n_ok.sel(sel))}"
            )
        lines.append(f"scatter_fit point={label}: omega={float(stats.omega[p]):.2f} "
                     f"+- {float(stats.omega_err[p]):.2f} "
                     f"prefactor={float(stats.scatter_prefactor[p]):.3g}")
    for method in stats.method_name.values:
        last = int(reference_level(stats.knob_value).sel(method_name=method))
        for n in stats.n_particles.values:
            for p in stats.point.values[1:]:
                sel = {"method_name": method, "level": last, "n_particles": n, "point": p}
                d = float(stats.delta.sel(sel))
                if np.isfinite(d):
                    lines.append(
                        f"delta method={method} n={n} "
                        f"point=Rr={float(stats.point_size_ratio[p]):g},"
                        f"Xs={float(stats.point_x_small[p]):g}: delta={d:.2e} "
                        f"+- {float(stats.delta_err.sel(sel)):.1e} "
                        f"(paired {float(stats.delta_err_paired.sel(sel)):.1e})"
                    )
    for n in stats.n_particles.values:
        seeds = int(stats.seeds_for_3_sigma.sel(n_particles=n))
        hours = float(stats.cpu_hours_for_3_sigma.sel(n_particles=n))
        lines.append(f"seeds_for_3_sigma n={n}: seeds={seeds} cpu_hours={hours:.2f}")
    if "theory_resolution" in stats.dims:
        for r in stats.theory_resolution.values:
            sel = {"theory_resolution": r}
            lines.append(
                f"theory_contour resolution={r}: "
                f"max_error={float(stats.theory_contour_error.sel(sel)):.2e}"
                f" solve_seconds={float(stats.theory_solve_seconds.sel(sel)):.4f}"
            )
    return lines
