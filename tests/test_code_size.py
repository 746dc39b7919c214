"""Small units: no function body over 80 lines and no class over 450 lines in ``shapes_core/`` and ``app/``.

Methods whose name starts with ``_build`` (Qt layout code: a flat list of widgets) are exempt from the
function limit. A body is counted from its first statement after the docstring to its last line.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MAX_FUNCTION_LINES = 80
MAX_CLASS_LINES = 450
SOURCES = sorted(p for folder in ("shapes_core", "app") for p in (ROOT / folder).rglob("*.py"))


def _body_lines(node) -> int:
    body = node.body
    if (
        body
        and isinstance(body[0], ast.Expr)
        and isinstance(getattr(body[0], "value", None), ast.Constant)
        and isinstance(body[0].value.value, str)
    ):
        body = body[1:]  # the docstring does not count
    if not body:
        return 0
    return body[-1].end_lineno - body[0].lineno + 1


def oversized(path: Path) -> list[str]:
    """``name (lines)`` of every function over the limit and every class over its limit in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not node.name.startswith("_build"):
            n = _body_lines(node)
            if n > MAX_FUNCTION_LINES:
                found.append(f"function {node.name} ({n} lines)")
        elif isinstance(node, ast.ClassDef):
            n = node.end_lineno - node.lineno + 1
            if n > MAX_CLASS_LINES:
                found.append(f"class {node.name} ({n} lines)")
    return found


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_functions_and_classes_are_small(path):
    assert not oversized(path), f"{path.relative_to(ROOT)}: {oversized(path)}"


def test_the_size_check_counts_a_long_function(tmp_path):
    probe = tmp_path / "m.py"
    probe.write_text("def f():\n    '''doc'''\n" + "    x = 1\n" * 81 + "def _build_ui():\n" + "    y = 2\n" * 200)
    assert oversized(probe) == ["function f (81 lines)"]
