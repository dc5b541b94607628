"""Entry points the Snakemake scripts call: files and parameters in, files out.

Each function here takes the validated config (or its section) and an output path,
calls the physics in the package, and writes one dataset through ``loosejam.io``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .config import closures_from_config, settings_values
from .io import provenance_attrs, write_dataset
from .status import STATUS_FLAGS, status_attrs
from .theory import fine_axes, theory_dataset


def write_theory(config: Mapping[str, Any], path: str | Path) -> Path:
    """Solve phi_RCP for every configured closure on the coarse and fine grids.

    ``config``: the validated config (``loosejam.config.validate_config``; at least its
    grid and theory sections). Writes ``path`` (netCDF4) atomically. Raises ValueError
    for a grid point without a root (naming the point).
    """
    theory, grid = config["theory"], config["grid"]
    fine = theory["fine_grid"]
    start = time.perf_counter()
    ds = theory_dataset(
        grid["size_ratio"],
        grid["x_small"],
        closures_from_config(theory),
        z_target=theory["z_target"],
        phi_cp=theory["phi_cp"],
        fine=fine_axes(
            fine["n_size_ratio"], fine["n_x_small"], fine["size_ratio_min"], fine["x_small_min"]
        ),
        rules_phi_mono=theory["rules_phi_mono"],
    )
    ds.attrs.update(provenance_attrs("loosejam theory: phi_RCP of binary spheres", config))
    out = write_dataset(ds, path)
    print(
        f"theory: {ds.sizes['closure']} closures on {ds.sizes['Rr']}x{ds.sizes['Xs']} and "
        f"{ds.sizes['Rr_fine']}x{ds.sizes['Xs_fine']} grids in "
        f"{time.perf_counter() - start:.2f} s -> {out}",
        file=sys.stderr,
    )
    return out


# --------------------------------------------------------------------------------------
# DEM fan-out: which packings to simulate, one job, and the aggregate.
# --------------------------------------------------------------------------------------

MONO_POINT = (1.0, 0.0)


def canonical_point(size_ratio: float, x_small: float, n_particles: int) -> tuple[float, float]:
    """The (R_r, X_s) simulated for a grid point: mono-equivalent points map to (1, 0).

    (R_r, 0), (R_r, 1), (1, X_s) and any X_s that rounds to no small or no large
    sphere at this N are the one-diameter packing (the box scale does not matter).
    """
    from .jamming import composition

    if composition(n_particles, size_ratio, x_small).is_mono:
        return MONO_POINT
    return (float(size_ratio), float(x_small))


def jam_points(config: Mapping[str, Any]) -> list[dict[str, float | int]]:
    """Unique (Rr, Xs, seed) jobs of the validated config, mono simulated once per seed."""
    grid, n = config["grid"], config["simulation"]["n_particles"]
    points = sorted({canonical_point(rr, xs, n) for rr in grid["size_ratio"]
                     for xs in grid["x_small"]})
    return [{"Rr": rr, "Xs": xs, "seed": int(seed)} for rr, xs in points
            for seed in grid["seeds"]]


def wants_positions(config: Mapping[str, Any], size_ratio: float, x_small: float) -> bool:
    """Whether the packing of this (canonical) point must keep its positions (Figure 2)."""
    n = config["simulation"]["n_particles"]
    wanted = {canonical_point(p["size_ratio"], p["x_small"], n)
              for p in config["simulation"]["save_positions"]}
    return (float(size_ratio), float(x_small)) in wanted


def run_jam_job(
    size_ratio: float, x_small: float, seed: int, simulation: Mapping[str, Any],
    save_positions: bool, path: str | Path, summary=None,
    attrs: Mapping[str, str] | None = None, diameters=None,
) -> Path:
    """One packing, written atomically to ``path``: the CLI's ``jam`` and the jam rule.

    ``simulation``: the validated config's ``simulation`` section (``validate_config``;
    this function does not validate again), from which the protocol's settings record
    is built, once.
    Progress lines go to sys.stderr; when done, ``summary_line`` (point, seed, status,
    phi_J, CPU seconds, force evaluations) is printed to each stream of ``summary``
    (default: sys.stdout, which Snakemake shows on the terminal).

    A packing that does not converge is written with its status; only an exception in
    the code itself (a bug) makes the job fail. ``attrs``: extra global attributes
    (the archive key, ``loosejam.archive``). ``diameters`` (N,): sizes of any
    distribution (``jamming.diameters_for``) instead of the binary (R_r, X_s).
    """
    from .jamming import jam_dataset, jam_packing, settings_for, summary_line

    settings = settings_for(settings_values(simulation))
    result = jam_packing(size_ratio, x_small, seed, simulation["n_particles"], settings,
                         diameters=diameters)
    ds = jam_dataset(result, save_positions=save_positions)
    ds.attrs.update(provenance_attrs("loosejam: one jammed packing"))
    ds.attrs.update(attrs or {})
    out = write_dataset(ds, path)
    line = summary_line(result)
    for stream in (sys.stdout,) if summary is None else summary:
        print(line, file=stream, flush=True)
    return out


class UnreadablePackings(RuntimeError):
    """Packing files that could not be read were removed; the message names them."""


def read_packing(file: str | Path) -> dict[str, Any] | None:
    """The aggregate's record of one packing file: its point and per-seed values.

    Returns {"point": (Rr, Xs, seed), name: value ...}, or None when the file cannot
    be read (truncated by a full disk or an interrupted copy, not netCDF, or lacking
    a variable): the file is then removed, so that the next ``snakemake`` run
    recomputes that packing, and one line naming it is printed to stderr.
    """
    import xarray as xr

    try:
        with xr.open_dataset(file) as ds:
            record = {name: ds[name].values.item() for name in [*PER_SEED, "status"]}
            record["status_reason"] = str(ds["status_reason"].values.item())
            record["point"] = (float(ds.Rr[0]), float(ds.Xs[0]), int(ds.seed[0]))
    except (OSError, ValueError, KeyError, IndexError, RuntimeError) as exc:
        Path(file).unlink(missing_ok=True)
        print(f"aggregate: {file} is unreadable ({type(exc).__name__}: "
              f"{' '.join(str(exc).split())[:120]}): removed, its points are 'missing'; "
              "rerun snakemake to recompute it", file=sys.stderr)
        return None
    return record


PER_SEED = ("phi_j", "phi_j_err", "phi_final", "pressure", "energy", "z_all", "z_backbone",
            "n_backbone", "n_rattlers", "n_rattlers_small", "n_rattlers_large",
            "isostatic_excess", "max_overlap", "q6", "crystal_fraction", "force_evaluations",
            "cpu_seconds", "n_small", "capped_minimisations")


def aggregate(config: Mapping[str, Any], files: list[str | Path], path: str | Path) -> Path:
    """Combine per-packing files into results/phi_rcp.nc on the configured grid.

    ``config``: the validated config (``validate_config``). Per-seed observables on
    (Rr, Xs, seed); a point whose file is absent is NaN with status "missing"; one
    that did not converge keeps its status and NaN phi_J. Over
    the seeds with status ok: ``phi_j_mean``, ``phi_j_sem`` (standard error),
    ``phi_j_sd``, ``n_ok``; ``delta`` = (mean - mono mean)/mono mean with ``delta_err``
    from the two standard errors (independent samples; mono points give 0 +- 0).
    Prints the number of points that are not ok.

    Raises UnreadablePackings, before writing anything, when files cannot be read
    (truncated, not netCDF): each is removed (``read_packing``) and named, so that
    the rerun recomputes exactly those packings.
    """
    import numpy as np
    import xarray as xr

    grid, n = config["grid"], config["simulation"]["n_particles"]
    rr, xs, seeds = grid["size_ratio"], grid["x_small"], grid["seeds"]
    loaded = {}
    unreadable = []
    for file in files:
        record = read_packing(file)
        if record is None:
            unreadable.append(file)
            continue
        loaded[record.pop("point")] = record
    if unreadable:
        # Fail rather than write a dataset with holes: Snakemake does not regenerate
        # a missing intermediate file while its consumer's output is up to date, so a
        # written phi_rcp.nc would make the rerun skip the removed packings.
        raise UnreadablePackings(
            f"{len(unreadable)} unreadable packing file(s) removed: "
            f"{', '.join(str(f) for f in unreadable)}; rerun snakemake to recompute "
            "them (every other packing is kept)")
    shape = (len(rr), len(xs), len(seeds))
    data = {name: np.full(shape, np.nan) for name in PER_SEED}
    status = np.full(shape, STATUS_FLAGS["missing"], dtype=np.int8)
    reason = np.full(shape, "never ran", dtype=object)
    for a, r in enumerate(rr):
        for b, x in enumerate(xs):
            point = canonical_point(r, x, n)
            for c, seed in enumerate(seeds):
                found = loaded.get((*point, int(seed)))
                if found is None:
                    continue
                for name in PER_SEED:
                    data[name][a, b, c] = found[name]
                status[a, b, c] = found["status"]
                reason[a, b, c] = found["status_reason"]
    dims = ("Rr", "Xs", "seed")
    ds = xr.Dataset({name: (dims, values) for name, values in data.items()},
                    coords={"Rr": rr, "Xs": xs, "seed": seeds})
    ds["status"] = (dims, status)
    ds["status"].attrs.update(status_attrs())
    ds["status_reason"] = (dims, reason)
    ok = ds.phi_j.where(ds.status == STATUS_FLAGS["ok"])
    ds["n_ok"] = (ok.notnull().sum("seed")).astype(np.int32)
    ds["phi_j_mean"] = ok.mean("seed")
    ds["phi_j_sd"] = ok.std("seed", ddof=1).where(ds.n_ok >= 2)
    ds["phi_j_sem"] = ds.phi_j_sd / np.sqrt(ds.n_ok.where(ds.n_ok >= 2))
    mono_cells = [(a, b) for a, r in enumerate(rr) for b, x in enumerate(xs)
                  if canonical_point(r, x, n) == MONO_POINT]
    if mono_cells:
        mono_index = {"Rr": mono_cells[0][0], "Xs": mono_cells[0][1]}
        mono_mean = ds.phi_j_mean.isel(mono_index)
        mono_sem = ds.phi_j_sem.isel(mono_index)
        is_mono = xr.DataArray(
            np.array([[canonical_point(r, x, n) == MONO_POINT for x in xs] for r in rr]),
            dims=("Rr", "Xs"),
        )
        ds["delta"] = (ds.phi_j_mean - mono_mean) / mono_mean
        independent = np.sqrt(ds.phi_j_sem**2 + (ds.phi_j_mean / mono_mean) ** 2 * mono_sem**2)
        ds["delta_err"] = xr.where(is_mono, 0.0, independent / mono_mean).where(
            ds.delta.notnull()
        )
        ds["delta"] = xr.where(is_mono, 0.0, ds.delta).where(ds.phi_j_mean.notnull())
    else:
        ds["delta"] = ds.phi_j_mean * np.nan
        ds["delta_err"] = ds.phi_j_mean * np.nan
    from .theory import volume_fraction_small

    ds["phi_s"] = (("Rr", "Xs"), volume_fraction_small(*np.meshgrid(rr, xs, indexing="ij")))
    ds.attrs.update(provenance_attrs("loosejam: phi_J of binary sphere packings (DEM)", config))
    ds.attrs.update({"n_particles": n, "protocol": config["simulation"]["protocol"],
                     "law": config["simulation"]["law"]})
    not_ok = int((status != STATUS_FLAGS["ok"]).sum())
    counts = {k: int((status == v).sum()) for k, v in STATUS_FLAGS.items()}
    print(f"aggregate: {status.size} packings on the grid, {not_ok} not ok {counts}",
          file=sys.stderr)
    return write_dataset(ds, path)


# --------------------------------------------------------------------------------------
# The accuracy study (snakemake accuracy): design, one job, the aggregate.
# --------------------------------------------------------------------------------------

def accuracy_jobs(config: Mapping[str, Any]) -> list[dict[str, Any]]:
    """One job per (method, N, point, seed) of the validated config's accuracy section."""
    section = config["accuracy"]
    return [{"method": m["name"], "n": int(n), "Rr": float(p["size_ratio"]),
             "Xs": float(p["x_small"]), "seed": int(seed)}
            for m in section["methods"] for n in m["n_particles"]
            for p in section["points"] for seed in m["seeds"]]


