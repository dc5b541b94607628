"""Benchmarks of loosejam, outside the engine: ``loosejam bench NAME [ARGS]``.

* ``dem``: the FIRE kernel's ns per particle-step against the hand-written kernel
  (``loosejam.bench.dem``);
* ``theory``: CPU seconds of one phi_RCP solve on an n x n grid
  (``loosejam.bench.theory``);
* ``jam``: the jamming protocols' studies ``precision``, ``compare``, ``cost``,
  ``physics``, ``evals`` (``loosejam.bench.jam``);
* ``md``: the damped compression (``paper_md_*``) against its strain rate, contact
  threshold and knee fraction (``loosejam.bench.md``).

Each module exposes ``main(argv)`` and prints ``name=value`` lines on stdout (the
last line is the headline figure); progress goes to stderr. The library never
imports this package.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence

#: benchmark name -> its module.
BENCHMARKS: dict[str, str] = {
    "dem": "loosejam.bench.dem",
    "theory": "loosejam.bench.theory",
    "jam": "loosejam.bench.jam",
    "md": "loosejam.bench.md",
}


def module_for(name: str):
    """The module of benchmark ``name`` (one of ``BENCHMARKS``).

    Raises ValueError for an unknown name.
    """
    if name not in BENCHMARKS:
        raise ValueError(f"benchmark {name!r}: must be one of {sorted(BENCHMARKS)}")
    return importlib.import_module(BENCHMARKS[name])


def main(argv: Sequence[str] | None = None) -> int:
    """``loosejam bench NAME [ARGS ...]``: run benchmark NAME's ``main(ARGS)``.

    Returns the exit status (0, or 2 for an unknown name).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(f"usage: loosejam bench {{{','.join(BENCHMARKS)}}} [ARGS ...]\n\n"
              + plain_text(__doc__), file=sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    try:
        module = module_for(argv[0])
    except ValueError as exc:
        print(f"loosejam bench: error: {exc}", file=sys.stderr)
        return 2
    module.main(argv[1:])
    return 0


def plain_text(doc: str | None) -> str:
    """A docstring as plain text for ``--help``: RST double backticks removed."""
    return (doc or "").replace("``", "")
