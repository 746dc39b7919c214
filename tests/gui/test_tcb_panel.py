"""The keyframe panel's spline controls (tension, continuity, bias): each spin box edits the selected keyframe
as one undoable edit, the morph is refitted with them without aligning the keyframes again, and a project
saved from the window keeps them."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from app.gui.document import Document  # noqa: E402
from app.gui.keyframe_panel import KeyframePanel  # noqa: E402
from app.gui.undo import attach_undo_stack  # noqa: E402

NAMES = ("tension", "continuity", "bias")


def values(entry) -> tuple[float, float, float]:
    return (entry.tension, entry.continuity, entry.bias)


def test_the_spin_boxes_take_their_range_from_the_bounds_and_show_the_selected_keyframe(qtbot, tmp_path):
    doc = Document()
    panel = KeyframePanel(doc)
    qtbot.addWidget(panel)
    a, b = doc.add_images([tmp_path / "a.png", tmp_path / "b.png"])
    for name in NAMES:
        spin = panel.tcb_spins[name]
        assert (spin.minimum(), spin.maximum(), spin.singleStep(), spin.decimals()) == (-1.0, 1.0, 0.1, 2)
        assert not spin.keyboardTracking() and name.capitalize() in spin.toolTip()
    assert panel.tcb_spins["tension"] is panel.tension_spin
    doc.set_timing(b.uid, tension=0.5, continuity=-0.25, bias=1.0)
    panel.select(b.uid)
    assert (panel.tension_spin.value(), panel.continuity_spin.value(), panel.bias_spin.value()) == (0.5, -0.25, 1.0)
    panel.select(a.uid)
    assert (panel.tension_spin.value(), panel.continuity_spin.value(), panel.bias_spin.value()) == (0.0, 0.0, 0.0)


def test_a_spin_box_edit_changes_the_keyframe_and_undo_restores_it(qtbot, tmp_path):
    doc = Document()
    panel = KeyframePanel(doc)
    qtbot.addWidget(panel)
    stack = attach_undo_stack(doc, panel)
    a, b, c = doc.add_images([tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"])
    refits = []
    doc.subscribe(lambda event, **data: refits.append(event) if event == "settings" else None)
    panel.select(b.uid)
    before = stack.index()
    panel.tension_spin.setValue(0.8)
    assert values(b.entry) == (0.8, 0.0, 0.0) and refits == ["settings"]
    assert stack.text(stack.index() - 1) == "Change tension of keyframe b"
    panel.continuity_spin.setValue(-1.0)
    assert stack.text(stack.index() - 1) == "Change continuity of keyframe b"
    panel.bias_spin.setValue(-0.3)
    assert stack.text(stack.index() - 1) == "Change bias of keyframe b"
    assert values(b.entry) == (0.8, -1.0, -0.3)
    assert values(a.entry) == values(c.entry) == (0.0, 0.0, 0.0)  # only the selected keyframe
    assert stack.index() == before + 3  # one edit each
    stack.undo()
    assert values(doc.item(b.uid).entry) == (0.8, -1.0, 0.0) and panel.bias_spin.value() == 0.0
    stack.undo()
    stack.undo()
    assert values(doc.item(b.uid).entry) == (0.0, 0.0, 0.0)
    assert (panel.tension_spin.value(), panel.continuity_spin.value()) == (0.0, 0.0)  # the panel follows
    stack.redo()
    assert values(doc.item(b.uid).entry) == (0.8, 0.0, 0.0) and panel.tension_spin.value() == 0.8
    n = stack.index()
    doc.set_timing(b.uid, tension=0.8)  # no change: no edit
    assert stack.index() == n
    from shapes_core.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="tension"):
        doc.set_timing(b.uid, tension=1.5)
    assert values(doc.item(b.uid).entry) == (0.8, 0.0, 0.0)


def test_tension_from_the_panel_refits_without_aligning_and_a_saved_project_keeps_it(
    qtbot, make_window, wait_for_frames, dialogs, tmp_path, monkeypatch
):
    import shapes_core.morph as morph_module
    import shapes_core.morphing.fit as fit_module

    w = make_window(samples=True)
    wait_for_frames(w)
    default = w.session.morph
    calls = []
    real = fit_module.align_keyframes
    # the morph's own alignment, by the fit or the app's partial realignment (not the mirror check's)
    for module in (fit_module, morph_module):
        monkeypatch.setattr(module, "align_keyframes", lambda *a, **k: calls.append(1) or real(*a, **k))
    turtle = w.doc.keyframes[1]  # at t = 1 (uniform timing)
    w.keyframe_panel.select(turtle.uid)
    w.keyframe_panel.tension_spin.setValue(1.0)
    assert turtle.entry.tension == 1.0
    qtbot.waitUntil(lambda: w.session.morph is not default and w.session.frames_complete, timeout=20000)
    ts = np.array([0.5, 1.0, 1.5])
    tense, plain = w.session.morph.speed(ts), default.speed(ts)
    assert plain[1] > 0.2 * plain[0]  # by default the shape passes the turtle moving
    assert tense[1] < 1e-3 * plain[1]  # tension 1: at rest there
    assert calls == []  # the alignment was reused: a timing edit
    w.keyframe_panel.bias_spin.setValue(-0.5)
    dialogs.save_path = str(tmp_path / "m.smproj")
    assert w.files.save()
    other = make_window()
    assert other.files.open_project_file(tmp_path / "m.smproj")
    zero = (0.0, 0.0, 0.0)
    assert [values(k.entry) for k in other.doc.keyframes] == [zero, (1.0, 0.0, -0.5), zero, zero]
    other.keyframe_panel.select(other.doc.keyframes[1].uid)
    assert (other.keyframe_panel.tension_spin.value(), other.keyframe_panel.bias_spin.value()) == (1.0, -0.5)
    wait_for_frames(other)
    assert other.session.morph.speed(np.array([1.0]))[0] < 1e-3 * plain[1]
