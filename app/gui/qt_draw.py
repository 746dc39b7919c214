"""Small Qt drawing helpers shared by the widgets: numpy -> QImage/QPainterPath, thumbnails."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPainterPath, QPen, QPixmap
from PySide6.QtWidgets import QLabel

OUTLINE_COLOUR = QColor(236, 0, 140)  # magenta: visible over black, white and photos
WARNING_COLOUR = QColor(230, 150, 0)
MIRROR_HINT_COLOUR = QColor(30, 110, 220)  # the "faces the other way" badge
ERROR_COLOUR = QColor(200, 30, 30)


def rgba_to_qimage(rgba: np.ndarray) -> QImage:
    """A QImage (own copy) of an (H, W, 4) uint8 straight-RGBA array."""
    a = np.ascontiguousarray(rgba, dtype=np.uint8)
    h, w = a.shape[:2]
    return QImage(a.data, w, h, 4 * w, QImage.Format.Format_RGBA8888).copy()


def outline_path(xy, transform=None) -> QPainterPath:
    """A closed QPainterPath through the points ``xy`` (N, 2), optionally mapped by a QTransform."""
    path = QPainterPath()
    pts = np.asarray(xy, float)
    if len(pts) < 2:
        return path
    path.moveTo(QPointF(pts[0, 0], pts[0, 1]))
    for x, y in pts[1:]:
        path.lineTo(QPointF(x, y))
    path.closeSubpath()
    return path if transform is None else transform.map(path)


def frame_path(xy, layout=None, transform=None) -> QPainterPath:
    """:func:`outline_path` of a frame of one outline, or (with a
    :class:`~shapes_core.boundary_layout.BoundaryLayout`) of its boundaries as subpaths, filled by the winding
    rule (outer boundaries and holes run opposite ways)."""
    if layout is None:
        return outline_path(xy, transform)
    return boundaries_path(layout.split(np.asarray(xy, float)), transform)


def boundaries_path(boundaries, transform=None) -> QPainterPath:
    """One QPainterPath of several closed boundaries (parts and holes), winding fill."""
    path = QPainterPath()
    for b in boundaries:
        path.addPath(outline_path(b))
    path.setFillRule(Qt.FillRule.WindingFill)
    return path if transform is None else transform.map(path)


def artwork_boundaries(artwork) -> list[np.ndarray]:
    """Every boundary of an :class:`~shapes_core.topology.Artwork` (parts, then their holes)."""
    return [outline for outline, _role, _part in artwork.boundaries()]


def hint_label(lines: int = 2) -> QLabel:
    """A hint line for an editor: wraps, and keeps the height of ``lines`` lines whatever it says, so the
    editor below does not jump when a message wraps onto a second line."""
    label = QLabel()
    label.setWordWrap(True)
    label.setMinimumHeight(lines * label.fontMetrics().lineSpacing() + 4)
    label.setContentsMargins(6, 0, 6, 0)
    return label


def thumbnail(
    image: np.ndarray | None, outline, size: int, status: str = "ok", warnings: bool = False, mirror_hint: bool = False
) -> QPixmap:
    """A square thumbnail of a keyframe: the image, its outline over it, a warning or error badge, and the
    blue mirror badge (a left-right arrow, top left) when the keyframe seems to face the other way.

    Parameters
    ----------
    image : ndarray (H, W, 4) uint8 or None
    outline : ndarray (M, 2), list of them, or None
        In image pixel coordinates: the outline, or every boundary of the keyframe's parts and holes.
    size : int
        Side of the thumbnail in pixels.
    status : {"ok", "pending", "error"}
    warnings : bool
        Draw the warning badge.
    mirror_hint : bool
        Draw the mirror badge.
    """
    pix = QPixmap(size, size)
    pix.fill(QColor(250, 250, 250))
    p = QPainter(pix)
    p.setRenderHint(QPainter.RenderHint.Antialiasing)
    p.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform)
    if image is not None:
        h, w = image.shape[:2]
        scale = min(size / w, size / h)
        ox, oy = (size - w * scale) / 2, (size - h * scale) / 2
        p.drawImage(QRectF(ox, oy, w * scale, h * scale), rgba_to_qimage(image))
        if outline is not None:
            p.save()
            p.translate(ox, oy)
            p.scale(scale, scale)
            pen = QPen(OUTLINE_COLOUR, 2.0)
            pen.setCosmetic(True)
            p.setPen(pen)
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawPath(outline_path(outline) if isinstance(outline, np.ndarray) else boundaries_path(outline))
            p.restore()
    if status == "pending":
        p.setPen(QColor(90, 90, 90))
        p.drawText(QRectF(0, 0, size, size), Qt.AlignmentFlag.AlignCenter, "…")
    badge = ERROR_COLOUR if status == "error" else WARNING_COLOUR if warnings else None
    if badge is not None:
        r = max(8, size // 6)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(badge)
        p.drawEllipse(QRectF(size - r - 3, 3, r, r))
        p.setPen(QColor("white"))
        font = p.font()
        font.setBold(True)
        font.setPixelSize(int(r * 0.8))
        p.setFont(font)
        p.drawText(QRectF(size - r - 3, 3, r, r), Qt.AlignmentFlag.AlignCenter, "×" if status == "error" else "!")
    if mirror_hint:
        _mirror_badge(p, QRectF(3, 3, max(10, size // 5), max(10, size // 5)))
    p.end()
    return pix


def _mirror_badge(p: QPainter, rect: QRectF) -> None:
    """A blue disc with a white double-headed horizontal arrow (drawn, so it needs no font glyph)."""
    p.save()
    p.setPen(Qt.PenStyle.NoPen)
    p.setBrush(MIRROR_HINT_COLOUR)
    p.drawEllipse(rect)
    pen = QPen(QColor("white"), max(1.2, rect.width() / 9))
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    p.setPen(pen)
    c, w = rect.center(), rect.width()
    left, right, head = c.x() - 0.3 * w, c.x() + 0.3 * w, 0.14 * w
    p.drawLine(QPointF(left, c.y()), QPointF(right, c.y()))
    for x, sign in ((left, 1), (right, -1)):
        p.drawLine(QPointF(x, c.y()), QPointF(x + sign * head, c.y() - head))
        p.drawLine(QPointF(x, c.y()), QPointF(x + sign * head, c.y() + head))
    p.restore()


def hue_colours(n: int, saturation: int = 220, value: int = 235) -> list[QColor]:
    """``n`` colours around the hue wheel (index i gets hue i / n), for the correspondence band."""
    return [QColor.fromHsv(int(360 * i / max(1, n)) % 360, saturation, value) for i in range(n)]
