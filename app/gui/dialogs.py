"""The main window's modal questions (file dialogs, unsaved changes, errors, export) in one replaceable object.

Tests substitute a scripted :class:`Dialogs` so that nothing blocks.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import QFileDialog, QMessageBox

from .export_dialog import ExportDialog
from .export_settings import ExportSettings

IMAGE_FILTER = "Images and SVG drawings (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.gif *.webp *.svg);;All files (*)"
PROJECT_FILTER = "shapemorph project (*.smproj *.json);;All files (*)"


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
        box = QMessageBox(
            QMessageBox.Icon.Question, "Unsaved changes", "The project has unsaved changes. Save them?", parent=parent
        )
        box.setStandardButtons(
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel
        )
        box.setDefaultButton(QMessageBox.StandardButton.Save)
        answer = box.exec()
        return {QMessageBox.StandardButton.Save: "save", QMessageBox.StandardButton.Discard: "discard"}.get(
            QMessageBox.StandardButton(answer), "cancel"
        )

    def ask_overwrite(self, parent, path: str) -> bool:
        """Whether an existing export target may be replaced."""
        answer = QMessageBox.question(
            parent,
            "Replace the existing file?",
            f"{path} already exists. Replace it? (It is replaced only once the new export is complete.)",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.No,
        )
        return answer == QMessageBox.StandardButton.Yes

    def show_text(self, parent, title: str, text: str) -> None:
        """Show some information (the keyboard shortcuts, About)."""
        QMessageBox.information(parent, title, text)

    def ask_restore(self, parent, text: str) -> bool:
        """Whether to restore the unsaved project a crash left behind (:mod:`.recovery`); ``text`` says which."""
        answer = QMessageBox.question(
            parent,
            "Restore unsaved changes?",
            text,
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.Yes,
        )
        return answer == QMessageBox.StandardButton.Yes

    def error(self, parent, title: str, text: str) -> None:
        """Tell the user something went wrong (and what to do about it)."""
        QMessageBox.warning(parent, title, text)

    def export(self, parent, settings: ExportSettings, n_frames: int, frame_size) -> ExportSettings | None:
        """Run the export dialog; the chosen settings, or None when cancelled."""
        dialog = ExportDialog(settings, n_frames, frame_size, parent)
        return dialog.export_settings() if dialog.exec() == ExportDialog.DialogCode.Accepted else None
