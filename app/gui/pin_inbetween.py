"""The pin editor's third panel: the morph's in-between of the pair being pinned, and where the pins go.

:class:`InBetween` takes the frame from the session's :class:`~app.gui.frame_cache.FrameCache` (nothing is
computed here): of the frames strictly inside the pair's segment, the one nearest the chosen fraction of
it (the middle at first; the panel's slider picks another). While a new morph is being fitted, or the frame is
not computed yet, it keeps the last frame it showed, dimmed, with the reason (:data:`COMPUTING_MORPH`,
:data:`COMPUTING_FRAME`). :class:`PinEditorListener` tells the editor when the session's morph or frames
change, as they reach the main canvas.

Colours: a point of the in-between at morph parameter ``tau`` (sample k of every keyframe at ``tau = k``,
:mod:`shapes_core.keyframe_detail`) gets the hue ``tau / N``, the hue of the matched points of A and B in
their correspondence bands; an outline pin is drawn at the parameter of its ends blended as the frame
blends the keyframes (:func:`morphed_pins`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPen

from .qt_draw import frame_path
from .session import SessionListener

#: why the panel shows a dimmed frame (or none)
COMPUTING_MORPH = "Computing the morph…"
COMPUTING_FRAME = "Computing this frame…"
NO_MORPH = "No morph yet"
NOT_THIS_PAIR = "The morph does not go from A straight to B"
FAILED = "The morph failed (see the status bar)"
#: a pin end farther than this (image pixels) from the main outline of the morph's chain is not followed
ON_OUTLINE_PX = 2.0


@dataclass
class InBetweenFrame:
    """What the in-between panel shows.

    Attributes
    ----------
    outline : ndarray of shape (P, 2) or None
        The frame (frame pixel coordinates), as the session's frame cache holds it.
    frame : int or None
        Its index in the frame cache (of a dimmed frame: the index of the frame awaited).
    hues : list of ndarray or None
        Per boundary of the frame, the hue (in [0, 1)) of each point; None: by point index.
    pins : list of (str, (float, float))
        The outline pins' labels and where they are in the frame.
    message : str
        Empty when the frame is the current morph's; otherwise why it is dimmed (or missing).
    choices : tuple of int
        The segment's frames the slider picks from; ``frame`` is one of them (when there is a frame).
    """

    outline: np.ndarray | None = None
    frame: int | None = None
    hues: list[np.ndarray] | None = None
    pins: list[tuple[str, tuple[float, float]]] = field(default_factory=list)
    message: str = NO_MORPH
    choices: tuple[int, ...] = ()
    frame_size: tuple[int, int] = (400, 400)
    layout: Any = None
    fraction: float = 0.5

    @property
    def stale(self) -> bool:
        """True when the frame shown is not (yet) the current morph's."""
        return bool(self.message)


