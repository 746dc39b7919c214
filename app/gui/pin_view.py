"""The pin editor's panels: where they sit in the widget, and the zoom and pan of each.

The editor shows keyframe A, the morph's in-between and keyframe B (:func:`panel_rects` arranges them in a
row, or A and B above the in-between when the widget is too narrow for three columns). Each panel fits its
picture into its rectangle; a :class:`PanelView` zooms and pans that fitted picture, in widget pixels
relative to the panel's centre. :class:`PinViews` holds the views of all panels, *linked* (one view shared by
every panel, the default: corresponding points of two similar keyframes stay side by side while one zooms
into a detail) or separate (a keyframe much smaller than the other is zoomed on its own).

The conventions are the main canvas's (:mod:`app.gui.canvas`): the wheel zooms about the pointer by
:data:`~app.gui.canvas.WHEEL_ZOOM` a step within :data:`~app.gui.canvas.ZOOM_RANGE`; a drag with the middle
button, or with the left one while Space or Alt is held, pans; F or a double-click on the background fits.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QPainter, QPen, QTransform

from .canvas import WHEEL_ZOOM, ZOOM_RANGE

__all__ = ["WHEEL_ZOOM", "ZOOM_RANGE", "PanelView", "PinViews", "paint_pin", "paint_title", "panel_rects"]

PIN_COLOUR = QColor(20, 20, 20)
SELECTED_COLOUR = QColor(255, 200, 0)
PENDING_COLOUR = QColor(0, 150, 255)
PANEL_COLOUR = QColor(246, 246, 246)


@dataclass(frozen=True)
class PanelView:
    """The zoom and pan of one panel over its fitted picture.

    Attributes
    ----------
    zoom : float
        Relative to the fitted picture (1: fitted), within :data:`ZOOM_RANGE`.
    pan_x, pan_y : float
        Widget pixels the panel's centre moved by.
    """

    zoom: float = 1.0
    pan_x: float = 0.0
    pan_y: float = 0.0

    @property
    def is_fit(self) -> bool:
        """True for the fitted view (no zoom, no pan)."""
        return self == PanelView()

    def transform(self, rect: QRectF) -> QTransform:
        """Widget coordinates of the fitted picture -> widget coordinates of the view, for the panel ``rect``:
        ``x -> c + pan + zoom (x - c)`` with ``c`` the centre of ``rect``."""
        c = rect.center()
        z = self.zoom
        return QTransform(z, 0.0, 0.0, z, c.x() * (1 - z) + self.pan_x, c.y() * (1 - z) + self.pan_y)

    def zoomed(self, factor: float, about: QPointF, rect: QRectF) -> PanelView:
        """This view zoomed by ``factor`` (clamped to :data:`ZOOM_RANGE`), the widget point ``about`` staying
        where it is in the panel ``rect``."""
        zoom = min(ZOOM_RANGE[1], max(ZOOM_RANGE[0], self.zoom * factor))
        ratio = zoom / self.zoom
        rx, ry = about.x() - rect.center().x(), about.y() - rect.center().y()
        # c + pan' + zoom' (x - c) = about for the x that c + pan + zoom (x - c) put there
        return PanelView(zoom, rx - ratio * (rx - self.pan_x), ry - ratio * (ry - self.pan_y))

    def panned(self, dx: float, dy: float) -> PanelView:
        """This view moved by ``(dx, dy)`` widget pixels."""
        return replace(self, pan_x=self.pan_x + dx, pan_y=self.pan_y + dy)


class PinViews:
    """The views of ``count`` panels: one shared view while :attr:`linked`, else one each.

    Zooming or panning panel ``side`` changes the shared view (every panel follows, about the same position
    relative to its centre) or only that panel's own.
    """

    def __init__(self, count: int = 3):
        self.linked = True
        self._shared = PanelView()
        self._own = [PanelView()] * count
        self._last = 0  # the panel zoomed or panned last: its view is the shared one when linked again

    def of(self, side: int) -> PanelView:
        """The view of panel ``side``."""
        return self._shared if self.linked else self._own[side]

    def set(self, side: int, view: PanelView) -> None:
        """Give panel ``side`` (every panel, when linked) the view ``view``."""
        self._last = side
        if self.linked:
            self._shared = view
        else:
            self._own[side] = view

    def zoom(self, side: int, factor: float, about: QPointF, rect: QRectF) -> None:
        """Zoom panel ``side`` (of rectangle ``rect``) by ``factor`` about the widget point ``about``."""
        self.set(side, self.of(side).zoomed(factor, about, rect))

    def pan(self, side: int, dx: float, dy: float) -> None:
        """Move panel ``side``'s picture by ``(dx, dy)`` widget pixels."""
        self.set(side, self.of(side).panned(dx, dy))

    def fit(self) -> None:
        """Every panel fitted again."""
        self._shared = PanelView()
        self._own = [PanelView()] * len(self._own)

    def set_linked(self, on: bool) -> None:
        """Link the views (all take the view of the panel used last) or separate them (each keeps the view
        it shows)."""
        if on and not self.linked:
            self._shared = self._own[self._last]
        elif not on and self.linked:
            self._own = [self._shared] * len(self._own)
        self.linked = bool(on)

    @property
    def is_fit(self) -> bool:
        """True when every panel shows its fitted picture."""
        return self._shared.is_fit if self.linked else all(v.is_fit for v in self._own)


