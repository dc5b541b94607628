"""The friction study's aggregate: results/friction.nc from its packing files.

Layout (dimensions point, mu, seed; and variant, mu, seed for the protocol variants):

* per packing: phi_j, phi_j_err, phi_onset, phi_onset_err, z_all, z_backbone
  (frictional rattler rule), sliding_fraction, mobilisation, pressure, max_overlap,
  q6, crystal_fraction, n_rattlers, cpu_seconds, force_evaluations, status;
* per (point, mu): n_ok, phi_j_mean, phi_j_sd, phi_j_sem, z_backbone_mean,
  z_backbone_sem, sliding_fraction_mean, phi_onset_mean, cpu_seconds_median, and Delta = (phi_b -
  phi_mono)/phi_mono paired by seed with its SE (``delta``, ``delta_err``; NaN with
  fewer than 2 pairs);
* variants: ``variant_phi_j`` (variant, mu, seed) of mono, and ``variant_shift`` +-
  ``variant_shift_err``: the mean paired change of phi_J against the reference
  protocol, beside ``phi_j_sd`` (the per-seed scatter it is to be compared with);
* Silbert, Soft Matter 6, 2918 (2010), Table I (second hand, docs/dem.md):
  ``silbert_phi_c`` and ``silbert_z_c`` on the mu axis (NaN where the table has no mu);
* the theory: Zaccone's scheme (``theory.closures.original`` of the config) with the
  measured mono z_backbone at each mu as its stopping contact number:
  ``theory_phi_mono`` (mu) and ``theory_delta`` (point, mu).

Units: dimensionless; pressure eps/d_l^3; CPU seconds of one thread.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..status import STATUS_FLAGS

#: Silbert (2010), Table I: mu -> (phi_c, z_c), packings decompressed toward jamming.
SILBERT = {0.0: (0.639, 5.96), 0.001: (0.638, 5.93), 0.01: (0.634, 5.76),
           0.1: (0.614, 5.17), 0.2: (0.595, 4.60), 0.5: (0.574, 4.22),
           1.0: (0.556, 3.98), 10.0: (0.544, 3.88)}
#: the paper's claimed depth of the valley (relative), for the Delta panel.
PAPER_DELTA = -1.7e-3
#: per-packing variables read from each file.
PER_PACKING = ("phi_j", "phi_j_err", "phi_onset", "phi_onset_err", "z_all", "z_backbone",
               "sliding_fraction", "mobilisation", "pressure", "max_overlap", "q6",
               "crystal_fraction", "n_rattlers", "cpu_seconds", "force_evaluations")


def read_record(path: str | Path) -> tuple[tuple, dict[str, Any]]:
    """(group, R_r, X_s, mu, seed) and the per-packing values of one friction file.

    The group is the file's folder (``friction`` or ``friction-<variant>``), mu the
    ``friction_mu`` its settings record. Raises KeyError for a file of another
    protocol (no ``friction_mu``).
    """
    path = Path(path)
    with xr.open_dataset(path) as ds:
        settings = json.loads(ds.attrs["settings_json"])
        record = {name: float(ds[name].values.item()) for name in PER_PACKING}
        record["status"] = int(ds.status.values.item())
        record["status_reason"] = str(ds.status_reason.values.item())
        key = (path.parent.name, float(ds.Rr[0]), float(ds.Xs[0]),
               float(settings["friction_mu"]), int(ds.seed[0]))
    return key, record


def _cells(shape: tuple[int, ...]) -> dict[str, np.ndarray]:
    out = {name: np.full(shape, np.nan) for name in PER_PACKING}
    out["status"] = np.full(shape, STATUS_FLAGS["missing"], dtype=np.int8)
    return out


def _place(records, group, points, mus, seeds):
    shape = (len(points), len(mus), len(seeds))
    data = _cells(shape)
    for a, (rr, xs) in enumerate(points):
        for b, mu in enumerate(mus):
            for c, seed in enumerate(seeds):
                found = records.get((group, rr, xs, mu, seed))
                if found is None:
                    continue
                for name in PER_PACKING:
                    data[name][a, b, c] = found[name]
                data["status"][a, b, c] = found["status"]
    return data


def paired_delta(phi: xr.DataArray) -> tuple[xr.DataArray, xr.DataArray]:
    """Delta = (phi - phi of point 0)/phi of point 0, mean over seeds paired by seed, and
    its SE; NaN where fewer than 2 seeds pair. ``phi``: (point, mu, seed), NaN = absent."""
    paired = (phi - phi.isel(point=0)) / phi.isel(point=0)
    n_pairs = paired.notnull().sum("seed")
    mean = paired.mean("seed").where(n_pairs >= 2)
    err = (paired.std("seed", ddof=1) / np.sqrt(n_pairs)).where(n_pairs >= 2)
    return mean, err


def theory_with_z(closure, z_j: np.ndarray, points: Sequence[tuple[float, float]],
                  phi_cp: float) -> tuple[np.ndarray, np.ndarray]:
    """Zaccone's phi_RCP of mono and Delta at ``points`` with z_target = each z_j.

    Returns (phi_mono (mu,), delta (point, mu)); NaN where z_j is NaN or the scheme
    has no root. Raises nothing for a bad z (it becomes NaN).
    """
    from ..theory.zaccone import relative_excess, solve_rcp_mono

    phi_mono = np.full(len(z_j), np.nan)
    delta = np.full((len(points), len(z_j)), np.nan)
    for b, z in enumerate(z_j):
        if not (math.isfinite(z) and z > 0):
            continue
        try:
            phi_mono[b] = solve_rcp_mono(closure, z_target=float(z), phi_cp=phi_cp)
            for a, (rr, xs) in enumerate(points):
                delta[a, b] = float(relative_excess(closure, rr, xs, z_target=float(z),
                                                    phi_cp=phi_cp))
        except ValueError:
            continue
    return phi_mono, delta


def friction_dataset(config: Mapping[str, Any], records: Mapping[tuple, Mapping[str, Any]]
                     ) -> xr.Dataset:
    """The dataset of the module docstring from ``records`` (:func:`read_record`'s)."""
    from ..config import closures_from_config

    section = config["friction"]
    points = [(float(p["size_ratio"]), float(p["x_small"])) for p in section["points"]]
    if (1.0, 0.0) not in points:
        points = [(1.0, 0.0), *points]
    mus = sorted({*map(float, section["mono_mu"]), *map(float, section["delta_mu"])})
    seeds = sorted({*map(int, section["mono_seeds"]), *map(int, section["delta_seeds"])})
    dims = ("point", "mu", "seed")
    data = _place(records, "friction", points, mus, seeds)
    ds = xr.Dataset({name: (dims, values) for name, values in data.items()},
                    coords={"point": np.arange(len(points)), "mu": mus, "seed": seeds})
    ds = ds.assign_coords(size_ratio=("point", [p[0] for p in points]),
                          x_small=("point", [p[1] for p in points]))
    ok = ds.status == STATUS_FLAGS["ok"]
    phi = ds.phi_j.where(ok)
    ds["n_ok"] = ok.sum("seed").astype(np.int32)
    enough = ds.n_ok >= 2
    ds["phi_j_mean"] = phi.mean("seed")
    ds["phi_j_sd"] = phi.std("seed", ddof=1).where(enough)
    ds["phi_j_sem"] = ds.phi_j_sd / np.sqrt(ds.n_ok.where(enough))
    z = ds.z_backbone.where(ok)
    ds["z_backbone_mean"] = z.mean("seed")
    ds["z_backbone_sem"] = (z.std("seed", ddof=1) / np.sqrt(ds.n_ok)).where(enough)
    ds["sliding_fraction_mean"] = ds.sliding_fraction.where(ok).mean("seed")
    ds["phi_onset_mean"] = ds.phi_onset.where(ok).mean("seed")
    ds["cpu_seconds_median"] = ds.cpu_seconds.where(ok).median("seed")
    ds["delta"], ds["delta_err"] = paired_delta(phi)
    ds["silbert_phi_c"] = ("mu", [SILBERT.get(mu, (math.nan,) * 2)[0] for mu in mus])
    ds["silbert_z_c"] = ("mu", [SILBERT.get(mu, (math.nan,) * 2)[1] for mu in mus])

    variants = list(section["variants"])
    if variants:
        vmus = [mu for mu in mus if mu in {float(m) for m in section["variant_mu"]}]
        vdata = [_place(records, f"friction-{label}", [(1.0, 0.0)], mus, seeds)
                 for label in variants]
        vphi = np.stack([v["phi_j"][0] for v in vdata])
        vok = np.stack([v["status"][0] for v in vdata]) == STATUS_FLAGS["ok"]
        ds = ds.assign_coords(variant=variants)
        ds["variant_phi_j"] = (("variant", "mu", "seed"), np.where(vok, vphi, np.nan))
        ds["variant_cpu_seconds"] = (("variant", "mu", "seed"),
                                     np.stack([v["cpu_seconds"][0] for v in vdata]))
        shift = ds.variant_phi_j - phi.isel(point=0)
        n_pairs = shift.notnull().sum("seed")
        ds["variant_shift"] = shift.mean("seed").where(n_pairs >= 2)
        ds["variant_shift_err"] = (shift.std("seed", ddof=1) / np.sqrt(n_pairs)).where(
            n_pairs >= 2)
        ds.attrs["variant_mu"] = json.dumps(vmus)
        ds.attrs["variant_settings"] = json.dumps(dict(section["variants"]), sort_keys=True)

    theory = config["theory"]
    closure = closures_from_config(theory)["original"]
    z_mono = ds.z_backbone_mean.isel(point=0).values
    phi_mono, delta = theory_with_z(closure, z_mono, points, float(theory["phi_cp"]))
    ds["theory_phi_mono"] = ("mu", phi_mono)
    ds["theory_delta"] = (("point", "mu"), delta)
    ds.attrs["paper_delta"] = PAPER_DELTA
    return ds


def summary_lines(ds: xr.Dataset) -> list[str]:
    """The ``name=value`` lines docs/verdict.md quotes: one per (point, mu) with data,
    one per variant and mu."""
    lines = []
    for a in range(ds.sizes["point"]):
        rr, xs = float(ds.size_ratio[a]), float(ds.x_small[a])
        for mu in ds.mu.values:
            p = ds.sel(mu=mu).isel(point=a)
            if int(p.n_ok) == 0:
                continue
            lines.append(
                f"friction Rr={rr:g} Xs={xs:g} mu={mu:g} n_ok={int(p.n_ok)} "
                f"phi_j={float(p.phi_j_mean):.5f} sd={float(p.phi_j_sd):.2e} "
                f"phi_onset={float(p.phi_onset_mean):.5f} "
                f"sem={float(p.phi_j_sem):.1e} z_backbone={float(p.z_backbone_mean):.3f} "
                f"sliding={float(p.sliding_fraction_mean):.3f} delta={float(p.delta):+.2e} "
                f"delta_err={float(p.delta_err):.1e} silbert_phi_c="
                f"{float(ds.silbert_phi_c.sel(mu=mu)):.3f} theory_phi="
                f"{float(ds.theory_phi_mono.sel(mu=mu)):.4f} theory_delta="
                f"{float(ds.theory_delta.sel(mu=mu).isel(point=a)):+.2e} "
                f"cpu_median={float(p.cpu_seconds_median):.3g}")
    if "variant" in ds.coords:
        for label in ds.variant.values:
            for mu in ds.mu.values:
                v = ds.sel(variant=label, mu=mu)
                if not np.isfinite(float(v.variant_shift)):
                    continue
                lines.append(f"friction variant={label} mu={mu:g} shift="
                             f"{float(v.variant_shift):+.2e} shift_err="
                             f"{float(v.variant_shift_err):.1e} sd="
                             f"{float(ds.phi_j_sd.sel(mu=mu).isel(point=0)):.1e}")
    return lines


def write_friction(config: Mapping[str, Any], files: Sequence[str | Path],
                   path: str | Path) -> Path:
    """results/friction.nc from the study's packing files; prints :func:`summary_lines`
    on stderr. A planned packing whose file is absent is NaN with status "missing".
    Raises KeyError for a file of another protocol."""
    from ..io import provenance_attrs, write_dataset

    records = dict(read_record(f) for f in files)
    ds = friction_dataset(config, records)
    lines = summary_lines(ds)
    ds.attrs.update(provenance_attrs("loosejam friction study: phi_J(mu) and Delta of "
                                     "frictional spheres", dict(config)))
    ds.attrs["summary"] = "\n".join(lines)
    for line in lines:
        print(line, file=sys.stderr)
    return write_dataset(ds, path)
