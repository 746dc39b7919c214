"""The texts of the Help menu: the keyboard shortcuts (read from the menus' actions) and About."""

from __future__ import annotations

from collections.abc import Iterable

from PySide6.QtGui import QAction, QKeySequence

from shapes_core import __version__

ABOUT_TEXT = (
    f"shapemorph {__version__}\n\nSmooth C1 morphs of 2D shapes through keyframes in the elastic shape space of "
    "closed curves (Gousenbourger, Samir and Absil, ICPR 2014)."
)


#: keys that act in one place rather than through an action: ``(key, what it does)``
WIDGET_KEYS = (
    ("Escape", "Pin editor: drop a half-placed pin; a field: give the keyboard back"),
    ("Enter", "A field: give the keyboard back (Space and the arrows play and step again)"),
    ("Delete", "Pin editor: remove the selected pin"),
    ("Wheel", "Pin editor: zoom about the pointer; a middle drag (or Space or Alt with a left drag) pans"),
    ("F", "Pin editor: fit the panels again (also a double-click on the background)"),
    ("Ctrl+Wheel", "Timeline: zoom about the pointer (the wheel scrolls; a double-click shows every frame)"),
)


def shortcuts_text(actions: Iterable[QAction]) -> str:
    """Every action that has a shortcut (each once), one per line: ``Ctrl+Z           Undo``, then the keys of
    :data:`WIDGET_KEYS`."""
    lines, seen = [], set()
    for action in actions:
        keys = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
        if keys and id(action) not in seen:
            seen.add(id(action))
            lines.append(f"{keys:<16} {action.text().replace('&', '').rstrip('…')}")
    lines.extend(f"{keys:<16} {what}" for keys, what in WIDGET_KEYS)
    return "\n".join(lines)
