"""No folder of ``shotkit`` imports, directly or through others, a folder that imports it
back, except the loops listed in :data:`NOT_YET`, and every import goes down the layer
order ARCHITECTURE.md declares, :data:`LAYERS` (issue 25, item 1).

Every import statement counts, those inside functions too (a lazy import hides a loop
from Python's import machinery, not from a reader). A top-level module (``api.py``,
``errors.py``) counts as a folder of its own. The list only shrinks: a listed loop that
is gone fails the test too, so that it is taken off.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "shotkit"

#: The folder loops not broken yet, each a set of folders that reach each other (none:
#: the last, parallel <-> render, went when the process's OpenGL platform and context
#: flag moved below both, to ``glplatform.py``).
NOT_YET: list[frozenset[str]] = []

#: The layers, bottom first, as ARCHITECTURE.md ("Layers") states them: a folder (or a
#: top-level module) imports only folders of lower layers.
LAYERS: list[set[str]] = [
    {"atomicfile", "errors", "geometry", "glplatform", "limits", "pngfile", "signals"},
    {"safeio", "scene", "shotfile", "trajectory"},
    {"camera", "features", "outdir", "parallel", "tasks"},
    {"constraints", "moves", "render"},
    {"planning", "rigs"},
    {"compile"},
    {"composition", "lighting", "sim"},
    {"export", "footage", "measure", "plots"},
    {"edit", "sinks"},
    {"report"},
    {"api"},
    {"sequence"},
    {"check"},
    {"cli"},
]


def _unit(path: Path) -> str:
    rel = path.relative_to(ROOT).parts
    return rel[0] if len(rel) > 1 else rel[0].removesuffix(".py")


def import_graph() -> dict[str, dict[str, list[str]]]:
    """``{folder: {imported folder: ["file:line", ...]}}`` over every import statement."""
    graph: dict[str, dict[str, list[str]]] = {}
    for path in sorted(ROOT.rglob("*.py")):
        src = _unit(path)
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module == "shotkit":
                names = [f"shotkit.{a.name}" for a in node.names]  # from shotkit import api
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            for name in names:
                parts = name.split(".")
                if parts[0] == "shotkit" and len(parts) > 1 and parts[1] != src:
                    where = f"{path.relative_to(ROOT.parent)}:{node.lineno}"
                    graph.setdefault(src, {}).setdefault(parts[1], []).append(where)
    return graph


def loops(graph: dict[str, dict[str, list[str]]]) -> list[frozenset[str]]:
    """The strongly connected sets of two or more folders (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(frozenset(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_finder_sees_a_loop() -> None:
    toy = {"a": {"b": ["a.py:1"]}, "b": {"c": ["b.py:1"]}, "c": {"a": ["c.py:1"]}, "d": {}}
    assert loops(toy) == [frozenset({"a", "b", "c"})]
    assert loops({"a": {"b": ["a.py:1"]}, "b": {}}) == []


def test_no_folder_loop_but_the_listed_ones() -> None:
    graph = import_graph()
    found = loops(graph)
    edges = {
        f"{a} -> {b}": graph[a][b][:3]
        for comp in found
        for a in sorted(comp)
        for b in sorted(comp)
        if b in graph.get(a, {})
    }
    assert sorted(map(sorted, found)) == sorted(map(sorted, NOT_YET)), edges


def test_the_trajectory_is_below_the_simulation() -> None:
    # the Trajectory moved down (issue 25): every phase after the loop reads it
    graph = import_graph()
    assert set(graph.get("trajectory", {})) <= {"geometry"}
    for user in ("planning", "render", "sinks", "plots", "measure"):
        assert "trajectory" in graph.get(user, {}), user


def test_every_import_goes_down_the_declared_layers() -> None:
    graph = import_graph()
    layer = {name: k for k, names in enumerate(LAYERS) for name in names}
    units = {_unit(p) for p in ROOT.rglob("*.py")} - {"__init__"}
    assert units - set(layer) == set(), "a folder ARCHITECTURE.md's layers do not place"
    up = [
        f"{a} -> {b} ({graph[a][b][0]})"
        for a in sorted(graph)
        if a != "__init__"  # the package's own __init__ may re-export from anywhere
        for b in sorted(graph[a])
        if b in layer and layer[b] >= layer[a]
    ]
    assert up == []
