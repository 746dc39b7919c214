"""The GUI's spin boxes and sliders have the ranges of the one option table (shapes_core.options.BOUNDS)."""

import pytest

from app.gui.document import Document
from app.gui.export_dialog import ExportDialog
from app.gui.export_settings import ExportSettings
from app.gui.keyframe_panel import KeyframePanel
from app.gui.settings_panel import SettingsPanel
from app.gui.timeline import TimelinePanel
from shapes_core.errors import InvalidOptionError
from shapes_core.options import BOUNDS


def assert_range(spin, name):
    b = BOUNDS[name]
    assert (spin.minimum(), spin.maximum()) == (pytest.approx(b.low), pytest.approx(b.high)), name


def test_every_spin_box_has_the_table_s_range(qtbot):
    doc = Document()
    settings, keyframes, timeline = SettingsPanel(doc), KeyframePanel(doc), TimelinePanel()
    dialog = ExportDialog(ExportSettings(), n_frames=12, frame_size=(400, 400))
    for w in (settings, keyframes, timeline, dialog):
        qtbot.addWidget(w)
    assert_range(settings.samples, "n_samples")
    assert_range(settings.max_rotation, "max_rotation")
    assert_range(keyframes.smoothing_spin, "smoothing")
    assert_range(keyframes.time_spin, "time")
    assert_range(timeline.fps_spin, "fps")
    # the frame count's lowest value, one below the table's, reads "auto" (the morph's default count)
    frames = BOUNDS["frames"]
    assert (timeline.frames_spin.minimum(), timeline.frames_spin.maximum()) == (frames.low - 1, frames.high)
    assert timeline.frames_spin.specialValueText() == "auto frames"
    assert_range(dialog.fps_spin, "fps")
    assert_range(dialog.width_spin, "width")
    assert_range(dialog.height_spin, "height")
    assert_range(dialog.loop_spin, "gif_loop")
    assert_range(dialog.quality_spin, "quality")
    assert_range(dialog.margin_spin, "margin")
    # the quality applies to the video formats only
    for key, video in (("gif", False), ("mp4", True), ("webm", True), ("png", False)):
        dialog.format_combo.setCurrentIndex(dialog.format_combo.findData(key))
        assert dialog.quality_spin.isEnabled() == video, key
    dialog.quality_spin.setValue(35)
    assert dialog.export_settings().quality == 35
    # the threshold is strictly between 0 and 1: the slider (in percent) stops one step inside
    assert (keyframes.threshold_slider.minimum(), keyframes.threshold_slider.maximum()) == (1, 99)


def test_export_settings_validate_with_the_table_and_forget_bad_stored_values():
    with pytest.raises(InvalidOptionError, match="fps must be a number in 0.5..240"):
        ExportSettings(fps=0.1)
    with pytest.raises(InvalidOptionError, match="start"):
        ExportSettings(start=5, stop=5)
    stored = ExportSettings(fps=12.0, width=300).to_dict()
    assert ExportSettings.from_dict(stored) == ExportSettings(fps=12.0, width=300)
    # QSettings may give text back; an out-of-range value from an older version is dropped, not fatal
    assert ExportSettings.from_dict({"fps": "12.0", "width": "300", "ping_pong": "true"}) == ExportSettings(
        fps=12.0, width=300, ping_pong=True
    )
    assert ExportSettings.from_dict({"fps": 0.01, "gif_loop": 70000, "fill": "blue"}) == ExportSettings()
