"""Benchmark of the theory: ``loosejam bench theory [--n 201] [--repeats 7]``.

Solves phi_RCP for the fitted closure on an n x n (R_r, X_s) grid (R_r linear in
[0.5, 1], X_s = 0 then log-spaced from 1e-4) and prints name=value lines; the last
line is ``grid_solve_seconds=<median CPU seconds of one solve>`` (one core).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ..theory.closures import Closure
from ..theory.grid import fine_axes
from ..theory.zaccone import solve_rcp
from . import plain_text


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(prog="loosejam bench theory",
                                     description=plain_text(__doc__.splitlines()[0]))
    parser.add_argument("--n", type=int, default=201, help="grid points per axis")
    parser.add_argument("--repeats", type=int, default=7, help="timed repeats (median)")
    args = parser.parse_args(argv)
    rr, xs = np.meshgrid(*fine_axes(args.n, args.n), indexing="ij")
    times = {}
    for label, closure in {
        "fitted": Closure("bmcsl_modified", 0.40, 0.85),
        "bmcsl": Closure("bmcsl"),
    }.items():
        solve_rcp(closure, rr, xs)  # warm-up
        samples = []
        for _ in range(args.repeats):
            start = time.process_time()
            solve_rcp(closure, rr, xs)
            samples.append(time.process_time() - start)
        times[label] = statistics.median(samples)
        print(f"grid_solve_seconds_{label}={times[label]:.4f}")
    print(f"grid_points={rr.size}")
    print(f"grid_solve_seconds={times['fitted']:.4f}")


if __name__ == "__main__":
    main()