def panel_rects(width: float, height: float, count: int, margin: float, gap: float = 0.0) -> list[QRectF]:
    """The rectangles of the editor's panels in a widget of ``width`` x ``height``, in side order.

    ``count`` 2: A and B side by side. ``count`` 3: A, the in-between, B in a row, or A and B above the
    in-between (centred), whichever gives the larger square cell; ``margin`` is left inside every cell and
    ``gap`` more below the in-between (room for its slider).
    """
    if count == 2:
        half = width / 2.0
        return [QRectF(k * half + margin, margin, half - 2 * margin, height - 2 * margin) for k in (0, 1)]
    third = width / 3.0
    row = min(third, height - gap)
    grid = min(width / 2.0, (height - gap) / 2.0)

    def cell(x: float, y: float, w: float, h: float) -> QRectF:
        return QRectF(x + margin, y + margin, max(w - 2 * margin, 1.0), max(h - 2 * margin, 1.0))

    if row >= grid:
        a, b = cell(0, 0, third, height), cell(2 * third, 0, third, height)
        return [a, b, cell(third, 0, third, height - gap)]
    half_w, half_h = width / 2.0, height / 2.0
    top = half_h - gap / 2.0
    return [cell(0, 0, half_w, top), cell(half_w, 0, half_w, top), cell(half_w / 2.0, top, half_w, half_h - gap / 2.0)]


def paint_pin(
    p: QPainter, q: QPointF, label: str, selected: bool = False, square: bool = False, hollow: bool = False
) -> None:
    """A pin's end at the widget point ``q``, numbered ``label``: a disc (a square for an interior pin), yellow
    when selected; ``hollow`` (white, ringed) for a pin shown where the morph takes it, not a handle."""
    p.setPen(QPen(PIN_COLOUR, 2.0) if hollow else QPen(QColor("white"), 1.5))
    p.setBrush(QColor("white") if hollow else SELECTED_COLOUR if selected else PIN_COLOUR)
    if square:
        p.drawRect(QRectF(q.x() - 6, q.y() - 6, 12, 12))
    else:
        radius = 5.5 if hollow else 6.5
        p.drawEllipse(q, radius, radius)
    box = QRectF(q.x() + 6, q.y() - 22, 30, 18)
    p.setPen(QColor("black") if selected else QColor(20, 20, 20))
    p.drawText(box, Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, label)


def paint_title(p: QPainter, rect: QRectF, title: str | list[str], zoom: float = 1.0) -> None:
    """A panel's title in its top left corner (with the zoom when not fitted) on a light box that keeps it
    readable over a zoomed picture; of several titles (longest first) the first that fits the panel's width,
    else the last cut short."""
    titles = [title] if isinstance(title, str) else list(title)
    font = QFont(p.font())
    font.setBold(False)
    p.setFont(font)
    metrics = p.fontMetrics()
    room = int(rect.width() - 10)
    texts = [t if abs(zoom - 1.0) < 1e-6 else f"{t} · {100 * zoom:.0f} %" for t in titles]
    text = next((t for t in texts if metrics.horizontalAdvance(t) <= room), texts[-1])
    text = metrics.elidedText(text, Qt.TextElideMode.ElideRight, room)
    box = QRectF(rect.left(), rect.top(), metrics.horizontalAdvance(text) + 10, metrics.height() + 4)
    background = QColor(PANEL_COLOUR)
    background.setAlpha(210)
    p.fillRect(box, background)
    p.setPen(QColor(60, 60, 60))
    p.drawText(box.adjusted(4, 0, 0, 0), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, text)
