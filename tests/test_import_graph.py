"""The package's import graph: libraries import no entry point, and entry points import no other entry point,
except the pipeline, which composes the stages."""

from __future__ import annotations

import ast
from pathlib import Path

import abn_torchrl

PACKAGE = Path(abn_torchrl.__file__).parent
COMPOSER = "abn_torchrl.pipeline"


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def is_entry_point(path: Path, tree: ast.Module) -> bool:
    """A ``python -m`` module: a package's ``__main__.py`` or a module with an ``if __name__ == "__main__"`` block."""
    return path.name == "__main__.py" or any(
        isinstance(node, ast.If) and "__name__" in ast.unparse(node.test) and "__main__" in ast.unparse(node.test)
        for node in tree.body
    )


def imported(tree: ast.Module, modules: set[str]) -> set[str]:
    """The package modules a tree imports anywhere (also inside functions); ``from a import b`` counts ``a.b``
    when that is a module."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return found & modules


def import_graph() -> tuple[dict[str, set[str]], set[str]]:
    trees = {path: ast.parse(path.read_text()) for path in sorted(PACKAGE.rglob("*.py"))}
    modules = {module_name(path) for path in trees}
    graph = {module_name(path): imported(tree, modules) for path, tree in trees.items()}
    entry_points = {module_name(path) for path, tree in trees.items() if is_entry_point(path, tree)}
    return graph, entry_points


def test_the_entry_points_are_found():
    _, entry_points = import_graph()
    assert {"abn_torchrl.train_dqn", "abn_torchrl.explain.__main__", COMPOSER} <= entry_points
    assert "abn_torchrl.explain.quality" not in entry_points and "abn_torchrl.agents" not in entry_points


def test_no_library_imports_an_entry_point():
    graph, entry_points = import_graph()
    edges = {(m, e) for m, targets in graph.items() if m not in entry_points for e in targets & entry_points}
    assert not edges


def test_no_entry_point_but_the_pipeline_imports_another():
    graph, entry_points = import_graph()
    edges = {(m, e) for m in entry_points - {COMPOSER} for e in graph[m] & entry_points}
    assert not edges
