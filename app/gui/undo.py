"""Undo and redo of every document edit, on a ``QUndoStack``.

The :class:`~app.gui.document.Document` reports each edit the user makes (adding, removing, reordering keyframes,
their times, extraction options and mirroring, the morph settings, the output options) with its name and
:class:`~app.gui.document.Snapshot` s of the document before and after it; :func:`attach_undo_stack` turns
each into a :class:`SnapshotCommand` on a ``QUndoStack``, whose undo and redo put a snapshot back
(:meth:`~app.gui.document.Document.restore`). Keyframes come back with their extracted outlines, so undoing a
deletion costs no extraction.

The stack's clean state is the saved project: undoing back to it leaves the project saved (not marked
unsaved), and saving makes the current state the clean one. An image the app refuses (it cannot be used) is
forgotten by the history (:meth:`~app.gui.document.Document.remove` with ``refused``): an add of it alone is
no step at all.
"""

from __future__ import annotations

from PySide6.QtGui import QUndoCommand, QUndoStack
from shiboken6 import isValid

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
    """A ``QUndoStack`` (owned by ``parent``) that records every edit of ``doc`` (see the module docstring)."""
    stack = QUndoStack(parent)
    doc.on_edit = lambda label, before, after: stack.push(SnapshotCommand(doc, label, before, after))
    doc.on_refused = lambda item: _forget(stack, item)

    def on_clean(clean: bool) -> None:
        if clean and isValid(stack):  # (a stack being destroyed clears itself: that is no undo to the save)
            doc.mark_clean()

    def on_doc(event: str, **_data) -> None:
        if not isValid(stack):  # the document outlived its window
            unsubscribe()
        elif event == "dirty" and not doc.dirty and not stack.isClean():
            stack.setClean()  # saved (or opened): this state is the saved one

    stack.cleanChanged.connect(on_clean)
    unsubscribe = doc.subscribe(on_doc)
    return stack


def _forget(stack: QUndoStack, item) -> None:
    """Take a refused keyframe out of every step; the last step, when it only added it, goes altogether."""
    for i in range(stack.count()):
        command = stack.command(i)
        if isinstance(command, SnapshotCommand):
            command.before, command.after = command.before.without(item), command.after.without(item)
            added = len(command.after.keyframes) - len(command.before.keyframes)
            if command.text().startswith("Add ") and added > 0:
                command.setText("Add keyframe" if added == 1 else f"Add {added} keyframes")
    top = stack.command(stack.index() - 1) if stack.index() > 0 else None
    if isinstance(top, SnapshotCommand) and top.before.same_as(top.after):
        top.setObsolete(True)
        stack.undo()  # puts back what is there already, and drops the step
