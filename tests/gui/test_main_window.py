"""End to end: the main window with the sample keyframes and the real morph engine (small and fast settings)."""

import json

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDropEvent

from app.cli import sample_keyframe_paths
from app.gui.export_dialog import ExportDialog
from shapes_core.project import load_project

pytestmark = pytest.mark.gui


def test_samples_morph_and_keyframe_frame_shows_the_keyframe(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle", "bottle", "heart"]
    assert w.timeline.ruler.ready.all()
    # Shift+Right: the next keyframe (turtle at t = 1 is frame 4 of 13)
    w.actions_by_key["next_key"].trigger()
    assert w.player.frame == 4 and w.current_time() == pytest.approx(1.0)
    np.testing.assert_allclose(w.canvas.drawn_outline(), w.session.morph.keyframe_outlines[1], atol=1e-6)
    # and what is painted is that silhouette: compare with the turtle image's mask (IoU); the window laid out
    # first at a size where nothing reflows, so that the canvas keeps the size given to it here
    w.resize(1400, 900)
    qtbot.wait(50)
    w.canvas.resize(400 + 24, 400 + 24)
    w.canvas.set_style("#000000", None, "#ffffff")
    painted = np.asarray(Image.fromarray(_grab_rgb(w.canvas)).convert("L")) < 128
    tr = w.canvas.frame_transform()
    ox, oy = int(round(tr.dx())), int(round(tr.dy()))
    mask = (
        np.asarray(Image.open(sample_keyframe_paths()[1]).convert("L").resize((int(round(400 * tr.m11())),) * 2)) < 128
    )
    crop = painted[oy : oy + mask.shape[0], ox : ox + mask.shape[1]]
    iou = (crop & mask).sum() / (crop | mask).sum()
    assert iou > 0.9
    # Shift+Left goes back to the first keyframe, End to the last frame
    w.actions_by_key["prev_key"].trigger()
    assert w.player.frame == 0
    w.actions_by_key["last"].trigger()
    assert w.player.frame == 12
    np.testing.assert_allclose(w.canvas.drawn_outline(), w.session.morph.keyframe_outlines[3], atol=1e-6)


def _grab_rgb(widget):
    image = widget.grab().toImage().convertToFormat(widget.grab().toImage().Format.Format_RGB888)
    ptr = image.constBits()
    arr = np.frombuffer(ptr, np.uint8, count=image.sizeInBytes()).reshape(image.height(), image.bytesPerLine())
    return arr[:, : image.width() * 3].reshape(image.height(), image.width(), 3).copy()


def test_play_advances_the_playhead_and_speed_plot(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    w.seek(0)
    w.doc.set_output(fps=60.0)
    w.actions_by_key["play"].trigger()
    assert w.player.playing
    qtbot.waitUntil(lambda: w.player.frame >= 3, timeout=5000)
    w.actions_by_key["play"].trigger()
    assert not w.player.playing
    frame = w.player.frame
    assert f"frame {frame + 1} / 13" in w.timeline.position.text()
    np.testing.assert_allclose(w.canvas.drawn_outline(), w.session.cache.get(frame))
    qtbot.waitUntil(lambda: w.speed_plot.playhead_time() is not None and len(w.speed_plot.times) == 16, timeout=20000)
    w.seek(6)
    assert w.speed_plot.playhead_time() == pytest.approx(w.current_time())
    assert np.all(np.isfinite(w.speed_plot.speed)) and w.speed_plot.speed.max() > 0


def test_setting_change_recomputes_and_the_old_result_is_never_applied(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    applied = []
    w.morphApplied.connect(applied.append)
    w.settings_panel.elastic.setChecked(False)  # user input: a recompute is scheduled
    w.session.start_morph()
    old = w.session.fit_slot.worker
    w.settings_panel.samples.setValue(100)  # a second change before the first fit is done
    w.session.start_morph()
    assert old.is_cancelled
    wait_for_frames(w)
    qtbot.waitUntil(old.done.is_set, timeout=10000)
    qtbot.wait(50)
    assert len(applied) == 1
    assert applied[0].morph.settings.n_samples == 100 and not applied[0].morph.settings.elastic
    assert w.session.morph.settings.n_samples == 100
    # the frames are the new morph's: its N = 100 samples plus the keyframes' detail
    assert w.session.cache.outlines.shape[1] == applied[0].morph.outlines([0.0]).shape[1]
    tau = w.session.morph.detail.tau
    assert tau[tau == np.round(tau)].size == 100


def test_an_edit_during_a_fit_cancels_it_at_once(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    applied = []
    w.morphApplied.connect(applied.append)
    w.settings_panel.elastic.setChecked(False)
    w.session.start_morph()
    old = w.session.fit_slot.worker
    w.settings_panel.samples.setValue(100)  # only scheduled: the running fit is already outdated
    assert old.is_cancelled and w.session.morph_scheduled
    wait_for_frames(w)
    assert [r.morph.settings.n_samples for r in applied] == [100]
    assert w.session.fit.names == ["rabbit", "turtle", "bottle", "heart"]


def test_export_gif_through_the_dialog_then_export_again(
    qtbot, make_window, dialogs, tmp_path, qsettings, wait_for_frames
):
    w = make_window(samples=True)
    wait_for_frames(w)
    target = tmp_path / "morph.gif"

    def fill_dialog(settings, n_frames, frame_size):
        dialog = ExportDialog(settings, n_frames, frame_size)
        qtbot.addWidget(dialog)
        dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("gif"))
        dialog.path_edit.setText(str(target))
        dialog.scale_spin.setValue(50)
        dialog.ping_pong.setChecked(False)
        assert dialog.export_button.isEnabled()
        return dialog.export_settings()

    dialogs.export_hook = fill_dialog
    with qtbot.waitSignal(w.exportFinished, timeout=20000) as finished:
        w.actions_by_key["export"].trigger()
    assert finished.args == [str(target)], dialogs.errors
    with Image.open(target) as gif:
        assert gif.n_frames == 13 and gif.size == (200, 200)
    assert w.exporter.last.path == str(target)
    assert "morph.gif" in str(qsettings.value("export/last"))  # remembered in the (temporary) QSettings

    target.unlink()
    dialogs.export_hook = None  # Ctrl+Shift+E must not open the dialog
    with qtbot.waitSignal(w.exportFinished, timeout=20000) as again:
        w.actions_by_key["export_again"].trigger()
    assert again.args == [str(target)] and target.exists()


def test_cancelled_export_leaves_no_file(qtbot, make_window, tmp_path):
    w = make_window(samples=True, frames=40)
    w.session.start_morph()
    qtbot.waitUntil(lambda: w.session.cache is not None, timeout=20000)
    from app.gui.export_settings import ExportSettings

    target = tmp_path / "cancelled.mp4"
    w.exporter.start(ExportSettings(format="mp4", path=str(target), start=0, stop=40, width=400, height=400))
    assert w.cancel_button.isVisible() or w.exporter.slot.busy
    worker = w.exporter.slot.worker
    w.cancel_export()
    qtbot.waitUntil(worker.done.is_set, timeout=20000)
    assert not target.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".cancelled")]
    assert "cancelled" in w.statusBar().currentMessage().lower()


def test_save_and_reopen_gives_the_same_frames(qtbot, make_window, tmp_path, dialogs, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    path = tmp_path / "project.smproj"
    dialogs.save_path = str(path)
    assert w.doc.dirty
    w.actions_by_key["save"].trigger()
    assert path.exists() and not w.doc.dirty and "project.smproj" in w.windowTitle()
    assert load_project(path).settings.n_samples == 64

    other = make_window()
    dialogs.project = str(path)
    other.actions_by_key["open_project"].trigger()
    wait_for_frames(other)
    assert [k.name for k in other.doc.keyframes] == ["rabbit", "turtle", "bottle", "heart"]
    assert not other.doc.dirty
    np.testing.assert_allclose(other.session.cache.outlines, w.session.cache.outlines, atol=1e-9)


def test_corrupt_image_is_refused_and_the_rest_stays(qtbot, make_window, dialogs, tmp_path, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\nthis is not a png")
    dialogs.images = [str(bad)]
    w.actions_by_key["open_images"].trigger()
    qtbot.waitUntil(lambda: bool(dialogs.errors), timeout=10000)
    title, text = dialogs.errors[0]
    assert "broken.png" in text
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle", "bottle", "heart"]
    wait_for_frames(w)
    assert w.session.morph is not None and len(w.session.morph.keyframe_outlines) == 4


def test_dropping_images_adds_keyframes(qtbot, make_window, wait_for_frames):
    w = make_window()
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(p)) for p in sample_keyframe_paths()[:2]])
    event = QDropEvent(
        QPointF(20, 20), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier
    )
    w.dropEvent(event)
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle"]
    wait_for_frames(w)
    assert len(w.session.morph.keyframe_outlines) == 2


