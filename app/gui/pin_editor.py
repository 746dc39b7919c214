"""The pin editor: correspondence pins between two consecutive keyframes, placed with the mouse.

Keyframe A (left) and the next keyframe B (right) are drawn over their images, with the morph's in-between
of the two between them (:mod:`app.gui.pin_inbetween`: a frame the session has computed, nearest the middle
of the segment at first, another picked with the slider under it). When the morph is fitted through both,
their outlines are drawn as the correspondence band (coloured by sample index: equal colours are matched
points, in the in-between too, where the outline pins are shown where the morph takes them), so the effect of
every pin is seen after the refit.

* click on A's outline, then on B's: a pin (numbered, on both);
* click inside A's silhouette (away from the outline), then inside B's: an *interior pin* (a square, "i1"):
  the picture fill lands those two points of the pictures together in between (the outlines do not change);
* drag a pin's end along its outline (an interior pin's anywhere inside its silhouette) to move it;
* right-click a pin, or select it and press Delete, to remove it; Escape drops a half-placed pin;
* the wheel zooms about the pointer, a drag with the middle button (or the left one with Space or Alt held)
  pans, F or a double-click on the background fits again (:mod:`app.gui.pin_view`); the panels zoom together
  unless *Link views* is off.

A pin that would cross another (the matching cannot run backwards) is refused with a message, using
:func:`shapes_core.shape_space.pins.pins_problem`; the morph itself lives in ``shapes_core``: this widget only
edits :meth:`app.gui.document.Document.set_pins`, which is undoable.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from PySide6.QtCore import QEvent, QPointF, QRectF, Qt
from PySide6.QtGui import QAction, QColor, QCursor, QFont, QPainter, QPen, QTransform
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSlider,
    QStackedWidget,
    QToolBar,
    QVBoxLayout,
    QWidget,
)

from .document import Document
from .pin_inbetween import InBetween, InBetweenFrame, PinEditorListener, SessionListeners, hue_colour, paint_in_between
from .pin_view import (
    PANEL_COLOUR,
    PENDING_COLOUR,
    WHEEL_ZOOM,
    PinViews,
    paint_pin,
    paint_title,
    panel_rects,
)
from .qt_draw import OUTLINE_COLOUR, artwork_boundaries, hint_label, outline_path, rgba_to_qimage

#: a click within this many screen pixels of an outline snaps to it; of a pin's end, grabs that pin (at any zoom)
SNAP_PX = 10.0
GRAB_PX = 9.0
MARGIN = 14.0
#: the strip under the in-between panel that holds its slider
SLIDER_STRIP = 24.0
#: the side index of the in-between panel (0 is A, 1 is B)
BETWEEN = 2

Pin = tuple[tuple[float, float], tuple[float, float]]


def _snap(data: dict, point):
    """The nearest point of the side's outline, or of any of its parts and holes when it has artwork."""
    if data.get("artwork") is not None:
        from shapes_core.morphing.boundary_pins import snap_to_boundaries

        return snap_to_boundaries(data["artwork"], point)
    from shapes_core.shape_space.pins import snap_to_outline  # the shape space loads slowly: not at start

    return snap_to_outline(data["outline"], point)


