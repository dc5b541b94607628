"""The archive's ledger: every migration, in order, with what was re-jammed to prove it.

``<output_dir>/packings/ledger.yaml`` (committed, human-readable) lists one entry per
migration: its number, date, the commit whose code ran it, the engine digests of the
moved files' keys (``from``: 16-hex digests, or ``key v1`` / ``unkeyed`` for the layouts
before this archive) and the new one (``to``), the library versions, how many
packings moved, the manifest (``ledger/<NNNN>.tsv``: one row per moved packing file,
new name, old path, old key, SHA-256 of the file) with its digest, each re-jammed
packing (name, studies, composition, N, result, CPU seconds, phi_J, content digest),
``previous`` (the digest of the entry before) and ``digest`` (of this entry without
it): a chain that an edit anywhere breaks.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

LEDGER = "ledger.yaml"
MANIFEST_DIR = "ledger"
MANIFEST_COLUMNS = ("new", "old", "old_key", "sha256")
HEADER = ("# The packing archive's ledger (loosejam archive migrate appends, loosejam "
          "archive verify checks).\n# Do not edit: every entry's digest covers it, and "
          "`verify --entry N` re-jams what it records.\n")


class LedgerError(RuntimeError):
    """The ledger or a manifest is not what its chain of digests says (names it)."""


def entry_digest(entry: Mapping[str, Any]) -> str:
    """16 hex digits of the SHA-256 of an entry's canonical JSON, ``digest`` left out."""
    body = {k: v for k, v in entry.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()[:16]


def file_sha256(path: str | Path) -> str:
    """16 hex digits of the SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:16]


def read_ledger(packings_dir: str | Path) -> list[dict[str, Any]]:
    """The entries of ``<packings_dir>/ledger.yaml`` ([] if there is none).

    Raises LedgerError for a file that is not a list of entries.
    """
    import yaml

    path = Path(packings_dir) / LEDGER
    if not path.is_file():
        return []
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise LedgerError(f"{path} is not YAML: {' '.join(str(exc).split())[:120]}") from exc
    entries = data.get("entries") if isinstance(data, dict) else None
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise LedgerError(f"{path} has no list of entries")
    return entries


def read_manifest(packings_dir: str | Path, entry: Mapping[str, Any]) -> list[dict[str, str]]:
    """The rows of an entry's manifest. Raises LedgerError if it is absent or its
    digest is not the one the entry records."""
    path = Path(packings_dir) / entry["manifest"]
    if not path.is_file():
        raise LedgerError(f"ledger entry {entry['entry']}: manifest {path} is missing")
    if file_sha256(path) != entry["manifest_sha256"]:
        raise LedgerError(f"ledger entry {entry['entry']}: manifest {path} was changed "
                          "after the migration")
    lines = path.read_text().splitlines()
    return [dict(zip(MANIFEST_COLUMNS, line.split("\t"), strict=True)) for line in lines[1:]]


def check_chain(entries: Sequence[Mapping[str, Any]]) -> None:
    """Each entry's digest is its own, ``previous`` the one before, numbers run 1, 2, ...

    Raises LedgerError naming the first entry that breaks the chain.
    """
    previous = None
    for number, entry in enumerate(entries, start=1):
        if entry.get("entry") != number:
            raise LedgerError(f"ledger entry {number} is numbered {entry.get('entry')!r}")
        if entry.get("digest") != entry_digest(entry):
            raise LedgerError(f"ledger entry {number} was edited: its digest "
                              f"{entry.get('digest')} is not {entry_digest(entry)}")
        if entry.get("previous") != previous:
            raise LedgerError(f"ledger entry {number}: previous {entry.get('previous')} is "
                              f"not the digest {previous} of entry {number - 1}")
        previous = entry["digest"]


def append_entry(packings_dir: str | Path, entry: dict[str, Any],
                 manifest: Sequence[Mapping[str, str]]) -> dict[str, Any]:
    """Write the manifest and append ``entry`` (numbered, chained, digested) to the
    ledger; returns the entry as written. Raises LedgerError for a broken ledger."""
    import yaml

    packings_dir = Path(packings_dir)
    entries = read_ledger(packings_dir)
    check_chain(entries)
    number = len(entries) + 1
    manifest_path = packings_dir / MANIFEST_DIR / f"{number:04d}.tsv"
    manifest_path.parent.mkdir(parents=True, exist_ok=True)
    rows = ["\t".join(MANIFEST_COLUMNS)] + ["\t".join(str(r[c]) for c in MANIFEST_COLUMNS)
                                            for r in manifest]
    manifest_path.write_text("\n".join(rows) + "\n")
    entry = {"entry": number, **entry,
             "manifest": manifest_path.relative_to(packings_dir).as_posix(),
             "manifest_sha256": file_sha256(manifest_path),
             "previous": entries[-1]["digest"] if entries else None}
    entry["digest"] = entry_digest(entry)
    text = HEADER + yaml.safe_dump({"entries": [*entries, entry]}, sort_keys=False,
                                   width=100, allow_unicode=False)
    tmp = packings_dir / (LEDGER + ".tmp")
    tmp.write_text(text)
    tmp.replace(packings_dir / LEDGER)
    return entry


def moved_files(packings_dir: str | Path,
                entries: Sequence[Mapping[str, Any]]) -> dict[str, tuple[int, dict[str, str]]]:
    """{file name below packings/: (entry number, manifest row)} of the latest entry that
    moved each file. Raises LedgerError as :func:`read_manifest`."""
    out: dict[str, tuple[int, dict[str, str]]] = {}
    for entry in entries:
        for row in read_manifest(packings_dir, entry):
            out[row["new"]] = (int(entry["entry"]), row)
    return out