def run_accuracy_job(method: Mapping[str, Any], base: Mapping[str, Any],
                     job: Mapping[str, Any], path: str | Path) -> Path:
    """One job of the accuracy study: every level of ``method`` from one start -> ``path``.

    ``method``: one validated entry of accuracy.methods; ``base``: protocol settings
    fields under it (the simulation's law and protocol_settings); ``job``: one entry of
    ``accuracy_jobs``. Only these reach the job, so editing the grid reruns nothing here.
    """
    from .jamming.accuracy import accuracy_runs

    ds = accuracy_runs(method, base, int(job["n"]), float(job["Rr"]), float(job["Xs"]),
                       int(job["seed"]))
    ds.attrs.update(provenance_attrs("loosejam: one start of the accuracy study"))
    out = write_dataset(ds, path)
    print(f"[accuracy] {dict(job)}: phi_j={ds.phi_j.values} cpu={ds.cpu_seconds.values} "
          f"status={ds.status.values}", file=sys.stderr)
    return out


def aggregate_accuracy(config: Mapping[str, Any], files: list[str | Path],
                       path: str | Path) -> Path:
    """results/accuracy_cost.nc: every run on (method_name, level, n_particles, point, seed).

    Adds the statistics of ``loosejam.analysis.accuracy`` and the theory's contour
    cost (``loosejam.theory.contour``, fitted closure) and prints the summary lines
    docs/accuracy.md quotes. ``config``: the validated config (its simulation, theory and
    accuracy sections). Raises KeyError for a file of a method or point not in the
    config.
    """
    import numpy as np
    import xarray as xr

    from .analysis.accuracy import accuracy_statistics, accuracy_summary
    from .theory.contour import contour_cost

    section = config["accuracy"]
    methods = [m["name"] for m in section["methods"]]
    points = [(float(p["size_ratio"]), float(p["x_small"])) for p in section["points"]]
    n_values = sorted({int(n) for m in section["methods"] for n in m["n_particles"]})
    seeds = sorted({int(s) for m in section["methods"] for s in m["seeds"]})
    n_levels = max(len(m["levels"]) for m in section["methods"])
    shape = (len(methods), n_levels, len(n_values), len(points), len(seeds))
    names = ("phi_j", "phi_j_err", "cpu_seconds", "force_evaluations")
    data = {name: np.full(shape, np.nan) for name in names}
    status = np.full(shape, STATUS_FLAGS["missing"], dtype=np.int8)
    knob_value = np.full((len(methods), n_levels), np.nan)
    for a, method in enumerate(section["methods"]):
        knob_value[a, :len(method["levels"])] = method["levels"]
    expected = sum(len(m["levels"]) * len(m["n_particles"]) * len(points) * len(m["seeds"])
                   for m in section["methods"])
    loaded = 0
    for file in files:
        with xr.open_dataset(file) as ds:
            loaded += ds.sizes["level"]
            at = ds.attrs
            index = (methods.index(at["method"]), slice(0, ds.sizes["level"]),
                     n_values.index(int(at["n_particles"])),
                     points.index((float(at["size_ratio"]), float(at["x_small"]))),
                     seeds.index(int(at["seed"])))
            for name in names:
                data[name][index] = ds[name].values
            status[index] = ds.status.values
    dims = ("method_name", "level", "n_particles", "point", "seed")
    runs = xr.Dataset(
        {name: (dims, values) for name, values in data.items()},
        coords={"method_name": methods, "level": np.arange(n_levels), "n_particles": n_values,
                "point": np.arange(len(points)), "seed": seeds},
    )
    runs["status"] = (dims, status)
    runs["status"].attrs.update(status_attrs())
    runs["knob_value"] = (("method_name", "level"), knob_value)
    knobs = np.array([m["knob"] for m in section["methods"]], dtype=object)
    runs["knob"] = (("method_name",), knobs)
    runs["point_size_ratio"] = (("point",), [p[0] for p in points])
    runs["point_x_small"] = (("point",), [p[1] for p in points])
    strategy = section["strategy"]
    stats = accuracy_statistics(runs, strategy["method"], strategy["level"])

    theory = config["theory"]
    fitted = closures_from_config(theory)["fitted"]
    fine = theory["fine_grid"]
    cost = contour_cost(fitted, section["theory_resolutions"], fine["size_ratio_min"],
                        fine["x_small_min"], theory["z_target"], theory["phi_cp"])
    stats = stats.assign_coords(theory_resolution=section["theory_resolutions"])
    stats["theory_contour_error"] = (("theory_resolution",), cost["max_error"])
    stats["theory_solve_seconds"] = (("theory_resolution",), cost["solve_seconds"])
    stats.attrs.update(provenance_attrs("loosejam: what accuracy costs (phi_J, Delta)", config))
    missing = expected - loaded
    for line in accuracy_summary(stats):
        print(line, file=sys.stderr)
    print(f"accuracy: {len(files)} starts, {missing} runs missing", file=sys.stderr)
    return write_dataset(stats, path)


