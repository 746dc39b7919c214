"""What the keyframe editors shown in the canvas's place (strokes, outline) share: their layout (a bar of
controls, a hint line, a canvas) around the selected keyframe (:class:`KeyframeEditor`), its image fitted into
the canvas, and a checkable action on the overlay bar that shows the editor instead of the morph."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

from PySide6.QtGui import QAction, QKeySequence, QTransform
from PySide6.QtWidgets import QHBoxLayout, QVBoxLayout, QWidget

from .document import Document, KeyframeItem
from .qt_draw import hint_label

#: pixels between an editor's widget edges and the image fitted into it
MARGIN = 12.0


class KeyframeEditor(QWidget):
    """An editor of the selected keyframe: a bar of controls, a hint line and a canvas (:meth:`lay_out`); it
    refreshes after every change of the document (subclasses define ``refresh``).

    Parameters
    ----------
    doc : Document
    selected : callable
        ``selected()`` -> the uid of the keyframe edited (the keyframe panel's selection).
    """

    def __init__(self, doc: Document, selected: Callable[[], int | None]):
        super().__init__()
        self.doc, self.selected = doc, selected
        self.hint = hint_label()

    def lay_out(self, bar: Sequence[QWidget | None], canvas: QWidget) -> None:
        """The bar of ``bar``'s widgets (None: a stretch), the hint line and ``canvas`` below; then refresh
        now and after every document change."""
        row = QHBoxLayout()
        row.setContentsMargins(6, 4, 6, 0)
        for widget in bar:
            if widget is None:
                row.addStretch(1)
            else:
                row.addWidget(widget)
        self.canvas = canvas
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(row)
        layout.addWidget(self.hint)
        layout.addWidget(canvas, 1)
        self.doc.subscribe(lambda event, **data: self.refresh())
        self.refresh()

    def refresh(self) -> None:
        """Show the keyframe's state (subclasses)."""

    def item(self) -> KeyframeItem | None:
        """The keyframe being edited, or None."""
        uid = self.selected()
        try:
            return None if uid is None else self.doc.item(uid)
        except KeyError:
            return None

    def say(self, text: str) -> None:
        """Show ``text`` on the hint line."""
        self.hint.setText(text)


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


__all__ = ["MARGIN", "KeyframeEditor", "fitted_transform", "install_view"]
