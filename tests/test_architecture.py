"""The package's structure: no import cycle anywhere in src/ (imports inside functions
included), and data flowing one way between its layers (geometry -> aero -> derivatives ->
dynamics -> flight_control -> study -> report -> cli)."""

import ast
import functools
from pathlib import Path

import pytest

import tailless

ROOT = Path(tailless.__file__).parent
# Each layer may import its own and earlier layers only; "base" is everything not listed.
LAYERS = ("base", "geometry", "io", "aero", "derivatives", "dynamics", "flight_control", "study",
          "report", "cli")


def module_name(path: Path) -> str:
    parts = ("tailless",) + path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that module ``name`` imports, anywhere in its body."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base
                       for alias in node.names]
        else:
            continue
        out.update(t for t in targets if t in known)
    return out


@functools.cache
def import_graph() -> dict[str, set[str]]:
    found = modules()
    known = set(found)
    return {name: imports(name, path, known) - {name} for name, path in found.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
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


def layer(name: str) -> int:
    parts = name.split(".")
    top = parts[1] if len(parts) > 1 else "base"
    return LAYERS.index(top) if top in LAYERS else 0


def test_the_cycle_finder_finds_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(graph) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_in_the_package():
    graph = import_graph()
    assert len(graph) > 50 and graph["tailless.io.files"] >= {"tailless.geometry.aircraft"}
    assert cycles(graph) == []


@pytest.mark.parametrize("name", sorted(modules()))
def test_data_flows_one_way(name):
    # the package's __init__ gathers the public API from every layer; below it, no module
    # reaches upstream (the aircraft model imports no file format, no mesher, no solver)
    if name == "tailless":
        return
    upstream = sorted(m for m in import_graph()[name]
                      if m != "tailless" and layer(m) > layer(name))
    assert upstream == [], f"{name} imports from a later layer: {upstream}"


def test_the_report_draws_from_stored_results_and_g_is_one_constant():
    # the report renders the stored mesh of the Table 2 solve: it meshes nothing itself
    graph = import_graph()
    assert not {"tailless.geometry.meshing", "tailless.aero.solve"} & \
        graph["tailless.report.study_report"]
    # standard gravity is written once (conditions.G0); everything else imports it
    literal = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*.py")
               if "9.80665" in p.read_text() and p.name != "conditions.py"]
    assert literal == []
