"""The user's files: keyframe images and project files, through the window's dialogs, with remembered folders.

:class:`ProjectFiles` is what the File menu, the keyframe panel's Add button and drag and drop call. It asks
through :class:`~app.gui.dialogs.Dialogs` (unsaved changes included), hands the files to the
:class:`~app.gui.session.Session`, reports what went wrong in a message box and the status line, and
remembers the last folders in the window's QSettings (``folders/images``, ``folders/project``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from app.samples import sample_keyframe_paths
from shapes_core.errors import ShapeMorphError

from .session import Session

PROJECT_SUFFIXES = {".smproj", ".json"}


#: how many projects File ▸ Recent projects lists
RECENT_COUNT = 8


class ProjectFiles:
    """Opens and saves on the user's behalf.

    Parameters
    ----------
    parent : QWidget
        The dialogs' parent (the window).
    session : Session
    dialogs : Dialogs
    store : QSettings
        Where the last folders are remembered.
    status : callable
        ``status(text)``: the window's status line.
    """

    def __init__(self, parent, session: Session, dialogs, store, status: Callable[[str], None]):
        self.parent, self.session, self.dialogs, self.store = parent, session, dialogs, store
        self._status = status

    def folder(self, key: str) -> str:
        """The last folder used for ``key`` (``images``, ``project``), else the home folder."""
        return str(self.store.value(f"folders/{key}", str(Path.home())))

    # ------------------------------------------------------------------------------------------ images
    def open_images(self) -> None:
        """Ask for keyframe images and add them (Ctrl+O)."""
        files = self.dialogs.open_images(self.parent, self.folder("images"))
        if files:
            self.add_images(files)

    def add_images(self, paths) -> None:
        """Add keyframe images (in this order, after the existing ones); bad ones are refused with a message."""
        paths = [Path(p) for p in paths]
        if not paths:
            return
        self.store.setValue("folders/images", str(paths[-1].parent))
        self.session.add_keyframes(paths)

    def handle_dropped(self, paths) -> None:
        """Files dropped on the window: a project file opens, images become keyframes."""
        paths = [Path(p) for p in paths]
        projects = [p for p in paths if p.suffix.lower() in PROJECT_SUFFIXES]
        if projects:
            if self.maybe_save():
                self.open_project_file(projects[0])
            return
        self.add_images([p for p in paths if p.is_file()])

    # ------------------------------------------------------------------------------------------ projects
    def maybe_save(self) -> bool:
        """Ask about unsaved changes; True when it is fine to go on (saved or discarded)."""
        if not self.session.doc.dirty:
            return True
        answer = self.dialogs.ask_unsaved(self.parent)
        if answer == "save":
            return self.save()
        return answer == "discard"

    def new_project(self) -> None:
        """Start an empty project (Ctrl+N), asking first about unsaved changes."""
        if self.maybe_save():
            self.session.new_project()
            self._status("New project")

    def open_project(self) -> None:
        """Ask for a project file and open it (asking first about unsaved changes)."""
        if not self.maybe_save():
            return
        name = self.dialogs.open_project(self.parent, self.folder("project"))
        if name:
            self.open_project_file(name)

    def open_project_file(self, path) -> bool:
        """Open ``path``; a bad file is reported and the current project stays."""
        path = Path(path)
        try:
            self.session.open_project(path)
        except ShapeMorphError as exc:
            self.dialogs.error(self.parent, "Cannot open project", str(exc))
            self._status(str(exc))
            return False
        self.store.setValue("folders/project", str(path.parent))
        self.remember(path)
        self._status(f"Opened {path.name}")
        return True

    def recent(self) -> list[Path]:
        """The projects opened or saved last, newest first (those that still exist)."""
        stored = self.store.value("recent_projects", [])
        names = [stored] if isinstance(stored, str) else list(stored or [])
        return [Path(n) for n in names if Path(n).is_file()]

    def remember(self, path) -> None:
        """Put ``path`` first in :meth:`recent` (at most :data:`RECENT_COUNT`)."""
        path = Path(path).resolve()
        names = [str(path)] + [str(p) for p in self.recent() if p.resolve() != path]
        self.store.setValue("recent_projects", names[:RECENT_COUNT])

    def fill_recent_menu(self, menu) -> None:
        """List :meth:`recent` in ``menu`` (a ``QMenu``), each entry opening its project."""
        menu.clear()
        recent = self.recent()
        for path in recent:
            action = menu.addAction(path.name)
            action.setToolTip(str(path))
            action.triggered.connect(lambda _checked=False, p=path: self.open_recent(p))
        if not recent:
            menu.addAction("(none yet)").setEnabled(False)

    def open_recent(self, path) -> None:
        """Open a recent project (asking first about unsaved changes)."""
        if self.maybe_save():
            self.open_project_file(path)

    def open_sample_project(self) -> None:
        """A new project with the four sample keyframes (File ▸ Open the sample project)."""
        if self.maybe_save():
            self.session.new_project()
            self.add_images(sample_keyframe_paths())
            self.session.doc.mark_clean()
            self._status("The sample project: rabbit, turtle, bottle, heart")

    def save(self) -> bool:
        """Save the project (Ctrl+S); asks for a file the first time. True when saved."""
        path = self.session.doc.path
        return self.save_as() if path is None else self.save_to(path)

    def save_as(self) -> bool:
        """Ask for a file and save the project there."""
        path = self.session.doc.path
        start = str(path) if path else str(Path(self.folder("project")) / "morph.smproj")
        name = self.dialogs.save_project(self.parent, start)
        return self.save_to(name) if name else False

    def save_to(self, path) -> bool:
        """Write the project to ``path``; errors are reported. True when saved."""
        try:
            path = self.session.save_project(path)
        except ShapeMorphError as exc:
            self.dialogs.error(self.parent, "Cannot save project", str(exc))
            return False
        self.store.setValue("folders/project", str(path.parent))
        self.remember(path)
        self._status(f"Saved {path}")
        return True
