"""The outline editor: drag, add and delete the points of a keyframe's outline.

*Outline* on the canvas toolbar (E) shows the selected keyframe's image large with its outline as a
**control polygon** of a few tens of points (:func:`shapes_core.outline_edit.control_points`: the curve
through them stays within about a pixel of the traced outline), not its thousands of vertices:

* drag a point to move it; Escape while dragging puts it back;
* double-click on the outline to add a point there;
* click a point to select it and press Delete (or right-click it) to delete it;
* *Reset outline* goes back to the traced outline.

Every change is one undoable edit and is saved in the project as the keyframe's ``edited_outline``, which
overrides extraction (threshold and smoothing no longer change the outline; batch renders the edited one);
the traced outline stays drawn dashed underneath for reference. Only the main part's outer boundary is
edited; holes and other parts keep their traced outlines.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QAction, QColor, QPainter, QPen, QTransform
from PySide6.QtWidgets import QLabel, QPushButton, QSizePolicy, QWidget

from shapes_core.errors import InvalidInputError
from shapes_core.outline_edit import (
    MIN_CONTROL_POINTS,
    control_points,
    curve_distance,
    insert_control,
    outline_from_controls,
)

from .document import Document
from .editor_views import KeyframeEditor, fitted_transform, install_view
from .qt_draw import OUTLINE_COLOUR, artwork_boundaries, outline_path, rgba_to_qimage

#: a press this close (screen pixels) to a control point grabs it; a double-click this close to the curve adds one
GRAB_PX = 9.0
HANDLE_PX = 4.0
HANDLE_COLOUR = QColor(255, 255, 255)
SELECTED_COLOUR = QColor(255, 170, 0)
TRACED_COLOUR = QColor(150, 150, 150)
START_HINT = "Drag a point to move it; double-click the outline to add one; select one and press Delete to delete it"


class OutlineCanvas(QWidget):
    """The keyframe's image with its outline and control points; the mouse edits them (module docstring)."""

    def __init__(self, editor: OutlineEditor):
        super().__init__()
        self.editor = editor
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(240, 200)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.selected: int | None = None
        self.dragging: np.ndarray | None = None  # the control points while a point is being dragged
        self.moved = False

    def transform(self) -> QTransform:
        """Image pixels to widget pixels: the image fitted into the widget with a margin."""
        item = self.editor.item()
        return fitted_transform(self, None if item is None else item.image)

    def to_image(self, pos: QPointF) -> np.ndarray:
        """A widget point in image pixels."""
        inverse, _ = self.transform().inverted()
        q = inverse.map(pos)
        return np.array([q.x(), q.y()])

    def to_screen(self, points: np.ndarray) -> np.ndarray:
        """Image points (K, 2) in widget pixels."""
        tr = self.transform()
        return points * [tr.m11(), tr.m22()] + [tr.dx(), tr.dy()]

    def point_at(self, pos: QPointF) -> int | None:
        """The control point within :data:`GRAB_PX` of ``pos`` (the nearest), or None."""
        controls = self.editor.controls()
        if controls is None:
            return None
        d = np.linalg.norm(self.to_screen(controls) - [pos.x(), pos.y()], axis=1)
        k = int(np.argmin(d))
        return k if d[k] <= GRAB_PX else None

    def mousePressEvent(self, event):  # noqa: D102, N802 - Qt API
        self.setFocus()
        k = self.point_at(event.position())
        if event.button() == Qt.MouseButton.RightButton and k is not None:
            self.selected = k
            self.editor.delete_point(k)
        elif event.button() == Qt.MouseButton.LeftButton:
            self.selected = k
            controls = self.editor.controls()
            if k is not None and controls is not None:
                self.dragging, self.moved = controls.copy(), False
        self.update()

    def mouseMoveEvent(self, event):  # noqa: D102, N802 - Qt API
        if self.dragging is not None and self.selected is not None:
            self.dragging[self.selected] = self.to_image(event.position())
            self.moved = True
            self.update()

    def mouseReleaseEvent(self, event):  # noqa: D102, N802 - Qt API
        if self.dragging is not None:
            controls, self.dragging = self.dragging, None
            if self.moved and self.selected is not None:
                self.editor.commit(controls, "Move outline point of", f"Point {self.selected + 1} moved")
            self.update()

    def mouseDoubleClickEvent(self, event):  # noqa: D102, N802 - Qt API
        controls = self.editor.controls()
        if controls is None or event.button() != Qt.MouseButton.LeftButton:
            return
        point = self.to_image(event.position())
        scale = self.transform().m11()
        if curve_distance(controls, point) * scale <= GRAB_PX:
            more, index = insert_control(controls, point)
            if self.editor.commit(more, "Add outline point to", f"Point {index + 1} added"):
                self.selected = index
        else:
            self.editor.say("Double-click on the outline itself to add a point there")
        self.update()

    def keyPressEvent(self, event):  # noqa: D102, N802 - Qt API
        key = event.key()
        if key == Qt.Key.Key_Escape and self.dragging is not None:
            self.dragging = None
            self.editor.say("Move cancelled")
            self.update()
        elif key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) and self.selected is not None:
            self.editor.delete_point(self.selected)
            self.update()
        else:
            super().keyPressEvent(event)

    def paintEvent(self, event):  # noqa: D102, N802 - Qt API
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), QColor(58, 60, 64))
        item = self.editor.item()
        if item is None or item.image is None or item.outline is None:
            p.setPen(QColor(220, 220, 220))
            p.drawText(QRectF(self.rect()), Qt.AlignmentFlag.AlignCenter, "Select an extracted keyframe")
            p.end()
            return
        tr = self.transform()
        p.save()
        p.setTransform(tr)
        p.drawImage(QPointF(0, 0), rgba_to_qimage(item.image))
        p.restore()
        p.setBrush(Qt.BrushStyle.NoBrush)
        if item.entry.edited_outline and item.traced is not None:  # the traced outline, for reference
            p.setPen(QPen(TRACED_COLOUR, 1.0, Qt.PenStyle.DashLine))
            p.drawPath(outline_path(item.traced[0], tr))
        controls = self.dragging if self.dragging is not None else self.editor.controls()
        main = self._main_outline(item, controls)
        p.setPen(QPen(OUTLINE_COLOUR, 2.0))
        others = artwork_boundaries(item.artwork)[1:] if item.artwork is not None else []
        for xy in [main, *others]:
            if xy is not None:
                p.drawPath(outline_path(xy, tr))
        if controls is not None:
            self._paint_handles(p, self.to_screen(controls))
        p.end()

    def _main_outline(self, item, controls: np.ndarray | None) -> np.ndarray:
        if self.dragging is None or controls is None:
            return item.outline
        try:
            return outline_from_controls(controls)
        except InvalidInputError:  # dragged onto its neighbour: the last outline until it moves on
            return item.outline

    def _paint_handles(self, p: QPainter, screen: np.ndarray) -> None:
        p.setPen(QPen(QColor(30, 30, 30), 1.0))
        for k, (x, y) in enumerate(screen):
            p.setBrush(SELECTED_COLOUR if k == self.selected else HANDLE_COLOUR)
            p.drawRect(QRectF(x - HANDLE_PX, y - HANDLE_PX, 2 * HANDLE_PX, 2 * HANDLE_PX))


