"""The one CLI of loosejam (installed as the console script loosejam).

  loosejam jam --size-ratio 0.85 --x-small 0.1 --seed 3 --n 5000 --out packing.nc
               [--protocol extrapolate] [--law hertz] [--save-positions]
               [--set KEY=VALUE ...]
      one packing, one netCDF file of its observables: the same job as the
      workflow's jam rule (loosejam.workflow.job.run_job).
  loosejam jam --distribution lognormal --polydispersity 0.1 --seed 1 --n 5000 --out x.nc
  loosejam jam --diameters 1,0.9,0.8 --fractions 0.5,0.3,0.2 --seed 1 --n 5000 --out x.nc
      a packing of any size distribution (diameters placed at the distribution's
      quantiles, mean 1: loosejam.jamming.diameters_for), labelled R_r = 1, X_s = 0.
  loosejam warm
      compile (or load from the cache) the numba kernels.
  loosejam bench {dem,theory,jam,md} [ARGS ...]
      the benchmarks (loosejam.bench); loosejam bench jam --help lists its studies.

--set overrides a field of the protocol settings (config.yaml's
simulation.protocol_settings; numbers are parsed as ints or floats, true/false and
JSON as JSON). Every value is checked before any work (the config schema, and
loosejam.preflight: N against the box and the memory, a composition that rounds to
no small or no large sphere, an --out that cannot be written); a bad one ends in
one line naming the flag, the value and the allowed range. Progress goes to
stderr, the packing's summary line to stdout. The numba kernels are those of the
workflow's cache (.numba_cache/<source hash> of the checkout, unless
NUMBA_CACHE_DIR is set); their compilation or loading is reported on stderr and
is not counted in cpu=.

Exit status of jam: 0 ok; 1 an unexpected error; 2 bad input (nothing ran);
3 the packing did not converge within its budget, 4 it failed (the file is
written, with its status); 130 stopped by SIGINT (Ctrl-C), 143 by SIGTERM: the job
ends within a second, prints one line and leaves no file (loosejam.interrupt).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from .config import ConfigError, parse_overrides, settings_schema, validate_config

#: exit status of ``loosejam jam`` per packing status (the interrupted ones: 128 + signal).
EXIT_STATUS = {"ok": 0, "not converged": 3, "failed": 4}
#: exit status for input rejected before any work.
EXIT_BAD_INPUT = 2

#: config key (prefix) -> the jam flag that sets it, for error messages.
_FLAGS = {
    "grid.size_ratio": "--size-ratio",
    "grid.x_small": "--x-small",
    "grid.seeds": "--seed",
    "simulation.n_particles": "--n",
    "simulation.law": "--law",
    "simulation.protocol": "--protocol",
}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (flag names are a contract: scripts rely on them)."""
    from .theory.distributions import FAMILIES

    fields = settings_schema()["properties"]
    parser = argparse.ArgumentParser(
        prog="loosejam", description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    jam = sub.add_parser("jam", help="jam one (R_r, X_s, seed) packing",
                         description="Jam one (R_r, X_s, seed) packing into a netCDF file.")
    jam.add_argument("--size-ratio", type=float, default=None,
                     help="R_r = d_s/d_l in (0, 1] (binary packing)")
    jam.add_argument("--x-small", type=float, default=None,
                     help="X_s in [0, 1] (binary packing)")
    jam.add_argument("--distribution", default=None,
                     help=f"size distribution, one of {', '.join(FAMILIES)} "
                     "(with --polydispersity; instead of --size-ratio/--x-small)")
    jam.add_argument("--polydispersity", type=float, default=None,
                     help="delta = s.d./mean of the diameters (with --distribution)")
    jam.add_argument("--diameters", default=None,
                     help="discrete mixture: comma list of diameters (with --fractions)")
    jam.add_argument("--fractions", default=None,
                     help="number fractions of --diameters, comma list summing to 1")
    jam.add_argument("--seed", type=int, required=True,
                     help="random seed, 0 <= seed <= 2147483647 (stored as int32)")
    jam.add_argument("--n", type=int, required=True,
                     help="number of spheres N (>= 12 for a mono packing: the box must "
                     "hold 2 d_max; more for few large spheres)")
    jam.add_argument("--out", type=Path, required=True,
                     help="output netCDF file (its folder must exist and be writable)")
    jam.add_argument("--protocol", default=None,
                     help=f"one of {', '.join(fields['protocol']['enum'])} "
                     f"(default {fields['protocol']['default']})")
    jam.add_argument("--law", default=None,
                     help=f"contact law, one of {', '.join(fields['law']['enum'])} "
                     f"(default {fields['law']['default']})")
    jam.add_argument("--save-positions", action="store_true",
                     help="also store final positions, diameters and box")
    jam.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a protocol setting, e.g. pressure_floor=1.0e-6 "
                     "(repeatable; the keys of simulation.protocol_settings)")
    sub.add_parser("warm", help="compile (or load from cache) the numba kernels",
                   description="Compile (or load from the cache) the numba kernels.")
    bench = sub.add_parser("bench", help="run a benchmark: dem, theory, jam or md",
                           description="Run a benchmark; loosejam bench NAME --help "
                           "shows its options.", add_help=False)
    bench.add_argument("args", nargs=argparse.REMAINDER, help="NAME [ARGS ...]")
    from .archive.cli import add_parser

    add_parser(sub)  # loosejam archive {verify,migrate,prune}
    return parser


