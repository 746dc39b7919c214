"""Keeping every keyframe's outline extracted: one job slot per keyframe, re-extraction after option edits.

Plain Python, no Qt; part of a :class:`~app.gui.session.Session`. A new keyframe is extracted at once; an
edit of its extraction options extracts it again after a short delay (a slider being dragged starts one
job), cancelling the running extraction. The result goes to the document
(:meth:`~app.gui.document.Document.set_extraction_result`, or ``set_extraction_error``); an outline equal to
the one the keyframe has keeps that very array, so that what was computed from it (the alignment, the fit,
the mirror check) is seen to be up to date and is not computed again. An image added
just now that cannot be used at all is removed again and reported, so that adding a broken file changes
nothing; a keyframe that fails after an option edit stays, marked as failing.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import numpy as np

from . import compute
from .document import Document, KeyframeItem
from .jobs import JobRunner, JobSlotLike, TimerLike

if TYPE_CHECKING:
    from .session import SessionListener  # session.py imports this module

#: Delay before a keyframe is extracted again after an option change.
EXTRACT_DELAY_MS = 50


class Extractions:
    """The extraction jobs of a document's keyframes.

    Parameters
    ----------
    doc : Document
    runner : JobRunner
    listener : callable () -> SessionListener
        The session's current listener (told ``status``, ``notice`` and ``error``).
    """

    def __init__(self, doc: Document, runner: JobRunner, listener: Callable[[], SessionListener]):
        self.doc, self.runner, self._listener = doc, runner, listener
        self.slots: dict[int, JobSlotLike] = {}
        self.timers: dict[int, TimerLike] = {}
        self._refuse_on_error: set[int] = set()  # added keyframes not yet extracted: removed if they fail

    def refuse_on_error(self, items: Iterable[KeyframeItem]) -> None:
        """Remove these (new) keyframes again, with an error message, should their first extraction fail."""
        self._refuse_on_error.update(k.uid for k in items)

    def sync(self) -> None:
        """The keyframes changed: cancel the extractions of removed ones and start those of new ones."""
        alive = {k.uid for k in self.doc.keyframes}
        for uid in list(self.slots):
            if uid not in alive:
                self.slots.pop(uid).cancel()
        for k in self.doc.keyframes:
            slot = self.slots.get(k.uid)
            if k.status == "pending" and not (slot is not None and slot.busy):
                self.start(k.uid)

    def schedule(self, uid: int) -> None:
        """Extract keyframe ``uid`` again shortly (its options changed)."""
        timer = self.timers.get(uid)
        if timer is None:
            timer = self.timers[uid] = self.runner.timer(EXTRACT_DELAY_MS, functools.partial(self.start, uid))
        timer.start()

    def start(self, uid: int) -> None:
        """Extract keyframe ``uid`` now (cancelling its running extraction); nothing when it was removed."""
        try:
            item = self.doc.item(uid)
        except KeyError:
            return
        slot = self.slots.get(uid)
        if slot is None:
            slot = self.slots[uid] = self.runner.slot(f"extract {item.name}")
        path, options, image, flipped = item.entry.image, item.entry.extraction, item.image, item.image_mirrored
        slot.start(
            lambda ctx: compute.extract_keyframe(path, options, image, ctx.should_stop, flipped),
            on_result=lambda r, uid=uid: self._extracted(uid, r),
            on_error=lambda msg, uid=uid: self._failed(uid, msg),
        )
        self._listener().status(f"Extracting the outline of {item.name}…")

    def cancel_all(self) -> None:
        """Stop every timer and cancel every extraction (the slots stay, for :meth:`sync`)."""
        for timer in self.timers.values():
            timer.stop()
        for slot in self.slots.values():
            slot.cancel()

    def forget(self) -> None:
        """Cancel every extraction and forget the keyframes (the document is being replaced)."""
        for slot in self.slots.values():
            slot.cancel()
        self.slots.clear()
        self._refuse_on_error.clear()

    def _extracted(self, uid: int, result: compute.Extraction) -> None:
        if uid not in {k.uid for k in self.doc.keyframes}:
            return
        self._refuse_on_error.discard(uid)
        item = self.doc.item(uid)
        outline, traced = result.outline, (item.traced[0] if item.traced is not None else None)
        if traced is not None and item.image_mirrored == result.mirrored and np.array_equal(traced, outline):
            outline = traced  # the same outline (e.g. a manual threshold at the level "auto" found)
        self.doc.set_extraction_result(uid, outline, result.info, result.image, result.mirrored, result.artwork)

    def _failed(self, uid: int, message: str) -> None:
        try:
            item = self.doc.item(uid)
        except KeyError:
            return
        listener = self._listener()
        if uid in self._refuse_on_error and item.image is None:
            self._refuse_on_error.discard(uid)
            self.doc.remove(uid, refused=True)
            text = f"{item.entry.image.name} was not added: {message}"
            listener.status(text)
            listener.notice(text, 15000)
            listener.error("Cannot use this image", text)
        else:
            self.doc.set_extraction_error(uid, message)
            listener.status(f"{item.name}: {message}")
