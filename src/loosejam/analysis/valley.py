"""The valley verdict: is Delta < 0 resolved by the simulations, point by point?

The paper's claim (Eq. 13, Figure 1b) is that Delta = (phi_RCP^b - phi_RCP^m)/phi_RCP^m
is negative near R_r -> 1, X_s -> 0, about -1.7e-3 deep at a per-configuration
standard deviation of 1.3e-4 (five seeds). This module turns the aggregate dataset
(``phi_rcp.nc``: per-seed ``phi_j`` and ``status`` on (Rr, Xs, seed), ``delta`` and
``delta_err`` on (Rr, Xs)) into a verdict per grid point:

- Delta and its standard error (as aggregated), the number of seeds used;
- Welch's two-sample t-test (unequal variances) of the point's per-seed phi_J against
  the mono packings' per-seed phi_J (``scipy.stats.ttest_ind(equal_var=False)``);
- ``significant`` = |Delta| > 2 SE.

Mono-equivalent points (R_r = 1, X_s = 0 or 1, or compositions that round to one
species) are the mono packings themselves: Delta = 0, t and p NaN, not significant.
All quantities are dimensionless. Pure functions: datasets in, datasets out.
``valley_dataset`` is what the workflow's ``valley`` step writes to
``results/valley.nc`` (the verdict and its summary lines); Figure 1b and
``valley.csv`` are drawn from that file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .accuracy import PAPER_DEPTH, seeds_for_n_sigma
from .composition import is_mono_equivalent

#: status flag of a converged packing in the aggregate (loosejam.workflow).
STATUS_OK = 0
#: the paper's per-configuration standard deviation of phi_RCP (its depth: PAPER_DEPTH).
PAPER_SD = 1.3e-4


def mono_equivalent(phi_rcp: xr.Dataset) -> xr.DataArray:
    """Boolean (Rr, Xs): the grid points that are the mono packing (one diameter).

    As in the aggregate: R_r = 1, or X_s N rounds (floor(X_s N + 1/2)) to no small or
    no large sphere, with N the dataset's ``n_particles`` attribute. Without that
    attribute, the points where the aggregate wrote Delta = 0 +- 0 exactly.
    """
    if "n_particles" in phi_rcp.attrs:
        mono = xr.apply_ufunc(is_mono_equivalent, int(phi_rcp.attrs["n_particles"]),
                              phi_rcp.Rr, phi_rcp.Xs)
        return mono.transpose("Rr", "Xs")
    return (phi_rcp.delta == 0.0) & (phi_rcp.delta_err == 0.0)


def _ok_values(phi_rcp: xr.Dataset) -> xr.DataArray:
    return phi_rcp.phi_j.where(phi_rcp.status == STATUS_OK)


def _welch(sample: np.ndarray, mono: np.ndarray) -> tuple[float, float]:
    sample, mono = sample[np.isfinite(sample)], mono[np.isfinite(mono)]
    if sample.size < 2 or mono.size < 2:
        return np.nan, np.nan
    if np.var(sample) == 0.0 and np.var(mono) == 0.0:
        return np.nan, np.nan  # no scatter at all: the test is undefined
    from scipy import stats  # here: ~0.3 s to import, which a jam job need not pay

    result = stats.ttest_ind(sample, mono, equal_var=False)
    return float(result.statistic), float(result.pvalue)


def valley_verdict(phi_rcp: xr.Dataset, is_mono: xr.DataArray | None = None) -> xr.Dataset:
    """The verdict on every (Rr, Xs) point of the aggregate dataset.

    Returns a Dataset on (Rr, Xs) with ``phi_s``, ``n_seeds`` (seeds with status ok),
    ``delta``, ``delta_err`` (from the aggregate), ``phi_j_sd`` (per-seed scatter),
    ``t_stat``, ``p_value`` (Welch, point vs mono) and ``significant``
    (|Delta| > 2 SE), plus ``is_mono``. ``is_mono`` defaults to ``mono_equivalent``.

    Raises ValueError if no grid point is mono-equivalent (no reference packings).
    """
    for name in ("phi_j", "status", "delta", "delta_err", "phi_s"):
        if name not in phi_rcp:
            raise ValueError(f"phi_rcp must hold {name!r} (the aggregate's schema)")
    mono = mono_equivalent(phi_rcp) if is_mono is None else is_mono.astype(bool)
    if not bool(mono.any()):
        raise ValueError("phi_rcp has no mono-equivalent grid point (R_r = 1 or X_s = 0)")
    ok = _ok_values(phi_rcp)
    ref = np.argwhere(mono.values)[0]
    mono_values = ok.isel(Rr=int(ref[0]), Xs=int(ref[1])).values
    t_stat = np.full(mono.shape, np.nan)
    p_value = np.full(mono.shape, np.nan)
    for a in range(mono.shape[0]):
        for b in range(mono.shape[1]):
            if not mono.values[a, b]:
                t_stat[a, b], p_value[a, b] = _welch(ok.isel(Rr=a, Xs=b).values, mono_values)
    n_seeds = ok.notnull().sum("seed").astype(np.int64)
    delta = phi_rcp.delta.where(~mono, 0.0).where(phi_rcp.delta.notnull() | mono)
    delta_err = phi_rcp.delta_err
    significant = (np.abs(delta) > 2.0 * delta_err) & ~mono
    out = xr.Dataset(
        {
            "phi_s": phi_rcp.phi_s,
            "n_seeds": n_seeds,
            "delta": delta,
            "delta_err": delta_err,
            "phi_j_sd": ok.std("seed", ddof=1).where(n_seeds >= 2),
            "t_stat": (("Rr", "Xs"), t_stat),
            "p_value": (("Rr", "Xs"), p_value),
            "significant": significant.fillna(False).astype(bool),
            "is_mono": mono,
        },
        coords={"Rr": phi_rcp.Rr, "Xs": phi_rcp.Xs},
    )
    out["phi_mono"] = xr.DataArray(float(np.nanmean(mono_values))
                                   if np.isfinite(mono_values).any() else np.nan)
    return out


@dataclass(frozen=True)
class ValleyMinimum:
    """The deepest simulated point of the verdict (non-mono points only)."""

    delta: float
    delta_err: float
    size_ratio: float
    x_small: float
    n_seeds: int
    p_value: float
    significant: bool
    sd: float


def deepest_point(verdict: xr.Dataset) -> ValleyMinimum | None:
    """The non-mono point with the smallest Delta, or None if no point has a Delta."""
    delta = verdict.delta.where(~verdict.is_mono)
    if not bool(delta.notnull().any()):
        return None
    flat = int(np.nanargmin(delta.values))
    a, b = np.unravel_index(flat, delta.shape)
    at = verdict.isel(Rr=int(a), Xs=int(b))
    return ValleyMinimum(
        delta=float(at.delta), delta_err=float(at.delta_err),
        size_ratio=float(at.Rr), x_small=float(at.Xs), n_seeds=int(at.n_seeds),
        p_value=float(at.p_value), significant=bool(at.significant), sd=float(at.phi_j_sd),
    )


def pooled_sd(verdict: xr.Dataset) -> float:
    """Pooled per-seed standard deviation of phi_J over the distinct simulated points.

    sqrt(sum (n_i - 1) s_i^2 / sum (n_i - 1)); the mono point counts once. NaN when no
    point has two seeds.
    """
    keep = ~verdict.is_mono
    ref = np.argwhere(verdict.is_mono.values)
    keep.values[tuple(ref[0])] = True  # the mono packings, once
    n = verdict.n_seeds.where(keep & verdict.phi_j_sd.notnull()).values
    sd = verdict.phi_j_sd.values
    good = np.isfinite(n) & (n >= 2)
    if not good.any():
        return np.nan
    return float(np.sqrt(np.sum((n[good] - 1) * sd[good] ** 2) / np.sum(n[good] - 1)))


def _seeds_for_paper_depth(sd: float, phi_mono: float) -> int:
    # two independent means of n seeds at per-seed scatter sd: sd_Delta = sqrt(2) sd/phi_m
    return seeds_for_n_sigma(math.sqrt(2.0) * sd / phi_mono, PAPER_DEPTH)


def verdict_summary(verdict: xr.Dataset) -> str:
    """A few lines for a log: min Delta, where, significance, the paper, seeds needed."""
    lines = []
    low = deepest_point(verdict)
    phi_mono = float(verdict.phi_mono)
    sd = pooled_sd(verdict)
    n_sig = int(verdict.significant.sum())
    n_points = int((~verdict.is_mono).sum())
    if low is None:
        lines.append("valley: no simulated binary point has a Delta (none converged)")
    else:
        word = "significant" if low.significant else "not significant"
        lines.append(
            f"valley: min Delta = {low.delta:.3e} +- {low.delta_err:.1e} (SE, {low.n_seeds} "
            f"seeds) at R_r = {low.size_ratio:g}, X_s = {low.x_small:g}: {word} at 2 SE "
            f"(Welch p = {low.p_value:.2g}); {n_sig} of {n_points} binary points have "
            f"|Delta| > 2 SE, {int(((verdict.delta < 0) & verdict.significant).sum())} of "
            "them negative"
        )
    lines.append(f"paper: Delta = {PAPER_DEPTH:.1e} with per-configuration s.d. "
                 f"{PAPER_SD:.1e} (5 seeds)")
    if np.isfinite(sd) and np.isfinite(phi_mono):
        n_paper = _seeds_for_paper_depth(sd, phi_mono)
        lines.append(
            f"measured per-seed s.d. of phi_J (pooled) = {sd:.2e} (mono phi_J = "
            f"{phi_mono:.5f}): {n_paper} seeds per point make the paper's depth a 3-sigma "
            f"difference (the paper's s.d. would need "
            f"{_seeds_for_paper_depth(PAPER_SD, phi_mono)})"
        )
    else:
        lines.append("measured per-seed s.d.: undefined (fewer than 2 seeds at every point)")
    return "\n".join(lines)


def valley_dataset(phi_rcp: xr.Dataset) -> xr.Dataset:
    """The verdict of :func:`valley_verdict` with its :func:`verdict_summary` lines.

    Returns the verdict Dataset (same variables) with the global attributes
    ``summary`` (the lines joined by newlines), ``paper_depth`` and ``paper_sd``, and
    the aggregate's provenance (``git_commit``, ``config_json``, ``n_particles``, ...)
    carried over. Raises as :func:`valley_verdict`.
    """
    verdict = valley_verdict(phi_rcp)
    verdict.attrs.update(phi_rcp.attrs)
    verdict.attrs.update({"summary": verdict_summary(verdict), "paper_depth": PAPER_DEPTH,
                          "paper_sd": PAPER_SD})
    return verdict
