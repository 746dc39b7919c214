"""The editing session: the document, the background jobs its changes call for, the fitted morph and its frames.

Plain Python, no Qt. A :class:`Session` owns a :class:`~app.gui.document.Document` and decides, whenever
the document changes, which jobs must run (through a :class:`~app.gui.jobs.JobRunner`):

- a keyframe added, or its extraction options changed: extract that keyframe's outline again;
- outlines, order, settings or times changed: fit the morph again (once for a burst of changes), then compute
  the frames into a :class:`~app.gui.frame_cache.FrameCache` (the playhead's frame first, then on from
  there), then the speed curve, then check the keyframes for mirrored ones;
- the frame count changed: compute the frames of the fitted morph again.

Nothing is computed again that cannot change: a fit whose input (outlines, times, pins, settings) equals that
of the morph shown is not started (an option edit that extracts the very same outline, such as unticking
*Auto threshold* at the threshold it found, ends with the extraction).

A new request cancels the previous one of its kind, and the result of a cancelled request is never applied.
What the user should see is told to a :class:`SessionListener` (the window's is
:class:`~app.gui.session_view.SessionView`). Edits go through the session's methods (``add_keyframes``,
``set_settings`` ...), which undo commands can call; the session also follows edits made on the document
directly (by the keyframe and settings panels).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

import numpy as np

from shapes_core.project import Project, load_project, save_project

from . import compute, timeline_positions
from .alignment_memo import AlignmentMemo
from .document import Document, KeyframeItem
from .extractions import Extractions
from .frame_cache import FrameCache
from .jobs import JobRunner, JobSlotLike
from .mirror_checks import MirrorChecks

#: Delay before a fit starts, so that a burst of edits starts one fit.
MORPH_DELAY_MS = 250
#: after an extraction result (already debounced by the extraction's own delay) the fit starts almost at once
EXTRACTED_DELAY_MS = 15


class FitInput:
    """What a fit is fitted from: the keyframes as :func:`~app.gui.compute.fit_morph` takes them (outline,
    time, name, image size, hold, ease, tension, continuity, bias, pins), the settings, the morph factory and
    the keyframes' uids.

    Two are equal when a fit of one gives the fit of the other: the same values, arrays compared element by
    element (the same array object is equal at once).
    """

    def __init__(self, keyframes: list[dict], settings, factory, uids: list[int]):
        self.keyframes, self.settings, self.factory, self.uids = keyframes, settings, factory, list(uids)

    def __eq__(self, other) -> bool:
        if not isinstance(other, FitInput):
            return NotImplemented
        return (
            self.factory is other.factory
            and self.uids == other.uids
            and self.settings == other.settings
            and len(self.keyframes) == len(other.keyframes)
            and all(_same_keyframe(a, b) for a, b in zip(self.keyframes, other.keyframes))
        )

    __hash__ = None  # type: ignore[assignment]  # mutable contents, compared by value


class FitRequests:
    """What the current morph was fitted from (``fitted``) and what the last fit asked for was to be fitted
    from (``asked``): :class:`FitInput` objects, or None."""

    def __init__(self):
        self.fitted: FitInput | None = None
        self.asked: FitInput | None = None

    def unchanged(self, asked: FitInput) -> bool:
        """True when the current morph was fitted from ``asked`` and no other fit was asked for since (so that
        nothing shown is stale): fitting it again cannot change anything."""
        return self.fitted is not None and self.fitted is self.asked and self.fitted == asked


def _same_keyframe(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    for name, x in a.items():
        y = b[name]
        if x is y:
            continue
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if x is None or y is None or not np.array_equal(x, y):
                return False
        elif name == "artwork":
            if x is None or not x.same_as(y):
                return False
        elif x != y:
            return False
    return True


#: what the app says when a dragged tick makes the timing explicit
EXPLICIT_NOTICE = (
    "Timing is now explicit (it was {was}): every keyframe keeps the time it has; a hold moves the later ones "
    "later. Settings ▸ Timing goes back."
)


def _fit_keyframe(k: KeyframeItem, explicit: bool, pins: np.ndarray | None, pairs: tuple = ()) -> dict:
    """Keyframe ``k`` as :func:`~app.gui.compute.fit_morph` takes it: its outline, its time (with ``explicit``
    timing; else None), name, image size, timing (hold, ease, ease out, tension, continuity, bias), ``pins`` (its pins
    to the next keyframe of the morph, or None), its artwork and ``pairs`` (its boundary pairs to that next
    keyframe)."""
    entry = k.entry
    return dict(
        outline=k.outline,
        time=entry.time if explicit else None,
        name=k.name,
        image_size=k.image_size,
        hold=entry.hold,
        ease=entry.ease,
        ease_out=entry.ease_out,
        tension=entry.tension,
        continuity=entry.continuity,
        bias=entry.bias,
        pins=pins,
        artwork=k.artwork,
        boundary_pairs=pairs,
    )


class SessionListener:
    """What a :class:`Session` tells its view; every method does nothing here (override what you show)."""

    def status(self, text: str) -> None:
        """What the session is doing now (a status line)."""

    def notice(self, text: str, timeout_ms: int) -> None:
        """A message to show for a while (a mirror hint, a failure)."""

    def error(self, title: str, text: str) -> None:
        """Something the user must acknowledge (an image that cannot be used)."""

    def output_changed(self, fields: set) -> None:
        """Output options changed; when ``"frames"`` is among ``fields`` and a morph is fitted,
        :meth:`frames_started` follows."""

    def project_replacing(self) -> None:
        """A project file was read; the document is about to be replaced by it."""

    def fit_started(self) -> None:
        """A fit of the morph started (the morph shown is outdated until :meth:`morph_installed`)."""

    def morph_installed(self, fit: compute.FitResult, uids: list[int]) -> None:
        """A fitted morph is the current one; ``uids`` are the keyframes it went through, in its order."""

    def morph_cleared(self) -> None:
        """There is no morph (fewer than two usable keyframes)."""

    def morph_failed(self, message: str) -> None:
        """The fit failed (the last good morph stays current)."""

    def preview_frame(self, outline: np.ndarray) -> None:
        """A quick approximation of the playhead's frame after an outline edit, while the exact fit runs."""

    def frames_started(self, cache: FrameCache) -> None:
        """A new frame cache is current; its frames arrive through :meth:`frames_arrived`."""

    def frames_arrived(self, cache: FrameCache, indices: np.ndarray, crossing: np.ndarray) -> None:
        """Frames ``indices`` of ``cache`` are computed (``crossing``: which of them cross themselves)."""

    def frames_done(self, cache: FrameCache) -> None:
        """Every frame of ``cache`` is computed."""

    def speed_arrived(self, times, speed, key_times, names, span) -> None:
        """The speed curve so far: ``speed`` at ``times``, the keyframes at ``key_times`` over ``span``."""

    def speed_done(self) -> None:
        """The whole speed curve is computed."""


