"""The picture fill in the app: the Picture fill action, the canvas drawing the keyframes' pictures (the same
pixels as the export), and the export dialog's Fill: Colour / Image choice."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

pytest.importorskip("PySide6")

from app.cli import sample_keyframe_paths  # noqa: E402
from app.gui.export_dialog import ExportDialog  # noqa: E402
from app.gui.export_settings import ExportSettings  # noqa: E402
from shapes_core.project import IMAGE_FILL  # noqa: E402
from shapes_core.render import DEFAULT_FILL  # noqa: E402


def textured_keyframes(folder, count=3):
    """The first sample keyframes with their silhouettes filled by a dark colour pattern (nothing near white,
    so that the extraction finds the silhouette), on white."""
    folder.mkdir()
    paths = []
    for i, path in enumerate(sample_keyframe_paths()[:count]):
        grey = np.asarray(Image.open(path).convert("L"))
        yy, xx = np.mgrid[0 : grey.shape[0], 0 : grey.shape[1]]
        pattern = np.stack([90 + 80 * np.sin(xx / 7.0), 90 + 80 * np.sin(yy / 9.0 + i), (xx // 16) % 2 * 160], -1)
        image = np.full(grey.shape + (3,), 255, np.uint8)
        image[grey < 128] = pattern[grey < 128].astype(np.uint8)
        Image.fromarray(image).save(folder / f"k{i}.png")
        paths.append(folder / f"k{i}.png")
    return paths


def qimage_rgba(image):
    image = image.convertToFormat(image.Format.Format_RGBA8888)
    raw = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine())
    return raw[:, : 4 * image.width()].reshape(image.height(), image.width(), 4).copy()


@pytest.fixture
def picture_window(make_window, wait_for_frames, tmp_path):
    w = make_window(frames=9)
    w.files.add_images(textured_keyframes(tmp_path / "keys"))
    wait_for_frames(w)
    return w


def test_the_picture_fill_action_fills_the_canvas_with_the_pictures_and_undo_takes_it_back(qtbot, picture_window):
    w = picture_window
    assert not w.picture_action.isChecked() and not w.canvas.shows_picture
    w.picture_action.trigger()
    assert w.doc.output.fill == IMAGE_FILL
    qtbot.waitUntil(lambda: w.canvas.shows_picture, timeout=20000)  # the pictures are prepared in the background
    w.seek(4)
    assert w.canvas.shows_picture
    w.undo_stack.undo()
    assert w.doc.output.fill == DEFAULT_FILL and not w.picture_action.isChecked() and not w.canvas.shows_picture
    w.undo_stack.redo()
    assert w.picture_action.isChecked() and w.canvas.shows_picture  # prepared already: at once
    w.picture_action.trigger()  # back to the colour the fill had
    assert w.doc.output.fill == DEFAULT_FILL


def test_the_canvas_at_actual_size_shows_the_pixels_the_export_writes(qtbot, picture_window, tmp_path):
    """At 100 % the canvas's picture of a frame is the export's frame, pixel for pixel inside the silhouette
    (the export paints the same frame with the same keyframe pictures: the GUI and the batch agree)."""
    w = picture_window
    w.picture_action.trigger()
    qtbot.waitUntil(lambda: w.canvas.shows_picture, timeout=20000)
    w.canvas.resize(600, 600)
    w.canvas.actual_size()
    w.seek(3)  # an in-between frame
    shown = qimage_rgba(w.canvas._picture)  # noqa: SLF001 - what the canvas draws
    assert shown.shape[:2] == (400, 400)
    target = tmp_path / "frames"
    settings = ExportSettings(format="png", path=str(target), start=0, stop=9, width=400, height=400, fill="image")
    assert settings.picture
    w.exporter.start(settings)
    qtbot.waitUntil(lambda: (target / "frame-0004.png").exists() and w.exporter.target is None, timeout=20000)
    exported = np.asarray(Image.open(target / "frame-0004.png").convert("RGB")).astype(int)
    inside = shown[..., 3] == 255
    assert inside.sum() > 10000
    diff = np.abs(shown[..., :3].astype(int) - exported)[inside]
    assert diff.max() <= 1, diff.max()
    assert len(np.unique(exported[inside], axis=0)) > 500  # a picture, not a flat fill
    # the keyframe frame of the export is the keyframe's image, inside its outline
    from shapes_core.render.raster import coverage

    first = np.asarray(Image.open(target / "frame-0001.png").convert("RGB")).astype(float)
    key = np.asarray(Image.open(w.doc.keyframes[0].entry.image).convert("RGB")).astype(float)
    solid = coverage(w.doc.keyframes[0].outline, (400, 400)) == 255
    assert solid.sum() > 20000
    mse = np.mean((first[solid] - key[solid]) ** 2)
    assert 10 * np.log10(255.0**2 / max(mse, 1e-12)) >= 40


def test_the_export_dialog_offers_the_image_fill_for_raster_formats(qtbot):
    dialog = ExportDialog(
        ExportSettings(format="gif", path="/tmp/m.gif", fill="image"), n_frames=10, frame_size=(100, 80)
    )
    qtbot.addWidget(dialog)
    assert dialog.fill_kind.currentData() == IMAGE_FILL and not dialog.fill_button.isEnabled()
    assert dialog.export_settings().fill == IMAGE_FILL and dialog.export_settings().picture
    dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("svg"))  # outlines only
    assert dialog.export_settings().fill != IMAGE_FILL and dialog.fill_button.isEnabled()
    assert "stores outlines" in dialog.note.text()
    dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("mp4"))
    assert dialog.export_settings().fill == IMAGE_FILL
    dialog.fill_kind.setCurrentIndex(dialog.fill_kind.findData("colour"))
    assert dialog.export_settings().fill == dialog.fill_button.colour() and dialog.fill_button.isEnabled()


def test_a_project_with_the_picture_fill_opens_with_it(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    w.doc.set_output(fill="image")
    assert w.picture_action.isChecked()
    qtbot.waitUntil(lambda: w.canvas.shows_picture, timeout=20000)
    assert w.exporter.default_settings().fill == IMAGE_FILL
    assert w.doc.to_project().output.fill == "image"


def test_an_interior_pin_outside_its_silhouette_is_left_out_and_said(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    said = []
    w.view.pictures.problem = said.append
    a = w.doc.keyframes[0]
    w.doc.set_pins(a.uid, [[[1.0, 1.0], [200.0, 200.0]]], kind="interior_pins")  # (1, 1): the white corner
    w.doc.set_output(fill="image")
    qtbot.waitUntil(lambda: w.canvas.shows_picture, timeout=20000)  # drawn, without that pin
    assert said and "interior pin 1" in said[0] and "not inside the silhouette" in said[0]
