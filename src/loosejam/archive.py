"""The packing archive committed with the repository: which packings are still valid.

A packing file under ``<output_dir>/packings/`` is named
``Rr~<R_r>_Xs~<X_s>_seed~<seed>_<key12>.nc``, where ``key12`` is the first 12 hex
digits of its **validity key**: the SHA-256 of a canonical JSON of everything that
decides the file's content,

(a) the packing-relevant source of the package, normalised so that comments,
    docstrings, blank lines and line numbers do not count (``source_digests``): every
    module of the static import closure of ``loosejam.jamming.job`` (dem, jamming,
    the analysis modules the job uses; benchmarks, figures, theory and the
    figure-only analysis are not imported by it and so do not count), the job entry
    ``loosejam.workflow.run_jam_job`` and the writer ``loosejam.io.write_dataset``
    with what they call, and the ``loosejam.io.VARIABLES`` rows of the variables a
    packing file holds; provenance code (who made a file, not what it holds) is out;
(b) the versions of numpy, scipy, numba and llvmlite (they can change bits);
(c) the simulation settings that reach the packing: ``n_particles`` and the resolved
    ``ProtocolSettings`` (protocol, law and every setting the protocol reads, defaults
    filled: the damped compression's ``md_*`` and the paper rule's knobs only for
    those protocols);
    whether the file keeps positions;
(d) the (canonical) point (R_r, X_s) and the seed.

The key is in the path, so Snakemake needs no ``.snakemake`` metadata (a fresh clone
has none and compares only modification times): a job is scheduled exactly when its
key's file is absent. Files of other keys are stale; they are never inputs, and
``loosejam archive prune`` deletes them. ``loosejam archive verify`` re-jams archived
packings that the key calls valid and compares them bit for bit, or to round-off
(1e-12) where another CPU's floating-point reductions differ (the drift guard).

The key covers code and libraries, not the machine: that bits agree across CPUs and
operating systems is what the drift guard checks, on the CI machine.
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import json
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

#: bump when the key's recipe changes (every archived file then is stale).
KEY_VERSION = 1
#: modules whose static import closure (inside loosejam) is the packing engine.
ENTRY_MODULES = ("loosejam.jamming.job",)
#: (module, function) entries hashed with the module-level code they reference.
ENTRY_FUNCTIONS = (("loosejam.workflow", "run_jam_job"), ("loosejam.io", "write_dataset"))
#: names whose code writes provenance attributes (who, when), not a packing's content.
PROVENANCE = frozenset({"provenance_attrs", "git_commit", "library_versions"})
#: libraries whose version can change the bits of a packing.
LIBRARIES = ("numpy", "scipy", "numba", "llvmlite")
#: the file stem of a packing; ``key`` is the first ``KEY_CHARS`` hex digits of the key.
STEM = "Rr~{Rr}_Xs~{Xs}_seed~{seed}_{key}"
KEY_CHARS = 12
#: variables not compared by ``verify``: CPU time is measured, not computed.
NOT_COMPARED = frozenset({"cpu_seconds"})


class ArchiveError(RuntimeError):
    """An archived packing that is not what its key promises (names the file)."""


# --------------------------------------------------------------------------------------
# (a) the normalised source
# --------------------------------------------------------------------------------------

def _strip_docstrings(tree: ast.AST) -> ast.AST:
    """Remove string-constant statements (docstrings); an emptied body becomes ``pass``."""
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list):
            kept = [s for s in body if not (isinstance(s, ast.Expr)
                                            and isinstance(s.value, ast.Constant)
                                            and isinstance(s.value.value, str))]
            node.body = kept or [ast.Pass()]
    return tree


def _canonical(node: Any) -> str:
    """A Python-version-stable dump of an AST: empty/None fields (new in later Pythons,
    e.g. ``type_params``) are left out, line numbers are not attributes of the dump."""
    if isinstance(node, ast.AST):
        parts = []
        for name in node._fields:
            value = getattr(node, name, None)
            if value is None or (isinstance(value, list) and not value):
                continue
            parts.append(f"{name}={_canonical(value)}")
        return f"{type(node).__name__}({','.join(parts)})"
    if isinstance(node, list):
        return "[" + ",".join(_canonical(v) for v in node) + "]"
    return repr(node)


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class _Package:
    """The loosejam sources below ``root`` (the folder holding ``__init__.py``)."""

    def __init__(self, root: Path):
        self.root = root
        self._trees: dict[str, ast.Module] = {}

    def file(self, module: str) -> Path | None:
        parts = module.split(".")[1:]
        base = self.root.joinpath(*parts)
        for path in (base.with_suffix(".py"), base / "__init__.py"):
            if path.is_file():
                return path
        return None

    def tree(self, module: str) -> ast.Module:
        if module not in self._trees:
            path = self.file(module)
            if path is None:
                raise FileNotFoundError(f"module {module} not found under {self.root}")
            self._trees[module] = _strip_docstrings(ast.parse(path.read_text(), str(path)))
        return self._trees[module]

    def is_package(self, module: str) -> bool:
        path = self.file(module)
        return path is not None and path.name == "__init__.py"

    def resolve(self, module: str, node: ast.ImportFrom) -> str:
        """Absolute name of ``from <node.module> import ...`` inside ``module``."""
        if node.level == 0:
            return node.module or ""
        base = module.split(".")
        if not self.is_package(module):
            base = base[:-1]
        base = base[: len(base) - (node.level - 1)]
        return ".".join(base + ([node.module] if node.module else []))

    def is_hub(self, module: str) -> bool:
        """A package ``__init__`` that only re-exports (imports and ``__all__``)."""
        if not self.is_package(module):
            return False
        for stmt in self.tree(module).body:
            if isinstance(stmt, (ast.Import, ast.ImportFrom, ast.Pass)):
                continue
            if isinstance(stmt, ast.Assign) and [getattr(t, "id", None) for t in stmt.targets] \
                    == ["__all__"]:
                continue
            return False
        return True

    def rel(self, module: str) -> str:
        return self.file(module).relative_to(self.root).as_posix()


def _imports(pkg: _Package, module: str, nodes: Sequence[ast.AST]) -> list[tuple[str, set | None]]:
    """(module, names) that the import statements among ``nodes`` pull from loosejam."""
    wanted: list[tuple[str, set | None]] = []
    for node in nodes:
        if isinstance(node, ast.Import):
            wanted += [(a.name, None) for a in node.names if a.name.split(".")[0] == "loosejam"]
        elif isinstance(node, ast.ImportFrom):
            target = pkg.resolve(module, node)
            if target.split(".")[0] != "loosejam":
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if pkg.file(sub) is not None:
                    wanted += [(target, set()), (sub, None)]
                elif alias.name not in PROVENANCE:
                    wanted.append((target, {alias.name}))
    return wanted


def _module_closure(pkg: _Package, start: list[tuple[str, set | None]]) -> set[str]:
    """Modules (hashed whole) reached from ``start``; re-export hubs are followed by name."""
    whole: set[str] = set()
    seen: set[tuple[str, str | None]] = set()
    queue = list(start)
    while queue:
        module, names = queue.pop()
        if pkg.is_hub(module) and names is not None:
            for stmt in pkg.tree(module).body:
                if isinstance(stmt, ast.ImportFrom):
                    for alias in stmt.names:
                        if (alias.asname or alias.name) in names and \
                                (module, alias.name) not in seen:
                            seen.add((module, alias.name))
                            queue += _imports(pkg, module, [ast.ImportFrom(
                                module=stmt.module, names=[ast.alias(name=alias.name)],
                                level=stmt.level)])
            continue
        if module in whole:
            continue
        whole.add(module)
        queue += _imports(pkg, module, list(ast.walk(pkg.tree(module))))
    return whole


def _function_closure(pkg: _Package, module: str, function: str):
    """Top-level definitions of ``module`` reached from ``function`` (and the imports
    they use). Raises KeyError if ``function`` is not defined there."""
    tree = pkg.tree(module)
    defs: dict[str, ast.stmt] = {}
    bound: dict[str, ast.stmt] = {}
    for stmt in tree.body:
        if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            defs[stmt.name] = stmt
        elif isinstance(stmt, (ast.Assign, ast.AnnAssign)):
            targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
            for t in targets:
                if isinstance(t, ast.Name):
                    defs[t.id] = stmt
        elif isinstance(stmt, (ast.Import, ast.ImportFrom)):
            source = pkg.resolve(module, stmt) if isinstance(stmt, ast.ImportFrom) else ""
            for alias in stmt.names:
                if (source, alias.name) not in ENTRY_FUNCTIONS:  # hashed on their own
                    bound[(alias.asname or alias.name).split(".")[0]] = stmt
    if function not in defs:
        raise KeyError(f"{module}.{function} is not defined: loosejam.archive.ENTRY_FUNCTIONS "
                       "must name the packing job's entry points")
    taken: dict[str, ast.stmt] = {}
    imports: list[ast.AST] = []
    queue = [function]
    while queue:
        name = queue.pop()
        if name in taken or name in PROVENANCE or name == "VARIABLES":
            continue
        if name in bound:
            stmt = bound[name]
            kept = [a for a in stmt.names if (a.asname or a.name).split(".")[0] == name]
            imports.append(type(stmt)(**{**{f: getattr(stmt, f) for f in stmt._fields},
                                         "names": kept}))
            continue
        if name not in defs:
            continue
        taken[name] = defs[name]
        for node in ast.walk(defs[name]):
            if isinstance(node, ast.Name):
                queue.append(node.id)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                imports.append(node)
    return taken, imports


@lru_cache(maxsize=8)
def _source_digests(root: str, functions: tuple[tuple[str, str], ...] = ENTRY_FUNCTIONS
                    ) -> tuple[tuple[str, str], ...]:
    pkg = _Package(Path(root))
    start: list[tuple[str, set | None]] = [(m, None) for m in ENTRY_MODULES]
    entries: dict[str, str] = {}
    for module, function in functions:
        taken, imports = _function_closure(pkg, module, function)
        start += _imports(pkg, module, imports)
        entries[f"{pkg.rel(module)}:{function}"] = _digest(
            "\n".join(_canonical(taken[name]) for name in sorted(taken)))
    modules = _module_closure(pkg, start)
    digests = {pkg.rel(m): _digest(_canonical(pkg.tree(m))) for m in modules
               if not pkg.is_hub(m)}
    digests.update(entries)
    # The schema rows (long_name, units) of the names the packing code writes.
    strings = {node.value for m in modules for node in ast.walk(pkg.tree(m))
               if isinstance(node, ast.Constant) and isinstance(node.value, str)}
    variables = _variables(pkg)
    rows = {name: variables[name] for name in sorted(variables) if name in strings}
    digests["io.py:VARIABLES"] = _digest(json.dumps(rows, sort_keys=True))
    return tuple(sorted(digests.items()))


def _variables(pkg: _Package) -> dict[str, dict[str, str]]:
    for stmt in pkg.tree("loosejam.io").body:
        targets = stmt.targets if isinstance(stmt, ast.Assign) else (
            [stmt.target] if isinstance(stmt, ast.AnnAssign) else [])
        if [getattr(t, "id", None) for t in targets] == ["VARIABLES"]:
            return ast.literal_eval(stmt.value)
    raise KeyError("loosejam.io.VARIABLES is not a literal dict")


def source_digests(root: str | Path | None = None,
                   extra: Sequence[tuple[str, str]] = ()) -> dict[str, str]:
    """Part (a) of the key: {package-relative file[:entry]: 16-hex digest} of the
    normalised (comment- and docstring-free) source that decides a packing.

    ``root``: the folder of loosejam's ``__init__.py`` (default: the imported one).
    ``extra``: more (module, function) entries hashed with ``ENTRY_FUNCTIONS`` (with
    their import closures), for code that is not the packing job's, such as the damped
    compression of ``loosejam bench md``; the archive key uses none.
    Raises KeyError if an entry no longer exists, FileNotFoundError for an import that
    names a missing loosejam module.
    """
    root = Path(__file__).parent if root is None else Path(root)
    functions = ENTRY_FUNCTIONS + tuple((str(m), str(f)) for m, f in extra
                                        if (m, f) not in ENTRY_FUNCTIONS)
    return dict(_source_digests(str(root.resolve()), functions))


def engine_digest(root: str | Path | None = None,
                  extra: Sequence[tuple[str, str]] = ()) -> str:
    """16 hex digits of part (a): the normalised packing-engine source as one digest.

    What a benchmark cache entry keys its engine by (``loosejam.bench``): comments,
    docstrings and code outside the engine do not change it, any edit of the engine's
    code does. ``root``, ``extra`` as in :func:`source_digests` (whose errors it raises):
    a cache of runs outside the packing job names their entry functions in ``extra``.
    """
    text = json.dumps(source_digests(root, extra), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# --------------------------------------------------------------------------------------
# (b)-(d) and the key
# --------------------------------------------------------------------------------------

def library_versions() -> dict[str, str]:
    """Part (b): installed versions of ``LIBRARIES`` ("absent" for one not installed)."""
    return dict(_library_versions())


@lru_cache(maxsize=1)
def _library_versions() -> tuple[tuple[str, str], ...]:
    out = {}
    for name in LIBRARIES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "absent"
    return tuple(out.items())


def packing_simulation(simulation: Mapping[str, Any]) -> dict[str, Any]:
    """Part (c): the simulation settings that reach a packing, resolved and normalised.

    ``simulation``: the validated config's ``simulation`` section. Returns
    ``{"n_particles", "protocol", "law", "protocol_settings"}`` with exactly the knobs
    the protocol reads (``loosejam.jamming.protocol_knobs``: its settings record's
    fields; defaults filled; ints given for float fields become floats), so equal
    settings written differently give the same key. This mapping is what the jam job
    receives. Raises ValueError for an unknown or invalid setting.
    """
    from .jamming.protocols import protocol_knobs

    protocol, law = simulation["protocol"], simulation["law"]
    return {"n_particles": int(simulation["n_particles"]), "protocol": protocol, "law": law,
            "protocol_settings": protocol_knobs(protocol, law, simulation["protocol_settings"])}


def key_inputs(simulation: Mapping[str, Any], size_ratio: float, x_small: float, seed: int,
               save_positions: bool, root: str | Path | None = None) -> dict[str, Any]:
    """Everything the key of one packing hashes (parts a-d), as a JSON-ready dict.

    ``simulation``: the output of ``packing_simulation``; (size_ratio, x_small): the
    canonical point simulated; ``root``: the package sources (default: imported).
    """
    return {"key_version": KEY_VERSION, "source": source_digests(root),
            "libraries": library_versions(), "simulation": dict(simulation),
            "positions": bool(save_positions),
            "point": {"Rr": float(size_ratio), "Xs": float(x_small), "seed": int(seed)}}


def packing_key(inputs: Mapping[str, Any]) -> str:
    """The 64-hex SHA-256 validity key of ``key_inputs(...)`` (canonical JSON)."""
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def packing_path(output_dir: str | Path, size_ratio: float, x_small: float, seed: int,
                 key: str) -> Path:
    """``<output_dir>/packings/Rr~<R_r>_Xs~<X_s>_seed~<seed>_<key12>.nc``."""
    stem = STEM.format(Rr=float(size_ratio), Xs=float(x_small), seed=int(seed),
                       key=key[:KEY_CHARS])
    return Path(output_dir) / "packings" / f"{stem}.nc"


@dataclasses.dataclass(frozen=True)
class Packing:
    """One packing the config needs: its point, whether it keeps positions, its key."""

    size_ratio: float
    x_small: float
    seed: int
    save_positions: bool
    inputs: dict
    key: str
    path: Path

    @property
    def is_mono(self) -> bool:
        """Whether this is the one-diameter packing (canonical point (1, 0))."""
        return (self.size_ratio, self.x_small) == (1.0, 0.0)

    def attrs(self) -> dict[str, str]:
        """The netCDF global attributes that record the key in the packing file."""
        return {"archive_key": self.key,
                "archive_key_inputs": json.dumps(self.inputs, sort_keys=True)}


def current_packings(config: Mapping[str, Any],
                     root: str | Path | None = None) -> dict[tuple[float, float, int], Packing]:
    """Every packing the config needs, keyed (R_r, X_s, seed) of the canonical point.

    ``config``: a loosejam config (validated here; defaults filled). Paths are below
    ``config["output_dir"]``. Raises ConfigError for an invalid config.
    """
    from .config import validate_config
    from .workflow import jam_points, wants_positions

    config = validate_config(config)
    simulation = packing_simulation(config["simulation"])
    out = {}
    for point in jam_points(config):
        rr, xs, seed = float(point["Rr"]), float(point["Xs"]), int(point["seed"])
        positions = wants_positions(config, rr, xs)
        inputs = key_inputs(simulation, rr, xs, seed, positions, root)
        key = packing_key(inputs)
        out[(rr, xs, seed)] = Packing(rr, xs, seed, positions, inputs, key,
                                      packing_path(config["output_dir"], rr, xs, seed, key))
    return out


def job_spec(packings: Mapping[tuple[float, float, int], Packing], wildcards) -> str:
    """The jam job of Snakemake ``wildcards`` (Rr, Xs, seed, key) as JSON: the point,
    ``simulation`` (``packing_simulation``), ``save_positions`` and ``attrs`` (the key
    attributes), all read from the key's inputs, so the job computes what its key says.

    Raises ArchiveError when the requested key is not the current one (a stale path
    asked for by name would otherwise get a file that its name misdescribes).
    """
    packing = packings.get((float(wildcards.Rr), float(wildcards.Xs), int(wildcards.seed)))
    if packing is None or packing.key[:KEY_CHARS] != wildcards.key:
        raise ArchiveError(f"packing Rr~{wildcards.Rr}_Xs~{wildcards.Xs}_seed~{wildcards.seed}"
                           f"_{wildcards.key} is not a packing of the current code and "
                           "config: request the aggregate, not a stale key")
    return json.dumps({"size_ratio": packing.size_ratio, "x_small": packing.x_small,
                       "seed": packing.seed, "simulation": packing.inputs["simulation"],
                       "save_positions": packing.save_positions, "attrs": packing.attrs()},
                      sort_keys=True)


# --------------------------------------------------------------------------------------
# status, verify, prune
# --------------------------------------------------------------------------------------

def _stale_reason(files: Sequence[Path], packings: Mapping[Any, Packing]) -> str:
    """Which parts of the key differ, read from one stale file's recorded inputs and
    compared with the current inputs of the same point (or of any point)."""
    import netCDF4

    for file in files:
        try:
            with netCDF4.Dataset(file) as nc:
                old = json.loads(nc.getncattr("archive_key_inputs"))
            point = old["point"]
            same = packings.get((float(point["Rr"]), float(point["Xs"]), int(point["seed"])))
        except (OSError, AttributeError, KeyError, TypeError, ValueError):
            continue
        current = (same or next(iter(packings.values()))).inputs
        changed = [f"source {name}" for name in sorted(set(old.get("source", {}))
                                                        | set(current["source"]))
                   if old.get("source", {}).get(name) != current["source"].get(name)]
        changed += [f"{name} {old.get('libraries', {}).get(name)} -> {version}"
                    for name, version in current["libraries"].items()
                    if old.get("libraries", {}).get(name) != version]
        for part in ("key_version", "simulation") + (("positions",) if same else ()):
            if old.get(part) != current[part]:
                changed.append(part)
        if changed:
            more = f" (+{len(changed) - 3} more)" if len(changed) > 3 else ""
            return "changed since " + file.name + ": " + ", ".join(changed[:3]) + more
    return "no stale file records its key inputs"


def archive_status(packings: Mapping[Any, Packing]) -> tuple[list[Packing], list[Packing],
                                                             list[Path]]:
    """(valid, missing, stale): needed packings whose file exists, needed ones without
    a file, and archived ``*.nc`` files in the packings folders that no needed packing
    names."""
    valid = [p for p in packings.values() if p.path.is_file()]
    missing = [p for p in packings.values() if not p.path.is_file()]
    folders = {p.path.parent for p in packings.values()}
    wanted = {p.path.resolve() for p in packings.values()}
    stale = sorted(f for d in folders if d.is_dir() for f in d.glob("*.nc")
                   if f.resolve() not in wanted)
    return valid, missing, stale


def _differences(archived: Path, fresh: Path, rtol: float = 0.0) -> list[str]:
    """What differs between two packing files: values (bits, NaN = NaN; floats to
    ``rtol``, see ``ROUNDOFF_RTOL``, if it is not 0), dtypes, variable attributes and the
    job's global attributes (provenance excluded)."""
    import numpy as np
    import xarray as xr

    from .io import provenance_attrs

    skip_attrs = set(provenance_attrs("-")) | {"history", "date_created"}
    out = []
    with xr.open_dataset(archived, mask_and_scale=False) as a, \
            xr.open_dataset(fresh, mask_and_scale=False) as b:
        names = sorted((set(a.variables) | set(b.variables)) - NOT_COMPARED)
        if rtol and all(float(np.max(np.abs(f["realised_polydispersity"].values))) <= rtol
                        for f in (a, b) if "realised_polydispersity" in f.variables):
            # one size up to round-off: its skewness is 0/0 (reads -1, 0 or 1 by CPU)
            names = [n for n in names if n != "realised_skewness"]
        for name in names:
            if name not in a.variables or name not in b.variables:
                out.append(f"{name} only in the {'archived' if name in a.variables else 'new'}"
                           " file")
                continue
            x, y = a[name].values, b[name].values
            same = x.dtype == y.dtype and x.shape == y.shape and (
                _close(x, y, rtol) if x.dtype.kind in "fc" else bool(np.all(x == y)))
            if not same:
                shown = f"{x.ravel()[0]!r} vs {y.ravel()[0]!r}" if x.size == 1 else \
                    f"{int(np.sum(x != y)) if x.shape == y.shape else 'shape'} elements"
                out.append(f"{name} archived/recomputed {shown}")
            elif not _same_attrs(a[name].attrs, b[name].attrs, set()):
                out.append(f"{name} attributes")
        if not _same_attrs(a.attrs, b.attrs, skip_attrs):
            out.append("global attributes")
    return out