class InBetween:
    """The in-between of a pair of keyframes, from ``session``'s frames (see the module docstring)."""

    def __init__(self, session):
        self.session = session
        #: where in the segment the frame is, 0 (A) to 1 (B)
        self.fraction = 0.5
        self._last: InBetweenFrame | None = None
        self._pair: tuple[int, int] | None = None

    def segment(self, uid_a: int, uid_b: int) -> tuple[int, float, float] | None:
        """``(i, t_a, t_b)``: the pair is keyframes i and i + 1 of the fitted morph, at those times; None when
        the morph does not go from ``uid_a`` straight to ``uid_b``."""
        fit, uids = self.session.fit, self.session.fit_uids
        if fit is None or uid_a not in uids:
            return None
        i = uids.index(uid_a)
        if i + 1 >= len(uids) or uids[i + 1] != uid_b:
            return None
        times = np.asarray(fit.morph.times, float)
        return i, float(times[i]), float(times[i + 1])

    def choose(self, uid_a: int, uid_b: int, frame: int) -> None:
        """Show frame ``frame`` of the segment from now on (kept as its fraction of the segment)."""
        seg, cache = self.segment(uid_a, uid_b), self.session.cache
        if seg is not None and cache is not None and 0 <= frame < len(cache) and seg[2] > seg[1]:
            self.fraction = float(np.clip((cache.times[frame] - seg[1]) / (seg[2] - seg[1]), 0.0, 1.0))

    def lookup(self, uid_a: int, uid_b: int, pins=()) -> InBetweenFrame:
        """The frame to show for the pair ``uid_a`` -> ``uid_b`` whose outline pins are ``pins``."""
        session = self.session
        if self._pair != (uid_a, uid_b):
            self._pair, self._last = (uid_a, uid_b), None
        busy = session.morph_scheduled or session.fitting
        seg, cache = self.segment(uid_a, uid_b), session.cache
        if seg is None or cache is None or not len(cache):
            if busy:
                return self._dimmed(COMPUTING_MORPH)
            return self._dimmed(NO_MORPH if session.fit is None else NOT_THIS_PAIR)
        i, t_a, t_b = seg
        choices = segment_frames(cache.times, t_a, t_b)
        target = t_a + self.fraction * (t_b - t_a)
        frame = int(choices[np.argmin(np.abs(cache.times[choices] - target))])
        outline = cache.get(frame)
        if outline is None:  # the new morph's frame is not computed yet: the last one, dimmed
            return self._dimmed(COMPUTING_MORPH if busy else COMPUTING_FRAME, tuple(int(c) for c in choices), frame)
        fit = session.fit
        assert fit is not None  # segment() is None without a fitted morph
        morph = fit.morph
        rings, hues = frame_hues(morph, outline)
        size = morph.frame_size
        self._last = InBetweenFrame(
            outline=outline,
            frame=frame,
            hues=hues,
            pins=morphed_pins(morph, i, pins, rings, hues, blend_weight(morph, i, float(cache.times[frame]))),
            # a frame of the morph being replaced (or of the last good one) is shown dimmed, with the reason
            message=COMPUTING_MORPH if busy else FAILED if session.morph_error is not None else "",
            choices=tuple(int(c) for c in choices),
            frame_size=(int(size[0]), int(size[1])),
            layout=getattr(morph, "layout", None),
            fraction=(float(cache.times[frame]) - t_a) / (t_b - t_a) if t_b > t_a else 0.0,
        )
        return self._last

    def _dimmed(self, message: str, choices: tuple[int, ...] = (), frame: int | None = None) -> InBetweenFrame:
        """The last frame shown (if any) with ``message``; the slider offers ``choices`` at ``frame``."""
        last = self._last or InBetweenFrame()
        return InBetweenFrame(
            outline=last.outline,
            frame=frame if choices else last.frame,
            hues=last.hues,
            pins=last.pins,
            message=message,
            choices=choices or last.choices,
            frame_size=last.frame_size,
            layout=last.layout,
            fraction=self.fraction,
        )


def segment_frames(times: np.ndarray, t_a: float, t_b: float) -> np.ndarray:
    """Indices of the frames at ``times`` strictly between ``t_a`` and ``t_b`` (with none there: those at
    the ends too; with none either: the frame nearest the middle)."""
    times = np.asarray(times, float)
    eps = 1e-9 * max(1.0, abs(t_b - t_a))
    inside = np.flatnonzero((times > t_a + eps) & (times < t_b - eps))
    if inside.size:
        return inside
    ends = np.flatnonzero((times >= t_a - eps) & (times <= t_b + eps))
    return ends if ends.size else np.array([int(np.argmin(np.abs(times - (t_a + t_b) / 2)))])


def _main_morph(morph):
    """The :class:`~shapes_core.morph.Morph` of the main part (an artwork morph's first track), and whether
    its points run backwards in the frames."""
    tracks = getattr(morph, "morphs", None)
    if tracks:
        return tracks[0], bool(getattr(morph, "flipped", [False])[0])
    return morph, False


