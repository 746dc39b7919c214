"""How fast the desktop app answers (issue 9's targets), measured here; run by hand, prints a table.

* start: a new process imports the GUI, opens the window with the four sample keyframes (offscreen) and
  paints its first frame -- the window itself, the first frame drawn on the canvas (a quick preview, dimmed,
  when the fit shows one first) and the morph's exact first frame;
* edit -> first frame: with the Qt-free compute functions the GUI's workers run, the time from an edit to
  the current frame's outline. A threshold change re-extracts one keyframe; the preview (drawn dimmed) aligns
  that keyframe and the next and carries the rest over, without untangling; the exact frame re-aligns from
  the edited keyframe on (the keyframes before it keep their alignment). A time change refits without
  aligning;
* the same threshold edit in the window (its jobs on the window's thread pool, the debounce included), once
  every frame, the speed curve and the mirror check are computed: the time to the preview on the canvas and to
  the exact frame;
* playback: frames shown per second while the rest of the timeline is still being computed.

* quit: closing the window while the morph is being computed (the jobs are cancelled).

Every row is measured idle and busy, in one run: busy, with ``--busy K`` other processes (default 1) spinning
on the CPU as long as the measurement takes (on a 2-core machine one of them takes the second core, two take
both), each in a session of its own as another program would be (``--shared``: in the benchmark's session,
where Linux's per-session CPU groups give them a share of the app's own). ``--busy 1,2`` adds a column per
count; ``--repeat R`` measures each mode R times, interleaved (idle, busy, idle, busy ...: the machine's own
load drifts), and prints the median and the range. The busy medians should stay within twice the idle ones
for the window, the first frame and an edit's preview.

Targets (issue 22's, idle): window <= 1 s, first exact morph frame <= 2.5 s, first new frame <= 0.3 s after an
edit (4 keyframes, N=200), playback at the chosen fps (24), quitting <= 1 s; busy <= 2x idle for the window,
the first frame and the edit -> preview rows. This sandbox sets PYTHONDONTWRITEBYTECODE=1, so a module changed
since its last compiled copy is compiled again at every start (0.1-0.5 s more); run with
``env -u PYTHONDONTWRITEBYTECODE`` to measure what a user's machine does.
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import contextlib
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator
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
t_shown = None
while w.session.cache is None or w.session.cache.get(0) is None:
    app.processEvents(); time.sleep(0.002)
    if t_shown is None and w.canvas.drawn_outline() is not None:
        t_shown = time.perf_counter() - t0
t_frame = time.perf_counter() - t0
print(f"{t_window:.3f} {t_shown or t_frame:.3f} {t_frame:.3f}")
w.doc.dirty = False; w.close()
"""


def measure_start() -> tuple[float, float, float]:
    """Seconds from the start of the process to the window, the first frame drawn (a quick preview of it,
    or the exact frame) and the exact first frame."""
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", START], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    window, shown, frame = (float(x) for x in out.stdout.split()[-3:])
    return window, shown, frame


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


EDIT = r"""
import time, sys, os, tempfile
from PySide6.QtWidgets import QApplication
from PySide6.QtCore import QSettings
app = QApplication(sys.argv[:1])
from app.gui.main_window import MainWindow
from app.samples import sample_keyframe_paths
w = MainWindow(settings=QSettings(os.path.join(tempfile.mkdtemp(), "s.ini"), QSettings.Format.IniFormat))
w.files.add_images(sample_keyframe_paths())
w.show()
def wait(cond):
    while not cond():
        app.processEvents(); time.sleep(0.001)
wait(lambda: w.session.frames_complete and not w.session.speed_slot.busy and not w.session.hints_slot.busy)
w.seek(55)
app.processEvents()
view, shown = w.session.listener, []
def preview(outline, _show=view.preview_frame):
    shown.append(time.perf_counter()); _show(outline)
view.preview_frame = preview
old = w.session.cache
turtle = w.doc.keyframes[1]
t0 = time.perf_counter()
w.doc.set_extraction(turtle.uid, threshold=0.4)
wait(lambda: shown or (w.session.cache is not old and w.session.cache.get(55) is not None))
t_preview = (shown[0] if shown else time.perf_counter()) - t0
wait(lambda: w.session.cache is not old and w.session.cache.get(55) is not None)
t_exact = time.perf_counter() - t0
print(f"{t_preview:.3f} {t_exact:.3f}")
w.doc.dirty = False; w.close()
"""


