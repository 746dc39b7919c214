"""The pin editor: correspondence pins between two consecutive keyframes, placed with the mouse.

Keyframe A (left) and the next keyframe B (right) are drawn side by side over their images. When the morph
is fitted through both, their outlines are drawn as the correspondence band (coloured by sample index: equal
colours are matched points), so the effect of every pin is seen after the refit.

* click on A's outline, then on B's: a pin (numbered, on both);
* click inside A's silhouette (away from the outline), then inside B's: an *interior pin* (a square, "i1"):
  the picture fill lands those two points of the pictures together in between (the outlines do not change);
* drag a pin's end along its outline (an interior pin's anywhere inside its silhouette) to move it;
* right-click a pin, or select it and press Delete, to remove it; Escape drops a half-placed pin.

A pin that would cross another (the matching cannot run backwards) is refused with a message, using
:func:`shapes_core.shape_space.pins.pins_problem`; the morph itself lives in ``shapes_core``: this widget only
edits :meth:`app.gui.document.Document.set_pins`, which is undoable.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from PySide6.QtCore import QEvent, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QPainter, QPen, QTransform
from PySide6.QtWidgets import QComboBox, QHBoxLayout, QLabel, QPushButton, QSizePolicy, QVBoxLayout, QWidget

from .document import Document
from .qt_draw import OUTLINE_COLOUR, artwork_boundaries, hint_label, outline_path, rgba_to_qimage

#: a click within this many screen pixels of an outline snaps to it; of a pin's end, grabs that pin
SNAP_PX = 10.0
GRAB_PX = 9.0
PIN_COLOUR = QColor(20, 20, 20)
SELECTED_COLOUR = QColor(255, 200, 0)
PENDING_COLOUR = QColor(0, 150, 255)
MARGIN = 14.0

Pin = tuple[tuple[float, float], tuple[float, float]]


def _snap(data: dict, point):
    """The nearest point of the side's outline, or of any of its parts and holes when it has artwork."""
    if data.get("artwork") is not None:
        from shapes_core.morphing.boundary_pins import snap_to_boundaries

        return snap_to_boundaries(data["artwork"], point)
    from shapes_core.shape_space.pins import snap_to_outline  # the shape space loads slowly: not at start

    return snap_to_outline(data["outline"], point)


