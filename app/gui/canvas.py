"""The canvas: the current frame of the morph, antialiased and fitted to the widget, with overlays.

Overlays (each can be switched on and off): onion skin (ghosts of past frames in one colour and future
frames in another, fading with distance), the keyframe outlines, the Bézier control shapes, and the point
correspondence (the outline drawn as a band coloured by point index around the hue wheel, so one sees
which point of one shape goes to which point of the next).

Coordinates: outlines are in the morph's frame pixel coordinates (x right, y down) over a frame of
``frame_size``; :meth:`MorphCanvas.frame_transform` maps them into the widget: the frame fitted to the widget,
then the view's zoom (mouse wheel, about the cursor) and pan (drag with the middle or the left button, or with
Space held: a tap of Space without a drag still plays and pauses).
:meth:`MorphCanvas.fit` (F) goes back to the fitted view, :meth:`MorphCanvas.actual_size` (1) shows one frame
pixel per screen pixel. The output frame is drawn as a box and nothing is clipped to it, so a keyframe larger
than the frame is seen (and seen to stick out), not silently cut.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from PySide6.QtCore import QEvent, QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QImage, QPainter, QPen, QTransform
from PySide6.QtWidgets import QSizePolicy, QWidget

from .qt_draw import frame_path, hue_colours, rgba_to_qimage

PAST_COLOUR = QColor(220, 60, 40)  # onion skin: frames before the playhead
FUTURE_COLOUR = QColor(30, 150, 70)  # onion skin: frames after the playhead
KEYFRAME_COLOUR = QColor(90, 90, 90)
CONTROL_COLOUR = QColor(240, 140, 0)
FRAME_BOX_COLOUR = QColor(150, 150, 150)
#: zoom factor of one wheel step, and the smallest and largest zoom (relative to the fitted view)
WHEEL_ZOOM = 1.15
ZOOM_RANGE = (0.1, 64.0)


class MorphCanvas(QWidget):
    """Draws one frame of the morph and its overlays.

    The window feeds it with :meth:`set_frame`, :meth:`set_ghosts`, :meth:`set_keyframe_outlines` and
    :meth:`set_control_outlines`; the canvas draws exactly what it was given (tests read it back with
    :meth:`drawn_outline`).
    """

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(240, 200)
        self.frame_size: tuple[int, int] = (400, 400)
        self._outline: np.ndarray | None = None
        #: which points of a frame are which boundary (artwork with parts and holes), None: one outline
        self.boundary_layout = None
        self._picture: QImage | None = None  # the frame filled with the keyframes' pictures, when it is
        self._past: list[np.ndarray] = []
        self._future: list[np.ndarray] = []
        self._keyframes: list[np.ndarray] = []
        self._controls: list[np.ndarray] = []
        self.message = ""
        self.stale = False
        self.show_onion = False
        self.show_keyframes = False
        self.show_controls = False
        self.show_correspondence = False
        self.fill = QColor("#1f4e9c")
        self.outline_colour: QColor | None = None
        self.background: QColor | None = QColor("#ffffff")
        self.zoom = 1.0  # relative to the fitted view
        self.pan = QPointF(0.0, 0.0)  # widget pixels
        self._drag_from: QPointF | None = None
        #: called after the zoom changed (a picture fill is repainted at the new resolution)
        self.zoomed: Callable[[], None] = lambda: None
        #: called when Space is tapped over the canvas without dragging (the window plays / pauses)
        self.space_tapped: Callable[[], None] = lambda: None
        self._space_down = False
        self._space_panned = False

    # ------------------------------------------------------------------------------------------ view
    def fit(self) -> None:
        """The whole frame fitted to the widget (F)."""
        self.zoom, self.pan = 1.0, QPointF(0.0, 0.0)
        self.update()
        self.zoomed()

    def actual_size(self) -> None:
        """One frame pixel per screen pixel, the frame centred (1)."""
        self.zoom, self.pan = 1.0 / self._fit_scale(), QPointF(0.0, 0.0)
        self.update()
        self.zoomed()

    def zoom_by(self, factor: float, about: QPointF | None = None) -> None:
        """Zoom by ``factor``, keeping the widget point ``about`` (default the centre) where it is."""
        about = QPointF(self.width() / 2, self.height() / 2) if about is None else about
        new_zoom = min(ZOOM_RANGE[1], max(ZOOM_RANGE[0], self.zoom * factor))
        ratio = new_zoom / self.zoom
        centre = QPointF(self.width() / 2, self.height() / 2)
        # the point under ``about`` stays put: pan' = (pan + centre - about) * ratio - centre + about
        self.pan = (self.pan + centre - about) * ratio - centre + about
        self.zoom = new_zoom
        self.update()
        self.zoomed()

    def wheelEvent(self, event):  # noqa: D102, N802 - Qt API
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.zoom_by(WHEEL_ZOOM**steps, event.position())
        event.accept()

    def mousePressEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.button() in (Qt.MouseButton.MiddleButton, Qt.MouseButton.LeftButton):
            self._drag_from = event.position()
            self.setCursor(Qt.CursorShape.ClosedHandCursor)
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event):  # noqa: D102, N802 - Qt API
        if self._drag_from is not None:
            self.pan += event.position() - self._drag_from
            self._drag_from = event.position()
            self._space_panned = self._space_down
            self.update()

    def event(self, e):  # noqa: D102 - Qt API
        # Space held over the focused canvas pans with a drag; a tap still plays (on release, see below)
        if e.type() == QEvent.Type.ShortcutOverride and e.key() == Qt.Key.Key_Space and not e.modifiers():
            e.accept()
            return True
        return super().event(e)

    def keyPressEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.key() == Qt.Key.Key_Space and not event.modifiers():
            if not event.isAutoRepeat():
                self._space_down, self._space_panned = True, False
                self.setCursor(Qt.CursorShape.OpenHandCursor)
            return
        super().keyPressEvent(event)

    def keyReleaseEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat() and self._space_down:
            self._space_down = False
            self.unsetCursor()
            if not self._space_panned:
                self.space_tapped()
            return
        super().keyReleaseEvent(event)

    def mouseReleaseEvent(self, event):  # noqa: D102, N802 - Qt API
        self._drag_from = None
        self.unsetCursor()

    # ------------------------------------------------------------------------------------------ input
    def set_frame_size(self, size) -> None:
        """Size ``(w, h)`` of the morph's frame (the rectangle that is fitted into the widget)."""
        self.frame_size = (max(1, int(size[0])), max(1, int(size[1])))
        self.update()

    def set_layout(self, layout) -> None:
        """How the frames and the keyframe outlines given from now on split into boundaries (a
        :class:`~shapes_core.boundary_layout.BoundaryLayout`), or None for one outline each."""
        self.boundary_layout = layout
        self.update()

    def set_frame(self, outline, stale: bool = False, picture: np.ndarray | None = None) -> None:
        """Show ``outline`` (N, 2), or nothing (None). ``stale`` dims it (frames of an outdated morph).

        ``picture``: the frame filled with the keyframes' pictures (RGBA uint8 over the whole frame, at any
        resolution), drawn instead of the flat fill."""
        self._outline = None if outline is None else np.asarray(outline, float)
        self._picture = None if picture is None or outline is None else rgba_to_qimage(picture)
        self.stale = stale
        self.update()

    def display_scale(self) -> float:
        """Device pixels per frame pixel at the current view (what a picture needs to look sharp)."""
        return self._fit_scale() * self.zoom * self.devicePixelRatioF()

    @property
    def shows_picture(self) -> bool:
        """Whether the current frame is drawn with a picture fill."""
        return self._picture is not None

    def set_ghosts(self, past, future) -> None:
        """Onion-skin outlines: ``past`` and ``future`` lists, nearest to the current frame first."""
        self._past = [np.asarray(o, float) for o in past]
        self._future = [np.asarray(o, float) for o in future]
        self.update()

    def set_keyframe_outlines(self, outlines) -> None:
        """The keyframes' outlines (drawn dashed when :attr:`show_keyframes`)."""
        self._keyframes = [np.asarray(o, float) for o in outlines or []]
        self.update()

    def set_control_outlines(self, outlines) -> None:
        """The Bézier control shapes (drawn dotted when :attr:`show_controls`)."""
        self._controls = [np.asarray(o, float) for o in outlines or []]
        self.update()

    def set_message(self, text: str) -> None:
        """A line of text drawn over the canvas (empty for none)."""
        self.message = text
        self.update()

    def set_style(self, fill: str, outline: str | None, background: str | None) -> None:
        """Colours of the frame (those of the output options)."""
        self.fill = QColor(fill)
        self.outline_colour = QColor(outline) if outline else None
        self.background = QColor(background) if background else None
        self.update()

    def set_overlays(self, **flags) -> None:
        """Switch overlays: ``onion``, ``keyframes``, ``controls``, ``correspondence`` (booleans)."""
        for name, value in flags.items():
            attr = "show_" + name
            if not hasattr(self, attr):
                raise ValueError(f"unknown overlay {name!r}")
            setattr(self, attr, bool(value))
        self.update()

    # ------------------------------------------------------------------------------------------ read back
    def drawn_outline(self) -> np.ndarray | None:
        """The outline of the current frame as drawn (frame coordinates), or None when nothing is."""
        return None if self._outline is None else self._outline.copy()

    def _fit_scale(self) -> float:
        w, h = self.frame_size
        margin = 12
        avail_w, avail_h = max(1, self.width() - 2 * margin), max(1, self.height() - 2 * margin)
        return min(avail_w / w, avail_h / h)

    def frame_transform(self) -> QTransform:
        """Frame pixel coordinates -> widget coordinates: fitted (uniform scale, centred, small margin), then
        the view's zoom about the widget centre and its pan."""
        w, h = self.frame_size
        s = self._fit_scale() * self.zoom
        ox = (self.width() - w * s) / 2 + self.pan.x()
        oy = (self.height() - h * s) / 2 + self.pan.y()
        return QTransform(s, 0, 0, s, ox, oy)

    # ------------------------------------------------------------------------------------------ painting
    def paintEvent(self, event):  # noqa: D102 - Qt API
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), QColor(58, 60, 64))
        tr = self.frame_transform()
        frame_rect = tr.mapRect(QRectF(0, 0, *self.frame_size))
        self._paint_background(p, frame_rect)
        p.save()
        if self.show_keyframes:
            self._paint_outlines(
                p, tr, self._keyframes, KEYFRAME_COLOUR, Qt.PenStyle.DashLine, 1.3, self.boundary_layout
            )
        if self.show_controls:  # the main part's control shapes: one outline each
            self._paint_outlines(p, tr, self._controls, CONTROL_COLOUR, Qt.PenStyle.DotLine, 1.5)
        if self.show_onion:
            self._paint_ghosts(p, tr)
        if self._outline is not None:
            self._paint_frame(p, tr)
        p.restore()
        frame_pen = QPen(FRAME_BOX_COLOUR, 1.0, Qt.PenStyle.DashLine)
        frame_pen.setCosmetic(True)
        p.setPen(frame_pen)
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.drawRect(frame_rect)  # the output frame: what sticks out of it is not exported
        if self.message:
            self._paint_message(p)
        p.end()

    def _paint_background(self, p: QPainter, rect: QRectF) -> None:
        if self.background is None:  # transparent: a checkerboard
            p.save()
            p.setClipRect(rect)
            step = 12
            p.fillRect(rect, QColor(235, 235, 235))
            for j, y in enumerate(np.arange(rect.top(), rect.bottom(), step)):
                for i, x in enumerate(np.arange(rect.left(), rect.right(), step)):
                    if (i + j) % 2:
                        p.fillRect(QRectF(x, y, step, step), QColor(205, 205, 205))
            p.restore()
        else:
            p.fillRect(rect, self.background)

    @staticmethod
    def _paint_outlines(p, tr, outlines, colour, style, width, layout=None):
        pen = QPen(colour, width, style)
        pen.setCosmetic(True)
        p.setPen(pen)
        p.setBrush(Qt.BrushStyle.NoBrush)
        for o in outlines:
            p.drawPath(frame_path(o, layout, tr))

    def _paint_ghosts(self, p, tr):
        for ghosts, colour in ((self._past, PAST_COLOUR), (self._future, FUTURE_COLOUR)):
            n = len(ghosts)
            for k, o in reversed(list(enumerate(ghosts))):
                alpha = int(150 * (1 - k / (n + 1)))
                c = QColor(colour)
                c.setAlpha(alpha)
                fill = QColor(colour)
                fill.setAlpha(alpha // 5)
                pen = QPen(c, 1.5)
                pen.setCosmetic(True)
                p.setPen(pen)
                p.setBrush(QBrush(fill))
                p.drawPath(frame_path(o, self.boundary_layout, tr))

    def _paint_frame(self, p, tr):
        path = frame_path(self._outline, self.boundary_layout, tr)
        path.setFillRule(Qt.FillRule.WindingFill)
        if self._picture is not None:
            p.save()
            p.setOpacity(0.43 if self.stale else 0.6 if self.show_correspondence else 1.0)
            p.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform)
            p.drawImage(tr.mapRect(QRectF(0, 0, *self.frame_size)), self._picture)
            p.restore()
        else:
            fill = QColor(self.fill)
            if self.stale:
                fill.setAlpha(110)
            if self.show_correspondence:
                fill.setAlpha(min(fill.alpha(), 150))
            p.setPen(Qt.PenStyle.NoPen)
            p.setBrush(fill)
            p.drawPath(path)
        if self.outline_colour is not None and not self.show_correspondence:
            pen = QPen(self.outline_colour, 2.0)
            pen.setCosmetic(True)
            pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
            p.setPen(pen)
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawPath(path)
        if self.show_correspondence:
            self._paint_band(p, tr)

    def _paint_band(self, p, tr):
        assert self._outline is not None  # only painted from _paint_frame, when there is a frame
        rings = [self._outline] if self.boundary_layout is None else self.boundary_layout.split(self._outline)
        for ring in rings:  # each boundary its own hue wheel
            pts = [tr.map(QPointF(x, y)) for x, y in ring]
            n = len(pts)
            if np.ptp(ring, axis=0).max() == 0:
                continue  # a part or hole shrunk to a point: nothing to show
            for i, colour in enumerate(hue_colours(n)):
                pen = QPen(colour, 5.0)
                pen.setCapStyle(Qt.PenCapStyle.FlatCap)
                p.setPen(pen)
                p.drawLine(pts[i], pts[(i + 1) % n])
            p.setPen(QPen(QColor("black"), 1))
            p.setBrush(QColor("white"))
            p.drawEllipse(pts[0], 4.5, 4.5)  # point 0: where the hue wheel starts

    def _paint_message(self, p):
        font = p.font()
        font.setPointSizeF(font.pointSizeF() * 1.1)
        p.setFont(font)
        metrics = p.fontMetrics()
        w = metrics.horizontalAdvance(self.message) + 24
        h = metrics.height() + 12
        box = QRectF((self.width() - w) / 2, self.height() - h - 16, w, h)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(QColor(0, 0, 0, 160))
        p.drawRoundedRect(box, 6, 6)
        p.setPen(QColor("white"))
        p.drawText(box, Qt.AlignmentFlag.AlignCenter, self.message)
