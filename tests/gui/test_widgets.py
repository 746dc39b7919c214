"""The widgets on their own: canvas, timeline, settings panel, keyframe panel, export dialog."""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QColor

from app.gui.canvas import MorphCanvas
from app.gui.document import Document
from app.gui.export_dialog import ExportDialog
from app.gui.export_settings import ExportSettings, path_for_format
from app.gui.keyframe_panel import KeyframePanel
from app.gui.settings_panel import SettingsPanel
from app.gui.timeline import TimelinePanel

pytestmark = pytest.mark.gui

SQUARE = np.array([[100.0, 100.0], [300.0, 100.0], [300.0, 300.0], [100.0, 300.0]])
DIAMOND = np.array([[200.0, 50.0], [350.0, 200.0], [200.0, 350.0], [50.0, 200.0]])


def test_canvas_draws_the_frame_fitted_and_antialiased(qtbot):
    canvas = MorphCanvas()
    qtbot.addWidget(canvas)
    canvas.resize(420, 420)
    canvas.set_frame_size((400, 400))
    canvas.set_style("#ff0000", None, "#ffffff")
    canvas.set_frame(SQUARE)
    assert np.array_equal(canvas.drawn_outline(), SQUARE)
    image = canvas.grab().toImage()
    tr = canvas.frame_transform()
    inside = tr.map(QPointF(200, 200)).toPoint()
    outside = tr.map(QPointF(50, 50)).toPoint()
    assert QColor(image.pixel(inside)).name() == "#ff0000"
    assert QColor(image.pixel(outside)).name() == "#ffffff"
    # antialiasing: along a row crossing a slanted edge some pixels are blends of the two colours
    canvas.set_frame(DIAMOND)
    image = canvas.grab().toImage()
    y = int(tr.map(QPointF(200, 130)).y())
    row = {QColor(image.pixel(QPoint(x, y))).name() for x in range(canvas.width())}
    assert row - {"#ff0000", "#ffffff", QColor(58, 60, 64).name()}


def test_canvas_overlays_paint_without_errors(qtbot):
    canvas = MorphCanvas()
    qtbot.addWidget(canvas)
    canvas.resize(300, 300)
    canvas.set_frame(SQUARE)
    canvas.set_ghosts([SQUARE + 10], [SQUARE - 10])
    canvas.set_keyframe_outlines([SQUARE * 0.5])
    canvas.set_control_outlines([SQUARE * 0.8])
    canvas.set_overlays(onion=True, keyframes=True, controls=True, correspondence=True)
    canvas.set_style("#1f4e9c", "#000000", None)
    canvas.set_message("Computing…")
    plain = MorphCanvas()
    qtbot.addWidget(plain)
    plain.resize(300, 300)
    plain.set_frame(SQUARE)
    assert canvas.grab().toImage() != plain.grab().toImage()
    with pytest.raises(ValueError, match="overlay"):
        canvas.set_overlays(sparkles=True)


def test_timeline_click_and_drag_scrub(qtbot):
    panel = TimelinePanel()
    qtbot.addWidget(panel)
    panel.resize(600, 100)
    panel.show()
    panel.ruler.set_frames(11)
    requested = []
    panel.frameRequested.connect(requested.append)
    ruler = panel.ruler
    x_mid = int(ruler._x(5))
    qtbot.mouseClick(ruler, Qt.MouseButton.LeftButton, pos=QPoint(x_mid, 20))
    assert requested[-1] == 5
    assert ruler.frame_at(ruler._x(10) + 30) == 10 and ruler.frame_at(-5) == 0
    panel.set_position(5, 11, 0.5)
    assert "frame 6 / 11" in panel.position.toolTip()
    # the whole line when it fits, the short form when the window is too narrow for it
    label = panel.position
    assert label.text() == (
        "frame 6 / 11   t = 0.500"
        if label.fontMetrics().horizontalAdvance(label.toolTip()) <= label.width()
        else "6/11"
    )
    label.resize(20, label.height())
    assert label.text() == "6/11"
    label.resize(400, label.height())
    assert label.text() == "frame 6 / 11   t = 0.500"


