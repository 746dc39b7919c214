"""A keyframe's ease in and ease out, drawn: the small curve beside the *Ease* fields of the keyframe panel.

The curve is the morph's progress through the keyframe, from the middle of the segment before it to the
middle of the one after (x: time, y: how far along the path), as animation tools draw an ease: a straight
line where both factors are 1 (the smooth path's own velocity), flattening into the keyframe where the ease
in is below 1 and out of it where the ease out is. Each half is the cubic Hermite curve with slope 1 at its
far end and the keyframe's factor at the keyframe (:func:`ease_curve`); the dashed line is its slope (the
speed), which jumps at the keyframe where the two factors differ.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, QSize, Qt
from PySide6.QtGui import QColor, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QSizePolicy, QWidget

CURVE_COLOUR = QColor(30, 110, 220)
SPEED_COLOUR = QColor(200, 120, 0)
KEY_COLOUR = QColor(150, 150, 150)


def ease_curve(ease_in: float, ease_out: float, n: int = 33) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The drawn ease: times ``t`` in [-1, 1] (the keyframe at 0), progress ``y`` and its slope ``speed``.

    On [-1, 0] the cubic Hermite curve from (-1, -1) with slope 1 to (0, 0) with slope ``ease_in``; on [0, 1]
    from (0, 0) with slope ``ease_out`` to (1, 1) with slope 1. ``n`` samples per half (the keyframe twice,
    once for each side, so that a speed jump shows).
    """
    s = np.linspace(0.0, 1.0, n)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    before = -1.0 * h00 + 1.0 * h10 + 0.0 * h01 + ease_in * h11
    before_speed = -1.0 * d00 + 1.0 * d10 + ease_in * d11
    after = 0.0 * h00 + ease_out * h10 + 1.0 * h01 + 1.0 * h11
    after_speed = ease_out * d10 + 1.0 * d01 + 1.0 * d11
    t = np.concatenate([s - 1.0, s])
    return t, np.concatenate([before, after]), np.concatenate([before_speed, after_speed])


class EaseCurve(QWidget):
    """The ease curve of one keyframe (module docstring); :meth:`set_eases` updates it."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.eases = (1.0, 1.0)
        self.setSizePolicy(QSizePolicy.Policy.Fixed, QSizePolicy.Policy.Fixed)
        self.setToolTip(
            "Ease: the morph's progress through this keyframe (blue) and its speed (dashed); flat where it eases"
        )

    def sizeHint(self) -> QSize:  # noqa: D102, N802 - Qt API
        return QSize(64, 36)

    def set_eases(self, ease_in: float, ease_out: float) -> None:
        """Show these factors."""
        self.eases = (float(ease_in), float(ease_out))
        self.update()

    def paintEvent(self, event):  # noqa: D102, N802 - Qt API
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        box = QRectF(self.rect()).adjusted(2, 2, -2, -2)
        p.fillRect(box, QColor(250, 250, 250))
        p.setPen(QPen(KEY_COLOUR, 1.0, Qt.PenStyle.DotLine))
        p.drawLine(QPointF(box.center().x(), box.top()), QPointF(box.center().x(), box.bottom()))
        t, y, speed = ease_curve(*self.eases)

        def at(tt, yy):  # t in [-1, 1] across, y in [-1, 1] (speed in [0, 2]) up
            return QPointF(box.left() + (tt + 1) / 2 * box.width(), box.bottom() - (yy + 1) / 2 * box.height())

        for values, colour, style in ((speed - 1.0, SPEED_COLOUR, Qt.PenStyle.DashLine), (y, CURVE_COLOUR, None)):
            path = QPainterPath(at(t[0], values[0]))
            for tt, yy in zip(t[1:], values[1:]):
                path.lineTo(at(tt, yy))
            pen = QPen(colour, 1.5)
            if style is not None:
                pen.setStyle(style)
            p.setPen(pen)
            p.drawPath(path)
        p.end()


__all__ = ["EaseCurve", "ease_curve"]