def test_bad_extraction_options_mark_the_keyframe_but_keep_it(qtbot, make_window, tmp_path, wait_for_frames):
    yy, xx = np.mgrid[:200, :200]
    faint = np.where((xx - 100) ** 2 + (yy - 100) ** 2 < 60**2, 200, 255).astype(np.uint8)  # light grey disk
    Image.fromarray(faint).save(tmp_path / "faint.png")
    w = make_window()
    w.files.add_images(sample_keyframe_paths()[:3] + [tmp_path / "faint.png"])
    wait_for_frames(w)
    disk = w.doc.keyframes[3]
    assert disk.status == "ok"
    w.keyframe_panel.select(disk.uid)
    w.keyframe_panel.auto_threshold.setChecked(False)  # the user moves to a manual threshold of 0.5:
    w.keyframe_panel.threshold_slider.setValue(50)  # nothing is that dark
    w.keyframe_panel.invert_combo.setCurrentIndex(1)
    qtbot.waitUntil(lambda: disk.status == "error", timeout=10000)
    assert disk in w.doc.keyframes and disk.error
    assert "not used" in w.keyframe_panel.list.item(3).text()
    wait_for_frames(w)
    assert len(w.session.morph.keyframe_outlines) == 3  # the morph goes on without it
    w.keyframe_panel.select(disk.uid)
    w.keyframe_panel.auto_threshold.setChecked(True)
    w.keyframe_panel.invert_combo.setCurrentIndex(0)
    qtbot.waitUntil(lambda: disk.status == "ok", timeout=10000)
    wait_for_frames(w)
    assert len(w.session.morph.keyframe_outlines) == 4


