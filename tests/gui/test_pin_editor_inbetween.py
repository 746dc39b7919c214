"""The pin editor's middle panel: the morph's in-between of the pair, taken from the session's frames (the one
nearest the segment's middle, another with the slider), drawn in the correspondence band's colours with the
pins where the morph takes them; "computing" after a pin edit until the new morph's frame is in."""

from __future__ import annotations

import threading

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPointF, Qt  # noqa: E402

from app.cli import sample_keyframe_paths  # noqa: E402
from app.gui.pin_editor import BETWEEN, band_colours  # noqa: E402
from app.gui.pin_inbetween import COMPUTING_MORPH, blend_weight, frame_hues, morphed_pins  # noqa: E402


def open_pins(qtbot, w, wait_for_frames, keyframes=2, pair=0):
    """The first ``keyframes`` sample keyframes, fitted, in the pin editor on pair ``pair`` (its keyframe A);
    returns the editor once its middle panel shows the morph's frame."""
    w.files.add_images(sample_keyframe_paths()[:keyframes])
    wait_for_frames(w)
    w.resize(1400, 900)
    w.keyframe_panel.select(w.doc.keyframes[pair].uid)
    w.pins_action.trigger()
    editor = w.pin_editor
    qtbot.waitUntil(lambda: editor.canvas.between is not None and not editor.canvas.between.stale, timeout=5000)
    return editor


def _hue_gap(a: float, b: float) -> float:
    return abs((a - b + 180) % 360 - 180)


def test_the_middle_panel_shows_the_sessions_frame_nearest_the_middle_of_the_segment(
    qtbot, make_window, wait_for_frames
):
    w = make_window()
    editor = open_pins(qtbot, w, wait_for_frames)
    canvas, cache, morph = editor.canvas, w.session.cache, w.session.morph
    shown = canvas.between
    t_a, t_b = float(morph.times[0]), float(morph.times[1])
    inside = [k for k in range(len(cache)) if t_a < cache.times[k] < t_b]
    assert shown.frame == min(inside, key=lambda k: abs(cache.times[k] - (t_a + t_b) / 2))
    np.testing.assert_array_equal(shown.outline, cache.get(shown.frame))  # the very frame it says it shows
    assert canvas.panel_count() == 3 and not canvas.slider.isHidden() and canvas.slider.maximum() == len(inside) - 1
    # drawn in the band's colours: the point at morph parameter tau has the hue tau / N
    image = canvas.grab().toImage()
    tr, hues = canvas.transform(BETWEEN), shown.hues[0]
    checked = 0
    for j in range(0, len(shown.outline), 37):
        expected = 360 * hues[j]
        if _hue_gap(expected, 220) < 40:
            continue  # near the fill's blue: not telling
        colour = image.pixelColor(tr.map(QPointF(*shown.outline[j])).toPoint())
        assert colour.saturation() > 110 and _hue_gap(colour.hue(), expected) < 25, (j, expected, colour.hue())
        checked += 1
    assert checked > 10


def test_the_band_hue_counts_samples_so_matched_points_share_a_colour():
    t = np.linspace(0, 2 * np.pi, 900, endpoint=False)
    outline = np.column_stack([np.cos(t), np.sin(t)]) * 100
    u = np.linspace(0, 1, 16, endpoint=False) ** 1.6  # unevenly spaced samples, as an elastic warp leaves them
    samples = np.column_stack([np.cos(2 * np.pi * u), np.sin(2 * np.pi * u)]) * 100
    colours = band_colours(outline, samples)
    for k in range(1, 16):
        nearest = int(np.argmin(np.linalg.norm(outline - samples[k], axis=1)))
        assert _hue_gap(colours[nearest].hue(), 360 * k / 16) < 4  # sample k: hue k / N, whatever its arc length


