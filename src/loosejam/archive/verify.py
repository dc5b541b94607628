"""``loosejam archive verify`` (the drift guard and the ledger check) and ``prune``.

``verify`` checks, in this order: the ledger's chain (:mod:`.ledger`); that every
archived file of a needed packing is what its name says (its recorded key is the one
in its name, or the latest ledger entry that moved it names it, with the same bytes);
then it re-jams packings with the current code and compares them bit for bit, or to
round-off (1e-12) where another CPU's floating-point reductions differ: ``n`` of them
sampled over every study (one study after another, cheapest first, mono and others
alternately),
or, with ``entry``, every packing that ledger entry re-jammed, also against the
content digest the entry records.
"""

from __future__ import annotations

import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from pathlib import Path
from typing import Any

from .compare import ROUNDOFF_RTOL, content_digest
from .ledger import LedgerError, check_chain, file_sha256, moved_files, read_ledger
from .migrate import compare_sets
from .store import Packing, archive_status, current_packings, file_cost, recorded_inputs


def _choose(valid: Sequence[Packing], n: int) -> list[Packing]:
    """Up to ``n`` packings: one study after another, the study with the cheapest
    packing first (so n = the number of studies covers every study, and a smaller n
    leaves out the dearest, e.g. friction's minutes per packing), in each study mono
    and the others alternately, cheapest first."""
    cost = {p.name: file_cost(p.paths) for p in valid}
    by_study: dict[str, tuple[list[Packing], list[Packing]]] = {}
    cheapest: dict[str, float] = {}
    for p in sorted(valid, key=lambda p: (cost[p.name], p.name)):
        mono, other = by_study.setdefault(p.studies[0], ([], []))
        (mono if p.is_mono else other).append(p)
        cheapest.setdefault(p.studies[0], cost[p.name])
    queues = []
    for study in sorted(by_study, key=lambda s: (cheapest[s], s)):
        mono, other = by_study[study]
        queue = [p for pair in zip(mono, other, strict=False) for p in pair]
        queue += mono[len(other):] + other[len(mono):]
        queues.append(queue)
    chosen: list[Packing] = []
    while len(chosen) < n and any(queues):
        for queue in queues:
            if queue and len(chosen) < n:
                chosen.append(queue.pop(0))
    return chosen


def _recorded_key(path: Path) -> str | None:
    import netCDF4

    with netCDF4.Dataset(path) as nc:
        return nc.getncattr("archive_key") if "archive_key" in nc.ncattrs() else None


def _named_correctly(packing: Packing, moved: Mapping[str, tuple[int, dict]]) -> str | None:
    """None when each file of ``packing`` is what its name says, else the problem."""
    for path in packing.paths:
        if recorded_inputs(path) == packing.inputs and _recorded_key(path) == packing.key:
            continue
        name = f"{path.parent.name}/{path.name}"
        if name not in moved:
            return (f"{path}: its recorded key is not the key of its name, and no ledger "
                    "entry moved it there")
        entry, row = moved[name]
        if file_sha256(path) != row["sha256"]:
            return (f"{path}: its bytes are not those ledger entry {entry} moved "
                    f"(sha256 {file_sha256(path)} != {row['sha256']})")
    return None


def _rejam_into(packing: Packing, folder: str) -> list[Path]:
    """Re-jam ``packing`` below ``folder``; the fresh files (a pool worker's task)."""
    from ..workflow.job import run_job

    fresh = [Path(folder) / path.parent.name / path.name for path in packing.paths]
    run_job(packing.inputs["job"], fresh, attrs=packing.attrs(), summary=())
    return fresh


def _rejam_compare(packings: Sequence[Packing], recorded: Mapping[str, str],
                   out, jobs: int = 1) -> tuple[int, list[str]]:
    """Re-jam each packing into a temporary folder (``jobs`` at a time) and compare with
    its archived files (and with ``recorded`` content digests, by name, where given),
    in the order given; the first mismatch cancels the re-jams not yet started."""
    roundoff = []
    with tempfile.TemporaryDirectory(prefix="loosejam-verify-") as tmp, (
            ProcessPoolExecutor(max_workers=jobs) if jobs > 1 else nullcontext()) as pool:
        if pool is None:  # in this process, one after another
            fresh_sets = (_rejam_into(p, tmp) for p in packings)
        else:
            futures = [pool.submit(_rejam_into, p, tmp) for p in packings]
            fresh_sets = (future.result() for future in futures)
        for p, fresh in zip(packings, fresh_sets, strict=True):
            result, found = compare_sets(p.paths, fresh)
            want = recorded.get(p.name)
            if result == "differs":
                more = f" (+{len(found) - 3} more)" if len(found) > 3 else ""
                message = f"MISMATCH {p.paths[0]}: {'; '.join(found[:3])}{more}"
            elif want is not None and result == "bit for bit" and \
                    content_digest(fresh[0]) != want:
                message = (f"MISMATCH {p.name}: re-jams to content "
                           f"{content_digest(fresh[0])}, the ledger records {want}")
            else:
                if result == "round-off":
                    roundoff.append(f"{p.name}: " + " ".join(d.split(" archived")[0]
                                                             for d in found))
                continue
            if pool is not None:
                pool.shutdown(wait=True, cancel_futures=True)
            print(f"archive verify: {message}", file=out)
            return 1, roundoff
    return 0, roundoff


