"""The timeline: a ruler with keyframe ticks, a strip showing which frames are computed (with red ticks at
the frames whose outline crosses itself), a scrubbable playhead, an in/out play range, and the transport
controls (play/pause, loop, ping-pong, fps and the rate achieved, frame count).

The ruler zooms and scrolls (:class:`~app.gui.timeline_view.TimeAxis`): Ctrl+wheel zooms about the pointer,
the wheel (or Shift+wheel, or a middle-button drag) scrolls, a double-click shows every frame again, and a
scroll bar under it shows where the view is. The speed plot above follows the same range of time
(``viewChanged``). A right-click opens the play range's and the zoom's actions.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSignalBlocker, QSize, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QColor, QKeySequence, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import (
    QCheckBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QScrollBar,
    QSizePolicy,
    QSpinBox,
    QStyle,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from .option_ranges import set_range
from .playback import PlayRange, clamp_range, jump_target
from .timeline_fields import FpsMeterLabel, FrameField, PositionLabel
from .timeline_view import TimeAxis, numbered_frames, tick_steps

READY_COLOUR = QColor(70, 170, 90)
PENDING_COLOUR = QColor(205, 205, 205)
PLAYHEAD_COLOUR = QColor(220, 40, 40)
KEY_COLOUR = QColor(240, 170, 0)
CROSSING_COLOUR = QColor(200, 0, 0)
RANGE_COLOUR = QColor(40, 110, 200)
OUTSIDE_RANGE_SHADE = QColor(60, 60, 60, 60)
RULER_TIP = (
    "Click or drag to scrub; green: frames computed. Ctrl+wheel: zoom; wheel: scroll; double-click: all frames; "
    "right-click: play range and zoom"
)
#: Pixels between the ruler's edges and its first and last frame (room for the speed plot's y axis on the left).
MARGIN_LEFT, MARGIN_RIGHT = 40, 12
#: a press this close (pixels) to a keyframe tick drags the keyframe instead of scrubbing
TICK_GRAB_PX = 6
#: Ctrl+wheel: zoom in by this factor per notch (120 eighths of a degree)
WHEEL_ZOOM = 1.25
#: Wheel: scroll by this fraction of the view per notch
WHEEL_SCROLL = 0.1
#: A drag this close (pixels) to an end of the zoomed ruler, or past it, scrolls the view (faster further out)
AUTO_SCROLL_PX = 16
AUTO_SCROLL_MS = 30
#: the scroll bar's units per frame
SCROLL_UNITS = 100


class TimelineRuler(QWidget):
    """Frame ruler; click or drag to scrub (``frameRequested(int)``). Dragging a keyframe tick moves that
    keyframe in time: ``keyframeMoved(k, position)`` on release, with ``position`` in frames: snapped to a
    frame and held at least a frame from the keyframes before and after it (the times stay increasing). Where
    the playhead and a tick are both under the press, the playhead wins: the press scrubs.

    Zoomed in (:meth:`zoom_by`, Ctrl+wheel), it shows part of the timeline (:attr:`axis`); ``viewChanged(start,
    end)`` gives the (fractional) frames at its ends whenever they change. A drag near an end scrolls the view.
    """

    frameRequested = Signal(int)
    keyframeMoved = Signal(int, float)
    viewChanged = Signal(float, float)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.n_frames = 1
        self.current = 0
        self.ready = np.zeros(1, bool)
        self.crossing = np.zeros(1, bool)  # frames whose outline crosses itself (red ticks on the strip)
        self.key_frames: list[float] = []  # keyframe positions in (fractional) frame units
        self.key_names: list[str] = []
        self.play_range: PlayRange = None
        self.dragging: int | None = None  # the keyframe tick being dragged
        self._axis = TimeAxis()
        self._drag_x: float | None = None  # where a left-button drag is (scrub or tick)
        self._pan: tuple[float, float] | None = None  # a middle-button drag: (press x, view start then)
        self._auto_scroll = QTimer(self, interval=AUTO_SCROLL_MS)
        self._auto_scroll.timeout.connect(self._auto_scroll_step)
        self.setMinimumHeight(54)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.setMouseTracking(False)
        self.setToolTip(RULER_TIP)

    @property
    def axis(self) -> TimeAxis:
        """The frames shown and their pixels (kept to the widget's width)."""
        self._axis.left, self._axis.right = float(MARGIN_LEFT), float(self.width() - MARGIN_RIGHT)
        return self._axis

    def set_frames(self, n_frames: int, ready=None, crossing=None) -> None:
        """Frame count and (optionally) which frames are ready and which cross themselves (else none). The zoom
        stays (clamped to the new count); ``viewChanged`` follows, so the speed plot shows the new times."""
        self.n_frames = max(1, int(n_frames))
        self.ready = np.zeros(self.n_frames, bool) if ready is None else np.asarray(ready, bool).copy()
        self.axis.set_count(self.n_frames)
        self.play_range = clamp_range(self.play_range, self.n_frames)
        self.set_crossing(crossing)
        self._view_changed()

    def set_crossing(self, crossing) -> None:
        """Which frames have an outline that crosses itself, (F,) bool (None: none); drawn as red ticks."""
        flags = np.zeros(self.n_frames, bool) if crossing is None else np.asarray(crossing, bool).reshape(-1)
        self.crossing = flags.copy()
        count = int(flags.sum())
        if count:
            from shapes_core.pipeline import crossing_summary

            self.setToolTip(f"{RULER_TIP}; red: {crossing_summary(flags)}")
        else:
            self.setToolTip(RULER_TIP)
        self.update()

    @property
    def crossing_count(self) -> int:
        """How many frames are marked as crossing themselves."""
        return int(np.count_nonzero(self.crossing))

    def set_ready(self, ready) -> None:
        """Which frames are computed, (F,) bool."""
        self.ready = np.asarray(ready, bool).copy()
        self.update()

    def set_current(self, frame: int) -> None:
        """Move the playhead; zoomed, the view turns a page when it leaves it (:meth:`TimeAxis.follow`)."""
        previous, self.current = self.current, int(frame)
        if previous != self.current and self._drag_x is None and self.axis.follow(self.current, previous):
            self._view_changed()
        self.update()

    def set_keyframes(self, positions, names) -> None:
        """Keyframe ticks at fractional frame ``positions`` labelled with ``names``."""
        self.key_frames = [float(p) for p in positions]
        self.key_names = list(names)
        self.update()

    def set_play_range(self, play_range: PlayRange) -> None:
        """The in/out play range to draw, ``(first, last)`` or None."""
        self.play_range = clamp_range(play_range, self.n_frames)
        self.update()

    # ------------------------------------------------------------------------------------------ zoom
    @property
    def zoomed(self) -> bool:
        """True when only part of the timeline shows."""
        return self.axis.zoomed

    def visible_range(self) -> tuple[float, float]:
        """The (fractional) frames at the ruler's ends."""
        axis = self.axis
        return axis.start, axis.end

    def zoom_by(self, factor: float, x: float | None = None) -> None:
        """Zoom in by ``factor`` (< 1: out) about widget x ``x`` (default the middle), which keeps its frame."""
        if self.axis.zoom(factor, x):
            self._view_changed()

    def scroll_by(self, frames: float) -> None:
        """Scroll the zoomed view ``frames`` later (earlier when negative)."""
        if self.axis.scroll(frames):
            self._view_changed()

    def set_view(self, start: float, span: float) -> None:
        """Show ``span`` frames from frame ``start`` (clamped to the zoom limits and the timeline)."""
        if self.axis.set_view(start, span):
            self._view_changed()

    def fit(self) -> None:
        """Show every frame."""
        if self.axis.fit():
            self._view_changed()

    def zoom_to_range(self) -> None:
        """Show the play range (every frame without one)."""
        changed = self.axis.show_range(*self.play_range) if self.play_range is not None else self.axis.fit()
        if changed:
            self._view_changed()

    def _view_changed(self) -> None:
        self.update()
        self.viewChanged.emit(*self.visible_range())

    # ------------------------------------------------------------------------------------------ geometry
    def _x(self, frame: float) -> float:
        return self.axis.x(frame)

    def frame_at(self, x: float) -> int:
        """The frame under the widget x coordinate ``x`` (clamped to the timeline)."""
        return int(max(0, min(self.n_frames - 1, round(self.axis.position(x)))))

    def position_at(self, x: float) -> float:
        """The fractional frame under the widget x coordinate ``x`` (clamped to the ruler)."""
        return float(max(0.0, min(self.n_frames - 1.0, self.axis.position(x))))

    def tick_at(self, x: float) -> int | None:
        """The keyframe whose tick is within :data:`TICK_GRAB_PX` of ``x`` (the nearest), or None."""
        if not self.key_frames:
            return None
        gaps = [abs(self._x(p) - x) for p in self.key_frames]
        k = int(np.argmin(gaps))
        return k if gaps[k] <= TICK_GRAB_PX else None

    def drag_position(self, k: int, x: float) -> float:
        """Where dragging tick ``k`` to widget x ``x`` puts it: the nearest frame, a frame or more from its
        neighbours' ticks (and within the ruler)."""
        low = self.key_frames[k - 1] + 1.0 if k > 0 else 0.0
        high = self.key_frames[k + 1] - 1.0 if k + 1 < len(self.key_frames) else self.n_frames - 1.0
        frame = float(round(self.position_at(self.axis.clamp_x(x))))
        return float(min(max(frame, np.ceil(low)), max(np.floor(high), np.ceil(low))))

    # ------------------------------------------------------------------------------------------ mouse
    def mousePressEvent(self, event):  # noqa: D102
        x = event.position().x()
        if event.button() == Qt.MouseButton.LeftButton:
            on_playhead = abs(self._x(self.current) - x) <= TICK_GRAB_PX
            self.dragging = None if on_playhead else self.tick_at(x)
            self._drag_x = x
            if self.dragging is None:
                self.frameRequested.emit(self.frame_at(self.axis.clamp_x(x)))
            else:
                self.setCursor(Qt.CursorShape.SizeHorCursor)
        elif event.button() == Qt.MouseButton.MiddleButton and self.zoomed:
            self._pan = (x, self.axis.start)
            self.setCursor(Qt.CursorShape.ClosedHandCursor)

    def mouseMoveEvent(self, event):  # noqa: D102
        x = event.position().x()
        if self._pan is not None and event.buttons() & Qt.MouseButton.MiddleButton:
            x0, start = self._pan
            self.set_view(start - (x - x0) / self.axis.px_per_frame, self.axis.span)
        elif self._drag_x is not None and event.buttons() & Qt.MouseButton.LeftButton:
            self._drag_to(x)
            near_end = x < self.axis.left + AUTO_SCROLL_PX or x > self.axis.right - AUTO_SCROLL_PX
            if not (self.zoomed and near_end):
                self._auto_scroll.stop()
            elif not self._auto_scroll.isActive():
                self._auto_scroll.start()

    def _drag_to(self, x: float) -> None:
        """The left-button drag is at widget x ``x``: scrub there, or move the dragged tick there."""
        self._drag_x = x
        if self.dragging is None:
            self.frameRequested.emit(self.frame_at(self.axis.clamp_x(x)))
        else:
            self.key_frames[self.dragging] = self.drag_position(self.dragging, x)  # it follows
            self.update()

    def _auto_scroll_step(self) -> None:
        """A drag held near an end of the zoomed ruler: scroll towards it, faster the further out, and go on
        scrubbing (or moving the tick) under the pointer."""
        axis, x = self.axis, self._drag_x
        if x is None or not self.zoomed:
            self._auto_scroll.stop()
            return
        if x > axis.right - AUTO_SCROLL_PX:
            depth = x - (axis.right - AUTO_SCROLL_PX)
        elif x < axis.left + AUTO_SCROLL_PX:
            depth = x - (axis.left + AUTO_SCROLL_PX)
        else:
            self._auto_scroll.stop()
            return
        pixels = math.copysign(min(abs(depth), 4 * AUTO_SCROLL_PX) / 2, depth)  # px per step
        self.scroll_by(pixels / axis.px_per_frame)
        self._drag_to(x)

    def mouseReleaseEvent(self, event):  # noqa: D102
        self._auto_scroll.stop()
        if event.button() == Qt.MouseButton.MiddleButton and self._pan is not None:
            self._pan = None
            self.unsetCursor()
        if event.button() != Qt.MouseButton.LeftButton:
            return
        self._drag_x = None
        if self.dragging is not None:
            k, self.dragging = self.dragging, None
            self.unsetCursor()
            self.keyframeMoved.emit(k, self.drag_position(k, event.position().x()))

    def mouseDoubleClickEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.button() == Qt.MouseButton.LeftButton and self.zoomed and self.tick_at(event.position().x()) is None:
            self.fit()  # the first click of it scrubbed
        else:
            super().mouseDoubleClickEvent(event)

    def wheelEvent(self, event):  # noqa: D102, N802 - Qt API
        delta = event.angleDelta().y() or event.angleDelta().x()
        if not delta:
            event.ignore()
            return
        if event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            self.zoom_by(WHEEL_ZOOM ** (delta / 120), event.position().x())
        elif self.zoomed:
            self.scroll_by(-delta / 120 * WHEEL_SCROLL * self.axis.span)
        else:
            event.ignore()
            return
        event.accept()

    # ------------------------------------------------------------------------------------------ painting
    def paintEvent(self, event):  # noqa: D102
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        h = self.height()
        p.fillRect(self.rect(), QColor(248, 248, 248))
        strip_top, strip_h = h - 14, 8
        clip = self._clip()
        p.setClipRect(clip)
        self._paint_strip(p, strip_top, strip_h)
        self._paint_frame_ticks(p, strip_top, clip)
        self._paint_keyframes(p, strip_top + strip_h, clip.right())
        self._paint_range(p, clip)
        x = self._x(self.current)
        p.setPen(QPen(PLAYHEAD_COLOUR, 2))
        p.drawLine(QPointF(x, 0), QPointF(x, h))
        p.setBrush(PLAYHEAD_COLOUR)
        p.drawPolygon(QPolygonF([QPointF(x - 6, 0), QPointF(x + 6, 0), QPointF(x, 8)]))
        p.end()

    def _clip(self) -> QRectF:
        """Where the ruler draws: to the widget's edge at an end of the timeline, else (a zoomed view cut
        there) to the ruler's end."""
        axis = self.axis
        left = 0.0 if axis.start <= 0 else axis.left - 1
        right = float(self.width()) if axis.end >= axis.full else min(float(self.width()), axis.right + 1)
        return QRectF(left, 0, max(0.0, right - left), self.height())

    def _visible_frames(self) -> tuple[int, int]:
        """The first and last frame with some of their cell on the ruler."""
        axis = self.axis
        return max(0, math.floor(axis.start - 0.5)), min(self.n_frames - 1, math.ceil(axis.end + 0.5))

    def _paint_strip(self, p: QPainter, top: float, height: float) -> None:
        """The readiness strip (runs of ready and pending frames), and red ticks where the outline crosses itself."""
        n, axis = self.n_frames, self.axis
        first, last = self._visible_frames()
        if len(self.ready) == n:
            flags = self.ready[first : last + 1]
            cuts = np.flatnonzero(np.diff(flags.astype(np.int8))) + 1
            for a, b in zip(np.r_[0, cuts], np.r_[cuts, len(flags)]):
                x0, x1 = axis.x(first + a - 0.5), axis.x(first + b - 0.5)
                p.fillRect(QRectF(x0, top, x1 - x0 + 0.6, height), READY_COLOUR if flags[a] else PENDING_COLOUR)
        if len(self.crossing) == n and self.crossing[first : last + 1].any():
            width = max(2.0, 0.8 * axis.px_per_frame)
            for i in first + np.flatnonzero(self.crossing[first : last + 1]):
                p.fillRect(QRectF(axis.x(int(i)) - width / 2, top - 4, width, height + 6), CROSSING_COLOUR)

    def _paint_frame_ticks(self, p: QPainter, strip_top: float, clip: QRectF) -> None:
        """Frame ticks and numbers (1-based), as many as fit the zoom without their numbers overlapping (and no
        number cut at a zoomed view's end)."""
        axis, metrics = self.axis, p.fontMetrics()
        label_px = metrics.horizontalAdvance(str(self.n_frames)) + 10
        major, minor = tick_steps(axis.px_per_frame, label_px)
        p.setPen(QPen(QColor(150, 150, 150), 1))
        for number in numbered_frames(axis.start - 0.5, min(axis.end + 0.5, self.n_frames - 1), minor):
            x = axis.x(number - 1)
            tall = number % major == 0
            p.drawLine(QPointF(x, strip_top - (10 if tall else 5)), QPointF(x, strip_top - 1))
            half = metrics.horizontalAdvance(str(number)) / 2
            if tall and clip.left() <= x - half and x + half <= clip.right():
                p.drawText(
                    QRectF(x - label_px / 2, strip_top - 26, label_px, 14), Qt.AlignmentFlag.AlignCenter, str(number)
                )

    def _paint_keyframes(self, p: QPainter, bottom: float, right: float) -> None:
        """Keyframe ticks (diamonds) with their names (on the left of a tick near the right end)."""
        p.setPen(QPen(QColor(120, 80, 0), 1))
        for pos, name in zip(self.key_frames, self.key_names + [""] * len(self.key_frames)):
            x = self._x(pos)
            diamond = QPolygonF([QPointF(x, 2), QPointF(x + 5, 7), QPointF(x, 12), QPointF(x - 5, 7)])
            p.setBrush(KEY_COLOUR)
            p.drawPolygon(diamond)
            p.drawLine(QPointF(x, 12), QPointF(x, bottom))
            if x + 6 + p.fontMetrics().horizontalAdvance(name) > right:  # no room on the right: label on the left
                p.drawText(QRectF(x - 96, 0, 90, 14), Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter, name)
            else:
                p.drawText(QRectF(x + 6, 0, 90, 14), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, name)

    def _paint_range(self, p: QPainter, clip: QRectF) -> None:
        """The play range: the frames outside it shaded, brackets at its ends joined by a bar along the bottom."""
        if self.play_range is None:
            return
        first, last = self.play_range
        x0, x1, h = self._x(first - 0.5), self._x(last + 0.5), float(self.height())
        lo, hi = max(clip.left(), self._x(-0.5)), min(clip.right(), self._x(self.n_frames - 0.5))
        if x0 > lo:
            p.fillRect(QRectF(lo, 0, x0 - lo, h), OUTSIDE_RANGE_SHADE)
        if x1 < hi:
            p.fillRect(QRectF(x1, 0, hi - x1, h), OUTSIDE_RANGE_SHADE)
        p.setPen(QPen(RANGE_COLOUR, 2, Qt.PenStyle.SolidLine, Qt.PenCapStyle.FlatCap, Qt.PenJoinStyle.MiterJoin))
        p.setBrush(Qt.BrushStyle.NoBrush)
        top, bottom, foot = 15.0, h - 2, 5.0
        for x, inward in ((x0, foot), (x1, -foot)):
            p.drawPolyline(
                QPolygonF([QPointF(x + inward, top), QPointF(x, top), QPointF(x, bottom), QPointF(x + inward, bottom)])
            )
        p.drawLine(QPointF(x0, bottom), QPointF(x1, bottom))


def _group(widgets, spacing: int = -1) -> QWidget:
    """``widgets`` side by side in a widget of their own (one of the panel's groups that move between rows)."""
    group = QWidget()
    row = QHBoxLayout(group)
    row.setContentsMargins(0, 0, 0, 0)
    row.setSpacing(spacing)
    for widget in widgets:
        row.addWidget(widget)
    return group


class TimelinePanel(QWidget):
    """The ruler, its scroll bar (while zoomed) and the transport bar.

    Signals
    -------
    frameRequested(int)
        Scrub, a typed frame or a transport button asked for a frame.
    playToggled()
    stepRequested(int)
        One frame back (-1) or forward (+1).
    keyframeStepRequested(int)
        Previous (-1) or next (+1) keyframe.
    loopChanged(bool), pingPongChanged(bool), fpsChanged(float), framesChanged(int) (0: auto)
    inPointRequested(), outPointRequested(), rangeClearRequested()
        Set the play range's In or Out point at the playhead, or clear the range (Alt+I, Alt+O, Alt+X; the
        range buttons; the ruler's right-click menu). The player owns the range; :meth:`set_play_range` shows it.

    Attributes
    ----------
    actions_by_key : dict of str to QAction
        The play range's, the zoom's and "Go to frame" (``set_in``, ``set_out``, ``clear_range``, ``zoom_in``,
        ``zoom_out``, ``zoom_range``, ``zoom_fit``, ``go_to_frame``), for the window's menus.
    """

    frameRequested = Signal(int)
    playToggled = Signal()
    stepRequested = Signal(int)
    keyframeStepRequested = Signal(int)
    loopChanged = Signal(bool)
    pingPongChanged = Signal(bool)
    fpsChanged = Signal(float)
    framesChanged = Signal(int)
    inPointRequested = Signal()
    outPointRequested = Signal()
    rangeClearRequested = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self._build_panel()
        self.set_play_range(None)

    def _build_panel(self) -> None:
        """The ruler, the scroll row, the transport row and the options' rows."""
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 2, 4, 2)
        layout.setSpacing(2)
        self.ruler = TimelineRuler()
        self.ruler.frameRequested.connect(self.frameRequested)
        layout.addWidget(self.ruler)
        self.actions_by_key = self._build_actions()
        self.range_buttons = {}
        for key in ("set_in", "set_out", "clear_range"):
            b = QToolButton()
            b.setDefaultAction(self.actions_by_key[key])
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            self.range_buttons[key] = b
        layout.addLayout(self._build_scroll_row())
        self.ruler.viewChanged.connect(self._show_view)

        bar = QHBoxLayout()
        self.buttons = {}
        sp = QStyle.StandardPixmap
        for key, icon, text, tip, slot in (
            (
                "first",
                sp.SP_MediaSkipBackward,
                "",
                "First frame (Home); with a play range its In point, and from there the first frame",
                lambda: self.frameRequested.emit(self._jump(-1)),
            ),
            ("prev_key", None, "◆◀", "Previous keyframe (Shift+Left)", lambda: self.keyframeStepRequested.emit(-1)),
            ("prev", sp.SP_MediaSeekBackward, "", "Previous frame (Left)", lambda: self.stepRequested.emit(-1)),
            ("play", sp.SP_MediaPlay, "", "Play/pause (Space)", self.playToggled.emit),
            ("next", sp.SP_MediaSeekForward, "", "Next frame (Right)", lambda: self.stepRequested.emit(1)),
            ("next_key", None, "▶◆", "Next keyframe (Shift+Right)", lambda: self.keyframeStepRequested.emit(1)),
            (
                "last",
                sp.SP_MediaSkipForward,
                "",
                "Last frame (End); with a play range its Out point, and from there the last frame",
                lambda: self.frameRequested.emit(self._jump(1)),
            ),
        ):
            b = QToolButton()
            if icon is not None:
                b.setIcon(self.style().standardIcon(icon))
            b.setText(text)
            b.setToolTip(tip)
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
            b.clicked.connect(slot)
            bar.addWidget(b)
            self.buttons[key] = b
        self.position = PositionLabel()
        self.position.set_texts("frame 1 / 1   t = 0.000", "1/1")
        # shown whole when there is room; on a narrow window it gives way to the controls
        self.position.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.position.setMinimumWidth(60)
        self.position.clicked.connect(self.edit_frame)
        self.frame_field = FrameField(self)
        self.frame_field.committed.connect(self.frameRequested)
        bar.addSpacing(8)
        bar.addWidget(self.position, 1)
        self.loop_check = QCheckBox("Loop")
        self.loop_check.setToolTip("Playback starts again at the end (of the play range, when one is set)")
        self.loop_check.setChecked(True)
        self.loop_check.toggled.connect(self.loopChanged)
        self.ping_pong_check = QCheckBox("Ping-pong")
        self.ping_pong_check.setToolTip("Play forward then backward (also baked into exports)")
        self.ping_pong_check.toggled.connect(self.pingPongChanged)
        self.fps_spin = QDoubleSpinBox()
        self.fps_spin.setDecimals(1)
        set_range(self.fps_spin, "fps")
        self.fps_spin.setSuffix(" fps")
        self.fps_spin.setKeyboardTracking(False)
        self.fps_spin.valueChanged.connect(self.fpsChanged)
        self.fps_meter = FpsMeterLabel()
        self.frames_spin = QSpinBox()
        set_range(self.frames_spin, "frames")
        self.frames_spin.setMinimum(0)  # 0 reads "auto": the morph's default count
        self.frames_spin.setSpecialValueText("auto frames")
        self.frames_spin.setToolTip(
            "Number of frames; the lowest value, auto, gives 40 per keyframe segment with every keyframe on a frame"
        )
        self.frames_spin.setSuffix(" frames")
        self.frames_spin.setKeyboardTracking(False)
        self.frames_spin.valueChanged.connect(self.framesChanged)
        for w in (self.loop_check, self.ping_pong_check, self.fps_spin, self.frames_spin):
            w.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
        # the playback options, in groups: beside the buttons where there is room, on rows of their own on a
        # narrow window (a 1024 px screen with both side panels whole), so that the timeline never forces the
        # width (:meth:`_flow`)
        self.options = _group([self.loop_check, self.ping_pong_check, self.fps_spin, self.fps_meter])
        self.frames_group = _group([self.frames_spin])
        self.groups = [self.options, self.frames_group]
        self.bar = bar
        self.rows = [bar, QHBoxLayout(), QHBoxLayout()]
        self.second_row = self.rows[1]
        for row in self.rows:
            if row is not bar:
                row.addStretch(1)
            layout.addLayout(row)
        for group in self.groups:
            bar.addWidget(group)
        self._placement = [0] * len(self.groups)

    def _build_actions(self) -> dict[str, QAction]:
        """The play range's, the zoom's and Go to frame's actions; the ruler's right-click menu lists them."""
        ruler, actions = self.ruler, {}
        for key, text, short, keys, slot in (
            ("set_in", "Set the play range's &In point at the playhead", "[", "Alt+I", self.inPointRequested.emit),
            ("set_out", "Set the play range's &Out point at the playhead", "]", "Alt+O", self.outPointRequested.emit),
            ("clear_range", "&Clear the play range", "[×]", "Alt+X", self.rangeClearRequested.emit),
            (None, None, None, None, None),
            ("zoom_in", "Zoom the timeline in (Ctrl+wheel)", None, None, lambda: ruler.zoom_by(2.0)),
            ("zoom_out", "Zoom the timeline out (Ctrl+wheel)", None, None, lambda: ruler.zoom_by(0.5)),
            ("zoom_range", "Zoom the timeline to the play &range", None, None, ruler.zoom_to_range),
            ("zoom_fit", "Show &all frames (double-click the ruler)", "↔", None, ruler.fit),
            (None, None, None, None, None),
            ("go_to_frame", "&Go to frame…", None, "Ctrl+G", self.edit_frame),
        ):
            action = QAction(text or "", self)
            if key is None:
                action.setSeparator(True)
            else:
                tip = (text or "").replace("&", "")
                action.setToolTip(f"{tip} ({keys})" if keys else tip)
                if short:
                    action.setIconText(short)
                if keys:
                    action.setShortcut(QKeySequence(keys))
                action.triggered.connect(slot)
                actions[key] = action
            ruler.addAction(action)
        ruler.setContextMenuPolicy(Qt.ContextMenuPolicy.ActionsContextMenu)
        return actions

    def _build_scroll_row(self) -> QHBoxLayout:
        """The row under the ruler: in the margin on the left Show all frames, then the scroll bar, both only
        while zoomed (their room kept, so that the ruler never jumps); on the right the play range's buttons."""
        row = QHBoxLayout()
        row.setContentsMargins(0, 0, 0, 0)
        row.setSpacing(0)
        self.scroll_bar = QScrollBar(Qt.Orientation.Horizontal)
        self.scroll_bar.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.scroll_bar.setToolTip("The part of the timeline shown (Ctrl+wheel over the ruler zooms)")
        self.scroll_bar.valueChanged.connect(self._scrolled)
        self.fit_button = QToolButton()
        self.fit_button.setDefaultAction(self.actions_by_key["zoom_fit"])
        self.fit_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.fit_button.setFixedSize(MARGIN_LEFT - 6, self.scroll_bar.sizeHint().height())
        for widget in (self.fit_button, self.scroll_bar):
            policy = widget.sizePolicy()
            policy.setRetainSizeWhenHidden(True)
            widget.setSizePolicy(policy)
            widget.hide()
        row.addWidget(self.fit_button)
        row.addSpacing(6)
        row.addWidget(self.scroll_bar, 1)
        row.addSpacing(8)
        self.range_group = _group(self.range_buttons.values(), spacing=2)
        row.addWidget(self.range_group)
        return row

    def _show_view(self, start: float, end: float) -> None:
        """The ruler's view changed: the scroll bar and Show all frames show it (hidden when not zoomed)."""
        axis = self.ruler.axis
        for widget in (self.scroll_bar, self.fit_button):
            widget.setVisible(axis.zoomed)
        self.actions_by_key["zoom_fit"].setEnabled(axis.zoomed)
        with QSignalBlocker(self.scroll_bar):
            self.scroll_bar.setRange(0, round((axis.full - axis.span) * SCROLL_UNITS))
            self.scroll_bar.setPageStep(max(1, round(axis.span * SCROLL_UNITS)))
            self.scroll_bar.setSingleStep(max(1, round(axis.span * WHEEL_SCROLL * SCROLL_UNITS)))
            self.scroll_bar.setValue(round(start * SCROLL_UNITS))

    def _scrolled(self, value: int) -> None:
        self.ruler.set_view(value / SCROLL_UNITS, self.ruler.axis.span)

    def _jump(self, direction: int) -> int:
        """Where the first (-1) and last (+1) buttons go: :func:`app.gui.playback.jump_target`."""
        ruler = self.ruler
        return jump_target(ruler.current, direction, ruler.n_frames, ruler.play_range)

    def _transport_width(self, whole: bool = False) -> int:
        """Width of the transport buttons and the position readout (shortest, or ``whole``), with the spacing."""
        spacing = max(0, self.bar.spacing())
        position = self.position.minimumWidth()
        if whole:
            position = max(position, self.position.fontMetrics().horizontalAdvance(self.position.toolTip()) + 8)
        return sum(b.sizeHint().width() + spacing for b in self.buttons.values()) + 8 + position

    def minimumSizeHint(self) -> QSize:  # noqa: D102, N802 - Qt API: as narrow as the buttons or a group alone
        hint = super().minimumSizeHint()
        layout = self.layout()
        assert layout is not None  # set in the constructor
        margins = layout.contentsMargins()
        widest = max(self._transport_width(), *(g.minimumSizeHint().width() for g in self.groups))
        hint.setWidth(widest + margins.left() + margins.right())
        return hint

    def resizeEvent(self, event):  # noqa: D102, N802 - Qt API
        super().resizeEvent(event)
        self._flow()
        if self.frame_field.isVisible():
            self.frame_field.close_field()

    def _flow(self) -> None:
        """Put the groups (options, frame count) after the transport buttons and the whole position readout
        while they fit, and the others in order on the rows below."""
        layout = self.layout()
        assert layout is not None  # set in the constructor
        margins = layout.contentsMargins()
        room = self.width() - margins.left() - margins.right() - 8
        spacing = max(0, self.bar.spacing())
        row, used, placement = 0, self._transport_width(whole=True), []
        for group in self.groups:
            width = group.sizeHint().width() + spacing
            if used + width > room and (row == 0 or used > 0) and row + 1 < len(self.rows):
                row, used = row + 1, 0
            placement.append(row)
            used += width
        if placement == self._placement:
            return
        for group in self.groups:
            for layout in self.rows:
                layout.removeWidget(group)
        for group, row in zip(self.groups, placement):
            if row == 0:
                self.bar.addWidget(group)
            else:
                self.rows[row].insertWidget(self.rows[row].count() - 1, group)
        self._placement = placement

    def axis_margins(self) -> tuple[int, int]:
        """Pixels from this panel's left and right edges to the ruler's first and last frame.

        The speed plot above uses them for its time axis, so that a time sits at the same x in both (zoomed
        in, it shows the ruler's range of time: ``ruler.viewChanged``).
        """
        layout = self.layout()
        assert layout is not None  # set in the constructor
        m = layout.contentsMargins()
        return m.left() + MARGIN_LEFT, m.right() + MARGIN_RIGHT

    def set_values(self, *, fps=None, frames=None, ping_pong=None, loop=None) -> None:
        """Show values from the document without emitting change signals."""
        for widget, value, setter in (
            (self.fps_spin, fps, "setValue"),
            (self.frames_spin, frames, "setValue"),
            (self.ping_pong_check, ping_pong, "setChecked"),
            (self.loop_check, loop, "setChecked"),
        ):
            if value is not None:
                with QSignalBlocker(widget):
                    getattr(widget, setter)(value)

    def set_position(self, frame: int, n_frames: int, t: float | None) -> None:
        """Update the playhead and the frame/time label."""
        self.ruler.set_current(frame)
        self.position.set_readout(frame, n_frames, f"t = {t:.3f}" if t is not None else "t = –")

    def edit_frame(self) -> None:
        """Open the frame field over the position readout (a click on it, Ctrl+G): Enter goes to the frame typed."""
        self.frame_field.open(self.ruler.current, self.ruler.n_frames, self.position)

    def set_play_range(self, play_range: PlayRange) -> None:
        """Show the play range ``(first, last)`` (None: none) on the ruler and in the range buttons' tips."""
        self.ruler.set_play_range(play_range)
        shown = self.ruler.play_range
        for key in ("clear_range", "zoom_range"):
            self.actions_by_key[key].setEnabled(shown is not None)
        what = "no play range" if shown is None else f"the play range is frames {shown[0] + 1}–{shown[1] + 1}"
        for key in ("set_in", "set_out", "clear_range"):
            action = self.actions_by_key[key]
            action.setToolTip(f"{action.text().replace('&', '')} ({action.shortcut().toString()}): {what}")

    def set_measured_fps(self, rate: float | None) -> None:
        """Show the frame rate playback achieves (None: paused, the last rate greyed)."""
        self.fps_meter.show_rate(rate, self.fps_spin.value())

    def set_playing(self, playing: bool) -> None:
        """Show the play or the pause icon on the play button."""
        icon = QStyle.StandardPixmap.SP_MediaPause if playing else QStyle.StandardPixmap.SP_MediaPlay
        self.buttons["play"].setIcon(self.style().standardIcon(icon))
