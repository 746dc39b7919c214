"""The morph settings panel: samples, elastic matching, pose, velocity directions, timing, closed loop.

Bound to a :class:`~app.gui.document.Document`: user input writes to the document, document changes
update the widgets (under signal blockers, so there is no feedback loop).
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QCheckBox, QComboBox, QFormLayout, QGroupBox, QSpinBox, QVBoxLayout, QWidget

from .document import Document
from .option_ranges import set_range

POSE_CHOICES = (("Keep in place", "keep"), ("Normalise", "normalize"))
DIRECTION_CHOICES = (("Bisector (paper)", "bisector"), ("Optimal", "free"))
TIMING_CHOICES = (("Uniform", "uniform"), ("By shape distance", "distance"), ("Explicit", "explicit"))
TOOLTIPS = {
    "pose": "Keep in place: frames overlay the keyframe images (position, size and angle are interpolated).\n"
    "Normalise: every frame centred, one size, aligned (as in the paper's figures).",
    "directions": "Velocity directions at the keyframes: the paper's bisector rule, or the optimal velocities.",
    "timing": "Keyframe times: uniform (0, 1, 2, ...), spaced by elastic shape distance, or each keyframe's own "
    "time (set in the keyframe panel).",
}


class SettingsPanel(QWidget):
    """Form for :class:`shapes_core.settings.MorphSettings`; every change recomputes the morph."""

    def __init__(self, document: Document, parent=None):
        super().__init__(parent)
        self.doc = document
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        box = QGroupBox("Morph")
        form = QFormLayout(box)
        self.samples = QSpinBox()
        set_range(self.samples, "n_samples")
        self.samples.setSingleStep(10)
        self.samples.setKeyboardTracking(False)
        self.samples.setToolTip("Points per outline in shape space")
        self.samples.valueChanged.connect(lambda v: self._set(n_samples=int(v)))
        form.addRow("Samples", self.samples)
        self.elastic = QCheckBox("Elastic matching")
        self.elastic.setToolTip(
            "Re-parametrise so that features correspond (slower); off: rotation and start point only"
        )
        self.elastic.toggled.connect(lambda v: self._set(elastic=bool(v)))
        form.addRow(self.elastic)
        self.pose = self._combo(POSE_CHOICES, "pose")
        form.addRow("Pose", self.pose)
        self.directions = self._combo(DIRECTION_CHOICES, "directions")
        form.addRow("Directions", self.directions)
        self.timing = self._combo(TIMING_CHOICES, "timing")
        form.addRow("Timing", self.timing)
        self.max_rotation = QSpinBox()
        set_range(self.max_rotation, "max_rotation")
        self.max_rotation.setSuffix("°")
        self.max_rotation.setKeyboardTracking(False)
        self.max_rotation.setToolTip(
            "Largest turn of the shape between consecutive keyframes. Small values keep "
            "upright keyframes upright;\n180° allows any rotation (the best shape "
            "match, as in the paper)."
        )
        self.max_rotation.valueChanged.connect(lambda v: self._set(max_rotation=float(v)))
        form.addRow("Max turn", self.max_rotation)
        self.loop = QCheckBox("Closed loop")
        self.loop.setToolTip("The path returns to the first keyframe, smooth across the wrap")
        self.loop.toggled.connect(lambda v: self._set(loop=bool(v)))
        form.addRow(self.loop)
        self.main_part_only = QCheckBox("Main part only")
        self.main_part_only.setToolTip(
            "Morph only each keyframe's largest part, its holes filled.\n"
            "Off: every part and hole is morphed (letters, logos, a cup's handle)."
        )
        self.main_part_only.toggled.connect(lambda v: self._set(main_part_only=bool(v)))
        form.addRow(self.main_part_only)
        layout.addWidget(box)
        layout.addStretch(1)
        self.error_handler: Callable[[str], None] | None = None  # for invalid values; set by the window
        self.doc.subscribe(self._on_doc)
        self.refresh()

    def _combo(self, choices, name):
        combo = QComboBox()
        combo.setToolTip(TOOLTIPS[name])
        combo.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        combo.setMinimumContentsLength(8)  # the panel fits a narrow dock (a 1024 px wide window)
        for label, value in choices:
            combo.addItem(label, value)
        combo.currentIndexChanged.connect(lambda i: self._set(**{name: combo.itemData(i)}))
        return combo

    def _set(self, **changes):
        try:
            self.doc.set_settings(**changes)
        except ValueError as exc:
            if self.error_handler is not None:
                self.error_handler(str(exc))
            self.refresh()

    def _on_doc(self, event, **data):
        if event == "settings":
            self.refresh()

    def refresh(self) -> None:
        """Show the document's settings."""
        s = self.doc.settings
        widgets = (self.samples, self.elastic, self.pose, self.directions, self.timing, self.loop, self.max_rotation)
        blockers = [QSignalBlocker(w) for w in (*widgets, self.main_part_only)]
        self.samples.setValue(s.n_samples)
        self.elastic.setChecked(s.elastic)
        self.loop.setChecked(s.loop)
        self.main_part_only.setChecked(s.main_part_only)
        self.max_rotation.setValue(int(round(s.max_rotation)))
        self.max_rotation.setEnabled(s.pose == "keep")  # normalised frames use the best alignment
        for combo, value in ((self.pose, s.pose), (self.directions, s.directions), (self.timing, s.timing)):
            combo.setCurrentIndex(max(0, combo.findData(value)))
        del blockers
