"""The layout rules of docs/architecture.md, checked on the source (static, fast).

What would make these fail: an import cycle between modules of pathval or exactgeo; a method
module that hides an import inside a function (the usual way of dodging a cycle); a sub-package
of pathval without an opening docstring; an import against the pipeline direction
(task -> contacts -> motion -> evaluation -> report -> command line; exactgeo below all and
importing nothing of pathval); a star import; a module of pathval over 600 lines.
"""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The stages of the pipeline, lowest first: a module may import its own stage or a lower one.
STAGES = ['task', 'contacts', 'motion', 'evaluation', 'report']
#: Top-level modules of pathval every stage may use.
FOUNDATION = ['errors', 'limits']

#: Modules whose function-level imports are for optional dependencies or start-up time
#: (matplotlib, the command line and its helpers), not cycles; and two kernel modules
#: another change owns (numpy imported lazily in exactgeo.numbers; exactgeo.hulls).
OPTIONAL = {"pathval.report.plot", "exactgeo.hulls", "exactgeo.numbers",
            # pymunk, tqdm, OMPL and matplotlib are the optional extras pathval[sim],
            # [plan], [plot]: imported when a rollout, a plan, a progress bar or a figure
            # is made
            "pathval.simulation.engine", "pathval.simulation.montecarlo",
            "pathval.simulation.command", "pathval.simulation.plot",
            "pathval.planning.planner", "pathval.planning.command", "pathval.planning.plot"}

#: Modules allowed over 600 lines, with the reason.
LONG_MODULES = {'pathval.margin': "issue 16's margin search, merged as one module; split pending"}


def _files():
    for pkg in ("pathval", "exactgeo"):
        for f in sorted((ROOT / pkg).rglob("*.py")):
            rel = f.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            is_pkg = parts[-1] == "__init__"
            if is_pkg:
                parts = parts[:-1]
            yield ".".join(parts), is_pkg, f


def _modules():
    for name, is_pkg, f in _files():
        yield name, is_pkg, ast.parse(f.read_text())


def _known():
    return {name for name, _, _ in _files()}


def _targets(name, is_pkg, tree, top_only=True):
    """Modules of pathval/exactgeo imported by module `name` (absolute dotted names)."""
    known = _known()
    pkg = name if is_pkg else name.rpartition(".")[0]
    nodes = tree.body if top_only else list(ast.walk(tree))
    out = set()
    for node in nodes:
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:
                sub = f"{mod}.{a.name}"
                out.add(sub if sub in known else mod)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {t for t in out if t in known and t != name}


def _graph():
    g = {}
    for name, is_pkg, tree in _modules():
        if is_pkg:
            continue  # a package's __init__ re-exports; its modules carry the dependencies
        deps = set()
        for t in _targets(name, is_pkg, tree):
            deps.add(t)
        g[name] = {d for d in deps if d in _known()}
    pkgs = {name for name, is_pkg, _ in _files() if is_pkg}
    # an import of a package stands for the imports of its __init__
    init_deps = {name: _targets(name, True, tree) for name, is_pkg, tree in _modules() if is_pkg}

    def expand(d, seen=()):
        if d in pkgs:
            out = set()
            for x in init_deps.get(d, ()):
                if x not in seen:
                    out |= expand(x, seen + (d,)) if x in pkgs else {x}
            return out
        return {d}

    return {k: set().union(*(expand(d) for d in v)) if v else set() for k, v in g.items()}


def test_no_import_cycles():
    graph = _graph()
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


def _layer(name):
    """0 for exactgeo, 1 for pathval's foundation, 2.. for the stages, top for the interface."""
    parts = name.split(".")
    if parts[0] == "exactgeo":
        return 0
    if len(parts) >= 2 and parts[1] in STAGES:
        return 2 + STAGES.index(parts[1])
    if len(parts) >= 2 and parts[1] in FOUNDATION:
        return 1
    if name in ("pathval", "pathval.data"):
        return None
    return 2 + len(STAGES)  # cli and the other top-level interface modules


def test_imports_run_down_the_pipeline():
    for name, is_pkg, tree in _modules():
        here = _layer(name)
        if here is None:
            continue
        for t in _targets(name, is_pkg, tree, top_only=False):
            there = _layer(t)
            if there is None:
                continue
            assert there <= here, f"{name} imports {t}, a later stage of the pipeline"
            if name.startswith("exactgeo"):
                assert t.startswith("exactgeo"), f"{name} imports {t}: exactgeo is below pathval"


def test_the_stages_are_sub_packages():
    for stage in STAGES:
        assert (ROOT / "pathval" / stage / "__init__.py").is_file(), f"pathval/{stage}/ missing"


def test_every_package_has_an_opening_docstring():
    for name, is_pkg, tree in _modules():
        if is_pkg:
            doc = ast.get_docstring(tree)
            assert doc and doc.strip(), f"{name} has no opening docstring"
            if name.count(".") == 1 and name.split(".")[1] in STAGES:
                assert "May use" in doc, f"{name}: the docstring says what it may use"


def test_packages_re_export_explicitly():
    for name, is_pkg, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                assert all(a.name != "*" for a in node.names), f"star import in {name}"
        if is_pkg and name.startswith("pathval") and name != "pathval.data":
            assert any(isinstance(n, ast.Assign) and any(getattr(t, "id", "") == "__all__"
                       for t in n.targets) for n in tree.body), f"{name} has no __all__"


def test_no_module_over_600_lines():
    for name, _is_pkg, f in _files():
        if name.startswith("pathval") and name not in LONG_MODULES:
            n = len(f.read_text().splitlines())
            assert n <= 600, f"{name} has {n} lines (split it, or list it in LONG_MODULES)"


def test_no_deferred_imports_in_the_method():
    for name, _is_pkg, tree in _modules():
        if name in OPTIONAL or (_layer(name) == 2 + len(STAGES)):
            continue  # the command line and its helpers import lazily for start-up time
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                inner = [n for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom))]
                assert not inner, f"{name}.{node.name} imports inside a function"
