"""The one job function of every study: a job spec in, its packing file(s) out.

A *job spec* is a JSON-ready mapping that says everything that decides a packing; the
archive key (``loosejam.archive``) hashes it together with the engine source and the
library versions, and the job receives exactly it, so a file computes what its key
says. Fields common to every kind: ``kind``, ``n_particles``, ``seed``, ``point``,
``simulation`` = {``protocol``, ``law``, ``protocol_settings``: the knobs that protocol
reads, resolved by :func:`simulation_knobs`}, ``positions`` (keep positions, Figure 2).
The kinds:

* ``packing``: one packing of the binary composition ``point`` = {Rr, Xs} under one
  protocol (the default grid's, the robustness study's and ``loosejam jam``'s);
* ``paper_md``: the two packings ``paper_md_z6`` and ``paper_md_knee`` of ONE damped
  compression (two output files);
* ``polydisperse``: one packing of the size distribution ``point`` = {family, delta,
  placement} (family "mono": one size);
* ``accuracy``: every precision level of the accuracy ``method`` from one start
  ``point`` = {Rr, Xs} (``simulation`` holds the base knobs under the method).

Every output file gets the same provenance attributes and the archive key attributes
the caller passes: one job function, one provenance.
"""

from __future__ import annotations

import copy
import json
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..io import provenance_attrs, write_dataset
from ..jamming import (
    DriverSettings,
    jam_dataset,
    jam_md_packings,
    jam_packing,
    protocol_knobs,
    settings_for,
    summary_line,
)
from ..jamming.accuracy import accuracy_runs
from ..jamming.packing import diameters_for

KINDS = ("packing", "paper_md", "polydisperse", "accuracy")
#: output folders of the two packings of one damped compression, in output order.
MD_OUTPUTS = ("paper_md_z6", "paper_md_knee")
#: family label of the one-size packings of the polydisperse study.
MONO_FAMILY = "mono"


@dataclass(frozen=True)
class Job:
    """One job a study needs: its spec and where its files go below ``packings/``.

    ``study``: the study that asked for it; ``spec``: the job spec (module docstring);
    ``groups``: the folder of each output file; ``stem``: the file stem shared by the
    outputs (``n~<N>_<point>_seed~<seed>``); ``composition``: mono, binary or
    polydisperse (the migration samples every (study, group, composition)).
    """

    study: str
    spec: Mapping[str, Any]
    groups: tuple[str, ...]
    stem: str
    composition: str
    extra: Mapping[str, Any] = field(default_factory=dict)

    @property
    def n_particles(self) -> int:
        """N of the job's packing(s)."""
        return int(self.spec["n_particles"])


def simulation_knobs(protocol: str, law: str, settings: Mapping[str, Any]) -> dict[str, Any]:
    """{protocol, law, protocol_settings}: the knobs ``protocol`` reads, defaults filled.

    ``settings``: protocol settings (the config's ``protocol_settings``, possibly with
    knobs the protocol does not read: those are left out, so tuning them never changes
    the key of a packing that does not read them). Ints given for float knobs become
    floats, so equal settings written differently give one key. ``protocol`` may be
    ``paper_md`` (the damped compression behind both md protocols). Raises ValueError
    for an unknown or invalid setting (naming it).
    """
    # Resolving reads the config schema (a YAML parse, ~0.1 s) and a study asks for the
    # same knobs once per packing: without the memo, parsing the Snakefile took ~10 s.
    memo = json.dumps([protocol, law, settings], sort_keys=True, default=repr)
    if memo not in _KNOBS:
        name = MD_OUTPUTS[0] if protocol == "paper_md" else protocol
        _KNOBS[memo] = {"protocol": protocol, "law": law,
                        "protocol_settings": protocol_knobs(name, law, settings)}
    return copy.deepcopy(_KNOBS[memo])


_KNOBS: dict[str, dict[str, Any]] = {}  # simulation_knobs' results by their JSON arguments


def _settings(simulation: Mapping[str, Any], protocol: str | None = None) -> DriverSettings:
    return settings_for({
        **simulation["protocol_settings"], "law": simulation["law"],
        "protocol": protocol or simulation["protocol"]})