# --------------------------------------------------------------------------------------
# Analysis steps that feed the figures: results/valley.nc, results/pair_correlation.nc.
# --------------------------------------------------------------------------------------


def write_valley(phi_rcp_path: str | Path, path: str | Path) -> Path:
    """The valley verdict of ``phi_rcp.nc`` (Welch tests, |Delta| > 2 SE) -> ``path``.

    Writes ``loosejam.analysis.valley_dataset`` (netCDF4, atomically) and prints its
    summary lines to stderr. Raises ValueError as ``valley_verdict`` (no mono point).
    """
    import xarray as xr

    from .analysis import valley_dataset

    with xr.open_dataset(phi_rcp_path) as f:
        phi_rcp = f.load()
    ds = valley_dataset(phi_rcp)
    ds.attrs["title"] = "loosejam: the valley verdict per grid point"
    print(ds.attrs["summary"], file=sys.stderr)
    return write_dataset(ds, path)


def _panel_packings(files) -> dict[tuple[float, float], list]:
    """The packing files that hold positions, as datasets grouped by (R_r, X_s)."""
    import xarray as xr

    grouped: dict[tuple[float, float], list] = {}
    for file in sorted(str(f) for f in files):
        with xr.open_dataset(file) as ds:
            if "positions" not in ds:
                continue
            key = (float(ds.Rr[0]), float(ds.Xs[0]))
            grouped.setdefault(key, []).append(ds[["positions", "diameters", "box"]].load())
    return grouped