class PinCanvas(QWidget):
    """Keyframe A on the left, B on the right, the in-between in the middle, with the pins (see the module
    docstring).

    ``editor`` is told about finished gestures: ``add(a, b)``, ``move_pin(index, pins)``, ``remove(index)``,
    ``say(text)``, ``choose_frame(k)`` (the slider); :attr:`space_tapped` is called for a tap of Space that
    did not pan.
    """

    def __init__(self, editor: PinEditor):
        super().__init__()
        self.editor = editor
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(240, 200)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMouseTracking(True)  # the snap preview follows the pointer
        self.sides: list[dict | None] = [None, None]  # per side: outline, image, band
        self.pins: list[Pin] = []
        self.inner: list[Pin] = []  # the interior pins
        self.pending: tuple[float, float] | None = None
        self.pending_kind = "pins"
        self.selected: int | None = None
        self.selected_kind = "pins"
        self._drag: tuple[int, int] | None = None  # (pin, side) being dragged
        self._drag_pins: list[Pin] | None = None
        #: the snap preview: ``(side, point)`` where a click would place a pin's end, or None
        self.hover: tuple[int, tuple[float, float]] | None = None
        #: the in-between panel's frame (None: no such panel), and whether the panel is shown
        self.between: InBetweenFrame | None = None
        self.show_between = True
        self.views = PinViews(3)
        self._pan: tuple[int, QPointF] | None = None  # (side, last position) of a pan drag
        self._space_down = self._space_panned = False
        self.space_tapped: Callable[[], None] = lambda: None
        self.slider = QSlider(Qt.Orientation.Horizontal, self)
        self.slider.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.slider.setToolTip("Which in-between of the segment from A to B the middle panel shows")
        self.slider.valueChanged.connect(lambda k: self.editor.choose_frame(k))
        self.slider.hide()

    # ------------------------------------------------------------------------------------------ geometry
    def panel_count(self) -> int:
        """2 (A and B), or 3 with the in-between."""
        return 3 if self.between is not None and self.show_between else 2

    def panel(self, side: int) -> QRectF:
        """The widget rectangle of side 0 (A), 1 (B) or :data:`BETWEEN` (the in-between)."""
        rects = panel_rects(self.width(), self.height(), self.panel_count(), MARGIN, SLIDER_STRIP)
        return rects[side] if side < len(rects) else QRectF()

    def fit_transform(self, side: int) -> QTransform:
        """Image pixels of that side's keyframe (frame pixels for the in-between) to widget coordinates: the
        image fitted into its panel, before the view's zoom and pan."""
        rect = self.panel(side)
        if side == BETWEEN:
            if self.between is None:
                return QTransform()
            box = QRectF(0, 0, *self.between.frame_size)
        else:
            data = self.sides[side]
            if data is None:
                return QTransform()
            if data["image"] is not None:
                h, w = data["image"].shape[:2]
                box = QRectF(0, 0, w, h)
            else:
                lo, hi = data["outline"].min(axis=0), data["outline"].max(axis=0)
                box = QRectF(lo[0], lo[1], max(hi[0] - lo[0], 1.0), max(hi[1] - lo[1], 1.0))
        scale = min(rect.width() / box.width(), rect.height() / box.height())
        tr = QTransform()
        tr.translate(rect.center().x(), rect.center().y())
        tr.scale(scale, scale)
        tr.translate(-box.center().x(), -box.center().y())
        return tr

    def transform(self, side: int) -> QTransform:
        """Image pixels of that side to widget coordinates: :meth:`fit_transform`, then the side's view."""
        return self.fit_transform(side) * self.views.of(side).transform(self.panel(side))

    def to_image(self, side: int, pos: QPointF) -> np.ndarray:
        """The image point of ``side`` under the widget point ``pos``: the inverse of :meth:`transform`."""
        inverse, _ = self.transform(side).inverted()
        p = inverse.map(pos)
        return np.array([p.x(), p.y()])

    def side_at(self, pos: QPointF) -> int:
        """The panel under ``pos`` (the nearest one over the margins)."""
        x, y = pos.x(), pos.y()
        gaps = []
        for r in (self.panel(k) for k in range(self.panel_count())):
            gaps.append(np.hypot(max(r.left() - x, 0.0, x - r.right()), max(r.top() - y, 0.0, y - r.bottom())))
        return int(np.argmin(gaps))

    def _screen_scale(self, side: int) -> float:
        return float(self.transform(side).m11())

    def listed(self, kind: str) -> list[Pin]:
        """The pins of ``kind``: ``"pins"`` (on the outlines) or ``"interior_pins"``."""
        return self.pins if kind == "pins" else self.inner

    def pin_at(self, side: int, pos: QPointF) -> tuple[str, int] | None:
        """``(kind, index)`` of the pin whose end on ``side`` is within :data:`GRAB_PX` of ``pos``."""
        if side == BETWEEN:
            return None
        tr, rect = self.transform(side), self.panel(side).adjusted(-2, -2, 2, 2)
        best, best_d = None, GRAB_PX
        for kind in ("pins", "interior_pins"):
            for k, pin in enumerate(self.listed(kind)):
                q = tr.map(QPointF(*pin[side]))
                d = float(np.hypot(q.x() - pos.x(), q.y() - pos.y()))
                if d <= best_d and rect.contains(q):  # not one hidden outside the panel by the zoom
                    best, best_d = (kind, k), d
        return best

    def inside(self, side: int, pos: QPointF) -> tuple[float, float] | None:
        """The image point under ``pos`` if it is inside that side's silhouette."""
        data = self.sides[side] if side != BETWEEN else None
        if data is None:
            return None
        from matplotlib.path import Path as MplPath

        x, y = self.to_image(side, pos)
        point = float(x), float(y)
        if not MplPath(data["outline"]).contains_point(point):
            return None
        return point

    def snapped(self, side: int, pos: QPointF) -> tuple[float, float] | None:
        """The nearest outline point on ``side`` if the click is within :data:`SNAP_PX` screen pixels of it."""
        data = self.sides[side] if side != BETWEEN else None
        if data is None:
            return None
        point, distance = _snap(data, self.to_image(side, pos))
        if distance * self._screen_scale(side) > SNAP_PX:
            return None
        return float(point[0]), float(point[1])

    # ------------------------------------------------------------------------------------------ view
    def fit(self) -> None:
        """Every panel fitted again (F, or a double-click on the background)."""
        self.views.fit()
        self._after_view_change()

    def zoom_by(self, factor: float, side: int, about: QPointF | None = None) -> None:
        """Zoom panel ``side`` (all of them when linked) by ``factor`` about the widget point ``about``
        (default the panel's centre): the image point under it stays where it is."""
        rect = self.panel(side)
        self.views.zoom(side, factor, rect.center() if about is None else about, rect)
        self._after_view_change()

    def _after_view_change(self) -> None:
        pos = self.mapFromGlobal(QCursor.pos()).toPointF()
        near = self.snapped(self.side_at(pos), pos) if self.rect().contains(pos.toPoint()) else None
        self.hover = None if near is None else (self.side_at(pos), near)
        self.update()

    def _starts_pan(self, event) -> bool:
        alt = bool(event.modifiers() & Qt.KeyboardModifier.AltModifier)
        left = event.button() == Qt.MouseButton.LeftButton
        return event.button() == Qt.MouseButton.MiddleButton or (left and (self._space_down or alt))

    def wheelEvent(self, event):  # noqa: D102, N802 - Qt API
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.setFocus()
            pos = event.position()
            self.zoom_by(WHEEL_ZOOM**steps, self.side_at(pos), pos)
        event.accept()

    # ------------------------------------------------------------------------------------------ gestures
    def mousePressEvent(self, event):  # noqa: D102, N802 - Qt API
        self.setFocus()
        pos = event.position()
        side = self.side_at(pos)
        if self._starts_pan(event):
            self._pan = (side, pos)
            self.setCursor(Qt.CursorShape.ClosedHandCursor)
            return
        if side == BETWEEN:
            if event.button() == Qt.MouseButton.LeftButton:
                self.editor.say("The middle panel shows where the morph takes the pins: place them on A and B")
            return
        hit = self.pin_at(side, pos)
        if event.button() == Qt.MouseButton.RightButton:
            if hit is not None:
                self.editor.remove(hit[1], hit[0])
            return
        if event.button() != Qt.MouseButton.LeftButton:
            return
        if hit is not None:
            kind, k = hit
            self.selected, self.selected_kind = k, kind
            self._drag, self._drag_pins = (k, side), list(self.listed(kind))
            self.update()
            return
        point, kind = self.snapped(side, pos), "pins"
        if point is None:
            point, kind = self.inside(side, pos), "interior_pins"
        if point is None:
            self.editor.say(
                "Click on an outline (closer to the line), or inside a silhouette for an interior pin; "
                "double-click the background to fit"
            )
            return
        self._place(side, point, kind)
        self.update()

    def mouseDoubleClickEvent(self, event):  # noqa: D102, N802 - Qt API
        pos = event.position()
        side = self.side_at(pos)
        background = side == BETWEEN or (
            self.pin_at(side, pos) is None and self.snapped(side, pos) is None and self.inside(side, pos) is None
        )
        if event.button() == Qt.MouseButton.LeftButton and not self._starts_pan(event) and background:
            self.fit()
        else:
            self.mousePressEvent(event)

    def _place(self, side: int, point: tuple[float, float], kind: str) -> None:
        where = "outline" if kind == "pins" else "silhouette (an interior pin)"
        if side == 0:
            self.pending, self.pending_kind = point, kind
            self.editor.say(f"Now click the matching point on the right keyframe's {where} (Escape cancels)")
        elif self.pending is None:
            self.editor.say("Click on the left keyframe first, then on the partner on the right")
        elif kind != self.pending_kind:
            first = "on the outline" if self.pending_kind == "pins" else "inside the silhouette"
            self.editor.say(f"The left end is {first}: click {first} on the right too")
        else:
            a, self.pending = self.pending, None
            self.editor.add(a, point, kind)

    def mouseMoveEvent(self, event):  # noqa: D102, N802 - Qt API
        if self._pan is not None:
            side, last = self._pan
            delta = event.position() - last
            self.views.pan(side, delta.x(), delta.y())
            self._pan, self._space_panned = (side, event.position()), True
            self.update()
            return
        if self._drag is None or self._drag_pins is None:
            side = self.side_at(event.position())
            near = self.snapped(side, event.position())
            hover = None if near is None else (side, near)
            if hover != self.hover:
                self.hover = hover
                self.update()
            return
        k, side = self._drag
        data = self.sides[side]
        if data is None:
            return
        if self.selected_kind == "pins":
            point, _ = _snap(data, self.to_image(side, event.position()))
        else:
            point = self.to_image(side, event.position())
        ends = list(self._drag_pins[k])
        ends[side] = (float(point[0]), float(point[1]))
        self._drag_pins[k] = (ends[0], ends[1])
        self.update()

    def mouseReleaseEvent(self, event):  # noqa: D102, N802 - Qt API
        if self._pan is not None:
            self._pan = None
            self._pan_cursor()
            return
        if self._drag is not None and self._drag_pins is not None:
            if self._drag_pins != self.listed(self.selected_kind):
                self.editor.move_pin(self._drag[0], self._drag_pins, self.selected_kind)
        self._drag = self._drag_pins = None
        self.update()

    def _pan_cursor(self) -> None:
        if self._space_down:
            self.setCursor(Qt.CursorShape.OpenHandCursor)
        else:
            self.unsetCursor()

    def event(self, e):  # noqa: D102 - Qt API
        if e.type() == QEvent.Type.ShortcutOverride and self._claims(e):
            e.accept()
            return True
        if e.type() == QEvent.Type.NativeGesture and e.gestureType() == Qt.NativeGestureType.ZoomNativeGesture:
            self.zoom_by(1.0 + e.value(), self.side_at(e.position()), e.position())  # a trackpad's pinch
            return True
        return super().event(e)

    def _claims(self, e) -> bool:
        """Whether the key of ``e`` acts here rather than as the window's shortcut: Delete and Escape on the
        pins (Delete removes a keyframe), F (fit), Space (pan; a tap still plays), Ctrl++ and Ctrl+- (zoom)."""
        key, mods = e.key(), e.modifiers()
        if key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace, Qt.Key.Key_Escape):
            return self.selected is not None or self.pending is not None
        if key in (Qt.Key.Key_F, Qt.Key.Key_Space) and not mods:
            return True
        ctrl = bool(mods & Qt.KeyboardModifier.ControlModifier)
        return ctrl and key in (Qt.Key.Key_Plus, Qt.Key.Key_Equal, Qt.Key.Key_Minus)

    def keyPressEvent(self, event):  # noqa: D102, N802 - Qt API
        key = event.key()
        if key == Qt.Key.Key_Escape and self.pending is not None:
            self.pending = None
            self.editor.say("Pin cancelled")
            self.update()
        elif key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) and self.selected is not None:
            self.editor.remove(self.selected, self.selected_kind)
        elif key == Qt.Key.Key_F and not event.modifiers():
            self.fit()
        elif key == Qt.Key.Key_Space and not event.modifiers():
            if not event.isAutoRepeat():
                self._space_down, self._space_panned = True, False
                self._pan_cursor()
        elif key in (Qt.Key.Key_Plus, Qt.Key.Key_Equal, Qt.Key.Key_Minus):
            pos = self.mapFromGlobal(QCursor.pos()).toPointF()
            self.zoom_by(0.8 if key == Qt.Key.Key_Minus else 1.25, self.side_at(pos))
        else:
            super().keyPressEvent(event)

    def keyReleaseEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat() and self._space_down:
            self._space_down = False
            self._pan_cursor()
            if not self._space_panned:
                self.space_tapped()
            return
        super().keyReleaseEvent(event)

    def focusOutEvent(self, event):  # noqa: D102, N802 - Qt API
        self._space_down = False  # its release goes elsewhere now: a left drag must not go on panning
        self._pan_cursor()
        super().focusOutEvent(event)

    def resizeEvent(self, event):  # noqa: D102, N802 - Qt API
        super().resizeEvent(event)
        self.place_slider()

    def place_slider(self) -> None:
        """The slider in the strip under the in-between panel; shown when there are frames to pick from."""
        shown = self.panel_count() == 3 and self.between is not None and len(self.between.choices) > 1
        if shown:
            rect = self.panel(BETWEEN)
            self.slider.setGeometry(int(rect.left()), int(rect.bottom() + 4), int(rect.width()), int(SLIDER_STRIP - 4))
        self.slider.setVisible(shown)

    # ------------------------------------------------------------------------------------------ drawing
    def paintEvent(self, event):  # noqa: D102, N802 - Qt API
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), QColor(226, 226, 226))
        dragging = self._drag_pins is not None
        pins = self._drag_pins if dragging and self.selected_kind == "pins" else self.pins
        inner = self._drag_pins if dragging and self.selected_kind == "interior_pins" else self.inner
        for side in range(self.panel_count()):
            rect = self.panel(side)
            p.save()
            p.fillRect(rect, PANEL_COLOUR)
            p.setClipRect(rect)  # a zoomed picture stays in its panel
            if side == BETWEEN:
                self._paint_between(p)
            else:
                self._paint_side(p, side, pins or [], inner or [])
            p.restore()
            p.setPen(QPen(QColor(180, 180, 180), 1))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawRect(rect)
        p.end()

    def _paint_between(self, p: QPainter) -> None:
        shown = self.between
        assert shown is not None  # the panel is only there with a frame to show
        rect = self.panel(BETWEEN)
        bold = QFont(p.font())
        bold.setBold(True)
        p.setFont(bold)
        paint_in_between(  # its pins hollow: they are where the morph takes them, not handles
            p, rect, self.transform(BETWEEN), shown, lambda p, q, label: paint_pin(p, q, label, hollow=True)
        )
        titles = ["In-between"]
        if shown.frame is not None and shown.choices:
            where = f"{100 * shown.fraction:.0f} % · frame {shown.frame + 1}"
            titles = [f"In-between {where}", where, f"{100 * shown.fraction:.0f} %"]
        paint_title(p, rect, titles, self.views.of(BETWEEN).zoom)

    def _paint_side(self, p: QPainter, side: int, pins: list[Pin], inner: list[Pin]) -> None:
        data = self.sides[side]
        rect = self.panel(side)
        if data is None:
            p.setPen(QColor(90, 90, 90))
            p.drawText(rect, Qt.AlignmentFlag.AlignCenter, "No outline yet")
            return
        tr = self.transform(side)
        p.save()
        p.setTransform(tr, True)
        if data["image"] is not None:
            p.setOpacity(0.35)
            p.drawImage(QPointF(0, 0), rgba_to_qimage(data["image"]))
            p.setOpacity(1.0)
        p.restore()
        colours = data.get("colours")
        if colours is not None:  # the outline itself, each piece coloured by the sample it is matched at
            pts = [tr.map(QPointF(x, y)) for x, y in data["outline"]]
            for i, colour in enumerate(colours):
                pen = QPen(colour, 4.0)
                pen.setCapStyle(Qt.PenCapStyle.FlatCap)
                p.setPen(pen)
                p.drawLine(pts[i], pts[(i + 1) % len(pts)])
        else:
            p.setPen(QPen(OUTLINE_COLOUR, 2.0))
            p.drawPath(outline_path(data["outline"], tr))
        if data.get("artwork") is not None:  # the other parts and the holes, where pins may go too
            p.setPen(QPen(OUTLINE_COLOUR, 1.5, Qt.PenStyle.DashLine))
            for xy in artwork_boundaries(data["artwork"])[1:]:
                p.drawPath(outline_path(xy, tr))
        font = QFont(p.font())
        font.setBold(True)
        p.setFont(font)
        for k, pin in enumerate(pins):
            paint_pin(p, tr.map(QPointF(*pin[side])), str(k + 1), self._is_selected("pins", k))
        for k, pin in enumerate(inner):
            q = tr.map(QPointF(*pin[side]))
            paint_pin(p, q, f"i{k + 1}", self._is_selected("interior_pins", k), square=True)
        if self.hover is not None and self.hover[0] == side:  # where a click would put the pin's end
            p.setPen(QPen(PENDING_COLOUR, 1.5, Qt.PenStyle.DotLine))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawEllipse(tr.map(QPointF(*self.hover[1])), 6.0, 6.0)
        if side == 0 and self.pending is not None:
            q = tr.map(QPointF(*self.pending))
            p.setPen(QPen(PENDING_COLOUR, 2.5))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawEllipse(q, 8.0, 8.0)
        paint_title(p, rect, data["title"], self.views.of(side).zoom)

    def _is_selected(self, kind: str, k: int) -> bool:
        return self.selected == k and self.selected_kind == kind


