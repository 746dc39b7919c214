"""Fixtures of the GUI tests: a temporary QSettings file, scripted dialogs, a window that leaves no thread."""

from __future__ import annotations

import pytest

from app.cli import sample_keyframe_paths

pytest.importorskip("PySide6")

from PySide6.QtCore import QSettings, QThreadPool  # noqa: E402


class ScriptedDialogs:
    """Stands in for :class:`app.gui.dialogs.Dialogs`: answers from attributes, records messages."""

    def __init__(self):
        self.errors: list[tuple[str, str]] = []
        self.images: list[str] = []
        self.project: str | None = None
        self.save_path: str | None = None
        self.unsaved_answer = "discard"
        self.unsaved_asked = 0
        self.overwrite_answer = True
        self.overwrite_asked: list[str] = []
        self.texts: list[tuple[str, str]] = []
        self.export_hook = None  # callable(settings, n_frames, frame_size) -> ExportSettings | None
        self.restore_answer = False
        self.restore_asked: list[str] = []

    def open_images(self, parent, folder):
        return list(self.images)

    def open_project(self, parent, folder):
        return self.project

    def save_project(self, parent, start):
        return self.save_path

    def ask_unsaved(self, parent):
        self.unsaved_asked += 1
        return self.unsaved_answer

    def ask_overwrite(self, parent, path):
        self.overwrite_asked.append(path)
        return self.overwrite_answer

    def show_text(self, parent, title, text):
        self.texts.append((title, text))

    def ask_restore(self, parent, text):
        self.restore_asked.append(text)
        return self.restore_answer

    def error(self, parent, title, text):
        self.errors.append((title, text))

    def export(self, parent, settings, n_frames, frame_size):
        return None if self.export_hook is None else self.export_hook(settings, n_frames, frame_size)


@pytest.fixture
def qsettings(tmp_path):
    """A QSettings in a temporary INI file, so tests never touch the user's settings."""
    return QSettings(str(tmp_path / "shapemorph-test.ini"), QSettings.Format.IniFormat)


@pytest.fixture
def dialogs():
    return ScriptedDialogs()


@pytest.fixture
def no_threads_left():
    """Fails a test that leaves threads of the global pool running."""
    yield
    pool = QThreadPool.globalInstance()
    pool.waitForDone(5000)
    assert pool.activeThreadCount() == 0


@pytest.fixture
def make_window(qtbot, qsettings, dialogs, no_threads_left):
    """Factory of main windows with small, fast settings; each is shut down and checked for threads."""
    from app.gui.main_window import MainWindow

    windows = []

    def make(samples=False, frames=13, n_samples=64, settings=None):
        w = MainWindow(settings=settings or qsettings, dialogs=dialogs)
        qtbot.addWidget(w)
        w.session.speed_samples = 16
        w.session.set_settings(n_samples=n_samples)
        w.session.set_output(frames=frames)
        if samples:
            w.files.add_images(sample_keyframe_paths())
        windows.append(w)
        return w

    yield make
    for w in windows:
        w._closing = True
        assert w.shutdown(10000)
        assert w.pool.activeThreadCount() == 0
        w.close()


@pytest.fixture
def wait_for_frames(qtbot):
    """``wait_for_frames(window)``: wait until the morph is fitted and every frame is computed."""

    def wait(window, timeout=20000):
        qtbot.waitUntil(lambda: window.session.frames_complete, timeout=timeout)

    return wait
