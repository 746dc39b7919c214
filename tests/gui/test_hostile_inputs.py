"""The desktop app loads hostile images and projects without freezing and keeps the keyframes it has (issue 12):
a FIFO, a JPEG 2000 file under a .png name, a huge-header PNG; a FIFO, /dev/zero and deeply nested JSON as
projects."""

from __future__ import annotations

import os
import time

import pytest

pytest.importorskip("PySide6")

SAMPLES = ["rabbit", "turtle", "bottle", "heart"]


@pytest.fixture
def hostile_images(tmp_path):
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    jp2 = tmp_path / "photo.png"
    jp2.write_bytes(b"\x00\x00\x00\x0cjP  \r\n\x87\n" + bytes(4096))
    bomb = tmp_path / "bomb.png"
    bomb.write_bytes(
        b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + (60000).to_bytes(4, "big") * 2 + b"\x08\x00\x00\x00\x00" + bytes(64)
    )
    return [fifo, jp2, bomb]


def test_hostile_images_are_refused_one_by_one_and_the_morph_stays(
    qtbot, make_window, dialogs, hostile_images, wait_for_frames
):
    w = make_window(samples=True)
    wait_for_frames(w)
    dialogs.images = [str(p) for p in hostile_images]
    started = time.monotonic()
    w.actions_by_key["open_images"].trigger()
    qtbot.waitUntil(lambda: len(dialogs.errors) >= len(hostile_images), timeout=20000)
    assert time.monotonic() - started < 20  # nothing blocked on the FIFO
    text = " ".join(t for _, t in dialogs.errors)
    assert "pipe, socket or device" in text and "not an image file shapemorph can read" in text
    assert [k.name for k in w.doc.keyframes] == SAMPLES
    wait_for_frames(w)
    assert w.session.morph is not None and len(w.session.morph.keyframe_outlines) == 4


@pytest.mark.parametrize("kind", ["fifo", "dev-zero", "nested"])
def test_a_hostile_project_is_refused_and_the_open_one_stays(
    qtbot, make_window, dialogs, tmp_path, kind, wait_for_frames
):
    w = make_window(samples=True)
    wait_for_frames(w)
    if kind == "fifo":
        path = tmp_path / "p.json"
        os.mkfifo(path)
    elif kind == "dev-zero":
        path = "/dev/zero"
    else:
        path = tmp_path / "p.json"
        path.write_text("[" * 100_000 + "]" * 100_000)
    dialogs.project = str(path)
    started = time.monotonic()
    w.actions_by_key["open_project"].trigger()
    qtbot.waitUntil(lambda: bool(dialogs.errors), timeout=10000)
    assert time.monotonic() - started < 10
    assert [k.name for k in w.doc.keyframes] == SAMPLES