def verify(config: Mapping[str, Any], n: int = 2, entry: int | None = None,
           out=sys.stdout, jobs: int = 1) -> int:
    """The drift guard and ledger check (module docstring). Prints one line.

    ``jobs``: re-jams run in parallel processes (1: one after another, here); the
    comparisons and the line do not depend on it.

    Returns 0 when everything checked agrees, or when no needed packing is archived and
    there is no ledger (a run computes them); 1 for a broken ledger, a file that is not
    what its name says, a re-jam that differs, or an archive left behind by the code
    (files of older keys only: run ``loosejam archive migrate``). Raises ConfigError
    for an invalid config, ValueError for a negative ``n``, ``jobs`` < 1 or an unknown
    ``entry``.
    """
    from ..config import validate_config

    if n < 0:
        raise ValueError(f"--n must be >= 0, got {n}")
    if jobs < 1:
        raise ValueError(f"--jobs must be >= 1, got {jobs}")
    config = validate_config(config)
    packings = current_packings(config)
    packings_dir = Path(config["output_dir"]) / "packings"
    try:
        entries = read_ledger(packings_dir)
        check_chain(entries)
        moved = moved_files(packings_dir, entries)
    except LedgerError as exc:
        print(f"archive verify: LEDGER {exc}", file=out)
        return 1
    if entry is not None and not 1 <= entry <= len(entries):
        raise ValueError(f"--entry must be a ledger entry 1..{len(entries)}, got {entry}")
    valid, _, stale = archive_status(packings)
    counts = (f"{len(valid)} of {len(packings)} needed packings archived, {len(stale)} "
              f"stale, {len(entries)} ledger entries")
    if not valid:
        if stale:
            print(f"archive verify: STALE: {counts}: the code moved on; run `loosejam "
                  "archive migrate`", file=out)
            return 1
        print(f"archive verify: nothing to verify: {counts} (no archive yet); a run "
              "computes them", file=out)
        return 0
    for p in valid:
        problem = _named_correctly(p, moved)
        if problem:
            print(f"archive verify: MISMATCH {problem}", file=out)
            return 1
    start = time.perf_counter()
    if entry is not None:
        record = entries[entry - 1]["rejammed"]
        by_path = {p.name: p for p in valid}
        chosen = [by_path[r["packing"]] for r in record if r["packing"] in by_path]
        if len(chosen) != len(record):
            gone = [r["packing"] for r in record if r["packing"] not in by_path]
            print(f"archive verify: MISMATCH ledger entry {entry} names packings no "
                  f"longer archived under the current key: {', '.join(gone[:3])}", file=out)
            return 1
        wanted = {r["packing"]: r["content"] for r in record}
    else:
        chosen, wanted = _choose(valid, n), {}
    status, roundoff = _rejam_compare(chosen, wanted, out, jobs=jobs)
    if status:
        return status
    how = "bit for bit identical" if not roundoff else (
        f"identical to round-off ({ROUNDOFF_RTOL:g}; not bit for bit: "
        f"{'; '.join(roundoff)}; this CPU's floating-point reductions differ from the "
        "archive's)")
    what = f"ledger entry {entry}: " if entry is not None else ""
    names = ", ".join(p.name for p in chosen)
    print(f"archive verify: {what}{len(chosen)} re-jammed {how} ({names}) in "
          f"{time.perf_counter() - start:.0f} s; ledger chain ok; {counts}", file=out)
    return 0


def prune(config: Mapping[str, Any], dry_run: bool = False, out=sys.stdout) -> list[Path]:
    """Delete the ``*.nc`` files below ``packings/`` that no needed packing names (and
    the re-jam cache of an unfinished migration); returns them. ``dry_run``: only list
    them, one per line. Uses the config's ``output_dir``: run it with the config the
    archive is for (the default ``config.yaml``)."""
    from ..config import validate_config

    valid, missing, stale = archive_status(current_packings(validate_config(config)))
    for file in stale:
        if dry_run:
            print(f"  {file}", file=out)
        else:
            file.unlink()
    verb = "would remove" if dry_run else "removed"
    print(f"archive prune: {verb} {len(stale)} stale files; kept {len(valid)}, "
          f"{len(missing)} needed packings not archived", file=out)
    return stale
