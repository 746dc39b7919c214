"""The timeline's readouts: the position (frame and time, click to type a frame) and the measured frame rate.

The position reads ``frame 12 / 240   t = 0.300``. A click on it (or Playback ▸ Go to frame, Ctrl+G) opens a
frame field over it, as the current-time display of After Effects does: type a frame number (1-based, as
shown) and Enter seeks; Escape or a click elsewhere leaves it without seeking. The field exists only while it
is open, so that Space and the arrow keys keep playing and stepping.
"""

from __future__ import annotations

from PySide6.QtCore import QRect, Qt, Signal
from PySide6.QtGui import QPainter, QPen
from PySide6.QtWidgets import QAbstractSpinBox, QApplication, QLabel, QSpinBox, QWidget

#: The position readout's hint, shown in the status bar while the pointer is over it.
POSITION_TIP = "Click to type a frame number (Ctrl+G); Enter goes there, Escape leaves the field"
METER_TIP = (
    "Frames per second actually shown while playing (over the last second); lower than the fps set when "
    "frames are still being computed or drawing is slow. Grey: the last playback's."
)


class FittingLabel(QLabel):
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


class PositionLabel(FittingLabel):
    """The frame and time readout; a click on it asks to type a frame (``clicked``). Framed while the pointer
    is over it, so that it shows it can be clicked. While the frame field covers its start
    (:meth:`make_room`), it shows the time alone, after the field."""

    clicked = Signal()

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self._hover = False
        self._time = ""
        self._room: int | None = None  # pixels the frame field covers, while it is open
        self.setCursor(Qt.CursorShape.IBeamCursor)
        self.setStatusTip(POSITION_TIP)

    def set_readout(self, frame: int, n_frames: int, time: str) -> None:
        """Show ``frame`` (0-based; shown 1-based) of ``n_frames`` and the ``time`` text (``t = 0.300``)."""
        self._time = time
        self.set_texts(f"frame {frame + 1} / {n_frames}   {time}", f"{frame + 1}/{n_frames}")

    def make_room(self, pixels: int | None) -> None:
        """Leave the first ``pixels`` to the frame field, the time after it (None: the whole readout again)."""
        self._room = pixels
        self.setIndent(-1 if pixels is None else pixels + 6)
        self._choose()

    def _choose(self) -> None:
        if self._room is None:
            super()._choose()
        else:
            self.setText(self._time)

    def enterEvent(self, event):  # noqa: D102, N802 - Qt API
        self._hover = True
        self.update()
        super().enterEvent(event)

    def leaveEvent(self, event):  # noqa: D102, N802 - Qt API
        self._hover = False
        self.update()
        super().leaveEvent(event)

    def mousePressEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.button() == Qt.MouseButton.LeftButton:
            self.clicked.emit()

    def paintEvent(self, event):  # noqa: D102, N802 - Qt API
        super().paintEvent(event)
        if self._hover and self._room is None:
            p = QPainter(self)
            width = min(self.width() - 1, self.fontMetrics().horizontalAdvance(self.text()) + 6)
            p.setPen(QPen(self.palette().mid().color(), 1))
            p.drawRoundedRect(QRect(0, 1, width, self.height() - 3), 3, 3)
            p.end()


class FrameField(QSpinBox):
    """The typed frame number, opened over the position readout by :meth:`open`: Enter emits ``committed``
    with the frame (0-based) and gives the keyboard back; Escape or leaving the field closes it unchanged."""

    committed = Signal(int)

    def __init__(self, parent: QWidget):
        super().__init__(parent)
        self.setPrefix("frame ")
        self.setKeyboardTracking(False)
        self.setButtonSymbols(QAbstractSpinBox.ButtonSymbols.NoButtons)
        self.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
        self.setAccelerated(True)
        self._back: QWidget | None = None  # where the keyboard was before
        self._over: QWidget | None = None  # the readout it covers
        self.hide()

    def open(self, frame: int, n_frames: int, over: QWidget) -> None:
        """Show the field over ``over`` with ``frame`` (0-based) selected, and give it the keyboard."""
        if not self.isVisible():
            self._back = QApplication.focusWidget()
        self.setRange(1, max(1, n_frames))
        self.setSuffix(f" / {max(1, n_frames)}")
        self.setValue(frame + 1)
        parent = self.parentWidget()
        assert parent is not None  # made with one
        top_left = over.mapTo(parent, over.rect().topLeft())
        width = min(max(self.sizeHint().width(), 60), parent.width() - top_left.x())
        height = max(over.height(), self.sizeHint().height())
        self.setGeometry(top_left.x(), top_left.y() + (over.height() - height) // 2, width, height)
        self._over = over
        if isinstance(over, PositionLabel):
            over.make_room(width)
        self.show()
        self.raise_()
        self.setFocus(Qt.FocusReason.OtherFocusReason)
        self.selectAll()

    def close_field(self) -> None:
        """Hide the field and give the keyboard back where it was (nowhere, when that widget is gone)."""
        back, self._back = self._back, None
        if self.hasFocus():
            if back is not None and back is not self and back.isVisible():
                back.setFocus(Qt.FocusReason.OtherFocusReason)
            else:
                self.clearFocus()
        self._hide()

    def _hide(self) -> None:
        self.hide()
        over, self._over = self._over, None
        if isinstance(over, PositionLabel):
            over.make_room(None)

    def keyPressEvent(self, event):  # noqa: D102, N802 - Qt API
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self.interpretText()
            frame = self.value() - 1
            self.close_field()
            self.committed.emit(frame)
        elif event.key() == Qt.Key.Key_Escape:
            self.close_field()
        else:
            super().keyPressEvent(event)

    def focusOutEvent(self, event):  # noqa: D102, N802 - Qt API
        super().focusOutEvent(event)
        if self.isVisible():
            self._back = None
            self._hide()


class FpsMeterLabel(QLabel):
    """``23.8 fps``: the frame rate playback achieves (:meth:`show_rate`), grey when paused."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.setFixedWidth(self.fontMetrics().horizontalAdvance("888.8 fps") + 6)
        self.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.setToolTip(METER_TIP)
        self.playing = False

    def show_rate(self, rate: float | None, target: float) -> None:
        """Show ``rate`` frames per second (None: playback paused, the last rate greyed); below 90 % of
        ``target`` (the fps set) it is drawn in amber."""
        self.playing = rate is not None
        if rate is None:
            self.setStyleSheet("color: grey")
            return
        self.setText(f"{rate:.1f} fps")
        self.setStyleSheet("color: #b06000" if rate < 0.9 * target else "")
