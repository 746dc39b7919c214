"""Nothing the user made is lost: the open project autosaved to a recovery file, offered back after a crash.

While the project has unsaved changes, :class:`Recovery` writes it (every keyframe, pin, setting and output
option: the project file format, atomically) to ``recovery-<pid>.smproj`` beside the app's settings, after
:data:`EDITS` edits or :data:`INTERVAL_MS` after the first unsaved one, whichever comes first, and at once when a
signal ends the app (:meth:`MainWindow.quit_for_signal <app.gui.main_window.MainWindow.quit_for_signal>`). A
save, a discard or a clean exit removes it. A crash, a SIGKILL or a power loss leaves it behind, and the next
start (:func:`offer_recovery`) asks whether to restore it: the project comes back with its unsaved changes, under
its own file name (or untitled), so that saving it puts it where it was meant to go. Each running app has its own
file (the process id in the name), so a second window neither overwrites the first one's nor offers it while
that one still runs.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QObject, QTimer

from shapes_core.atomic import write_text_atomic
from shapes_core.errors import ShapeMorphError

#: autosave after this many edits with unsaved changes ...
EDITS = 5
#: ... or this long after the first unsaved edit
INTERVAL_MS = 30_000
#: the document events that are edits (what the user changed)
_EDIT_EVENTS = ("keyframes", "keyframe", "settings", "output", "pins", "interior_pins", "time")


@dataclass(frozen=True)
class LeftBehind:
    """A recovery file of an app that no longer runs."""

    project_file: Path
    info_file: Path
    original: Path | None
    saved_at: float

    def describe(self) -> str:
        """One sentence for the question whether to restore it."""
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(self.saved_at))
        name = self.original.name if self.original is not None else "an untitled project"
        return f"shapemorph did not close normally. Restore the unsaved changes of {name} (autosaved {when})?"


class Recovery(QObject):
    """Autosave of a document to its recovery file in ``folder`` (see the module docstring)."""

    def __init__(self, doc, folder: Path, parent=None, interval_ms: int = INTERVAL_MS, edits: int = EDITS):
        super().__init__(parent)
        self.doc, self.folder, self.edits = doc, Path(folder), max(1, int(edits))
        self.project_file = self.folder / f"recovery-{os.getpid()}.smproj"
        self.info_file = self.project_file.with_suffix(".json")
        self._count = 0
        self.timer = QTimer(self, singleShot=True, interval=max(1, int(interval_ms)))
        self.timer.timeout.connect(self.save_now)
        doc.subscribe(self._on_doc)

    def _on_doc(self, event: str, **_data) -> None:
        if event == "dirty" and not self.doc.dirty:  # saved, discarded, or a new clean project
            self.discard()
        elif event in _EDIT_EVENTS and self.doc.dirty:
            self._count += 1
            if self._count >= self.edits:
                self.save_now()
            elif not self.timer.isActive():
                self.timer.start()

    def save_now(self) -> bool:
        """Write the unsaved project to the recovery file now; False when there is nothing unsaved or it
        cannot be written (the app goes on: the recovery file is a safety net, not the user's file)."""
        self.timer.stop()
        self._count = 0
        if not self.doc.dirty:
            return False
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            project = self.doc.to_project()  # copies: the images as absolute paths, wherever the app starts next
            for entry in project.keyframes:
                entry.image = Path(os.path.abspath(entry.image))
            write_text_atomic(self.project_file, project.to_json())
            info = {"pid": os.getpid(), "project": None if self.doc.path is None else str(self.doc.path)}
            write_text_atomic(self.info_file, json.dumps({**info, "saved": time.time()}))
        except (OSError, ShapeMorphError):
            return False
        return True

    def discard(self) -> None:
        """Remove the recovery file (nothing unsaved is left, or the user chose to drop it)."""
        self.timer.stop()
        self._count = 0
        for path in (self.project_file, self.info_file):
            try:
                path.unlink(missing_ok=True)
            except OSError:
                pass  # cannot be removed: it is offered at the next start, which is the safe side


def recovery_beside(qsettings, doc, parent=None) -> Recovery:
    """The :class:`Recovery` of ``doc`` in the folder of the app's settings file, at the autosave interval
    its ``recovery/interval_ms`` key asks for (default :data:`INTERVAL_MS`)."""
    interval = int(str(qsettings.value("recovery/interval_ms", INTERVAL_MS)))
    return Recovery(doc, Path(qsettings.fileName()).parent, parent, interval_ms=interval)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return False  # an earlier process that had this number (this one's own file is left out by name)
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def left_behind(folder: Path, own: Path | None = None) -> LeftBehind | None:
    """The newest recovery file in ``folder`` whose app no longer runs, or None; ``own`` (this app's own
    recovery file) is not one."""
    found = []
    for info_file in Path(folder).glob("recovery-*.json"):
        project_file = info_file.with_suffix(".smproj")
        if own is not None and project_file == Path(own):
            continue
        try:
            info = json.loads(info_file.read_text(encoding="utf-8"))
            pid, saved = int(info["pid"]), float(info["saved"])
            original = None if info.get("project") is None else Path(str(info["project"]))
        except (OSError, ValueError, KeyError, TypeError):
            continue
        if project_file.is_file() and not _alive(pid):
            found.append(LeftBehind(project_file, info_file, original, saved))
    return max(found, key=lambda f: f.saved_at) if found else None


def offer_recovery(window) -> bool:
    """At start: ask whether to restore a recovery file left behind, and do so; True when restored. The file
    is removed either way once answered (restored, the project is this app's to autosave again)."""
    found = left_behind(window.recovery.folder, own=window.recovery.project_file)
    if found is None:
        return False
    restore = window.dialogs.ask_restore(window, found.describe())
    restored = False
    if restore:
        try:
            window.session.open_project(found.project_file)
            window.doc.mark_saved(found.original, saved=False)
            restored = True
        except ShapeMorphError as exc:
            window.dialogs.error(window, "Cannot restore the project", str(exc))
    for path in (found.project_file, found.info_file):
        path.unlink(missing_ok=True)
    if restored:
        window.recovery.save_now()
    return restored


__all__ = ["EDITS", "INTERVAL_MS", "LeftBehind", "Recovery", "left_behind", "offer_recovery", "recovery_beside"]