def test_settings_panel_binds_both_ways(qtbot):
    doc = Document()
    panel = SettingsPanel(doc)
    qtbot.addWidget(panel)
    panel.samples.setValue(120)
    assert doc.settings.n_samples == 120
    panel.pose.setCurrentIndex(panel.pose.findData("normalize"))
    assert doc.settings.pose == "normalize"
    panel.loop.setChecked(True)
    assert doc.settings.loop
    doc.set_settings(elastic=False, timing="distance")
    assert not panel.elastic.isChecked()
    assert panel.timing.currentData() == "distance"
    assert panel.max_rotation.value() == 45
    panel.max_rotation.setValue(180)
    assert doc.settings.max_rotation == 180.0
    doc.set_settings(max_rotation=30.0)
    assert panel.max_rotation.value() == 30
    assert not panel.max_rotation.isEnabled()  # the pose was set to "normalize" above
    doc.set_settings(pose="keep")
    assert panel.max_rotation.isEnabled()


def test_keyframe_panel_shows_keyframes_and_edits_extraction(qtbot, tmp_path):
    doc = Document()
    panel = KeyframePanel(doc)
    qtbot.addWidget(panel)
    a, b = doc.add_images([tmp_path / "a.png", tmp_path / "b.png"])
    assert panel.list.count() == 2 and panel.list.item(0).text().startswith("1. a")
    image = np.full((40, 40, 4), 255, np.uint8)
    doc.set_extraction_result(
        a.uid, SQUARE / 10, type("Info", (), {"warnings": ["2 pieces"], "threshold": 0.3})(), image
    )
    assert "⚠" in panel.list.item(0).text()
    panel.select(a.uid)
    assert "2 pieces" in panel.message.text()
    panel.auto_threshold.setChecked(False)
    panel.threshold_slider.setValue(70)
    assert doc.item(a.uid).entry.extraction.threshold == pytest.approx(0.7)
    panel.invert_combo.setCurrentIndex(2)
    assert doc.item(a.uid).entry.extraction.invert is True
    panel.smoothing_spin.setValue(3.0)
    assert doc.item(a.uid).entry.extraction.smoothing == 3.0
    doc.set_extraction_error(b.uid, "no object found")
    assert "not used" in panel.list.item(1).text()
    # reorder as a drag and drop does: the list emits the new order, the document follows
    panel.list.orderChanged.emit([b.uid, a.uid])
    assert [k.uid for k in doc.keyframes] == [b.uid, a.uid]
    assert panel.list.item(0).data(Qt.ItemDataRole.UserRole) == b.uid
    panel.select(a.uid)
    panel.remove_selected()
    assert [k.uid for k in doc.keyframes] == [b.uid]


def test_keyframe_list_drag_reorders_the_document(qtbot, tmp_path):
    doc = Document()
    panel = KeyframePanel(doc)
    qtbot.addWidget(panel)
    a, b, c = doc.add_images([tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"])
    model = panel.list.model()
    # what QListWidget's internal move does on a drop: move row 0 below row 2
    assert model.moveRow(model.index(0, 0).parent(), 0, model.index(0, 0).parent(), 3)
    assert [k.uid for k in doc.keyframes] == [b.uid, c.uid, a.uid]


def test_export_dialog_round_trip_and_duration(qtbot, tmp_path):
    s = ExportSettings(
        format="gif",
        path=str(tmp_path / "out.gif"),
        start=2,
        stop=10,
        width=200,
        height=200,
        fps=10,
        gif_loop=3,
        background=None,
        fill="#112233",
        outline="#445566",
        ping_pong=True,
    )
    dialog = ExportDialog(s, n_frames=12, frame_size=(400, 400))
    qtbot.addWidget(dialog)
    assert dialog.export_settings() == s
    assert dialog.scale_spin.value() == 50
    assert "14 frames → 1.40 s" in dialog.duration_label.text()
    dialog.scale_spin.setValue(25)
    assert (dialog.width_spin.value(), dialog.height_spin.value()) == (100, 100)
    dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("mp4"))
    out = dialog.export_settings()
    assert out.path.endswith("out.mp4")
    assert out.background is not None  # MP4 cannot be transparent
    assert not dialog.loop_spin.isEnabled()
    dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("png"))
    assert dialog.export_settings().path == str(tmp_path / "out")
    dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("gif"))
    dialog.fps_spin.setValue(60)
    assert not dialog.export_button.isEnabled() and "50 fps" in dialog.note.text()