class PinEditor(QWidget):
    """The pair chooser, the view buttons, a hint line and the :class:`PinCanvas`, editing one pair's pins in
    ``doc``.

    Parameters
    ----------
    doc : Document
    correspondence : callable
        ``correspondence(uid_a, uid_b)`` -> the two keyframes' sampled outlines as the fitted morph matches
        them (``(curve_a, curve_b)``, arrays of shape (N, 2)), or None when no fitted morph has that pair.
    notice : callable
        ``notice(text)``: a refusal, also shown in the status bar.
    session : Session, optional
        Whose frames the in-between panel shows (:class:`~app.gui.pin_inbetween.InBetween`); without it the
        editor shows A and B only. The session's listener must tell :meth:`refresh` and
        :meth:`frames_changed` (:func:`with_pin_editor`).
    """

    def __init__(self, doc: Document, correspondence: Callable, notice: Callable[[str], None], session=None):
        super().__init__()
        self.doc, self.correspondence, self.notice = doc, correspondence, notice
        self.between = InBetween(session) if session is not None else None
        self.canvas = PinCanvas(self)
        self.pair = QComboBox()
        self.pair.setToolTip("The two consecutive keyframes whose matching the pins steer")
        self.pair.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.pair.setMinimumContentsLength(6)
        self.pair.currentIndexChanged.connect(lambda _: self.refresh())
        self.clear_button = QPushButton("Clear pins")
        self.clear_button.clicked.connect(self.clear)
        # the view's switches: a tool bar, whose buttons go into its » menu when the editor is narrow
        self.view_bar = QToolBar()
        self.view_bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        self.view_bar.setContentsMargins(0, 0, 0, 0)
        self.view_bar.setStyleSheet("QToolBar { border: none; padding: 0px; }")
        self.between_action = _action(self, "In-between", "Show the morph's in-between of A and B in the middle")
        self.between_action.setChecked(self.between is not None)
        self.between_action.setVisible(self.between is not None)
        self.between_action.toggled.connect(self._show_between)
        self.link_action = _action(self, "Link views", "Zoom and pan all the panels together (off: each on its own)")
        self.link_action.setChecked(True)
        self.link_action.toggled.connect(lambda on: self.canvas.views.set_linked(on))
        self.fit_action = _action(self, "Fit", "Fit every panel again (F, or double-click the background)", False)
        self.fit_action.triggered.connect(lambda: self.canvas.fit())
        for action in (self.between_action, self.link_action, self.fit_action):
            self.view_bar.addAction(action)
        self.hint = hint_label()
        bar = QHBoxLayout()
        bar.setContentsMargins(6, 4, 6, 0)
        bar.addWidget(QLabel("Pins between"))
        bar.addWidget(self.pair, 1)
        bar.addWidget(self.clear_button)
        bar.addWidget(self.view_bar)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(bar)
        layout.addWidget(self.hint)
        layout.addWidget(self.canvas, 1)
        doc.subscribe(self._on_doc)
        self.refresh()

    # ------------------------------------------------------------------------------------------ in-between
    def frames_changed(self) -> None:
        """The session's morph or frames changed: show the in-between frame of the pair (from its frames).
        Nothing while the window shows another view (the window calls it again when it shows the editor)."""
        if self.between is None or self._behind():
            return
        uid = self.uid()
        b = self.doc.next_item(uid) if uid is not None else None
        shown = self.between.lookup(uid, b.uid, self.canvas.pins) if uid is not None and b is not None else None
        canvas = self.canvas
        before = canvas.between
        canvas.between = shown if shown is not None else InBetweenFrame()
        slider = canvas.slider
        slider.blockSignals(True)
        slider.setRange(0, max(len(canvas.between.choices) - 1, 0))
        if canvas.between.frame in canvas.between.choices:
            slider.setValue(canvas.between.choices.index(canvas.between.frame))
        slider.blockSignals(False)
        canvas.place_slider()
        if before is None or _differs(before, canvas.between):
            canvas.update()

    def _behind(self) -> bool:
        """Whether the window's views show another one than this editor (frames then need no lookup)."""
        stack = self.parentWidget()
        return isinstance(stack, QStackedWidget) and stack.currentWidget() is not self

    def choose_frame(self, k: int) -> None:
        """Show the ``k``-th of the segment's frames in the in-between panel (the slider)."""
        uid, shown = self.uid(), self.canvas.between
        b = self.doc.next_item(uid) if uid is not None else None
        if self.between is None or shown is None or b is None or uid is None or not 0 <= k < len(shown.choices):
            return
        self.between.choose(uid, b.uid, shown.choices[k])
        self.frames_changed()

    def _show_between(self, on: bool) -> None:
        self.canvas.show_between = bool(on)
        self.canvas.place_slider()
        self.canvas.update()

    # ------------------------------------------------------------------------------------------ state
    def uid(self) -> int | None:
        """Keyframe A of the pair being edited."""
        uid = self.pair.currentData()
        return None if uid is None else int(uid)

    def set_pair(self, uid: int | None) -> None:
        """Edit the pins from keyframe ``uid`` to the next (the last keyframe: the pair before it)."""
        if uid is None:
            return
        index = self.pair.findData(uid)
        if index < 0 and self.doc.keyframes and self.doc.keyframes[-1].uid == uid and len(self.doc.keyframes) > 1:
            index = self.pair.findData(self.doc.keyframes[-2].uid)
        if index >= 0:
            self.pair.setCurrentIndex(index)

    def _on_doc(self, event, **data):
        if event in ("keyframes", "extracted", "pins", "interior_pins", "keyframe"):
            self.refresh()

    def refresh(self) -> None:
        """Rebuild the pair list and the canvas from the document (and the fitted morph)."""
        keep = self.uid()
        ks = self.doc.keyframes
        self.pair.blockSignals(True)
        self.pair.clear()
        for i, (first, second) in enumerate(zip(ks, ks[1:])):
            self.pair.addItem(f"{i + 1} {first.name}  →  {i + 2} {second.name}", first.uid)
        index = self.pair.findData(keep) if keep is not None else -1
        self.pair.setCurrentIndex(max(index, 0) if self.pair.count() else -1)
        self.pair.blockSignals(False)
        uid = self.uid()
        canvas = self.canvas
        if uid is None:
            canvas.sides, canvas.pins = [None, None], []
            self.say(NEED_TWO)
        else:
            a, b = self.doc.item(uid), self.doc.next_item(uid)
            matched = self.correspondence(a.uid, b.uid) if b is not None else None
            parts = not self.doc.settings.main_part_only  # pins may go on every part and hole
            canvas.sides = [self._side(a, "A", matched, 0, parts), self._side(b, "B", matched, 1, parts)]
            changed = list(a.entry.pins) != canvas.pins or list(a.entry.interior_pins) != canvas.inner
            if changed:
                canvas.selected = None
            canvas.pins, canvas.inner = list(a.entry.pins), list(a.entry.interior_pins)
            self.clear_button.setEnabled(bool(canvas.pins or canvas.inner))
            # an undo, another pair or keyframes that arrived make the last message stale (an edit made
            # here says its own afterwards)
            if changed or keep != uid or NEED_TWO in self.hint.text() or not self.hint.text():
                self.say(START_HINT)
        self.frames_changed()
        canvas.update()

    @staticmethod
    def _side(item, letter, matched, index, parts: bool = True) -> dict | None:
        if item is None or item.outline is None:
            return None
        band = None if matched is None else matched[index]
        artwork = item.artwork if parts and item.artwork is not None and _several(item.artwork) else None
        title = f"{letter}: {item.name}"
        colours = None if band is None else band_colours(item.outline, band)
        return {
            "outline": item.outline,
            "image": item.image,
            "band": band,
            "colours": colours,
            "title": title,
            "artwork": artwork,
        }

    def say(self, text: str, refused: bool = False) -> None:
        colour = "#b41e1e" if refused else "#444444"
        self.hint.setText(f"<span style='color:{colour}'>{text}</span>")

    # ------------------------------------------------------------------------------------------ edits
    def _outlines(self):
        uid = self.uid()
        a = self.doc.item(uid) if uid is not None else None
        b = self.doc.next_item(uid) if uid is not None else None
        if a is None or b is None or a.outline is None or b.outline is None:
            return None
        return a.outline, b.outline

    def _artworks(self):
        """The two keyframes' artwork when the morph keeps their parts and holes, else None."""
        uid = self.uid()
        a = self.doc.item(uid) if uid is not None else None
        b = self.doc.next_item(uid) if uid is not None else None
        if a is None or b is None or a.artwork is None or b.artwork is None or self.doc.settings.main_part_only:
            return None
        return (a.artwork, b.artwork) if _several(a.artwork) or _several(b.artwork) else None

    def _apply(self, pins: list[Pin], label: str, kind: str = "pins") -> bool:
        outlines = self._outlines()
        uid = self.uid()
        if outlines is None or uid is None:
            return False
        artworks = self._artworks()
        if kind == "pins" and artworks is not None:  # pins on any part or hole, one pair of boundaries each
            from shapes_core.morphing.boundary_pins import artwork_pins_problem

            problem = artwork_pins_problem(artworks[0], artworks[1], np.array(pins, float).reshape(-1, 2, 2))
        elif kind == "pins":
            from shapes_core.shape_space.pins import pins_problem  # the shape space loads slowly: not at start

            problem = pins_problem(outlines[0], outlines[1], np.array(pins, float).reshape(-1, 2, 2))
        else:
            problem = _outside(outlines, pins)
        if problem:
            message = f"Pin refused: {problem}"
            self.say(message, refused=True)
            self.notice(message)
            self.canvas.update()
            return False
        self.doc.set_pins(uid, pins, label, kind)
        return True

    def add(self, a, b, kind: str = "pins") -> None:
        """A new pin from ``a`` on A to ``b`` on B (image pixels): on the outlines, or inside the silhouettes
        (``kind="interior_pins"``)."""
        pins = [*self.canvas.listed(kind), (tuple(a), tuple(b))]
        name = _pin_name(kind, len(pins) - 1)
        if self._apply(pins, f"Add {name}", kind):
            self.canvas.selected, self.canvas.selected_kind = len(pins) - 1, kind
            then = "the morph is aligned through it" if kind == "pins" else "the picture fill lands them together"
            self.say(f"{name[0].upper()}{name[1:]} placed; {then}")

    def move_pin(self, index: int, pins: list[Pin], kind: str = "pins") -> None:
        """Pin ``index`` dragged: ``pins`` is the whole new list of that kind."""
        name = _pin_name(kind, index)
        if self._apply(pins, f"Move {name}", kind):
            self.say(f"{name[0].upper()}{name[1:]} moved")

    def remove(self, index: int, kind: str = "pins") -> None:
        """Remove pin ``index`` of ``kind`` (the others are renumbered)."""
        pins = [p for k, p in enumerate(self.canvas.listed(kind)) if k != index]
        self.canvas.selected = None
        name = _pin_name(kind, index)
        if self._apply(pins, f"Remove {name}", kind):
            self.say(f"{name[0].upper()}{name[1:]} removed")

    def clear(self) -> None:
        """Remove every pin of the pair (on the outlines and inside)."""
        cleared = False
        if self.canvas.inner:
            cleared = self._apply([], "Clear interior pins", "interior_pins")
        if self.canvas.pins:
            cleared = self._apply([], "Clear pins") or cleared
        if cleared:
            self.say("Pins cleared")


