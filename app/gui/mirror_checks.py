"""The background mirror check of a session: which keyframes match the one before them clearly better
mirrored (:func:`shapes_core.mirror.mirror_hints`), shown through the document's hints.

It runs after a fit (it matters less than the frame on screen), and again only when the outlines or the
samples/elastic settings changed; the result goes to the document
(:meth:`~app.gui.document.Document.set_mirror_hints`), which drops it whenever the keyframes change.
"""

from __future__ import annotations

from collections.abc import Callable

from . import compute
from .document import Document, KeyframeItem
from .jobs import JobRunner


class MirrorChecks:
    """The mirror-check job of a session over ``doc``; ``listener()`` gives the session's listener."""

    def __init__(self, doc: Document, runner: JobRunner, listener: Callable):
        self.doc, self.listener = doc, listener
        self.slot = runner.slot("mirror check")
        self._key: tuple | None = None  # what the current hints were computed from

    def drop(self) -> None:
        """The keyframes changed: the running check is outdated (the document dropped the hints)."""
        self.slot.cancel()
        self._key = None

    def start(self, items: list[KeyframeItem]) -> None:
        """Check ``items`` (two or more, in morph order) unless they were checked already."""
        if len(items) < 2:
            return
        settings = self.doc.settings
        key = (tuple((k.uid, id(k.outline)) for k in items), settings.n_samples, settings.elastic)
        if key == self._key:
            return
        self._key = key
        outlines, names, uids = [k.outline for k in items], [k.name for k in items], [k.uid for k in items]
        self.slot.start(
            lambda ctx: compute.compute_mirror_hints(outlines, names, settings, ctx.progress, ctx.should_stop),
            on_result=lambda hints: self._ready(hints, uids),
            on_error=lambda message: self.listener().status(f"Mirror check: {message}"),
        )

    def _ready(self, hints, uids: list[int]) -> None:
        shown = {}
        for h in hints:
            try:
                item, before = self.doc.item(uids[h.index]), self.doc.item(uids[h.index - 1])
                number, previous = self.doc.index_of(item.uid) + 1, self.doc.index_of(before.uid) + 1
            except (KeyError, IndexError):
                return  # the keyframes changed meanwhile (then this result is stale)
            shown[item.uid] = (h, h.message(number, previous, mirrored=item.entry.extraction.mirror))
        self.doc.set_mirror_hints(shown)
        for _, message in list(shown.values())[:1]:
            self.listener().notice(message, 12000)
