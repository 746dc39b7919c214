"""The main window: it builds the widgets and connects them to the session, the exporter and the user's files.

What the window shows and does is elsewhere: a Qt-free :class:`~app.gui.session.Session` owns the
:class:`~app.gui.document.Document` and runs the jobs its changes call for (extraction, mirror check, morph
fit, frames, speed) through a :class:`~app.gui.workers.QtJobRunner` on the window's thread pool;
:class:`~app.gui.session_view.SessionView` shows the session in the canvas, timeline, speed plot and keyframe
panel; :class:`~app.gui.project_files.ProjectFiles` opens and saves through the window's
:class:`~app.gui.dialogs.Dialogs` (which tests replace so that nothing blocks);
:class:`~app.gui.export_controller.ExportController` exports, shown by
:class:`~app.gui.export_progress.ExportProgress` in the status bar. The window adds the menus and shortcuts,
playback, the overlays, drag and drop, the persisted window state, and a close that waits for the jobs
without freezing.
"""

from __future__ import annotations

import sys
from pathlib import Path

from PySide6.QtCore import QByteArray, QSettings, QSize, Qt, QThreadPool, QTimer, Signal
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QDockWidget,
    QFrame,
    QLabel,
    QMainWindow,
    QScrollArea,
    QSplitter,
    QStackedWidget,
    QToolBar,
    QVBoxLayout,
    QWidget,
)

from .canvas import MorphCanvas
from .dialogs import Dialogs
from .export_controller import NOTHING_TO_EXPORT, ExportController
from .export_progress import ExportProgress
from .focus import give_keyboard_back
from .help_texts import ABOUT_TEXT, shortcuts_text
from .keyframe_panel import KeyframePanel
from .outline_editor import install_outline_editor
from .picture_fill import picture_fill_action
from .pin_editor import pin_editor_for, with_pin_editor
from .playback import Player, keyframe_step
from .playhead_keyframe import keyframe_from_playhead
from .project_files import ProjectFiles
from .recovery import offer_recovery, recovery_beside
from .session import Session
from .session_view import SessionView
from .settings_panel import SettingsPanel
from .signal_route import SIGNAL_CLOSE_WAIT_MS, SignalRoute, close_other_windows
from .speed_plot_slot import SpeedPlotSlot
from .stroke_editor import install_stroke_editor
from .timeline import TimelinePanel
from .timeline_wiring import connect_timeline
from .undo import attach_undo_stack
from .workers import QtJobRunner

__all__ = ["Dialogs", "MainWindow", "run_gui"]


#: narrowest a side panel's dock gets (its contents scroll beyond that)
DOCK_MIN_WIDTH = 190


class _PanelScroll(QScrollArea):
    """A scroll area as wide as its panel would like, that may shrink to :data:`DOCK_MIN_WIDTH`."""

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt
        panel = self.widget()
        assert panel is not None  # set by _scrolling, the only maker of these
        inner = panel.sizeHint()
        return QSize(inner.width() + self.verticalScrollBar().sizeHint().width(), inner.height())

    def minimumSizeHint(self) -> QSize:  # noqa: N802 - Qt
        return QSize(DOCK_MIN_WIDTH, 80)


#: the canvas keeps at least this width when the side panels are widened to their contents
CANVAS_MIN_WIDTH = 400


def fit_docks(window: QMainWindow) -> None:
    """Widen each side dock that is narrower than its panel needs (no sideways scrolling: every button and
    field shows), as far as the canvas keeps :data:`CANVAS_MIN_WIDTH`; wider docks (the user's) stay."""
    docks = [d for d in window.findChildren(QDockWidget) if d.isVisible() and not d.isFloating()]
    needs, widths = [], []
    for dock in docks:
        area = dock.widget()
        panel = area.widget() if isinstance(area, QScrollArea) else area
        bar = area.verticalScrollBar().sizeHint().width() if isinstance(area, QScrollArea) else 0
        need = panel.minimumSizeHint().width() + bar + 2 if panel is not None else dock.width()
        needs.append(max(0, need - dock.width()))
        widths.append(dock.width())
    room = window.width() - sum(widths) - CANVAS_MIN_WIDTH
    if not any(needs) or room <= 0:
        return
    share = min(1.0, room / sum(needs))
    window.resizeDocks(docks, [w + int(n * share) for w, n in zip(widths, needs)], Qt.Orientation.Horizontal)