#: the pin editor's hints: without a pair of keyframes, and what to do first
NEED_TWO = "Pins need two keyframes"
START_HINT = "Click a point on the left outline, then its partner on the right"


def band_colours(outline: np.ndarray, samples: np.ndarray) -> list:
    """A colour for every edge of the dense ``outline``: the hue of the position along the matched
    ``samples`` (N, 2) nearest to it, so the band follows every detail of the outline (an antler the N
    samples step over), coloured as the correspondence of those samples.

    The position is counted in samples (``k + w`` between samples k and k + 1, hue ``(k + w) / N``), not in
    arc length: sample k of every keyframe gets the same hue however the matching spaced them, and so does the
    in-between's point at morph parameter k (:mod:`app.gui.pin_inbetween`)."""
    return [hue_colour(f) for f in sample_positions(np.asarray(samples, float), np.asarray(outline, float))]


def sample_positions(samples: np.ndarray, points: np.ndarray) -> np.ndarray:
    """For each of ``points`` (P, 2), the nearest point of the closed polygon ``samples`` (N, 2) as a fraction
    of the way round it counted in samples: ``(k + w) / N`` on the edge from sample k to k + 1."""
    n = len(samples)
    edge = np.roll(samples, -1, axis=0) - samples
    length_sq = np.maximum(np.einsum("nk,nk->n", edge, edge), 1e-300)
    rel = points[:, None, :] - samples[None]  # (P, N, 2)
    w = np.clip(np.einsum("pnk,nk->pn", rel, edge) / length_sq, 0.0, 1.0)
    gap = np.linalg.norm(rel - w[..., None] * edge[None], axis=2)
    best = np.argmin(gap, axis=1)
    return np.mod((best + w[np.arange(len(points)), best]) / n, 1.0)


