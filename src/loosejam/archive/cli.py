"""The CLI: ``loosejam archive {verify,migrate,prune}`` (see docs/pipeline.md)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .migrate import migrate
from .verify import prune, verify


def _merge(base: dict, over: Mapping) -> dict:
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = value
    return base


def load_workflow_config(configfiles: Sequence[str | Path] = ()) -> dict[str, Any]:
    """config.yaml of the working directory with each ``--configfile`` deep-merged over
    it (lists replaced), as Snakemake does. Raises ValueError naming a file that is
    missing or not a YAML mapping."""
    import yaml

    config: dict[str, Any] = {}
    for file in ("config.yaml", *configfiles):
        path = Path(file)
        if not path.is_file():
            raise ValueError(f"--configfile {file}: no such file"
                             if file != "config.yaml" else
                             "config.yaml: not found in the working directory (run from "
                             "the repository root)")
        try:
            data = yaml.safe_load(path.read_text()) or {}
        except yaml.YAMLError as exc:
            raise ValueError(f"{file}: not YAML ({' '.join(str(exc).split())[:100]})") \
                from exc
        if not isinstance(data, dict):
            raise ValueError(f"{file}: a config must be a mapping of keys")
        _merge(config, data)
    return config


def _count(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def add_parser(sub) -> None:
    """Add ``archive {verify,migrate,prune}`` to the CLI's subparsers ``sub``."""
    archive = sub.add_parser("archive", help="check, migrate or prune the packing archive")
    actions = archive.add_subparsers(dest="action", required=True)
    verify_p = actions.add_parser(
        "verify", help="check the ledger and keys, re-jam archived packings, compare bits")
    verify_p.add_argument("--n", type=_count, default=2,
                          help="packings to re-jam, over every study, cheapest first "
                               "(0: ledger and keys only; default 2)")
    verify_p.add_argument("--entry", type=_positive, default=None,
                          help="re-jam every packing ledger entry ENTRY re-jammed instead")
    verify_p.add_argument("--jobs", type=_positive, default=1,
                          help="re-jams in parallel (default 1)")
    migrate_p = actions.add_parser(
        "migrate", help="move packings of older keys to the current code after a "
                        "verified re-jam sample")
    migrate_p.add_argument("--jobs", type=_positive, default=1,
                           help="re-jams in parallel (default 1)")
    migrate_p.add_argument("--dry-run", action="store_true",
                           help="only list the sample it would re-jam")
    prune_p = actions.add_parser("prune", help="delete packings no current key names")
    prune_p.add_argument("--dry-run", action="store_true",
                         help="only list them, one per line")
    for p in (verify_p, migrate_p, prune_p):
        p.add_argument("--configfile", action="append", default=[],
                       help="merged over ./config.yaml like Snakemake's (repeatable)")


def main(args) -> int:
    """Run ``loosejam archive ...`` for parsed ``args``; returns the exit status (2 for
    a bad config or argument, with one line on stderr)."""
    from ..config import ConfigError
    from ..preflight import check_workflow_config

    try:
        config = check_workflow_config(load_workflow_config(args.configfile))
        if args.action == "verify":
            return verify(config, n=args.n, entry=args.entry, jobs=args.jobs)
        if args.action == "migrate":
            return migrate(config, jobs=args.jobs, dry_run=args.dry_run)
        prune(config, dry_run=args.dry_run)
        return 0
    except (ConfigError, ValueError) as exc:
        print(f"loosejam archive {args.action}: {' '.join(str(exc).split())}",
              file=sys.stderr)
        return 2
