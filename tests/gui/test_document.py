"""The plain-Python document model (no Qt)."""

from pathlib import Path

import numpy as np
import pytest

from app.gui.document import Document
from shapes_core.errors import InvalidInputError
from shapes_core.project import load_project, save_project


def recorder(doc):
    events = []
    doc.subscribe(lambda event, **data: events.append((event, data)))
    return events


def test_add_remove_move_notify_and_set_dirty():
    doc = Document()
    events = recorder(doc)
    a, b, c = doc.add_images(["a.png", "b.png", "c.png"])
    assert [k.name for k in doc.keyframes] == ["a", "b", "c"]
    assert doc.dirty and ("dirty", {}) in events and ("keyframes", {}) in events
    doc.move(c.uid, 0)
    assert [k.name for k in doc.keyframes] == ["c", "a", "b"]
    doc.reorder([a.uid, b.uid, c.uid])
    assert [k.name for k in doc.keyframes] == ["a", "b", "c"]
    with pytest.raises(ValueError, match="permutation"):
        doc.reorder([a.uid, b.uid])
    doc.remove(b.uid)
    assert [k.name for k in doc.keyframes] == ["a", "c"]
    with pytest.raises(KeyError):
        doc.item(b.uid)


def test_status_follows_extraction_results():
    doc = Document()
    (k,) = doc.add_images(["a.png"])
    assert k.status == "pending" and doc.pending()
    doc.set_extraction_result(k.uid, [[0, 0], [1, 0], [1, 1]], None, None)
    assert k.status == "ok" and not doc.pending() and doc.morph_items() == [k]
    doc.set_extraction_error(k.uid, "no object found")
    assert k.status == "error" and k.error == "no object found" and doc.morph_items() == []


def test_extraction_change_emits_keyframe_event_only_when_changed():
    doc = Document()
    (k,) = doc.add_images(["a.png"])
    events = recorder(doc)
    doc.set_extraction(k.uid, threshold=0.4)
    doc.set_extraction(k.uid, threshold=0.4)
    assert [e for e in events if e[0] == "keyframe"] == [("keyframe", {"uid": k.uid})]
    assert k.entry.extraction.threshold == 0.4


def test_set_time_switches_to_explicit_timing_and_fills_the_others():
    doc = Document()
    a, b, c = doc.add_images(["a.png", "b.png", "c.png"])
    doc.set_time(b.uid, 1.5, fill_times={a.uid: 0.0, b.uid: 1.0, c.uid: 2.0})
    assert doc.settings.timing == "explicit"
    assert [k.entry.time for k in doc.keyframes] == [0.0, 1.5, 2.0]


def test_settings_are_validated():
    doc = Document()
    with pytest.raises(InvalidInputError, match="n_samples"):
        doc.set_settings(n_samples=5)
    doc.set_settings(n_samples=100, loop=True)
    assert doc.settings.n_samples == 100 and doc.settings.loop


def test_output_options_reject_unknown_names():
    doc = Document()
    events = recorder(doc)
    doc.set_output(frames=30, fps=12.0)
    assert ("output", {"fields": {"frames", "fps"}}) in events
    with pytest.raises(ValueError, match="unknown output"):
        doc.set_output(speed=3)


def test_project_round_trip(tmp_path):
    doc = Document()
    a, b = doc.add_images([tmp_path / "a.png", tmp_path / "b.png"])
    doc.set_extraction(b.uid, invert=True, smoothing=2.0)
    doc.set_settings(n_samples=80, pose="normalize")
    doc.set_output(frames=40, fill="#ff0000")
    path = tmp_path / "p.smproj"
    save_project(doc.to_project(), path)
    doc.mark_saved(path)
    assert not doc.dirty and doc.title().startswith("p.smproj")

    other = Document()
    other.replace_with_project(load_project(path), path)
    assert [Path(k.entry.image).name for k in other.keyframes] == ["a.png", "b.png"]
    assert other.keyframes[1].entry.extraction.invert is True
    assert other.keyframes[1].entry.extraction.smoothing == 2.0
    assert other.settings == doc.settings
    assert other.output.frames == 40 and other.output.fill == "#ff0000"
    assert not other.dirty and other.path == path


def test_title_marks_unsaved_changes():
    doc = Document()
    assert doc.title() == "Untitled — shapemorph"
    doc.add_images(["a.png"])
    assert doc.title() == "Untitled * — shapemorph"


def test_set_time_fills_by_keyframe_and_keeps_a_left_out_one_in_order():
    doc = Document()
    a, b, c, d = doc.add_images(["a.png", "b.png", "c.png", "d.png"])
    doc.set_time(d.uid, 5.0, fill_times={a.uid: 0.0, c.uid: 2.0, d.uid: 3.0})  # b has no morph time
    assert [k.entry.time for k in doc.keyframes] == [0.0, 1.0, 2.0, 5.0]


def test_gui_extraction_equals_batch_extraction_on_a_16_bit_image(tmp_path):
    """The GUI traces the file at full bit depth, as the batch pipeline does (not its 8-bit display copy)."""
    from PIL import Image

    from app.gui.compute import extract_keyframe
    from shapes_core.contours import extract_contour, load_image
    from shapes_core.project import ExtractionOptions

    yy, xx = np.mgrid[0:120, 0:160]
    grey = np.where((xx - 80) ** 2 / 50**2 + (yy - 60) ** 2 / 30**2 < 1, 9000, 52000)
    grey = grey + (xx * 7 % 13)  # 16-bit detail an 8-bit copy would round away
    path = tmp_path / "deep.png"
    Image.fromarray(grey.astype(np.uint16)).save(path)
    gui = extract_keyframe(path, ExtractionOptions())
    batch = extract_contour(load_image(path))
    np.testing.assert_array_equal(gui.outline, batch)
    assert gui.image.dtype == np.uint8 and gui.image.shape == (120, 160, 4)
