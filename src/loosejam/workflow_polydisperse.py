"""Entry points of the polydisperse study (rules/polydisperse.smk): files in, files out.

``snakemake --cores 2 polydisperse``: one DEM packing per (family, delta, seed) of the
config's ``polydisperse`` section (delta = 0 is one mono packing per seed, shared by
the families), the theory of every closure on a fine delta grid, the aggregate
results/polydisperse.nc and figures/polydisperse.pdf/.png. The protocol is the
``simulation`` section's (protocol, law, protocol_settings).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

#: family label of the shared delta = 0 packings
MONO_FAMILY = "mono"


def polydisperse_jobs(config: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The unique jobs {family, delta, seed} of the validated config (mono once per seed)."""
    section = config["polydisperse"]
    jobs = []
    if any(float(d) == 0.0 for d in section["polydispersity"]):
        jobs += [{"family": MONO_FAMILY, "delta": 0.0, "seed": int(s)}
                 for s in section["seeds"]]
    for family in section["families"]:
        for delta in section["polydispersity"]:
            if float(delta) == 0.0:
                continue
            jobs += [{"family": family, "delta": float(delta), "seed": int(s)}
                     for s in section["seeds"]]
    return jobs


def run_polydisperse_job(
    family: str, delta: float, seed: int, n_particles: int, placement: str,
    simulation: Mapping[str, Any], path: str | Path,
) -> Path:
    """One packing of the study, written atomically to ``path``.

    The sizes come from ``jamming.packing.diameters_for`` (mono for family "mono"),
    the protocol from ``simulation``. The file has length-1 dimensions (family,
    polydispersity, seed). Raises ValueError for an unsupported size set (before any
    work); a packing that does not converge is written with its status.
    """
    import numpy as np

    from .io import provenance_attrs, write_dataset
    from .jamming import jam_dataset, jam_packing, settings_for
    from .jamming.packing import diameters_for

    settings = settings_for(
        {"protocol": simulation["protocol"], "law": simulation["law"],
         **simulation["protocol_settings"]}
    )
    if family == MONO_FAMILY or float(delta) == 0.0:
        d = np.ones(int(n_particles))
    else:
        d = diameters_for(n_particles, seed, family, delta, placement=placement)
    result = jam_packing(1.0, 0.0, seed, n_particles, settings, diameters=d)
    ds = jam_dataset(result).squeeze(("Rr", "Xs"), drop=True)
    ds = ds.drop_vars(["n_small"]).expand_dims(family=[family], polydispersity=[float(delta)])
    ds = ds.transpose("family", "polydispersity", "seed")
    ds.attrs.update(provenance_attrs("loosejam: one packing of the polydisperse study"))
    ds.attrs["placement"] = placement
    out = write_dataset(ds, path)
    o = result.outcome
    print(f"[polydisperse] {family} delta={delta} seed={seed}: {o.status} "
          f"phi_j={o.phi_j:.7f} cpu={result.cpu_seconds:.1f}s {o.reason}", file=sys.stderr)
    return out


def write_polydisperse_theory(config: Mapping[str, Any], path: str | Path) -> Path:
    """The theory of the study (``theory.polydisperse``) -> a small netCDF at ``path``.

    ``config``: the validated config's ``theory`` and ``polydisperse`` sections (the
    Snakefile validates once; this function does not validate again).
    """
    from .io import provenance_attrs, write_dataset
    from .theory.polydisperse import polydisperse_theory_dataset

    section, theory = config["polydisperse"], config["theory"]
    ds = polydisperse_theory_dataset(
        section["families"], section["polydispersity"], section["closures"],
        n_fine=section["theory_points"], phi_cp=theory["phi_cp"],
        z_target=theory["z_target"], rules_phi_mono=theory["rules_phi_mono"],
    )
    # The same theory for the packings' own N diameters (quantiles, truncated tails):
    # how much the finite size set moves phi_RCP from the untruncated family's.
    import numpy as np

    from .jamming.packing import diameters_for
    from .theory.mixture import phi_rcp_mixture

    n = int(section["n_particles"])
    sizes = np.full((ds.sizes["closure"], ds.sizes["family"], ds.sizes["polydispersity"]),
                    np.nan)
    for b, family in enumerate(section["families"]):
        for c, delta in enumerate(section["polydispersity"]):
            d = diameters_for(n, 1, family, delta) if delta > 0 else np.ones(n)
            weights = np.full(n, 1.0 / n)
            for a, closure in enumerate(section["closures"]):
                sizes[a, b, c] = phi_rcp_mixture(d, weights, closure, theory["phi_cp"],
                                                 theory["z_target"])
    ds["phi_rcp_sizes"] = (("closure", "family", "polydispersity"), sizes)
    ds.attrs.update(provenance_attrs("loosejam: theory of the polydisperse study", config))
    return write_dataset(ds, path)