def test_pins_are_drawn_where_the_morph_takes_them(qtbot, make_window, wait_for_frames):
    w = make_window(frames=9)
    editor = open_pins(qtbot, w, wait_for_frames, keyframes=3, pair=1)  # A is not the chain's first keyframe
    a, b = w.doc.keyframes[1:3]
    end_a, end_b = tuple(a.outline[len(a.outline) // 5]), tuple(b.outline[len(b.outline) // 3])
    editor.add(end_a, end_b)
    fit = w.session.fit
    qtbot.waitUntil(lambda: w.session.fit is not fit and not editor.canvas.between.stale, timeout=20000)
    wait_for_frames(w)  # the keyframes' own frames too
    morph, cache, shown = w.session.morph, w.session.cache, editor.canvas.between
    # the pin followed through the morph: in A's own frame at A's end, in B's at B's end
    for t, end in ((morph.times[1], end_a), (morph.times[2], end_b)):
        frame = cache.nearest_frame(t)
        rings, hues = frame_hues(morph, cache.get(frame))
        [(label, xy)] = morphed_pins(morph, 1, a.entry.pins, rings, hues, blend_weight(morph, 1, cache.times[frame]))
        assert label == "1" and np.linalg.norm(np.subtract(xy, end)) < 0.5
    rings, hues = frame_hues(morph, shown.outline)
    weight = blend_weight(morph, 1, cache.times[shown.frame])
    assert 0.2 < weight < 0.8 and shown.pins == morphed_pins(morph, 1, a.entry.pins, rings, hues, weight)
    assert np.min(np.linalg.norm(shown.outline - shown.pins[0][1], axis=1)) < 2.0  # on the in-between's outline
    image = editor.canvas.grab().toImage()  # first: the grab lays the hidden window out
    colour = image.pixelColor(editor.canvas.transform(BETWEEN).map(QPointF(*shown.pins[0][1])).toPoint())
    assert colour.red() > 230 and colour.green() > 230 and colour.blue() > 230  # the hollow pin's white centre


def test_after_a_pin_edit_it_says_computing_then_shows_the_new_morphs_frame(qtbot, make_window, wait_for_frames):
    w = make_window()
    editor = open_pins(qtbot, w, wait_for_frames)
    canvas, a, b = editor.canvas, *w.doc.keyframes[:2]
    old, fit = canvas.between.outline, w.session.fit
    editor.add(tuple(a.outline[100]), tuple(b.outline[len(b.outline) // 2]))
    assert canvas.between.message == COMPUTING_MORPH  # the old frame, dimmed
    np.testing.assert_array_equal(canvas.between.outline, old)
    qtbot.waitUntil(lambda: w.session.fit is not fit and not canvas.between.stale, timeout=20000)
    shown = canvas.between
    np.testing.assert_array_equal(shown.outline, w.session.cache.get(shown.frame))
    assert shown.outline.shape != old.shape or not np.allclose(shown.outline, old)  # the new morph's frame
    w.undo_stack.undo()  # and back: the pin gone, the frame follows again
    assert canvas.between.stale
    fit = w.session.fit
    qtbot.waitUntil(lambda: w.session.fit is not fit and not canvas.between.stale, timeout=20000)
    np.testing.assert_array_equal(canvas.between.outline, w.session.cache.get(canvas.between.frame))
    assert canvas.between.pins == []


def test_the_slider_picks_another_frame_of_the_segment_without_computing_on_the_gui_thread(
    qtbot, make_window, wait_for_frames, monkeypatch
):
    from app.gui import compute

    w = make_window()
    editor = open_pins(qtbot, w, wait_for_frames)
    canvas = editor.canvas
    on_gui_thread = []
    evaluate = compute.MorphHandle.outlines

    def outlines(self, *args, **kwargs):
        on_gui_thread.append(threading.current_thread() is threading.main_thread())
        return evaluate(self, *args, **kwargs)

    monkeypatch.setattr(compute.MorphHandle, "outlines", outlines)
    choices = canvas.between.choices
    canvas.slider.setValue(0)
    assert canvas.between.frame == choices[0] and not canvas.between.stale
    np.testing.assert_array_equal(canvas.between.outline, w.session.cache.get(choices[0]))
    canvas.slider.setValue(canvas.slider.maximum())
    assert canvas.between.frame == choices[-1]
    editor.refresh()  # a refresh keeps the frame chosen (as a fraction of the segment)
    assert canvas.between.frame == choices[-1]
    assert not any(on_gui_thread)


def test_the_middle_panel_can_be_hidden_to_give_a_and_b_the_room(qtbot, make_window, wait_for_frames):
    w = make_window()
    editor = open_pins(qtbot, w, wait_for_frames)
    canvas = editor.canvas
    width = canvas.panel(0).width()
    editor.between_action.setChecked(False)
    assert canvas.panel_count() == 2 and not not canvas.slider.isHidden() and canvas.panel(0).width() > 1.4 * width
    editor.between_action.setChecked(True)
    assert canvas.panel_count() == 3 and not canvas.slider.isHidden()


def test_at_1024_by_700_the_pin_editor_keeps_its_three_panels_inside_the_window(qtbot, make_window, wait_for_frames):
    w = make_window()
    w.show()
    editor = open_pins(qtbot, w, wait_for_frames)
    w.resize(1024, 700)
    qtbot.waitUntil(lambda: (w.width(), w.height()) == (1024, 700), timeout=5000)
    assert editor.minimumSizeHint().width() <= 400  # it does not widen the centre past the main canvas's own
    canvas = editor.canvas
    right = canvas.mapTo(w, canvas.rect().bottomRight())
    assert right.x() < 1024 and right.y() < 700
    rects = [canvas.panel(k) for k in range(3)]
    assert all(canvas.rect().toRectF().contains(r) and min(r.width(), r.height()) >= 100 for r in rects), rects
    # over the focused pin editor F fits its panels (not the hidden canvas) and a tap of Space still plays
    canvas.zoom_by(2.0, 0)
    canvas.setFocus()
    main_zoom = w.canvas.zoom
    qtbot.keyClick(canvas, Qt.Key.Key_F)
    assert canvas.views.is_fit and w.canvas.zoom == main_zoom
    qtbot.keyClick(canvas, Qt.Key.Key_Space)
    assert w.player.playing
    qtbot.keyClick(canvas, Qt.Key.Key_Space)
    assert not w.player.playing