class PinCanvas(QWidget):
    """Keyframe A on the left, B on the right, with the pins between them (see the module docstring).

    ``editor`` is told about finished gestures: ``add(a, b)``, ``move_pin(index, pins)``, ``remove(index)``,
    ``say(text)``.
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

    # ------------------------------------------------------------------------------------------ geometry
    def panel(self, side: int) -> QRectF:
        """The widget rectangle of side 0 (A) or 1 (B)."""
        half = self.width() / 2.0
        return QRectF(side * half + MARGIN, MARGIN, half - 2 * MARGIN, self.height() - 2 * MARGIN)

    def transform(self, side: int) -> QTransform:
        """Image pixels of that side's keyframe to widget coordinates (the image fitted into its panel)."""
        data = self.sides[side]
        rect = self.panel(side)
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

    def to_image(self, side: int, pos: QPointF) -> np.ndarray:
        inverse, _ = self.transform(side).inverted()
        p = inverse.map(pos)
        return np.array([p.x(), p.y()])

    def side_at(self, pos: QPointF) -> int:
        return 0 if pos.x() < self.width() / 2.0 else 1

    def _screen_scale(self, side: int) -> float:
        return float(self.transform(side).m11())

    def listed(self, kind: str) -> list[Pin]:
        """The pins of ``kind``: ``"pins"`` (on the outlines) or ``"interior_pins"``."""
        return self.pins if kind == "pins" else self.inner

    def pin_at(self, side: int, pos: QPointF) -> tuple[str, int] | None:
        """``(kind, index)`` of the pin whose end on ``side`` is within :data:`GRAB_PX` of ``pos``."""
        tr = self.transform(side)
        best, best_d = None, GRAB_PX
        for kind in ("pins", "interior_pins"):
            for k, pin in enumerate(self.listed(kind)):
                q = tr.map(QPointF(*pin[side]))
                d = float(np.hypot(q.x() - pos.x(), q.y() - pos.y()))
                if d <= best_d:
                    best, best_d = (kind, k), d
        return best

    def inside(self, side: int, pos: QPointF) -> tuple[float, float] | None:
        """The image point under ``pos`` if it is inside that side's silhouette."""
        data = self.sides[side]
        if data is None:
            return None
        from matplotlib.path import Path as MplPath

        x, y = self.to_image(side, pos)
        point = float(x), float(y)
        if not MplPath(data["outline"]).contains_point(point):
            return None
        return point

    def snapped(self, side: int, pos: QPointF) -> tuple[float, float] | None:
        """The nearest outline point on ``side`` if the click is within :data:`SNAP_PX` of it."""
        data = self.sides[side]
        if data is None:
            return None
        point, distance = _snap(data, self.to_image(side, pos))
        if distance * self._screen_scale(side) > SNAP_PX:
            return None
        return float(point[0]), float(point[1])

    # ------------------------------------------------------------------------------------------ gestures
    def mousePressEvent(self, event):  # noqa: D102, N802 - Qt API
        self.setFocus()
        pos = event.position()
        side = self.side_at(pos)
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
            self.editor.say("Click on an outline (closer to the line), or inside a silhouette for an interior pin")
            return
        self._place(side, point, kind)
        self.update()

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
        if self._drag is not None and self._drag_pins is not None:
            if self._drag_pins != self.listed(self.selected_kind):
                self.editor.move_pin(self._drag[0], self._drag_pins, self.selected_kind)
        self._drag = self._drag_pins = None
        self.update()

    def event(self, e):  # noqa: D102 - Qt API
        # Delete and Escape act on the pins here, not as the window's shortcuts (Delete removes a keyframe)
        keys = (Qt.Key.Key_Delete, Qt.Key.Key_Backspace, Qt.Key.Key_Escape)
        if e.type() == QEvent.Type.ShortcutOverride and e.key() in keys:
            if self.selected is not None or self.pending is not None:
                e.accept()
                return True
        return super().event(e)

    def keyPressEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.key() == Qt.Key.Key_Escape and self.pending is not None:
            self.pending = None
            self.editor.say("Pin cancelled")
            self.update()
        elif event.key() in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) and self.selected is not None:
            self.editor.remove(self.selected, self.selected_kind)
        else:
            super().keyPressEvent(event)

    # ------------------------------------------------------------------------------------------ drawing
    def paintEvent(self, event):  # noqa: D102, N802 - Qt API
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), QColor(238, 238, 238))
        dragging = self._drag_pins is not None
        pins = self._drag_pins if dragging and self.selected_kind == "pins" else self.pins
        inner = self._drag_pins if dragging and self.selected_kind == "interior_pins" else self.inner
        for side in (0, 1):
            self._paint_side(p, side, pins or [], inner or [])
        p.setPen(QPen(QColor(170, 170, 170), 1))
        p.drawLine(QPointF(self.width() / 2.0, MARGIN), QPointF(self.width() / 2.0, self.height() - MARGIN))
        p.end()

    def _paint_side(self, p: QPainter, side: int, pins: list[Pin], inner: list[Pin]) -> None:
        data = self.sides[side]
        rect = self.panel(side)
        if data is None:
            p.setPen(QColor(90, 90, 90))
            p.drawText(rect, Qt.AlignmentFlag.AlignCenter, "No outline yet")
            return
        tr = self.transform(side)
        p.save()
        p.setTransform(tr)
        if data["image"] is not None:
            p.setOpacity(0.35)
            p.drawImage(QPointF(0, 0), rgba_to_qimage(data["image"]))
            p.setOpacity(1.0)
        p.restore()
        band = data.get("band")
        if band is not None:  # the outline itself, each piece coloured by the sample it is matched at
            pts = [tr.map(QPointF(x, y)) for x, y in data["outline"]]
            for i, colour in enumerate(band_colours(data["outline"], band)):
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
            self._paint_pin(p, tr.map(QPointF(*pin[side])), str(k + 1), self._is_selected("pins", k))
        for k, pin in enumerate(inner):
            q = tr.map(QPointF(*pin[side]))
            self._paint_pin(p, q, f"i{k + 1}", self._is_selected("interior_pins", k), square=True)
        if self.hover is not None and self.hover[0] == side:  # where a click would put the pin's end
            p.setPen(QPen(PENDING_COLOUR, 1.5, Qt.PenStyle.DotLine))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawEllipse(tr.map(QPointF(*self.hover[1])), 6.0, 6.0)
        if side == 0 and self.pending is not None:
            q = tr.map(QPointF(*self.pending))
            p.setPen(QPen(PENDING_COLOUR, 2.5))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawEllipse(q, 8.0, 8.0)
        p.setPen(QColor(60, 60, 60))
        p.drawText(rect.adjusted(4, 2, 0, 0), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop, data["title"])

    def _is_selected(self, kind: str, k: int) -> bool:
        return self.selected == k and self.selected_kind == kind

    @staticmethod
    def _paint_pin(p: QPainter, q: QPointF, label: str, selected: bool, square: bool = False) -> None:
        p.setPen(QPen(QColor("white"), 1.5))
        p.setBrush(SELECTED_COLOUR if selected else PIN_COLOUR)
        if square:
            p.drawRect(QRectF(q.x() - 6, q.y() - 6, 12, 12))
        else:
            p.drawEllipse(q, 6.5, 6.5)
        box = QRectF(q.x() + 6, q.y() - 22, 30, 18)
        p.setPen(QColor("black") if selected else QColor(20, 20, 20))
        p.drawText(box, Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, label)


