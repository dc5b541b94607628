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
``damped_dynamics_ns_per_particle_step`` (with viscous damping),
``friction_dynamics_ns_per_particle_step`` (the standard system first minimised by
FIRE, then damped frictional dynamics: friction mu = 0.5, viscous damping gamma =
gamma_rot = 1, rotation, dt = 0.02) on the line before the last and, last,
``ns_per_particle_step`` (FIRE). With ``--lammps PYTHON`` (an interpreter with the PyPI
``lammps`` wheel; its MPI libraries are looked up in PYTHON's ../lib) the same
minimised state runs in LAMMPS ``pair_style granular`` hertz + tangential mindlin +
``fix nve/sphere`` (:mod:`loosejam.bench.lammps_peer`), interleaved with the engine,
and ``lammps_friction_ns_per_particle_step`` and ``friction_over_lammps`` are printed
before the friction line.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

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


FRICTION_MU = 0.5
FRICTION_GAMMA = 1.0
FRICTION_DT = 0.02


def friction_scene(skin: float) -> Scene:
    """The frictional benchmark scene: Hertz, friction mu = 0.5, damping gamma = 1."""
    return Scene.from_config({"law": "hertz", "skin": skin, "effects": [
        {"name": "viscous_damping", "gamma": FRICTION_GAMMA},
        {"name": "friction", "mu": FRICTION_MU}]})


def minimised_start(start: State, skin: float) -> State:
    """The standard start relaxed by FIRE (2000 iterations at most, force_tol 1e-3)."""
    s = start.copy()
    minimise(s, _fire_scene(skin), max_steps=2000, force_tol=1e-3)
    s._neighbours = None
    return s


def write_lammps_data(state: State, path: Path) -> None:
    """``atom_style sphere`` data file of ``state`` with densities giving m = 1 (one type
    per distinct diameter, announced in ``# type_diameter T D`` comment lines)."""
    sizes = sorted(set(state.diameters.tolist()))
    box = state.box.tolist()
    kind = {d: k + 1 for k, d in enumerate(sizes)}
    lines = ["loosejam benchmark state", "", f"{state.n} atoms", f"{len(sizes)} atom types",
             f"0 {box[0]!r} xlo xhi", f"0 {box[1]!r} ylo yhi", f"0 {box[2]!r} zlo zhi", ""]
    lines += [f"# type_diameter {kind[d]} {d!r}" for d in sizes]
    lines += ["", "Atoms # sphere", ""]
    for i, (x, d) in enumerate(zip(state.positions.tolist(), state.diameters.tolist(),
                                   strict=True)):
        rho = 6.0 / (np.pi * d**3)
        lines.append(f"{i + 1} {kind[d]} {d!r} {rho!r} {x[0]!r} {x[1]!r} {x[2]!r}")
    path.write_text("\n".join(lines) + "\n")


def time_lammps(python: str, state: State, steps: int, skin: float) -> float:
    """ns per particle-step of the LAMMPS peer on ``state`` (one run, in a subprocess).

    Raises RuntimeError with LAMMPS's stderr if the peer fails.
    """
    peer = Path(__file__).with_name("lammps_peer.py")
    lib = Path(python).absolute().parent.parent / "lib"  # the venv, not its interpreter
    env = dict(os.environ, OMP_NUM_THREADS="1",
               LD_LIBRARY_PATH=f"{lib}:{os.environ.get('LD_LIBRARY_PATH', '')}")
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "state.data"
        write_lammps_data(state, data)
        out = subprocess.run([python, str(peer), str(data), str(steps), repr(FRICTION_DT),
                              repr(FRICTION_MU), repr(FRICTION_GAMMA), repr(skin)],
                             capture_output=True, text=True, env=env, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"lammps peer failed: {out.stderr.strip()[-500:]}")
    line = next(ln for ln in out.stdout.splitlines()
                if ln.startswith("lammps_friction_ns_per_particle_step="))
    return float(line.split("=", 1)[1])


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
    p.add_argument("--lammps", default=None, metavar="PYTHON",
                   help="an interpreter with the PyPI lammps wheel: time the LAMMPS peer of "
                        "the frictional line on the same state")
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
    relaxed = minimised_start(start, args.skin)
    friction = friction_scene(args.skin)
    run_dynamics(relaxed.copy(), friction, n_steps=5, dt=FRICTION_DT)
    ours, peers = [], []
    for _ in range(args.repeats):
        s = relaxed.copy()
        ours.append(_cpu(lambda s=s: run_dynamics(s, friction, n_steps=args.steps,
                                                  dt=FRICTION_DT)))
        if args.lammps:
            peers.append(time_lammps(args.lammps, relaxed, args.steps, args.skin))
    ns_friction = float(np.median(ours)) / (start.n * args.steps) * 1e9
    if args.lammps:
        ns_lammps = float(np.median(peers))
        print(f"lammps_friction_ns_per_particle_step={ns_lammps:.2f}")
        print(f"friction_over_lammps={ns_friction / ns_lammps:.3f}")
    print(f"friction_dynamics_ns_per_particle_step={ns_friction:.2f}")
    print(f"ns_per_particle_step={ns_fire:.2f}")


if __name__ == "__main__":
    main()
