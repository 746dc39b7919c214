"""The layering rules of the architecture note, as an import contract checked on the source and at run time.

* ``shapes_core`` imports neither Qt nor anything from ``app`` (not even inside a function);
* no module of the ``app.cli`` package imports Qt (or the GUI) at module level: the GUI is imported lazily by
  the ``gui`` subcommand, so importing the command line (and running ``batch``) never loads PySide6;
* nothing in ``app/gui`` imports ``app.cli`` or one of its modules (the GUI does not run back up);
* no import circles between modules (type-only imports aside).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def imported_modules(path: Path, top_level_only: bool = False) -> set[str]:
    """Every module an ``import`` / ``from ... import`` in ``path`` names (relative ones resolved)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    names = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                names.add(".".join(base + ([node.module] if node.module else [])))
            else:
                names.add(node.module or "")
    return names


def sources(folder: str) -> list[Path]:
    return sorted((ROOT / folder).rglob("*.py"))


@pytest.mark.parametrize("path", sources("shapes_core"), ids=lambda p: str(p.relative_to(ROOT)))
def test_the_library_imports_no_qt_and_nothing_from_the_app(path):
    bad = {m for m in imported_modules(path) if m.split(".")[0] in ("PySide6", "PyQt5", "PyQt6", "app")}
    assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


@pytest.mark.parametrize("path", sources("app/cli"), ids=lambda p: str(p.relative_to(ROOT)))
def test_the_command_line_imports_no_qt_at_module_level(path):
    top = imported_modules(path, top_level_only=True)
    assert not {m for m in top if m.split(".")[0] in ("PySide6", "PyQt5", "PyQt6") or m.startswith("app.gui")}, top


@pytest.mark.parametrize("path", sources("app/gui"), ids=lambda p: str(p.relative_to(ROOT)))
def test_the_gui_does_not_import_the_command_line(path):
    bad = {m for m in imported_modules(path) if m == "app.cli" or m.startswith("app.cli.")}
    assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


def test_importing_the_command_line_and_the_library_loads_no_qt():
    code = (
        "import sys, app.cli, shapes_core.pipeline, shapes_core.figures, shapes_core.export; "
        "print(sorted(m for m in sys.modules if m.startswith(('PySide6', 'app.gui'))))"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout + out.stderr


def test_the_contract_checker_sees_a_violation(tmp_path, monkeypatch):
    """The checker itself: Qt and app imports inside a function of a library module are found."""
    probe = tmp_path / "shapes_core" / "sub" / "probe.py"
    probe.parent.mkdir(parents=True)
    probe.write_text("def f():\n    from PySide6 import QtCore\n    from ...app import cli\n    from . import x\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert imported_modules(probe) == {"PySide6", "app", "shapes_core.sub"}
    assert imported_modules(probe, top_level_only=True) == set()


# ------------------------------------------------------------------ no import circles
def module_name(path: Path, root: Path) -> str:
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def module_dependencies(path: Path, root: Path, known: set[str]) -> set[str]:
    """The project modules ``path`` imports anywhere (functions included), type-only imports left out.

    ``from package import submodule`` depends on the submodule only: the package's ``__init__`` runs for every
    import below it anyway, so an edge to it would make every package a circle with its own modules.
    """
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                for other in child.orelse:
                    visit(other)
                continue
            if isinstance(child, ast.Import):
                found.update(alias.name for alias in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")[: len(package.split(".")) - child.level + 1]
                    module = ".".join(base + ([child.module] if child.module else []))
                else:
                    module = child.module or ""
                submodules = [f"{module}.{alias.name}" for alias in child.names if f"{module}.{alias.name}" in known]
                found.update(submodules)
                if len(submodules) < len(child.names):
                    found.add(module)
            visit(child)

    visit(ast.parse(path.read_text(encoding="utf-8")))
    resolved = set()
    for module in found:
        while module and module not in known:  # `from a.b import function` -> a.b
            module = module.rpartition(".")[0]
        if module and module != name:
            resolved.add(module)
    return resolved


def import_graph(root: Path, packages=("shapes_core", "app")) -> dict[str, set[str]]:
    paths = {module_name(p, root): p for top in packages for p in sorted((root / top).rglob("*.py"))}
    known = set(paths)
    return {name: module_dependencies(path, root, known) for name, path in paths.items()}


def import_circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    circles = []

    def connect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return circles


def test_no_import_circles_between_modules():
    circles = import_circles(import_graph(ROOT))
    detail = "; ".join(" <-> ".join(c) for c in circles)
    assert not circles, f"import circles: {detail}"


def test_the_circle_checker_sees_a_circle_and_ignores_type_only_imports(tmp_path):
    pkg = tmp_path / "shapes_core"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("from .a import f\n")
    (pkg / "a.py").write_text("def f():\n    from . import b\n")
    (pkg / "b.py").write_text("from shapes_core.c import g\n")
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from . import b\n")
    graph = import_graph(tmp_path, packages=("shapes_core",))
    assert graph["shapes_core.a"] == {"shapes_core.b"} and graph["shapes_core.c"] == set()
    assert import_circles(graph) == []
    (pkg / "c.py").write_text("from .a import f\n")
    assert import_circles(graph := import_graph(tmp_path, packages=("shapes_core",))) == [
        ["shapes_core.a", "shapes_core.b", "shapes_core.c"]
    ]
    assert graph["shapes_core"] == {"shapes_core.a"}


# ------------------------------------------------------------------ the style without the renderer
def test_options_and_project_import_only_the_style_of_the_renderer():
    """The option table and the project files read colours and styles but draw nothing: of the renderer
    (``shapes_core.render``) they reach its style module only, in the source (imports of imports included) and
    at run time, where importing them loads neither the rasterisers nor Skia."""
    graph = import_graph(ROOT)
    reached, todo = set(), ["shapes_core.options", "shapes_core.project"]
    while todo:
        for dep in graph[todo.pop()] - reached:
            reached.add(dep)
            todo.append(dep)
    renderer = {m for m in reached if m == "shapes_core.render" or m.startswith("shapes_core.render.")}
    assert renderer <= {"shapes_core.render.style"}, sorted(renderer)
    code = (
        "import sys, shapes_core.options, shapes_core.project; "
        "print(sorted(m for m in sys.modules if m.startswith(('shapes_core.render', 'shapes_core.raster', 'skia'))))"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "['shapes_core.render', 'shapes_core.render.style']", out.stdout + out.stderr