#: the drift guard's round-off tolerance: absolute for values below 1, relative above (a
#: statistic that is zero up to round-off, like the spread of one size, reads 3e-15 on
#: one CPU and 0 on another, whose numpy reductions take other SIMD paths). A changed
#: trajectory moves phi_J by 1e-7 or more, five orders above it.
ROUNDOFF_RTOL = 1e-12


def _close(x, y, rtol: float) -> bool:
    """Float arrays equal (NaN = NaN): bit for bit for rtol 0, else to ``rtol``."""
    import numpy as np

    if rtol == 0.0:
        return bool(np.array_equal(x, y, equal_nan=True))
    both_nan = np.isnan(x) & np.isnan(y)
    scale = np.maximum(np.maximum(np.abs(x), np.abs(y)), 1.0)
    ok = both_nan | (np.abs(x - y) <= rtol * scale)
    return bool(np.all(ok))


def _same_attrs(x: Mapping[str, Any], y: Mapping[str, Any], skip: set[str]) -> bool:
    """Attribute dicts equal (arrays element-wise and by dtype), ``skip`` left out."""
    import numpy as np

    if set(x) - skip != set(y) - skip:
        return False
    for name in set(x) - skip:
        u, v = np.asarray(x[name]), np.asarray(y[name])
        if u.dtype != v.dtype or u.shape != v.shape or not (
                np.array_equal(u, v, equal_nan=True) if u.dtype.kind in "fc"
                else np.all(u == v)):
            return False
    return True


