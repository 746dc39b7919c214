"""Export of the session's morph: one export job at a time, progress, cancel, and the remembered settings.

Plain Python, no Qt. An :class:`ExportController` turns the export dialog's
:class:`~app.gui.export_settings.ExportSettings` into an :class:`~app.gui.compute.ExportJob`, runs
:func:`~app.gui.compute.run_export` in a job slot (a new export cancels the running one) and tells an
:class:`ExportListener` how it goes. The last settings are remembered in a QSettings-like store (the
window's QSettings), so that the dialog starts from them and "Export again" needs no dialog.
"""

from __future__ import annotations

import json
from pathlib import Path

from shapes_core.errors import ShapeMorphError
from shapes_core.project import framed_size

from . import compute
from .export_settings import ExportSettings
from .jobs import JobRunner
from .picture_fill import interior_pins, keyframe_images
from .session import Session

NOTHING_TO_EXPORT = ("Nothing to export", "Add at least two keyframes and wait for the morph.")


class ExportListener:
    """What an :class:`ExportController` tells its view; every method does nothing here."""

    def error(self, title: str, text: str) -> None:
        """An export could not start (nothing to export, bad colours)."""

    def export_started(self, path: Path) -> None:
        """An export to ``path`` started (progress 0)."""

    def export_progress(self, fraction: float) -> None:
        """The running export is ``fraction`` (0..1) done."""

    def export_finished(self, path: Path) -> None:
        """The export wrote ``path``."""

    def export_failed(self, message: str) -> None:
        """The export failed (nothing was written)."""

    def export_cancelled(self, path: Path) -> None:
        """The export to ``path`` was cancelled (nothing was written)."""


class ExportController:
    """Exports the session's current morph.

    Parameters
    ----------
    session : Session
        Whose morph and frame cache are exported; exporting also sets its output options (fps, colours,
        size ...) to the ones exported, so that a saved project renders the same.
    runner : JobRunner
        Where the export job runs.
    store : QSettings-like
        ``value(key)`` and ``setValue(key, value)``: where the last settings (``export/last``, as JSON) and
        the export folder (``folders/export``) are remembered.
    listener : ExportListener, optional

    Attributes
    ----------
    last : ExportSettings or None
        The settings of the last export started (also those remembered from an earlier run).
    slot : JobSlotLike
    """

    def __init__(self, session: Session, runner: JobRunner, store, listener: ExportListener | None = None):
        self.session = session
        self.store = store
        self.listener = listener or ExportListener()
        self.slot = runner.slot("export")
        self.last: ExportSettings | None = self._stored()
        self.target: Path | None = None  # the running export's target, None when none runs

    @property
    def can_export(self) -> bool:
        """True once there is a fitted morph."""
        return self.session.fit is not None

    @property
    def running(self) -> bool:
        """True from :meth:`start` until the export's end is reported."""
        return self.target is not None

    def _stored(self) -> ExportSettings | None:
        raw = self.store.value("export/last")
        if not raw:
            return None
        try:
            return ExportSettings.from_dict(json.loads(str(raw)))
        except (ValueError, TypeError):
            return None

    def _folder(self) -> str:
        return str(self.store.value("folders/export", str(Path.home())))

    # ------------------------------------------------------------------------------------------ settings
    def default_settings(self) -> ExportSettings:
        """The export dialog's starting values: the last export's, adjusted to this project."""
        doc, n = self.session.doc, self.session.n_frames
        out, morph, last = doc.output, self.session.morph, self.last
        w, h = out.size or framed_size(morph.frame_size if morph is not None else (400, 400), out.margin)
        base = last or ExportSettings(
            path=str(Path(self._folder()) / ((doc.path.stem if doc.path else "morph") + ".gif"))
        )
        full = last is None or last.stop - last.start >= n or last.stop > n
        start, stop = (0, n) if full else (base.start, base.stop)
        return ExportSettings.for_output(out, (w, h), format=base.format, path=base.path, start=start, stop=stop)

    def again_settings(self) -> ExportSettings | None:
        """The last export's settings with the frame range clamped to the timeline; None when there are none
        (then the dialog must ask)."""
        s = self.last
        if s is None or not s.path:
            return None
        stop = min(s.stop, self.session.n_frames)
        start = min(s.start, stop - 1)
        return ExportSettings(**{**s.to_dict(), "start": start, "stop": stop})

    # ------------------------------------------------------------------------------------------ the job
    def start(self, settings: ExportSettings) -> bool:
        """Export the current morph as ``settings`` say, in the background; False when it could not start."""
        session = self.session
        if session.fit is None or session.cache is None:
            self.listener.error(*NOTHING_TO_EXPORT)
            return False
        images = keyframe_images(session) if settings.picture else None
        if settings.picture and images is None:
            self.listener.error("Cannot export", "The keyframe images are not all read yet; try again.")
            return False
        try:
            job = compute.ExportJob.from_settings(settings, session.cache.times, images, interior_pins(session))
        except ShapeMorphError as exc:  # before anything is remembered: bad colours change nothing
            self.listener.error("Cannot export", str(exc))
            return False
        self.cancel()  # a new export cancels the running one: reported as Cancel does
        self._remember(settings)
        s = settings
        framed = framed_size(session.morph.frame_size, s.margin)
        session.set_output(**s.output_fields(), size=None if (s.width, s.height) == framed else (s.width, s.height))
        cache, handle = session.cache, session.fit.handle
        cached = None if cache.outlines is None else cache.outlines.copy()
        ready = cache.ready.copy()
        self.target = job.path
        self.listener.export_started(job.path)
        self.slot.start(
            lambda ctx: compute.run_export(job, handle, cached, ready, ctx.progress, ctx.should_stop),
            on_progress=self.listener.export_progress,
            on_result=self._done,
            on_error=self._failed,
        )
        return True

    def _remember(self, settings: ExportSettings) -> None:
        self.last = settings
        self.store.setValue("export/last", json.dumps(settings.to_dict()))
        self.store.setValue("folders/export", str(Path(settings.path).parent))

    def _done(self, path) -> None:
        self.target = None
        self.listener.export_finished(Path(path))

    def _failed(self, message: str) -> None:
        self.target = None
        self.listener.export_failed(message)

    def cancel(self) -> None:
        """Cancel the running export (if any) and report its end: ``export_cancelled``.

        The slot drops the cancelled job's callbacks, so this is where its end is reported, whether the user
        pressed Cancel or started another export. ``shapes_core.export`` writes atomically: a cancelled export
        leaves no partial file.
        """
        if self.target is None:  # not ``slot.busy``: that stays on until the job's end is delivered
            return
        target, self.target = self.target, None
        self.slot.cancel()
        self.listener.export_cancelled(target)
