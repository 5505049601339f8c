"""The layout rules of docs/architecture.md, checked on the source (static, fast).

What would make these fail: a module of pathval or exactgeo that imports, directly or
through others, a module that imports it (a cycle), or a method module that hides an
import inside a function (the usual way of dodging a cycle).
"""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Modules whose function-level imports are for optional dependencies or start-up time
#: (matplotlib, the command line), not cycles; and two kernel modules another change owns
#: (numpy imported lazily in exactgeo.numbers; exactgeo.hulls).
OPTIONAL = {"pathval.cli", "pathval.plot", "exactgeo.hulls", "exactgeo.numbers",
            # dask.distributed is optional (pathval[dask]); the handlers of the command line
            "pathval.parallel", "pathval.commands"}


def _modules():
    for pkg in ("pathval", "exactgeo"):
        for f in sorted((ROOT / pkg).glob("*.py")):
            yield f"{pkg}.{f.stem}", pkg, ast.parse(f.read_text())


def _relative_deps(pkg, tree):
    deps = set()
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            names = [node.module.split(".")[0]] if node.module else [a.name for a in node.names]
            deps.update(f"{pkg}.{n}" for n in names)
    return deps


def test_no_import_cycles():
    graph = {name: _relative_deps(pkg, tree) for name, pkg, tree in _modules()}
    graph = {k: {d for d in v if not d.endswith("__init__")} for k, v in graph.items()
             if not k.endswith("__init__")}
    state = {}

    def visit(u, path):
        state[u] = 1
        for v in graph.get(u, ()):
            assert state.get(v) != 1, f"import cycle: {' -> '.join(path + [v])}"
            if v not in state:
                visit(v, path + [v])
        state[u] = 2

    for u in graph:
        if u not in state:
            visit(u, [u])
    assert "pathval.fastpath" not in graph  # the method is written once (docs/architecture.md)


def test_no_deferred_imports_in_the_method():
    for name, _pkg, tree in _modules():
        if name in OPTIONAL:
            continue
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                inner = [n for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom))]
                assert not inner, f"{name}.{node.name} imports inside a function"
