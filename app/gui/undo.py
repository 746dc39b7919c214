"""Undo and redo of every document edit, on a ``QUndoStack``.

The :class:`~app.gui.document.Document` reports each edit the user makes (adding, removing, reordering keyframes,
their times, extraction options and mirroring, the morph settings, the output options) with its name and
:class:`~app.gui.document.Snapshot` s of the document before and after it; :func:`attach_undo_stack` turns
each into a :class:`SnapshotCommand` on a ``QUndoStack``, whose undo and redo put a snapshot back
(:meth:`~app.gui.document.Document.restore`). Keyframes come back with their extracted outlines, so undoing a
deletion costs no extraction.
"""

from __future__ import annotations

from PySide6.QtGui import QUndoCommand, QUndoStack

from .document import Document, Snapshot


class SnapshotCommand(QUndoCommand):
    """One edit: undo restores the document before it, redo the document after it."""

    def __init__(self, doc: Document, label: str, before: Snapshot, after: Snapshot):
        super().__init__(label)
        self.doc, self.before, self.after = doc, before, after
        self._done = True  # the edit has happened when the command is pushed

    def redo(self) -> None:  # noqa: D102 - QUndoCommand
        if self._done:
            self._done = False  # QUndoStack.push calls redo once: the document already is "after"
            return
        self.doc.restore(self.after)

    def undo(self) -> None:  # noqa: D102 - QUndoCommand
        self.doc.restore(self.before)


def attach_undo_stack(doc: Document, parent) -> QUndoStack:
    """A ``QUndoStack`` (owned by ``parent``) that records every edit of ``doc``."""
    stack = QUndoStack(parent)
    doc.on_edit = lambda label, before, after: stack.push(SnapshotCommand(doc, label, before, after))
    return stack
