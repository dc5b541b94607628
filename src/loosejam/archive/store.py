"""Where every study's packings live and which files are valid: one naming rule, one key.

Every packing file of every study (``STUDIES``) is
``<output_dir>/packings/<group>/<stem>_<key12>.nc``: ``group`` the protocol (or
``polydisperse_<protocol>``, ``accuracy_<method>``), ``stem`` = ``n~<N>_<point>_seed~<S>``
(``loosejam.workflow.job.point_stem``), ``key12`` the first 12 hex digits of its
**validity key**, the SHA-256 of a canonical JSON of

(a) the normalised engine source (``source_digests``, :mod:`.source`);
(b) the versions of numpy, scipy, numba and llvmlite;
(c) the job spec (``loosejam.workflow.job``): kind, N, point, seed, protocol, law, the
    knobs that protocol reads, whether positions are kept (and the accuracy method).

The study is not part of the key: a packing two studies need (the robustness study's
``extrapolate`` packings of grid points, say) is one file. The key is in the path, so
Snakemake needs no ``.snakemake`` metadata: a job is scheduled exactly when its key's
file is absent. When the engine changes, ``loosejam archive migrate`` (:mod:`.migrate`)
moves the files to their new keys after a verified re-jam sample; a moved file keeps
the key attributes of the code that made it, and the ledger (:mod:`.ledger`) links
them to its name.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..workflow import accuracy, finite_size, friction, grid, polydisperse, robustness
from ..workflow.job import Job
from .source import library_versions, source_digests

#: bump when the key's recipe changes (every archived file then is stale).
KEY_VERSION = 2
KEY_CHARS = 12
#: every study whose packings are archived: name -> jobs(config).
STUDIES = {"grid": grid.jobs, "robustness": robustness.jobs,
           "polydisperse": polydisperse.jobs, "accuracy": accuracy.jobs,
           "finite_size": finite_size.jobs, "friction": friction.jobs}


class ArchiveError(RuntimeError):
    """An archived packing that is not what its key promises (names the file)."""


def key_inputs(spec: Mapping[str, Any], root: str | Path | None = None) -> dict[str, Any]:
    """Everything the key of one job hashes (parts a-c), as a JSON-ready dict.

    ``spec``: the job spec; ``root``: the package sources (default: the imported ones).
    """
    return {"key_version": KEY_VERSION, "source": source_digests(root),
            "libraries": library_versions(), "job": json.loads(json.dumps(spec))}


def packing_key(inputs: Mapping[str, Any]) -> str:
    """The 64-hex SHA-256 validity key of ``key_inputs(...)`` (canonical JSON)."""
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def packing_paths(output_dir: str | Path, job: Job, key: str) -> tuple[Path, ...]:
    """``<output_dir>/packings/<group>/<stem>_<key12>.nc`` for each output of ``job``."""
    return tuple(Path(output_dir) / "packings" / group / f"{job.stem}_{key[:KEY_CHARS]}.nc"
                 for group in job.groups)


@dataclasses.dataclass(frozen=True)
class Packing:
    """One job the config needs: its spec, the studies that need it, key and files."""

    job: Job
    studies: tuple[str, ...]
    inputs: dict
    key: str
    paths: tuple[Path, ...]

    @property
    def is_mono(self) -> bool:
        """Whether the job is a one-size packing."""
        return self.job.composition == "mono"

    @property
    def name(self) -> str:
        """The first output's path below ``packings/`` (how messages name it)."""
        return "/".join(self.paths[0].parts[-2:])

    def exists(self) -> bool:
        """Whether every output file is there."""
        return all(p.is_file() for p in self.paths)

    def attrs(self) -> dict[str, str]:
        """The netCDF global attributes that record the key in each output file."""
        return {"archive_key": self.key,
                "archive_key_inputs": json.dumps(self.inputs, sort_keys=True)}


def study_jobs(config: Mapping[str, Any], studies: Sequence[str] | None = None) -> list[Job]:
    """The jobs of ``studies`` (default: all of ``STUDIES``) of the validated config."""
    names = list(STUDIES) if studies is None else list(studies)
    unknown = [s for s in names if s not in STUDIES]
    if unknown:
        raise ValueError(f"study {unknown[0]!r} is not one of {sorted(STUDIES)}")
    return [job for name in names for job in STUDIES[name](config)]


def current_packings(config: Mapping[str, Any], root: str | Path | None = None,
                     studies: Sequence[str] | None = None) -> dict[Path, Packing]:
    """Every packing the config's studies need, keyed by its first output path.

    ``config``: a loosejam config (validated here; defaults filled). A job two studies
    need is one entry whose ``studies`` names both. Raises ConfigError for an invalid
    config, ValueError for an unknown study.
    """
    from ..config import validate_config

    config = validate_config(config)
    out: dict[Path, Packing] = {}
    for job in study_jobs(config, studies):
        inputs = key_inputs(job.spec, root)
        key = packing_key(inputs)
        paths = packing_paths(config["output_dir"], job, key)
        known = out.get(paths[0])
        if known is not None:
            if job.study not in known.studies:
                out[paths[0]] = dataclasses.replace(known,
                                                    studies=(*known.studies, job.study))
            continue
        out[paths[0]] = Packing(job, (job.study,), inputs, key, paths)
    return out


def study_paths(packings: Mapping[Path, Packing], study: str) -> list[str]:
    """Every output file of the packings ``study`` needs (its aggregate's inputs)."""
    return [str(path) for p in packings.values() if study in p.studies for path in p.paths]


def job_spec(packings: Mapping[Path, Packing], output: str | Path) -> str:
    """The jam job writing ``output``, as JSON: {"spec", "attrs", "outputs"}, all read
    from its key's inputs, so the job computes what its key says.

    Raises ArchiveError when ``output`` is no output of a current packing (a stale key
    asked for by name would otherwise get a file its name misdescribes).
    """
    output = Path(output)
    for packing in packings.values():
        if output in packing.paths:
            return json.dumps({"spec": packing.inputs["job"], "attrs": packing.attrs(),
                               "outputs": [str(p) for p in packing.paths]}, sort_keys=True)
    raise ArchiveError(f"packing {output} is not a packing of the current code and "
                       "config: request the aggregate, not a stale key")


def archive_status(packings: Mapping[Path, Packing]) -> tuple[list[Packing], list[Packing],
                                                              list[Path]]:
    """(valid, missing, stale): needed packings whose files exist, needed ones without
    them, and ``*.nc`` files below ``packings/`` that no needed packing names."""
    valid = [p for p in packings.values() if p.exists()]
    missing = [p for p in packings.values() if not p.exists()]
    roots = {p.paths[0].parents[1] for p in packings.values()}
    wanted = {path.resolve() for p in packings.values() for path in p.paths}
    stale = sorted(f for root in roots if root.is_dir() for f in root.rglob("*.nc")
                   if f.resolve() not in wanted)
    return valid, missing, stale


def recorded_inputs(path: str | Path) -> dict[str, Any] | None:
    """The key inputs a packing file records (None when it records none or is
    unreadable)."""
    import netCDF4

    try:
        with netCDF4.Dataset(path) as nc:
            if "archive_key_inputs" not in nc.ncattrs():
                return None
            return json.loads(nc.getncattr("archive_key_inputs"))
    except (OSError, ValueError):
        return None


def file_cost(paths: Sequence[Path]) -> float:
    """The CPU seconds a packing's files record (their sum over levels; 0 if none)."""
    import numpy as np
    import xarray as xr

    with xr.open_dataset(paths[0]) as ds:
        return float(np.nansum(ds.cpu_seconds.values)) if "cpu_seconds" in ds else 0.0