PER_PACKING = ("phi_j", "phi_j_err", "status", "z_all", "z_backbone", "n_rattlers",
               "crystal_fraction", "q6", "force_evaluations", "cpu_seconds",
               "realised_polydispersity", "realised_skewness")


def write_polydisperse(
    config: Mapping[str, Any], files: list[str | Path], theory_path: str | Path,
    path: str | Path,
) -> Path:
    """results/polydisperse.nc: every packing on (family, polydispersity, seed), the
    statistics of ``analysis.polydisperse`` and the theory of ``theory_path``.

    A packing whose file is absent has status 3 ("missing") and NaN values. Prints
    one summary line per point (the table the docs quote). ``config``: the validated
    config's sections (the Snakefile validates once; this function does not again).
    """
    import numpy as np
    import xarray as xr

    from .analysis.polydisperse import polydisperse_statistics
    from .io import provenance_attrs, write_dataset
    from .status import STATUS_FLAGS, status_attrs

    section = config["polydisperse"]
    families = list(section["families"])
    deltas = [float(d) for d in section["polydispersity"]]
    seeds = [int(s) for s in section["seeds"]]
    loaded = {}
    for file in files:
        with xr.open_dataset(file) as f:
            key = (str(f.family.values[0]), float(f.polydispersity[0]), int(f.seed[0]))
            loaded[key] = {n: f[n].values.item() for n in PER_PACKING}
            loaded[key]["status_reason"] = str(f.status_reason.values.item())
    shape = (len(families), len(deltas), len(seeds))
    data = {n: np.full(shape, np.nan) for n in PER_PACKING if n != "status"}
    status = np.full(shape, STATUS_FLAGS["missing"], dtype=np.int8)
    reason = np.full(shape, "never ran", dtype=object)
    for a, family in enumerate(families):
        for b, delta in enumerate(deltas):
            for c, seed in enumerate(seeds):
                found = loaded.get((MONO_FAMILY if delta == 0.0 else family, delta, seed))
                if found is None:
                    continue
                for name in data:
                    data[name][a, b, c] = found[name]
                status[a, b, c] = found["status"]
                reason[a, b, c] = found["status_reason"]
    dims = ("family", "polydispersity", "seed")
    ds = xr.Dataset({n: (dims, v) for n, v in data.items()},
                    coords={"family": families, "polydispersity": deltas, "seed": seeds})
    ds["status"] = (dims, status)
    ds["status"].attrs.update(status_attrs())
    ds["status_reason"] = (dims, reason)
    ds = polydisperse_statistics(ds)
    with xr.open_dataset(theory_path) as f:
        theory = f.load()
    ds = xr.merge([ds, theory.sel(family=families, polydispersity=deltas)],
                  combine_attrs="drop_conflicts")
    ds.attrs.update(provenance_attrs("loosejam: phi_J of polydisperse sphere packings (DEM) "
                                     "and the theory", config))
    ds.attrs.update({"n_particles": int(section["n_particles"]),
                     "placement": section["placement"],
                     "protocol": config["simulation"]["protocol"],
                     "law": config["simulation"]["law"]})
    out = write_dataset(ds, path)
    for family in families:
        for delta in deltas:
            p = ds.sel(family=family, polydispersity=delta)
            theory_line = " ".join(f"{c}={float(p.phi_rcp.sel(closure=c)):.5f}"
                                   for c in ds.closure.values)
            print(f"polydisperse family={family} delta={delta:g} n_ok={int(p.n_ok)} "
                  f"phi_j={float(p.phi_j_mean):.5f} se={float(p.phi_j_sem):.5f} "
                  f"Delta={float(p.delta):+.5f} se_paired={float(p.delta_err_paired):.5f} "
                  f"realised_delta={float(p.realised_polydispersity_mean):.4f} "
                  f"theory {theory_line} desmond_weeks={float(p.desmond_weeks_phi_rcp):.5f} "
                  f"santos={float(p.santos_phi_j):.5f}", file=sys.stderr)
    below = int(ds.below_mono_2se.sum())
    print(f"polydisperse: {below} point(s) below the mono phi_J by more than 2 SE", file=sys.stderr)
    return out
