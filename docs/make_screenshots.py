"""Take the README screenshots of the GUI: ``python docs/make_screenshots.py [OUT_DIR]``.

Opens the main window with the sample keyframes (settings in a temporary file, not the user's), waits for
the morph, its frames and the speed curve, moves the playhead between two keyframes and saves
``screenshot-main.png``; then opens the export dialog and saves ``screenshot-export.png``; then the window
at two screen sizes, the pin editor, the timeline zoomed with a play range, the outline editor, and the
picture fill of textured keyframes (``screenshot-picture.png``).
Works on a real display, under Xvfb, or with ``QT_QPA_PLATFORM=offscreen``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QApplication

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs"))

from app.cli import sample_keyframe_paths  # noqa: E402
from app.gui.export_dialog import ExportDialog  # noqa: E402
from app.gui.main_window import MainWindow  # noqa: E402


def wait(app, condition, timeout=120.0):
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise TimeoutError("the GUI did not get there in time")
        app.processEvents()
        time.sleep(0.01)


def main(out_dir) -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    with tempfile.TemporaryDirectory() as tmp:
        settings = QSettings(str(Path(tmp) / "screenshots.ini"), QSettings.Format.IniFormat)
        window = MainWindow(settings=settings)
        window.resize(1400, 900)
        window.show()
        window.files.add_images(sample_keyframe_paths())
        wait(app, lambda: window.session.frames_complete)
        wait(app, lambda: len(window.speed_plot.times) == window.session.speed_samples)
        window.set_overlay("onion", True)
        window.set_overlay("correspondence", True)
        window.keyframe_panel.select(window.doc.keyframes[1].uid)
        window.seek(int(window.n_frames * 0.45))
        for _ in range(20):
            app.processEvents()
            time.sleep(0.02)
        window.grab().save(str(out / "screenshot-main.png"))

        dialog = ExportDialog(
            window.exporter.default_settings(), window.n_frames, window.session.morph.frame_size, window
        )
        dialog.path_edit.setText(str(Path.home() / "morph.gif"))
        dialog.show()
        for _ in range(20):
            app.processEvents()
            time.sleep(0.02)
        dialog.grab().save(str(out / "screenshot-export.png"))
        dialog.close()
        for w, h in SCREEN_SIZES:  # the window on a small laptop screen and on a large one
            window.resize(w, h)
            for _ in range(30):
                app.processEvents()
                time.sleep(0.02)
            window.grab().save(str(out / f"screenshot-{w}x{h}.png"))
        pin_screenshot(app, window, out / "screenshot-pins.png")
        timeline_screenshot(app, window, out / "screenshot-timeline.png")
        outline_screenshot(app, window, out / "screenshot-outline.png")
        window.doc.dirty = False
        window.close()
        picture_screenshot(app, settings, Path(tmp), out / "screenshot-picture.png")
    print(f"wrote the screenshots into {out}")
    return 0


def pin_screenshot(app, window, path) -> None:
    """The pin editor with two pins (rabbit's ear tip to the turtle's head, its tail to the turtle's tail)."""
    window.resize(1400, 900)
    rabbit, turtle = window.doc.keyframes[:2]
    window.keyframe_panel.select(rabbit.uid)
    window.show_pins(True)
    a, b = rabbit.outline, turtle.outline
    window.pin_editor.add(tuple(a[np.argmin(a[:, 1])]), tuple(b[np.argmin(b[:, 1])]))
    window.pin_editor.add(tuple(a[np.argmin(a[:, 0])]), tuple(b[np.argmax(b[:, 1])]))
    wait(app, lambda: window.session.frames_complete and window.session.matched_pair(rabbit.uid, turtle.uid))
    for _ in range(20):
        app.processEvents()
        time.sleep(0.02)
    window.grab().save(str(path))
    window.show_pins(False)


def settle(app, seconds: float = 0.4) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        app.processEvents()
        time.sleep(0.02)


def timeline_screenshot(app, window, path) -> None:
    """The timeline zoomed in about the second keyframe, with an in/out play range, while playing (the frame
    rate achieved beside the fps box); the turtle's ease out unlinked and lowered (the ease curve)."""
    window.resize(1400, 900)
    turtle = window.doc.keyframes[1]
    window.keyframe_panel.select(turtle.uid)
    window.doc.set_timing(turtle.uid, ease=1.0, ease_out=0.3)
    wait(app, lambda: window.session.frames_complete)
    wait(app, lambda: len(window.speed_plot.times) == window.session.speed_samples)
    ruler = window.timeline.ruler
    keys = window.session.key_frame_positions()
    window.player.set_in(int(round(keys[1])) - 12)
    window.player.set_out(int(round(keys[1])) + 24)
    ruler.zoom_by(2.5, ruler._x(keys[1]))
    window.seek(int(round(keys[1])) - 6)
    window.toggle_play()
    settle(app, 1.5)
    window.grab().save(str(path))
    window.toggle_play()
    window.player.clear_play_range()
    ruler.fit()


def outline_screenshot(app, window, path) -> None:
    """The outline editor on the turtle, one control point dragged (its front flipper longer)."""
    window.resize(1400, 900)
    turtle = window.doc.keyframes[1]
    window.keyframe_panel.select(turtle.uid)
    window.outline_action.trigger()
    editor = window.outline_editor
    controls = editor.controls().copy()
    k = int(np.argmin(controls[:, 1]))  # the head: the highest point
    controls[k] += [0.0, -30.0]
    editor.commit(controls, "Move outline point of", f"Point {k + 1} moved")
    editor.canvas.selected = k
    wait(app, lambda: window.session.frames_complete)
    wait(app, lambda: len(window.speed_plot.times) == window.session.speed_samples)
    settle(app)
    window.grab().save(str(path))
    window.outline_action.trigger()


def picture_screenshot(app, settings, tmp: Path, path) -> None:
    """The picture fill: the sample keyframes filled with a colour pattern, an in-between frame."""
    from make_picture_strip import textured

    window = MainWindow(settings=settings)
    window.resize(1400, 900)
    window.show()
    window.files.add_images([textured(p, tmp / f"key{i}.png") for i, p in enumerate(sample_keyframe_paths())])
    wait(app, lambda: window.session.frames_complete)
    window.set_overlay("onion", False)
    window.set_overlay("correspondence", False)
    window.picture_action.setChecked(True)
    window.seek(int(window.n_frames * 0.2))
    wait(app, lambda: window.canvas.shows_picture)  # the pictures are prepared in the background
    for _ in range(20):
        app.processEvents()
        time.sleep(0.02)
    window.grab().save(str(path))
    window.doc.dirty = False
    window.close()


#: window sizes shown in the README besides the main screenshot
SCREEN_SIZES = ((1024, 700), (1600, 1000))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent))
