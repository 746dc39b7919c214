"""How fast the desktop app answers (issue 9's targets), measured here; run by hand, prints a table.

* start: a new process imports the GUI, opens the window with the four sample keyframes (offscreen) and
  paints its first frame -- the window itself, and the morph's first frame on the canvas;
* edit -> first frame: with the Qt-free compute functions the GUI's workers run, the time from an edit to
  the current frame's outline. A threshold change re-extracts one keyframe; the preview (drawn dimmed) aligns
  that keyframe and the next and carries the rest over, without untangling; the exact frame re-aligns from
  the edited keyframe on (the keyframes before it keep their alignment). A time change refits without
  aligning;
* playback: frames shown per second while the rest of the timeline is still being computed.

* quit: closing the window while the morph is being computed (the jobs are cancelled).

Targets: window <= 2 s, first new frame <= 0.3 s after an edit (4 keyframes, N=200), playback at the chosen
fps (24), quitting <= 1 s.
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

START = r"""
import time, sys
t0 = time.perf_counter()
from PySide6.QtWidgets import QApplication
from PySide6.QtCore import QSettings
app = QApplication(sys.argv[:1])
from app.gui.main_window import MainWindow
from app.samples import sample_keyframe_paths
import tempfile, os
w = MainWindow(settings=QSettings(os.path.join(tempfile.mkdtemp(), "s.ini"), QSettings.Format.IniFormat))
w.files.add_images(sample_keyframe_paths())
w.show(); app.processEvents()
t_window = time.perf_counter() - t0
while w.session.cache is None or w.session.cache.get(0) is None:
    app.processEvents(); time.sleep(0.002)
t_frame = time.perf_counter() - t0
print(f"{t_window:.3f} {t_frame:.3f}")
w.doc.dirty = False; w.close()
"""


def measure_start() -> tuple[float, float]:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", START], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    window, frame = (float(x) for x in out.stdout.split()[-2:])
    return window, frame


def measure_edits() -> dict[str, float]:
    from app.gui import compute
    from app.samples import sample_keyframe_paths
    from shapes_core.project import ExtractionOptions
    from shapes_core.settings import MorphSettings

    paths = sample_keyframe_paths()
    extracted = [compute.extract_keyframe(p, ExtractionOptions()) for p in paths]

    def keyframes(times=None):
        return [
            dict(outline=e.outline, time=None if times is None else times[i], name=p.stem, image_size=None)
            for i, (e, p) in enumerate(zip(extracted, paths))
        ]

    settings = MorphSettings()
    out = {}
    before = compute.fit_morph(keyframes(), settings).morph.chain
    for k, name in ((1, "turtle"), (3, "heart")):
        t0 = time.perf_counter()
        again = compute.extract_keyframe(paths[k], ExtractionOptions(threshold=0.4), extracted[k].image)
        edited = list(extracted)
        edited[k] = again
        kfs = [dict(kf, outline=e.outline) for kf, e in zip(keyframes(), edited)]
        compute.preview_frame(kfs, settings, compute.ChainReuse(before, k, quick=True), 55, None)
        out[f"threshold edit ({name}) -> preview frame"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        fit = compute.fit_morph(kfs, settings, alignment=compute.ChainReuse(before, k))
        fit.handle.outlines(fit.morph.default_frame_times()[55:56])
        out[f"threshold edit ({name}) -> exact frame"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    # a time edit refits without aligning again (the session hands the last fit's alignment back)
    fit = compute.fit_morph(keyframes([0.0, 1.3, 2.0, 3.0]), settings.with_(timing="explicit"), alignment=before)
    fit.handle.outlines(fit.morph.default_frame_times()[55:56])
    out["time edit -> first frame"] = time.perf_counter() - t0
    return out


PLAY = r"""
import time, sys, os, tempfile
from PySide6.QtWidgets import QApplication
from PySide6.QtCore import QSettings
app = QApplication(sys.argv[:1])
from app.gui.main_window import MainWindow
from app.samples import sample_keyframe_paths
w = MainWindow(settings=QSettings(os.path.join(tempfile.mkdtemp(), "s.ini"), QSettings.Format.IniFormat))
w.files.add_images(sample_keyframe_paths())
w.show()
while w.session.cache is None or w.session.cache.get(0) is None:
    app.processEvents(); time.sleep(0.002)
shown = []
w.player.frameChanged.connect(lambda f: shown.append(time.perf_counter()))
complete_at_start = w.session.frames_complete
w.toggle_play()
t0 = time.perf_counter()
while time.perf_counter() - t0 < 3.0:
    app.processEvents(); time.sleep(0.001)
w.toggle_play()
print(f"{len(shown) / 3.0:.1f} {int(complete_at_start)}")
w.doc.dirty = False; w.close()
"""


QUIT = r"""
import time, sys, os, tempfile
from PySide6.QtWidgets import QApplication
from PySide6.QtCore import QSettings
app = QApplication(sys.argv[:1])
from app.gui.main_window import MainWindow
from app.samples import sample_keyframe_paths
w = MainWindow(settings=QSettings(os.path.join(tempfile.mkdtemp(), "s.ini"), QSettings.Format.IniFormat))
w.files.add_images(sample_keyframe_paths())
w.show()
t0 = time.perf_counter()
while time.perf_counter() - t0 < 1.0:  # the fit and the frames are being computed
    app.processEvents(); time.sleep(0.005)
w.doc.dirty = False
t0 = time.perf_counter()
w.close()
while w.isVisible() or w.pool.activeThreadCount():
    app.processEvents(); time.sleep(0.005)
print(f"{time.perf_counter() - t0:.3f}")
"""


def measure_quit() -> float:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", QUIT], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


def measure_playback() -> float:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", PLAY], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-2])


def main() -> int:
    window, frame = measure_start()
    rows = [("start: window shown", window, 2.0), ("start: first morph frame on the canvas", frame, None)]
    rows += [(name, t, None if "exact" in name else 0.3) for name, t in measure_edits().items()]
    rows.append(("quit while the morph computes", measure_quit(), 1.0))
    fps = measure_playback()
    print(f"{'what':<42} {'measured':>10} {'target':>10}")
    for name, value, target in rows:
        print(f"{name:<42} {value:>9.3f}s {'' if target is None else f'<= {target:g} s':>10}")
    print(f"{'playback while frames compute (fps)':<42} {fps:>10.1f} {'24':>10}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