def _one_size(spec: Mapping[str, Any]) -> np.ndarray:
    point, n = spec["point"], int(spec["n_particles"])
    if point["family"] == MONO_FAMILY or float(point["delta"]) == 0.0:
        return np.ones(n)
    return diameters_for(n, int(spec["seed"]), point["family"], float(point["delta"]),
                         placement=point["placement"])


def _polydisperse_dataset(spec: Mapping[str, Any], result):
    point = spec["point"]
    ds = jam_dataset(result).squeeze(("Rr", "Xs"), drop=True)
    ds = ds.drop_vars(["n_small"]).expand_dims(
        family=[point["family"]], polydispersity=[float(point["delta"])])
    ds = ds.transpose("family", "polydispersity", "seed")
    ds.attrs["placement"] = point["placement"]
    return ds


def compute(spec: Mapping[str, Any], progress=None, diameters=None) -> tuple[list, list[str]]:
    """The datasets of one job spec (one per output) and its summary lines.

    Pure but for the clock (CPU seconds are measured). ``progress``: stream of the
    protocols' progress lines (None: sys.stderr at call time). ``diameters`` (N,): sizes
    that replace the binary point's in a ``packing`` job (``loosejam jam``'s size
    distributions, which the archive does not hold). Raises ValueError for
    an unknown kind or bad input (before any work); a packing that does not converge
    comes back with its status.
    """
    progress = sys.stderr if progress is None else progress
    kind, sim = spec["kind"], spec.get("simulation", {})
    n, seed, point = int(spec["n_particles"]), int(spec["seed"]), spec["point"]
    if kind == "packing":
        result = jam_packing(float(point["Rr"]), float(point["Xs"]), seed, n, _settings(sim),
                             progress=progress, diameters=diameters)
        return [jam_dataset(result, save_positions=bool(spec["positions"]))], \
            [summary_line(result)]
    if kind == "paper_md":
        results = jam_md_packings(float(point["Rr"]), float(point["Xs"]), seed, n,
                                  _settings(sim, MD_OUTPUTS[0]), progress=progress)
        return [jam_dataset(results[name]) for name in MD_OUTPUTS], \
            [f"{summary_line(results[name])} [{name}]" for name in MD_OUTPUTS]
    if kind == "polydisperse":
        result = jam_packing(1.0, 0.0, seed, n, _settings(sim), progress=progress,
                             diameters=_one_size(spec))
        o = result.outcome
        line = (f"[polydisperse] {point['family']} delta={float(point['delta'])} "
                f"seed={seed} N={n}: {o.status} phi_J={o.phi_j:.7f} "
                f"cpu={result.cpu_seconds:.1f}s {o.reason}".rstrip())
        return [_polydisperse_dataset(spec, result)], [line]
    if kind == "accuracy":
        base = {"law": sim["law"], **sim["protocol_settings"]}
        ds = accuracy_runs(spec["method"], base, n, float(point["Rr"]), float(point["Xs"]),
                           seed)
        line = (f"[accuracy] {spec['method']['name']} N={n} Rr={point['Rr']} "
                f"Xs={point['Xs']} seed={seed}: phi_j={ds.phi_j.values} "
                f"cpu={ds.cpu_seconds.values} status={ds.status.values}")
        return [ds], [line]
    raise ValueError(f"job spec: kind {kind!r} is not one of {KINDS}")


TITLES = {"packing": "loosejam: one jammed packing",
          "paper_md": "loosejam: one packing of a damped compression",
          "polydisperse": "loosejam: one packing of the polydisperse study",
          "accuracy": "loosejam: one start of the accuracy study"}


def peak_memory_mb() -> float:
    """The process's peak resident memory so far, in MB (10^6 bytes; Linux reports kB)."""
    import resource

    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 1e6, 1)


