"""The export dialog offers exactly the formats of the export registry (shapes_core.export.EXPORT_FORMATS), and the
GUI's export writes what ``shapemorph batch`` writes for the same project."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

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


# ------------------------------------------------------------------ the GUI's export is the batch export
@pytest.fixture(scope="module")
def two_keyframes(tmp_path_factory):
    """The rabbit and the heart, extracted and fitted as the GUI does (compute.py), at 40 samples."""
    from app.gui import compute
    from app.samples import SAMPLE_DIR
    from shapes_core.contours import load_image
    from shapes_core.project import ExtractionOptions
    from shapes_core.settings import MorphSettings

    paths = [SAMPLE_DIR / "rabbit.png", SAMPLE_DIR / "heart.png"]
    settings = MorphSettings(n_samples=40)
    extracted = [compute.extract_keyframe(p, ExtractionOptions()) for p in paths]
    keyframes = [
        {"outline": e.outline, "time": None, "name": p.stem, "image_size": e.image.shape[1::-1]}
        for p, e in zip(paths, extracted)
    ]
    fit = compute.fit_morph(keyframes, settings)
    pictures = [compute.image_to_rgba8(load_image(p))[..., :3] for p in paths]  # the display copies, RGB
    return paths, settings, fit, pictures


def _written(path):
    from pathlib import Path

    path = Path(path)
    return {p.name: p.read_bytes() for p in sorted(path.iterdir())} if path.is_dir() else {"": path.read_bytes()}


CASES = [(f.key, {}) for f in path_formats()] + [
    ("gif", {"fill": "image", "background": None}),
    ("mp4", {"fill": "image", "ping_pong": True, "margin": 30}),
]


@pytest.mark.parametrize("key, options", CASES, ids=[f"{k}{'-' if o else ''}{'-'.join(o)}" for k, o in CASES])
def test_the_gui_export_writes_the_bytes_of_the_batch_export(tmp_path, monkeypatch, two_keyframes, key, options):
    """The export job of the dialog's settings (no frame in the cache) and ``shapemorph batch`` of the same
    project write the same bytes: one export path (shapes_core.pipeline.export_morph), the frames in the
    same chunks (here of 8 frames: three of them)."""
    from app.gui import compute
    from shapes_core import pipeline
    from shapes_core.pipeline import render_project
    from shapes_core.project import KeyframeEntry, Project

    monkeypatch.setattr(pipeline, "CHUNK", 8)

    paths, settings, fit, pictures = two_keyframes
    n = 21
    chosen = ExportSettings(
        format=key, path=path_for_format(str(tmp_path / "gui" / "m.gif"), key), stop=n, width=160, height=120,
        outline="#202020", fps=20.0, **options,
    )  # fmt: skip
    times = fit.morph.frame_times(n)
    job = compute.ExportJob.from_settings(chosen, times, pictures, [])
    gui = compute.run_export(job, fit.handle, None, None)
    project = Project([KeyframeEntry(p) for p in paths], settings)
    project.output = chosen.output_options().with_(frames=n)
    cli = render_project(project, path_for_format(str(tmp_path / "cli" / "m.gif"), key))
    assert _written(gui) == _written(cli)


def test_the_gui_export_from_its_frame_cache_shows_the_batch_frames(tmp_path, two_keyframes):
    """With frames from the GUI's cache (computed in chunks of 8 from the playhead on), the export is the batch
    export's to rounding: the same pixels, outlines within 1e-6 px."""
    from app.gui import compute
    from shapes_core.export import load_outlines
    from shapes_core.pipeline import render_project
    from shapes_core.project import KeyframeEntry, Project

    paths, settings, fit, pictures = two_keyframes
    n = 21
    times = fit.morph.frame_times(n)
    cached, ready = np.zeros((n, len(fit.morph.keyframe_outlines[0]), 2)), np.zeros(n, bool)

    def put(idx, outlines):
        cached[idx], ready[idx] = outlines, True

    order = np.roll(np.arange(n), -5)[:-3]  # from the playhead on; the last three not yet computed
    compute.compute_frames(fit.handle, times, order, put)
    project = Project([KeyframeEntry(p) for p in paths], settings)
    for key in ("png", "json"):
        chosen = ExportSettings(
            format=key, path=path_for_format(str(tmp_path / "gui" / "m.gif"), key), stop=n, width=160, height=120
        )
        gui = compute.run_export(compute.ExportJob.from_settings(chosen, times), fit.handle, cached, ready)
        project.output = chosen.output_options().with_(frames=n)
        cli = render_project(project, path_for_format(str(tmp_path / "cli" / "m.gif"), key))
        if key == "json":
            np.testing.assert_allclose(load_outlines(gui)["outlines"], load_outlines(cli)["outlines"], atol=1e-6)
            continue
        for name in sorted(p.name for p in cli.iterdir()):
            a, b = (np.asarray(Image.open(d / name), int) for d in (gui, cli))
            assert np.abs(a - b).max() <= 1, name
