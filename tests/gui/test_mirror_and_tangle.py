"""Mirrored keyframes (Mirror box, hint badge) and the tangle report (red ticks on the timeline) in the GUI."""

import json
import threading

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QPoint
from PySide6.QtGui import QColor

from app.cli import SAMPLE_DIR
from app.gui import compute
from app.gui.document import Document
from app.gui.frame_cache import FrameCache
from app.gui.keyframe_panel import KeyframePanel
from app.gui.timeline import CROSSING_COLOUR, TimelinePanel
from shapes_core.contours import load_image
from shapes_core.mirror import MirrorHint
from shapes_core.pipeline import extract_outline
from shapes_core.polygon import crossing_frames
from shapes_core.project import ExtractionOptions
from tests.hard_shapes import letter_p_image

pytestmark = pytest.mark.gui

SQUARE = np.array([[100.0, 100.0], [300.0, 100.0], [300.0, 300.0], [100.0, 300.0]])
BOW_TIE = np.array([[100.0, 100.0], [300.0, 300.0], [300.0, 100.0], [100.0, 300.0]])


def info(**kw):
    return type("Info", (), {"warnings": [], "threshold": 0.5, **kw})()


# ---------------------------------------------------------------------------------------------- widgets
def test_timeline_draws_red_ticks_at_the_frames_that_cross(qtbot):
    panel = TimelinePanel()
    qtbot.addWidget(panel)
    panel.resize(600, 100)
    panel.show()
    ruler = panel.ruler
    ruler.set_frames(11, np.ones(11, bool))
    flags = np.zeros(11, bool)
    flags[[3, 4]] = True
    ruler.set_crossing(flags)
    assert ruler.crossing_count == 2 and np.array_equal(ruler.crossing, flags)
    assert "2 of 11 frames have an outline that crosses itself: 4-5" in ruler.toolTip()
    image = ruler.grab().toImage()
    y = ruler.height() - 14 + 4  # in the ready strip
    red = CROSSING_COLOUR.name()
    assert QColor(image.pixel(QPoint(int(ruler._x(3)), y))).name() == red
    assert QColor(image.pixel(QPoint(int(ruler._x(4)), y))).name() == red
    assert QColor(image.pixel(QPoint(int(ruler._x(8)), y))).name() != red
    ruler.set_frames(11, np.ones(11, bool))  # a new morph: no flags until its frames are checked
    assert ruler.crossing_count == 0 and "crosses" not in ruler.toolTip()
    image = ruler.grab().toImage()
    assert QColor(image.pixel(QPoint(int(ruler._x(3)), y))).name() != red


def test_keyframe_panel_mirror_box_and_hint_badge(qtbot, tmp_path):
    doc = Document()
    panel = KeyframePanel(doc)
    qtbot.addWidget(panel)
    a, b = doc.add_images([tmp_path / "a.png", tmp_path / "b.png"])
    white = np.full((40, 40, 4), 255, np.uint8)
    for k in (a, b):
        doc.set_extraction_result(k.uid, SQUARE / 10, info(), white)
    events = []
    doc.subscribe(lambda event, **data: events.append((event, data)))
    panel.select(b.uid)
    assert not panel.mirror_check.isChecked()
    panel.mirror_check.setChecked(True)
    assert doc.item(b.uid).entry.extraction.mirror is True and doc.dirty
    assert ("keyframe", {"uid": b.uid}) in events  # re-extracted like any extraction change
    assert doc.to_project().keyframes[1].extraction.mirror is True

    hint = MirrorHint(1, "b", 0.4, 0.1, 0.75)
    doc.set_mirror_hints({b.uid: (hint, hint.message())})
    item = panel.list.item(1)
    assert "faces the other way" in item.text() and "faces the other way" not in panel.list.item(0).text()
    assert hint.message() in item.toolTip()
    panel.select(b.uid)
    assert "faces the other way from keyframe 1" in panel.message.text()
    badge = item.icon().pixmap(72, 72).toImage().pixelColor(10, 6)
    assert badge.blue() > 150 and badge.red() < 100  # the blue badge, top left
    plain = panel.list.item(0).icon().pixmap(72, 72).toImage().pixelColor(10, 6)
    assert plain.red() > 200
    doc.set_extraction(a.uid, smoothing=2.0)  # the keyframes changed: hints dropped
    assert doc.item(b.uid).mirror_message is None
    assert "faces the other way" not in panel.list.item(1).text()


