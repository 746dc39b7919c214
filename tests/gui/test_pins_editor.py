"""The pin editor: pins placed with the mouse reach the morph (honoured within a sample), crossing pins are
refused, right-click and Delete remove, every change is undoable, and reordering or mirroring keeps pins
meaningful."""

import numpy as np
from PySide6.QtCore import QPointF, Qt
from PySide6.QtTest import QTest

from app.gui.document import Document
from shapes_core.polygon import nearest_fractions, polygon_length, sample_closed
from shapes_core.project import KeyframeEntry
from shapes_core.shape_space.srv import prepare_outline


def click(w, side, xy, button=Qt.MouseButton.LeftButton):
    canvas = w.pin_editor.canvas
    q = canvas.transform(side).map(QPointF(*xy))
    QTest.mouseClick(canvas, button, Qt.KeyboardModifier.NoModifier, q.toPoint())


def open_pins(w, wait_for_frames):
    wait_for_frames(w)
    w.resize(1400, 900)
    w.keyframe_panel.select(w.doc.keyframes[0].uid)
    w.pins_action.trigger()
    assert w.views.currentWidget() is w.pin_editor
    return w.doc.keyframes[0], w.doc.keyframes[1]


def outline_point(item, fraction):
    return sample_closed(item.outline, np.array([fraction]))[0]


def place(w, a, b, fa, fb):
    click(w, 0, outline_point(a, fa))
    click(w, 1, outline_point(b, fb))