def test_close_asks_about_unsaved_changes(qtbot, make_window, dialogs, tmp_path):
    w = make_window(samples=True)
    w.show()
    dialogs.unsaved_answer = "cancel"
    assert not w.close()
    assert dialogs.unsaved_asked == 1 and w.isVisible()
    dialogs.unsaved_answer = "save"
    dialogs.save_path = str(tmp_path / "closing.smproj")
    assert w.close()
    assert (tmp_path / "closing.smproj").exists()
    assert w.pool.activeThreadCount() == 0


def test_window_state_and_overlays_persist(qtbot, make_window, qsettings):
    w = make_window()
    w.overlay_actions["onion"].setChecked(True)
    assert w.canvas.show_onion
    w.doc.dirty = False
    w.close()
    assert qsettings.value("window/geometry") is not None
    again = make_window()
    assert again.overlay_actions["onion"].isChecked() and again.canvas.show_onion


def test_menus_list_the_shortcuts_of_the_design(make_window):
    w = make_window()
    expected = {
        "play": "Space",
        "prev": "Left",
        "next": "Right",
        "prev_key": "Shift+Left",
        "next_key": "Shift+Right",
        "first": "Home",
        "last": "End",
        "open_images": "Ctrl+O",
        "save": "Ctrl+S",
        "export": "Ctrl+E",
        "export_again": "Ctrl+Shift+E",
    }
    for key, shortcut in expected.items():
        assert w.actions_by_key[key].shortcut().toString() == shortcut, key
    menu_actions = {a for m in w.menuBar().findChildren(type(w.menuBar().actions()[0].menu())) for a in m.actions()}
    assert set(w.actions_by_key.values()) <= menu_actions