def _choose(valid: Sequence[Packing], n: int) -> list[Packing]:
    """Up to ``n`` packings to re-jam: mono and binary alternately, cheapest first
    (archived CPU seconds), so the two classes are both covered by n = 2."""
    import xarray as xr

    def cost(p: Packing) -> float:
        with xr.open_dataset(p.path) as ds:
            return float(ds.cpu_seconds.values.item())

    mono = sorted((p for p in valid if p.is_mono), key=cost)
    binary = sorted((p for p in valid if not p.is_mono), key=cost)
    chosen = []
    while len(chosen) < n and (mono or binary):
        for group in (mono, binary):
            if group and len(chosen) < n:
                chosen.append(group.pop(0))
    return chosen


def verify(config: Mapping[str, Any], n: int = 2, out=sys.stdout) -> int:
    """The drift guard: re-jam ``n`` archived packings that the key calls valid (one
    mono, one binary for n = 2, the cheapest of each) and compare them bit for bit, or,
    where the bits differ, to round-off (``ROUNDOFF_RTOL``; the line says which).

    Every valid file's recorded ``archive_key`` is checked against its name first.
    Prints one line. Returns 0 when all compared packings are identical or when no
    archived packing is valid (stale archive or none: a run recomputes them), 1 when
    a packing differs or its recorded key is wrong (the line names the file).
    Raises ConfigError for an invalid config.
    """
    import netCDF4

    from .config import validate_config
    from .workflow import run_jam_job

    config = validate_config(config)
    packings = current_packings(config)
    valid, _, stale = archive_status(packings)
    counts = f"{len(valid)} of {len(packings)} needed packings archived, {len(stale)} stale"
    if not valid:
        reason = _stale_reason(stale, packings) if stale else \
            "no archive yet"
        print(f"archive verify: nothing to verify: {counts} ({reason}); a run recomputes "
              "them", file=out)
        return 0
    for p in valid:
        with netCDF4.Dataset(p.path) as nc:
            recorded = nc.getncattr("archive_key") if "archive_key" in nc.ncattrs() else None
        if recorded != p.key:
            print(f"archive verify: MISMATCH {p.path}: recorded key {recorded} is not the "
                  f"key {p.key} of its name and content", file=out)
            return 1
    start = time.perf_counter()
    chosen = _choose(valid, n)
    simulation = packing_simulation(config["simulation"])
    roundoff: list[str] = []
    with tempfile.TemporaryDirectory(prefix="loosejam-verify-") as tmp:
        for p in chosen:
            # no per-packing summary lines: the guard's output is its one line
            fresh = run_jam_job(p.size_ratio, p.x_small, p.seed, simulation, p.save_positions,
                                Path(tmp) / p.path.name, attrs=p.attrs(), summary=())
            exact = _differences(p.path, fresh)
            diff = _differences(p.path, fresh, ROUNDOFF_RTOL) if exact else []
            if diff:
                more = f" (+{len(diff) - 3} more)" if len(diff) > 3 else ""
                print(f"archive verify: MISMATCH {p.path}: {'; '.join(diff[:3])}{more}",
                      file=out)
                return 1
            if exact:
                roundoff.append(f"{p.path.name}: "
                                + " ".join(d.split(" archived")[0] for d in exact))
    names = ", ".join(p.path.name for p in chosen)
    how = "bit for bit identical" if not roundoff else (
        f"identical to round-off ({ROUNDOFF_RTOL:g}; not bit for bit: "
        f"{'; '.join(roundoff)}; this CPU's floating-point reductions differ from the "
        "archive's)")
    print(f"archive verify: {len(chosen)} re-jammed {how} ({names}) in "
          f"{time.perf_counter() - start:.0f} s; {counts}", file=out)
    return 0