class PinEditor(QWidget):
    """The pair chooser, a hint line and the :class:`PinCanvas`, editing one pair's pins in ``doc``.

    Parameters
    ----------
    doc : Document
    correspondence : callable
        ``correspondence(uid_a, uid_b)`` -> the two keyframes' sampled outlines as the fitted morph matches
        them (``(curve_a, curve_b)``, arrays of shape (N, 2)), or None when no fitted morph has that pair.
    notice : callable
        ``notice(text)``: a refusal, also shown in the status bar.
    """

    def __init__(self, doc: Document, correspondence: Callable, notice: Callable[[str], None]):
        super().__init__()
        self.doc, self.correspondence, self.notice = doc, correspondence, notice
        self.pair = QComboBox()
        self.pair.setToolTip("The two consecutive keyframes whose matching the pins steer")
        self.pair.currentIndexChanged.connect(lambda _: self.refresh())
        self.clear_button = QPushButton("Clear pins")
        self.clear_button.clicked.connect(self.clear)
        self.hint = hint_label()
        bar = QHBoxLayout()
        bar.setContentsMargins(6, 4, 6, 0)
        bar.addWidget(QLabel("Pins between"))
        bar.addWidget(self.pair, 1)
        bar.addWidget(self.clear_button)
        self.canvas = PinCanvas(self)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addLayout(bar)
        layout.addWidget(self.hint)
        layout.addWidget(self.canvas, 1)
        doc.subscribe(self._on_doc)
        self.refresh()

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
        canvas.update()

    @staticmethod
    def _side(item, letter, matched, index, parts: bool = True) -> dict | None:
        if item is None or item.outline is None:
            return None
        band = None if matched is None else matched[index]
        artwork = item.artwork if parts and item.artwork is not None and _several(item.artwork) else None
        title = f"{letter}: {item.name}"
        return {"outline": item.outline, "image": item.image, "band": band, "title": title, "artwork": artwork}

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
    samples step over), coloured as the correspondence of those samples."""
    from shapes_core.polygon import nearest_fractions

    fractions, _ = nearest_fractions(np.asarray(samples, float), np.asarray(outline, float))
    return [QColor.fromHsv(int(360 * f) % 360, 220, 235) for f in fractions]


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
