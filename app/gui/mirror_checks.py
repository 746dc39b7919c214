"""The background mirror check of a session: which keyframes match the one before them clearly better
mirrored (:func:`shapes_core.mirror.mirror_hints`), shown through the document's hints.

It runs after a fit's frames and speed curve (it matters less than the frame on screen), and again only when
the outlines or the samples/elastic settings changed; the result goes to the document
(:meth:`~app.gui.document.Document.set_mirror_hints`), which drops it whenever the keyframes change. The last
check's answer is kept: when the keyframes come back to what it checked (an option edit that extracted the
same outline), its hints are shown again without a new check.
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
        # (key, hints, uids, outlines) of the last check that answered; the outlines are held so that their
        # ids in the key stay theirs
        self._answer: tuple | None = None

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
        if self._answer is not None and self._answer[0] == key:
            self._ready(self._answer[1], uids, tell=False)  # told when it was found
            return
        self.slot.start(
            lambda ctx: compute.compute_mirror_hints(outlines, names, settings, ctx.progress, ctx.should_stop),
            on_result=lambda hints: self._answered(key, hints, uids, outlines),
            on_error=lambda message: self.listener().status(f"Mirror check: {message}"),
        )

    def _answered(self, key: tuple, hints, uids: list[int], outlines: list) -> None:
        self._answer = (key, hints, uids, outlines)
        self._ready(hints, uids)

    def _ready(self, hints, uids: list[int], tell: bool = True) -> None:
        shown = {}
        for h in hints:
            try:
                item, before = self.doc.item(uids[h.index]), self.doc.item(uids[h.index - 1])
                number, previous = self.doc.index_of(item.uid) + 1, self.doc.index_of(before.uid) + 1
            except (KeyError, IndexError):
                return  # the keyframes changed meanwhile (then this result is stale)
            shown[item.uid] = (h, h.message(number, previous, mirrored=item.entry.extraction.mirror, app=True))
        self.doc.set_mirror_hints(shown)
        for _, message in list(shown.values())[:1] if tell else []:
            self.listener().notice(message, 12000)
