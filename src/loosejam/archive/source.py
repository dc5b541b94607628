"""Part (a) and (b) of the archive key: the normalised engine source and the libraries.

``source_digests`` hashes the packing-relevant source of the package, normalised so
that comments, docstrings, blank lines and line numbers do not count: every module of
the static import closure of ``ENTRY_MODULES`` (dem, jamming, the analysis modules the
jobs use; benchmarks, figures, theory and the figure-only analysis are not imported
by them and so do not count), the one job function
``loosejam.workflow.job.run_job`` and the writer ``loosejam.io.write_dataset`` with
what they call, and the ``loosejam.io.VARIABLES`` rows of the variables a packing
file holds; provenance code (who made a file, not what it holds) is out.
``library_versions`` lists numpy, scipy, numba and llvmlite (they can change bits).
"""

from __future__ import annotations

import ast
import hashlib
import json
from collections.abc import Sequence
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

#: modules whose static import closure (inside loosejam) is the packing engine.
ENTRY_MODULES = ("loosejam.jamming.job",)
#: (module, function) entries hashed with the module-level code they reference.
ENTRY_FUNCTIONS = (("loosejam.workflow.job", "run_job"), ("loosejam.io", "write_dataset"))
#: names whose code writes provenance attributes (who, when), not a packing's content.
PROVENANCE = frozenset({"provenance_attrs", "git_commit", "library_versions"})
#: libraries whose version can change the bits of a packing.
LIBRARIES = ("numpy", "scipy", "numba", "llvmlite")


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
                        # a submodule the hub imports as a module runs whenever the hub
                        # does (the effects' and protocols' registration lines): always
                        # followed; re-exported names only when asked for
                        target = pkg.resolve(module, stmt)
                        side_effect = pkg.file(f"{target}.{alias.name}") is not None
                        if ((alias.asname or alias.name) in names or side_effect) and \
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
    root = Path(__file__).parents[1] if root is None else Path(root)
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


