"""The running export in the status bar: a progress bar, a Cancel button and the messages of its end."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtWidgets import QProgressBar, QPushButton

from .export_controller import ExportListener


class ExportProgress(ExportListener):
    """Shows an :class:`~app.gui.export_controller.ExportController`'s export; hidden while none runs.

    Parameters
    ----------
    status, notice, error : callable
        ``status(text)``, ``notice(text, timeout_ms)``, ``error(title, text)``: the window's status line,
        transient status-bar messages and message boxes.
    finished : callable
        ``finished(path)`` when an export ended: the path written, ``""`` when it failed or was cancelled.

    Attributes
    ----------
    bar : QProgressBar
    cancel_button : QPushButton
        Both for the window's status bar; the window connects the button to the controller's cancel.
    """

    def __init__(
        self,
        *,
        status: Callable[[str], None],
        notice: Callable[[str, int], None],
        error: Callable[[str, str], None],
        finished: Callable[[str], None],
    ):
        self._status, self._notice, self._error, self._finished = status, notice, error, finished
        self.bar = QProgressBar()
        self.bar.setMaximumWidth(220)
        self.bar.setRange(0, 1000)
        self.bar.setTextVisible(True)
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.setToolTip("Stop the export (nothing partial is left behind)")
        self.bar.hide()
        self.cancel_button.hide()

    def error(self, title, text):  # noqa: D102 - ExportListener
        self._error(title, text)

    def export_started(self, path):  # noqa: D102 - ExportListener
        self.bar.setValue(0)
        self.bar.setFormat("Export %p%")
        self.bar.show()
        self.cancel_button.show()
        self._status(f"Exporting {path.name}…")

    def export_progress(self, fraction):  # noqa: D102 - ExportListener
        self.bar.setValue(int(1000 * fraction))

    def _ended(self):
        self.bar.setValue(0)
        self.bar.hide()
        self.cancel_button.hide()

    def export_finished(self, path):  # noqa: D102 - ExportListener
        self._ended()
        self._status(f"Exported {path}")
        self._notice(f"Exported {path}", 10000)
        self._finished(str(path))

    def export_failed(self, message):  # noqa: D102 - ExportListener
        self._ended()
        self._status(f"Export failed: {message}")
        self._error("Export failed", message)
        self._finished("")

    def export_cancelled(self, path):  # noqa: D102 - ExportListener
        self._ended()
        self._status(f"Export cancelled: {path.name}")
        self._notice(f"Export cancelled: nothing was written to {path.name}", 8000)
        self._finished("")