def frame_hues(morph, outline: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray] | None]:
    """The boundaries of a frame of ``morph`` and, per boundary, each point's hue: the main outline's by
    morph parameter (``tau / N``, as the keyframes' bands), the other parts' and holes' by point index (as
    the canvas's correspondence overlay); None for hues when the frame's points cannot be told apart."""
    layout = getattr(morph, "layout", None)
    rings = [np.asarray(outline, float)] if layout is None else list(layout.split(np.asarray(outline, float)))
    main, flipped = _main_morph(morph)
    chain = getattr(main, "chain", None)
    if chain is None:
        return rings, None
    n = chain.curves.shape[1]
    detail = getattr(main, "detail", None)
    count = len(rings[0])
    if detail is not None and detail.n_points == count:
        tau = np.asarray(detail.tau, float)
    elif count == n:
        tau = np.arange(n, dtype=float)
    else:
        return rings, None
    hues = [(tau[::-1] if flipped else tau) / n]
    hues += [np.arange(len(r)) / len(r) for r in rings[1:]]
    return rings, hues


def morphed_pins(morph, i: int, pins, rings: list[np.ndarray], hues: list[np.ndarray] | None, weight: float) -> list:
    """``(label, point)`` of every outline pin from keyframe ``i`` of ``morph`` to keyframe ``i + 1`` whose
    ends lie on the outlines of the morph's chain, in the frame of boundaries ``rings`` whose points have the
    parameters ``hues`` (:func:`frame_hues`).

    A pin's ends have morph parameters ``tau_a`` on A and ``tau_b`` on B (the matching pins the sample
    nearest ``tau_a`` to B's end, so they differ by less than a sample); the pin is drawn at the frame's point
    of parameter ``(1 - weight) tau_a + weight tau_b``, ``weight`` being B's share of the frame (the detail
    layer's blend weight): A's end in A's frame, B's end in B's.
    """
    main, _ = _main_morph(morph)
    chain = getattr(main, "chain", None)
    if not len(pins) or hues is None or chain is None or i + 1 >= len(chain.outlines):
        return []
    n = chain.curves.shape[1]
    ends = np.asarray(pins, float).reshape(-1, 2, 2)
    (tau_a, gap_a), (tau_b, gap_b) = (_parameters(chain, k, ends[:, side]) for side, k in ((0, i), (1, i + 1)))
    tau_b = tau_a + np.mod(tau_b - tau_a + n / 2, n) - n / 2  # the same turn as tau_a
    order = np.argsort(hues[0])
    ring_tau, ring = hues[0][order] * n, rings[0][order]
    ring_tau = np.append(ring_tau, ring_tau[0] + n)  # once round: the closing edge
    ring = np.vstack([ring, ring[:1]])
    shown = []
    for k in range(len(ends)):
        if max(gap_a[k], gap_b[k]) > ON_OUTLINE_PX:
            continue  # a pin on another part or hole
        t = np.mod((1 - weight) * tau_a[k] + weight * tau_b[k] - ring_tau[0], n) + ring_tau[0]
        x, y = np.interp(t, ring_tau, ring[:, 0]), np.interp(t, ring_tau, ring[:, 1])
        shown.append((str(k + 1), (float(x), float(y))))
    return shown