def run_job(spec: Mapping[str, Any], outputs: Sequence[str | Path],
            attrs: Mapping[str, str] | None = None, summary=None, progress=None,
            diameters=None) -> list[Path]:
    """Run one job spec and write its file(s) atomically: every study's jam job.

    ``outputs``: one path per output (two for ``paper_md``, in ``MD_OUTPUTS`` order);
    ``attrs``: extra global attributes of every output (the archive key), besides the
    provenance and ``peak_memory_mb`` (the job's peak memory, a measurement like the CPU
    seconds: the archive does not compare it); ``summary``:
    streams that get the job's summary line(s) (default: sys.stdout, which Snakemake
    shows on the terminal); ``progress``, ``diameters`` as in :func:`compute`. Returns the paths
    written. Raises ValueError for a wrong number of outputs or bad input (before any
    work); a packing that does not converge is written with its status.
    """
    expected = len(MD_OUTPUTS) if spec["kind"] == "paper_md" else 1
    if len(outputs) != expected:
        raise ValueError(f"job of kind {spec['kind']!r} writes {expected} file(s), "
                         f"got {len(outputs)} output paths")
    datasets, lines = compute(spec, progress, diameters)
    written = []
    for ds, path in zip(datasets, outputs, strict=True):
        ds.attrs.update(provenance_attrs(TITLES[spec["kind"]]))
        ds.attrs["peak_memory_mb"] = peak_memory_mb()
        ds.attrs.update(attrs or {})
        written.append(write_dataset(ds, path))
    for stream in (sys.stdout,) if summary is None else summary:
        for line in lines:
            print(line, file=stream, flush=True)
    return written


def run_jam_job(
    size_ratio: float, x_small: float, seed: int, simulation: Mapping[str, Any],
    save_positions: bool, path: str | Path, summary=None,
    attrs: Mapping[str, str] | None = None, diameters=None,
) -> Path:
    """One packing of ``simulation`` (the validated config's section), written
    atomically to ``path``: ``loosejam jam``'s job, through :func:`run_job`.

    ``diameters`` (N,): sizes of any distribution instead of the binary (R_r, X_s).
    Raises ValueError for bad input (before any work).
    """
    spec = packing_spec(simulation_knobs(simulation["protocol"], simulation["law"],
                                         simulation["protocol_settings"]),
                        int(simulation["n_particles"]), size_ratio, x_small, seed,
                        save_positions)
    return run_job(spec, [path], attrs=attrs, summary=summary, diameters=diameters)[0]


def packing_spec(simulation: Mapping[str, Any], n_particles: int, size_ratio: float,
                 x_small: float, seed: int, positions: bool = False) -> dict[str, Any]:
    """The spec of a ``packing`` (or, for protocol ``paper_md``, a ``paper_md``) job.

    ``simulation``: the output of :func:`simulation_knobs`; (R_r, X_s): the canonical
    point simulated.
    """
    kind = "paper_md" if simulation["protocol"] == "paper_md" else "packing"
    return {"kind": kind, "n_particles": int(n_particles), "seed": int(seed),
            "point": {"Rr": float(size_ratio), "Xs": float(x_small)},
            "simulation": dict(simulation), "positions": bool(positions)}


def point_stem(n_particles: int, point: Mapping[str, Any], seed: int) -> str:
    """The file stem ``n~<N>_<point>_seed~<seed>``: point ``Rr~<R_r>_Xs~<X_s>`` or
    ``<family>~<delta>`` (the one naming rule of every study)."""
    if "family" in point:
        label = f"{point['family']}~{float(point['delta'])}"
    else:
        label = f"Rr~{float(point['Rr'])}_Xs~{float(point['Xs'])}"
    return f"n~{int(n_particles)}_{label}_seed~{int(seed)}"


def binary_job(study: str, simulation: Mapping[str, Any], n_particles: int,
               size_ratio: float, x_small: float, seed: int, positions: bool = False) -> Job:
    """The :class:`Job` of one binary packing (or damped-compression pair) of ``study``."""
    spec = packing_spec(simulation, n_particles, size_ratio, x_small, seed, positions)
    groups = MD_OUTPUTS if spec["kind"] == "paper_md" else (simulation["protocol"],)
    mono = (float(size_ratio), float(x_small)) == (1.0, 0.0)
    return Job(study, spec, tuple(groups), point_stem(n_particles, spec["point"], seed),
               "mono" if mono else "binary")
