"""The one CLI: ``python -m loosejam jam ...`` (also installed as ``loosejam``).

``jam``: one packing, one netCDF file of its observables::

    python -m loosejam jam --size-ratio 0.85 --x-small 0.1 --seed 3 --n 5000 \\
        --out packing.nc [--protocol extrapolate] [--law hertz] [--save-positions] \\
        [--set key=value ...]

``--set`` overrides any field of ``loosejam.jamming.ProtocolSettings`` (numbers are
parsed as floats or ints). Bad input fails before any work, naming the value;
progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .io import provenance_attrs, write_dataset


def _parse_value(text: str):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def _overrides(pairs: list[str]) -> dict:
    out = {}
    for pair in pairs:
        if "=" not in pair:
            raise ValueError(f"--set {pair!r}: expected key=value")
        key, value = pair.split("=", 1)
        out[key.strip()] = _parse_value(value.strip())
    return out


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (flag names are a contract: scripts rely on them)."""
    parser = argparse.ArgumentParser(prog="loosejam", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    jam = sub.add_parser("jam", help="jam one (R_r, X_s, seed) packing")
    jam.add_argument("--size-ratio", type=float, required=True, help="R_r = d_s/d_l in (0, 1]")
    jam.add_argument("--x-small", type=float, required=True, help="X_s in [0, 1]")
    jam.add_argument("--seed", type=int, required=True, help="random seed (>= 0)")
    jam.add_argument("--n", type=int, required=True, help="number of spheres N (>= 2)")
    jam.add_argument("--out", type=Path, required=True, help="output netCDF file")
    jam.add_argument("--protocol", default="extrapolate",
                     help="extrapolate (default), bisect, paper_z6, paper_md_z6 or paper_md_knee")
    jam.add_argument("--law", default="hertz", help="hertz (default) or harmonic")
    jam.add_argument("--save-positions", action="store_true",
                     help="also store final positions, diameters and box")
    jam.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a protocol setting (repeatable)")
    sub.add_parser("warm", help="compile (or load from cache) the numba kernels")
    return parser


def warm() -> None:
    """Jam a 32-sphere packing once, so every kernel is compiled into the cache."""
    import time

    from .jamming import ProtocolSettings, jam_packing

    start = time.perf_counter()
    for law in ("hertz", "harmonic"):
        jam_packing(0.8, 0.5, 0, 32, ProtocolSettings(law=law), progress=None)
    print(f"loosejam warm: kernels ready in {time.perf_counter() - start:.1f} s",
          file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2 for bad input)."""
    args = build_parser().parse_args(argv)
    if args.command == "warm":
        warm()
        return 0
    from .jamming import ProtocolSettings, composition, jam_dataset, jam_packing

    try:
        values = {"protocol": args.protocol, "law": args.law, **_overrides(args.set)}
        settings = ProtocolSettings.from_mapping(values)
        composition(args.n, args.size_ratio, args.x_small)
        if args.seed < 0:
            raise ValueError(f"seed={args.seed}: must be >= 0")
    except (ValueError, TypeError) as exc:
        print(f"loosejam jam: error: {exc}", file=sys.stderr)
        return 2
    result = jam_packing(args.size_ratio, args.x_small, args.seed, args.n, settings)
    ds = jam_dataset(result, save_positions=args.save_positions)
    ds.attrs.update(provenance_attrs("loosejam: one jammed packing"))
    write_dataset(ds, args.out)
    out = result.outcome
    print(
        f"[jam] {out.status}: phi_j={out.phi_j:.7f} +- {out.phi_j_err:.1e} "
        f"z_backbone={result.observables.z_backbone:.4f} evals={result.force_evaluations} "
        f"cpu={result.cpu_seconds:.1f}s {out.reason}",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