def write_pair_correlation(packing_files, panels, path: str | Path, r_max: float = 3.2,
                           bin_width: float = 0.02) -> Path:
    """Figure 2's data: seed-averaged p(r) (Eq. 14) and its peaks per panel -> ``path``.

    ``panels``: one mapping per panel with ``size_ratio``, ``x_small`` (what the panel
    shows) and ``packing`` = [R_r, X_s] of the simulated (canonical) point whose
    packing files hold it (mono-equivalent points share the mono packings); files
    without positions are skipped. r in units of each packing's d_l, ``r_max`` and
    ``bin_width`` too. Writes ``loosejam.analysis.pair_correlation_panels`` (netCDF4,
    atomically) and prints one line per panel to stderr. Raises ValueError as
    ``pair_correlation_panels``.
    """
    from .analysis import pair_correlation_panels

    points = [(float(p["size_ratio"]), float(p["x_small"])) for p in panels]
    simulated = _panel_packings(packing_files)
    packings = {point: simulated.get(tuple(float(v) for v in p["packing"]), [])
                for point, p in zip(points, panels, strict=True)}
    data = pair_correlation_panels(points, packings, r_max=r_max, bin_width=bin_width)
    for k in range(data.sizes["panel"]):
        peaks = ", ".join(f"{v:.3f}" for v in data.peak_position.values[k])
        print(f"fig2: R_r = {points[k][0]:g}, X_s = {points[k][1]:g}: "
              f"{int(data.n_packings[k])} packings, peaks at r/d_l = {peaks}", file=sys.stderr)
    data.attrs.update(provenance_attrs(
        "loosejam: pair correlation p(r) of the Figure 2 panels",
        {"panels": [dict(p) for p in panels], "r_max": r_max, "bin_width": bin_width}))
    return write_dataset(data, path)
