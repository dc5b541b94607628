"""Checks before any work that the config schema cannot express: each fails in one line.

The schema (``schemas/config.schema.yaml``, ``loosejam.config``) checks each key on
its own. What needs two keys at once, the machine or the file system is checked
here, by ``loosejam jam`` and by the Snakefile, before the first packing starts:

* the periodic box must hold twice the largest diameter at the densest packing
  fraction a protocol reaches (the minimum-image convention, ``dem.state``): at
  phi = 0.74 (0.75 for the damped compressions) a mono packing needs N >= 12,
  fewer large spheres need more (``min_particles``);
* N must fit in memory (``memory_bytes``: 300 MB + 4 kB per sphere, a generous bound;
  the measurements behind it are in docs/pipeline.md, "Stopping a run");
* a composition must not round to another kind of packing: X_s = 0.001 at N = 64
  is no small sphere (``loosejam.analysis.composition``: n_small = floor(X_s N + 1/2));
* an output path must be writable (its folder exists and accepts a new file);
* the workflow's config names its ``grid`` (no silent default grid), and every
  ``simulation.save_positions`` point lies on it.

Errors are ``ConfigError`` (the key, or the CLI's flag, and the allowed range).
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .config import ConfigError, validate_config

#: densest packing fraction any protocol compresses to (jamming.packing.PHI_BOX_CHECK);
#: the damped compressions go up to simulation.protocol_settings.md_phi_max.
PHI_DENSEST = 0.74
#: resident memory of a jam job: the interpreter with its libraries and compiled
#: kernels, and the bytes per sphere (positions, lists, observables), both with margin.
MEMORY_BASE_BYTES = 300e6
MEMORY_BYTES_PER_SPHERE = 4e3


def densest_phi(simulation: Mapping[str, Any]) -> float:
    """The highest packing fraction a job of the validated ``simulation`` section reaches."""
    settings = simulation.get("protocol_settings", {})
    phi = max(PHI_DENSEST, float(settings.get("quench_phi", 0.0)))
    if str(simulation.get("protocol", "")).startswith("paper_md"):
        phi = max(phi, float(settings.get("md_phi_max", 0.0)))
    return phi


def box_side(n_particles: int, size_ratio: float, x_small: float, phi: float) -> float:
    """Side L / d_l of the cubic box holding the binary packing at packing fraction ``phi``.

    L^3 = (pi/6) (n_large + n_small R_r^3) / phi, n_small = floor(X_s N + 1/2).
    """
    from .analysis.composition import small_count

    n_small = small_count(int(n_particles), float(x_small))
    volume = math.pi / 6.0 * ((n_particles - n_small) + n_small * float(size_ratio) ** 3)
    return (volume / phi) ** (1.0 / 3.0)


def _largest(n_particles: int, size_ratio: float, x_small: float) -> float:
    from .analysis.composition import small_count

    return 1.0 if small_count(int(n_particles), float(x_small)) < n_particles else size_ratio


def min_particles(size_ratio: float, x_small: float, phi: float = PHI_DENSEST,
                  limit: int = 10**7) -> int:
    """Smallest N whose box at ``phi`` exceeds twice the largest diameter (minimum image).

    2 d_max < L, with L from ``box_side``; mono: N > 48 phi / pi, N >= 12 at 0.74.
    Raises ValueError if no N up to ``limit`` fits (R_r -> 0 with X_s -> 1).
    """
    for n in range(2, limit):
        if box_side(n, size_ratio, x_small, phi) > 2.0 * _largest(n, size_ratio, x_small):
            return n
    raise ValueError(f"no N <= {limit} fits R_r = {size_ratio}, X_s = {x_small} in a box")


def memory_bytes(n_particles: int) -> float:
    """Estimated peak resident memory (bytes) of one jam job of N spheres."""
    return MEMORY_BASE_BYTES + MEMORY_BYTES_PER_SPHERE * float(n_particles)


def physical_memory() -> float:
    """Bytes of physical memory of this machine (sysconf), or inf if it cannot tell."""
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (OSError, ValueError, AttributeError):
        return math.inf


def check_particles(n_particles: int, points, simulation: Mapping[str, Any],
                    key: str = "simulation.n_particles") -> None:
    """N against the box (every (R_r, X_s) of ``points``) and against the memory.

    Raises ConfigError naming ``key`` with the smallest N that fits or the memory
    the job would need.
    """
    phi = densest_phi(simulation)
    for size_ratio, x_small in points:
        side = box_side(n_particles, size_ratio, x_small, phi)
        d_max = _largest(n_particles, size_ratio, x_small)
        if side <= 2.0 * d_max:
            need = min_particles(size_ratio, x_small, phi)
            problem = (f"{n_particles} spheres are too few for R_r = {size_ratio:g}, "
                       f"X_s = {x_small:g}: at phi = {phi:g} the box side {side:.3g} d_l must "
                       f"exceed 2 d_max = {2 * d_max:g} (minimum image); allowed: N >= {need}")
            raise ConfigError(f"config key {key!r}: {problem}", key, problem)
    need, have = memory_bytes(n_particles), physical_memory()
    if need > have:
        most = int((have - MEMORY_BASE_BYTES) / MEMORY_BYTES_PER_SPHERE)
        problem = (f"{n_particles} spheres need about {need / 1e9:.3g} GB, this machine has "
                   f"{have / 1e9:.3g} GB; allowed: N <= {most}")
        raise ConfigError(f"config key {key!r}: {problem}", key, problem)


def check_composition(n_particles: int, size_ratio: float, x_small: float,
                      key: str = "grid.x_small") -> int:
    """Refuse an X_s that rounds to no small (or no large) sphere at this N.

    X_s strictly between 0 and 1 with R_r < 1 asks for two species; if
    n_small = floor(X_s N + 1/2) is 0 or N the packing would be the mono one.
    Returns n_small. Raises ConfigError naming ``key`` and the X_s range that works.
    """
    from .analysis.composition import small_count

    n_small = small_count(int(n_particles), float(x_small))
    if 0.0 < x_small < 1.0 and size_ratio < 1.0 and n_small in (0, n_particles):
        low, high = 0.5 / n_particles, 1.0 - 0.5 / n_particles
        made = "no small" if n_small == 0 else "no large"
        problem = (f"X_s = {x_small:g} at N = {n_particles} rounds to {n_small} small "
                   f"spheres ({made} sphere: the mono packing); allowed: X_s = 0, X_s = 1 or "
                   f"{low:.4g} <= X_s < {high:.4g} (n_small = floor(X_s N + 1/2))")
        raise ConfigError(f"config key {key!r}: {problem}", key, problem)
    return n_small


def check_output(path: str | os.PathLike[str], flag: str = "--out") -> Path:
    """An output file path that can be written: not a folder, in a folder that exists
    and accepts a new file (probed by creating and removing a temporary file, which
    also tells a read-only file system). Returns the path. Raises ConfigError naming
    ``flag``.
    """
    path = Path(path)

    def fail(problem: str):
        return ConfigError(f"{flag} {path}: {problem}", flag, f"{path}: {problem}")

    if path.is_dir():
        raise fail("is a folder; give a file name (e.g. packing.nc)")
    folder = path.parent
    if not folder.is_dir():
        raise fail(f"folder {folder} does not exist")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=folder)
    except OSError as exc:
        raise fail(f"cannot write in {folder} ({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def check_workflow_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """The Snakefile's one check: ``validate_config`` plus what this module checks.

    ``config``: the merged config files as read (defaults not yet filled), so that
    a missing ``grid`` is an error rather than the default grid. Returns the filled
    config. Raises ConfigError (one line: key, problem, allowed range).
    """
    grid = config.get("grid")
    for name in ("size_ratio", "x_small", "seeds"):
        if not isinstance(grid, Mapping) or name not in grid:
            key = "grid" if not isinstance(grid, Mapping) else f"grid.{name}"
            problem = ("missing: the workflow simulates exactly the grid its config names "
                       "(grid.size_ratio, grid.x_small, grid.seeds; see config.yaml)")
            raise ConfigError(f"config key {key!r}: {problem}", key, problem)
    filled = validate_config(config)
    grid, simulation = filled["grid"], filled["simulation"]
    n = simulation["n_particles"]
    points = [(r, x) for r in grid["size_ratio"] for x in grid["x_small"]]
    check_particles(n, points, simulation)
    for k, point in enumerate(simulation["save_positions"]):
        r, x = point["size_ratio"], point["x_small"]
        if r not in grid["size_ratio"] or x not in grid["x_small"]:
            key = f"simulation.save_positions.{k}"
            problem = (f"(R_r, X_s) = ({r:g}, {x:g}) is not a grid point; allowed: R_r in "
                       f"grid.size_ratio {grid['size_ratio']}, X_s in grid.x_small "
                       f"{grid['x_small']}")
            raise ConfigError(f"config key {key!r}: {problem}", key, problem)
    return filled
