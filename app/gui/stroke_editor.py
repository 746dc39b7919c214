"""The stroke editor: paint include and exclude marks on a keyframe's image to fix its extraction.

*Strokes* on the canvas toolbar (S) shows the selected keyframe's image large, with its outline (every part
and hole) over it:

* drag with the left button to paint an **include** stroke (green: this belongs to the object);
* drag with the right button, or Shift and the left one, to paint an **exclude** stroke (red: it does not);
* Escape drops a stroke being painted; *Undo last stroke* and *Clear strokes* take them back (and Ctrl+Z).

Each finished stroke becomes part of the keyframe's extraction options (:mod:`shapes_core.strokes`: GrabCut
seeded by the threshold's mask and the strokes), so the keyframe is extracted again, the edit is undoable,
and the strokes are saved in the project file for ``shapemorph batch``. The strokes are in pixels of the
image as extracted: after a mirror, of the mirrored image, which is also what the editor shows.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QAction, QColor, QPainter, QPainterPath, QPen, QTransform
from PySide6.QtWidgets import QLabel, QPushButton, QSizePolicy, QSpinBox, QWidget

from .document import Document
from .editor_views import KeyframeEditor, fitted_transform, install_view
from .qt_draw import OUTLINE_COLOUR, artwork_boundaries, outline_path, rgba_to_qimage

INCLUDE_COLOUR = QColor(40, 200, 90, 150)
EXCLUDE_COLOUR = QColor(220, 50, 50, 150)
#: the brush radius a new editor starts with (image pixels)
DEFAULT_RADIUS = 8


class StrokeCanvas(QWidget):
    """The keyframe's image with its outline and strokes; mouse drags paint new strokes (module docstring)."""

    def __init__(self, editor: StrokeEditor):
        super().__init__()
        self.editor = editor
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(240, 200)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.painting: list[tuple[float, float]] | None = None  # the stroke being painted (image pixels)
        self.include = True

    def transform(self) -> QTransform:
        """Image pixels to widget pixels: the image fitted into the widget with a margin."""
        item = self.editor.item()
        return fitted_transform(self, None if item is None else item.image)

    def to_image(self, pos: QPointF) -> tuple[float, float]:
        """A widget point in image pixels."""
        inverse, _ = self.transform().inverted()
        q = inverse.map(pos)
        return float(q.x()), float(q.y())

    def mousePressEvent(self, event):  # noqa: D102, N802 - Qt API
        self.setFocus()
        if self.editor.item() is None:
            return
        shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        if event.button() == Qt.MouseButton.LeftButton:
            self.include = not shift
        elif event.button() == Qt.MouseButton.RightButton:
            self.include = False
        else:
            return
        self.painting = [self.to_image(event.position())]
        self.update()

    def mouseMoveEvent(self, event):  # noqa: D102, N802 - Qt API
        if self.painting is not None:
            point = self.to_image(event.position())
            if np.hypot(point[0] - self.painting[-1][0], point[1] - self.painting[-1][1]) >= 1.0:
                self.painting.append(point)
                self.update()

    def mouseReleaseEvent(self, event):  # noqa: D102, N802 - Qt API
        if self.painting is not None:
            points, self.painting = self.painting, None
            self.editor.add_stroke(self.include, points)
            self.update()

    def keyPressEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.key() == Qt.Key.Key_Escape and self.painting is not None:
            self.painting = None
            self.editor.say("Stroke dropped")
            self.update()
        else:
            super().keyPressEvent(event)

    def paintEvent(self, event):  # noqa: D102, N802 - Qt API
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), QColor(58, 60, 64))
        item = self.editor.item()
        if item is None or item.image is None:
            p.setPen(QColor(220, 220, 220))
            p.drawText(QRectF(self.rect()), Qt.AlignmentFlag.AlignCenter, "Select a keyframe with an image")
            p.end()
            return
        tr = self.transform()
        p.save()
        p.setTransform(tr)
        p.drawImage(QPointF(0, 0), rgba_to_qimage(item.image))
        p.restore()
        pen = QPen(OUTLINE_COLOUR, 2.0)
        p.setPen(pen)
        p.setBrush(Qt.BrushStyle.NoBrush)
        outlines = artwork_boundaries(item.artwork) if item.artwork is not None else [item.outline]
        for xy in outlines:
            if xy is not None:
                p.drawPath(outline_path(xy, tr))
        for stroke in item.entry.extraction.strokes:
            self._paint_stroke(p, tr, stroke.points, stroke.radius, stroke.include)
        if self.painting is not None:
            self._paint_stroke(p, tr, self.painting, self.editor.radius.value(), self.include)
        p.end()

    @staticmethod
    def _paint_stroke(p: QPainter, tr: QTransform, points, radius: float, include: bool) -> None:
        path = QPainterPath(QPointF(*points[0]))
        for x, y in points[1:]:
            path.lineTo(QPointF(x, y))
        pen = QPen(INCLUDE_COLOUR if include else EXCLUDE_COLOUR, 2 * radius * tr.m11())
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        p.setPen(pen)
        p.setBrush(Qt.BrushStyle.NoBrush)
        if len(points) > 1:
            p.drawPath(tr.map(path))
        else:  # a click without a drag: a dot of the brush's size
            p.drawPoint(tr.map(QPointF(*points[0])))


