"""The layering rules of the architecture note, as an import contract checked on the source and at run time.

* ``shapes_core`` imports neither Qt nor anything from ``app`` (not even inside a function);
* ``app.cli`` imports no Qt: the GUI is imported lazily by the ``gui`` subcommand, so importing the command
  line (and running ``batch``) never loads PySide6;
* nothing in ``app/gui`` holds a module-level import of ``app.cli`` (the GUI does not run back up).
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


def test_the_command_line_imports_no_qt_at_module_level():
    top = imported_modules(ROOT / "app" / "cli.py", top_level_only=True)
    assert not {m for m in top if m.startswith(("PySide6", "app.gui"))}, top


def test_the_gui_does_not_import_the_command_line():
    for path in sources("app/gui"):
        assert "app.cli" not in imported_modules(path, top_level_only=True), path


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
