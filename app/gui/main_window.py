"""The main window: keyframe panel, canvas, speed plot, timeline, settings; menus, shortcuts, files, export.

The window wires a plain :class:`~app.gui.document.Document` to the widgets and runs every computation in
:class:`~app.gui.workers.JobSlot` workers on its own thread pool: outline extraction (one slot per
keyframe), the mirror check of the keyframes (:func:`shapes_core.mirror.mirror_hints`, shown as badges in
the keyframe panel), the morph fit, frame evaluation in chunks (into a
:class:`~app.gui.frame_cache.FrameCache`, with the frames whose outline crosses itself marked red on the
timeline), the speed curve, and the export. A new request cancels the previous one of its kind; results of
a cancelled request are never applied.

Modal questions go through :class:`Dialogs`, which tests replace so that nothing blocks.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from PySide6.QtCore import QByteArray, QSettings, Qt, QThreadPool, QTimer, Signal
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (QApplication, QDockWidget, QFileDialog, QLabel, QMainWindow, QMessageBox,
                               QProgressBar, QPushButton, QSplitter, QToolBar, QVBoxLayout, QWidget)

from shapes_core.errors import ShapeMorphError
from shapes_core.project import load_project, save_project
from shapes_core.render import RenderStyle

from . import compute
from .canvas import MorphCanvas
from .document import Document
from .export_dialog import ExportDialog
from .export_settings import ExportSettings
from .frame_cache import FrameCache
from .keyframe_panel import KeyframePanel
from .playback import Player
from .settings_panel import SettingsPanel
from .speed_plot import SpeedPlot
from .timeline import TimelinePanel
from .workers import JobSlot

IMAGE_FILTER = "Images (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.gif);;All files (*)"
PROJECT_FILTER = "shapemorph project (*.smproj *.json);;All files (*)"
IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".gif"}
PROJECT_SUFFIXES = {".smproj", ".json"}
ONION_GHOSTS = 3


class Dialogs:
    """The window's modal questions, in one replaceable object (tests substitute a scripted one)."""

    def open_images(self, parent, folder: str) -> list[str]:
        """Ask for keyframe image files."""
        files, _ = QFileDialog.getOpenFileNames(parent, "Add keyframe images", folder, IMAGE_FILTER)
        return files

    def open_project(self, parent, folder: str) -> str | None:
        """Ask for a project file to open."""
        name, _ = QFileDialog.getOpenFileName(parent, "Open project", folder, PROJECT_FILTER)
        return name or None

    def save_project(self, parent, start: str) -> str | None:
        """Ask where to save the project."""
        name, _ = QFileDialog.getSaveFileName(parent, "Save project", start, PROJECT_FILTER)
        if name and not Path(name).suffix:
            name += ".smproj"
        return name or None

    def ask_unsaved(self, parent) -> str:
        """``"save"``, ``"discard"`` or ``"cancel"``."""
        box = QMessageBox(QMessageBox.Icon.Question, "Unsaved changes",
                          "The project has unsaved changes. Save them?", parent=parent)
        box.setStandardButtons(QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                               | QMessageBox.StandardButton.Cancel)
        box.setDefaultButton(QMessageBox.StandardButton.Save)
        answer = box.exec()
        return {QMessageBox.StandardButton.Save: "save",
                QMessageBox.StandardButton.Discard: "discard"}.get(QMessageBox.StandardButton(answer), "cancel")

    def error(self, parent, title: str, text: str) -> None:
        """Tell the user something went wrong (and what to do about it)."""
        QMessageBox.warning(parent, title, text)

    def export(self, parent, settings: ExportSettings, n_frames: int, frame_size) -> ExportSettings | None:
        """Run the export dialog; the chosen settings, or None when cancelled."""
        dialog = ExportDialog(settings, n_frames, frame_size, parent)
        return dialog.export_settings() if dialog.exec() == ExportDialog.DialogCode.Accepted else None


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
        self.morph_factory = morph_factory
        self.doc = Document()
        self.pool = QThreadPool(self)
        self.pool.setMaxThreadCount(4)
        self.fit_slot = JobSlot(self.pool, "morph fit")
        self.frames_slot = JobSlot(self.pool, "frames")
        self.speed_slot = JobSlot(self.pool, "speed")
        self.export_slot = JobSlot(self.pool, "export")
        self.hints_slot = JobSlot(self.pool, "mirror check")
        self._hints_key = None        # what the current mirror hints were computed from
        self.extract_slots: dict[int, JobSlot] = {}
        self.refuse_on_error: set[int] = set()
        self.fit: compute.FitResult | None = None
        self.cache: FrameCache | None = None
        self.speed_samples = compute.SPEED_SAMPLES
        self.last_export: ExportSettings | None = self._stored_export()
        self._export_path: Path | None = None      # the running export's target, None when none runs
        self.morph_error: str | None = None
        self._last_outline = None
        self._closing = False
        self.close_wait_ms = self.CLOSE_WAIT_MS
        self.close_timer = QTimer(self, interval=50)       # polls the pool while a close waits for jobs
        self.close_timer.timeout.connect(self._close_when_done)

        self.player = Player(is_ready=lambda k: self.cache is not None and self.cache.get(k) is not None,
                             parent=self)
        self._build()
        self.doc.subscribe(self._on_doc)
        self.morph_timer = QTimer(self, singleShot=True, interval=250)
        self.morph_timer.timeout.connect(self.start_morph)
        self.extract_timers: dict[int, QTimer] = {}
        self._sync_output()
        self.timeline.ruler.set_frames(self.n_frames)
        self._update_title()
        self._restore_state()
        self.setAcceptDrops(True)
        self._show_frame(0)

    # ------------------------------------------------------------------------------------------ layout
    @staticmethod
    def _default_size():
        """1400 x 900, or less so that the whole window (timeline included) fits on a small screen."""
        screen = QApplication.primaryScreen()
        if screen is None:
            return 1400, 900
        avail = screen.availableGeometry()
        return min(1400, int(avail.width() * 0.95)), min(900, int(avail.height() * 0.92))

    def _build(self):
        self.resize(*self._default_size())
        self.keyframe_panel = KeyframePanel(self.doc)
        self.keyframe_panel.addRequested.connect(self.open_images)
        left = QDockWidget("Keyframes", self)
        left.setObjectName("keyframes")
        left.setWidget(self.keyframe_panel)
        left.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QDockWidget.DockWidgetFeature.DockWidgetFloatable)
        self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, left)

        self.settings_panel = SettingsPanel(self.doc)
        self.settings_panel.error_handler = lambda msg: self.statusBar().showMessage(msg, 8000)
        right = QDockWidget("Settings", self)
        right.setObjectName("settings")
        right.setWidget(self.settings_panel)
        right.setFeatures(left.features())
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, right)

        self.canvas = MorphCanvas()
        self.overlay_bar = QToolBar("Overlays")
        self.overlay_actions = {}
        for key, text, tip, shortcut in (
                ("onion", "Onion skin", "Ghosts of past (red) and future (green) frames", "O"),
                ("keyframes", "Keyframes", "Outlines of the keyframes (dashed)", "K"),
                ("controls", "Control shapes", "The Bézier control shapes (dotted orange)", "B"),
                ("correspondence", "Correspondence", "Colour band by point index: what maps to what", "C")):
            action = QAction(text, self, checkable=True)
            action.setToolTip(f"{tip} ({shortcut})")
            action.setShortcut(QKeySequence(shortcut))
            action.toggled.connect(lambda on, key=key: self.set_overlay(key, on))
            self.overlay_bar.addAction(action)
            self.overlay_actions[key] = action
        canvas_box = QWidget()
        box_layout = QVBoxLayout(canvas_box)
        box_layout.setContentsMargins(0, 0, 0, 0)
        box_layout.setSpacing(0)
        box_layout.addWidget(self.overlay_bar)
        box_layout.addWidget(self.canvas, 1)

        self.speed_plot = SpeedPlot()
        self.timeline = TimelinePanel()
        self.speed_plot.set_axis_margins(*self.timeline.axis_margins())   # times line up with the ruler
        self.timeline.frameRequested.connect(self.seek)
        self.timeline.stepRequested.connect(self.step)
        self.timeline.keyframeStepRequested.connect(self.step_keyframe)
        self.timeline.playToggled.connect(self.toggle_play)
        self.timeline.loopChanged.connect(self._loop_changed)
        self.timeline.pingPongChanged.connect(lambda v: self.doc.set_output(ping_pong=bool(v)))
        self.timeline.fpsChanged.connect(lambda v: self.doc.set_output(fps=float(v)))
        self.timeline.framesChanged.connect(lambda v: self.doc.set_output(frames=int(v)))
        self.player.frameChanged.connect(self._show_frame)
        self.player.playingChanged.connect(self.timeline.set_playing)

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
        self.progress_bar = QProgressBar()
        self.progress_bar.setMaximumWidth(220)
        self.progress_bar.setRange(0, 1000)
        self.progress_bar.setTextVisible(True)
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.setToolTip("Stop the export (nothing partial is left behind)")
        self.cancel_button.clicked.connect(self.cancel_export)
        status.addPermanentWidget(self.progress_bar)
        status.addPermanentWidget(self.cancel_button)
        self.progress_bar.hide()
        self.cancel_button.hide()
        self._build_menus()

    def _build_menus(self):
        bar = self.menuBar()
        self.actions = {}

        def add(menu, key, text, slot, shortcut=None, tip=None):
            action = QAction(text, self)
            if shortcut:
                action.setShortcut(QKeySequence(shortcut))
            if tip:
                action.setStatusTip(tip)
            action.triggered.connect(slot)
            menu.addAction(action)
            self.actions[key] = action
            return action

        file_menu = bar.addMenu("&File")
        add(file_menu, "open_images", "&Add keyframe images…", self.open_images, "Ctrl+O")
        add(file_menu, "open_project", "&Open project…", self.open_project, "Ctrl+Shift+O")
        file_menu.addSeparator()
        add(file_menu, "save", "&Save project", self.save, "Ctrl+S")
        add(file_menu, "save_as", "Save project &as…", self.save_as, "Ctrl+Shift+S")
        file_menu.addSeparator()
        add(file_menu, "export", "&Export…", self.export_dialog, "Ctrl+E")
        add(file_menu, "export_again", "Export a&gain", self.export_again, "Ctrl+Shift+E",
            "Export with the last export's settings")
        file_menu.addSeparator()
        add(file_menu, "quit", "&Quit", self.close, "Ctrl+Q")

        edit_menu = bar.addMenu("&Edit")
        add(edit_menu, "remove", "&Remove keyframe", self.keyframe_panel.remove_selected, "Delete")

        view_menu = bar.addMenu("&View")
        for action in self.overlay_actions.values():
            view_menu.addAction(action)

        play_menu = bar.addMenu("&Playback")
        add(play_menu, "play", "&Play / pause", self.toggle_play, "Space")
        add(play_menu, "prev", "Previous frame", lambda: self.step(-1), "Left")
        add(play_menu, "next", "Next frame", lambda: self.step(1), "Right")
        add(play_menu, "prev_key", "Previous keyframe", lambda: self.step_keyframe(-1), "Shift+Left")
        add(play_menu, "next_key", "Next keyframe", lambda: self.step_keyframe(1), "Shift+Right")
        add(play_menu, "first", "First frame", lambda: self.seek(0), "Home")
        add(play_menu, "last", "Last frame", lambda: self.seek(self.n_frames - 1), "End")

    # ------------------------------------------------------------------------------------------ state
    @property
    def n_frames(self) -> int:
        """Frames in the timeline (the output frame count)."""
        return int(self.doc.output.frames)

    @property
    def morph(self):
        """The current :class:`~shapes_core.morph.Morph`, or None."""
        return None if self.fit is None else self.fit.morph

    def _update_title(self):
        self.setWindowTitle(self.doc.title())

    def _status(self, text: str) -> None:
        self.status_label.setText(text)

    def _sync_output(self):
        out = self.doc.output
        self.timeline.set_values(fps=out.fps, frames=out.frames, ping_pong=out.ping_pong)
        self.player.set_fps(out.fps)
        self.player.ping_pong = out.ping_pong
        self.player.set_frame_count(out.frames)
        self.canvas.set_style(out.fill, out.outline, out.background)

    # ------------------------------------------------------------------------------------------ documents
    def _on_doc(self, event, **data):
        if event in ("dirty", "path"):
            self._update_title()
        elif event == "keyframes":
            alive = {k.uid for k in self.doc.keyframes}
            for uid in list(self.extract_slots):
                if uid not in alive:
                    self.extract_slots.pop(uid).cancel()
            for k in self.doc.keyframes:
                if k.status == "pending" and not (k.uid in self.extract_slots and self.extract_slots[k.uid].busy):
                    self._start_extraction(k.uid)
            self.schedule_morph()
            self._drop_hints()
        elif event == "keyframe":
            self._drop_hints()
            self._schedule_extraction(data["uid"])
        elif event == "extracted":
            self._drop_hints()
            self.schedule_morph()
        elif event in ("settings", "time"):
            self.schedule_morph()
        elif event == "output":
            fields = data.get("fields", set())
            self._sync_output()
            if "frames" in fields and self.fit is not None:
                self._start_frames()
            else:
                if "frames" in fields:          # no morph yet: the ruler still shows the frame count
                    self.timeline.ruler.set_frames(self.n_frames)
                self._show_frame(self.player.frame)

    def add_images(self, paths) -> None:
        """Add keyframe images (in this order, after the existing ones); bad ones are refused with a message."""
        paths = [Path(p) for p in paths]
        if not paths:
            return
        self.qsettings.setValue("folders/images", str(paths[-1].parent))
        new = self.doc.add_images(paths)
        self.refuse_on_error.update(k.uid for k in new)

    def _schedule_extraction(self, uid: int) -> None:
        timer = self.extract_timers.get(uid)
        if timer is None:
            timer = QTimer(self, singleShot=True, interval=120)
            timer.timeout.connect(lambda uid=uid: self._start_extraction(uid))
            self.extract_timers[uid] = timer
        timer.start()

    def _start_extraction(self, uid: int) -> None:
        try:
            item = self.doc.item(uid)
        except KeyError:
            return
        slot = self.extract_slots.setdefault(uid, JobSlot(self.pool, f"extract {item.name}"))
        path, options, image, flipped = item.entry.image, item.entry.extraction, item.image, item.image_mirrored
        slot.start(lambda ctx: compute.extract_keyframe(path, options, image, ctx.should_stop, flipped),
                   on_result=lambda r, uid=uid: self._extracted(uid, r),
                   on_error=lambda msg, uid=uid: self._extraction_failed(uid, msg))
        self._status(f"Extracting the outline of {item.name}…")

    def _extracted(self, uid, result):
        if uid not in {k.uid for k in self.doc.keyframes}:
            return
        self.refuse_on_error.discard(uid)
        self.doc.set_extraction_result(uid, result.outline, result.info, result.image, result.mirrored)

    def _extraction_failed(self, uid, message):
        try:
            item = self.doc.item(uid)
        except KeyError:
            return
        if uid in self.refuse_on_error and item.image is None:
            self.refuse_on_error.discard(uid)
            self.doc.remove(uid)
            text = f"{item.entry.image.name} was not added: {message}"
            self._status(text)
            self.statusBar().showMessage(text, 15000)
            self.dialogs.error(self, "Cannot use this image", text)
        else:
            self.doc.set_extraction_error(uid, message)
            self._status(f"{item.name}: {message}")

    # ------------------------------------------------------------------------------------------ morph
    def schedule_morph(self) -> None:
        """Recompute the morph shortly (changes in quick succession start one fit).

        A fit in progress is cancelled now: its input is outdated, so its result must not be applied.
        """
        self.fit_slot.cancel()
        self.morph_timer.start()

    def start_morph(self) -> None:
        """Fit the morph now in the background (cancelling the fit, frames and speed in progress)."""
        self.morph_timer.stop()
        if self.doc.pending():
            self._status("Extracting outlines…")
            return
        items = self.doc.morph_items()
        self.frames_slot.cancel()
        self.speed_slot.cancel()
        if len(items) < 2:
            self.fit_slot.cancel()
            self._clear_morph()
            bad = len(self.doc.keyframes) - len(items)
            self._status("Add at least two keyframe images (Ctrl+O, or drop them on the window)"
                         + (f"; {bad} keyframe(s) could not be used" if bad else ""))
            return
        self._start_hints(items)
        explicit = self.doc.settings.timing == "explicit"
        keyframes = [dict(outline=k.outline, time=k.entry.time if explicit else None, name=k.name,
                          image_size=k.image_size) for k in items]
        settings, factory = self.doc.settings, self.morph_factory
        self.canvas.set_message("Computing the morph…")
        if self._last_outline is not None:
            self.canvas.set_frame(self._last_outline, stale=True)
        self._status(f"Fitting the morph through {len(items)} keyframes…")
        self.fit_slot.start(lambda ctx: compute.fit_morph(keyframes, settings, ctx.progress, ctx.should_stop,
                                                          factory),
                            on_result=lambda r, uids=[k.uid for k in items]: self._morph_ready(r, uids),
                            on_error=self._morph_failed)

    # ------------------------------------------------------------------------------------------ mirror hints
    def _drop_hints(self) -> None:
        """The keyframes changed: the running mirror check is outdated (the document dropped the hints)."""
        self.hints_slot.cancel()
        self._hints_key = None

    def _start_hints(self, items) -> None:
        """Check in the background whether a keyframe matches the one before it clearly better mirrored.

        Runs again only when the outlines or the samples/elastic settings changed; the result is shown as
        badges in the keyframe panel (the document drops them whenever the keyframes change).
        """
        settings = self.doc.settings
        key = (tuple((k.uid, id(k.outline)) for k in items), settings.n_samples, settings.elastic)
        if key == self._hints_key:
            return
        self._hints_key = key
        outlines, names, uids = [k.outline for k in items], [k.name for k in items], [k.uid for k in items]
        self.hints_slot.start(
            lambda ctx: compute.compute_mirror_hints(outlines, names, settings, ctx.progress, ctx.should_stop),
            on_result=lambda hints: self._hints_ready(hints, uids),
            on_error=lambda message: self._status(f"Mirror check: {message}"))

    def _hints_ready(self, hints, uids) -> None:
        shown = {}
        for h in hints:
            try:
                item, before = self.doc.item(uids[h.index]), self.doc.item(uids[h.index - 1])
                number, previous = self.doc.index_of(item.uid) + 1, self.doc.index_of(before.uid) + 1
            except (KeyError, IndexError):
                return                     # the keyframes changed meanwhile (then this result is stale)
            shown[item.uid] = (h, h.message(number, previous, mirrored=item.entry.extraction.mirror))
        self.doc.set_mirror_hints(shown)
        for _, message in shown.values():
            self.statusBar().showMessage(message, 12000)
            break

    def mirror_hint_messages(self) -> list[str]:
        """The mirror hints shown now, in keyframe order."""
        return [k.mirror_message for k in self.doc.keyframes if k.mirror_message]

    def _clear_morph(self):
        self.fit = None
        self.cache = None
        self.canvas.set_keyframe_outlines([])
        self.canvas.set_control_outlines([])
        self.canvas.set_frame(None)
        self.canvas.set_ghosts([], [])
        self.canvas.set_message("Add keyframe images: Ctrl+O, or drop them here" if not self.doc.keyframes
                                else "A morph needs at least two usable keyframes")
        self.timeline.ruler.set_keyframes([], [])
        self.timeline.ruler.set_frames(self.n_frames)
        self.speed_plot.set_data(None, None, [], [])
        self.keyframe_panel.set_morph_times(None)

    def _morph_failed(self, message):
        self.morph_error = message
        self.canvas.set_message("The morph could not be computed (see the status bar)")
        self._status(f"Morph: {message}")
        self.statusBar().showMessage(f"Morph: {message}", 15000)

    def _morph_ready(self, result: compute.FitResult, uids=None):
        """Install a fitted morph; ``uids`` are the keyframes it went through, in its order."""
        self.fit = result
        self.morph_error = None
        morph = result.morph
        self.canvas.set_frame_size(morph.frame_size)
        self.canvas.set_keyframe_outlines(result.keyframe_outlines)
        self.canvas.set_control_outlines(result.control_outlines)
        self.keyframe_panel.set_morph_times(morph.times, uids)
        self.speed_plot.set_data(None, None, [], [])
        self.morphApplied.emit(result)
        self._start_frames()

    def key_frame_positions(self) -> list[float]:
        """The keyframes' positions on the timeline, in (fractional) frames."""
        if self.fit is None:
            return []
        m, n = self.fit.morph, self.n_frames
        times = np.asarray(m.times, float)
        span = m.t_end - m.t_start
        if span <= 0:
            return [0.0] * len(times)
        if m.settings.loop:
            return list((times[:-1] - m.t_start) / span * n)
        return list((times - m.t_start) / span * (n - 1))

    def _start_frames(self):
        morph = self.fit.morph
        self.cache = FrameCache(morph.frame_times(self.n_frames), self.fit_slot.generation)
        self.player.set_frame_count(self.n_frames)
        self.timeline.ruler.set_frames(self.n_frames, self.cache.ready, self.cache.crossing)
        self.timeline.ruler.set_keyframes(self.key_frame_positions(), self.fit.names)
        cache, handle = self.cache, self.fit.handle
        order = cache.missing(self.player.frame)
        self._status(f"Computing {len(order)} frames…")
        self.frames_slot.start(
            lambda ctx: compute.compute_frames(handle, cache.times, order,
                                               lambda i, o, c: ctx.partial((i, o, c)),
                                               should_stop=ctx.should_stop, crossing=True),
            on_partial=lambda chunk: self._frames_arrived(cache, chunk),
            on_result=lambda n: self._frames_done(cache))
        self._show_frame(self.player.frame)

    def _frames_arrived(self, cache, chunk):
        if cache is not self.cache:
            return
        idx, outlines, crossing = chunk
        cache.put(idx, outlines, crossing)
        self.timeline.ruler.set_ready(cache.ready)
        if np.any(crossing) or self.timeline.ruler.crossing_count:
            self.timeline.ruler.set_crossing(cache.crossing)
        self._status(f"Computing frames… {int(100 * cache.fraction)} %")
        current = self.player.frame
        if self.canvas.stale or current in idx or self.canvas.drawn_outline() is None or self.canvas.show_onion:
            self._show_frame(current)

    def _frames_done(self, cache):
        if cache is not self.cache:
            return
        self.canvas.set_message("")
        self.timeline.ruler.set_crossing(cache.crossing)
        text = f"Ready: {len(cache)} frames, keyframes at t = " + ", ".join(f"{t:.3g}" for t in self.fit.morph.times)
        if cache.crossing.any():
            from shapes_core.pipeline import crossing_summary

            text += f"; {crossing_summary(cache.crossing)} (red on the timeline)"
        self._status(text)
        self.framesComplete.emit()
        self._start_speed()

    def _start_speed(self):
        """Sample the speed over the timeline's time span (for a loop: one period less the wrap, as the ruler)."""
        morph, handle = self.fit.morph, self.fit.handle
        span = (float(self.cache.times[0]), float(self.cache.times[-1]))
        ts = np.linspace(*span, self.speed_samples)
        key_times = list(np.asarray(morph.times, float)[:len(self.fit.names)])   # a loop's wrap time is left out
        names = list(self.fit.names)
        self.speed_slot.start(
            lambda ctx: compute.compute_speed(handle, ts, lambda t, v: ctx.partial((t, v)),
                                              should_stop=ctx.should_stop),
            on_partial=lambda tv: self._speed_arrived(tv, key_times, names, span),
            on_result=lambda v: self.speed_plot.flush())

    def _speed_arrived(self, tv, key_times, names, span):
        t, v = tv
        self.speed_plot.set_data(t, v, key_times, names, span)
        self.speed_plot.set_time(self.current_time())

    # ------------------------------------------------------------------------------------------ playback
    def current_time(self) -> float | None:
        """Morph time of the current frame (None without a morph)."""
        if self.cache is None or not len(self.cache):
            return None
        return float(self.cache.times[min(self.player.frame, len(self.cache) - 1)])

    def seek(self, frame: int) -> None:
        """Make ``frame`` current."""
        self.player.seek(frame)

    def step(self, delta: int) -> None:
        """One frame back or forward (pauses playback)."""
        self.player.pause()
        self.player.step(delta)

    def step_keyframe(self, direction: int) -> None:
        """Jump to the previous (-1) or next (+1) keyframe's frame."""
        positions = [int(round(p)) for p in self.key_frame_positions()]
        here = self.player.frame
        if direction > 0:
            later = [p for p in positions if p > here]
            target = min(later) if later else self.n_frames - 1
        else:
            earlier = [p for p in positions if p < here]
            target = max(earlier) if earlier else 0
        self.player.pause()
        self.seek(min(target, self.n_frames - 1))

    def toggle_play(self) -> None:
        """Play/pause."""
        self.player.toggle()

    def _loop_changed(self, on):
        self.player.loop = bool(on)

    def _show_frame(self, frame: int) -> None:
        n = self.n_frames
        self.timeline.set_position(frame, n, self.current_time())
        self.speed_plot.set_time(self.current_time())
        if self.cache is None:
            if self.fit is None and not self.fit_slot.busy:
                self.canvas.set_message("Add keyframe images: Ctrl+O, or drop them here"
                                        if not self.doc.keyframes else self.canvas.message)
            return
        outline = self.cache.get(frame)
        if outline is None:
            if self._last_outline is not None:
                self.canvas.set_frame(self._last_outline, stale=True)
            self.canvas.set_message("Computing this frame…")
        else:
            self._last_outline = outline
            self.canvas.set_frame(outline)
            if not self.fit_slot.busy:
                self.canvas.set_message("")
        if self.canvas.show_onion:
            step = max(1, n // 30)
            past = [self.cache.get(frame - step * j) for j in range(1, ONION_GHOSTS + 1)]
            future = [self.cache.get(frame + step * j) for j in range(1, ONION_GHOSTS + 1)]
            self.canvas.set_ghosts([o for o in past if o is not None], [o for o in future if o is not None])

    def set_overlay(self, key: str, on: bool) -> None:
        """Switch a canvas overlay (``onion``, ``keyframes``, ``controls``, ``correspondence``)."""
        self.canvas.set_overlays(**{key: on})
        if key == "onion":
            if on:
                self._show_frame(self.player.frame)
            else:
                self.canvas.set_ghosts([], [])
        action = self.overlay_actions[key]
        if action.isChecked() != on:
            action.setChecked(on)
        self.qsettings.setValue(f"view/{key}", bool(on))

    # ------------------------------------------------------------------------------------------ files
    def _folder(self, key: str) -> str:
        return str(self.qsettings.value(f"folders/{key}", str(Path.home())))

    def open_images(self) -> None:
        """Ask for keyframe images and add them (Ctrl+O)."""
        files = self.dialogs.open_images(self, self._folder("images"))
        if files:
            self.add_images(files)

    def maybe_save(self) -> bool:
        """Ask about unsaved changes; True when it is fine to go on (saved or discarded)."""
        if not self.doc.dirty:
            return True
        answer = self.dialogs.ask_unsaved(self)
        if answer == "save":
            return self.save()
        return answer == "discard"

    def open_project(self) -> None:
        """Ask for a project file and open it (asking first about unsaved changes)."""
        if not self.maybe_save():
            return
        name = self.dialogs.open_project(self, self._folder("project"))
        if name:
            self.open_project_file(name)

    def open_project_file(self, path) -> bool:
        """Open ``path``; a bad file is reported and the current project stays."""
        path = Path(path)
        try:
            project = load_project(path)
        except ShapeMorphError as exc:
            self.dialogs.error(self, "Cannot open project", str(exc))
            self._status(str(exc))
            return False
        for slot in self.extract_slots.values():
            slot.cancel()
        self.extract_slots.clear()
        self.refuse_on_error.clear()
        self.player.pause()
        self.player.seek(0)
        self.doc.load_project(project, path)
        self.qsettings.setValue("folders/project", str(path.parent))
        self._status(f"Opened {path.name}")
        return True

    def save(self) -> bool:
        """Save the project (Ctrl+S); asks for a file the first time. True when saved."""
        if self.doc.path is None:
            return self.save_as()
        return self.save_to(self.doc.path)

    def save_as(self) -> bool:
        """Ask for a file and save the project there."""
        start = str(self.doc.path) if self.doc.path else str(Path(self._folder("project")) / "morph.smproj")
        name = self.dialogs.save_project(self, start)
        return self.save_to(name) if name else False

    def save_to(self, path) -> bool:
        """Write the project to ``path``; errors are reported. True when saved."""
        path = Path(path)
        try:
            save_project(self.doc.to_project(), path)
        except ShapeMorphError as exc:
            self.dialogs.error(self, "Cannot save project", str(exc))
            return False
        self.doc.mark_saved(path)
        self.qsettings.setValue("folders/project", str(path.parent))
        self._status(f"Saved {path}")
        return True

    # ------------------------------------------------------------------------------------------ export
    def _stored_export(self) -> ExportSettings | None:
        raw = self.qsettings.value("export/last")
        if not raw:
            return None
        try:
            return ExportSettings.from_dict(json.loads(str(raw)))
        except (ValueError, TypeError):
            return None

    def default_export_settings(self) -> ExportSettings:
        """The export dialog's starting values: the last export's, adjusted to this project."""
        out = self.doc.output
        w, h = out.size or (self.morph.frame_size if self.morph is not None else (400, 400))
        base = self.last_export or ExportSettings(
            path=str(Path(self._folder("export")) / ((self.doc.path.stem if self.doc.path else "morph") + ".gif")))
        full = self.last_export is None or self.last_export.stop - self.last_export.start >= self.n_frames \
            or self.last_export.stop > self.n_frames
        start, stop = (0, self.n_frames) if full else (base.start, base.stop)
        return ExportSettings(format=base.format, path=base.path, start=start, stop=stop, width=int(w),
                              height=int(h), fps=out.fps, gif_loop=out.gif_loop, background=out.background,
                              fill=out.fill, outline=out.outline, ping_pong=out.ping_pong)

    def export_dialog(self) -> None:
        """Open the export dialog and export (Ctrl+E)."""
        if self.fit is None:
            self.dialogs.error(self, "Nothing to export", "Add at least two keyframes and wait for the morph.")
            return
        chosen = self.dialogs.export(self, self.default_export_settings(), self.n_frames, self.morph.frame_size)
        if chosen is not None:
            self.start_export(chosen)

    def export_again(self) -> None:
        """Export with the last export's settings, without the dialog (Ctrl+Shift+E)."""
        if self.last_export is None or not self.last_export.path:
            self.export_dialog()
            return
        if self.fit is None:
            self.dialogs.error(self, "Nothing to export", "Add at least two keyframes and wait for the morph.")
            return
        s = self.last_export
        stop = min(s.stop, self.n_frames)
        start = min(s.start, stop - 1)
        self.start_export(ExportSettings(**{**s.to_dict(), "start": start, "stop": stop}))

    def start_export(self, s: ExportSettings) -> None:
        """Export the current morph as ``s`` says, in the background, with progress and Cancel."""
        if self.fit is None or self.cache is None:
            self.dialogs.error(self, "Nothing to export", "Add at least two keyframes and wait for the morph.")
            return
        try:
            style = RenderStyle(fill=s.fill, outline=s.outline, background=s.background)
        except ShapeMorphError as exc:     # before anything is remembered: bad colours change nothing
            self.dialogs.error(self, "Cannot export", str(exc))
            return
        self._end_cancelled_export()         # a new export cancels the running one: say so, as Cancel does
        self.last_export = s
        self.qsettings.setValue("export/last", json.dumps(s.to_dict()))
        self.qsettings.setValue("folders/export", str(Path(s.path).parent))
        frame_size = tuple(self.morph.frame_size)
        self.doc.set_output(fps=float(s.fps), gif_loop=int(s.gif_loop), background=s.background, fill=s.fill,
                            outline=s.outline, ping_pong=bool(s.ping_pong),
                            size=None if (s.width, s.height) == frame_size else (s.width, s.height))
        job = compute.ExportJob(path=Path(s.path), times=self.cache.times.copy(), size=(s.width, s.height),
                                fps=float(s.fps), style=style, loop=int(s.gif_loop), ping_pong=bool(s.ping_pong),
                                frames=(s.start, s.stop))
        cached = None if self.cache.outlines is None else self.cache.outlines.copy()
        ready = self.cache.ready.copy()
        handle = self.fit.handle
        self.progress_bar.setValue(0)
        self.progress_bar.setFormat("Export %p%")
        self.progress_bar.show()
        self.cancel_button.show()
        self._status(f"Exporting {Path(s.path).name}…")
        self._export_path = Path(s.path)
        self.export_slot.start(
            lambda ctx: compute.run_export(job, handle, cached, ready, ctx.progress, ctx.should_stop),
            on_progress=lambda f: self.progress_bar.setValue(int(1000 * f)),
            on_result=self._export_done, on_error=self._export_failed)

    def _export_ended(self):
        self._export_path = None
        self.progress_bar.setValue(0)
        self.progress_bar.hide()
        self.cancel_button.hide()

    def _export_done(self, path):
        self._export_ended()
        self._status(f"Exported {path}")
        self.statusBar().showMessage(f"Exported {path}", 10000)
        self.exportFinished.emit(str(path))

    def _export_failed(self, message):
        self._export_ended()
        self._status(f"Export failed: {message}")
        self.dialogs.error(self, "Export failed", message)
        self.exportFinished.emit("")

    def cancel_export(self) -> None:
        """Stop the running export; nothing partial is left behind."""
        self._end_cancelled_export()

    def _end_cancelled_export(self) -> None:
        """Cancel the running export (if any) and end it visibly: progress hidden, message, ``exportFinished("")``.

        The slot drops the cancelled job's callbacks, so this is where its end is reported, whether the user
        pressed Cancel or started another export. ``shapes_core.export`` writes atomically: a cancelled export
        leaves no partial file.
        """
        if self._export_path is None:     # not ``export_slot.busy``: that stays on until ``finished`` arrives
            return
        name = self._export_path.name
        self.export_slot.cancel()
        self._export_ended()
        self._status(f"Export cancelled: {name}")
        self.statusBar().showMessage(f"Export cancelled: nothing was written to {name}", 8000)
        self.exportFinished.emit("")

    # ------------------------------------------------------------------------------------------ drag & drop
    def dragEnterEvent(self, event):  # noqa: D102
        if event.mimeData().hasUrls() and any(u.isLocalFile() for u in event.mimeData().urls()):
            event.acceptProposedAction()

    def dropEvent(self, event):  # noqa: D102
        paths = [Path(u.toLocalFile()) for u in event.mimeData().urls() if u.isLocalFile()]
        self.handle_dropped(paths)
        event.acceptProposedAction()

    def handle_dropped(self, paths) -> None:
        """Files dropped on the window: a project file opens, images become keyframes."""
        paths = [Path(p) for p in paths]
        projects = [p for p in paths if p.suffix.lower() in PROJECT_SUFFIXES]
        if projects:
            if self.maybe_save():
                self.open_project_file(projects[0])
            return
        images = [p for p in paths if p.is_file()]
        self.add_images(images)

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
        self.morph_timer.stop()
        for timer in self.extract_timers.values():
            timer.stop()
        self._end_cancelled_export()
        for slot in self._slots():
            slot.cancel()
        return self.pool.waitForDone(timeout_ms)

    def _slots(self) -> list[JobSlot]:
        return [self.fit_slot, self.frames_slot, self.speed_slot, self.export_slot, self.hints_slot,
                *self.extract_slots.values()]

    def running_jobs(self) -> list[str]:
        """Names of the jobs whose threads still run (cancelled ones included)."""
        return [slot.name for slot in self._slots() if slot.running]

    def closeEvent(self, event):  # noqa: D102
        if self.close_timer.isActive():           # already closing, waiting for jobs to end
            event.ignore()
            return
        if not self._closing and not self.maybe_save():
            event.ignore()
            return
        self._closing = True
        self.qsettings.setValue("window/geometry", self.saveGeometry())
        self.qsettings.setValue("window/state", self.saveState())
        self.qsettings.sync()
        if not self.shutdown(self.close_wait_ms):
            # Jobs are cooperative and stop at their next check; one still running is waited for here,
            # without holding the GUI thread, and the window closes when it has ended.
            event.ignore()
            for widget in (self.menuBar(), self.centralWidget(), *self.findChildren(QDockWidget)):
                widget.setEnabled(False)
            for action in self.findChildren(QAction):
                action.setEnabled(False)
            names = ", ".join(self.running_jobs()) or "background jobs"
            text = f"Closing: waiting for {names} to finish…"
            self._status(text)
            self.statusBar().showMessage(text)
            self.close_timer.start()
            return
        event.accept()

    def _close_when_done(self):
        if self.pool.waitForDone(0):
            self.close_timer.stop()
            self.close()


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
    window = MainWindow()
    if project is not None:
        window.open_project_file(project)
    if images:
        window.add_images(images)
    window.show()
    code = app.exec()
    window.shutdown(-1)          # should the loop end another way: no job thread runs into interpreter shutdown
    return code
