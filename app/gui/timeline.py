"""The timeline: a ruler with keyframe ticks, a strip showing which frames are computed (with red ticks at
the frames whose outline crosses itself), a scrubbable playhead, and the transport controls (play/pause,
loop, ping-pong, fps, frame count)."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSignalBlocker, QSize, Qt, Signal
from PySide6.QtGui import QColor, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import (
    QCheckBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QSizePolicy,
    QSpinBox,
    QStyle,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from .option_ranges import set_range

READY_COLOUR = QColor(70, 170, 90)
PENDING_COLOUR = QColor(205, 205, 205)
PLAYHEAD_COLOUR = QColor(220, 40, 40)
KEY_COLOUR = QColor(240, 170, 0)
CROSSING_COLOUR = QColor(200, 0, 0)
RULER_TIP = "Click or drag to scrub; green: frames computed"
#: Pixels between the ruler's edges and its first and last frame (room for the speed plot's y axis on the left).
MARGIN_LEFT, MARGIN_RIGHT = 40, 12


#: a press this close (pixels) to a keyframe tick drags the keyframe instead of scrubbing
TICK_GRAB_PX = 6


class TimelineRuler(QWidget):
    """Frame ruler; click or drag to scrub (``frameRequested(int)``). Dragging a keyframe tick moves that
    keyframe in time: ``keyframeMoved(k, position)`` on release, with ``position`` in frames: snapped to a
    frame and held at least a frame from the keyframes before and after it (the times stay increasing). Where
    the playhead and a tick are both under the press, the playhead wins: the press scrubs."""

    frameRequested = Signal(int)
    keyframeMoved = Signal(int, float)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.n_frames = 1
        self.current = 0
        self.ready = np.zeros(1, bool)
        self.crossing = np.zeros(1, bool)  # frames whose outline crosses itself (red ticks on the strip)
        self.key_frames: list[float] = []  # keyframe positions in (fractional) frame units
        self.key_names: list[str] = []
        self.dragging: int | None = None  # the keyframe tick being dragged
        self.setMinimumHeight(54)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.setMouseTracking(False)
        self.setToolTip(RULER_TIP)

    def set_frames(self, n_frames: int, ready=None, crossing=None) -> None:
        """Frame count and (optionally) which frames are ready and which cross themselves (else none)."""
        self.n_frames = max(1, int(n_frames))
        self.ready = np.zeros(self.n_frames, bool) if ready is None else np.asarray(ready, bool).copy()
        self.set_crossing(crossing)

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
        """Move the playhead."""
        self.current = int(frame)
        self.update()

    def set_keyframes(self, positions, names) -> None:
        """Keyframe ticks at fractional frame ``positions`` labelled with ``names``."""
        self.key_frames = [float(p) for p in positions]
        self.key_names = list(names)
        self.update()

    # ------------------------------------------------------------------------------------------ geometry
    def _x(self, frame: float) -> float:
        left, right = MARGIN_LEFT, self.width() - MARGIN_RIGHT
        return left + (right - left) * (frame / max(1, self.n_frames - 1))

    def frame_at(self, x: float) -> int:
        """The frame under the widget x coordinate ``x``."""
        left, right = MARGIN_LEFT, self.width() - MARGIN_RIGHT
        f = (x - left) / max(1, right - left) * (self.n_frames - 1)
        return int(max(0, min(self.n_frames - 1, round(f))))

    def position_at(self, x: float) -> float:
        """The fractional frame under the widget x coordinate ``x`` (clamped to the ruler)."""
        left, right = MARGIN_LEFT, self.width() - MARGIN_RIGHT
        f = (x - left) / max(1, right - left) * (self.n_frames - 1)
        return float(max(0.0, min(self.n_frames - 1.0, f)))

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
        frame = float(round(self.position_at(x)))
        return float(min(max(frame, np.ceil(low)), max(np.floor(high), np.ceil(low))))

    def mousePressEvent(self, event):  # noqa: D102
        if event.button() == Qt.MouseButton.LeftButton:
            x = event.position().x()
            on_playhead = abs(self._x(self.current) - x) <= TICK_GRAB_PX
            self.dragging = None if on_playhead else self.tick_at(x)
            if self.dragging is None:
                self.frameRequested.emit(self.frame_at(event.position().x()))
            else:
                self.setCursor(Qt.CursorShape.SizeHorCursor)

    def mouseMoveEvent(self, event):  # noqa: D102
        if not event.buttons() & Qt.MouseButton.LeftButton:
            return
        if self.dragging is None:
            self.frameRequested.emit(self.frame_at(event.position().x()))
        else:
            self.key_frames[self.dragging] = self.drag_position(self.dragging, event.position().x())  # it follows
            self.update()

    def mouseReleaseEvent(self, event):  # noqa: D102
        if self.dragging is not None and event.button() == Qt.MouseButton.LeftButton:
            k, self.dragging = self.dragging, None
            self.unsetCursor()
            self.keyframeMoved.emit(k, self.drag_position(k, event.position().x()))

    def paintEvent(self, event):  # noqa: D102
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        w, h = self.width(), self.height()
        p.fillRect(self.rect(), QColor(248, 248, 248))
        strip_top, strip_h = h - 14, 8
        # the readiness strip
        n = self.n_frames
        if len(self.ready) == n:
            step = (self._x(1) - self._x(0)) if n > 1 else w - MARGIN_LEFT - MARGIN_RIGHT
            for k in range(n):
                x0 = self._x(k) - step / 2
                p.fillRect(
                    QRectF(x0, strip_top, step + 0.6, strip_h), READY_COLOUR if self.ready[k] else PENDING_COLOUR
                )
        # red ticks where the outline crosses itself, over the strip and a little above it
        if len(self.crossing) == n and self.crossing.any():
            step = (self._x(1) - self._x(0)) if n > 1 else w - MARGIN_LEFT - MARGIN_RIGHT
            width = max(2.0, 0.8 * step)
            for i in np.flatnonzero(self.crossing):
                p.fillRect(QRectF(self._x(int(i)) - width / 2, strip_top - 4, width, strip_h + 6), CROSSING_COLOUR)
        # frame ticks
        p.setPen(QPen(QColor(150, 150, 150), 1))
        major = max(1, int(10 ** np.floor(np.log10(max(1, n / 4)))))
        minor = max(1, major // 5) if n / major < 12 else major
        for number in range(minor, n + 1, minor):  # frames are numbered from 1 in the interface
            x = self._x(number - 1)
            tall = number % major == 0
            p.drawLine(QPointF(x, strip_top - (10 if tall else 5)), QPointF(x, strip_top - 1))
            if tall:
                p.drawText(QRectF(x - 20, strip_top - 26, 40, 14), Qt.AlignmentFlag.AlignCenter, str(number))
        # keyframe ticks (diamonds) with names
        p.setPen(QPen(QColor(120, 80, 0), 1))
        for pos, name in zip(self.key_frames, self.key_names + [""] * len(self.key_frames)):
            x = self._x(pos)
            diamond = QPolygonF([QPointF(x, 2), QPointF(x + 5, 7), QPointF(x, 12), QPointF(x - 5, 7)])
            p.setBrush(KEY_COLOUR)
            p.drawPolygon(diamond)
            p.drawLine(QPointF(x, 12), QPointF(x, strip_top + strip_h))
            if x + 6 + p.fontMetrics().horizontalAdvance(name) > w:  # no room on the right: label on the left
                p.drawText(QRectF(x - 96, 0, 90, 14), Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter, name)
            else:
                p.drawText(QRectF(x + 6, 0, 90, 14), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, name)
        # playhead
        x = self._x(self.current)
        p.setPen(QPen(PLAYHEAD_COLOUR, 2))
        p.drawLine(QPointF(x, 0), QPointF(x, h))
        p.setBrush(PLAYHEAD_COLOUR)
        p.drawPolygon(QPolygonF([QPointF(x - 6, 0), QPointF(x + 6, 0), QPointF(x, 8)]))
        p.end()


class _FittingLabel(QLabel):
    """A label with a long and a short text: the long one when it fits, else the short one (a narrow window)."""

    def set_texts(self, full: str, short: str) -> None:
        self._full, self._short = full, short
        self._choose()

    def _choose(self) -> None:
        fits = self.fontMetrics().horizontalAdvance(self._full) <= self.width()
        self.setText(self._full if fits else self._short)
        self.setToolTip(self._full)

    def resizeEvent(self, event):  # noqa: D102, N802 - Qt API
        super().resizeEvent(event)
        self._choose()


class TimelinePanel(QWidget):
    """The ruler plus the transport bar.

    Signals
    -------
    frameRequested(int)
        Scrub or a transport button asked for a frame.
    playToggled()
    stepRequested(int)
        One frame back (-1) or forward (+1).
    keyframeStepRequested(int)
        Previous (-1) or next (+1) keyframe.
    loopChanged(bool), pingPongChanged(bool), fpsChanged(float), framesChanged(int) (0: auto)
    """

    frameRequested = Signal(int)
    playToggled = Signal()
    stepRequested = Signal(int)
    keyframeStepRequested = Signal(int)
    loopChanged = Signal(bool)
    pingPongChanged = Signal(bool)
    fpsChanged = Signal(float)
    framesChanged = Signal(int)

    def __init__(self, parent=None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 2, 4, 2)
        layout.setSpacing(2)
        self.ruler = TimelineRuler()
        self.ruler.frameRequested.connect(self.frameRequested)
        layout.addWidget(self.ruler)

        bar = QHBoxLayout()
        self.buttons = {}
        sp = QStyle.StandardPixmap
        for key, icon, text, tip, slot in (
            ("first", sp.SP_MediaSkipBackward, "", "First frame (Home)", lambda: self.frameRequested.emit(0)),
            ("prev_key", None, "◆◀", "Previous keyframe (Shift+Left)", lambda: self.keyframeStepRequested.emit(-1)),
            ("prev", sp.SP_MediaSeekBackward, "", "Previous frame (Left)", lambda: self.stepRequested.emit(-1)),
            ("play", sp.SP_MediaPlay, "", "Play/pause (Space)", self.playToggled.emit),
            ("next", sp.SP_MediaSeekForward, "", "Next frame (Right)", lambda: self.stepRequested.emit(1)),
            ("next_key", None, "▶◆", "Next keyframe (Shift+Right)", lambda: self.keyframeStepRequested.emit(1)),
            (
                "last",
                sp.SP_MediaSkipForward,
                "",
                "Last frame (End)",
                lambda: self.frameRequested.emit(self.ruler.n_frames - 1),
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
        self.position = _FittingLabel()
        self.position.set_texts("frame 1 / 1   t = 0.000", "1/1")
        # shown whole when there is room; on a narrow window it gives way to the controls
        self.position.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.position.setMinimumWidth(60)
        bar.addSpacing(8)
        bar.addWidget(self.position, 1)
        self.loop_check = QCheckBox("Loop")
        self.loop_check.setToolTip("Playback starts again at the end")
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
        # the playback options: beside the buttons where there is room, on a row of their own on a narrow
        # window (a 1024 px screen with both side panels whole), so that the timeline never forces the width
        self.options = QWidget()
        options = QHBoxLayout(self.options)
        options.setContentsMargins(0, 0, 0, 0)
        for w in (self.loop_check, self.ping_pong_check, self.fps_spin, self.frames_spin):
            w.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
            options.addWidget(w)
        self.bar, self.second_row = bar, QHBoxLayout()
        self.second_row.addStretch(1)
        bar.addWidget(self.options)
        layout.addLayout(bar)
        layout.addLayout(self.second_row)

    def minimumSizeHint(self) -> QSize:  # noqa: D102, N802 - Qt API: as narrow as the buttons alone
        hint = super().minimumSizeHint()
        if self.options.parentWidget() is self and self.bar.indexOf(self.options) >= 0:
            hint.setWidth(max(0, hint.width() - self.options.minimumSizeHint().width()))
        return hint

    def resizeEvent(self, event):  # noqa: D102, N802 - Qt API
        super().resizeEvent(event)
        buttons = sum(b.sizeHint().width() for b in self.buttons.values()) + 8 + self.position.minimumWidth()
        one_row = self.width() >= buttons + self.options.sizeHint().width() + 24
        if one_row and self.second_row.indexOf(self.options) >= 0:
            self.second_row.removeWidget(self.options)
            self.bar.addWidget(self.options)
        elif not one_row and self.bar.indexOf(self.options) >= 0:
            self.bar.removeWidget(self.options)
            self.second_row.insertWidget(0, self.options)

    def axis_margins(self) -> tuple[int, int]:
        """Pixels from this panel's left and right edges to the ruler's first and last frame.

        The speed plot above uses them for its time axis, so that a time sits at the same x in both.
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
        time = f"t = {t:.3f}" if t is not None else "t = –"
        self.position.set_texts(f"frame {frame + 1} / {n_frames}   {time}", f"{frame + 1}/{n_frames}")

    def set_playing(self, playing: bool) -> None:
        """Show the play or the pause icon on the play button."""
        icon = QStyle.StandardPixmap.SP_MediaPause if playing else QStyle.StandardPixmap.SP_MediaPlay
        self.buttons["play"].setIcon(self.style().standardIcon(icon))
