"""Issue 22: editing a keyframe's outline directly in the app (app/gui/outline_editor.py): drag, add and
delete control points, undo, saved in the project (batch renders it), reset, mirror."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPointF, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

from shapes_core.outline_edit import outline_from_controls  # noqa: E402
from shapes_core.project import load_project  # noqa: E402


def _screen(canvas, point):
    return canvas.transform().map(QPointF(*point)).toPoint()


def _drag(canvas, start, end, steps=4):
    a, b = np.asarray(start, float), np.asarray(end, float)
    QTest.mousePress(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, _screen(canvas, a))
    for s in np.linspace(0, 1, steps)[1:]:
        QTest.mouseMove(canvas, _screen(canvas, a + s * (b - a)))
    QTest.mouseRelease(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, _screen(canvas, b))


@pytest.fixture
def editing(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True, frames=9)
    w.resize(1400, 900)
    wait_for_frames(w)
    item = w.doc.keyframes[1]
    w.keyframe_panel.select(item.uid)
    w.outline_action.trigger()
    assert w.views.currentWidget() is w.outline_editor
    return w, item


def test_dragging_a_point_edits_the_outline_and_refits_the_morph(qtbot, editing, wait_for_frames):
    w, item = editing
    editor, canvas = w.outline_editor, w.outline_editor.canvas
    traced = item.outline
    controls = editor.controls().copy()
    assert 10 <= len(controls) <= len(traced) // 5  # a control polygon, not every vertex
    assert "as traced" in editor.count.text() and not editor.reset_button.isEnabled()
    k = len(controls) // 3
    target = controls[k] + [30.0, -20.0]
    _drag(canvas, controls[k], target)
    saved = np.array(item.entry.edited_outline)
    assert len(saved) == len(controls)
    np.testing.assert_allclose(saved[k], target, atol=1.5)  # within a screen pixel of the pointer
    np.testing.assert_array_equal(np.delete(saved, k, 0), np.delete(controls, k, 0))  # the others stay
    np.testing.assert_array_equal(item.outline, outline_from_controls(saved))
    assert np.min(np.linalg.norm(item.outline - target, axis=1)) < 1.5  # the outline goes through it
    assert item.traced[0] is traced  # the traced outline is kept, for reset
    assert "edited by hand" in editor.count.text() and editor.reset_button.isEnabled()
    assert w.doc.dirty
    old_morph = w.session.morph
    qtbot.waitUntil(lambda: w.session.morph is not old_morph and w.session.frames_complete, timeout=20000)
    at_key = w.session.morph.outlines([w.session.morph.times[1]])[0]
    assert np.min(np.linalg.norm(at_key - target, axis=1)) < 2.0  # the morph passes through the edited outline
    # undo brings the traced outline back (the very array), redo the edit
    w.actions_by_key["undo"].trigger()
    assert item.entry.edited_outline == () and item.outline is traced
    w.actions_by_key["redo"].trigger()
    np.testing.assert_array_equal(item.outline, outline_from_controls(saved))


def test_adding_and_deleting_points(qtbot, editing):
    w, item = editing
    editor, canvas = w.outline_editor, w.outline_editor.canvas
    controls = editor.controls().copy()
    mid = item.outline[len(item.outline) // 7]  # a point on the outline, between two control points
    QTest.mouseDClick(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, _screen(canvas, mid))
    added = np.array(item.entry.edited_outline)
    assert len(added) == len(controls) + 1
    index = canvas.selected
    np.testing.assert_allclose(added[index], mid, atol=1.5)
    # the point went between its neighbours: the outline barely moved
    from scipy.spatial import cKDTree

    assert cKDTree(item.traced[0]).query(item.outline)[0].max() < 3.0
    # far from the outline a double-click adds nothing and says why
    QTest.mouseDClick(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPointF(3, 3).toPoint())
    assert len(item.entry.edited_outline) == len(added) and "on the outline itself" in editor.hint.text()
    # Delete removes the selected point; a right-click removes the one under it
    canvas.setFocus()
    QTest.keyClick(canvas, Qt.Key.Key_Delete)
    assert len(item.entry.edited_outline) == len(controls)
    np.testing.assert_allclose(np.array(item.entry.edited_outline), controls)
    first = np.array(item.entry.edited_outline)[0]
    QTest.mouseClick(canvas, Qt.MouseButton.RightButton, Qt.KeyboardModifier.NoModifier, _screen(canvas, first))
    assert len(item.entry.edited_outline) == len(controls) - 1
    assert "deleted" in editor.hint.text()
    assert [w.undo_stack.text(i) for i in range(w.undo_stack.count())][-3:] == [
        f"Add outline point to keyframe {item.name}",
        f"Delete outline point of keyframe {item.name}",
        f"Delete outline point of keyframe {item.name}",
    ]


def test_the_edit_is_saved_batch_renders_it_and_reset_traces_again(qtbot, editing, tmp_path):
    from app.cli import main

    w, item = editing
    editor, canvas = w.outline_editor, w.outline_editor.canvas
    controls = editor.controls().copy()
    _drag(canvas, controls[0], controls[0] + [0.0, 40.0])
    path = tmp_path / "edited.smproj"
    assert w.files.save_to(path)
    loaded = load_project(path)
    np.testing.assert_allclose(np.array(loaded.keyframes[1].edited_outline), item.entry.edited_outline)
    out = tmp_path / "m.npz"
    n = len(w.doc.keyframes)
    assert main(["batch", "--project", str(path), "-o", str(out), "--frames", str(2 * n - 1), "--quiet"]) == 0
    frames = np.load(out)["outlines"]
    # batch's frame at keyframe 2 goes through the dragged point, 40 px from the traced outline
    moved = controls[0] + [0.0, 40.0]
    assert np.min(np.linalg.norm(frames[2] - moved, axis=1)) < 2.0
    assert np.min(np.linalg.norm(item.traced[0] - moved, axis=1)) > 20.0
    # a threshold change does not move an edited outline
    edited = item.outline
    w.doc.set_extraction(item.uid, threshold=0.4)
    traced = item.traced
    qtbot.waitUntil(lambda: item.status == "ok" and item.traced is not traced, timeout=20000)
    np.testing.assert_array_equal(item.outline, edited)
    editor.reset()
    assert item.entry.edited_outline == () and item.outline is item.traced[0]
    assert "as traced" in editor.count.text() and not editor.reset_button.isEnabled()
    if (out_dir := os.environ.get("SHAPEMORPH_SHOTS")) is not None:
        _drag(canvas, controls[2], controls[2] + [25.0, 10.0])
        editor.grab().save(str(Path(out_dir) / "outline-editor.png"))


def test_mirroring_flips_the_edit_with_the_image(qtbot, editing):
    w, item = editing
    editor, canvas = w.outline_editor, w.outline_editor.canvas
    controls = editor.controls().copy()
    _drag(canvas, controls[1], controls[1] + [20.0, 0.0])
    before = np.array(item.entry.edited_outline)
    width = item.image_size[0]
    w.doc.set_extraction(item.uid, mirror=True)
    after = np.array(item.entry.edited_outline)
    np.testing.assert_allclose(after[:, 0], width - before[:, 0])
    np.testing.assert_allclose(after[:, 1], before[:, 1])
    qtbot.waitUntil(lambda: item.status == "ok" and item.image_mirrored, timeout=20000)
    np.testing.assert_array_equal(item.outline, outline_from_controls(after))


def test_the_views_give_way_to_each_other_and_e_is_listed(editing):
    w, _ = editing
    w.strokes_action.trigger()
    assert not w.outline_action.isChecked() and w.views.currentWidget() is w.stroke_editor
    w.outline_action.trigger()
    assert not w.strokes_action.isChecked() and w.views.currentWidget() is w.outline_editor
    w.pins_action.trigger()
    assert not w.outline_action.isChecked()
    w.outline_action.trigger()
    w.outline_action.trigger()
    assert w.views.currentWidget() is w.canvas
    from app.gui.help_texts import shortcuts_text

    assert "Outline" in shortcuts_text(w.overlay_bar.actions())