class OutlineEditor(KeyframeEditor):
    """The *Reset outline* button, a hint line and the :class:`OutlineCanvas` of the selected keyframe.

    Parameters
    ----------
    doc : Document
    selected : callable
        ``selected()`` -> the uid of the keyframe whose outline is edited (the keyframe panel's selection).
    """

    canvas: OutlineCanvas

    def __init__(self, doc: Document, selected: Callable[[], int | None]):
        super().__init__(doc, selected)
        self._simplified: tuple[object, np.ndarray] | None = None  # (outline it was made of, control points)
        self.count = QLabel()
        self.reset_button = QPushButton("Reset outline")
        self.reset_button.setToolTip("Forget the edits: the keyframe's outline is traced from its image again")
        self.reset_button.clicked.connect(self.reset)
        self.lay_out([self.count, None, self.reset_button], OutlineCanvas(self))

    def controls(self) -> np.ndarray | None:
        """The keyframe's control points: its saved edit, else the traced outline simplified (kept until the
        outline changes); None without an extracted keyframe."""
        item = self.item()
        if item is None or item.outline is None:
            return None
        if item.entry.edited_outline:
            return np.array(item.entry.edited_outline, dtype=float)
        if self._simplified is None or self._simplified[0] is not item.outline:
            self._simplified = (item.outline, control_points(item.outline))
        return self._simplified[1]

    def refresh(self) -> None:
        """Point count, button and hint after a change of the keyframe or its outline (only while shown:
        simplifying an outline takes a few tens of milliseconds, and the editor refreshes when it is shown)."""
        if self.isHidden():  # another view of the window's stack is shown
            return
        item = self.item()
        controls = self.controls()
        edited = item is not None and bool(item.entry.edited_outline)
        self.reset_button.setEnabled(edited)
        if controls is None:
            self.count.setText("")
            self.say("Select an extracted keyframe to edit its outline")
        else:
            state = "edited by hand: extraction settings no longer change it" if edited else "as traced"
            self.count.setText(f"{len(controls)} points, {state}")
            if not self.hint.text() or "Select an extracted" in self.hint.text():
                self.say(START_HINT)
        if self.canvas.selected is not None and (controls is None or self.canvas.selected >= len(controls)):
            self.canvas.selected = None
        self.canvas.update()

    def commit(self, controls: np.ndarray, label: str, done: str) -> bool:
        """Save ``controls`` as the keyframe's edited outline (one undoable edit); False when refused."""
        item = self.item()
        if item is None:
            return False
        try:
            self.doc.set_outline_edit(item.uid, controls, label)
        except InvalidInputError as exc:
            self.say(f"Not changed: {exc}")
            return False
        self.say(done)
        return True

    def delete_point(self, k: int) -> None:
        """Delete control point ``k`` (at least :data:`~shapes_core.outline_edit.MIN_CONTROL_POINTS` stay)."""
        controls = self.controls()
        if controls is None:
            return
        if len(controls) <= MIN_CONTROL_POINTS:
            self.say(f"An outline keeps at least {MIN_CONTROL_POINTS} points")
            return
        if self.commit(np.delete(controls, k, axis=0), "Delete outline point of", f"Point {k + 1} deleted"):
            self.canvas.selected = None

    def reset(self) -> None:
        """Back to the traced outline."""
        item = self.item()
        if item is not None and item.entry.edited_outline:
            self.doc.set_outline_edit(item.uid, (), "Reset outline of")
            self.say("Outline reset: traced from the image again")


def install_outline_editor(window) -> QAction:
    """The outline editor in ``window``'s views, and its checkable *Outline* action (E) on the overlay bar,
    which shows it instead of the morph (the pin and stroke editors give way to it, and it to them)."""
    editor = OutlineEditor(window.doc, window.keyframe_panel.selected_uid)
    tip = "Drag, add and delete the points of the selected keyframe's outline"
    action = install_view(window, editor, "Outline", tip, "E", [window.pins_action, window.strokes_action])
    window.keyframe_panel.selectionChanged.connect(lambda _uid: editor.refresh())
    window.outline_editor = editor
    return action


__all__ = ["OutlineCanvas", "OutlineEditor", "install_outline_editor"]
