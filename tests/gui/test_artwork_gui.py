"""The desktop app with artwork of several parts and holes: PNG and SVG keyframes, the canvas, the badges."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

pytest.importorskip("PySide6")

from svg_glyphs import glyph_svg  # noqa: E402
from test_topology_extraction import glyph, iou  # noqa: E402

from app.gui.keyframe_panel import topology_text  # noqa: E402
from shapes_core.artwork_morph import ArtworkMorph  # noqa: E402
from shapes_core.morph import Morph  # noqa: E402
from shapes_core.render.raster import coverage  # noqa: E402
from shapes_core.topology import extract_artwork  # noqa: E402


def _glyph_png(folder, ch, name):
    path = folder / f"{name}.png"
    Image.fromarray((glyph(ch) * 255).astype(np.uint8)).save(path)
    return path


def _canvas_ink(w) -> np.ndarray:
    """The canvas's current frame as it fills it: its boundaries split by the canvas's layout, rasterised."""
    outline = w.canvas.drawn_outline()
    layout = w.canvas.boundary_layout
    shapes = outline if layout is None else layout.split(outline)
    return coverage(shapes, w.session.morph.frame_size) > 127


def test_glyph_keyframes_are_morphed_with_their_holes_and_the_canvas_fills_them(
    qtbot, make_window, wait_for_frames, tmp_path
):
    paths = [_glyph_png(tmp_path, "B", "B"), _glyph_png(tmp_path, "8", "eight"), _glyph_png(tmp_path, "O", "O")]
    w = make_window(frames=9)
    w.files.add_images(paths)
    wait_for_frames(w, timeout=60000)
    morph = w.session.morph
    assert isinstance(morph, ArtworkMorph) and w.canvas.boundary_layout is morph.layout
    w.player.seek(0)
    qtbot.waitUntil(lambda: w.canvas.drawn_outline() is not None, timeout=5000)
    assert iou(_canvas_ink(w), extract_artwork(glyph("B")).mask(morph.frame_size)) >= 0.97
    b = w.doc.keyframes[0]
    assert not b.warnings  # no "holes ignored" any more: the holes are morphed
    assert topology_text(b.artwork, False) == ", 2 holes"
    w.canvas.resize(500, 400)
    w.canvas.show_correspondence = True
    w.canvas.grab().save(str(tmp_path / "canvas.png"))  # a band per boundary; looked at by hand
    if (out := os.environ.get("SHAPEMORPH_SHOTS")) is not None:
        w.canvas.grab().save(os.path.join(out, "artwork-canvas.png"))
    w.session.set_settings(main_part_only=True)
    qtbot.waitUntil(lambda: isinstance(w.session.morph, Morph) and w.session.frames_complete, timeout=60000)
    assert w.canvas.boundary_layout is None
    assert topology_text(b.artwork, True) == ", 2 holes (morphing the main part only)"


def test_svg_keyframes_open_in_the_app(qtbot, make_window, wait_for_frames, tmp_path):
    paths = [glyph_svg(tmp_path / "i.svg", "i"), glyph_svg(tmp_path / "j.svg", "j")]
    w = make_window(frames=5)
    w.files.add_images(paths)
    wait_for_frames(w, timeout=60000)
    assert [k.status for k in w.doc.keyframes] == ["ok", "ok"]
    assert isinstance(w.session.morph, ArtworkMorph) and len(w.session.morph.tracks) == 2
    first = w.doc.keyframes[0]
    assert first.image is not None and first.image.shape[2] == 4  # the drawing, rendered for the thumbnail
    assert topology_text(first.artwork, False) == ", 2 parts"


def test_a_project_s_boundary_pairs_are_used_and_kept_by_the_app(qtbot, make_window, wait_for_frames, tmp_path):
    from shapes_core.project import KeyframeEntry, Project, load_project, save_project

    paths = [_glyph_png(tmp_path, "i", "i"), _glyph_png(tmp_path, "j", "j")]
    path = tmp_path / "p.smproj"
    save_project(Project([KeyframeEntry(paths[0], boundary_pairs=[[[1, None], None]]), KeyframeEntry(paths[1])]), path)
    w = make_window(frames=5)
    assert w.files.open_project_file(path)
    wait_for_frames(w, timeout=60000)
    assert len(w.session.morph.tracks) == 3  # the stem, the i's dot vanishing, the j's appearing
    w.session.set_settings(loop=True)  # an edit, then saved: the pairs stay
    wait_for_frames(w, timeout=60000)
    assert w.files.save_to(tmp_path / "q.smproj")
    assert load_project(tmp_path / "q.smproj").keyframes[0].boundary_pairs == (((1, None), None),)


def test_pins_on_holes_in_the_pin_editor_pin_those_holes(qtbot, make_window, wait_for_frames, tmp_path):
    from PySide6.QtCore import QPointF, Qt
    from PySide6.QtTest import QTest

    w = make_window(frames=5)
    w.files.add_images([_glyph_png(tmp_path, "B", "B"), _glyph_png(tmp_path, "8", "eight")])
    wait_for_frames(w, timeout=60000)
    w.resize(1400, 900)
    a, b = w.doc.keyframes
    w.keyframe_panel.select(a.uid)
    w.pins_action.trigger()
    canvas = w.pin_editor.canvas
    auto = next(t for t in w.session.morph.tracks if t.members[0] == (0, 0)).members[1][1]
    other = 1 - auto  # pin B's hole 0 to the 8's hole it would not become
    for side, xy in ((0, a.artwork.parts[0].holes[0][10]), (1, b.artwork.parts[0].holes[other][10])):
        QTest.mouseClick(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                         canvas.transform(side).map(QPointF(*xy)).toPoint())  # fmt: skip
    assert len(a.entry.pins) == 1  # the click snapped onto the holes, not the outer boundaries
    wait_for_frames(w, timeout=60000)
    track = next(t for t in w.session.morph.tracks if t.members[0] == (0, 0))
    assert track.members[1] == (0, other)
    ((end_a, _),) = a.entry.pins
    assert np.min(np.linalg.norm(a.artwork.parts[0].holes[0] - end_a, axis=1)) < 1.5
