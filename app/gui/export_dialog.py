"""The export dialog: format, frame range, size (pixels or scale), fps with the resulting duration, GIF
loop count, background colour or transparent, fill and outline colours, ping-pong.

The dialog only decides (:meth:`ExportDialog.export_settings`); the window runs the export in a worker
with progress and Cancel.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSignalBlocker
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QCheckBox,
    QColorDialog,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QSpinBox,
    QVBoxLayout,
)

from shapes_core.export.compat import FPS, conflicts
from shapes_core.project import IMAGE_FILL, framed_size

from .export_settings import FORMAT_BY_KEY, ExportSettings, format_label, path_for_format
from .option_ranges import set_range


class ColourButton(QPushButton):
    """A button showing a colour; clicking opens a colour picker (injectable for tests)."""

    def __init__(self, colour: str, parent=None):
        super().__init__(parent)
        self.setFixedWidth(110)
        self.pick = lambda current: QColorDialog.getColor(QColor(current), self, "Choose a colour")
        self.clicked.connect(self._choose)
        self.set_colour(colour)

    def colour(self) -> str:
        """``'#rrggbb'``."""
        return self._colour

    def set_colour(self, colour: str) -> None:
        """Show ``colour``."""
        self._colour = QColor(colour).name()
        text = "black" if QColor(self._colour).lightness() > 140 else "white"
        self.setText(self._colour)
        faded = QColor(self._colour)
        faded.setAlpha(70)
        self.setStyleSheet(
            f"QPushButton {{ background-color: {self._colour}; color: {text}; }} "
            f"QPushButton:disabled {{ background-color: {faded.name(QColor.NameFormat.HexArgb)}; "
            "color: #888888; }"
        )

    def _choose(self):
        chosen = self.pick(self._colour)
        if chosen is not None and chosen.isValid():
            self.set_colour(chosen.name())


class ExportDialog(QDialog):
    """Decide an export.

    Parameters
    ----------
    settings : ExportSettings
        Initial values (the last export's, adjusted to the current morph by the window).
    n_frames : int
        Frames in the timeline (the range's upper bound).
    frame_size : tuple of int
        The morph's frame size, for the scale field (100 %: this size grown by the margin).
    """

    def __init__(self, settings: ExportSettings, n_frames: int, frame_size, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Export morph")
        self.n_frames = max(1, int(n_frames))
        self.frame_size = (max(1, int(frame_size[0])), max(1, int(frame_size[1])))
        self.browse = self._browse_dialog  # injectable: () -> str | None
        self._build()
        self.set_export_settings(settings)

    # ------------------------------------------------------------------------------------------ layout
    def _build(self):
        layout = QVBoxLayout(self)
        form = QFormLayout()
        layout.addLayout(form)
        self.format_combo = QComboBox()
        for f in FORMAT_BY_KEY.values():
            self.format_combo.addItem(format_label(f), f.key)
        self.format_combo.currentIndexChanged.connect(self._format_changed)
        form.addRow("Format", self.format_combo)

        path_row = QHBoxLayout()
        self.path_edit = QLineEdit()
        self.path_edit.setPlaceholderText("file to write (a folder for a PNG sequence)")
        self.path_edit.textChanged.connect(self._update_state)
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        path_row.addWidget(self.path_edit, 1)
        path_row.addWidget(browse)
        form.addRow("Save to", path_row)

        range_row = QHBoxLayout()
        self.start_spin = QSpinBox()
        self.stop_spin = QSpinBox()
        for s in (self.start_spin, self.stop_spin):
            s.setRange(1, self.n_frames)
            s.valueChanged.connect(self._update_state)
        whole = QPushButton("All")

        def select_all_frames() -> None:
            self.start_spin.setValue(1)
            self.stop_spin.setValue(self.n_frames)

        whole.clicked.connect(select_all_frames)
        range_row.addWidget(QLabel("from"))
        range_row.addWidget(self.start_spin)
        range_row.addWidget(QLabel("to"))
        range_row.addWidget(self.stop_spin)
        range_row.addWidget(QLabel(f"of {self.n_frames}"))
        range_row.addWidget(whole)
        range_row.addStretch(1)
        form.addRow("Frames", range_row)

        size_row = QHBoxLayout()
        self.width_spin = QSpinBox()
        self.height_spin = QSpinBox()
        set_range(self.width_spin, "width")
        set_range(self.height_spin, "height")
        for s in (self.width_spin, self.height_spin):
            s.setSuffix(" px")
        self.scale_spin = QDoubleSpinBox()
        self.scale_spin.setRange(1, 2000)
        self.scale_spin.setSuffix(" %")
        self.scale_spin.setDecimals(0)
        self.keep_aspect = QCheckBox("keep aspect")
        self.keep_aspect.setChecked(True)
        self.width_spin.valueChanged.connect(lambda v: self._size_changed("w"))
        self.height_spin.valueChanged.connect(lambda v: self._size_changed("h"))
        self.scale_spin.valueChanged.connect(lambda v: self._size_changed("scale"))
        size_row.addWidget(self.width_spin)
        size_row.addWidget(QLabel("×"))
        size_row.addWidget(self.height_spin)
        size_row.addWidget(QLabel("scale"))
        size_row.addWidget(self.scale_spin)
        size_row.addWidget(self.keep_aspect)
        size_row.addStretch(1)
        form.addRow("Size", size_row)
        self.margin_spin = QSpinBox()
        set_range(self.margin_spin, "margin")
        self.margin_spin.setSuffix(" px")
        self.margin_spin.setToolTip(
            "Room added around the frame on every side, for in-between frames that reach outside it "
            "(the scale keeps its value; the size grows)"
        )
        self.margin_spin.setMaximumWidth(160)
        self.margin_spin.valueChanged.connect(lambda v: self._size_changed("scale"))
        form.addRow("Margin", self.margin_spin)

        fps_row = QHBoxLayout()
        self.fps_spin = QDoubleSpinBox()
        self.fps_spin.setDecimals(1)
        set_range(self.fps_spin, "fps")
        self.fps_spin.setSuffix(" fps")
        self.fps_spin.valueChanged.connect(self._update_state)
        self.duration_label = QLabel()
        fps_row.addWidget(self.fps_spin)
        fps_row.addWidget(self.duration_label, 1)
        form.addRow("Speed", fps_row)

        self.loop_spin = QSpinBox()
        set_range(self.loop_spin, "gif_loop")
        self.loop_spin.setSpecialValueText("0 (forever)")
        self.loop_spin.setToolTip("How many times the animation plays; 0 = forever")
        self.loop_spin.setMaximumWidth(160)
        form.addRow("Plays", self.loop_spin)
        self.quality_spin = QSpinBox()
        set_range(self.quality_spin, "quality")
        self.quality_spin.setToolTip("Video quality (MP4, WebM): higher is sharper and larger; 70 is the default")
        self.quality_spin.setMaximumWidth(160)
        form.addRow("Quality", self.quality_spin)
        self.ping_pong = QCheckBox("Ping-pong (forward, then backward) baked in")
        self.ping_pong.toggled.connect(self._update_state)
        form.addRow(self.ping_pong)

        bg_row = QHBoxLayout()
        self.background_button = ColourButton("#ffffff")
        self.transparent = QCheckBox("Transparent")
        self.transparent.toggled.connect(self._update_state)
        bg_row.addWidget(self.background_button)
        bg_row.addWidget(self.transparent)
        bg_row.addStretch(1)
        form.addRow("Background", bg_row)
        self.fill_kind = QComboBox()
        self.fill_kind.addItem("Colour", "colour")
        self.fill_kind.addItem("Image", IMAGE_FILL)
        self.fill_kind.setToolTip(
            "Image: every frame shows the keyframes' pictures, warped along the outlines' correspondence "
            "and blended (raster formats)"
        )
        self.fill_kind.currentIndexChanged.connect(self._update_state)
        self.fill_button = ColourButton("#1f4e9c")
        fill_row = QHBoxLayout()
        fill_row.addWidget(self.fill_kind)
        fill_row.addWidget(self.fill_button)
        fill_row.addStretch(1)
        form.addRow("Fill", fill_row)
        outline_row = QHBoxLayout()
        self.outline_check = QCheckBox("Outline")
        self.outline_check.toggled.connect(self._update_state)
        self.outline_button = ColourButton("#000000")
        outline_row.addWidget(self.outline_check)
        outline_row.addWidget(self.outline_button)
        outline_row.addStretch(1)
        form.addRow("Stroke", outline_row)

        self.note = QLabel()
        self.note.setWordWrap(True)
        self.note.setStyleSheet("color: #806000")
        layout.addWidget(self.note)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Cancel)
        self.export_button = self.buttons.addButton("Export", QDialogButtonBox.ButtonRole.AcceptRole)
        self.export_button.setDefault(True)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        layout.addWidget(self.buttons)

    # ------------------------------------------------------------------------------------------ values
    def set_export_settings(self, s: ExportSettings) -> None:
        """Fill the fields from ``s`` (the range is clamped to the timeline)."""
        self.format_combo.setCurrentIndex(max(0, self.format_combo.findData(s.format)))
        self.path_edit.setText(s.path)
        start = min(max(0, s.start), self.n_frames - 1)
        stop = min(max(start + 1, s.stop), self.n_frames)
        self.start_spin.setValue(start + 1)
        self.stop_spin.setValue(stop)
        with QSignalBlocker(self.width_spin), QSignalBlocker(self.height_spin), QSignalBlocker(self.margin_spin):
            self.margin_spin.setValue(s.margin)
            self.width_spin.setValue(s.width)
            self.height_spin.setValue(s.height)
        self._size_changed("w", keep=False)
        self.fps_spin.setValue(s.fps)
        self.loop_spin.setValue(s.gif_loop)
        self.quality_spin.setValue(s.quality)
        self.ping_pong.setChecked(s.ping_pong)
        self.transparent.setChecked(s.background is None)
        if s.background:
            self.background_button.set_colour(s.background)
        picture = s.fill == IMAGE_FILL
        self.fill_kind.setCurrentIndex(self.fill_kind.findData(IMAGE_FILL if picture else "colour"))
        if not picture:
            self.fill_button.set_colour(s.fill)
        self.outline_check.setChecked(s.outline is not None)
        if s.outline:
            self.outline_button.set_colour(s.outline)
        self._update_state()

    def export_settings(self) -> ExportSettings:
        """What the dialog currently says."""
        fmt = self.format_combo.currentData()
        start = self.start_spin.value() - 1
        stop = max(self.stop_spin.value(), start + 1)
        return ExportSettings(
            format=fmt,
            path=path_for_format(self.path_edit.text().strip(), fmt),
            start=start,
            stop=stop,
            width=self.width_spin.value(),
            height=self.height_spin.value(),
            fps=self.fps_spin.value(),
            gif_loop=self.loop_spin.value(),
            quality=self.quality_spin.value(),
            background=None
            if self.transparent.isChecked() and FORMAT_BY_KEY[fmt].transparency
            else self.background_button.colour(),
            fill=IMAGE_FILL if self._picture_chosen(fmt) else self.fill_button.colour(),
            outline=self.outline_button.colour() if self.outline_check.isChecked() else None,
            ping_pong=self.ping_pong.isChecked(),
            margin=self.margin_spin.value(),
        )

    def _picture_chosen(self, key: str) -> bool:
        return self.fill_kind.currentData() == IMAGE_FILL and FORMAT_BY_KEY[key].raster

    # ------------------------------------------------------------------------------------------ behaviour
    def _format_changed(self, index):
        fmt = FORMAT_BY_KEY[self.format_combo.currentData()]
        text = self.path_edit.text().strip()
        if text:
            with QSignalBlocker(self.path_edit):
                self.path_edit.setText(path_for_format(text, fmt.key))
        if any(c.kind == FPS for c in conflicts(fmt, fps=self.fps_spin.value())) and fmt.max_fps is not None:
            self.fps_spin.setValue(fmt.max_fps)
        self._update_state()

    def _size_changed(self, which, keep=True):
        w0, h0 = framed_size(self.frame_size, self.margin_spin.value())  # the size at scale 100 %
        widgets = (self.width_spin, self.height_spin, self.scale_spin)
        blockers = [QSignalBlocker(x) for x in widgets]
        if which == "scale":
            s = self.scale_spin.value() / 100
            self.width_spin.setValue(max(1, round(w0 * s)))
            self.height_spin.setValue(max(1, round(h0 * s)))
        elif which == "w":
            if keep and self.keep_aspect.isChecked():
                self.height_spin.setValue(max(1, round(self.width_spin.value() * h0 / w0)))
            self.scale_spin.setValue(round(100 * self.width_spin.value() / w0))
        else:
            if self.keep_aspect.isChecked():
                self.width_spin.setValue(max(1, round(self.height_spin.value() * w0 / h0)))
            self.scale_spin.setValue(round(100 * self.width_spin.value() / w0))
        del blockers

    def _update_state(self, *args):
        fmt = FORMAT_BY_KEY[self.format_combo.currentData()]
        self.loop_spin.setEnabled(fmt.loops)
        self.quality_spin.setEnabled(fmt.quality)
        self.transparent.setEnabled(fmt.transparency)
        for w in (self.background_button, self.fill_button, self.outline_check, self.outline_button):
            w.setEnabled(fmt.colours)
        self.fill_kind.setEnabled(fmt.colours)
        self.fill_button.setEnabled(fmt.colours and not self._picture_chosen(fmt.key))
        self.background_button.setEnabled(fmt.colours and not (fmt.transparency and self.transparent.isChecked()))
        self.outline_button.setEnabled(fmt.colours and self.outline_check.isChecked())
        s = self.export_settings()
        self.duration_label.setText(f"{s.n_frames} frames → {s.duration:.2f} s")
        in_order = self.stop_spin.value() >= self.start_spin.value()
        # what the format cannot do of what was chosen (a note each), and of what would be exported (a picture
        # fill it cannot show is exported with the fill colour, as its note says: only the rest blocks)
        chosen = conflicts(
            fmt,
            fps=s.fps,
            picture=self.fill_kind.currentData() == IMAGE_FILL,
            transparent=self.transparent.isChecked(),
        )
        blocked = any(c.blocking for c in conflicts(fmt, fps=s.fps, picture=s.picture))
        notes = [c.note for c in chosen]
        if not in_order:
            notes.append("The range ends before it starts.")
        if not s.path:
            notes.append("Choose where to save.")
        self.note.setText(" ".join(notes))
        self.export_button.setEnabled(bool(s.path) and in_order and not blocked)

    def _browse(self):
        chosen = self.browse()
        if chosen:
            self.path_edit.setText(path_for_format(chosen, self.format_combo.currentData()))

    def _browse_dialog(self) -> str | None:
        fmt = FORMAT_BY_KEY[self.format_combo.currentData()]
        start = self.path_edit.text() or str(Path.home())
        if not fmt.suffix:
            return QFileDialog.getSaveFileName(self, "PNG sequence folder (created)", start)[0] or None
        name, _ = QFileDialog.getSaveFileName(self, "Export to", start, f"{fmt.label} (*{fmt.suffix})")
        return name or None