def test_export_settings_survive_storage():
    s = ExportSettings(format="svg", path="/x/y.svg", background=None, outline="#000000", ping_pong=True)
    assert ExportSettings.from_dict(s.to_dict()) == s
    assert ExportSettings.from_dict({"format": "nope", "fps": "bad"}) == ExportSettings()
    assert path_for_format("/a/b.gif", "npz") == "/a/b.npz"
    assert path_for_format("/a/b", "json") == "/a/b.json"


def test_keyframe_thumbnails_are_drawn_again_only_when_the_keyframe_changes(qtbot, tmp_path, monkeypatch):
    import app.gui.keyframe_panel as kp

    doc = Document()
    panel = KeyframePanel(doc)
    qtbot.addWidget(panel)
    (a,) = doc.add_images([tmp_path / "a.png"])
    image = np.full((40, 40, 4), 255, np.uint8)
    info = type("Info", (), {"warnings": [], "threshold": 0.3})()
    doc.set_extraction_result(a.uid, SQUARE / 10, info, image)
    drawn = []
    real = kp.thumbnail
    monkeypatch.setattr(kp, "thumbnail", lambda *args, **kw: drawn.append(args[2]) or real(*args, **kw))
    panel.select(a.uid)
    panel.smoothing_spin.setValue(2.0)  # a document change that leaves image and outline alone
    panel.refresh()
    assert drawn == []
    doc.set_extraction_result(a.uid, SQUARE / 5, info, image)  # a new outline: drawn again
    assert sorted(set(drawn)) == sorted({kp.THUMB, kp.PREVIEW})


def test_speed_plot_fills_in_without_rebuilding_or_redrawing_every_chunk(qtbot):
    """Chunks of speed samples update the curve in place; full redraws are throttled, the last one comes."""
    from app.gui.speed_plot import SpeedPlot

    plot = SpeedPlot()
    qtbot.addWidget(plot)
    plot.resize(600, 170)
    plot.show()
    qtbot.waitExposed(plot)
    qtbot.wait(300)
    t = np.linspace(0.0, 3.0, 96)
    v = 1.0 + np.sin(2 * t) ** 2
    keys, names = [0.0, 1.0, 2.0, 3.0], ["a", "b", "c", "d"]
    draws = []
    plot.canvas.mpl_connect(
        "draw_event", lambda event: draws.append(len(plot._curve.get_xdata()) if plot._curve is not None else 0)
    )
    plot.set_data(t[:8], v[:8], keys, names, span=(0.0, 3.0))
    curve = plot._curve
    for k in range(16, 97, 8):  # 11 more chunks, one every 20 ms, as compute_speed sends them
        qtbot.wait(20)
        plot.set_data(t[:k], v[:k], keys, names, span=(0.0, 3.0))
        plot.set_time(float(t[k // 2]))
    assert plot._curve is curve  # the line's data changed; the axes were not rebuilt
    assert len(draws) <= 4  # ~240 ms of chunks: not one full redraw per chunk
    qtbot.waitUntil(lambda: draws and draws[-1] == 96, timeout=2000)  # the final redraw shows the whole curve
    np.testing.assert_allclose(curve.get_ydata(), v)
    assert plot.axes.get_ylim() == pytest.approx((0.0, v.max() * 1.15))
    assert plot.axes.get_xlim() == pytest.approx((0.0, 3.0))
    n = len(draws)
    plot.set_time(1.25)  # the playhead is blitted: no full redraw
    qtbot.wait(50)
    assert plot.playhead_time() == pytest.approx(1.25) and len(draws) == n
    plot.set_data(t, v, [0.0, 1.5, 3.0], ["a", "b", "c"], span=(0.0, 3.0))  # another morph: new ticks
    assert plot._curve is not curve
