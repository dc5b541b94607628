"""Benchmarks of the jamming protocols: ``loosejam bench jam STUDY``.

Studies (each prints one line per packing and name=value summary lines):

* ``precision``: the default protocol against itself with each precision knob
  tightened one notch (pressure floor two rungs lower, / 4.6, fit over the lowest half decade,
  force tolerance / 10, twice the FIRE steps per minimisation) and with one more
  decompression step per decade (a change of the path, reported separately); prints
  the largest per-sample change of phi_J over the precision knobs,
  ``max_abs_change=<value>`` last.
* ``compare``: ``bisect``, ``extrapolate`` with each preparation, and ``paper_z6`` from
  the same starts (``--protocols`` picks some, or adds ``paper_z6/above_h_min``: the
  paper rule counting only overlaps above the energy tolerance's, issue #16); means,
  scatter, per-sample offsets to bisect (or to the default when bisect is not run),
  force evaluations, CPU seconds;
  with mono among the points, ``delta`` lines per other point and protocol: Delta =
  phi_J - phi_J(mono) paired by seed and the change of the offset to the reference
  (``offset_shift``), each with its standard error over seeds.
* ``cost``: the default protocol at ``--n`` (5000): ``median_cpu_seconds=<value>`` last.
* ``evals``: the default protocol on mono and (0.9, 0.1), seeds 1-5 at N = 5000
  (unless ``--n`` / ``--seeds``): per packing force evaluations, capped minimisations,
  phi_J, CPU s; ``cpu_seconds_median``, ``capped_minimisations_max`` and
  ``evals_per_packing_median=<value>`` last.
* ``physics``: mono and the 50:50 R_r = 1/1.4 mixture: mean phi_J, backbone Z, Q6.

Options: ``--n``, ``--seeds`` (comma list), ``--points`` ("mono" and/or "Rr:Xs"),
``--jobs`` (compare: packings in parallel processes; same table as serial),
``--bisect-tol`` (compare: the bisection's tolerance), ``--cache DIR`` (compare:
resumable; finished packings are stored in DIR and not rerun), ``--set KEY=VALUE``
(cost, physics, evals: a protocol setting other than the default's, as for
``loosejam jam``).
All CPU times are of one thread (``time.process_time``). Results go to stdout, the
packings' progress lines (at most one per packing every 2 s) to stderr.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..archive import engine_digest
from ..config import parse_overrides
from ..jamming.job import jam_packing
from ..jamming.protocols import DEFAULTS, settings_for
from . import plain_text

NOTCHES = {
    "base": {},
    # two rungs lower: pressure_floor / 10^(2/3) (a factor 4.6), fitting down to it; the
    # rungs are anchored at the floor, so the window is widened by the same 2/3 decade
    # to keep the ladder (and the path) of the default down to its floor
    "floor/4.6": {
        "pressure_floor": DEFAULTS["pressure_floor"]
        * 10.0 ** (-2.0 / DEFAULTS["steps_per_decade"]),
        "fit_decades": DEFAULTS["fit_decades"]
        + 2.0 / DEFAULTS["steps_per_decade"],
    },
    "fit_half_decade": {"fit_decades": 0.5},
    # every tolerance of a measured point (window_force_tol, 0 = force_tol); those of
    # the quench and of the steps above the fine rungs (quench_force_tol,
    # carry_force_tol) define the branch that is measured, like quench_phi
    "force_tol/10": {
        "force_tol": DEFAULTS["force_tol"] / 10,
        "window_force_tol": (DEFAULTS["window_force_tol"]
                             or DEFAULTS["force_tol"]) / 10,
    },
    "max_steps*2": {"max_steps": DEFAULTS["max_steps"] * 2},
    "steps_per_decade+1": {"steps_per_decade": DEFAULTS["steps_per_decade"] + 1},
}
PROTOCOL_VARIANTS = {
    "bisect": {"protocol": "bisect"},
    "extrapolate/quench": {"protocol": "extrapolate", "preparation": "quench"},
    "extrapolate/compress": {"protocol": "extrapolate", "preparation": "compress"},
    "paper_z6": {"protocol": "paper_z6"},
    # the residual-overlap artefact (issue #16): Z counts only pairs whose overlap exceeds
    # the one a pair holding energy_tol leaves; not in the default comparison
    "paper_z6/above_h_min": {"protocol": "paper_z6", "paper_z6_count": "above_h_min"},
}
#: the comparison run when --protocols is not given (docs/jamming.md's table).
DEFAULT_COMPARE = ("bisect", "extrapolate/quench", "extrapolate/compress", "paper_z6")
# most expensive first (measured, docs/jamming.md table), so that a --jobs pool drains evenly
COST_ORDER = ("bisect", "paper_z6", "paper_z6/above_h_min", "extrapolate/compress",
              "extrapolate/quench")


def _points(text: str) -> list[tuple[float, float]]:
    out = []
    for item in text.split(","):
        if item == "mono":
            out.append((1.0, 0.0))
        else:
            rr, xs = item.split(":")
            out.append((float(rr), float(xs)))
    return out


@dataclass(frozen=True)
class Sample:
    """What a study keeps of one packing (small and picklable, for ``--jobs``)."""

    phi_j: float
    force_evaluations: int
    cpu_seconds: float
    line: str


def _sd(values: np.ndarray) -> float:
    """Sample standard deviation; NaN for a single sample (no scatter to estimate)."""
    return float(values.std(ddof=1)) if values.size > 1 else float("nan")


def _line(point, seed, values, result) -> str:
    o = result.outcome
    return (
        f"Rr={point[0]:.4f} Xs={point[1]:.4f} seed={seed} {values or 'default'}: "
        f"status={o.status} phi_j={o.phi_j:.7f} err={o.phi_j_err:.1e} "
        f"z_backbone={result.observables.z_backbone:.4f} q6={result.observables.q6:.4f} "
        f"crystal={result.observables.crystal_fraction:.3f} evals={result.force_evaluations} "
        f"cpu={result.cpu_seconds:.1f} capped={o.capped_minimisations}"
    )


def _jam(point, seed, n, values):
    # progress (phase, phi, p, evaluations; one line per 2 s) on stderr, data on stdout
    return jam_packing(point[0], point[1], seed, n, settings_for(values),
                       progress=sys.stderr)


def _run(point, seed, n, values):
    result = _jam(point, seed, n, values)
    print(_line(point, seed, values, result), flush=True)
    return result


def settings_key(values: dict) -> dict:
    """The settings a cache entry is keyed by: every field the protocol reads, defaults
    filled in, so that a changed default is a new key (the overrides alone are not)."""
    return json.loads(json.dumps(settings_for(values).fields_read()))


def cached_json(cache, record: dict, compute) -> dict:
    """``compute()`` (a JSON-able dict), or the one stored in folder ``cache`` for the same
    ``record`` (start, settings, engine sources); a new result is stored atomically.

    ``cache`` None: always compute, store nothing. The file is ``<sha256(record)>.json``
    holding {"packing": record, "sample": result}: a killed run leaves no half-written
    entry, and a changed engine (:func:`loosejam.archive.engine_digest`, comments and
    docstrings aside) or setting is a new key (rerun, not reused).
    """
    if cache is None:
        return compute()
    key = hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()[:20]
    path = Path(cache) / f"{key}.json"
    if path.exists():
        return json.loads(path.read_text())["sample"]
    result = compute()
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_suffix(f".{os.getpid()}.tmp")
    partial.write_text(json.dumps({"packing": record, "sample": result}, indent=1))
    os.replace(partial, path)
    return result


def _sample(point, seed, n, values, cache=None, source="") -> Sample:
    """One packing's Sample; with ``cache`` (a folder) read it from there if a run of the
    same start, settings and engine sources (``source``) is stored, else run and store it."""
    record = {"size_ratio": point[0], "x_small": point[1], "seed": seed, "n_particles": n,
              "settings": settings_key(values), "source": source}

    def compute() -> dict:
        result = _jam(point, seed, n, values)
        return asdict(Sample(result.outcome.phi_j, result.force_evaluations,
                             result.cpu_seconds, _line(point, seed, values, result)))

    return Sample(**cached_json(cache, record, compute))


def precision(points, seeds, n) -> None:
    """Per-sample change of phi_J when each knob is tightened one notch."""
    changes = {name: [] for name in NOTCHES if name != "base"}
    for point in points:
        for seed in seeds:
            base = _run(point, seed, n, {}).outcome.phi_j
            for name in changes:
                change = _run(point, seed, n, NOTCHES[name]).outcome.phi_j - base
                changes[name].append(change)
                print(f"change[{name}] Rr={point[0]} Xs={point[1]} seed={seed}: {change:+.2e}")
    for name, values in changes.items():
        d = np.array(values)
        print(f"notch name={name} max_abs={np.abs(d).max():.2e} mean={d.mean():+.1e} "
              f"sd={_sd(d):.1e} packings={d.size}")
    # steps_per_decade+1 takes a different path: a protocol parameter, not a precision knob
    worst = max(np.abs(v).max() for k, v in changes.items() if k != "steps_per_decade+1")
    print(f"max_abs_change={worst:.2e}")


def compare(points, seeds, n, protocols=DEFAULT_COMPARE, jobs=1,
            bisect_tol=None, cache=None) -> None:
    """Protocols from the same starts: phi_J, offsets to the reference, cost.

    The reference is ``bisect`` when it is among ``protocols``, else the default
    (``extrapolate/quench``), which is then added. ``jobs`` > 1 runs the packings in
    that many processes (the most expensive protocols first); each packing is the same
    computation as in a serial run and its CPU seconds are its own process's, so the
    table does not depend on ``jobs``. Packing lines come in completion order.
    ``bisect_tol`` overrides the bisection's tolerance (default: the schema's);
    its trials do not depend on it, so a looser one is the prefix of a tighter run.
    ``cache``: a folder that makes the comparison resumable; each finished packing is
    stored there (one JSON file, keyed by start, settings and the engine digest)
    and read back instead of rerun, so a long comparison can be finished in several runs.
    """
    source = engine_digest() if cache is not None else ""
    variants = dict(PROTOCOL_VARIANTS)
    if bisect_tol is not None:
        variants["bisect"] = {**variants["bisect"], "bisect_tol": bisect_tol}
    reference = "bisect" if "bisect" in protocols else "extrapolate/quench"
    protocols = [reference, *[p for p in protocols if p != reference]]
    print(f"reference={reference}")
    by_cost = [p for p in COST_ORDER if p in protocols]
    tasks = [(point, name, s) for name in by_cost for point in points for s in seeds]
    samples = {}
    if jobs <= 1:
        for point, name, s in tasks:
            samples[point, name, s] = _sample(point, s, n, variants[name], cache, source)
            print(samples[point, name, s].line, flush=True)
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(_sample, point, s, n, variants[name], cache, source):
                       (point, name, s)
                       for point, name, s in tasks}
            for future in as_completed(futures):
                samples[futures[future]] = future.result()
                print(samples[futures[future]].line, flush=True)
    for point in points:
        ref = np.array([samples[point, reference, s].phi_j for s in seeds])
        for name in protocols:
            results = [samples[point, name, s] for s in seeds]
            phi = np.array([r.phi_j for r in results])
            offset = phi - ref
            print(
                f"protocol={name} Rr={point[0]} Xs={point[1]} n={n}: "
                f"mean={phi.mean():.5f} sd={_sd(phi):.5f} "
                f"offset_mean={offset.mean():+.5f} offset_sd={_sd(offset):.5f} "
                f"evals_median={statistics.median(r.force_evaluations for r in results):.3g} "
                f"cpu_median={statistics.median(r.cpu_seconds for r in results):.1f}"
            )
    _print_deltas(samples, points, seeds, n, protocols, reference)


def _print_deltas(samples, points, seeds, n, protocols, reference) -> None:
    # Delta = phi_J(point) - phi_J(mono), paired by seed (the same start for every
    # composition), and how much the protocol's offset to the reference moves with
    # composition: only that change can fake or hide a valley.
    mono = (1.0, 0.0)
    if mono not in points:
        return
    phi = {key: sample.phi_j for key, sample in samples.items()}
    for point in (p for p in points if p != mono):
        for name in protocols:
            delta = np.array([phi[point, name, s] - phi[mono, name, s] for s in seeds])
            shift = delta - np.array([phi[point, reference, s] - phi[mono, reference, s]
                                      for s in seeds])
            root_n = np.sqrt(len(seeds))
            print(
                f"delta protocol={name} Rr={point[0]} Xs={point[1]} n={n}: "
                f"delta={delta.mean():+.2e} delta_sem={_sd(delta) / root_n:.1e} "
                f"offset_shift={shift.mean():+.2e} offset_shift_sem={_sd(shift) / root_n:.1e}"
            )


def cost(points, seeds, n, settings=None) -> None:
    """Median CPU seconds and force evaluations of the default protocol (or of the
    default with ``settings``, a dict of protocol settings, overridden)."""
    results = [_run(p, s, n, settings or {}) for p in points for s in seeds]
    print(f"median_force_evaluations={statistics.median(r.force_evaluations for r in results):.4g}")
    print(f"median_cpu_seconds={statistics.median(r.cpu_seconds for r in results):.1f}")


def evals(points, seeds, n, settings=None) -> None:
    """Force evaluations per packing of the default protocol (issue #17's measure).

    One line per packing (its evaluations, minimisations stopped at max_steps, phi_J,
    CPU seconds), then ``cpu_seconds_median=``, ``capped_minimisations_max=`` and last
    ``evals_per_packing_median=<value>``. Evaluations are deterministic (the figure
    to quote); CPU seconds are those of this one run. ``settings`` as for ``cost``.
    """
    results = []
    for point in points:
        for seed in seeds:
            result = _jam(point, seed, n, settings or {})
            results.append(result)
            print(f"packing Rr={point[0]:.4f} Xs={point[1]:.4f} seed={seed} n={n}: "
                  f"status={result.outcome.status} evals={result.force_evaluations} "
                  f"capped={result.outcome.capped_minimisations} "
                  f"phi_j={result.outcome.phi_j:.7f} cpu={result.cpu_seconds:.1f}", flush=True)
    print(f"cpu_seconds_median={statistics.median(r.cpu_seconds for r in results):.1f}")
    print(f"capped_minimisations_max={max(r.outcome.capped_minimisations for r in results)}")
    median = statistics.median(r.force_evaluations for r in results)
    print(f"evals_per_packing_median={median:.10g}")


def physics(points, seeds, n, settings=None) -> None:
    """Mean phi_J, backbone Z and Q6 per point (``settings`` as for ``cost``)."""
    for point in points:
        results = [_run(point, s, n, settings or {}) for s in seeds]
        phi = np.array([r.outcome.phi_j for r in results])
        z = np.array([r.observables.z_backbone for r in results])
        bound = np.array([6 - 4 / r.observables.n_backbone for r in results])
        q6 = max(r.observables.q6 for r in results)
        print(
            f"physics Rr={point[0]:.4f} Xs={point[1]} n={n}: phi_j_mean={phi.mean():.5f} "
            f"phi_j_sd={_sd(phi):.5f} z_backbone_min={z.min():.4f} "
            f"z_minus_bound_min={(z - bound).min():+.4f} q6_max={q6:.4f}"
        )


STUDIES = {"precision": precision, "compare": compare, "cost": cost, "physics": physics,
           "evals": evals}
#: (N, seeds) of a study when --n / --seeds are not given: ``evals`` is issue #17's
#: measure (N = 5000, seeds 1-5), the others docs/jamming.md's (N = 1000, seeds 1-8).
DEFAULT_RUN = {"evals": (5000, "1,2,3,4,5")}


def main(argv: list[str] | None = None) -> None:
    """Run one study."""
    parser = argparse.ArgumentParser(prog="loosejam bench jam",
                                     description=plain_text(__doc__.splitlines()[0]))
    parser.add_argument("study", choices=sorted(STUDIES),
                        help="which study to run (the module docstring says what each prints)")
    parser.add_argument("--n", type=int, default=None, help="N (default 1000; evals 5000)")
    parser.add_argument("--seeds", default=None,
                        help="comma list (default 1,...,8; evals 1,...,5)")
    parser.add_argument("--points", default="mono,0.9:0.1",
                        help="comma list of mono or R_r:X_s (default mono,0.9:0.1)")
    parser.add_argument("--protocols", default=",".join(DEFAULT_COMPARE),
                        help=f"compare: comma list of {sorted(PROTOCOL_VARIANTS)} (default "
                        f"{','.join(DEFAULT_COMPARE)})")
    parser.add_argument("--jobs", type=int, default=1,
                        help="compare: packings run in this many processes (default 1)")
    parser.add_argument("--cache", default=None,
                        help="compare: folder of finished packings (resumable runs)")
    parser.add_argument("--bisect-tol", type=float, default=None,
                        help="compare: the bisection's tolerance on phi "
                        f"(default {DEFAULTS['bisect_tol']:g})")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="cost, physics, evals: override a protocol setting "
                        "(repeatable)")
    args = parser.parse_args(argv)
    n_default, seeds_default = DEFAULT_RUN.get(args.study, (1000, "1,2,3,4,5,6,7,8"))
    args.n = n_default if args.n is None else args.n
    args.seeds = seeds_default if args.seeds is None else args.seeds
    try:
        seeds = [int(s) for s in args.seeds.split(",")]
        points = _points(args.points)
    except ValueError as err:
        parser.error(f"--seeds/--points: {err} (seeds: a comma list of integers; "
                     "points: mono or R_r:X_s, comma separated)")
    print(f"study={args.study} n={args.n} seeds={seeds}", file=sys.stderr)
    if args.study == "compare":
        unknown = set(args.protocols.split(",")) - set(PROTOCOL_VARIANTS)
        if unknown:
            parser.error(f"--protocols: unknown {sorted(unknown)}")
        if args.jobs < 1:
            parser.error(f"--jobs must be >= 1, got {args.jobs}")
        if args.bisect_tol is not None and not args.bisect_tol > 0:
            parser.error(f"--bisect-tol must be > 0, got {args.bisect_tol}")
        compare(points, seeds, args.n, tuple(args.protocols.split(",")),
                args.jobs, args.bisect_tol, args.cache)
        return
    if not args.set:
        STUDIES[args.study](points, seeds, args.n)
        return
    if args.study not in ("cost", "physics", "evals"):
        parser.error(f"--set applies to cost, physics and evals, not {args.study}")
    try:
        settings = parse_overrides(args.set)
        settings_for(settings)  # a bad field or value fails before any work
    except (TypeError, ValueError) as err:
        parser.error(f"--set: {err}")
    STUDIES[args.study](points, seeds, args.n, settings)


if __name__ == "__main__":
    main()
