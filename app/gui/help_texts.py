"""The texts of the Help menu: the keyboard shortcuts (read from the menus' actions) and About."""

from __future__ import annotations

from collections.abc import Iterable

from PySide6.QtGui import QAction, QKeySequence

from shapes_core import __version__

ABOUT_TEXT = (
    f"shapemorph {__version__}\n\nSmooth C1 morphs of 2D shapes through keyframes in the elastic shape space of "
    "closed curves (Gousenbourger, Samir and Absil, ICPR 2014)."
)


def shortcuts_text(actions: Iterable[QAction]) -> str:
    """Every action that has a shortcut, one per line: ``Ctrl+Z           Undo``."""
    lines = []
    for action in actions:
        keys = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
        if keys:
            lines.append(f"{keys:<16} {action.text().replace('&', '').rstrip('…')}")
    return "\n".join(lines)