def test_keyboard_steps_frames(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    w.show()
    qtbot.waitExposed(w)
    wait_for_frames(w)
    w.canvas.setFocus()
    qtbot.keyClick(w.canvas, Qt.Key.Key_Right)
    assert w.player.frame == 1
    qtbot.keyClick(w.canvas, Qt.Key.Key_Right, Qt.KeyboardModifier.ShiftModifier)
    assert w.player.frame == 4
    qtbot.keyClick(w.canvas, Qt.Key.Key_End)
    assert w.player.frame == 12
    qtbot.keyClick(w.canvas, Qt.Key.Key_Home)
    assert w.player.frame == 0


def test_loop_and_explicit_times_from_the_panels(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True, frames=12)
    wait_for_frames(w)
    w.settings_panel.loop.setChecked(True)
    wait_for_frames(w)
    assert w.session.morph.settings.loop and len(w.session.morph.times) == 5
    assert w.session.key_frame_positions() == pytest.approx([0, 3, 6, 9])
    w.settings_panel.loop.setChecked(False)
    wait_for_frames(w)
    # the user types a time for the turtle: timing becomes explicit and the morph follows
    w.keyframe_panel.select(w.doc.keyframes[1].uid)
    w.keyframe_panel.time_spin.setValue(1.5)
    assert w.doc.settings.timing == "explicit"
    assert w.settings_panel.timing.currentData() == "explicit"
    wait_for_frames(w)
    assert w.session.morph.times == pytest.approx([0, 1.5, 2, 3])
    # explicit times with a loop close after the mean spacing
    w.settings_panel.loop.setChecked(True)
    qtbot.waitUntil(
        lambda: w.session.morph_error is not None or (w.session.morph is not None and w.session.morph.settings.loop),
        timeout=10000,
    )
    assert w.session.morph_error is None, w.session.morph_error
    wait_for_frames(w)
    assert w.session.morph.times == pytest.approx([0, 1.5, 2, 3, 4])
    w.settings_panel.loop.setChecked(False)
    wait_for_frames(w)
    # an impossible time is explained, and the last good morph stays on screen
    w.keyframe_panel.time_spin.setValue(2.5)
    qtbot.waitUntil(lambda: w.session.morph_error is not None, timeout=10000)
    assert "increase" in w.status_label.text() and "Morph" in w.status_label.text()
    assert w.session.morph.times == pytest.approx([0, 1.5, 2, 3]) and w.canvas.drawn_outline() is not None


@pytest.mark.parametrize("loop", [False, True])
def test_speed_plot_times_line_up_with_the_timeline_ruler(qtbot, make_window, wait_for_frames, loop):
    from PySide6.QtCore import QPoint

    w = make_window(samples=True)
    w.doc.set_settings(loop=loop)
    w.resize(1100, 800)
    w.show()
    qtbot.waitExposed(w)
    wait_for_frames(w)
    qtbot.waitUntil(lambda: len(w.speed_plot.times) == 16, timeout=20000)
    plot, ruler = w.speed_plot, w.timeline.ruler
    plot.canvas.draw()
    ratio = plot.canvas.device_pixel_ratio
    plot_left = plot.canvas.mapTo(w, QPoint(0, 0)).x()
    ruler_left = ruler.mapTo(w, QPoint(0, 0)).x()
    assert plot.axes.get_xlim() == pytest.approx((w.session.cache.times[0], w.session.cache.times[-1]))
    for t, frame in zip(w.session.morph.times, w.session.key_frame_positions()):
        x_plot = plot_left + plot.axes.transData.transform((t, 0))[0] / ratio
        x_ruler = ruler_left + ruler._x(frame)
        assert x_plot == pytest.approx(x_ruler, abs=1.5)


def test_a_new_export_ends_the_running_one_visibly(qtbot, make_window, tmp_path):
    """Starting a second export cancels the first: it is reported as cancelled and leaves no file."""
    from app.gui.export_settings import ExportSettings

    w = make_window(samples=True, frames=40)
    w.session.start_morph()
    qtbot.waitUntil(lambda: w.session.cache is not None, timeout=20000)
    ended = []
    w.exportFinished.connect(ended.append)
    first, second = tmp_path / "first.mp4", tmp_path / "second.gif"
    w.exporter.start(ExportSettings(format="mp4", path=str(first), start=0, stop=40, width=400, height=400))
    old = w.exporter.slot.worker
    w.progress_bar.setValue(700)  # as if the first export had got this far
    w.exporter.start(ExportSettings(format="gif", path=str(second), start=0, stop=5, width=100, height=100))
    assert old.is_cancelled
    assert ended == [""]  # the first export ended, as cancelled
    assert "export cancelled" in w.statusBar().currentMessage().lower()
    assert "first.mp4" in w.statusBar().currentMessage()
    assert w.progress_bar.value() == 0  # the progress shown is the new export's
    qtbot.waitUntil(lambda: len(ended) == 2, timeout=20000)
    assert ended[1] == str(second) and second.exists()
    qtbot.waitUntil(old.done.is_set, timeout=20000)
    assert not first.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".first")]
    assert not w.progress_bar.isVisible() and not w.cancel_button.isVisible()


def test_frame_count_updates_the_ruler_before_any_morph(qtbot, make_window):
    w = make_window(frames=13)
    assert w.session.fit is None and w.timeline.ruler.n_frames == 13
    w.timeline.frames_spin.setValue(30)  # user input
    assert w.doc.output.frames == 30
    assert w.timeline.ruler.n_frames == 30 and len(w.timeline.ruler.ready) == 30
    assert "/ 30" in w.timeline.position.text()
    w.doc.set_output(frames=7)  # model change
    assert w.timeline.ruler.n_frames == 7 and "/ 7" in w.timeline.position.text()
    w.actions_by_key["last"].trigger()
    assert w.player.frame == 6 and w.timeline.ruler.current == 6