def _default_window_size() -> tuple[int, int]:
    """1400 x 900, or less so that the whole window (timeline included) fits on a small screen."""
    screen = QApplication.primaryScreen()
    if screen is None:
        return 1400, 900
    avail = screen.availableGeometry()
    return min(1400, int(avail.width() * 0.95)), min(900, int(avail.height() * 0.92))


def _scrolling(panel: QWidget) -> QScrollArea:
    """``panel`` in a scroll area, so that its dock can be narrower and shorter than the panel likes (the
    window fits a 1024 x 700 screen) and scrolls instead of pushing the window off the screen."""
    area = _PanelScroll()
    area.setWidget(panel)
    area.setWidgetResizable(True)
    area.setFrameShape(QFrame.Shape.NoFrame)
    area.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAsNeeded)
    return area


class MainWindow(QMainWindow):
    """The shapemorph desktop window.

    Parameters
    ----------
    settings : QSettings, optional
        Where window geometry, last folders and export settings persist; default the user's
        ``shapemorph`` settings. Tests pass a temporary INI file.
    dialogs : Dialogs, optional
        Modal questions (replaceable in tests).
    morph_factory : callable, optional
        Passed to :func:`app.gui.compute.fit_morph` (default: :class:`shapes_core.morph.Morph`).

    Attributes
    ----------
    session : Session
        The document and its jobs (``session.doc`` is also :attr:`doc`).
    view : SessionView
    files : ProjectFiles
    exporter : ExportController

    Signals
    -------
    morphApplied(object)
        A fitted morph was installed (the :class:`~app.gui.compute.FitResult`).
    framesComplete()
        Every frame of the current morph is computed.
    exportFinished(str)
        An export ended: the path written, or ``""`` when it failed or was cancelled.
    """

    morphApplied = Signal(object)
    framesComplete = Signal()
    exportFinished = Signal(str)

    #: On close, how long the GUI thread waits for the cancelled jobs; jobs still running then are waited
    #: for without blocking (the window closes when they have ended, so no thread outlives it).
    CLOSE_WAIT_MS = 2000

    def __init__(self, settings: QSettings | None = None, dialogs: Dialogs | None = None, morph_factory=None):
        super().__init__()
        self.qsettings = settings if settings is not None else QSettings("shapemorph", "shapemorph")
        self.dialogs = dialogs or Dialogs()
        self.pool = QThreadPool(self)
        self.pool.setMaxThreadCount(4)
        runner = QtJobRunner(self.pool, self)
        self.player = Player(
            is_ready=lambda k: self.session.cache is not None and self.session.cache.get(k) is not None, parent=self
        )
        self.session = Session(runner, morph_factory=morph_factory, current_frame=lambda: self.player.frame)
        self.doc = self.session.doc
        self.undo_stack = attach_undo_stack(self.doc, self)
        self.session.on_replaced = self.undo_stack.clear
        self.files = ProjectFiles(self, self.session, self.dialogs, self.qsettings, self._status)
        self.export_progress = ExportProgress(
            status=self._status, notice=self._notice, error=self._error, finished=self.exportFinished.emit
        )
        self.exporter = ExportController(self.session, runner, self.qsettings, self.export_progress)
        self.recovery = recovery_beside(self.qsettings, self.doc, self)
        self._closing = False
        self.signal_exit_code: int | None = None
        self.close_wait_ms = self.CLOSE_WAIT_MS
        self.close_timer = QTimer(self, interval=50)  # polls the pool while a close waits for jobs
        self.close_timer.timeout.connect(self._close_when_done)
        self._build()
        self.view = SessionView(
            self.session,
            canvas=self.canvas,
            timeline=self.timeline,
            speed_plot=self.speed_plot,
            keyframe_panel=self.keyframe_panel,
            player=self.player,
            status=self._status,
            notice=self._notice,
            error=self._error,
            on_morph=self.morphApplied.emit,
            on_frames_complete=self.framesComplete.emit,
        )
        self.session.listener = with_pin_editor(self.view, self.pin_editor)  # the in-between's frames too
        self.doc.subscribe(self._on_doc)
        self.player.frameChanged.connect(self.view.show_frame)
        self.view.sync_output()
        self.timeline.ruler.set_frames(self.n_frames)
        self._update_title()
        self._restore_state()
        self.setAcceptDrops(True)
        self.view.show_frame(0)
        self._give_shortcuts_back()

    def _give_shortcuts_back(self) -> None:
        """After a field is edited the keyboard goes back to the canvas (:func:`.focus.give_keyboard_back`)."""
        self._field_keys = give_keyboard_back(self, self.canvas)

    def start_clean(self) -> None:
        """What the window opened with (images given on the command line, a project) is the saved state: the
        title is not marked unsaved and there is nothing to undo."""
        self.doc.mark_clean()
        self.undo_stack.clear()

    # ------------------------------------------------------------------------------------------ layout
    def _build(self):
        self.resize(*_default_window_size())
        self.keyframe_panel = KeyframePanel(self.doc)
        self.keyframe_panel.addRequested.connect(self.files.open_images)
        left = QDockWidget("Keyframes", self)
        left.setObjectName("keyframes")
        left.setWidget(_scrolling(self.keyframe_panel))
        left.setFeatures(
            QDockWidget.DockWidgetFeature.DockWidgetMovable | QDockWidget.DockWidgetFeature.DockWidgetFloatable
        )
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, left)

        self.settings_panel = SettingsPanel(self.doc)
        self.settings_panel.error_handler = lambda msg: self.statusBar().showMessage(msg, 8000)
        right = QDockWidget("Settings", self)
        right.setObjectName("settings")
        right.setWidget(_scrolling(self.settings_panel))
        right.setFeatures(left.features())
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, right)

        self.canvas = MorphCanvas()
        self.canvas.space_tapped = self.toggle_play
        self.overlay_bar = QToolBar("Overlays")
        self.overlay_actions = {}
        for key, text, tip, shortcut in (
            ("onion", "Onion skin", "Ghosts of past (red) and future (green) frames", "O"),
            ("keyframes", "Keyframes", "Outlines of the keyframes (dashed)", "K"),
            ("controls", "Control shapes", "The Bézier control shapes (dotted orange)", "B"),
            ("correspondence", "Correspondence", "Colour band by point index: what maps to what", "C"),
        ):
            action = QAction(text, self, checkable=True)
            action.setToolTip(f"{tip} ({shortcut})")
            action.setShortcut(QKeySequence(shortcut))
            action.toggled.connect(lambda on, key=key: self.set_overlay(key, on))
            self.overlay_bar.addAction(action)
            self.overlay_actions[key] = action
        self.pin_editor = pin_editor_for(self)
        self.pins_action = QAction("Pins", self, checkable=True)
        self.pins_action.setToolTip("Edit the correspondence pins between two keyframes (P)")
        self.pins_action.setShortcut(QKeySequence("P"))
        self.pins_action.toggled.connect(self.show_pins)
        self.picture_action = picture_fill_action(self, self.session)
        self.overlay_bar.addSeparator()
        self.overlay_bar.addAction(self.picture_action)
        self.overlay_bar.addAction(self.pins_action)
        self.views = QStackedWidget()
        self.views.addWidget(self.canvas)
        self.views.addWidget(self.pin_editor)
        self.strokes_action = install_stroke_editor(self)
        self.outline_action = install_outline_editor(self)
        canvas_box = QWidget()
        box_layout = QVBoxLayout(canvas_box)
        box_layout.setContentsMargins(0, 0, 0, 0)
        box_layout.setSpacing(0)
        box_layout.addWidget(self.overlay_bar)
        box_layout.addWidget(self.views, 1)

        self.speed_plot = SpeedPlotSlot(self.pool)  # built with the first morph (matplotlib loads meanwhile)
        self.speed_plot.timeRequested.connect(lambda t: self.seek(self.session.frame_at(t)))
        self.timeline = TimelinePanel()
        self.speed_plot.set_axis_margins(*self.timeline.axis_margins())  # times line up with the ruler
        self.timeline.frameRequested.connect(self.seek)
        self.timeline.ruler.keyframeMoved.connect(lambda k, pos: self.session.move_keyframe_in_time(k, pos))
        self.timeline.stepRequested.connect(self.step)
        self.timeline.keyframeStepRequested.connect(self.step_keyframe)
        self.timeline.playToggled.connect(self.toggle_play)
        self.timeline.loopChanged.connect(lambda on: setattr(self.player, "loop", bool(on)))
        self.timeline.pingPongChanged.connect(lambda v: self.session.set_output(ping_pong=bool(v)))
        self.timeline.fpsChanged.connect(lambda v: self.session.set_output(fps=float(v)))
        self.timeline.framesChanged.connect(lambda v: self.session.set_output(frames=int(v) or None))

        self.splitter = QSplitter(Qt.Orientation.Vertical)
        self.splitter.addWidget(canvas_box)
        self.splitter.addWidget(self.speed_plot)
        self.splitter.setStretchFactor(0, 4)
        self.splitter.setStretchFactor(1, 1)
        self.splitter.setSizes([620, 150])
        central = QWidget()
        layout = QVBoxLayout(central)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.splitter, 1)
        layout.addWidget(self.timeline)
        self.setCentralWidget(central)

        status = self.statusBar()
        self.status_label = QLabel()
        status.addWidget(self.status_label, 1)
        self.progress_bar, self.cancel_button = self.export_progress.bar, self.export_progress.cancel_button
        self.cancel_button.clicked.connect(self.cancel_export)
        status.addPermanentWidget(self.progress_bar)
        status.addPermanentWidget(self.cancel_button)
        self._build_menus()

    def _build_menus(self):
        bar = self.menuBar()
        self.actions_by_key: dict[str, QAction] = {}  # not "actions": that would hide QWidget.actions()

        def add(menu, key, text, slot, shortcut=None, tip=None):
            action = QAction(text, self)
            if shortcut:
                action.setShortcut(QKeySequence(shortcut))
            if tip:
                action.setStatusTip(tip)
            action.triggered.connect(slot)
            menu.addAction(action)
            self.actions_by_key[key] = action
            return action

        file_menu = bar.addMenu("&File")
        add(file_menu, "new_project", "&New project", self.files.new_project, "Ctrl+N")
        add(file_menu, "open_images", "&Add keyframe images…", self.files.open_images, "Ctrl+O")
        add(file_menu, "open_project", "&Open project…", self.files.open_project, "Ctrl+Shift+O")
        self.recent_menu = file_menu.addMenu("Open &recent")
        self.recent_menu.aboutToShow.connect(self._fill_recent_menu)
        add(file_menu, "open_sample", "Open the &sample project", self.files.open_sample_project)
        file_menu.addSeparator()
        add(file_menu, "save", "&Save project", self.files.save, "Ctrl+S")
        add(file_menu, "save_as", "Save project &as…", self.files.save_as, "Ctrl+Shift+S")
        file_menu.addSeparator()
        add(file_menu, "export", "&Export…", self.export_dialog, "Ctrl+E")
        add(
            file_menu,
            "export_again",
            "Export a&gain",
            self.export_again,
            "Ctrl+Shift+E",
            "Export with the last export's settings",
        )
        file_menu.addSeparator()
        add(file_menu, "quit", "&Quit", self.close, "Ctrl+Q")

        edit_menu = bar.addMenu("&Edit")
        for key, action, shortcut in (
            ("undo", self.undo_stack.createUndoAction(self, "&Undo"), QKeySequence.StandardKey.Undo),
            ("redo", self.undo_stack.createRedoAction(self, "&Redo"), QKeySequence("Ctrl+Shift+Z")),
        ):
            action.setShortcut(shortcut)
            edit_menu.addAction(action)
            self.actions_by_key[key] = action
        edit_menu.addSeparator()
        add(edit_menu, "remove", "&Remove keyframe", self.keyframe_panel.remove_selected, "Delete")
        add(edit_menu, "keyframe_here", "&Keyframe from the playhead", lambda: keyframe_from_playhead(self), "Ctrl+K")

        view_menu = bar.addMenu("&View")
        for action in self.overlay_actions.values():
            view_menu.addAction(action)
        view_menu.addAction(self.picture_action)
        view_menu.addSeparator()
        add(view_menu, "fit", "&Fit the frame", self.canvas.fit, "F")
        add(view_menu, "actual_size", "&Actual size (100 %)", self.canvas.actual_size, "1")
        add(view_menu, "zoom_in", "Zoom &in", lambda: self.canvas.zoom_by(1.25), "Ctrl++")
        add(view_menu, "zoom_out", "Zoom &out", lambda: self.canvas.zoom_by(0.8), "Ctrl+-")

        play_menu = bar.addMenu("&Playback")
        add(play_menu, "play", "&Play / pause", self.toggle_play, "Space")
        add(play_menu, "prev", "Previous frame", lambda: self.step(-1), "Left")
        add(play_menu, "next", "Next frame", lambda: self.step(1), "Right")
        add(play_menu, "prev_key", "Previous keyframe", lambda: self.step_keyframe(-1), "Shift+Left")
        add(play_menu, "next_key", "Next keyframe", lambda: self.step_keyframe(1), "Shift+Right")
        add(play_menu, "first", "First frame (the In point with a play range)", self.player.to_start, "Home")
        add(play_menu, "last", "Last frame (the Out point with a play range)", self.player.to_end, "End")
        connect_timeline(self, play_menu)  # the play range, Go to frame, the fps achieved, the speed plot's zoom

        help_menu = bar.addMenu("&Help")
        add(help_menu, "shortcuts", "&Keyboard shortcuts", self.show_shortcuts, "F1")
        add(help_menu, "about", "&About shapemorph", self.show_about)

    def _fill_recent_menu(self) -> None:
        self.files.fill_recent_menu(self.recent_menu)

    def show_shortcuts(self) -> None:
        """Help ▸ Keyboard shortcuts."""
        views = self.overlay_bar.actions()  # the overlays and the views: picture, pins, strokes, outline
        self.dialogs.show_text(self, "Keyboard shortcuts", shortcuts_text([*self.actions_by_key.values(), *views]))

    def show_about(self) -> None:
        """Help ▸ About."""
        self.dialogs.show_text(self, "About shapemorph", ABOUT_TEXT)

    # ------------------------------------------------------------------------------------------ state
    @property
    def n_frames(self) -> int:
        """Frames in the timeline (the output frame count)."""
        return self.session.n_frames

    def _on_doc(self, event, **data):
        if event in ("dirty", "path"):
            self._update_title()

    def _update_title(self):
        self.setWindowTitle(self.doc.title())

    def _status(self, text: str) -> None:
        self.status_label.setText(text)

    def _notice(self, text: str, timeout_ms: int) -> None:
        self.statusBar().showMessage(text, timeout_ms)

    def _error(self, title: str, text: str) -> None:
        self.dialogs.error(self, title, text)

    # ------------------------------------------------------------------------------------------ playback
    def current_time(self) -> float | None:
        """Morph time of the current frame (None without a morph)."""
        return self.view.current_time()

    def seek(self, frame: int) -> None:
        """Make ``frame`` current."""
        self.player.seek(frame)

    def step(self, delta: int) -> None:
        """One frame back or forward (pauses playback)."""
        self.player.pause()
        self.player.step(delta)

    def step_keyframe(self, direction: int) -> None:
        """Jump to the previous (-1) or next (+1) keyframe's frame."""
        target = keyframe_step(self.session.key_frame_positions(), self.player.frame, direction, self.n_frames)
        self.player.pause()
        self.seek(target)

    def toggle_play(self) -> None:
        """Play/pause."""
        self.player.toggle()

    def set_overlay(self, key: str, on: bool) -> None:
        """Switch a canvas overlay (``onion``, ``keyframes``, ``controls``, ``correspondence``)."""
        self.canvas.set_overlays(**{key: on})
        if key == "onion":
            if on:
                self.view.show_frame(self.player.frame)
            else:
                self.canvas.set_ghosts([], [])
        action = self.overlay_actions[key]
        if action.isChecked() != on:
            action.setChecked(on)
        self.qsettings.setValue(f"view/{key}", bool(on))

    def show_pins(self, on: bool) -> None:
        """Show the pin editor (for the selected keyframe and the next) instead of the morph (P)."""
        _show_pins(self, on)

    # ------------------------------------------------------------------------------------------ export
    def export_dialog(self) -> None:
        """Open the export dialog and export (Ctrl+E)."""
        if not self.exporter.can_export:
            self.dialogs.error(self, *NOTHING_TO_EXPORT)
            return
        chosen = self.dialogs.export(
            self, self.exporter.default_settings(), self.n_frames, self.session.morph.frame_size
        )
        if chosen is None:
            return
        if Path(chosen.path).exists() and not self.dialogs.ask_overwrite(self, chosen.path):
            return  # a typed path that exists: asked first
        self.exporter.start(chosen)

    def export_again(self) -> None:
        """Export with the last export's settings, without the dialog (Ctrl+Shift+E)."""
        settings = self.exporter.again_settings()
        if settings is None:
            self.export_dialog()
        else:
            self.exporter.start(settings)

    def cancel_export(self) -> None:
        """Stop the running export; nothing partial is left behind."""
        self.exporter.cancel()

    # ------------------------------------------------------------------------------------------ drag & drop
    def resizeEvent(self, event):  # noqa: D102, N802 - Qt API
        super().resizeEvent(event)
        QTimer.singleShot(0, lambda: fit_docks(self))  # once the new size is laid out

    def dragEnterEvent(self, event):  # noqa: D102
        if event.mimeData().hasUrls() and any(u.isLocalFile() for u in event.mimeData().urls()):
            event.acceptProposedAction()

    def dropEvent(self, event):  # noqa: D102
        paths = [Path(u.toLocalFile()) for u in event.mimeData().urls() if u.isLocalFile()]
        self.files.handle_dropped(paths)
        event.acceptProposedAction()

    # ------------------------------------------------------------------------------------------ lifetime
    def _restore_state(self):
        geometry = self.qsettings.value("window/geometry")
        if isinstance(geometry, QByteArray) and not geometry.isEmpty():
            self.restoreGeometry(geometry)
        state = self.qsettings.value("window/state")
        if isinstance(state, QByteArray) and not state.isEmpty():
            self.restoreState(state)
        for key, action in self.overlay_actions.items():
            value = self.qsettings.value(f"view/{key}", False)
            action.setChecked(value in (True, "true"))

    def shutdown(self, timeout_ms: int = 10000) -> bool:
        """Cancel every job and wait up to ``timeout_ms`` (-1: no limit) for the pool. True when every thread ended."""
        self.player.pause()
        self.exporter.cancel()
        self.session.cancel_all()
        return self.pool.waitForDone(timeout_ms)

    def running_jobs(self) -> list[str]:
        """Names of the jobs whose threads still run (cancelled ones included)."""
        return [slot.name for slot in (*self.session.jobs(), self.exporter.slot) if slot.running]

    def quit_for_signal(self, signum: int) -> None:
        """SIGINT, SIGTERM, SIGHUP (:mod:`.signal_route`): close the dialogs and the window without asking to
        save, the jobs cancelled; :func:`run_gui` then returns 128 + ``signum`` (the route calls it once)."""
        self.signal_exit_code = 128 + int(signum)
        self.recovery.save_now()  # the unsaved changes, offered back at the next start
        self._closing = True  # no "save changes?" question: nobody may be there to answer it
        self.close_wait_ms = min(self.close_wait_ms, SIGNAL_CLOSE_WAIT_MS)
        close_other_windows(self)
        QTimer.singleShot(0, self.close)

    def closeEvent(self, event):  # noqa: D102
        if self.close_timer.isActive():  # already closing, waiting for jobs to end
            event.ignore()
            return
        if not self._closing and not self.files.maybe_save():
            event.ignore()
            return
        self._closing = True
        if self.signal_exit_code is None:  # closed by the user, who saved or discarded: nothing to recover
            self.recovery.discard()
        self.qsettings.setValue("window/geometry", self.saveGeometry())
        self.qsettings.setValue("window/state", self.saveState())
        self.qsettings.sync()
        if not self.shutdown(self.close_wait_ms):
            # Jobs are cooperative and stop at their next check; one still running is waited for here,
            # without holding the GUI thread, and the window closes when it has ended.
            event.ignore()
            self._wait_for_jobs()
            return
        event.accept()

    def _wait_for_jobs(self):
        text = f"Closing: waiting for {', '.join(self.running_jobs()) or 'background jobs'} to finish…"
        self._status(text)
        _disable_while_closing(self, text)
        self.close_timer.start()

    def _close_when_done(self):
        if self.pool.waitForDone(0):
            self.close_timer.stop()
            self.close()


