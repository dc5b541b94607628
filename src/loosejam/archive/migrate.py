"""``loosejam archive migrate``: move the archive to a new engine digest, proven by a sample.

When the engine source changes (a refactor, a new optional effect), every key changes
although most packings would come out bit for bit the same. ``migrate`` finds, for
each needed packing without a file, the archived file(s) of the same packing under an
older key (same group and stem; the old key's job equal to the new one but for the
engine source and for knobs only one of them records; the same libraries), re-jams a
stratified sample with the current code, and compares bit for bit (round-off 1e-12
where another CPU's reductions differ). The sample: for every (study, group,
composition) among the candidates, the cheapest packing at that stratum's largest N,
cheapest first; the first mismatch stops it. If every one agrees, the files are
renamed to their new keys (content untouched: each keeps the key attributes of the code
that made it) and a ledger entry (:mod:`.ledger`) is appended; if any differs, nothing
changes and the exit status is 1, naming the packing and the variables.

Also adopted, once, the layouts before this archive (``LEGACY``): the default grid's
``packings/Rr~..._Xs~..._seed~S_<key v1>.nc`` and the unkeyed study folders
``robustness/``, ``polydisperse/`` and ``accuracy/``. Re-jams are kept in
``<output_dir>/migrate_cache/`` until the migration is done, so an interrupted run
resumes.
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from ..io import git_commit
from .compare import ROUNDOFF_RTOL, content_digest, differences
from .ledger import append_entry, file_sha256
from .source import library_versions
from .store import KEY_CHARS, Packing, current_packings, file_cost, recorded_inputs

CACHE = "migrate_cache"
#: folders of the unkeyed layouts adopted once (kind -> folder below output_dir).
LEGACY = {"robustness": "robustness", "polydisperse": "polydisperse", "accuracy": "accuracy"}


def engine_of(inputs: Mapping[str, Any] | None) -> str:
    """The engine digest a file's recorded key inputs name (``unkeyed`` for none)."""
    import hashlib

    if inputs is None:
        return "unkeyed"
    if inputs.get("key_version") == 1:
        return "key v1"
    text = json.dumps(inputs["source"], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _key_engines(packings_dir: Path) -> dict[str, str]:
    """{file below packings/: the engine digest of the key in its name} for the files an
    earlier ledger entry moved (their recorded key is the older code's)."""
    from .ledger import moved_files, read_ledger

    entries = read_ledger(packings_dir)
    return {name: entries[number - 1]["to"]
            for name, (number, _) in moved_files(packings_dir, entries).items()}


def _same_knobs(old: Mapping[str, Any], new: Mapping[str, Any]) -> bool:
    return all(old[k] == new[k] for k in set(old) & set(new))


def _unkeyed_compatible(path: Path, job: Mapping[str, Any]) -> bool:
    """What an unkeyed legacy file says of itself agrees with ``job``: N, protocol, law,
    the knobs both record, positions kept or not (the re-jam sample checks the rest)."""
    import xarray as xr

    with xr.open_dataset(path) as ds:
        at = ds.attrs
        if "positions" in ds.variables and not job["positions"]:
            return False
        if job["positions"] and "positions" not in ds.variables:
            return False
    if int(at.get("n_particles", job["n_particles"])) != job["n_particles"]:
        return False
    sim = job["simulation"]
    if at.get("law", sim["law"]) != sim["law"]:
        return False
    if job["kind"] == "packing" and at.get("protocol", sim["protocol"]) != sim["protocol"]:
        return False
    recorded = json.loads(at.get("settings_json", "{}"))
    return _same_knobs({k: v for k, v in recorded.items() if k not in ("protocol", "law")},
                       sim["protocol_settings"])


def compatible(old: Mapping[str, Any] | None, new: Mapping[str, Any],
               path: Path | None = None) -> bool:
    """Whether a file recording key inputs ``old`` can be the packing of ``new``: the
    same libraries and job, but for the engine source and knobs only one records.
    ``path``: the file, read when it records no key (:func:`_unkeyed_compatible`)."""
    if old is None:
        return path is not None and _unkeyed_compatible(path, new["job"])
    if old.get("libraries") != new["libraries"]:
        return False
    job = new["job"]
    if old.get("key_version") == 1:  # the default grid's first layout
        sim, point = old["simulation"], old["point"]
        return (sim["n_particles"] == job["n_particles"] and job["kind"] == "packing"
                and sim["protocol"] == job["simulation"]["protocol"]
                and sim["law"] == job["simulation"]["law"]
                and old["positions"] == job["positions"]
                and (point["Rr"], point["Xs"], point["seed"])
                == (job["point"]["Rr"], job["point"]["Xs"], job["seed"])
                and _same_knobs(sim["protocol_settings"],
                                job["simulation"]["protocol_settings"]))
    was = old.get("job", {})
    strip = {k: v for k, v in was.items() if k != "simulation"}
    if old.get("key_version") != new["key_version"] or strip != \
            {k: v for k, v in job.items() if k != "simulation"}:
        return False
    a, b = was.get("simulation", {}), job["simulation"]
    return (a.get("protocol"), a.get("law")) == (b["protocol"], b["law"]) and \
        _same_knobs(a.get("protocol_settings", {}), b["protocol_settings"])


def _legacy_paths(packing: Packing, output_dir: Path) -> list[tuple[Path, ...]]:
    spec, job = packing.inputs["job"], packing.job
    found = []
    if spec["kind"] == "packing":
        p = spec["point"]
        found += [(f,) for f in (output_dir / "packings").glob(
            f"Rr~{p['Rr']}_Xs~{p['Xs']}_seed~{spec['seed']}_*.nc")]
    if spec["kind"] in ("packing", "paper_md"):
        found.append(tuple(output_dir / LEGACY["robustness"] / g / f"{job.stem}.nc"
                           for g in job.groups))
    if spec["kind"] == "polydisperse":
        p = spec["point"]
        found.append((output_dir / LEGACY["polydisperse"] / p["family"]
                      / f"delta~{float(p['delta'])}_seed~{spec['seed']}.nc",))
    if spec["kind"] == "accuracy":
        found.append((output_dir / LEGACY["accuracy"] / spec["method"]["name"]
                      / f"{job.stem}.nc",))
    return [paths for paths in found if all(f.is_file() for f in paths)]


def candidates(packing: Packing, output_dir: str | Path) -> list[tuple[Path, ...]]:
    """The archived file sets (one file per output) that may be ``packing`` under an
    older key or layout, each checked with :func:`compatible`."""
    output_dir = Path(output_dir)
    found = []
    first = packing.paths[0]
    for old in sorted(first.parent.glob(f"{packing.job.stem}_*.nc")):
        if old == first or len(old.stem) != len(first.stem):
            continue
        key12 = old.stem[-KEY_CHARS:]
        paths = tuple(p.parent / f"{packing.job.stem}_{key12}.nc" for p in packing.paths)
        if all(p.is_file() for p in paths):
            found.append(paths)
    found += _legacy_paths(packing, output_dir)
    return [paths for paths in found
            if compatible(recorded_inputs(paths[0]), packing.inputs, paths[0])]


def strata(pending: Mapping[Path, Packing]) -> dict[tuple[str, str, str], list[Packing]]:
    """(study, group, composition) -> the pending packings in it."""
    out: dict[tuple[str, str, str], list[Packing]] = {}
    for packing in pending.values():
        for study in packing.studies:
            key = (study, "+".join(packing.job.groups), packing.job.composition)
            out.setdefault(key, []).append(packing)
    return out


def sample(pending: Mapping[Path, Packing], old: Mapping[Path, tuple[Path, ...]]
           ) -> list[tuple[Packing, float, tuple[str, str, str]]]:
    """One packing per stratum: the cheapest (archived CPU seconds) at the stratum's
    largest N; returned cheapest first with its cost and stratum (each packing once)."""
    chosen: dict[Path, tuple[Packing, float, tuple[str, str, str]]] = {}
    for stratum, members in sorted(strata(pending).items()):
        n_max = max(p.job.n_particles for p in members)
        top = [p for p in members if p.job.n_particles == n_max]
        costs = [(file_cost(old[p.paths[0]]), p) for p in top]
        cost, best = min(costs, key=lambda c: (c[0], str(c[1].paths[0])))
        if best.paths[0] not in chosen:
            chosen[best.paths[0]] = (best, cost, stratum)
    return sorted(chosen.values(), key=lambda c: (c[1], str(c[0].paths[0])))


def _rejam(packing: Packing, cache: Path) -> tuple[list[Path], float]:
    """Re-jam ``packing`` into ``cache`` (kept: a rerun reuses finished re-jams)."""
    from ..workflow.job import run_job

    paths = [cache / p.parent.name / p.name for p in packing.paths]
    start = time.process_time()
    if not all(p.is_file() for p in paths):
        run_job(packing.inputs["job"], paths, attrs=packing.attrs(), summary=())
    return paths, time.process_time() - start


def compare_sets(old: Sequence[Path], fresh: Sequence[Path]) -> tuple[str, list[str]]:
    """("bit for bit" | "round-off" | "differs", what differs) of two file sets."""
    result, found = "bit for bit", []
    for a, b in zip(old, fresh, strict=True):
        exact = differences(a, b)
        if not exact:
            continue
        loose = differences(a, b, ROUNDOFF_RTOL)
        if loose:
            return "differs", loose
        result, found = "round-off", found + exact
    return result, found


def _phi_j(path: Path) -> float:
    import numpy as np
    import xarray as xr

    with xr.open_dataset(path) as ds:
        return float(np.ravel(ds.phi_j.values)[-1])


def migrate(config: Mapping[str, Any], jobs: int = 1, dry_run: bool = False,
            out=sys.stdout) -> int:
    """Migrate the archive of ``config`` to the current code (module docstring).

    ``jobs``: re-jams run in parallel; ``dry_run``: only list the sample. Prints a line
    per re-jam and one result line. Returns 0 when nothing needed migrating or the
    migration was done, 1 when a re-jam differs or old files disagree (nothing is
    changed). Raises ConfigError for an invalid config.
    """
    from ..config import validate_config

    config = validate_config(config)
    output_dir = Path(config["output_dir"])
    packings = current_packings(config)
    old: dict[Path, tuple[Path, ...]] = {}
    duplicates: dict[Path, list[tuple[Path, ...]]] = {}
    pending: dict[Path, Packing] = {}
    for path, packing in packings.items():
        if packing.exists():
            continue
        found = candidates(packing, output_dir)
        if not found:
            continue
        digests = {content_digest(paths[0]) for paths in found}
        if len(digests) > 1:
            print(f"archive migrate: REFUSED: the archived files {[str(p[0]) for p in found]}"
                  f" of {packing.name} disagree (content digests {sorted(digests)}); "
                  "nothing changed", file=out)
            return 1
        pending[path], old[path], duplicates[path] = packing, found[0], found[1:]
    missing = sum(1 for p in packings.values() if not p.exists()) - len(pending)
    if not pending:
        print(f"archive migrate: nothing to migrate ({len(packings)} needed packings, "
              f"{missing} without an archived file of any key: a run computes them)",
              file=out)
        return 0
    picks = sample(pending, old)
    print(f"archive migrate: {len(pending)} packings under older keys; re-jamming "
          f"{len(picks)} ({sum(c for _, c, _ in picks):.0f} archived CPU s), one per "
          "(study, group, composition), cheapest first", file=out, flush=True)
    if dry_run:
        for packing, cost, stratum in picks:
            print(f"  would re-jam {packing.name} {stratum} ({cost:.1f} CPU s)", file=out)
        return 0
    cache = output_dir / CACHE
    records = []
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [(p, cost, stratum, pool.submit(_rejam, p, cache))
                   for p, cost, stratum in picks]
        for packing, _, stratum, future in futures:
            fresh, cpu = future.result()
            result, found = compare_sets(old[packing.paths[0]], fresh)
            print(f"  {packing.name} {stratum}: {result} ({cpu:.1f} CPU s)", file=out,
                  flush=True)
            if result == "differs":
                for _, _, _, f in futures:
                    f.cancel()
                pool.shutdown(wait=True, cancel_futures=True)
                shutil.rmtree(cache, ignore_errors=True)
                more = f" (+{len(found) - 3} more)" if len(found) > 3 else ""
                print(f"archive migrate: REFUSED: {packing.name} re-jams differently from "
                      f"{old[packing.paths[0]][0]}: {'; '.join(found[:3])}{more}; nothing "
                      "changed", file=out)
                return 1
            records.append({"packing": packing.name, "studies": list(packing.studies),
                            "stratum": list(stratum), "n_particles": packing.job.n_particles,
                            "result": result, "cpu_seconds": round(cpu, 1),
                            "roundoff": sorted({d.split()[0] for d in found}),
                            "phi_j": _phi_j(fresh[0]), "content": content_digest(fresh[0])})
    manifest, sources = [], set()
    previous = _key_engines(output_dir / "packings")
    for path, packing in pending.items():
        name = f"{old[path][0].parent.name}/{old[path][0].name}"
        sources.add(previous.get(name) or engine_of(recorded_inputs(old[path][0])))
        for src, dst in zip(old[path], packing.paths, strict=True):
            manifest.append({"new": f"{dst.parent.name}/{dst.name}",
                             "old": src.relative_to(output_dir).as_posix(),
                             "old_key": (src.stem[-KEY_CHARS:] if recorded_inputs(src)
                                         else "-"),
                             "sha256": file_sha256(src)})
    for path, packing in pending.items():
        for src, dst in zip(old[path], packing.paths, strict=True):
            dst.parent.mkdir(parents=True, exist_ok=True)
            src.replace(dst)
        for duplicate in duplicates[path]:
            for f in duplicate:
                f.unlink(missing_ok=True)
    new_digest = engine_of(next(iter(pending.values())).inputs)
    entry = append_entry(output_dir / "packings", {
        "date": datetime.now(UTC).strftime("%Y-%m-%d"),
        "commit": git_commit(Path(__file__).parents[1]),
        "from": sorted(sources), "to": new_digest, "libraries": library_versions(),
        "moved": len(pending), "rejammed": records}, manifest)
    shutil.rmtree(cache, ignore_errors=True)
    print(f"archive migrate: {len(pending)} packings moved to engine {new_digest} (from "
          f"{', '.join(sorted(sources))}); {len(records)} re-jammed, all agree; ledger "
          f"entry {entry['entry']}", file=out)
    return 0