@pytest.mark.parametrize("loop", [False, True])
def test_editing_a_time_keeps_the_others_when_a_keyframe_failed(qtbot, make_window, wait_for_frames, loop):
    """The other keyframes keep their morph times, matched by keyframe and not by position."""
    w = make_window(samples=True)
    w.doc.set_settings(loop=loop)
    wait_for_frames(w)
    rabbit, turtle, bottle, heart = w.doc.keyframes
    w.doc.set_extraction_error(turtle.uid, "no shape found")  # left out of the morph
    wait_for_frames(w)
    assert w.session.fit.names == ["rabbit", "bottle", "heart"]
    before = dict(zip(w.session.fit.names, w.session.morph.times))
    w.keyframe_panel.select(bottle.uid)
    new = (before["bottle"] + before["heart"]) / 2
    w.keyframe_panel.time_spin.setValue(new)  # user input
    assert w.doc.settings.timing == "explicit"
    assert rabbit.entry.time == pytest.approx(before["rabbit"])
    assert bottle.entry.time == pytest.approx(new)
    assert heart.entry.time == pytest.approx(before["heart"])
    assert before["rabbit"] < turtle.entry.time < before["bottle"]  # in order, should it be extracted again


def test_closing_waits_briefly_then_closes_when_the_jobs_have_ended(qtbot, make_window):
    """Closing never holds the GUI thread long, and the window only goes once no job thread runs."""
    import threading
    import time

    from app.gui.main_window import MainWindow

    assert MainWindow.CLOSE_WAIT_MS <= 2000
    w = make_window()
    w.show()
    qtbot.waitExposed(w)
    w.close_wait_ms = 300
    release = threading.Event()
    worker = w.session.speed_slot.start(lambda ctx: release.wait(30))  # slow to notice the cancel
    try:
        qtbot.waitUntil(lambda: w.pool.activeThreadCount() == 1, timeout=5000)
        start = time.monotonic()
        w.close()
        held = time.monotonic() - start
        assert held < 2.0
        assert w.isVisible()  # not gone while a job thread runs
        message = w.statusBar().currentMessage()
        assert "speed" in message and "finish" in message
    finally:
        release.set()
    qtbot.waitUntil(lambda: not w.isVisible(), timeout=5000)  # closes by itself once the job ended
    assert worker.done.is_set() and w.pool.activeThreadCount() == 0


def test_a_margin_in_the_export_dialog_grows_the_frame_and_is_kept_in_the_project(
    qtbot, make_window, dialogs, tmp_path, wait_for_frames
):
    """The margin keeps the scale (100 %: the frame grown on every side), the exported frames move by it,
    and the project remembers it (the next dialog starts from it)."""
    w = make_window(samples=True)
    wait_for_frames(w)
    fw, fh = w.session.morph.frame_size
    target = tmp_path / "framed.json"

    def fill_dialog(settings, n_frames, frame_size):
        dialog = ExportDialog(settings, n_frames, frame_size)
        qtbot.addWidget(dialog)
        assert (dialog.width_spin.value(), dialog.height_spin.value()) == (fw, fh)
        dialog.format_combo.setCurrentIndex(dialog.format_combo.findData("json"))
        dialog.path_edit.setText(str(target))
        dialog.margin_spin.setValue(25)
        assert dialog.scale_spin.value() == 100
        assert (dialog.width_spin.value(), dialog.height_spin.value()) == (fw + 50, fh + 50)
        return dialog.export_settings()

    dialogs.export_hook = fill_dialog
    with qtbot.waitSignal(w.exportFinished, timeout=20000) as finished:
        w.actions_by_key["export"].trigger()
    assert finished.args == [str(target)], dialogs.errors
    doc = json.loads(target.read_text())
    assert doc["size"] == [fw + 50, fh + 50]
    frames = np.asarray(doc["frames"])
    np.testing.assert_allclose(frames[0], w.session.morph.keyframe_outlines[0] + 25, atol=1e-6)
    assert w.doc.output.margin == 25 and w.doc.output.size is None
    again = w.exporter.default_settings()
    assert (again.margin, again.width, again.height) == (25, fw + 50, fh + 50)