def test_clicked_pins_are_honoured_by_the_fitted_morph_and_undo_removes_them(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    a, b = open_pins(w, wait_for_frames)
    place(w, a, b, 0.1, 0.6)
    place(w, a, b, 0.5, 0.9)
    assert len(a.entry.pins) == 2 and w.actions_by_key["undo"].text() == "&Undo Add pin 2"
    # the clicks snapped onto the outlines (within a pixel of the points clicked)
    for (pa, pb), fa, fb in zip(a.entry.pins, (0.1, 0.5), (0.6, 0.9)):
        assert np.linalg.norm(np.subtract(pa, outline_point(a, fa))) < 1.5
        assert np.linalg.norm(np.subtract(pb, outline_point(b, fb))) < 1.5
    wait_for_frames(w)
    chain = w.session.morph.chain
    pa, pb = prepare_outline(a.outline), prepare_outline(b.outline)
    spacing = polygon_length(chain.curves[0]) / chain.curves.shape[1]
    for end_a, end_b in a.entry.pins:
        gaps = np.linalg.norm(chain.curves[0] - end_a, axis=1)
        j = int(np.argmin(gaps))
        assert gaps[j] <= spacing
        target = sample_closed(pb, nearest_fractions(pb, np.array([end_b]))[0])[0]
        assert np.linalg.norm(chain.curves[1][j] - target) < 1e-6
    assert w.session.matched_pair(a.uid, b.uid) is not None
    del pa
    w.actions_by_key["undo"].trigger()
    assert len(a.entry.pins) == 1
    w.actions_by_key["undo"].trigger()
    assert a.entry.pins == ()
    w.actions_by_key["redo"].trigger()
    assert len(a.entry.pins) == 1


def test_a_crossing_pin_is_refused_with_a_message(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    a, b = open_pins(w, wait_for_frames)
    place(w, a, b, 0.1, 0.5)
    place(w, a, b, 0.4, 0.75)
    place(w, a, b, 0.7, 0.6)  # between pins 1 and 2 on B, after both on A: the matching would run back
    assert len(a.entry.pins) == 2
    assert "refused" in w.pin_editor.hint.text() and "cross" in w.pin_editor.hint.text()


def test_right_click_and_delete_remove_pins_and_escape_drops_a_half_placed_one(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    a, b = open_pins(w, wait_for_frames)
    place(w, a, b, 0.1, 0.5)
    place(w, a, b, 0.4, 0.75)
    click(w, 1, a.entry.pins[0][1], Qt.MouseButton.RightButton)
    assert len(a.entry.pins) == 1 and w.actions_by_key["undo"].text() == "&Undo Remove pin 1"
    click(w, 0, a.entry.pins[0][0])  # selects it
    n_keyframes = len(w.doc.keyframes)
    QTest.keyClick(w.pin_editor.canvas, Qt.Key.Key_Delete)
    assert a.entry.pins == () and len(w.doc.keyframes) == n_keyframes  # the pin went, not the keyframe
    click(w, 0, outline_point(a, 0.3))
    assert w.pin_editor.canvas.pending is not None
    QTest.keyClick(w.pin_editor.canvas, Qt.Key.Key_Escape)
    assert w.pin_editor.canvas.pending is None
    click(w, 1, outline_point(b, 0.3))  # a click on B alone places nothing
    assert a.entry.pins == ()


def test_dragging_a_pin_moves_it_along_the_outline(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    a, b = open_pins(w, wait_for_frames)
    place(w, a, b, 0.1, 0.5)
    canvas = w.pin_editor.canvas
    start = canvas.transform(1).map(QPointF(*a.entry.pins[0][1])).toPoint()
    end = canvas.transform(1).map(QPointF(*outline_point(b, 0.55))).toPoint()
    QTest.mousePress(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start)
    QTest.mouseMove(canvas, end)
    QTest.mouseRelease(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, end)
    moved = a.entry.pins[0][1]
    assert np.linalg.norm(np.subtract(moved, outline_point(b, 0.55))) < 1.5
    assert w.actions_by_key["undo"].text() == "&Undo Move pin 1"


def test_the_pin_view_screenshot_shows_numbered_pins(qtbot, make_window, wait_for_frames, tmp_path):
    w = make_window(samples=True)
    a, b = open_pins(w, wait_for_frames)
    place(w, a, b, 0.1, 0.5)
    image = w.pin_editor.canvas.grab().toImage()
    q = w.pin_editor.canvas.transform(0).map(QPointF(*a.entry.pins[0][0])).toPoint()
    colour = image.pixelColor(q)
    assert colour.red() > 200 and colour.green() > 150 and colour.blue() < 80  # the selected pin's yellow disc


def doc_with(n, pins_on_first=True):
    doc = Document()
    doc.add_images([f"k{i}.png" for i in range(n)])
    if pins_on_first:
        doc.keyframes[0].entry = KeyframeEntry(doc.keyframes[0].entry.image, pins=[[[1, 2], [3, 4]]])
    return doc


def test_reordering_drops_the_pins_whose_partner_changed_and_undo_brings_them_back():
    doc = doc_with(3)
    edits = []
    doc.on_edit = lambda label, before, after: edits.append(before)
    doc.keyframes[1].entry.pins = (((5.0, 6.0), (7.0, 8.0)),)
    first, second, third = (k.uid for k in doc.keyframes)
    doc.move(third, 1)  # order: first, third, second -> both pins lose their partner
    assert doc.item(first).entry.pins == () and doc.item(second).entry.pins == ()
    doc.restore(edits[-1])
    assert doc.item(first).entry.pins == (((1.0, 2.0), (3.0, 4.0)),)
    doc.remove(third)  # first -> second unchanged, second is now last
    assert doc.item(first).entry.pins == (((1.0, 2.0), (3.0, 4.0)),) and doc.item(second).entry.pins == ()


def test_mirroring_a_keyframe_flips_its_pin_points_with_the_image():
    doc = doc_with(2)
    a, b = doc.keyframes
    for item in (a, b):
        item.image = np.zeros((50, 100, 4), np.uint8)  # 100 px wide
    doc.set_extraction(b.uid, mirror=True)  # B's end of the pins flips: x -> 99 - x
    assert a.entry.pins == (((1.0, 2.0), (96.0, 4.0)),)
    doc.set_extraction(a.uid, mirror=True)
    assert a.entry.pins == (((98.0, 2.0), (96.0, 4.0)),)


def test_the_last_keyframe_cannot_get_pins():
    doc = doc_with(2, pins_on_first=False)
    try:
        doc.set_pins(doc.keyframes[1].uid, [[[1, 2], [3, 4]]])
    except ValueError as exc:
        assert "no next keyframe" in str(exc)
    else:
        raise AssertionError("pins on the last keyframe were accepted")


def deep_inside(item):
    """The point of ``item``'s silhouette farthest from its outline (image pixels)."""
    import cv2

    from shapes_core.render.raster import coverage

    h, w = item.image.shape[:2]
    depth = cv2.distanceTransform((coverage(item.outline, (w, h)) > 127).astype(np.uint8), cv2.DIST_L2, 5)
    y, x = np.unravel_index(np.argmax(depth), depth.shape)
    return np.array([x + 0.5, y + 0.5])


def test_clicks_inside_the_silhouettes_place_an_interior_pin_that_moves_the_picture(
    qtbot, make_window, wait_for_frames, tmp_path
):
    from test_picture_fill import textured_keyframes

    w = make_window()
    w.files.add_images(textured_keyframes(tmp_path / "keys"))
    a, b = open_pins(w, wait_for_frames)
    w.picture_action.trigger()
    w.seek(5)  # between the first two keyframes
    qtbot.waitUntil(lambda: w.view.pictures.picture(5, w.session.cache.get(5), 1.0) is not None, timeout=20000)
    before = w.view.pictures.picture(5, w.session.cache.get(5), 1.0).copy()
    inside_a, inside_b = deep_inside(a), deep_inside(b)
    click(w, 0, inside_a)
    click(w, 1, outline_point(b, 0.3))  # the left end is inside: the right must be too
    assert a.entry.interior_pins == () and "inside the silhouette" in w.pin_editor.hint.text()
    click(w, 1, inside_b + (12, -8))
    assert len(a.entry.interior_pins) == 1 and a.entry.pins == ()
    assert np.allclose(a.entry.interior_pins[0][0], inside_a, atol=1.0)
    assert w.actions_by_key["undo"].text() == "&Undo Add interior pin 1"
    qtbot.waitUntil(lambda: w.view.pictures.picture(5, w.session.cache.get(5), 1.0) is not None, timeout=20000)
    after = w.view.pictures.picture(5, w.session.cache.get(5), 1.0)
    assert np.any(before != after)  # the picture follows the pin; the outline (its alpha) does not change
    np.testing.assert_array_equal(before[..., 3], after[..., 3])
    click(w, 0, a.entry.interior_pins[0][0], Qt.MouseButton.RightButton)
    assert a.entry.interior_pins == () and w.actions_by_key["undo"].text() == "&Undo Remove interior pin 1"
    w.undo_stack.undo()
    assert len(a.entry.interior_pins) == 1


def test_interior_pins_go_to_the_project_file_and_back(tmp_path):
    from shapes_core.project import Project, load_project, save_project

    project = Project(
        [KeyframeEntry(tmp_path / "a.png", interior_pins=[[[10, 20], [30, 40]]]), KeyframeEntry(tmp_path / "b.png")]
    )
    save_project(project, tmp_path / "p.json")
    back = load_project(tmp_path / "p.json")
    assert back.keyframes[0].interior_pins == (((10.0, 20.0), (30.0, 40.0)),)


def test_reordering_and_mirroring_treat_interior_pins_as_pins():
    doc = doc_with(3, pins_on_first=False)
    a = doc.keyframes[0]
    a.entry.interior_pins = (((1.0, 2.0), (3.0, 4.0)),)
    for item in doc.keyframes:
        item.image = np.zeros((50, 100, 4), np.uint8)
    doc.set_extraction(a.uid, mirror=True)
    assert a.entry.interior_pins == (((98.0, 2.0), (3.0, 4.0)),)
    doc.move(doc.keyframes[2].uid, 1)
    assert a.entry.interior_pins == ()
