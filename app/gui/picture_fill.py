"""The picture fill in the app: the keyframe images of the fitted morph, and the canvas's picture of a frame.

The mathematics is :mod:`shapes_core.render.texture`; here are only which images go in (the fitted keyframes' as the
document holds them: mirrored ones shown mirrored, as their outlines were extracted) and a small cache, so
that scrubbing repaints a frame in a few milliseconds: the keyframes' meshes and textures are made once per
fitted morph (:class:`~shapes_core.render.texture.KeyframePictures`), a frame is painted when it is shown, at the
resolution it is shown at (never above the frame's own pixels).
"""

from __future__ import annotations

import numpy as np

from .session import Session

#: the canvas keeps this many painted frames (scrubbing back and forth over them repaints nothing)
CACHED_FRAMES = 8
#: the canvas prepares the pictures from images at most this large: four 2000x1500 photos take 2.1 s to
#: prepare at full size, 0.41 s at 800 px (on the GUI thread, once per fitted morph); a frame of the canvas
#: then paints in about 30 ms at 900x675. The export always uses the full images.
CANVAS_MAX_SIDE = 800


def keyframe_images(session: Session) -> list[np.ndarray] | None:
    """The fitted morph's keyframe images as RGB uint8 (H, W, 3), in its keyframe order; None without a fit or
    while an image is not read."""
    if session.fit is None:
        return None
    items = {item.uid: item for item in session.doc.keyframes}
    images = []
    for uid in session.fit_uids:
        item = items.get(uid)
        if item is None or item.image is None:
            return None
        images.append(np.ascontiguousarray(np.asarray(item.image)[..., :3]))  # the display copy is RGBA
    return images


def interior_pins(session: Session) -> list[tuple[int, np.ndarray]]:
    """The interior pins of the fitted morph's consecutive keyframes: ``(k, pins (m, 2, 2))``, ``k`` in the
    morph's keyframe order (as :class:`~shapes_core.render.texture.KeyframePictures` takes them)."""
    items = {item.uid: item for item in session.doc.keyframes}
    uids = session.fit_uids
    out = []
    for k, (uid, nxt) in enumerate(zip(uids, uids[1:])):
        item, after = items.get(uid), session.doc.next_item(uid) if uid in items else None
        if item is not None and after is not None and after.uid == nxt and item.entry.interior_pins:
            out.append((k, np.array(item.entry.interior_pins, float).reshape(-1, 2, 2)))
    return out


class CanvasPictures:
    """Pictures of the session's frames for the canvas (see the module docstring).

    The keyframe pictures are prepared in a background job (the session's runner, slot ``"pictures"``) when
    first asked for after a fit or an interior pin change; until they are in, :meth:`picture` gives None
    (the canvas draws the flat fill) and ``ready()`` is called when they arrive.
    """

    def __init__(self, session: Session, problem=None, ready=None):
        self.session = session
        #: ``problem(text)``: interior pins that cannot be honoured (they are left out, and the user told)
        self.problem = problem or (lambda text: None)
        #: ``ready()``: the pictures are prepared (the canvas repaints its frame)
        self.ready = ready or (lambda: None)
        self.slot = session.runner.slot("pictures")
        self._key: tuple | None = None  # (fit, interior pins) of the pictures prepared or being prepared
        self._pictures = None
        self._painted: dict[tuple, np.ndarray] = {}

    def picture(self, frame: int, outline: np.ndarray, scale: float) -> np.ndarray | None:
        """Frame ``frame`` (outline ``outline`` in frame pixels) filled with the keyframes' pictures, at
        ``scale`` (<= 1) times the frame's size, transparent around: RGBA uint8; None while the pictures are
        prepared or when they cannot be (no fit, an image not read)."""
        pictures = self._keyframe_pictures()
        if pictures is None:
            return None
        assert self.session.fit is not None  # there are no pictures without a fit
        morph = self.session.fit.morph
        scale = float(min(1.0, max(scale, 0.02)))
        w, h = morph.frame_size
        size = (max(1, round(w * scale)), max(1, round(h * scale)))
        key = (frame, size, outline.shape, float(outline[0, 0]), float(outline[-1, 1]))
        painted = self._painted.get(key)
        if painted is None:
            t = self.session.frame_time(frame)
            weights = morph.keyframe_weights([t])[0]
            painted = pictures.paint(outline * (size[0] / w, size[1] / h), weights, size, None)
            if len(self._painted) >= CACHED_FRAMES:
                self._painted.pop(next(iter(self._painted)))
            self._painted[key] = painted
        return painted

    def _keyframe_pictures(self):
        fit = self.session.fit
        if fit is None:
            return None
        pins = interior_pins(self.session)
        key = (fit, tuple((k, p.tobytes()) for k, p in pins))
        if self._key is not None and self._key[0] is fit and self._key[1] == key[1]:
            return self._pictures  # None while the job runs
        images = keyframe_images(self.session)
        if images is None:
            return None
        self._key, self._pictures, self._painted = key, None, {}
        morph = fit.morph
        self.slot.start(lambda ctx: _prepare(morph, images, pins), on_result=lambda r: self._prepared(key, r))
        return None

    def _prepared(self, key, result) -> None:
        pictures, problem = result
        if key is not self._key:
            return
        self._pictures = pictures
        if problem:
            self.problem(problem)
        self.ready()


def _prepare(morph, images, pins):
    """The keyframe pictures for the canvas (a background job): ``(pictures, problem or None)``."""
    from shapes_core.errors import ShapeMorphError
    from shapes_core.render.artwork_texture import morph_pictures

    try:
        return morph_pictures(morph, images, pins, max_side=CANVAS_MAX_SIDE), None
    except ShapeMorphError as exc:  # an interior pin outside its silhouette (from a file)
        problem = f"Interior pins left out of the picture: {exc}"
        return morph_pictures(morph, images, max_side=CANVAS_MAX_SIDE), problem


def picture_fill_action(parent, session: Session):
    """The checkable *Picture fill* action (I): the frames filled with the keyframes' pictures (the output's
    ``fill`` is ``"image"``) or with the colour the fill had before. It follows the document (undo, opening a
    project, the export dialog)."""
    from PySide6.QtGui import QAction, QKeySequence

    from shapes_core.project import IMAGE_FILL
    from shapes_core.render.style import DEFAULT_FILL

    action = QAction("Picture fill", parent, checkable=True)
    action.setToolTip("Fill the frames with the keyframes' pictures, warped and blended (I)")
    action.setShortcut(QKeySequence("I"))
    colour = {"fill": DEFAULT_FILL}  # the flat colour to go back to

    def follow(event, **data):
        fill = session.doc.output.fill
        if event == "output" and fill != IMAGE_FILL:
            colour["fill"] = fill
        if action.isChecked() != (fill == IMAGE_FILL):
            action.setChecked(fill == IMAGE_FILL)

    def toggled(on):
        if on != (session.doc.output.fill == IMAGE_FILL):
            session.set_output(fill=IMAGE_FILL if on else colour["fill"])

    session.doc.subscribe(follow)
    follow("output")
    action.toggled.connect(toggled)
    return action
