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


def test_after_an_outline_edit_the_preview_stays_until_the_exact_frame_replaces_it(qtbot, make_window, wait_for_frames):
    import numpy as np

    w = make_window(samples=True)
    wait_for_frames(w)
    w.seek(6)
    qtbot.waitUntil(lambda: w.canvas.drawn_outline() is not None, timeout=5000)
    old = w.canvas.drawn_outline()
    shown = []
    original = w.canvas.set_frame

    def record(outline, stale=False, picture=None):
        shown.append((None if outline is None else np.array(outline), stale))
        original(outline, stale=stale, picture=picture)

    w.canvas.set_frame = record
    previews = []

    def preview(outline, view=w.view):
        previews.append(np.array(outline))
        type(view).preview_frame(view, outline)

    w.session.listener.preview_frame = preview
    fit = w.session.fit
    w.session.set_extraction(w.doc.keyframes[1].uid, threshold=0.3)
    qtbot.waitUntil(lambda: w.session.fit is not fit and w.session.frames_complete, timeout=30000)
    assert previews, "an outline edit shows a preview"
    first = next(i for i, (o, _) in enumerate(shown) if o is not None and np.array_equal(o, previews[0]))
    later = shown[first + 1 :]
    assert not any(o is not None and np.array_equal(o, old) for o, _ in later)  # the old frame never comes back
    assert not later[-1][1] and not np.array_equal(later[-1][0], previews[0])  # the exact frame, not dimmed


def test_with_explicit_times_a_hold_moves_the_later_keyframes_later(qtbot, make_window, wait_for_frames):
    import numpy as np

    w = make_window(samples=True)
    wait_for_frames(w)
    notices = []
    w.session.listener.notice = lambda text, ms: notices.append(text)
    w.session.move_keyframe_in_time(3, w.session.key_frame_positions()[3] - 1)  # a tick dragged: explicit now
    assert w.doc.settings.timing == "explicit" and "Timing is now explicit" in notices[-1]
    qtbot.waitUntil(lambda: w.session.frames_complete and w.doc.settings.timing == "explicit", timeout=30000)
    before = np.array(w.session.morph.times, float)
    turtle = w.doc.keyframes[1]
    fit = w.session.fit
    w.doc.set_timing(turtle.uid, hold=0.5)
    qtbot.waitUntil(lambda: w.session.fit is not fit and w.session.frames_complete, timeout=30000)
    after = np.array(w.session.morph.times, float)
    np.testing.assert_allclose(after[:2], before[:2])
    np.testing.assert_allclose(after[2:], before[2:] + 0.5)  # turtle -> bottle keeps its duration after the hold
    w.actions_by_key["undo"].trigger()  # one step: the hold and the later times together
    assert turtle.entry.hold == 0.0
    np.testing.assert_allclose([k.entry.time for k in w.doc.keyframes], before)