def measure_window_edit() -> tuple[float, float]:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", EDIT], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    preview, exact = (float(x) for x in out.stdout.split()[-2:])
    return preview, exact


def measure_quit() -> float:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", QUIT], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


def measure_playback() -> float:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", PLAY], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-2])


SPIN = "while True: pass"


@contextlib.contextmanager
def competing(n: int, shared: bool = False) -> Iterator[None]:
    """``n`` other CPU-bound processes spinning while the block runs (none for 0).

    Each runs in a session of its own, as another program would (Linux schedules sessions, and desktop
    apps, as groups that share the CPU fairly: ``/proc/sys/kernel/sched_autogroup_enabled``); ``shared``
    keeps them in the benchmark's session, where each takes a share of the app's own group.
    """
    spinners = [subprocess.Popen([sys.executable, "-c", SPIN], start_new_session=not shared) for _ in range(n)]
    try:
        time.sleep(0.3 if n else 0.0)  # let them get going
        yield
    finally:
        for p in spinners:
            p.kill()
            p.wait()


def measure_all() -> list[tuple[str, float, str]]:
    """One measurement of every row: ``(what, value, target)``; the last row is frames per second."""
    window, shown, frame = measure_start()
    rows = [
        ("start: window shown", window, "<= 1 s"),
        ("start: first frame drawn (preview or exact)", shown, ""),
        ("start: first exact morph frame on the canvas", frame, "<= 2.5 s"),
    ]
    rows += [(name, t, "" if "exact" in name else "<= 0.3 s") for name, t in measure_edits().items()]
    preview, exact = measure_window_edit()
    rows += [("window: threshold edit (turtle) -> preview", preview, ""), ("window: ... -> exact frame", exact, "")]
    rows.append(("quit while the morph computes", measure_quit(), "<= 1 s"))
    rows.append(("playback while frames compute (fps)", measure_playback(), "24"))
    return rows


def _cell(values: list[float], fps: bool) -> str:
    """The median, and the range when there are several values."""
    form = "{:.1f}" if fps else "{:.2f}"
    text = form.format(statistics.median(values))
    if len(values) > 1:
        text += " (" + form.format(min(values)) + "-" + form.format(max(values)) + ")"
    return text


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--busy", default="1", help="competing processes of the busy columns, e.g. 1 or 1,2")
    parser.add_argument("--repeat", type=int, default=1, help="measurements per mode, interleaved")
    parser.add_argument(
        "--shared", action="store_true", help="competing processes in the benchmark's session (its CPU group)"
    )
    args = parser.parse_args(argv)
    modes = [0, *(int(k) for k in args.busy.split(",") if k.strip())]
    results: dict[int, list[list[tuple[str, float, str]]]] = {m: [] for m in modes}
    for _ in range(max(1, args.repeat)):
        for m in modes:
            with competing(m, args.shared):
                results[m].append(measure_all())
    names = [(name, target) for name, _, target in results[0][0]]
    heads = ["idle", *(f"busy ({m})" for m in modes[1:])]
    width = 11 if args.repeat < 2 else 22
    print(f"{'what':<44} " + " ".join(f"{h:>{width}}" for h in heads) + f" {'busy/idle':>10} {'target':>9}")
    for i, (name, target) in enumerate(names):
        fps = "fps" in name
        values = {m: [run[i][1] for run in results[m]] for m in modes}
        cells = [_cell(values[m], fps) + ("" if fps else " s") for m in modes]
        idle = statistics.median(values[0])
        ratios = [statistics.median(values[m]) / idle for m in modes[1:]] if idle > 0 else []
        ratio = "/".join(f"{r:.1f}" for r in ratios) + "x" if ratios else ""
        print(f"{name:<44} " + " ".join(f"{c:>{width}}" for c in cells) + f" {ratio:>10} {target:>9}")
    where = "in the benchmark's session" if args.shared else "each in its own session"
    print(
        f"(busy (K): K other processes spinning, {where}, on {os.cpu_count()} cores; median (range) of "
        f"{args.repeat} runs; busy/idle: of the medians; load average {os.getloadavg()[0]:.1f})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
