"""The shape of the code: imports flow one way, and the seams stay where they are.

The module import graph has no cycle; ``yardopt`` never imports ``solvers`` (it finds
them through entry points); OR-Tools routing is imported by one adapter and CP-SAT by
the exact solver alone; no library module prints or picks a plotting backend.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx
import pytest

from .conftest import ROOT

PACKAGES = ("yardopt", "solvers")


def _modules() -> dict[str, Path]:
    found = {"cli": ROOT / "cli.py"}
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path
    return found


def _imports(path: Path, *, everywhere: bool) -> set[str]:
    """Modules ``path`` imports: at module level, or anywhere, functions included;
    never those under ``if TYPE_CHECKING`` (they do not run)."""
    tree = ast.parse(path.read_text())
    typing_only = {
        id(node)
        for block in ast.walk(tree)
        if isinstance(block, ast.If) and "TYPE_CHECKING" in ast.unparse(block.test)
        for statement in block.body
        for node in ast.walk(statement)
    }
    nodes = (
        (n for n in ast.walk(tree) if id(n) not in typing_only)
        if everywhere
        else _top_level(tree.body)
    )
    out: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            out.add(node.module)
            out |= {f"{node.module}.{alias.name}" for alias in node.names}
    return out


def _top_level(body: list[ast.stmt]):
    for node in body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        if isinstance(node, ast.If | ast.Try):
            yield from _top_level(node.body)
            yield from _top_level(getattr(node, "orelse", []))
            for handler in getattr(node, "handlers", []):
                yield from _top_level(handler.body)
        else:
            yield node


def _graph(*, everywhere: bool) -> nx.DiGraph:
    modules = _modules()
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        for target in _imports(path, everywhere=everywhere):
            # "from yardopt.x import y": y may be a name, not a module; walk up
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != name and not name.startswith(target + "."):
                graph.add_edge(name, target)
    return graph


@pytest.mark.parametrize("everywhere", [False, True], ids=["module level", "functions too"])
def test_the_module_import_graph_has_no_cycle(everywhere):
    # a cycle hidden behind an import inside a function is still a cycle
    graph = _graph(everywhere=everywhere)
    cycles = list(nx.simple_cycles(graph))
    assert not cycles, f"import cycles: {cycles[:3]}"


def test_modules_the_package_imports_never_import_the_package():
    # "import yardopt" (or a name yardopt/__init__ re-exports) inside a module that
    # yardopt/__init__ itself imports re-enters the package half-built: a cycle the
    # module graph does not see, as the graph stops at the package's own submodules
    modules = _modules()
    graph = _graph(everywhere=True)
    imported_by_package = nx.descendants(graph, "yardopt")
    offending = []
    for name in sorted(imported_by_package):
        tree = ast.parse(modules[name].read_text())
        for node in ast.walk(tree):
            whole = isinstance(node, ast.Import) and any(a.name == "yardopt" for a in node.names)
            names = node.names if isinstance(node, ast.ImportFrom) else []
            re_export = (
                isinstance(node, ast.ImportFrom)
                and node.module == "yardopt"
                and any(f"yardopt.{a.name}" not in modules for a in names)
            )
            if whole or re_export:
                offending.append(f"{name}:{node.lineno}")
    assert not offending, f"imports the yardopt package: {offending}"


# The layers, lowest first, as README's layout lists them: a module imports from its own
# layer and the ones before it, never from a later one (inside a layer the cycle test
# keeps the order). A new top-level module or folder must be placed here.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("yardopt.errors", "yardopt.objectives", "yardopt.model", "yardopt.motion",
     "yardopt.kernel_cache", "yardopt.stop", "yardopt.registry"),
    ("yardopt.timing",),
    ("yardopt.tables", "yardopt.formatting", "yardopt.result", "yardopt.plot"),
    ("yardopt.solver", "solvers", "yardopt.progress"),
    ("yardopt.io",),
    ("yardopt.generate", "yardopt.plan_files", "yardopt.sources"),
    ("yardopt.api",),
    ("yardopt.day", "yardopt.bench", "yardopt.report"),
    ("yardopt.service",),
    ("yardopt.commands", "yardopt.__main__", "yardopt", "cli"),
)  # fmt: skip


def _layer(module: str) -> int:
    # the longest matching name decides: "yardopt.day.x" is in day's layer, not the package's
    matches = [
        (len(name), index)
        for index, names in enumerate(LAYERS)
        for name in names
        if module == name or module.startswith(name + ".")
    ]
    assert matches, f"{module} is in no layer: add it to LAYERS (and to README's layout)"
    return max(matches)[1]


def test_imports_go_down_the_layers_only():
    graph = _graph(everywhere=True)
    upward = [(a, b) for a, b in graph.edges if _layer(b) > _layer(a)]
    assert not upward, f"imports up the layers: {upward[:5]}"


def test_every_module_has_a_layer():
    for name in _modules():
        _layer(name)


def test_yardopt_never_imports_the_solvers():
    graph = _graph(everywhere=True)
    offending = [
        (a, b) for a, b in graph.edges if a.startswith("yardopt") and b.startswith("solvers")
    ]
    assert not offending


@pytest.mark.parametrize(
    ("library", "allowed"),
    [
        ("ortools.constraint_solver", ("solvers.ortools_routing",)),
        ("ortools.sat", ("solvers.exact",)),
        ("matplotlib", ("yardopt.plot", "yardopt.report")),
    ],
)
def test_external_libraries_stay_behind_their_adapter(library, allowed):
    for name, path in _modules().items():
        if any(name == a or name.startswith(a + ".") for a in allowed):
            continue
        used = [m for m in _imports(path, everywhere=True) if m.startswith(library)]
        assert not used, f"{name} imports {used[0]}"


def test_library_code_neither_prints_nor_picks_a_backend():
    for name, path in _modules().items():
        if name == "cli":
            continue  # the console script owns the streams: the commands say() to it
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                called = ast.unparse(node.func)
                assert called != "print", f"{name}:{node.lineno} prints"
                assert not called.endswith("matplotlib.use"), f"{name} switches the backend"