@pytest.mark.parametrize(
    "change",
    [
        lambda doc, a, b: doc.reorder([b.uid, a.uid]),
        lambda doc, a, b: doc.remove(a.uid),
        lambda doc, a, b: doc.add_images(["c.png"]),
        lambda doc, a, b: doc.set_extraction(b.uid, mirror=True),
        lambda doc, a, b: doc.set_extraction_result(b.uid, SQUARE, info(), None),
        lambda doc, a, b: doc.set_extraction_error(b.uid, "no object"),
    ],
)
def test_hints_are_dropped_when_the_keyframes_change(change):
    doc = Document()
    a, b = doc.add_images(["a.png", "b.png"])
    doc.mark_saved("p.smproj")
    hint = MirrorHint(1, "b", 0.4, 0.1, 0.75)
    doc.set_mirror_hints({b.uid: (hint, "message")})
    assert doc.item(b.uid).mirror_hint is hint and not doc.dirty  # derived state: not a user change
    events = []
    doc.subscribe(lambda event, **data: events.append(event))
    change(doc, a, b)
    assert all(k.mirror_hint is None and k.mirror_message is None for k in doc.keyframes)
    assert "hints" in events


# ---------------------------------------------------------------------------------------------- compute (no Qt)
def test_extraction_with_mirror_flips_the_displayed_image_too(tmp_path):
    path = letter_p_image(tmp_path / "p.png")
    plain = compute.extract_keyframe(path, ExtractionOptions())
    mirrored = compute.extract_keyframe(path, ExtractionOptions(mirror=True), plain.image)
    assert not plain.mirrored and mirrored.mirrored
    np.testing.assert_array_equal(mirrored.image, plain.image[:, ::-1])
    np.testing.assert_allclose(mirrored.outline, extract_outline(load_image(path), ExtractionOptions(mirror=True)))
    # the outline overlays the displayed image: its centre lies on the mirrored side
    assert np.mean(mirrored.outline[:, 0]) == pytest.approx(240 - np.mean(plain.outline[:, 0]), abs=1.0)
    # re-extracting from the mirrored display copy with the mirror off flips it back
    back = compute.extract_keyframe(path, ExtractionOptions(), mirrored.image, image_mirrored=True)
    np.testing.assert_array_equal(back.image, plain.image)
    np.testing.assert_allclose(back.outline, plain.outline)


class FakeHandle:
    def __init__(self, bad):
        self.bad = set(bad)

    def outlines(self, ts, should_stop=None):
        return np.stack([BOW_TIE if int(t) in self.bad else SQUARE for t in ts])


def test_compute_frames_reports_crossing_chunk_by_chunk():
    chunks = []
    n = compute.compute_frames(
        FakeHandle({2, 5}),
        np.arange(7.0),
        np.arange(7),
        lambda i, o, c: chunks.append((i.copy(), c.copy())),
        chunk=3,
        crossing=True,
    )
    assert n == 7 and len(chunks) == 3
    flags = np.zeros(7, bool)
    for idx, c in chunks:
        assert c.dtype == bool and c.shape == idx.shape
        flags[idx] = c
    assert np.flatnonzero(flags).tolist() == [2, 5]
    plain = []
    compute.compute_frames(FakeHandle({2}), np.arange(3.0), np.arange(3), lambda i, o: plain.append(i))
    assert len(plain) == 1  # without crossing: the two-argument form


def test_frame_cache_keeps_the_crossing_flags():
    cache = FrameCache(np.arange(5.0))
    cache.put([3, 1], np.ones((2, 4, 2)), [True, False])
    cache.put([0], np.ones((1, 4, 2)))
    assert cache.crossing.tolist() == [False, False, False, True, False]
    assert cache.crossing_frames.tolist() == [3]
    cache.put([3], np.ones((1, 4, 2)), [False])
    assert not cache.crossing.any()
    with pytest.raises(ValueError, match="crossing"):
        cache.put([2], np.ones((1, 4, 2)), [True, False])