def prune(config: Mapping[str, Any], dry_run: bool = False, out=sys.stdout) -> list[Path]:
    """Delete the stale ``*.nc`` files of the packings folder (no current key names
    them); returns them. ``dry_run``: only list. Uses the config's ``output_dir``: run
    it with the config the archive is for (the default ``config.yaml``)."""
    from .config import validate_config

    valid, missing, stale = archive_status(current_packings(validate_config(config)))
    for file in stale:
        if not dry_run:
            file.unlink()
    verb = "would remove" if dry_run else "removed"
    print(f"archive prune: {verb} {len(stale)} stale files; kept {len(valid)}, "
          f"{len(missing)} needed packings not archived", file=out)
    return stale


# --------------------------------------------------------------------------------------
# the CLI: loosejam archive {verify,prune}
# --------------------------------------------------------------------------------------

def _merge(base: dict, over: Mapping) -> dict:
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = value
    return base


def load_workflow_config(configfiles: Sequence[str | Path] = ()) -> dict[str, Any]:
    """config.yaml of the working directory with each ``--configfile`` deep-merged over
    it (lists replaced), as Snakemake does. Raises FileNotFoundError, ConfigError."""
    import yaml

    config = yaml.safe_load(Path("config.yaml").read_text()) or {}
    for file in configfiles:
        _merge(config, yaml.safe_load(Path(file).read_text()) or {})
    return config


def add_parser(sub) -> None:
    """Add ``archive {verify,prune}`` to the CLI's subparsers ``sub``."""
    archive = sub.add_parser("archive", help="check or prune the committed packing archive")
    actions = archive.add_subparsers(dest="action", required=True)
    verify_p = actions.add_parser("verify", help="re-jam archived packings, compare bits")
    verify_p.add_argument("--n", type=int, default=2,
                          help="packings to re-jam (mono and binary alternately; 0: keys only)")
    prune_p = actions.add_parser("prune", help="delete packings no current key names")
    prune_p.add_argument("--dry-run", action="store_true", help="only list them")
    for p in (verify_p, prune_p):
        p.add_argument("--configfile", action="append", default=[],
                       help="merged over ./config.yaml like Snakemake's (repeatable)")


def main(args) -> int:
    """Run ``loosejam archive ...`` for parsed ``args``; returns the exit status."""
    config = load_workflow_config(args.configfile)
    if args.action == "verify":
        return verify(config, n=args.n)
    prune(config, dry_run=args.dry_run)
    return 0