class StrokeEditor(KeyframeEditor):
    """The brush radius, the buttons, a hint line and the :class:`StrokeCanvas` of the selected keyframe.

    Parameters
    ----------
    doc : Document
    selected : callable
        ``selected()`` -> the uid of the keyframe whose strokes are edited (the keyframe panel's selection).
    """

    canvas: StrokeCanvas

    def __init__(self, doc: Document, selected: Callable[[], int | None]):
        super().__init__(doc, selected)
        self.radius = QSpinBox()
        self.radius.setRange(1, 100)
        self.radius.setValue(DEFAULT_RADIUS)
        self.radius.setSuffix(" px")
        self.radius.setToolTip("Brush radius, in pixels of the keyframe image")
        self.undo_button = QPushButton("Undo last stroke")
        self.undo_button.clicked.connect(self.drop_last)
        self.clear_button = QPushButton("Clear strokes")
        self.clear_button.clicked.connect(self.clear)
        self.lay_out([QLabel("Brush"), self.radius, None, self.undo_button, self.clear_button], StrokeCanvas(self))

    def refresh(self) -> None:
        """Buttons and hint after a change of the keyframe or its strokes."""
        item = self.item()
        strokes = () if item is None else item.entry.extraction.strokes
        self.undo_button.setEnabled(bool(strokes))
        self.clear_button.setEnabled(bool(strokes))
        if item is None:
            self.say("Select a keyframe to paint strokes on its image")
        elif not self.hint.text() or "Select a keyframe" in self.hint.text():
            self.say("Drag to mark what belongs to the object (green); right-drag or Shift-drag what does not (red)")
        self.canvas.update()

    def add_stroke(self, include: bool, points) -> None:
        """A finished stroke: added to the keyframe's extraction options (it is extracted again)."""
        from shapes_core.strokes import Stroke

        item = self.item()
        if item is None or not points:
            return
        stroke = Stroke(include, float(self.radius.value()), tuple(points))
        self.doc.set_extraction(item.uid, strokes=(*item.entry.extraction.strokes, stroke))
        kind = "include" if include else "exclude"
        self.say(f"{kind.capitalize()} stroke {len(item.entry.extraction.strokes)} added: extracting again…")

    def drop_last(self) -> None:
        """Take the last stroke back."""
        item = self.item()
        if item is not None and item.entry.extraction.strokes:
            self.doc.set_extraction(item.uid, strokes=item.entry.extraction.strokes[:-1])
            self.say("Last stroke taken back")

    def clear(self) -> None:
        """Remove every stroke of the keyframe."""
        item = self.item()
        if item is not None and item.entry.extraction.strokes:
            self.doc.set_extraction(item.uid, strokes=())
            self.say("Strokes cleared")


def install_stroke_editor(window) -> QAction:
    """The stroke editor in ``window``'s views, and its checkable *Strokes* action (S) on the overlay bar,
    which shows it instead of the morph (the pin editor gives way to it, and it to the pin editor)."""
    editor = StrokeEditor(window.doc, window.keyframe_panel.selected_uid)
    tip = "Paint include/exclude strokes on the selected keyframe's image to fix its outline"
    action = install_view(window, editor, "Strokes", tip, "S", [window.pins_action])
    window.stroke_editor = editor
    return action


__all__ = ["StrokeCanvas", "StrokeEditor", "install_stroke_editor"]
