"""The package's layout: no import cycle between its modules, and no import that runs up a floor
(module- and function-level imports alike)."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "smoothride"


def _module_name(path: Path) -> str:
    parts = ["smoothride", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, modules: set[str]) -> set[str]:
    """The package modules ``path`` imports anywhere in its body (``from a import b`` counts ``a.b``
    when that is a module, else ``a``)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [f"{node.module}.{alias.name}" if f"{node.module}.{alias.name}" in modules else node.module
                     for alias in node.names]
        else:
            continue
        found.update(n for n in names if n in modules)
    return found


def import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports (a package's own ``__init__`` excluded as a target
    of its submodules, which Python runs first anyway)."""
    files = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    modules = set(files)
    graph = {}
    for name, path in files.items():
        graph[name] = {m for m in _imports(path, modules) if m != name and not name.startswith(m + ".")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan's algorithm)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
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
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


#: The package's floors, bottom to top: a module may import its own floor and those below, never one
#: above.  A module's floor is that of the longest name listed that it is, or lies under.
FLOORS = (
    # the compiled kernels on SI floats, and what everything shares: errors, units, figures
    # (and the thesis package's __init__, which imports nothing: its modules stand on their own floors)
    ("ground", ("smoothride.kernel", "smoothride.errors", "smoothride.units", "smoothride.resources",
                "smoothride.signals", "smoothride.figures", "smoothride.thesis")),
    # what a car is made of, each record checking its own values
    ("models and dampers", ("smoothride.dampers", "smoothride.vehicles", "smoothride.roads",
                            "smoothride.validation", "smoothride.plausibility", "smoothride.schemas",
                            "smoothride.weighting")),
    # the solvers and the response they return
    ("solvers", ("smoothride.solvers", "smoothride.response")),
    # the thesis's design equations, sizing, closed form, procedure and laws (pure functions)
    ("design equations", ("smoothride.design",)),
    # where cars come from: presets, the thesis's data, TOML
    ("cars", ("smoothride.thesis.presets", "smoothride.thesis.data", "smoothride.config", "smoothride.cars")),
    # one run, many runs
    ("simulate and batch", ("smoothride.simulation", "smoothride.outputs", "smoothride.batch",
                            "smoothride.parameters", "smoothride.parallel")),
    # what a run is judged by
    ("metrics and frequency", ("smoothride.comfort", "smoothride.frequency", "smoothride.thesis.lab")),
    # the jobs built on runs: the design workflow, studies, the benchmark, identification
    ("workflows", ("smoothride.designer", "smoothride.studies", "smoothride.benchmark", "smoothride.identify",
                   "smoothride.thesis.lab_rig", "smoothride.thesis.study", "smoothride.thesis.analysis")),
    ("reports", ("smoothride.report", "smoothride.reproduce")),
    ("front doors", ("smoothride.explore", "smoothride.commands", "smoothride.cli", "smoothride.schemas.__main__",
                     "smoothride")),
)


def floor_of(module: str, floors=FLOORS) -> int:
    """The index in ``floors`` of the floor ``module`` stands on (the longest name that holds it)."""
    best, level = "", None
    for i, (_, names) in enumerate(floors):
        for name in names:
            if (module == name or module.startswith(name + ".")) and len(name) > len(best):
                best, level = name, i
    if level is None:
        raise KeyError(f"{module} stands on no floor: add it to FLOORS")
    return level


def upward_imports(graph: dict[str, set[str]], floors=FLOORS) -> list[str]:
    """Every import of a module on a higher floor than the importer's, as "a (floor) -> b (floor)"."""
    out = []
    for a in sorted(graph):
        for b in sorted(graph[a]):
            fa, fb = floor_of(a, floors), floor_of(b, floors)
            if fb > fa:
                out.append(f"{a} ({floors[fa][0]}) -> {b} ({floors[fb][0]})")
    return out


def test_floor_check_finds_a_planted_upward_import():
    floors = (("low", ("p.low",)), ("high", ("p.high", "p.low.top")))
    assert upward_imports({"p.low.a": {"p.high.b"}, "p.high.b": {"p.low.a"}, "p.low.top": {"p.low.a"}}, floors) \
        == ["p.low.a (low) -> p.high.b (high)"]
    assert floor_of("p.low.top.x", floors) == 1


def test_no_import_runs_up_a_floor():
    found = upward_imports(import_graph())
    assert not found, "imports up a floor: " + "; ".join(found)


def test_cycle_finder_finds_a_planted_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_package_has_no_import_cycle():
    found = cycles(import_graph())
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_import_graph_sees_function_level_imports():
    graph = import_graph()
    assert "smoothride.figures" in graph["smoothride.response"]  # Response.plot imports it lazily


def test_importing_the_package_loads_no_heavy_library():
    """numba is configured and compiles on first use of a kernel, never at ``import smoothride``
    (nor are matplotlib, pint, pandas or scipy imported then)."""
    import subprocess
    import sys

    code = ("import sys, smoothride; print(sorted(m for m in ('numba', 'matplotlib', 'pint', 'pandas', 'scipy') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == "[]"


def test_a_compilation_is_announced_on_stderr_and_a_cached_load_is_not(capfd):
    """The first run says what numba compiles (issue 14: "compiling the kernels, first run only")."""
    import numba

    from smoothride.solvers.notice import announce_compiling

    announce_compiling()

    @numba.njit
    def freshly_made_kernel(x):
        return x + 1

    assert freshly_made_kernel(1) == 2
    err = capfd.readouterr().err
    assert "compiling freshly_made_kernel (first run only" in err and "compiled freshly_made_kernel in" in err
    assert freshly_made_kernel(2) == 3  # compiled: nothing more is said
    assert capfd.readouterr().err == ""
