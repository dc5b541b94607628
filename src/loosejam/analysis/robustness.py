"""The robustness study: Delta of near-mono points under every protocol (issue 16).

Input: one small dataset per packing (``loosejam.jamming.jam_dataset`` layout, length-1
dimensions Rr, Xs, seed, the protocol in the attribute ``protocol``). Output: one
dataset with dimensions (point, protocol, seed):

* per packing: phi_j, status, z_all, z_backbone, q6, crystal_fraction, max_overlap,
  pressure, cpu_seconds, force_evaluations;
* per (point, protocol): ``delta`` = (mean phi_J - mono mean)/mono mean, paired by seed
  (only seeds where both packings are ok; Delta is then the mean of the per-seed
  differences over the mono mean), ``delta_err`` its standard error over those seeds
  (SD/sqrt(n), the pairing removes the start's common noise if there is any),
  ``paper_depth_sigma`` = (delta - (-1.7e-3))/delta_err (how many standard errors the
  paper's valley depth lies from the measurement; positive: the paper's valley is
  deeper than measured), ``phi_j_mean`` and ``phi_j_sd`` the per-seed mean and SD
  (the paper states an SD of 1.3e-4), ``n_ok``;
* the attribute ``summary``: one line per protocol (:func:`summary_lines`), the head of
  ``figures/robustness.csv``.

Units: packing fractions and Delta dimensionless; pressure eps/d_l^3.
The mono point (first point) has delta = 0 and NaN errors by definition.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["PAPER_DELTA", "PAPER_SD", "PER_PACKING", "describe", "robustness_dataset",
           "summarise", "summary_lines"]

#: the paper's valley depth Delta and the per-point s.d. it states (five samples, N = 5000).
PAPER_DELTA = -1.7e-3
PAPER_SD = 1.3e-4
#: per-packing variables copied from the packing files.
PER_PACKING = ("phi_j", "status", "z_all", "z_backbone", "q6", "crystal_fraction",
               "max_overlap", "pressure", "cpu_seconds", "force_evaluations")


def _key(x: float) -> float:
    return round(float(x), 9)


def robustness_dataset(packings: Iterable[xr.Dataset], points: Sequence[Mapping[str, float]],
                       protocols: Sequence[str], seeds: Sequence[int],
                       n_particles: int) -> xr.Dataset:
    """Assemble the (point, protocol, seed) dataset and its per-point statistics.

    ``packings``: datasets of single packings (attribute ``protocol``; coordinates Rr,
    Xs, seed of length 1), one per (point, protocol, seed); the point of a packing is
    matched by its (Rr, Xs) coordinates (a mono-equivalent point such as X_s = 0 is
    looked up as given). ``points``: mappings with size_ratio, x_small, mono first.
    Raises ValueError for a missing or duplicate packing, or one not in the design.
    """
    points = [(float(p["size_ratio"]), float(p["x_small"])) for p in points]
    protocols, seeds = list(protocols), [int(s) for s in seeds]
    shape = (len(points), len(protocols), len(seeds))
    data = {name: np.full(shape, np.nan) for name in PER_PACKING}
    seen = np.zeros(shape, dtype=bool)
    index = {(_key(r), _key(x)): k for k, (r, x) in enumerate(points)}
    for ds in packings:
        protocol = str(ds.attrs["protocol"])
        r, x, s = float(ds["Rr"][0]), float(ds["Xs"][0]), int(ds["seed"][0])
        try:
            where = (index[(_key(r), _key(x))], protocols.index(protocol), seeds.index(s))
        except (KeyError, ValueError):
            raise ValueError(f"packing Rr={r} Xs={x} seed={s} protocol={protocol} "
                             "is not in the design") from None
        if seen[where]:
            raise ValueError(f"duplicate packing Rr={r} Xs={x} seed={s} protocol={protocol}")
        seen[where] = True
        for name in PER_PACKING:
            data[name][where] = float(ds[name].values.reshape(-1)[0])
    if not seen.all():
        k = np.argwhere(~seen)[0]
        raise ValueError(f"missing packing point={points[k[0]]} protocol={protocols[k[1]]} "
                         f"seed={seeds[k[2]]}")
    dims = ("point", "protocol", "seed")
    out = xr.Dataset(
        {name: (dims, values) for name, values in data.items()},
        coords={
            "point": np.arange(len(points)),
            "protocol": np.array(protocols, dtype=object),
            "seed": np.array(seeds),
            "size_ratio": ("point", np.array([p[0] for p in points])),
            "x_small": ("point", np.array([p[1] for p in points])),
        },
    )
    out["status"] = out["status"].astype(np.int8)
    stats = summarise(out["phi_j"].values, out["status"].values)
    for name, values in stats.items():
        out[name] = (("point", "protocol"), values)
    out["delta"].attrs["comment"] = (
        "(mean phi_J - mono mean)/mono mean under the same protocol, paired by seed: the "
        "mean over the seeds where both packings are ok of (phi_J - phi_J,mono)/mono mean")
    out["delta_err"].attrs["comment"] = (
        "standard error of delta, paired by seed: SD of the per-seed differences / sqrt(n)")
    out["paper_depth_sigma"].attrs["comment"] = (
        f"(delta - ({PAPER_DELTA}))/delta_err: standard errors between the paper's valley "
        "depth and the measurement")
    out.attrs.update({"n_particles": int(n_particles), "paper_delta": PAPER_DELTA,
                      "paper_sd": PAPER_SD, "summary": "\n".join(summary_lines(out))})
    return out


def summary_lines(ds: xr.Dataset) -> list[str]:
    """One line per protocol: where Delta is resolved (beyond 2 SE) and the scatter.

    ``ds``: a dataset with the per-(point, protocol) variables of :func:`summarise` and
    the coordinate ``protocol``; point 0 is the mono reference. Ranges skip NaN (a point
    with fewer than two paired seeds has none); a protocol without any reads "n/a".
    """
    def span(values: np.ndarray, fmt: str) -> str:
        values = values[np.isfinite(values)]
        if not values.size:
            return "n/a"
        return f"{values.min():{fmt}} to {values.max():{fmt}}"

    lines = []
    for q, protocol in enumerate(ds["protocol"].values):
        delta = ds["delta"].values[1:, q]
        err = ds["delta_err"].values[1:, q]
        below = int(np.sum(delta + 2 * err < 0))
        above = int(np.sum(delta - 2 * err > 0))
        lines.append(
            f"{protocol}: {int(ds['n_ok'].values[:, q].min())} seeds per point ok; Delta "
            f"< -2 SE at {below} and > +2 SE at {above} of {delta.size} binary points; the "
            f"paper's {PAPER_DELTA:g} lies "
            f"{span(ds['paper_depth_sigma'].values[1:, q], '.1f')} SE from Delta; per-seed "
            f"s.d. {span(ds['phi_j_sd'].values[:, q], '.1e')} (paper: {PAPER_SD:g})")
    return lines


def _span(d: xr.Dataset, name: str, fmt: str = ".2g") -> str:
    v = d[name].values
    return f"{np.nanmin(v):{fmt}} to {np.nanmax(v):{fmt}}"


def describe(ds: xr.Dataset) -> list[str]:
    """The per-protocol facts behind the verdict's prose, one line per protocol.

    Per protocol, over all packings: status values, largest Q6 and crystal-like fraction
    (%), the mean crystal-like fraction of the mono and of the binary packings (%), the
    mono packings' correlation of phi_J with the crystal-like fraction and its slope (a
    least-squares line; NaN with fewer than three mono packings or no spread), the
    ranges of pressure (eps/d_l^3), of the largest overlap h = 1 - r/sigma_ij and of the
    backbone Z, the force evaluations and CPU seconds summed and the CPU seconds' range
    per packing, the mono mean's offset to the first protocol's, and how many distinct
    phi_J values the packings take (a stopping rule read on a sample grid takes few).
    ``ds``: a dataset of :func:`robustness_dataset`. Raises KeyError if a variable is
    missing.
    """
    lines = []
    reference = float(ds["phi_j_mean"].values[0, 0])
    for q, protocol in enumerate(ds["protocol"].values):
        d = ds.isel(protocol=q)
        cf, phi = d["crystal_fraction"].values, d["phi_j"].values
        mono_cf, mono_phi = cf[0][np.isfinite(phi[0])], phi[0][np.isfinite(phi[0])]
        corr = slope = math.nan
        if mono_cf.size >= 3 and np.ptp(mono_cf) > 0 and np.ptp(mono_phi) > 0:
            corr = float(np.corrcoef(mono_cf, mono_phi)[0, 1])
            slope = float(np.polyfit(mono_cf, mono_phi, 1)[0])
        cpu = d["cpu_seconds"].values
        statuses = ",".join(str(int(v)) for v in np.unique(d["status"].values[np.isfinite(
            d["status"].values)]))
        distinct = np.unique(np.round(phi[np.isfinite(phi)], 12)).size
        lines.append(
            f"{protocol}: status {statuses}; q6 max {np.nanmax(d['q6'].values):.3f}; "
            f"crystal-like fraction max {100 * np.nanmax(cf):.2f} %, mean mono "
            f"{100 * np.nanmean(cf[0]):.2f} % binary {100 * np.nanmean(cf[1:]):.2f} %; mono "
            f"corr(fraction, phi_J) {corr:+.2f}, slope {slope:+.3f}; pressure "
            f"{_span(d, 'pressure')}; max_overlap {_span(d, 'max_overlap')}; z_backbone "
            f"{_span(d, 'z_backbone', '.3f')}; force evaluations "
            f"{np.nansum(d['force_evaluations'].values):.3e}; cpu {np.nansum(cpu):.0f} s "
            f"({np.nanmin(cpu):.0f} to {np.nanmax(cpu):.0f} per packing); mono mean "
            f"{float(d['phi_j_mean'].values[0]) - reference:+.5f} from "
            f"{ds['protocol'].values[0]}; {distinct} distinct phi_J of {np.isfinite(phi).sum()}")
    return lines


def summarise(phi: np.ndarray, status: np.ndarray) -> dict[str, np.ndarray]:
    """Per-(point, protocol) statistics of phi_J[point, protocol, seed].

    Returns delta, delta_err, paper_depth_sigma (paired by seed; see the module
    docstring), phi_j_mean and phi_j_sd (per-seed mean and SD, ddof = 1) and n_ok.
    Point 0 is the mono reference (delta 0, errors NaN). Packings with status != 0 are left out.
    Raises ValueError unless phi and status have the same 3-D shape.
    """
    phi, status = np.asarray(phi, float), np.asarray(status)
    if phi.ndim != 3 or phi.shape != status.shape:
        raise ValueError(f"phi and status must share a 3-D shape, got {phi.shape}, "
                         f"{status.shape}")
    ok = (status == 0) & np.isfinite(phi)
    n_points, n_protocols, _ = phi.shape
    out = {name: np.full((n_points, n_protocols), np.nan)
           for name in ("delta", "delta_err", "paper_depth_sigma", "phi_j_mean",
                        "phi_j_sd")}
    out["n_ok"] = ok.sum(axis=2).astype(np.int64)
    for q in range(n_protocols):
        mono_ok = ok[0, q]
        mono_mean = phi[0, q][mono_ok].mean() if mono_ok.any() else math.nan
        for k in range(n_points):
            good = ok[k, q]
            if good.any():
                out["phi_j_mean"][k, q] = phi[k, q][good].mean()
            if good.sum() >= 2:
                out["phi_j_sd"][k, q] = phi[k, q][good].std(ddof=1)
            if k == 0:
                out["delta"][k, q] = 0.0
                continue
            both = good & mono_ok
            if not both.any():
                continue
            diff = (phi[k, q][both] - phi[0, q][both]) / mono_mean
            out["delta"][k, q] = diff.mean()
            if diff.size >= 2:
                err = diff.std(ddof=1) / math.sqrt(diff.size)
                out["delta_err"][k, q] = err
                if err > 0:
                    out["paper_depth_sigma"][k, q] = (diff.mean() - PAPER_DELTA) / err
    return out


def table(ds: xr.Dataset) -> list[dict[str, Any]]:
    """Rows (size_ratio, x_small, protocol, delta, delta_err, paper_depth_sigma,
    phi_j_mean, phi_j_sd, n_ok) of a robustness dataset, for the aggregate's log."""
    rows = []
    for k in range(ds.sizes["point"]):
        for q, protocol in enumerate(ds["protocol"].values):
            rows.append({
                "size_ratio": float(ds["size_ratio"][k]), "x_small": float(ds["x_small"][k]),
                "protocol": str(protocol),
                **{name: float(ds[name][k, q]) for name in
                   ("delta", "delta_err", "paper_depth_sigma", "phi_j_mean", "phi_j_sd")},
                "n_ok": int(ds["n_ok"][k, q]),
            })
    return rows


