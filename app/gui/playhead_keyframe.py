"""Keyframe from the playhead: the in-between frame under the playhead becomes a keyframe of its own.

To refine a morph locally (a leg that should bend later, a shape that should pause), the frame the user
looks at is drawn as a keyframe image (the shape in the fill colour on white, its parts and holes included;
with the picture fill, the picture) into a folder beside the project (``<project>-keyframes/``, or beside the
app's settings for an unsaved project) and inserted as a keyframe at the playhead's time, between the
keyframes before and after it. The timing becomes explicit, so that every other keyframe keeps its time; the
new keyframe's outline is extracted from its image like any other's, so it is saved in the project, renders
in ``shapemorph batch``, and can be edited (threshold, pins) like the others. One undoable step.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: the fill of the keyframe image when the output is filled with the pictures (a plain shape to extract)
PLAIN_FILL = "#000000"


def keyframe_folder(doc, fallback: Path) -> Path:
    """Where keyframe images drawn by the app go: ``<project>-keyframes`` beside the project file, or
    ``fallback`` (beside the settings) for a project never saved."""
    if doc.path is None:
        return Path(fallback) / "playhead-keyframes"
    return doc.path.parent / f"{doc.path.stem}-keyframes"


def frame_image(morph, outline: np.ndarray, fill: str, picture: np.ndarray | None = None) -> np.ndarray:
    """Frame ``outline`` (the morph's frame coordinates) drawn over white at the morph's frame size: RGB uint8.
    ``picture``: the frame already painted with the keyframes' pictures (RGBA at that size), drawn instead."""
    from shapes_core.render.raster import rasterize  # Skia: loaded when a keyframe is drawn, not at start
    from shapes_core.render.style import RenderStyle

    size = morph.frame_size
    if picture is not None and picture.shape[:2] == (size[1], size[0]):
        alpha = picture[..., 3:4].astype(float) / 255.0
        return np.clip(picture[..., :3] * alpha + 255.0 * (1 - alpha), 0, 255).astype(np.uint8)
    layout = getattr(morph, "layout", None)
    shapes = outline if layout is None else layout.split(np.asarray(outline, float))
    style = RenderStyle(fill=fill if fill.startswith("#") else PLAIN_FILL, background="#ffffff")
    return np.ascontiguousarray(rasterize(shapes, size, style)[..., :3])


def insertion_index(times, t: float) -> int:
    """Where a keyframe at time ``t`` goes among keyframes at ``times`` (the morph's, increasing)."""
    return int(np.searchsorted(np.asarray(times, float)[: len(times)], t, side="right"))


def add_keyframe_at_playhead(session, folder: Path, frame: int, picture: np.ndarray | None = None):
    """Insert the frame ``frame`` of the fitted morph as a keyframe (module docstring); returns the new item,
    or None when there is no such frame yet or it lies on a keyframe already."""
    cache, fit = session.cache, session.fit
    outline = None if cache is None else cache.get(frame)
    t = session.frame_time(frame)
    if outline is None or t is None or fit is None:
        return None
    morph = fit.morph
    n = len(session.fit_uids)
    key_times = np.asarray(morph.times, float)[:n]
    if np.any(np.isclose(key_times, t)):
        return None
    doc = session.doc
    folder.mkdir(parents=True, exist_ok=True)
    target = _free_name(folder, f"frame-{frame + 1:04d}")
    image = frame_image(morph, outline, doc.output.fill, picture)
    from shapes_core.atomic import write_bytes_atomic

    write_bytes_atomic(target, _png_bytes(image))
    at = insertion_index(key_times, t)
    before = session.fit_uids[at - 1] if at > 0 else None
    index = 0 if before is None else doc.index_of(before) + 1
    times = dict(zip(session.fit_uids, (float(x) for x in key_times)))
    return doc.add_images([target], index, time=round(t, 6), fill_times=times)[0]


def keyframe_from_playhead(window) -> None:
    """*Edit ▸ Keyframe from the playhead* in ``window`` (a MainWindow): the playhead's frame as a keyframe, or
    a status line saying why not."""
    session, frame = window.session, window.player.frame
    outline = None if session.cache is None else session.cache.get(frame)
    picture = None
    if outline is not None and session.doc.output.fill == "image":
        picture = window.view.pictures.picture(frame, np.asarray(outline, float), 1.0)
    try:
        item = add_keyframe_at_playhead(session, keyframe_folder(session.doc, window.recovery.folder), frame, picture)
    except OSError as exc:
        window.dialogs.error(window, "Cannot add the keyframe", f"Cannot write the keyframe image: {exc}")
        return
    if item is None:
        window.statusBar().showMessage("The playhead is on a keyframe, or its frame is not computed yet", 6000)
    else:
        window.statusBar().showMessage(f"Keyframe {item.name} added at the playhead ({item.entry.image})", 8000)


def _free_name(folder: Path, stem: str) -> Path:
    path, k = folder / f"{stem}.png", 2
    while path.exists():
        path, k = folder / f"{stem}-{k}.png", k + 1
    return path


def _png_bytes(image: np.ndarray) -> bytes:
    import io

    from PIL import Image

    out = io.BytesIO()
    Image.fromarray(image, "RGB").save(out, format="PNG")
    return out.getvalue()


__all__ = [
    "PLAIN_FILL",
    "add_keyframe_at_playhead",
    "frame_image",
    "insertion_index",
    "keyframe_folder",
    "keyframe_from_playhead",
]