def _parameters(chain, k: int, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Morph parameters in ``[0, N)`` of ``points`` on keyframe ``k``'s outline as the chain aligned it, and
    their distances to that outline."""
    from shapes_core.polygon import nearest_fractions, outline_to_morph_parameter

    fractions, distances = nearest_fractions(np.asarray(chain.outlines[k], float), points)
    return outline_to_morph_parameter(fractions, chain.params[k]), distances


def blend_weight(morph, i: int, t: float) -> float:
    """Keyframe ``i + 1``'s share of ``morph``'s frame at time ``t`` (the detail's C1 blend; timing only, no
    geometry is evaluated)."""
    weights = getattr(morph, "keyframe_weights", None)
    if weights is None:
        times = np.asarray(morph.times, float)
        return float(np.clip((t - times[i]) / max(times[i + 1] - times[i], 1e-12), 0.0, 1.0))
    return float(np.asarray(weights(np.array([t])))[0, i + 1])


def hue_colour(fraction: float) -> QColor:
    """The band colour of hue ``fraction`` (0 to 1 round the wheel)."""
    return QColor.fromHsv(int(360 * fraction) % 360, 220, 235)


def paint_in_between(p: QPainter, rect: QRectF, tr, shown: InBetweenFrame, paint_pin) -> None:
    """Draw ``shown`` into the panel ``rect`` through ``tr`` (frame pixels -> widget): the output frame
    dashed, the frame lightly filled with its outline as a band, the pins (``paint_pin(p, q, label)``), and
    the message when the frame is dimmed."""
    p.setPen(QPen(QColor(150, 150, 150), 1.0, Qt.PenStyle.DashLine))
    p.setBrush(Qt.BrushStyle.NoBrush)
    p.drawRect(tr.mapRect(QRectF(0, 0, *shown.frame_size)))
    if shown.outline is not None:
        p.save()
        p.setOpacity(0.4 if shown.stale else 1.0)
        path = frame_path(shown.outline, shown.layout, tr)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(QColor(31, 78, 156, 45))
        p.drawPath(path)
        layout = shown.layout
        rings = [shown.outline] if layout is None else layout.split(np.asarray(shown.outline, float))
        for k, ring in enumerate(rings):
            hues = shown.hues[k] if shown.hues is not None else np.arange(len(ring)) / max(len(ring), 1)
            pts = [tr.map(QPointF(x, y)) for x, y in ring]
            for j, h in enumerate(hues):
                pen = QPen(hue_colour(float(h)), 4.0)
                pen.setCapStyle(Qt.PenCapStyle.FlatCap)
                p.setPen(pen)
                p.drawLine(pts[j], pts[(j + 1) % len(pts)])
        for label, xy in shown.pins:
            paint_pin(p, tr.map(QPointF(*xy)), label)
        p.restore()
    if shown.message:
        metrics = p.fontMetrics()
        w = min(rect.width() - 8, metrics.horizontalAdvance(shown.message) + 16)
        box = QRectF(rect.center().x() - w / 2, rect.center().y() - 12, w, 24)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(QColor(0, 0, 0, 150))
        p.drawRoundedRect(box, 5, 5)
        p.setPen(QColor("white"))
        p.drawText(box, Qt.AlignmentFlag.AlignCenter, shown.message)


class PinEditorListener(SessionListener):
    """Tells the pin ``editor`` what the session tells the main canvas: a new morph (``editor.refresh()``:
    the correspondence band and the in-between) and new frames (``editor.frames_changed()``)."""

    def __init__(self, editor):
        self.editor = editor

    def fit_started(self):  # noqa: D102 - SessionListener
        self.editor.frames_changed()

    def morph_installed(self, fit, uids):  # noqa: D102 - SessionListener
        self.editor.refresh()

    def morph_cleared(self):  # noqa: D102 - SessionListener
        self.editor.refresh()

    def morph_failed(self, message):  # noqa: D102 - SessionListener
        self.editor.frames_changed()

    def frames_started(self, cache):  # noqa: D102 - SessionListener
        self.editor.frames_changed()

    def frames_arrived(self, cache, indices, crossing):  # noqa: D102 - SessionListener
        self.editor.frames_changed()

    def frames_done(self, cache):  # noqa: D102 - SessionListener
        self.editor.frames_changed()


class SessionListeners(SessionListener):
    """Tells ``first`` and then ``second`` everything the session tells its listener (``first`` is the
    window's :class:`~app.gui.session_view.SessionView`; an attribute assigned here replaces both for that
    call, as on the view itself)."""

    def __init__(self, first: SessionListener, second: SessionListener):
        self.first, self.second = first, second


def _both(name: str):
    def call(self, *args, **kwargs):
        getattr(self.first, name)(*args, **kwargs)
        getattr(self.second, name)(*args, **kwargs)

    call.__name__ = name
    call.__doc__ = getattr(SessionListener, name).__doc__
    return call


for _name in [n for n, v in vars(SessionListener).items() if callable(v) and not n.startswith("_")]:
    setattr(SessionListeners, _name, _both(_name))
