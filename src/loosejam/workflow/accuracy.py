"""The accuracy study (rules in the Snakefile, section 6; docs/accuracy.md): its jobs
and the aggregate results/accuracy_cost.nc.

Each job runs one method (a protocol and one precision knob) from one random start at
every level (``loosejam.jamming.accuracy.accuracy_runs``).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..config import closures_from_config
from ..io import provenance_attrs, write_dataset
from ..status import STATUS_FLAGS, status_attrs
from .grid import MONO_POINT, canonical_point
from .job import Job, point_stem, simulation_knobs


def jobs(config: Mapping[str, Any]) -> list[Job]:
    """One job per (method, N, point, seed) of the validated config's accuracy section.

    The spec holds the method and the base knobs its protocol reads (the simulation's
    law and protocol_settings): editing the grid or another method reruns nothing here.
    """
    section, sim = config["accuracy"], config["simulation"]
    out = []
    for m in section["methods"]:
        method = {k: v for k, v in m.items() if k not in ("n_particles", "seeds")}
        base = simulation_knobs(m["protocol"], sim["law"], sim["protocol_settings"])
        for n in m["n_particles"]:
            for p in section["points"]:
                point = {"Rr": float(p["size_ratio"]), "Xs": float(p["x_small"])}
                mono = canonical_point(point["Rr"], point["Xs"], int(n)) == MONO_POINT
                for seed in m["seeds"]:
                    spec = {"kind": "accuracy", "n_particles": int(n), "seed": int(seed),
                            "point": point, "method": method, "simulation": base,
                            "positions": False}
                    out.append(Job("accuracy", spec, (f"accuracy_{m['name']}",),
                                   point_stem(int(n), point, int(seed)),
                                   "mono" if mono else "binary"))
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

    from ..analysis.accuracy import accuracy_statistics, accuracy_summary
    from ..theory.contour import contour_cost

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