class Session:
    """A document being edited, with the jobs that keep its morph and frames up to date.

    Parameters
    ----------
    runner : JobRunner
        Where the jobs run (:class:`app.gui.workers.QtJobRunner` in the GUI, :class:`app.gui.jobs.SyncRunner`
        in tests).
    listener : SessionListener, optional
        Told what to show; may be set later as :attr:`listener`.
    morph_factory : callable, optional
        Passed to :func:`app.gui.compute.fit_morph` (default: :class:`shapes_core.morph.Morph`).
    document : Document, optional
        The document to edit (default a new, empty one).
    current_frame : callable () -> int, optional
        The playhead's frame: frames are computed from there on. Default 0.

    Attributes
    ----------
    doc : Document
    extractions : Extractions
        The keyframes' extraction jobs.
    fit : FitResult or None
        The current morph (the last fit that succeeded for the current keyframes).
    cache : FrameCache or None
        The current morph's frames at the output's frame count.
    morph_error : str or None
        Why the last fit failed, None after a fit that succeeded.
    speed_samples : int
        Time samples of the speed curve.
    """

    def __init__(
        self,
        runner: JobRunner,
        listener: SessionListener | None = None,
        morph_factory=None,
        document: Document | None = None,
        current_frame: Callable[[], int] | None = None,
    ):
        self.runner = runner
        self.listener = listener or SessionListener()
        self.morph_factory = morph_factory
        self.doc = document if document is not None else Document()
        self.current_frame = current_frame or (lambda: 0)
        self.fit_slot = runner.slot("morph fit")
        self.frames_slot = runner.slot("frames")
        self.speed_slot = runner.slot("speed")
        self.preview_slot = runner.slot("preview")
        self.morph_timer = runner.timer(MORPH_DELAY_MS, self.start_morph)
        self.extracted_timer = runner.timer(EXTRACTED_DELAY_MS, self.start_morph)
        self._hints_after_fit: list[KeyframeItem] = []
        self.extractions = Extractions(self.doc, runner, lambda: self.listener)
        self.mirror_checks = MirrorChecks(self.doc, runner, lambda: self.listener)
        self.hints_slot = self.mirror_checks.slot
        self.fit: compute.FitResult | None = None
        self.fit_uids: list[int] = []  # the keyframes the fitted morph went through, in its order
        self.requests = FitRequests()
        self.alignments = AlignmentMemo()  # the last fit's alignment, reused by a time edit
        self.ready_text = ""  # the status line of a finished morph
        self.cache: FrameCache | None = None
        self.morph_error: str | None = None
        self.speed_samples = compute.SPEED_SAMPLES
        #: called after the document was replaced by another project (the undo history ends there)
        self.on_replaced: Callable[[], None] | None = None
        self.doc.subscribe(self._on_doc)

    # ------------------------------------------------------------------------------------------ state
    @property
    def morph(self):
        """The current :class:`~shapes_core.morph.Morph`, or None."""
        return None if self.fit is None else self.fit.morph

    @property
    def n_frames(self) -> int:
        """Frames in the timeline (:func:`.timeline_positions.frame_count`: the output's count, or auto)."""
        return timeline_positions.frame_count(
            self.morph, self.doc.output.frames, len(self.doc.keyframes), self.doc.settings.loop
        )

    @property
    def fitting(self) -> bool:
        """True while a fit runs (its result not yet applied), its preview included."""
        return self.fit_slot.busy or self.preview_slot.busy

    @property
    def morph_scheduled(self) -> bool:
        """True while a fit waits to start (edits in quick succession start one)."""
        return self.morph_timer.active or self.extracted_timer.active

    @property
    def frames_complete(self) -> bool:
        """True when every frame of the current morph is computed and no new fit is due."""
        return (
            self.cache is not None
            and self.cache.complete
            and not self.fitting
            and not self.morph_scheduled
            and not self.frames_slot.busy
        )

    def frame_time(self, frame: int) -> float | None:
        """Morph time of ``frame`` (clamped to the timeline), None without frames."""
        if self.cache is None or not len(self.cache):
            return None
        return float(self.cache.times[min(frame, len(self.cache) - 1)])

    def key_frame_positions(self) -> list[float]:
        """The keyframes' positions on the timeline, in (fractional) frames (each keyframe is on a frame)."""
        return [] if self.fit is None else timeline_positions.keyframe_positions(self.morph, self.frame_times())

    def frame_times(self) -> np.ndarray:
        """The times of the fitted morph's frames (one on every keyframe with the default count)."""
        return timeline_positions.frame_times(self.morph, self.doc.output.frames, self.n_frames)

    def position_time(self, position: float) -> float | None:
        """The morph time at a (fractional) timeline position: the inverse of :meth:`key_frame_positions`."""
        return None if self.fit is None else timeline_positions.time_at(self.morph, self.frame_times(), position)

    def frame_at(self, time: float) -> int:
        """The frame whose time is nearest ``time`` (0 without frames)."""
        if self.cache is None or not len(self.cache):
            return 0
        return int(np.argmin(np.abs(np.asarray(self.cache.times, float) - time)))

    def move_keyframe_in_time(self, k: int, position: float) -> None:
        """Give the current morph's ``k``-th keyframe the time at timeline ``position`` (a dragged ruler tick);
        the others keep the times they have in the morph (the timing becomes explicit)."""
        t = self.position_time(position)
        if t is None or not 0 <= k < len(self.fit_uids):
            return
        assert self.fit is not None  # position_time() is None without a fitted morph
        times = dict(zip(self.fit_uids, (float(x) for x in self.fit.morph.times)))
        was = self.doc.settings.timing
        self.doc.set_time(self.fit_uids[k], round(t, 6), fill_times=times)
        if was != "explicit" and self.doc.settings.timing == "explicit":
            self.listener.notice(EXPLICIT_NOTICE.format(was=was), 8000)

    def matched_pair(self, uid_a: int, uid_b: int):
        """Keyframes ``uid_a`` and ``uid_b`` as the fitted morph samples and matches them (sample k of one to
        sample k of the other): two arrays of shape (N, 2) in image pixels, or None when the current morph
        does not go from one straight to the other."""
        chain = getattr(self.morph, "chain", None)
        uids = self.fit_uids
        if chain is None or uid_a not in uids:
            return None
        i = uids.index(uid_a)
        if i + 1 >= len(uids) or uids[i + 1] != uid_b:
            return None
        return chain.curves[i], chain.curves[i + 1]

    def mirror_hint_messages(self) -> list[str]:
        """The mirror hints shown now, in keyframe order."""
        return [k.mirror_message for k in self.doc.keyframes if k.mirror_message]

    def jobs(self) -> list[JobSlotLike]:
        """Every slot of the session."""
        slots = [self.fit_slot, self.preview_slot, self.frames_slot, self.speed_slot, self.hints_slot]
        return [*slots, *self.extractions.slots.values()]

    def cancel_all(self) -> None:
        """Stop the timers and cancel every job (for shutdown); nothing is applied afterwards."""
        self.morph_timer.stop()
        self.extractions.cancel_all()
        for slot in self.jobs():
            slot.cancel()

    # ------------------------------------------------------------------------------------------ edits
    def add_keyframes(self, paths: Iterable, index: int | None = None) -> list[KeyframeItem]:
        """Add one keyframe per image (at ``index``, default after the others); they are extracted next.

        An image that cannot be used is removed again, with an :meth:`SessionListener.error`.
        """
        new = self.doc.add_images([Path(p) for p in paths], index)
        self.extractions.refuse_on_error(new)
        return new

    def remove_keyframe(self, uid: int) -> None:
        """Remove keyframe ``uid``."""
        self.doc.remove(uid)

    def move_keyframe(self, uid: int, index: int) -> None:
        """Move keyframe ``uid`` to position ``index`` in morph order."""
        self.doc.move(uid, index)

    def reorder_keyframes(self, uids: list[int]) -> None:
        """Put the keyframes in the order of ``uids``."""
        self.doc.reorder(uids)

    def set_extraction(self, uid: int, **changes) -> None:
        """Change keyframe ``uid``'s extraction options; it is extracted again (after a short delay)."""
        self.doc.set_extraction(uid, **changes)

    def set_time(self, uid: int, time: float, fill_times: Mapping[int, float] | None = None) -> None:
        """Give keyframe ``uid`` an explicit time (see :meth:`Document.set_time`)."""
        self.doc.set_time(uid, time, fill_times)

    def set_settings(self, **changes) -> None:
        """Change the morph settings (validated; raises the settings' error when invalid)."""
        self.doc.set_settings(**changes)

    def set_output(self, **changes) -> None:
        """Change the output options (validated; raises their error when invalid)."""
        self.doc.set_output(**changes)

    # ------------------------------------------------------------------------------------------ files
    def open_project(self, path) -> None:
        """Replace the document by the project file ``path`` (then clean, its keyframes extracted next).

        Raises
        ------
        ShapeMorphError
            When the file cannot be read or is not a valid project; the document is then unchanged.
        """
        path = Path(path)
        project = load_project(path)
        self._replace(project, path)

    def new_project(self) -> None:
        """Start an empty, clean, untitled project (File ▸ New)."""
        self._replace(Project(), None)

    def _replace(self, project: Project, path: Path | None) -> None:
        self.extractions.forget()
        self.listener.project_replacing()
        self.doc.replace_with_project(project, path)
        if self.on_replaced is not None:
            self.on_replaced()  # a new document: the undo history of the old one is gone

    def save_project(self, path=None) -> Path:
        """Write the project to ``path`` (default: where it was opened or last saved); the document is then
        clean. Returns the path written.

        Raises
        ------
        ShapeMorphError
            When the file cannot be written (the document stays dirty).
        ValueError
            Without ``path`` for a project never saved.
        """
        if path is None and self.doc.path is None:
            raise ValueError("save_project needs a path: the project was never saved")
        path = Path(path) if path is not None else self.doc.path
        save_project(self.doc.to_project(), path)
        self.doc.mark_saved(path)
        return path

    # ------------------------------------------------------------------------------------------ document events
    def _on_doc(self, event, **data):
        if event == "keyframes":
            self.extractions.sync()
            self.schedule_morph()
            self.mirror_checks.drop()
        elif event == "keyframe":
            self.mirror_checks.drop()
            self.extractions.schedule(data["uid"])
        elif event == "extracted":
            self.mirror_checks.drop()
            self.schedule_morph(soon=not self.morph_timer.active)
        elif event in ("settings", "time", "pins"):
            self.schedule_morph()
        elif event == "output":
            fields = data.get("fields", set())
            self.listener.output_changed(fields)
            if "frames" in fields and self.fit is not None:
                self._start_frames()

    # ------------------------------------------------------------------------------------------ morph
    def schedule_morph(self, soon: bool = False) -> None:
        """Fit the morph again shortly (changes in quick succession start one fit); ``soon``: after
        :data:`EXTRACTED_DELAY_MS` instead of :data:`MORPH_DELAY_MS` (a new outline, already debounced).

        A fit in progress is cancelled now: its input is outdated, so its result must not be applied.
        """
        self.fit_slot.cancel()
        self.preview_slot.cancel()
        (self.extracted_timer if soon else self.morph_timer).start()

    def start_morph(self) -> None:
        """Fit the morph now (cancelling the fit, frames and speed in progress); waits for extractions.

        After an outline edit a quick preview of the playhead's frame comes first (:meth:`_start_preview`), then
        the exact fit; the mirror check after the frames and speed curve (it matters less than the frame on
        screen). Nothing starts when the current morph was fitted from this very input.
        """
        self.morph_timer.stop()
        self.extracted_timer.stop()
        if self.doc.pending():
            self.listener.status("Extracting outlines…")
            return
        items = self.doc.morph_items()
        if len(items) < 2:
            self.frames_slot.cancel()
            self.speed_slot.cancel()
            self.fit_slot.cancel()
            self.fit = self.cache = None
            self.requests = FitRequests()
            self.listener.morph_cleared()
            bad = len(self.doc.keyframes) - len(items)
            self.listener.status(
                "Add at least two keyframe images (Ctrl+O, or drop them on the window)"
                + (f"; {bad} keyframe(s) could not be used" if bad else "")
            )
            return
        self._hints_after_fit = items
        explicit = self.doc.settings.timing == "explicit"
        keyframes = []
        for k, nxt in zip(items, [*items[1:], None]):
            to_next = nxt is not None and self.doc.next_item(k.uid) is nxt  # pins and pairs are to the next one
            pinned = k.entry.pin_array() if to_next else None
            keyframes.append(_fit_keyframe(k, explicit, pinned, k.entry.boundary_pairs if to_next else ()))
        settings, factory, uids = self.doc.settings, self.morph_factory, [k.uid for k in items]
        asked = FitInput(keyframes, settings, factory, uids)
        if self.fit is not None and self.requests.unchanged(asked):
            self._kept(items)
            return
        self.requests.asked = asked
        self.frames_slot.cancel()
        self.speed_slot.cancel()
        outlines = [k.outline for k in items]
        pins = [kf["pins"] for kf in keyframes]
        alignment = self.alignments.reusable(outlines, settings, pins)
        prefix = self.alignments.prefix(outlines, settings, pins) if alignment is None and factory is None else None
        if prefix is not None:
            alignment = compute.ChainReuse(prefix[0], prefix[1])

        def start_exact():
            self.fit_slot.start(
                lambda ctx: compute.fit_morph(keyframes, settings, ctx.progress, ctx.should_stop, factory, alignment),
                on_result=lambda r: self._morph_ready(r, uids, pins, asked),
                on_error=self._morph_failed,
            )

        self.listener.fit_started()
        self.listener.status(f"Fitting the morph through {len(items)} keyframes…")
        self.preview_slot.cancel()
        if prefix is not None and prefix[2] and self.fit is not None:
            self._start_preview(keyframes, settings, prefix, start_exact)
        else:
            start_exact()

    def _kept(self, items: list[KeyframeItem]) -> None:
        """The morph stays: its jobs go on, or are done (the hints the edit dropped come back from the check)."""
        self._hints_after_fit = items
        if self.cache is not None and self.cache.complete and not self.speed_slot.busy:
            self.listener.status(self.ready_text)
            self.mirror_checks.start(items)

    def _start_preview(self, keyframes, settings, prefix, then: Callable[[], None]) -> None:
        """Only outline ``prefix[1]`` is new since the last fit: compute a quick approximation of the
        playhead's frame (:func:`app.gui.compute.preview_frame`), show it, then call ``then`` (the exact fit)."""
        frame, frames = self.current_frame(), self.doc.output.frames
        quick = compute.ChainReuse(prefix[0], prefix[1], quick=True)

        def shown(outline):
            self.listener.preview_frame(outline)
            then()

        self.preview_slot.start(
            lambda ctx: compute.preview_frame(keyframes, settings, quick, frame, frames, ctx.should_stop),
            on_result=shown,
            on_error=lambda message: then(),  # the exact fit reports any problem
        )

    def _morph_failed(self, message: str) -> None:
        self.mirror_checks.start(self._hints_after_fit)
        self.morph_error = message
        self.listener.morph_failed(message)
        self.listener.status(f"Morph: {message}")
        self.listener.notice(f"Morph: {message}", 15000)

    def _morph_ready(self, result: compute.FitResult, uids: list[int], pins: list, asked: FitInput) -> None:
        self.fit, self.fit_uids, self.requests.fitted = result, list(uids), asked
        chain = getattr(result.morph, "chain", None)
        if chain is not None:
            items = {k.uid: k for k in self.doc.keyframes}
            if all(u in items for u in uids):
                self.alignments.remember([items[u].outline for u in uids], result.morph.settings, pins, chain)
        self.morph_error = None
        self.listener.morph_installed(result, uids)
        self._start_frames()

    # ------------------------------------------------------------------------------------------ frames
    def _start_frames(self) -> None:
        cache = self.cache = FrameCache(self.frame_times(), self.fit_slot.generation)
        self.listener.frames_started(cache)
        assert self.fit is not None  # frames are only computed for a fitted morph
        handle = self.fit.handle
        order = cache.missing(self.current_frame())
        self.listener.status(f"Computing {len(order)} frames…")
        self.frames_slot.start(
            lambda ctx: compute.compute_frames(
                handle,
                cache.times,
                order,
                lambda i, o, c: ctx.partial((i, o, c)),
                should_stop=ctx.should_stop,
                crossing=True,
                first=1,  # the playhead's frame alone first: it is on the screen
            ),
            on_partial=lambda chunk: self._frames_arrived(cache, chunk),
            on_result=lambda n: self._frames_done(cache),
        )

    def _frames_arrived(self, cache: FrameCache, chunk) -> None:
        if cache is not self.cache:
            return
        idx, outlines, crossing = chunk
        cache.put(idx, outlines, crossing)
        self.listener.frames_arrived(cache, idx, crossing)
        self.listener.status(f"Computing frames… {int(100 * cache.fraction)} %")

    def _frames_done(self, cache: FrameCache) -> None:
        if cache is not self.cache:
            return
        assert self.fit is not None  # the current cache holds frames of the current fit
        text = f"Ready: {len(cache)} frames, keyframes at t = " + ", ".join(f"{t:.3g}" for t in self.fit.morph.times)
        if cache.crossing.any():
            from shapes_core.pipeline import crossing_summary

            text += f"; {crossing_summary(cache.crossing)} (red on the timeline)"
        # the morph's per-segment report: what folds, what the fit did about it, and why
        noted = [r.message for r in self.fit.morph.segment_report if r.folds or r.tempered]
        if noted:
            text += "; segment " + "; segment ".join(noted)
        self.ready_text = text
        self.listener.status(text + "; the speed plot is still filling")
        self.listener.frames_done(cache)
        self._start_speed()

    def _speed_done(self) -> None:
        self.listener.status(self.ready_text)
        self.listener.speed_done()

    def _start_speed(self) -> None:
        """Sample the speed over the timeline's time span (for a loop: one period less the wrap, as the ruler)."""
        assert self.fit is not None and self.cache is not None  # started when the fit's frames are all done
        morph, handle = self.fit.morph, self.fit.handle
        span = (float(self.cache.times[0]), float(self.cache.times[-1]))
        ts = np.linspace(*span, self.speed_samples)
        key_times = list(np.asarray(morph.times, float)[: len(self.fit.names)])  # a loop's wrap time is left out
        names = list(self.fit.names)
        self.speed_slot.start(
            lambda ctx: compute.compute_speed(
                handle, ts, lambda t, v: ctx.partial((t, v)), should_stop=ctx.should_stop
            ),
            on_partial=lambda tv: self.listener.speed_arrived(tv[0], tv[1], key_times, names, span),
            on_result=lambda v: self._speed_done(),
            on_finished=lambda: self.mirror_checks.start(self._hints_after_fit),  # it waited for the frames
        )
