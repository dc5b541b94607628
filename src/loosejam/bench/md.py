"""The damped compression's convergence with its own knobs: ``loosejam bench md``.

For each point, seed and strain rate, ONE damped compression (the ``paper_md_*``
protocol, :mod:`loosejam.jamming.dynamic`, every other setting the default) from the
same minimised start. One line per compression (``md Rr=... rate=...:``) with:

* ``z6``, ``knee``: the two stops of the relaxed contact count (the protocol's values);
* ``naive_z6``, ``naive_knee``: the same stops of the naive count (every pair with any
  overlap in the moving state; the unconverged count);
* ``z6_h/10``, ``z6_h*10`` (and ``knee_...``): the relaxed stops with the contact
  threshold ``md_h_min`` a factor 10 lower and higher, recounted on the same probes;
* ``knee_f=<f>``: the knee with detector fraction f (``KNEE_FRACTIONS``);
* ``p_z6``, ``h_z6``, ``p_knee``, ``h_knee``: pressure (eps/d_l^3) and largest overlap
  h = 1 - r/sigma_ij of the probe each stop uses (relative to a radius: 2 h);
* ``evals``, ``cpu`` (force evaluations including the probes', CPU s of one thread).

Then per (point, rate, stop) ``mean`` lines (mean +- SE over seeds, per-seed s.d.),
per (rate, stop) and non-mono point ``delta`` lines (Delta = (phi - phi_mono)/phi_mono,
paired by seed, +- SE), and per (point, stop) ``rate_step`` lines: the change of the
mean between consecutive rates (same seeds, paired) +- SE. The last line is
``rate_change_slowest=<value>``: the largest |paired change| between the two slowest
rates over points and the stops z6 and knee (convergence: small against the SE).

Options: ``--n`` (default 1000), ``--seeds`` (default 1,2,3), ``--points`` ("mono"
and/or "Rr:Xs", default mono,0.9:0.1), ``--rates`` (1/t0, default 1e-4,3e-5,1e-5),
``--jobs`` (compressions in parallel processes), ``--cache DIR`` (resumable: finished
compressions are stored there as JSON and not rerun), ``--set KEY=VALUE`` (another
protocol setting for every compression, e.g. ``md_relax_max_steps=40000``),
``--naive`` (the naive count only, no probes: ``naive_z6``, ``naive_knee`` and the
moving state's pressure ``p_naive_z6``, the unconverged settings; cheap, ~1e4 steps at
rate 1e-4; ``rate_change_slowest`` is then of the naive stops).
Units: d_l, eps, m = 1; t0 = sqrt(m d_l^2/eps).
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed

import numpy as np

from ..archive import engine_digest
from ..config import parse_overrides
from ..jamming.dynamic import compress, crossing_phi, knee_phi, overlaps
from ..jamming.packing import composition, initial_state, set_phi
from ..jamming.protocols import Driver, settings_for
from ..jamming.protocols.paper_md import md_outcomes
from . import plain_text
from .jam import _points, _sd, cached_json, settings_key

#: the stops summarised (relaxed and naive count, threshold variants).
STOPS = ("z6", "knee", "naive_z6", "naive_knee", "z6_h/10", "z6_h*10", "knee_h/10",
         "knee_h*10")
#: the stops of ``--naive`` runs (no probes).
NAIVE_STOPS = ("naive_z6", "naive_knee")
#: the factors of the contact threshold h_min recounted on the same probes.
THRESHOLD_FACTORS = {"h/10": 0.1, "h*10": 10.0}
#: entries of the cache key's engine beyond the packing job's source (which already
#: holds jamming/dynamic.py): the functions that compute a cached record, so that an
#: edit of a recount or a stop's definition here is a new key, not a stale hit.
MD_SOURCE = (("loosejam.bench.md", "compression_record"), ("loosejam.bench.md", "naive_record"))


def _curve(trace, h_min: float) -> tuple[np.ndarray, np.ndarray]:
    """(phi, Z over all particles) of the probed samples, counting pairs with h > h_min."""
    keys = sorted(trace.probes)
    z = []
    for k in keys:
        probe = trace.probes[k]
        _, _, h = overlaps(probe)
        z.append(2.0 * np.count_nonzero(h > h_min) / probe.n)
    return np.array([trace.samples[k].phi for k in keys]), np.array(z)


def compression_record(point, seed: int, n: int, rate: float, values: dict) -> dict:
    """Run one damped compression and return the numbers of one ``md`` line (a dict).

    Start: the protocol's own (random start at ``phi_start`` minimised, as
    :func:`loosejam.jamming.job.jam_md_packings`). A stop that is not reached is NaN.
    Raises ValueError for bad settings.
    """
    settings = settings_for({**values, "protocol": "paper_md_z6", "md_strain_rate": rate})
    start = time.process_time()
    state = initial_state(composition(n, point[0], point[1]), seed, settings.phi_start)
    set_phi(state, settings.phi_start)
    driver = Driver(settings, f" Rr={point[0]} Xs={point[1]} seed={seed} rate={rate:g}",
                    sys.stderr)
    driver.minimise(state, decide=True)
    outcomes = md_outcomes(driver, state)
    trace = driver.md_trace
    h_min = settings.md_h_min
    record = {"z6": trace.z6(), "knee": trace.knee(),
              "naive_z6": trace.z6("naive"), "naive_knee": trace.knee("naive")}
    for name, factor in THRESHOLD_FACTORS.items():
        phi, z = _curve(trace, h_min * factor)
        record[f"z6_{name}"] = crossing_phi(phi, z, settings.paper_z_target)
        record[f"knee_{name}"] = knee_phi(phi, z, settings.md_knee_fraction)
    for fraction, phi in trace.knee_sensitivity().items():
        record[f"knee_f={fraction:g}"] = phi
    for label, stop in (("z6", "paper_md_z6"), ("knee", "paper_md_knee")):
        out = outcomes[stop]
        k = trace.sample_at(out.phi_j) if math.isfinite(out.phi_j) else None
        smp = trace.samples[k] if k is not None else None
        record[f"p_{label}"] = smp.pressure_relaxed if smp else math.nan
        record[f"h_{label}"] = smp.max_overlap_relaxed if smp else math.nan
    record["evals"] = driver.force_evaluations
    record["cpu"] = time.process_time() - start
    return record


def naive_record(point, seed: int, n: int, rate: float, values: dict) -> dict:
    """The naive count's stops of one compression without probes (the unconverged
    settings: Z = every pair with any overlap in the moving state); the same start as
    :func:`compression_record`. Also the moving state's pressure at the naive Z = 6
    sample. Raises ValueError for bad settings."""
    s = settings_for({**values, "protocol": "paper_md_z6", "md_strain_rate": rate})
    start = time.process_time()
    state = initial_state(composition(n, point[0], point[1]), seed, s.phi_start)
    set_phi(state, s.phi_start)
    driver = Driver(s, f" Rr={point[0]} Xs={point[1]} seed={seed} rate={rate:g}", sys.stderr)
    driver.minimise(state, decide=True)
    trace = compress(state, s, naive_only=True)
    z6 = trace.z6("naive")
    at = next((smp for smp in trace.samples if smp.phi >= z6), None) if math.isfinite(z6) \
        else None
    return {"naive_z6": z6, "naive_knee": trace.knee("naive"),
            "p_naive_z6": at.pressure_moving if at else math.nan,
            "evals": driver.force_evaluations + trace.force_evaluations,
            "cpu": time.process_time() - start}


def _format(point, seed, rate, record) -> str:
    def num(key):
        value = record[key]
        if key in ("evals",):
            return f"{key}={int(value)}"
        if key == "cpu":
            return f"{key}={value:.1f}"
        if key.startswith(("p_", "h_")):
            return f"{key}={value:.2e}"
        return f"{key}={value:.5f}"

    return (f"md Rr={point[0]:.4f} Xs={point[1]:.4f} seed={seed} rate={rate:g}: "
            + " ".join(num(k) for k in record))


def _run_one(point, seed, n, rate, values, cache, source, naive=False) -> dict:
    record = {"size_ratio": point[0], "x_small": point[1], "seed": seed, "n_particles": n,
              "settings": settings_key({**values, "protocol": "paper_md_z6",
                                        "md_strain_rate": rate}), "source": source,
              "study": "md_naive" if naive else "md"}
    compute = naive_record if naive else compression_record
    return cached_json(cache, record, lambda: compute(point, seed, n, rate, values))


def _mean_se(values: list[float]) -> tuple[float, float, float]:
    a = np.array([v for v in values if math.isfinite(v)])
    if a.size == 0:
        return math.nan, math.nan, math.nan
    sd = _sd(a)
    return float(a.mean()), sd / math.sqrt(a.size), sd


def summarise(records: dict, points, seeds, rates, stops=STOPS) -> float:
    """Print the ``mean``, ``delta`` and ``rate_step`` lines of ``stops``; return
    rate_change_slowest over the first two stops (z6 and knee of the count used)."""
    for point in points:
        for rate in rates:
            for stop in stops:
                m, se, sd = _mean_se([records[point, s, rate][stop] for s in seeds])
                print(f"mean Rr={point[0]:.4f} Xs={point[1]:.4f} rate={rate:g} stop={stop}: "
                      f"phi={m:.5f} se={se:.1e} sd={sd:.1e} seeds={len(seeds)}")
    mono = (1.0, 0.0)
    if mono in points:
        for rate in rates:
            for stop in stops:
                for point in points:
                    if point == mono:
                        continue
                    d = [(records[point, s, rate][stop] - records[mono, s, rate][stop])
                         / records[mono, s, rate][stop] for s in seeds]
                    m, se, _ = _mean_se(d)
                    print(f"delta Rr={point[0]:.4f} Xs={point[1]:.4f} rate={rate:g} "
                          f"stop={stop}: delta={m:+.2e} se={se:.1e} (paired by seed)")
    ordered = sorted(rates, reverse=True)  # fastest first
    worst = math.nan
    for point in points:
        for stop in stops:
            for fast, slow in itertools.pairwise(ordered):
                d = [records[point, s, slow][stop] - records[point, s, fast][stop]
                     for s in seeds]
                m, se, _ = _mean_se(d)
                print(f"rate_step Rr={point[0]:.4f} Xs={point[1]:.4f} stop={stop} "
                      f"{fast:g}->{slow:g}: change={m:+.2e} se={se:.1e}")
                if slow == ordered[-1] and stop in stops[:2] and math.isfinite(m):
                    worst = abs(m) if not math.isfinite(worst) else max(worst, abs(m))
    return worst


def run(points, seeds, n, rates, values=None, jobs=1, cache=None, naive=False) -> float:
    """All compressions (serially or in ``jobs`` processes), their lines and summary.

    Returns rate_change_slowest (see the module docstring); NaN with one rate.
    """
    values = dict(values or {})
    source = engine_digest(extra=MD_SOURCE) if cache is not None else ""
    tasks = [(p, s, r) for r in sorted(rates) for p in points for s in seeds]  # slowest first
    records = {}
    if jobs == 1:
        for p, s, r in tasks:
            records[p, s, r] = _run_one(p, s, n, r, values, cache, source, naive)
            print(_format(p, s, r, records[p, s, r]), flush=True)
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(_run_one, p, s, n, r, values, cache, source, naive): (p, s, r)
                       for p, s, r in tasks}
            for future in as_completed(futures):
                records[futures[future]] = future.result()
        for p, s, r in tasks:
            print(_format(p, s, r, records[p, s, r]), flush=True)
    return summarise(records, points, seeds, rates, NAIVE_STOPS if naive else STOPS)


def main(argv: list[str] | None = None) -> None:
    """``loosejam bench md``: see the module docstring."""
    parser = argparse.ArgumentParser(prog="loosejam bench md",
                                     description=plain_text(__doc__.splitlines()[0]))
    parser.add_argument("--n", type=int, default=1000, help="spheres N per packing (default 1000)")
    parser.add_argument("--seeds", default="1,2,3", help="comma list of seeds (default 1,2,3)")
    parser.add_argument("--points", default="mono,0.9:0.1",
                        help="comma list of mono or R_r:X_s (default mono,0.9:0.1)")
    parser.add_argument("--rates", default="1e-4,3e-5,1e-5",
                        help="strain rates (1/t0), comma list")
    parser.add_argument("--jobs", type=int, default=1,
                        help="compressions run in this many processes (default 1)")
    parser.add_argument("--cache", default=None, help="folder of finished compressions")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a protocol setting, key=value (repeatable)")
    parser.add_argument("--naive", action="store_true",
                        help="the naive count only, no probes (the unconverged settings)")
    args = parser.parse_args(argv)
    try:
        seeds = [int(s) for s in args.seeds.split(",")]
        rates = [float(r) for r in args.rates.split(",")]
        points = _points(args.points)
    except ValueError as err:
        parser.error(f"--seeds/--rates/--points: {err}")
    if args.n < 2 or args.jobs < 1 or not all(r > 0 and math.isfinite(r) for r in rates):
        parser.error("--n must be >= 2, --jobs >= 1 and every rate a finite number > 0")
    try:
        values = parse_overrides(args.set)
        settings_for({**values, "protocol": "paper_md_z6"})  # a bad value fails before any work
    except (TypeError, ValueError) as err:
        parser.error(f"--set: {err}")
    print(f"study=md n={args.n} seeds={seeds} rates={rates}", file=sys.stderr)
    worst = run(points, seeds, args.n, rates, values, args.jobs, args.cache, args.naive)
    print(f"rate_change_slowest={worst:.2e}")


if __name__ == "__main__":
    main()