def warm() -> None:
    """Jam a 32-sphere packing once per contact law, so every kernel is in the cache."""
    import time

    from .jamming import jam_packing, settings_for

    start = time.perf_counter()
    for law in settings_schema()["properties"]["law"]["enum"]:
        jam_packing(0.8, 0.5, 0, 32, settings_for({"law": law}), progress=None)
    print(f"loosejam warm: kernels ready in {time.perf_counter() - start:.1f} s",
          file=sys.stderr)


def jam_config(args: argparse.Namespace) -> dict:
    """The validated config of one ``loosejam jam`` call (its flags as config keys).

    Raises ConfigError (key and allowed range) or ValueError (a --set without '=').
    """
    overrides = parse_overrides(args.set)
    simulation = {"n_particles": args.n,
                  **{k: overrides.pop(k) for k in ("law", "protocol") if k in overrides},
                  "protocol_settings": overrides}
    for key in ("law", "protocol"):
        if getattr(args, key) is not None:
            simulation[key] = getattr(args, key)
    return validate_config({
        "grid": {"size_ratio": [args.size_ratio], "x_small": [args.x_small],
                 "seeds": [args.seed]},
        "simulation": simulation,
    })


def _floats(flag: str, text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(f"{flag} {text!r}: expected a comma list of numbers") from None


def jam_sizes(args: argparse.Namespace):
    """The diameters asked for by --distribution/--polydispersity or --diameters/--fractions.

    Returns (diameters or None, attrs naming the distribution). A packing of sizes is
    labelled R_r = 1, X_s = 0 (``args`` is updated); a binary one needs --size-ratio
    and --x-small. Raises ValueError naming the flags for a mixed or incomplete
    specification or a size set the engine does not support
    (``loosejam.jamming.diameters_for``).
    """
    continuous = args.distribution is not None or args.polydispersity is not None
    discrete = args.diameters is not None or args.fractions is not None
    binary = args.size_ratio is not None or args.x_small is not None
    if continuous + discrete + binary != 1:
        raise ValueError("give exactly one of --size-ratio/--x-small, "
                         "--distribution/--polydispersity or --diameters/--fractions")
    if binary:
        if args.size_ratio is None or args.x_small is None:
            raise ValueError("--size-ratio and --x-small go together")
        return None, {}
    from .jamming import diameters_for

    if continuous:
        if args.distribution is None or args.polydispersity is None:
            raise ValueError("--distribution and --polydispersity go together")
        d = diameters_for(args.n, args.seed, distribution=args.distribution,
                          polydispersity=args.polydispersity)
        attrs = {"size_distribution": args.distribution,
                 "polydispersity_asked": float(args.polydispersity)}
    else:
        if args.diameters is None or args.fractions is None:
            raise ValueError("--diameters and --fractions go together")
        sizes = _floats("--diameters", args.diameters)
        fractions = _floats("--fractions", args.fractions)
        d = diameters_for(args.n, args.seed, diameters=sizes, fractions=fractions)
        attrs = {"size_distribution": "discrete", "mixture_diameters": args.diameters,
                 "mixture_fractions": args.fractions}
    args.size_ratio, args.x_small = 1.0, 0.0
    return d, attrs


def _flag_message(exc: ConfigError) -> str:
    if exc.key.startswith("--"):
        return f"{exc.key} {exc.problem}"
    for prefix, flag in _FLAGS.items():
        if exc.key == prefix or exc.key.startswith(prefix + "."):
            return f"{flag}: {exc.problem}"
    if exc.key.startswith("simulation.protocol_settings"):
        name = exc.key[len("simulation.protocol_settings"):].lstrip(".")
        return f"--set{' ' + name if name else ''}: {exc.problem}"
    return str(exc)


def use_workflow_kernel_cache() -> None:
    """Point numba at the workflow's kernel cache, .numba_cache/<source hash> of the
    checkout this package runs from (the Snakefile's), unless NUMBA_CACHE_DIR is set
    or the package is not in a checkout. Must run before numba is imported."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    root = Path(__file__).resolve().parents[2]
    if (root / "Snakefile").is_file():
        from .io import source_hash

        os.environ["NUMBA_CACHE_DIR"] = str(root / ".numba_cache" / source_hash())


def _check_jam(args: argparse.Namespace, config: dict, binary: bool) -> None:
    """loosejam.preflight's checks of one jam call (raise ConfigError naming the flag)."""
    from .preflight import check_composition, check_output, check_particles

    points = [(args.size_ratio, args.x_small)] if binary else []
    check_particles(args.n, points, config["simulation"], key="--n")
    n_small = (check_composition(args.n, args.size_ratio, args.x_small, key="--x-small")
               if binary else 0)
    check_output(args.out)
    made = n_small / args.n
    if binary and made != args.x_small and args.size_ratio < 1.0:  # say what is made
        print(f"loosejam jam: X_s = {args.x_small:g} at N = {args.n} is {n_small} small "
              f"spheres: the packing has X_s = {made:.6g} (floor(X_s N + 1/2))",
              file=sys.stderr)


def jam(args: argparse.Namespace) -> int:
    """``loosejam jam``: check, jam in an interruptible child, report; the exit status."""
    from .interrupt import Interrupted, write_packing

    try:
        diameters, attrs = jam_sizes(args)
        config = jam_config(args)
        from .jamming import composition

        composition(args.n, args.size_ratio, args.x_small)
        _check_jam(args, config, diameters is None)
    except ConfigError as exc:
        print(f"loosejam jam: error: {_flag_message(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (ValueError, TypeError) as exc:
        print(f"loosejam jam: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from .workflow.job import run_jam_job

    try:
        compiled = write_packing(
            args.out, run_jam_job, size_ratio=args.size_ratio, x_small=args.x_small,
            seed=args.seed, simulation=config["simulation"],
            save_positions=args.save_positions, attrs=attrs, diameters=diameters)
    except Interrupted as exc:
        print(f"loosejam jam: {exc}: stopped, {args.out} not written", file=sys.stderr)
        return exc.exit_status
    print(f"loosejam jam: numba kernels compiled or loaded in {compiled:.1f} s CPU "
          "(not in cpu=)", file=sys.stderr)
    return packing_exit_status(args.out)


def packing_exit_status(path: str | Path) -> int:
    """``EXIT_STATUS`` of the packing file's status (0 ok, 3 not converged, 4 failed)."""
    import xarray as xr

    from .status import STATUS_FLAGS

    with xr.open_dataset(path) as ds:
        code = int(ds["status"].values.ravel()[0])
    name = {v: k for k, v in STATUS_FLAGS.items()}[code]
    return EXIT_STATUS.get(name, 1)


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (see the module docstring)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["bench"]:
        from .bench import main as bench_main

        return bench_main(argv[1:])
    args = build_parser().parse_args(argv)
    if args.command == "archive":
        from .archive import cli

        return cli.main(args)
    use_workflow_kernel_cache()
    if args.command == "warm":
        warm()
        return 0
    return jam(args)


if __name__ == "__main__":
    sys.exit(main())
