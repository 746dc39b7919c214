"""What the keyframe editors shown in the canvas's place (strokes, outline) share: the selected keyframe's image
fitted into a widget, and a checkable action on the overlay bar that shows the editor instead of the morph."""

from __future__ import annotations

from collections.abc import Iterable

from PySide6.QtGui import QAction, QKeySequence, QTransform
from PySide6.QtWidgets import QWidget

#: pixels between an editor's widget edges and the image fitted into it
MARGIN = 12.0


def fitted_transform(widget: QWidget, image, margin: float = MARGIN) -> QTransform:
    """Image pixels to ``widget`` pixels: ``image`` (H, W[, C], or None: the identity) fitted and centred."""
    tr = QTransform()
    if image is None:
        return tr
    h, w = image.shape[:2]
    scale = min((widget.width() - 2 * margin) / w, (widget.height() - 2 * margin) / h)
    tr.translate((widget.width() - w * scale) / 2, (widget.height() - h * scale) / 2)
    tr.scale(scale, scale)
    return tr


def install_view(window, editor, text: str, tip: str, key: str, others: Iterable[QAction]) -> QAction:
    """``editor`` in ``window``'s views and its checkable action ``text`` (shortcut ``key``) on the overlay bar:
    checked, the editor takes the canvas's place (after its ``refresh()``); the actions ``others`` (the other
    views) give way to it and it to them."""
    window.views.addWidget(editor)
    action = QAction(text, window, checkable=True)
    action.setToolTip(f"{tip} ({key})")
    action.setShortcut(QKeySequence(key))
    others = tuple(others)

    def show(on: bool) -> None:
        if on:
            for other in others:
                other.setChecked(False)
            window.views.setCurrentWidget(editor)
            editor.refresh()
        elif window.views.currentWidget() is editor:
            window.views.setCurrentWidget(window.canvas)

    action.toggled.connect(show)
    for other in others:
        other.toggled.connect(lambda on: action.setChecked(False) if on else None)
    window.overlay_bar.addAction(action)
    return action


__all__ = ["MARGIN", "fitted_transform", "install_view"]