def write_robustness(paths: Sequence[str], config: Mapping[str, Any], out: str) -> xr.Dataset:
    """Read the packing files ``paths``, build the dataset, write it to ``out``.

    ``config``: the validated workflow config (its ``robustness`` section is the
    design; the whole config goes into the provenance attributes). The write is atomic
    (:func:`loosejam.io.write_dataset`'s rules); delta_err's long_name says that it is
    paired by seed. Returns the dataset. Raises ValueError as
    :func:`robustness_dataset`.
    """
    import os
    import tempfile
    from pathlib import Path

    from ..io import apply_schema, provenance_attrs

    design = config["robustness"]
    packings = []
    for path in paths:
        with xr.open_dataset(path) as f:
            packings.append(f.load())
    ds = robustness_dataset(packings, design["points"], design["protocols"], design["seeds"],
                            design["n_particles"])
    ds.attrs.update(provenance_attrs("loosejam robustness study: Delta under each protocol",
                                     dict(config)))
    ds = apply_schema(ds)
    ds["delta_err"].attrs["long_name"] = "standard error of Delta, paired by seed"
    target = Path(out)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=target.name + ".", suffix=".tmp", dir=target.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    for row in table(ds):
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                       for k, v in row.items()), file=sys.stderr)
    for line in describe(ds):
        print(line, file=sys.stderr)
    return ds


if __name__ == "__main__":  # python -m loosejam.analysis.robustness results/robustness.nc
    with xr.open_dataset(sys.argv[1] if len(sys.argv) > 1 else "results/robustness.nc") as f:
        print("\n".join(describe(f.load())))
