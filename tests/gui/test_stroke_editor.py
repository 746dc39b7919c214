"""Issue 22: fixing an extraction with strokes in the app (app/gui/stroke_editor.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPointF, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from test_strokes import duck  # noqa: E402


def _drag(canvas, points, button=Qt.MouseButton.LeftButton):
    tr = canvas.transform()
    screen = [tr.map(QPointF(*p)).toPoint() for p in points]
    QTest.mousePress(canvas, button, Qt.KeyboardModifier.NoModifier, screen[0])
    for q in screen[1:]:
        QTest.mouseMove(canvas, q)
    QTest.mouseRelease(canvas, button, Qt.KeyboardModifier.NoModifier, screen[-1])


def test_an_include_stroke_painted_in_the_app_brings_the_beak_back(qtbot, make_window, tmp_path, wait_for_frames):
    duck(tmp_path / "duck.png")
    w = make_window(frames=5)
    w.resize(1400, 900)
    w.files.add_images([tmp_path / "duck.png"])
    qtbot.waitUntil(lambda: w.doc.keyframes[0].status == "ok", timeout=20000)
    item = w.doc.keyframes[0]
    assert item.outline[:, 0].max() < 225  # the threshold lost the beak
    w.keyframe_panel.select(item.uid)
    w.strokes_action.trigger()
    assert w.views.currentWidget() is w.stroke_editor
    canvas = w.stroke_editor.canvas
    w.stroke_editor.radius.setValue(4)
    _drag(canvas, [(235, 125), (250, 125), (265, 125), (275, 125)])
    assert len(item.entry.extraction.strokes) == 1 and item.entry.extraction.strokes[0].include
    old = item.outline
    qtbot.waitUntil(lambda: item.outline is not old and item.status == "ok", timeout=20000)
    assert item.outline[:, 0].max() == pytest.approx(290, abs=3)  # extracted again with the stroke
    _drag(canvas, [(100, 100), (110, 100)], button=Qt.MouseButton.RightButton)
    assert not item.entry.extraction.strokes[1].include  # right drag: exclude
    w.actions_by_key["undo"].trigger()
    assert len(item.entry.extraction.strokes) == 1
    w.stroke_editor.clear()
    assert item.entry.extraction.strokes == ()
    w.pins_action.trigger()  # the pin editor takes the place
    assert not w.strokes_action.isChecked() and w.views.currentWidget() is w.pin_editor
    if (out := __import__("os").environ.get("SHAPEMORPH_SHOTS")) is not None:
        w.strokes_action.trigger()
        _drag(canvas, [(235, 125), (275, 125)])
        w.stroke_editor.grab().save(str(Path(out) / "strokes.png"))
    assert np.isfinite(item.outline).all()
