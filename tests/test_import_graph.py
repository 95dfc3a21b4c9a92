"""The package's imports run one way: no cycle in the import graph, and the layers stated in
the issue (io parses and writes, simulate does not import io's case parser back, morphology does
not import the panel method).

The graph is read from the source (``ast``), with every import statement counted: module
level, inside functions (lazy imports) and under ``if TYPE_CHECKING:`` (a type-only import is
still a dependency a reader must follow). Importing ``a.b.c`` also imports the packages ``a.b``
and ``a`` (their ``__init__`` runs), so those are edges too, except a module's own parent
packages, which are being imported already when it runs.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import papilio

ROOT = Path(papilio.__file__).parent


def _modules() -> dict[str, Path]:
    out = {}
    for p in ROOT.rglob("*.py"):
        parts = ["papilio", *p.relative_to(ROOT).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _resolve(name: str, mods: dict[str, Path]) -> str | None:
    while name and name not in mods:
        name = name.rpartition(".")[0]
    return name or None


@functools.cache  # parsed once per run (the tests only read it)
def import_graph() -> dict[str, set[str]]:
    """``module -> the papilio modules it imports`` (see the module docstring)."""
    mods = _modules()
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    pkg = package
                    for _ in range(node.level - 1):
                        pkg = pkg.rpartition(".")[0]
                    base = f"{pkg}.{base}" if base else pkg
                names = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                         for a in node.names]
            else:
                continue
            for name in names:
                target = _resolve(name, mods)
                if target is None or not target.startswith("papilio"):
                    continue
                while target:  # the module and the packages above it
                    if target != mod and not mod.startswith(target + "."):
                        graph[mod].add(target)
                    target = target.rpartition(".")[0]
                    if target not in mods:
                        break
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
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
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_walker_finds_a_cycle_when_there_is_one() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(graph) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_graph_sees_lazy_and_type_only_imports() -> None:
    g = import_graph()
    # papilio.simulate.runs imports the checkpoint module at module level, the commands import
    # lazily inside their handlers: both are edges
    assert "papilio.simulate.checkpoint" in g["papilio.simulate.runs"]
    assert "papilio.io.case" in g["papilio.commands.run"]
    assert len(g) > 50


def test_no_import_cycle_in_the_package() -> None:
    found = cycles(import_graph())
    assert found == [], "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_layers() -> None:
    g = import_graph()
    bad = []
    for mod, deps in g.items():
        if mod.startswith("papilio.simulate") and "papilio.io.case" in deps:
            bad.append(f"{mod} imports papilio.io.case (simulate takes a Case, io parses it)")
        if mod.startswith("papilio.morphology") and any(d.startswith("papilio.aero")
                                                         for d in deps):
            bad.append(f"{mod} imports the aerodynamics (morphology is geometry and mass)")
        if not mod.startswith(("papilio.commands", "papilio.cli")) and any(
                d.startswith("papilio.commands") or d == "papilio.cli" for d in deps):
            bad.append(f"{mod} imports the command line")
    assert bad == []
