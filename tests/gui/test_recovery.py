"""Nothing the user made is lost: the open project autosaved to a recovery file and offered back after a crash
(app/gui/recovery.py)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QSettings  # noqa: E402

from app.cli import sample_keyframe_paths  # noqa: E402
from app.gui.recovery import left_behind, offer_recovery  # noqa: E402
from shapes_core.project import load_project  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def _files(folder: Path) -> list[Path]:
    return sorted(folder.glob("recovery-*"))


def test_edits_are_autosaved_and_a_save_removes_the_recovery_file(qtbot, make_window, qsettings, tmp_path):
    w = make_window()
    folder = Path(qsettings.fileName()).parent
    w.files.add_images(sample_keyframe_paths()[:2])
    qtbot.waitUntil(lambda: not w.doc.pending(), timeout=20000)
    w.recovery.save_now()  # the count starts again
    for n in (40, 48, 56, 64, 72):  # five edits: written at the fifth
        w.session.set_settings(n_samples=n)
    saved = load_project(w.recovery.project_file)
    assert [k.image.name for k in saved.keyframes] == ["rabbit.png", "turtle.png"] and saved.settings.n_samples == 72
    assert json.loads(w.recovery.info_file.read_text())["pid"] == os.getpid()
    assert w.files.save_to(tmp_path / "p.smproj")
    assert _files(folder) == []  # saved: nothing to recover


def test_one_edit_is_autosaved_after_the_interval(qtbot, make_window, qsettings):
    qsettings.setValue("recovery/interval_ms", 100)
    w = make_window()
    w.session.set_settings(loop=True)
    qtbot.waitUntil(w.recovery.project_file.exists, timeout=5000)
    assert load_project(w.recovery.project_file).settings.loop


def test_a_signal_saves_the_unsaved_changes_and_a_discard_drops_them(qtbot, make_window, qsettings, dialogs):
    w = make_window()
    w.session.set_settings(loop=True)
    w.quit_for_signal(signal.SIGTERM)
    qtbot.waitUntil(lambda: not w.isVisible(), timeout=5000)
    assert load_project(w.recovery.project_file).settings.loop  # kept for the next start
    other = make_window()
    other.session.set_settings(pose="normalize")
    other.recovery.save_now()
    dialogs.unsaved_answer = "discard"
    assert other.close()
    assert not other.recovery.project_file.exists()


_KILLED = textwrap.dedent(
    """
    import os, sys
    from PySide6.QtCore import QSettings, QTimer
    from PySide6.QtWidgets import QApplication
    from app.gui.main_window import MainWindow
    app = QApplication([])
    settings = QSettings(sys.argv[1], QSettings.Format.IniFormat)
    w = MainWindow(settings=settings)
    w.files.add_images(sys.argv[2:])
    w.start_clean()
    w.session.set_settings(loop=True, n_samples=48)  # an unsaved edit
    # killed for good once the autosave is on disk: no Python, no Qt clean-up runs
    def check():
        if w.recovery.info_file.exists():
            os.kill(os.getpid(), 9)
    timer = QTimer(interval=20)
    timer.timeout.connect(check)
    timer.start()
    app.exec()
    """
)


def test_after_a_sigkill_the_next_start_offers_the_unsaved_project_back(qtbot, make_window, tmp_path, dialogs):
    ini = tmp_path / "settings" / "shapemorph.ini"
    ini.parent.mkdir()
    settings = QSettings(str(ini), QSettings.Format.IniFormat)
    settings.setValue("recovery/interval_ms", 200)
    settings.sync()
    images = [str(p) for p in sample_keyframe_paths()[:3]]
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    done = subprocess.run([sys.executable, "-c", _KILLED, str(ini), *images], cwd=ROOT, env=env, timeout=120)
    assert done.returncode == -signal.SIGKILL
    found = left_behind(ini.parent)
    assert found is not None and found.original is None
    dialogs.restore_answer = True
    w = make_window(settings=settings)
    assert offer_recovery(w)
    assert "did not close normally" in dialogs.restore_asked[0]
    assert [str(k.entry.image) for k in w.doc.keyframes] == images
    assert w.doc.settings.loop and w.doc.settings.n_samples == 48 and w.doc.dirty and w.doc.path is None
    assert left_behind(ini.parent, own=w.recovery.project_file) is None  # taken over: this app autosaves it now
    assert load_project(w.recovery.project_file).settings.loop


def test_a_running_app_s_recovery_file_is_not_offered(tmp_path):
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        (tmp_path / f"recovery-{sleeper.pid}.smproj").write_text("{}")
        (tmp_path / f"recovery-{sleeper.pid}.json").write_text(json.dumps({"pid": sleeper.pid, "saved": 1.0}))
        assert left_behind(tmp_path) is None  # that app still runs: its changes are its own
    finally:
        sleeper.kill()
        sleeper.wait()
    assert left_behind(tmp_path) is not None
