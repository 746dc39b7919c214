"""The public API of ``shapes_core`` is fully annotated (and ``make test`` runs mypy over the package).

Public means: the names in a module's ``__all__`` (or, without ``__all__``, its names without a leading
underscore) and their public methods. Each must annotate every parameter and its return value (``__init__``
needs no return annotation).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MODULES = sorted((ROOT / "shapes_core").rglob("*.py"))


def _exported(tree: ast.Module) -> set[str] | None:
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in node.targets):
            return set(ast.literal_eval(node.value))
    return None


def unannotated(path: Path) -> list[str]:
    """``module.function`` / ``Class.method`` names of the public API in ``path`` that lack an annotation."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    exported = _exported(tree)

    def public(name: str) -> bool:
        return name in exported if exported is not None else not name.startswith("_")

    functions = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and public(node.name):
            functions.append((node.name, node))
        elif isinstance(node, ast.ClassDef) and public(node.name):
            functions += [
                (f"{node.name}.{m.name}", m)
                for m in node.body
                if isinstance(m, ast.FunctionDef) and (not m.name.startswith("_") or m.name in ("__init__", "__call__"))
            ]
    missing = []
    for name, fn in functions:
        args = fn.args.posonlyargs + fn.args.args + fn.args.kwonlyargs
        args = [a for a in args if a.arg not in ("self", "cls")]
        args += [a for a in (fn.args.vararg, fn.args.kwarg) if a is not None]
        if any(a.annotation is None for a in args) or (fn.returns is None and fn.name != "__init__"):
            missing.append(name)
    return missing


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_public_function_is_annotated(path):
    missing = unannotated(path)
    assert not missing, f"{path.relative_to(ROOT)}: public functions without full annotations: {missing}"


def test_the_checker_finds_a_missing_annotation(tmp_path):
    probe = tmp_path / "m.py"
    probe.write_text(
        "__all__ = ['f', 'C']\n"
        "def f(x: int, y) -> int: ...\n"
        "def g(x): ...\n"
        "class C:\n"
        "    def __init__(self, a: int): ...\n"
        "    def m(self, b: int): ...\n"
        "    def _p(self, c): ...\n"
    )
    assert unannotated(probe) == ["f", "C.m"]
