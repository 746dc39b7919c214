"""The export dialog offers exactly the formats of the export registry (shapes_core.export.EXPORT_FORMATS)."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from app.gui.export_dialog import ExportDialog
from app.gui.export_settings import ExportSettings, format_label, path_for_format
from shapes_core.export import format_for_path, path_formats


def test_dialog_lists_exactly_the_registry_formats(qtbot):
    dialog = ExportDialog(ExportSettings(), n_frames=10, frame_size=(100, 80))
    qtbot.addWidget(dialog)
    combo = dialog.format_combo
    assert [combo.itemData(i) for i in range(combo.count())] == [f.key for f in path_formats()]
    assert [combo.itemText(i) for i in range(combo.count())] == [format_label(f) for f in path_formats()]
    assert combo.itemText(combo.findData("png")) == "PNG sequence (folder)"


@pytest.mark.parametrize("fmt", path_formats(), ids=lambda f: f.key)
def test_the_dialog_path_of_each_format_exports_that_format(tmp_path, fmt):
    path = path_for_format(str(tmp_path / "out.gif"), fmt.key)
    assert format_for_path(path) == fmt.key


@pytest.mark.parametrize("fmt", path_formats(), ids=lambda f: f.key)
def test_the_dialog_enables_what_the_format_supports(qtbot, fmt):
    dialog = ExportDialog(ExportSettings(format=fmt.key), n_frames=10, frame_size=(100, 80))
    qtbot.addWidget(dialog)
    assert dialog.loop_spin.isEnabled() == fmt.loops
    assert dialog.transparent.isEnabled() == fmt.transparency
    assert dialog.fill_button.isEnabled() == fmt.colours
