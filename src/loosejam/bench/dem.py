"""Benchmark of the DEM engine: ``loosejam bench dem`` prints name=value lines.

Standard system (the issue's): N = 5000 spheres, diameters 1.0 (first half) and 0.85
(second half), periodic cube at phi = 0.66, positions ``rng.random((N, 3)) * L`` with
``rng = numpy.random.default_rng(20250722)`` (its first draw), Hertz eps = 1, m = 1,
skin 0.2, FIRE 2.0 for 2000 iterations with tolerances 0, dt_start 0.02, dt_max 0.2.
Each figure is the median over ``--repeats`` (3) runs of the CPU time of this thread
(``time.thread_time``; the kernels are serial), divided by N x steps; compilation is
excluded (a short warm-up run first). ``--distribution F --polydispersity D`` replaces
the two halves by the N quantile diameters of family F (mean 1; those of a packing,
``loosejam.jamming.packing.diameters_for``): the cell side follows the largest pair
diameter, so this measures what a wide size distribution costs.

Lines: the system; the scene kernel's and the hand-written kernel's figures (timed
interleaved) and the ratio scene / hand-written; with ``--scaling`` one line per N
(1000 ... 100000) with its figure, rebuilds per 1000 steps and the cost of one
rebuild (ns per particle), then
``scaling_max_over_min``; ``rebuilds_per_1000_steps``; ``rebuild_ns_per_particle``
(one neighbour-list build);
``dynamics_ns_per_particle_step`` (velocity Verlet, no effect),
``damped_dynamics_ns_per_particle_step`` (with viscous damping) on the line before
the last and, last, ``ns_per_particle_step`` (FIRE).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence

import numpy as np

from loosejam.bench import plain_text
from loosejam.bench.handwritten import fire_hertz_handwritten
from loosejam.dem.dynamics import run_dynamics
from loosejam.dem.fire import minimise, prepare_cache
from loosejam.dem.neighbours import build_list
from loosejam.dem.scene import Scene
from loosejam.dem.state import State, random_state

SEED = 20250722


def standard_state(n: int, phi: float, diameters: np.ndarray | None = None) -> State:
    """The benchmark start: halves of diameters 1.0 and 0.85 (or ``diameters``), uniform
    positions from the benchmark's seed."""
    d = np.r_[np.full(n // 2, 1.0), np.full(n - n // 2, 0.85)] if diameters is None \
        else np.asarray(diameters, dtype=float)
    return random_state(d, phi, SEED)


def _cpu(fn: Callable[[], object]) -> float:
    t0 = time.thread_time()
    fn()
    return time.thread_time() - t0


def _fire_scene(skin: float) -> Scene:
    return Scene.from_config(
        {"law": "hertz", "skin": skin, "fire": {"dt_start": 0.02, "dt_max": 0.2}}
    )


def time_fire(start: State, scene: Scene, steps: int, repeats: int) -> tuple[float, int]:
    """Median ns per particle-step of FIRE and the rebuilds of one run."""
    minimise(start.copy(), scene, max_steps=5, force_tol=0.0, energy_tol=0.0)
    times, rebuilds = [], 0
    for _ in range(repeats):
        s = start.copy()
        out: list = []
        times.append(
            _cpu(
                lambda s=s, out=out: out.append(
                    minimise(s, scene, max_steps=steps, force_tol=0.0, energy_tol=0.0)
                )
            )
        )
        rebuilds = out[0].n_rebuilds
    return float(np.median(times)) / (start.n * steps) * 1e9, rebuilds


def time_rebuild(start: State, skin: float, repeats: int) -> float:
    """Median ns per particle of one neighbour-list build (sort + half list) of ``start``."""
    build_list(start.positions, start.diameters, start.box, skin)  # compile / warm up
    times = [_cpu(lambda: build_list(start.positions, start.diameters, start.box, skin))
             for _ in range(max(repeats, 5))]
    return float(np.median(times)) / start.n * 1e9


def _run_handwritten(state: State, scene: Scene, steps: int) -> int:
    cache, rebuild_first = prepare_cache(state, scene.skin)
    v = np.zeros((state.n, 3))
    f = np.zeros((state.n, 3))
    nl, n_rebuilds, _ = fire_hertz_handwritten(cache.arrays(), v, f, scene.fire.constants(),
                                               int(steps), rebuild_first)
    cache.adopt(nl)
    cache.store(state.positions)
    return int(n_rebuilds)


def time_compare(start: State, scene: Scene, steps: int, repeats: int) -> tuple[float, float]:
    """Interleaved medians (scene kernel, hand-written kernel), ns per particle-step."""
    minimise(start.copy(), scene, max_steps=5, force_tol=0.0, energy_tol=0.0)
    _run_handwritten(start.copy(), scene, 5)
    a, b = [], []
    for _ in range(repeats):
        s1, s2 = start.copy(), start.copy()
        a.append(
            _cpu(lambda s1=s1: minimise(s1, scene, max_steps=steps, force_tol=0.0, energy_tol=0.0))
        )
        b.append(_cpu(lambda s2=s2: _run_handwritten(s2, scene, steps)))
    scale = 1e9 / (start.n * steps)
    return float(np.median(a)) * scale, float(np.median(b)) * scale


def time_dynamics(start: State, scene: Scene, steps: int, repeats: int) -> float:
    """Median ns per particle-step of velocity Verlet (dt = 0.02) in the given scene."""
    run_dynamics(start.copy(), scene, n_steps=5, dt=0.02)
    times = []
    for _ in range(repeats):
        s = start.copy()
        times.append(_cpu(lambda s=s: run_dynamics(s, scene, n_steps=steps, dt=0.02)))
    return float(np.median(times)) / (start.n * steps) * 1e9


def main(argv: Sequence[str] | None = None) -> None:
    """Run the benchmark (see the module docstring); options --n --phi --steps --skin."""
    p = argparse.ArgumentParser(
        prog="loosejam bench dem",
        description=plain_text(__doc__),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--n", type=int, default=5000, help="spheres N (default 5000)")
    p.add_argument("--phi", type=float, default=0.66, help="packing fraction (default 0.66)")
    p.add_argument("--steps", type=int, default=2000, help="FIRE steps timed (default 2000)")
    p.add_argument("--skin", type=float, default=0.2, help="Verlet skin / d_l (default 0.2)")
    p.add_argument("--repeats", type=int, default=3, help="timed repeats (median; default 3)")
    p.add_argument(
        "--compare", action="store_true", help="(always on) scene vs hand-written kernel"
    )
    p.add_argument("--scaling", action="store_true", help="N = 1e3 ... 1e5")
    p.add_argument("--scaling-steps", type=int, default=None, help="default: --steps")
    p.add_argument("--distribution", default=None,
                   help="size family (lognormal, gamma, uniform, powerlaw) instead of the "
                        "two halves: N quantile diameters of mean 1, as a packing has them")
    p.add_argument("--polydispersity", type=float, default=None,
                   help="delta = s.d./mean of --distribution")
    args = p.parse_args(argv)
    if args.n < 2 or args.steps < 1 or args.repeats < 1:
        p.error("--n >= 2, --steps >= 1 and --repeats >= 1 are required")
    if not 0.0 < args.phi < 1.0 or args.skin <= 0.0:
        p.error("--phi must be in (0, 1) and --skin > 0")

    if (args.distribution is None) != (args.polydispersity is None):
        p.error("--distribution and --polydispersity go together")
    sizes, label = None, "halves(1.0,0.85)"
    if args.distribution is not None:
        from loosejam.jamming.packing import diameters_for
        try:
            sizes = diameters_for(args.n, 0, distribution=args.distribution,
                                  polydispersity=args.polydispersity)
        except ValueError as err:
            p.error(str(err))
        label = (f"{args.distribution}(delta={args.polydispersity:g},quantiles,"
                 f"d_max={sizes.max():.3f})")
    start = standard_state(args.n, args.phi, sizes)
    scene = _fire_scene(args.skin)
    print(f"n={args.n}")
    print(f"phi={args.phi}")
    print(f"box_side={start.box[0]:.6f}")
    print(f"diameters={label}")
    print(f"seed={SEED}")
    print(f"steps={args.steps}")
    print(f"skin={args.skin}")
    print("clock=thread_time,serial,median_of_repeats")
    print(f"repeats={args.repeats}")

    ns_scene, ns_hand = time_compare(start, scene, args.steps, args.repeats)
    print(f"scene_fire_ns_per_particle_step={ns_scene:.2f}")
    print(f"handwritten_fire_ns_per_particle_step={ns_hand:.2f}")
    print(f"scene_over_handwritten={ns_scene / ns_hand:.4f}")

    if args.scaling:
        scaling_steps = args.scaling_steps or args.steps
        figures = []
        for n in (1000, 3000, 10_000, 30_000, 100_000):
            s = standard_state(n, args.phi)
            ns, reb = time_fire(s, scene, scaling_steps, args.repeats)
            figures.append(ns)
            print(
                f"scaling_n={n} ns_per_particle_step={ns:.2f} "
                f"rebuilds_per_1000_steps={1000 * reb / scaling_steps:.1f} "
                f"rebuild_ns_per_particle={time_rebuild(s, args.skin, args.repeats):.0f}"
            )
        print(f"scaling_max_over_min={max(figures) / min(figures):.3f}")

    ns_fire, rebuilds = time_fire(start, scene, args.steps, args.repeats)
    print(f"rebuilds={rebuilds}")
    print(f"rebuilds_per_1000_steps={1000 * rebuilds / args.steps:.1f}")
    print(f"rebuild_ns_per_particle={time_rebuild(start, args.skin, args.repeats):.0f}")
    plain = Scene.from_config({"law": "hertz", "skin": args.skin})
    damped = Scene.from_config(
        {"law": "hertz", "skin": args.skin, "effects": [{"name": "viscous_damping", "gamma": 1.0}]}
    )
    print(
        f"dynamics_ns_per_particle_step={time_dynamics(start, plain, args.steps, args.repeats):.2f}"
    )
    print(
        f"damped_dynamics_ns_per_particle_step="
        f"{time_dynamics(start, damped, args.steps, args.repeats):.2f}"
    )
    print(f"ns_per_particle_step={ns_fire:.2f}")


if __name__ == "__main__":
    main()