def _show_pins(window: MainWindow, on: bool) -> None:
    if on:
        window.pin_editor.refresh()
        window.pin_editor.set_pair(window.keyframe_panel.selected_uid())
        window.views.setCurrentWidget(window.pin_editor)
        window.pin_editor.frames_changed()  # the in-between of the frames made while another view was shown
    elif window.views.currentWidget() is window.pin_editor:
        window.views.setCurrentWidget(window.canvas)
    if window.pins_action.isChecked() != on:
        window.pins_action.setChecked(on)


def _disable_while_closing(window: QMainWindow, text: str) -> None:
    """Grey out the window's menus, panels and actions and say ``text``: it closes when its jobs end."""
    central = window.centralWidget()
    assert central is not None  # set in _build
    for widget in (window.menuBar(), central, *window.findChildren(QDockWidget)):
        widget.setEnabled(False)
    for action in window.findChildren(QAction):
        action.setEnabled(False)
    window.statusBar().showMessage(text)


def run_gui(images=(), project=None) -> int:
    """Open the main window (with ``images`` as keyframes, or ``project``) and run the event loop.

    Parameters
    ----------
    images : sequence of path-like
        Keyframe images to load.
    project : path-like, optional
        A project file to open first.

    Returns
    -------
    int
        The exit code of the Qt event loop (0 normally).
    """
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName("shapemorph")
    app.setApplicationName("shapemorph")
    route = SignalRoute()  # from here on a signal waits for the event loop, which then quits
    window = MainWindow()
    route.deliver_to(window.quit_for_signal)
    if project is not None:
        window.files.open_project_file(project)
    if images:
        window.files.add_images(images)
    window.start_clean()
    window.show()
    QTimer.singleShot(0, lambda: offer_recovery(window))  # a crash's unsaved changes, once the window shows
    code = app.exec()
    window.shutdown(-1)  # should the loop end another way: no job thread runs into interpreter shutdown
    route.close()
    return window.signal_exit_code if window.signal_exit_code is not None else code
