"""Undo and redo of every document edit (QUndoStack, Ctrl+Z / Ctrl+Shift+Z, the Edit menu names the action)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from app.gui.document import Document  # noqa: E402

SAMPLES = ["rabbit", "turtle", "bottle", "heart"]


def names(w):
    return [k.name for k in w.doc.keyframes]


def test_undo_brings_a_deleted_keyframe_back_with_its_outline_and_redo_deletes_it_again(
    qtbot, make_window, wait_for_frames
):
    w = make_window(samples=True)
    wait_for_frames(w)
    turtle = w.doc.keyframes[1]
    outline = turtle.outline.copy()
    w.keyframe_panel.select(turtle.uid)
    w.actions_by_key["remove"].trigger()  # Delete stays immediate
    assert names(w) == ["rabbit", "bottle", "heart"]
    assert w.actions_by_key["undo"].text() == "&Undo Remove keyframe turtle"
    extracting = []
    w.doc.subscribe(lambda event, **data: extracting.append(data.get("uid")) if event == "keyframe" else None)
    w.actions_by_key["undo"].trigger()
    assert names(w) == SAMPLES and w.doc.keyframes[1] is turtle
    np.testing.assert_array_equal(w.doc.keyframes[1].outline, outline)
    assert extracting == []  # nothing extracted again
    wait_for_frames(w)
    assert len(w.session.morph.keyframe_outlines) == 4
    assert w.actions_by_key["redo"].text() == "&Redo Remove keyframe turtle"
    w.actions_by_key["redo"].trigger()
    assert names(w) == ["rabbit", "bottle", "heart"]
    assert w.actions_by_key["undo"].shortcut().toString() == "Ctrl+Z"
    assert w.actions_by_key["redo"].shortcut().toString() == "Ctrl+Shift+Z"


def test_every_kind_of_edit_is_undone_in_order(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    s = w.session
    start = w.doc.snapshot()
    uid = w.doc.keyframes[2].uid
    s.set_settings(elastic=False)
    s.set_output(fps=12.0)
    s.set_extraction(uid, mirror=True)
    s.move_keyframe(uid, 0)
    s.set_time(uid, 0.5)
    labels = [w.undo_stack.text(i) for i in range(w.undo_stack.count())][-5:]
    assert labels == [
        "Change elastic",
        "Change fps",
        "Mirror keyframe bottle",
        "Move keyframe bottle",
        "Change time of keyframe bottle",
    ]
    for _ in range(5):
        w.undo_stack.undo()
    assert w.doc.snapshot().settings == start.settings and w.doc.output == start.output
    assert names(w) == SAMPLES and w.doc.item(uid).entry.extraction.mirror is False
    assert [k.entry.time for k in w.doc.keyframes] == [e.time for _, e in start.keyframes]
    for _ in range(5):
        w.undo_stack.redo()
    assert names(w)[0] == "bottle" and w.doc.item(uid).entry.extraction.mirror is True
    assert w.doc.settings.timing == "explicit" and w.doc.item(uid).entry.time == 0.5 and w.doc.output.fps == 12.0


def test_undoing_an_extraction_option_extracts_that_keyframe_again(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    uid = w.doc.keyframes[0].uid
    w.session.set_extraction(uid, smoothing=4.0)
    qtbot.waitUntil(lambda: w.doc.item(uid).status == "ok" and not w.doc.pending(), timeout=10000)
    again = []
    w.doc.subscribe(lambda event, **data: again.append(data.get("uid")) if event == "keyframe" else None)
    w.undo_stack.undo()
    assert again == [uid] and w.doc.item(uid).entry.extraction.smoothing == 1.0


def test_new_project_and_opening_one_start_a_fresh_history(qtbot, make_window, dialogs, tmp_path):
    w = make_window(samples=True)
    assert w.undo_stack.count() > 0
    dialogs.unsaved_answer = "discard"
    w.actions_by_key["new_project"].trigger()
    assert w.doc.keyframes == [] and not w.doc.dirty and w.doc.path is None
    assert w.undo_stack.count() == 0 and not w.actions_by_key["undo"].isEnabled()
    assert w.actions_by_key["new_project"].shortcut().toString() == "Ctrl+N"


def test_the_document_restores_a_snapshot_without_qt():
    doc = Document()
    edits = []
    doc.on_edit = lambda label, before, after: edits.append((label, before, after))
    doc.add_images(["a.png", "b.png"])
    doc.set_settings(loop=True)
    doc.remove(doc.keyframes[0].uid)
    assert [e[0] for e in edits] == ["Add 2 keyframes", "Change loop", "Remove keyframe a"]
    doc.restore(edits[1][1])  # before "Change loop"
    assert [k.name for k in doc.keyframes] == ["a", "b"] and doc.settings.loop is False and doc.dirty
    assert len(edits) == 3  # a restore is not itself an edit
    doc.set_output(frames=7)  # a no-op edit records nothing
    doc.set_output(frames=7)
    assert [e[0] for e in edits][-1] == "Change frames" and len(edits) == 4


def test_the_window_starts_clean_with_the_keyframes_it_opened_with(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    w.start_clean()
    assert not w.doc.dirty and "*" not in w.windowTitle() and w.undo_stack.count() == 0


def test_enter_or_escape_in_a_number_field_gives_space_and_the_arrows_back(qtbot, make_window, wait_for_frames):
    from PySide6.QtCore import Qt
    from PySide6.QtWidgets import QApplication

    w = make_window(samples=True)
    w.show()
    qtbot.waitExposed(w)
    wait_for_frames(w)
    fps = w.timeline.fps_spin
    for key in (Qt.Key.Key_Return, Qt.Key.Key_Escape):
        fps.setFocus()
        qtbot.waitUntil(fps.hasFocus, timeout=2000)
        qtbot.keyClick(fps.lineEdit(), Qt.Key.Key_Up)  # an edit in the field
        qtbot.keyClick(fps.lineEdit(), key)
        assert QApplication.focusWidget() is w.canvas, key
    frame = w.player.frame
    qtbot.keyClick(w.canvas, Qt.Key.Key_Right)  # the arrows step again
    assert w.player.frame == frame + 1


def test_help_recent_projects_sample_project_and_overwrite_question(
    qtbot, make_window, dialogs, tmp_path, wait_for_frames
):
    from shapes_core import __version__

    w = make_window()
    w.actions_by_key["shortcuts"].trigger()
    title, text = dialogs.texts[-1]
    assert title == "Keyboard shortcuts" and "Ctrl+Z" in text and "Undo" in text and "Space" in text
    w.actions_by_key["about"].trigger()
    assert __version__ in dialogs.texts[-1][1]
    w.actions_by_key["open_sample"].trigger()
    assert names(w) == SAMPLES and not w.doc.dirty
    wait_for_frames(w)
    saved = tmp_path / "a.smproj"
    dialogs.save_path = str(saved)
    w.actions_by_key["save"].trigger()
    assert w.files.recent()[0] == saved.resolve()
    w._fill_recent_menu()
    assert [a.text() for a in w.recent_menu.actions()] == ["a.smproj"]
    # exporting to a typed path that exists asks first, and "no" writes nothing
    target = tmp_path / "out.gif"
    target.write_bytes(b"mine")
    dialogs.export_hook = lambda s, n, size: s.__class__(**{**s.to_dict(), "format": "gif", "path": str(target)})
    dialogs.overwrite_answer = False
    w.actions_by_key["export"].trigger()
    assert dialogs.overwrite_asked == [str(target)] and target.read_bytes() == b"mine"


def test_dragging_a_keyframe_tick_changes_its_time_and_the_speed_plot_seeks(qtbot, make_window, wait_for_frames):
    from PySide6.QtCore import QPoint, Qt

    w = make_window(samples=True)
    w.show()
    qtbot.waitExposed(w)
    wait_for_frames(w)
    ruler = w.timeline.ruler
    turtle = w.doc.keyframes[1]
    x0 = int(round(ruler._x(ruler.key_frames[1])))
    x1 = int(round(ruler._x(ruler.key_frames[1] + 2.0)))  # two frames later
    qtbot.mousePress(ruler, Qt.MouseButton.LeftButton, pos=QPoint(x0, 20))
    qtbot.mouseMove(ruler, QPoint(x1, 20))
    qtbot.mouseRelease(ruler, Qt.MouseButton.LeftButton, pos=QPoint(x1, 20))
    assert w.doc.settings.timing == "explicit"
    step = 3.0 / (w.n_frames - 1)  # 13 frames over [0, 3]
    assert turtle.entry.time == pytest.approx(1.0 + 2 * step, abs=step / 2)
    assert [k.entry.time for k in w.doc.keyframes if k is not turtle] == [0.0, 2.0, 3.0]
    assert w.undo_stack.text(w.undo_stack.index() - 1) == "Change time of keyframe turtle"
    wait_for_frames(w)
    # a click in the speed plot seeks to that time
    from matplotlib.backend_bases import MouseEvent

    plot = w.speed_plot
    qtbot.waitUntil(lambda: plot.times.size > 0, timeout=10000)
    plot.canvas.draw()
    x, y = plot.axes.transData.transform((2.0, float(np.mean(plot.axes.get_ylim()))))
    plot.canvas.callbacks.process("button_press_event", MouseEvent("button_press_event", plot.canvas, x, y, button=1))
    assert w.player.frame == w.session.frame_at(2.0) and abs(w.session.frame_time(w.player.frame) - 2.0) < step


def test_hold_and_ease_from_the_keyframe_panel_are_undoable(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    turtle = w.doc.keyframes[1]
    w.keyframe_panel.select(turtle.uid)
    w.keyframe_panel.hold_spin.setValue(0.5)
    assert turtle.entry.hold == 0.5 and w.undo_stack.text(w.undo_stack.index() - 1) == "Change hold of keyframe turtle"
    wait_for_frames(w)
    assert w.session.morph.times[2] == pytest.approx(2.5)
    w.keyframe_panel.ease_spin.setValue(0.0)
    assert turtle.entry.ease == 0.0
    w.undo_stack.undo()
    w.undo_stack.undo()
    assert (turtle.entry.hold, turtle.entry.ease) == (0.0, 1.0)


def test_a_time_edit_refits_without_aligning_again_an_outline_edit_aligns(
    qtbot, make_window, wait_for_frames, monkeypatch
):
    import shapes_core.morph as morph_module
    import shapes_core.morphing.fit as fit_module

    w = make_window(samples=True)
    wait_for_frames(w)
    calls = []
    real = fit_module.align_keyframes
    # the morph's own alignment, by the fit or by the app's partial realignment (the mirror check, which
    # matches pairs as the morph would, aligns on its own and is not counted)
    for module in (fit_module, morph_module):
        monkeypatch.setattr(module, "align_keyframes", lambda *a, **k: calls.append(1) or real(*a, **k))
    turtle = w.doc.keyframes[1]
    w.session.set_time(turtle.uid, 1.2, fill_times={k.uid: float(i) for i, k in enumerate(w.doc.keyframes)})
    qtbot.waitUntil(
        lambda: w.session.morph is not None and w.session.morph.times[1] == pytest.approx(1.2), timeout=20000
    )
    assert calls == []  # the alignment was reused
    w.session.set_extraction(turtle.uid, smoothing=3.0)  # a new outline: aligned again
    qtbot.waitUntil(lambda: bool(calls) and w.session.frames_complete, timeout=20000)
    assert calls in ([1], [1, 1])  # aligned again: the exact fit, after the preview's quick alignment if any


def test_reusing_an_alignment_gives_the_same_morph():
    from shapes_core.morph import Keyframe, Morph
    from shapes_core.sample_shapes import SAMPLE_SHAPES
    from shapes_core.settings import MorphSettings

    kf = [Keyframe(SAMPLE_SHAPES[n]() * 100 + 200) for n in ("rabbit", "turtle", "heart")]
    settings = MorphSettings(n_samples=64)
    first = Morph(kf, settings)
    again = Morph(kf, settings, alignment=first.chain)
    ts = first.frame_times(7)
    np.testing.assert_array_equal(again.outlines(ts), first.outlines(ts))