def _action(parent: QWidget, text: str, tip: str, checkable: bool = True) -> QAction:
    action = QAction(text, parent)
    action.setToolTip(tip)
    action.setCheckable(checkable)
    return action


def _differs(a: InBetweenFrame, b: InBetweenFrame) -> bool:
    """Whether the in-between panel must be drawn again to show ``b`` instead of ``a``."""
    same_outline = a.outline is b.outline or (
        a.outline is not None and b.outline is not None and np.array_equal(a.outline, b.outline)
    )
    return not same_outline or (a.message, a.frame, a.pins, a.choices) != (b.message, b.frame, b.pins, b.choices)


def _several(artwork) -> bool:
    """Whether an artwork has more than one outline (a second part or a hole)."""
    return len(artwork.parts) > 1 or artwork.n_holes > 0


def _pin_name(kind: str, index: int) -> str:
    return f"pin {index + 1}" if kind == "pins" else f"interior pin {index + 1}"


def _outside(outlines, pins: list[Pin]) -> str | None:
    """Why interior ``pins`` cannot be: an end outside its keyframe's silhouette (None when all are inside)."""
    from matplotlib.path import Path as MplPath

    for side, letter in ((0, "A"), (1, "B")):
        path = MplPath(outlines[side])
        for k, pin in enumerate(pins):
            if not path.contains_point(pin[side]):
                return f"interior pin {k + 1} is outside {letter}'s silhouette"
    return None


def pin_editor_for(window) -> PinEditor:
    """The pin editor of the main ``window``: its document, the correspondence and frames of its session's
    morph, refusals in the status bar; a tap of Space over it plays and pauses, as over the canvas."""
    editor = PinEditor(
        window.doc,
        window.session.matched_pair,
        lambda text: window.statusBar().showMessage(text, 8000),
        session=window.session,
    )
    editor.canvas.space_tapped = window.toggle_play
    return editor


def with_pin_editor(view, editor: PinEditor) -> SessionListeners:
    """The session listener that tells ``view`` (the window's :class:`~app.gui.session_view.SessionView`)
    and then ``editor`` about the morph and its frames: the editor learns of a new morph (the correspondence
    band) and of each new frame (the in-between) when the canvas does."""
    return SessionListeners(view, PinEditorListener(editor))
