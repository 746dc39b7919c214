"""Issue 22, defect 4: a refused image is no edit (no undo step, not unsaved), and undoing back to the saved
state is saved again."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")


def _broken(tmp_path):
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\nthis is not a png")
    return bad


def test_a_refused_image_leaves_no_undo_step_and_no_unsaved_mark(
    qtbot, make_window, dialogs, tmp_path, wait_for_frames
):
    w = make_window(samples=True)
    wait_for_frames(w)
    assert w.files.save_to(tmp_path / "p.smproj") and not w.doc.dirty
    steps, undo_text = w.undo_stack.count(), w.actions_by_key["undo"].text()
    dialogs.images = [str(_broken(tmp_path))]
    w.actions_by_key["open_images"].trigger()
    qtbot.waitUntil(lambda: bool(dialogs.errors), timeout=10000)
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle", "bottle", "heart"]
    assert w.undo_stack.count() == steps and w.actions_by_key["undo"].text() == undo_text
    assert not w.doc.dirty and "*" not in w.windowTitle()
    w.actions_by_key["undo"].trigger()  # what was before the refusal is undone, not a "Remove keyframe broken"
    assert all(k.name != "broken" for k in w.doc.keyframes)


def test_a_refused_image_added_with_good_ones_leaves_only_the_good_ones_in_the_step(
    qtbot, make_window, dialogs, tmp_path, wait_for_frames
):
    from app.cli import sample_keyframe_paths

    w = make_window()
    before = w.undo_stack.count()
    good = [str(p) for p in sample_keyframe_paths()[:2]]
    dialogs.images = [good[0], str(_broken(tmp_path)), good[1]]
    w.actions_by_key["open_images"].trigger()
    qtbot.waitUntil(lambda: bool(dialogs.errors), timeout=10000)
    wait_for_frames(w)
    steps = [w.undo_stack.text(i) for i in range(before, w.undo_stack.count())]
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle"] and steps == ["Add 2 keyframes"], steps
    w.actions_by_key["undo"].trigger()
    assert w.doc.keyframes == []
    w.actions_by_key["redo"].trigger()
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle"]  # the broken one does not come back


def test_undoing_back_to_the_saved_state_is_saved_again(qtbot, make_window, tmp_path, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    assert w.files.save_to(tmp_path / "p.smproj")
    w.session.set_settings(loop=True)
    w.session.set_output(fps=12)
    assert w.doc.dirty
    w.actions_by_key["undo"].trigger()
    assert w.doc.dirty
    w.actions_by_key["undo"].trigger()
    assert not w.doc.dirty and "*" not in w.windowTitle()
    w.actions_by_key["redo"].trigger()
    assert w.doc.dirty
