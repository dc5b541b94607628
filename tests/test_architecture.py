"""The package's shape, read from its source: no import circle, no long parameter lists.

Both tests parse loosejam's modules (nothing is imported), so they also see the imports
inside functions that hide a circle from the interpreter.
"""

import ast
from pathlib import Path

import loosejam

PACKAGE = Path(loosejam.__file__).resolve().parent
#: more parameters than this make a function a settings record in disguise (issue 33).
MAX_PARAMETERS = 10
#: decorators of numba kernels, whose flat argument lists are what numba compiles.
NUMBA_DECORATORS = {"njit", "jit"}


def _modules() -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = ["loosejam", *path.relative_to(PACKAGE).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _is_package(path: Path) -> bool:
    return path.name == "__init__.py"


def _import_targets(module: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """Modules of loosejam whose code runs when ``module``'s imports run.

    Every import statement counts, at any depth (inside functions and ``if`` blocks too).
    ``from P import name`` is an import of the submodule ``P.name`` when there is one, else
    of ``P`` (for a package: its ``__init__``, whose own imports are its re-exports).
    Importing ``a.b.c`` also runs the ``__init__`` of ``a.b`` unless that package is one
    of the importer's own ancestors (already initialised when the importer runs).
    """
    package = module if _is_package(path) else module.rpartition(".")[0]
    targets: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        named: list[str] = []
        if isinstance(node, ast.Import):
            named = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                named.append(sub if sub in modules else base)
        for name in named:
            if name.split(".")[0] != "loosejam":
                continue
            while name not in modules:  # `import loosejam.x.y as z` of a missing y
                name = name.rpartition(".")[0]
            targets.add(name)
            parent = name.rpartition(".")[0]
            while parent and not (module == parent or module.startswith(parent + ".")):
                targets.add(parent)
                parent = parent.rpartition(".")[0]
    targets.discard(module)
    return targets


def import_graph() -> dict[str, set[str]]:
    """Module -> the loosejam modules its import statements run (see _import_targets)."""
    modules = _modules()
    return {name: _import_targets(name, path, modules) for name, path in modules.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each as a
    closed path through it (first module repeated at the end), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(_closed_path(graph, set(c)) for c in components)


def _closed_path(graph: dict[str, set[str]], component: set[str]) -> list[str]:
    """A shortest circle through the first module of ``component`` (breadth first)."""
    start = min(component)
    previous = {start: None}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & component):
                if w == start:
                    path = [v]
                    while previous[path[-1]] is not None:
                        path.append(previous[path[-1]])
                    return [*reversed(path), start]
                if w not in previous:
                    previous[w] = v
                    nxt.append(w)
        frontier = nxt
    raise AssertionError(f"{sorted(component)} is not strongly connected")


def test_cycle_finder_names_a_hidden_circle():
    # the finder itself, on a made-up graph: a -> b -> c -> a, and d -> a outside it
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(graph) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_import_graph_resolves_relative_function_level_and_reexport_imports():
    graph = import_graph()
    # a relative import at module level, resolved to the submodule it names
    assert "loosejam.jamming.packing" in graph["loosejam.jamming.job"]
    # an import inside a function counts (the CLI imports the job function in jam())
    assert "loosejam.workflow.job" in graph["loosejam.__main__"]
    # `from ..dem import State`: the dem package's __init__, which re-exports its modules
    assert "loosejam.dem" in graph["loosejam.jamming.job"]
    assert "loosejam.dem.fire" in graph["loosejam.dem"]


def test_no_import_cycle_among_loosejam_modules():
    left = cycles(import_graph())
    assert not left, "import cycles: " + "; ".join(" -> ".join(c) for c in left)


def _decorator_names(node: ast.FunctionDef) -> set[str]:
    names = set()
    for dec in node.decorator_list:
        target = dec.func if isinstance(dec, ast.Call) else dec
        if isinstance(target, ast.Attribute):
            names.add(target.attr)
        elif isinstance(target, ast.Name):
            names.add(target.id)
    return names


def _parameter_count(node: ast.FunctionDef, in_class: bool) -> int:
    args = node.args
    names = [a.arg for a in (*args.posonlyargs, *args.args, *args.kwonlyargs)]
    names += [a.arg for a in (args.vararg, args.kwarg) if a is not None]
    if in_class and names[:1] in (["self"], ["cls"]):
        names = names[1:]
    return len(names)


def numba_compiled(tree: ast.Module) -> set[str]:
    """Names of a module's functions that numba compiles without a jit decorator: the
    ``@overload`` implementations, the functions they overload (their Python bodies
    serve NUMBA_DISABLE_JIT=1 runs) and the effect hooks passed to ``EffectSpec``,
    which the kernels inline: numba kernel code, whose flat arguments are by design."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            for dec in node.decorator_list:
                if isinstance(dec, ast.Call) and _decorator_names(node) & {"overload"}:
                    names.add(node.name)
                    names.update(a.id for a in dec.args[:1] if isinstance(a, ast.Name))
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "EffectSpec":
            names.update(k.value.id for k in node.keywords if isinstance(k.value, ast.Name))
    return names


def long_signatures() -> list[str]:
    """``module:function (n parameters)`` for every function outside numba kernels with
    more than MAX_PARAMETERS parameters (``self``/``cls`` not counted)."""
    out = []
    for module, path in _modules().items():
        tree = ast.parse(path.read_text(), str(path))
        class_bodies = {id(stmt) for node in ast.walk(tree) if isinstance(node, ast.ClassDef)
                        for stmt in node.body}
        compiled = numba_compiled(tree)
        for node in ast.walk(tree):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            if _decorator_names(node) & NUMBA_DECORATORS or node.name in compiled:
                continue
            n = _parameter_count(node, id(node) in class_bodies)
            if n > MAX_PARAMETERS:
                out.append(f"{module}:{node.name} ({n} parameters)")
    return sorted(out)


def test_parameter_counter_skips_self_and_numba_kernels():
    source = ("from numba import njit\n"
              "class A:\n    def f(self, a, b): pass\n"
              "@njit(cache=True)\ndef k(a, b, c, d, e, f, g, h, i, j, k, l): pass\n"
              "def g(a, *b, c, **d): pass\n")
    tree = ast.parse(source)
    cls, kernel, plain = tree.body[1], tree.body[2], tree.body[3]
    assert _parameter_count(cls.body[0], in_class=True) == 2
    assert _decorator_names(kernel) == {"njit"}
    assert _parameter_count(plain, in_class=False) == 4
    hooks = ast.parse("@overload(f, inline='always')\ndef ov(a): pass\n"
                      "register_effect(EffectSpec(name='x', pair_force=hook))\n")
    assert numba_compiled(hooks) == {"ov", "f", "hook"}


def test_no_function_takes_more_than_ten_parameters():
    assert long_signatures() == []
