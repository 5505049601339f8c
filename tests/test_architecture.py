"""The layout rules of docs/architecture.md, checked on the source (static, fast).

What would make these fail: an import cycle between modules of pathval or exactgeo, the imports
inside functions included; a method module that hides an import inside a function (the usual
way of dodging a cycle); a sub-package of pathval without an opening docstring; an import
against the pipeline direction (task -> contacts -> motion -> evaluation -> report -> the
interface; exactgeo below all and importing nothing of pathval); a module of the interface
layer (pathval.interface, planning, simulation, margin, batch, parallel) importing the
command line (pathval.cli); a star import; a module of pathval or exactgeo over 600 lines,
or a function over 80.
"""

import pytest
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The stages of the pipeline, lowest first: a module may import its own stage or a lower one.
STAGES = ['task', 'contacts', 'motion', 'evaluation', 'tube', 'report']
#: Top-level modules of pathval every stage may use.
FOUNDATION = ['errors', 'limits']

#: The interface layer, above the stages: the package pathval.interface (parser, options,
#: exit codes, failures, progress, output files, one module per command), the
#: interface-level packages and top-level modules that serve it, and the command line.
INTERFACE = ['interface', 'planning', 'simulation', 'margin', 'batch', 'parallel', 'failures',
             'cli', '__main__']

#: Modules whose function-level imports are for optional dependencies (matplotlib, pymunk,
#: tqdm, OMPL, dask: the extras pathval[plot], [sim], [plan], [dask], imported when a
#: figure, a rollout, a progress bar, a plan or a cluster is made), never pathval's own
#: modules; and two kernel modules another change owns (numpy imported lazily in
#: exactgeo.numbers; exactgeo.hulls).
OPTIONAL = {"pathval.report.plot", "pathval.report.contact_plot", "exactgeo.hulls", "exactgeo.numbers",
            "pathval.simulation.engine", "pathval.simulation.montecarlo",
            "pathval.simulation.plot", "pathval.planning.planner", "pathval.planning.plot",
            "pathval.margin.plot", "pathval.interface.progress", "pathval.parallel"}

#: The one import of pathval's own code inside a function, with the reason: the figure of
#: ``pathval explain --plot`` draws a placeholder when the dual-plane module cannot be
#: imported (tests/pathval/interface/test_cli.py::test_explain_plot_without_dualplane); not a cycle
#: (the two modules are siblings in report).
GUARDED_IMPORTS = {("pathval.report.contact_plot", "pathval.report.dualplane_plot")}

#: Modules allowed over 600 lines, with the reason.
LONG_MODULES: dict = {}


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
        for t in _targets(name, is_pkg, tree, top_only=False):  # imports in functions too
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


@pytest.mark.slow  # 2-5 s in the quick selection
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
    if len(parts) >= 2 and parts[1] in INTERFACE:
        return 2 + len(STAGES)
    if name in ("pathval", "pathval.data"):
        return None
    raise AssertionError(f"{name}: not in a stage, the foundation or the interface layer "
                         "(add it to STAGES, FOUNDATION or INTERFACE)")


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


def test_the_interface_layer_never_imports_the_command_line():
    """planning, simulation, margin, batch and pathval.interface use the interface's helpers,
    never pathval.cli (only ``python -m pathval`` does)."""
    for name, is_pkg, tree in _modules():
        if name in ("pathval.cli", "pathval.__main__"):
            continue
        assert "pathval.cli" not in _targets(name, is_pkg, tree, top_only=False), \
            f"{name} imports pathval.cli"


#: The helpers of pathval.interface that the interface-level packages (planning, simulation,
#: margin, batch) use: they import only the stages, the foundation and each other, never a
#: command module, the parser or an interface-level package (that keeps the layer acyclic).
INTERFACE_HELPERS = ["exits", "failures", "options", "progress", "files"]


def test_the_interface_helpers_sit_below_the_commands():
    helpers = {f"pathval.interface.{h}" for h in INTERFACE_HELPERS}
    for name, is_pkg, tree in _modules():
        if name not in helpers:
            continue
        for t in _targets(name, is_pkg, tree, top_only=False):
            if _layer(t) == 2 + len(STAGES):
                assert t in helpers, f"{name} imports {t}, above the interface's helpers"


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
    """In pathval and exactgeo alike (issue 22)."""
    for name, _is_pkg, f in _files():
        if name not in LONG_MODULES:
            n = len(f.read_text().splitlines())
            assert n <= 600, f"{name} has {n} lines (split it, or list it in LONG_MODULES)"


#: The longest a function (or method) of pathval or exactgeo may be, in source lines.
MAX_FUNCTION_LINES = 80


def test_no_function_over_80_lines():
    """What would make this fail: a function of pathval or exactgeo (a method or a nested
    function included) longer than MAX_FUNCTION_LINES lines, decorators excluded."""
    long = []
    for name, _is_pkg, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long.append(f"{name}.{node.name} ({n} lines)")
    assert not long, "split into named steps: " + ", ".join(long)


def _absolute(name, node) -> str:
    """The module an ``import``/``from`` node names, absolute (relative to ``name``)."""
    if isinstance(node, ast.Import):
        return node.names[0].name
    if not node.level:
        return node.module or ""
    base = name.split(".")[: len(name.split(".")) - node.level]
    return ".".join(base + ([node.module] if node.module else []))


def _imports_own_module(node) -> bool:
    """Is this import of a module of pathval or exactgeo (relative imports included)?"""
    if isinstance(node, ast.ImportFrom):
        return bool(node.level) or (node.module or "").split(".")[0] in ("pathval", "exactgeo")
    return any(a.name.split(".")[0] in ("pathval", "exactgeo") for a in node.names)


@pytest.mark.slow  # 2-5 s in the quick selection
def test_no_deferred_imports_in_the_method():
    """No module of pathval imports one of pathval's own modules inside a function (the way
    of dodging a cycle), the interface included; the modules of OPTIONAL may import their
    optional dependencies there, and only those."""
    for name, _is_pkg, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                inner = [n for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom))]
                own = [n for n in inner if _imports_own_module(n)
                       and (name, _absolute(name, n)) not in GUARDED_IMPORTS]
                if name.startswith("pathval"):  # exactgeo's two exceptions: see OPTIONAL
                    assert not own, f"{name}.{node.name} imports pathval inside a function"
                if name not in OPTIONAL:
                    assert not inner, f"{name}.{node.name} imports inside a function"
