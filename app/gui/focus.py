"""Keyboard focus that goes back where the shortcuts work: after a number or text field is edited (Enter, or
Escape to leave it), the keyboard returns to a target widget (the canvas), so Space and the arrows play and step
again instead of staying in the field; a click on the target takes the keyboard too."""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtWidgets import QAbstractSpinBox, QLineEdit, QWidget


class _EscapeToTarget(QObject):
    """Escape in a field gives the keyboard to ``target``."""

    def __init__(self, target: QWidget, parent: QObject):
        super().__init__(parent)
        self.target = target

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 - Qt
        if event.type() == QEvent.Type.KeyPress and event.key() == Qt.Key.Key_Escape:
            self.target.setFocus(Qt.FocusReason.OtherFocusReason)
            return True
        return False


def give_keyboard_back(root: QWidget, target: QWidget) -> QObject:
    """Wire every spin box and line edit under ``root``: Enter or Escape hands the keyboard to ``target``.

    Returns the event filter (keep a reference to it).
    """
    target.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
    keys = _EscapeToTarget(target, root)
    for field in root.findChildren(QAbstractSpinBox) + root.findChildren(QLineEdit):
        if isinstance(field, QLineEdit) and isinstance(field.parent(), QAbstractSpinBox):
            continue  # a spin box's own line edit: the spin box handles it
        field.editingFinished.connect(lambda f=field: f.hasFocus() and target.setFocus(Qt.FocusReason.OtherFocusReason))
        field.installEventFilter(keys)
    return keys