# ---------------------------------------------------------------------------------------------- the window
def test_a_keyframe_facing_the_other_way_gets_a_badge_and_the_mirror_box_fixes_it(
    qtbot, make_window, wait_for_frames, tmp_path, dialogs, monkeypatch
):
    threads = []
    real = compute.compute_mirror_hints

    def recording(*args, **kwargs):
        threads.append(threading.current_thread())
        return real(*args, **kwargs)

    monkeypatch.setattr(compute, "compute_mirror_hints", recording)
    left = letter_p_image(tmp_path / "p-left.png")
    right = letter_p_image(tmp_path / "p-right.png", flip=True, offset=(25, 10))
    w = make_window(frames=5)
    w.files.add_images([left, right])
    wait_for_frames(w)
    qtbot.waitUntil(lambda: bool(w.doc.keyframes[1].mirror_message), timeout=20000)
    assert threads and threading.main_thread() not in threads  # computed in a worker
    first, second = w.doc.keyframes
    assert first.mirror_message is None
    assert second.mirror_message.startswith("keyframe 2 (p-right) faces the other way from keyframe 1")
    assert second.mirror_message.endswith("tick its Mirror box to flip it")  # the app's own fix, no --mirror
    assert "--mirror" not in second.mirror_message
    assert w.session.mirror_hint_messages() == [second.mirror_message]
    panel = w.keyframe_panel
    assert "faces the other way" in panel.list.item(1).text()

    panel.select(second.uid)
    panel.mirror_check.setChecked(True)  # the fix
    assert second.mirror_message is None  # dropped at once
    qtbot.waitUntil(lambda: second.image_mirrored, timeout=20000)
    wait_for_frames(w)
    qtbot.waitUntil(lambda: not w.session.hints_slot.busy, timeout=20000)
    qtbot.wait(50)
    assert second.mirror_message is None and "faces the other way" not in panel.list.item(1).text()
    shown = np.asarray(Image.open(right).convert("RGBA"))
    np.testing.assert_array_equal(second.image, shown[:, ::-1])  # the displayed image flipped too
    np.testing.assert_allclose(second.outline, extract_outline(load_image(right), ExtractionOptions(mirror=True)))
    dialogs.save_path = str(tmp_path / "m.smproj")
    w.actions_by_key["save"].trigger()
    data = json.loads((tmp_path / "m.smproj").read_text())
    assert [k["extraction"]["mirror"] for k in data["keyframes"]] == [False, True]

    other = make_window(frames=5)  # and it loads mirrored
    assert other.files.open_project_file(tmp_path / "m.smproj")
    wait_for_frames(other)
    assert other.doc.keyframes[1].entry.extraction.mirror and other.doc.keyframes[1].image_mirrored
    np.testing.assert_allclose(other.doc.keyframes[1].outline, second.outline)


def test_the_timeline_marks_the_frames_whose_outline_crosses_itself(qtbot, make_window, wait_for_frames, monkeypatch):
    import shapes_core.polygon as polygon

    threads = []
    real = polygon.crossing_frames

    def recording(outlines):
        threads.append(threading.current_thread())
        return real(outlines)

    monkeypatch.setattr(polygon, "crossing_frames", recording)
    w = make_window(frames=21)
    w.doc.set_settings(elastic=False)
    w.files.add_images([SAMPLE_DIR / "hand.png", SAMPLE_DIR / "star.png"])
    wait_for_frames(w)
    assert threads and threading.main_thread() not in threads  # checked in the frame worker
    expected = real(w.session.cache.outlines)
    np.testing.assert_array_equal(w.session.cache.crossing, expected)
    np.testing.assert_array_equal(w.timeline.ruler.crossing, expected)
    if expected.any():
        from shapes_core.pipeline import crossing_summary

        assert crossing_summary(expected) in w.status_label.text()
        assert crossing_summary(expected) in w.timeline.ruler.toolTip()
    # a new morph starts with no marks, and the marks follow its frames
    w.doc.set_output(frames=9)
    assert w.timeline.ruler.crossing_count == 0 or len(w.timeline.ruler.crossing) == 9
    wait_for_frames(w)
    np.testing.assert_array_equal(w.timeline.ruler.crossing, crossing_frames(w.session.cache.outlines))
