"""The keyframe panel: thumbnails in morph order (drag to reorder), add/remove, per-keyframe time, timing
(hold, ease, and the spline's tension, continuity and bias) and extraction controls (Mirror included) with a
live preview, the extraction's warnings, and the mirror hint (a blue badge: the keyframe seems to face the
other way from the one before)."""

from __future__ import annotations

import html

from PySide6.QtCore import QSignalBlocker, QSize, Qt, Signal
from PySide6.QtGui import QColor, QPixmap
from PySide6.QtWidgets import (
    QAbstractItemView,
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from .document import Document
from .ease_view import EaseCurve
from .option_ranges import set_percent_range, set_range
from .qt_draw import artwork_boundaries, thumbnail

THUMB = 72
PREVIEW = 220
INVERT_CHOICES = (("Automatic", None), ("Dark object on light", False), ("Light object on dark", True))
#: the spline controls at a keyframe (Kochanek–Bartels): name, label, tooltip
TCB_FIELDS = (
    (
        "tension",
        "T",
        "Tension at this keyframe, -1..1 (default 0): > 0 tightens the path here (1: it stops here), "
        "< 0 loosens it (up to twice the velocity)",
    ),
    (
        "continuity",
        "C",
        "Continuity at this keyframe, -1..1 (default 0): away from 0 the velocities into and out of the "
        "keyframe differ (-1: a corner); the path is no longer smooth (C1) here",
    ),
    (
        "bias",
        "B",
        "Bias at this keyframe, -1..1 (default 0): > 0 leans the path on the way in, < 0 on the way out",
    ),
)
MIRROR_TIP = (
    "Flip the image left-right before extracting the outline: for a keyframe that faces the other "
    "way from its neighbours (a blue ↔ badge suggests it)"
)


def topology_text(artwork, main_part_only: bool) -> str:
    """``", 2 parts, 3 holes"`` for a keyframe with more than one outline (what the morph keeps of it; with
    ``main_part_only`` it says that only the main part is morphed); ``""`` for one outline."""
    if artwork is None:
        return ""
    parts, holes = len(artwork.parts), artwork.n_holes
    if parts == 1 and not holes:
        return ""
    found = [f"{parts} parts"] if parts > 1 else []
    found += [f"{holes} hole{'s' if holes != 1 else ''}"] if holes else []
    return ", " + ", ".join(found) + (" (morphing the main part only)" if main_part_only else "")


class KeyframeList(QListWidget):
    """Thumbnails of the keyframes; internal drag and drop reorders them."""

    orderChanged = Signal(list)  # list of uids in the new order

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setIconSize(QSize(THUMB, THUMB))
        self.setDragDropMode(QAbstractItemView.DragDropMode.InternalMove)
        self.setDefaultDropAction(Qt.DropAction.MoveAction)
        self.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.setSpacing(2)
        self.model().rowsMoved.connect(self._emit_order)

    def uids(self) -> list[int]:
        """Keyframe identities in the list's order."""
        return [self.item(i).data(Qt.ItemDataRole.UserRole) for i in range(self.count())]

    def _emit_order(self, *args):
        self.orderChanged.emit(self.uids())


class KeyframePanel(QWidget):
    """Left panel of the main window, bound to a :class:`Document`.

    Parameters
    ----------
    document : Document

    Signals
    -------
    addRequested()
        The user asked for the file dialog (the window owns it).
    selectionChanged(int)
        The selected keyframe's uid (0 when none).
    """

    addRequested = Signal()
    selectionChanged = Signal(int)

    def __init__(self, document: Document, parent=None):
        super().__init__(parent)
        self.doc = document
        self.morph_times: dict[int, float] | None = None  # uid -> time in the current morph, set by the window
        self._thumbs: dict[tuple[int, int], tuple[tuple[object, ...], QPixmap]] = {}  # (uid, size) -> (state, pixmap)
        self._build()
        self.doc.subscribe(self._on_doc)
        self.refresh()

    # ------------------------------------------------------------------------------------------ layout
    def _build(self):
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.list = KeyframeList()
        self.list.orderChanged.connect(self._reordered)
        self.list.currentRowChanged.connect(self._selected)
        self.list.setToolTip("Drag to reorder; Delete removes the selected keyframe")
        layout.addWidget(self.list, 1)

        buttons = QHBoxLayout()
        self.add_button = QPushButton("Add…")
        self.add_button.setToolTip("Add keyframe images (Ctrl+O); you can also drop files on the window")
        self.add_button.clicked.connect(self.addRequested)
        self.remove_button = QPushButton("Remove")
        self.remove_button.clicked.connect(self.remove_selected)
        self.up_button = QPushButton("▲")
        self.up_button.setToolTip("Move earlier")
        self.up_button.clicked.connect(lambda: self._shift(-1))
        self.down_button = QPushButton("▼")
        self.down_button.setToolTip("Move later")
        self.down_button.clicked.connect(lambda: self._shift(1))
        for b in (self.add_button, self.remove_button, self.up_button, self.down_button):
            buttons.addWidget(b)
        for b in (self.up_button, self.down_button):
            b.setMaximumWidth(32)
        layout.addLayout(buttons)

        self.editor = QGroupBox("Selected keyframe")
        form = QFormLayout(self.editor)
        self.preview = QLabel()
        self.preview.setFixedSize(PREVIEW, PREVIEW)
        self.preview.setAlignment(Qt.AlignmentFlag.AlignCenter)
        form.addRow(self.preview)
        self.message = QLabel()
        self.message.setWordWrap(True)
        form.addRow(self.message)

        self.time_spin = QDoubleSpinBox()
        self.time_spin.setDecimals(3)
        set_range(self.time_spin, "time")
        self.time_spin.setSingleStep(0.1)
        self.time_spin.setKeyboardTracking(False)
        self.time_spin.setToolTip("Keyframe time; editing it switches the timing to explicit")
        self.time_spin.valueChanged.connect(self._time_edited)
        form.addRow("Time", self.time_spin)

        timing_row = QHBoxLayout()
        self.hold_spin = QDoubleSpinBox()
        self.hold_spin.setDecimals(2)
        set_range(self.hold_spin, "hold")
        self.hold_spin.setSingleStep(0.25)
        self.hold_spin.setKeyboardTracking(False)
        self.hold_spin.setToolTip(
            "How long the shape stays still at this keyframe (morph time); it arrives and "
            "leaves at rest, so the path stays smooth"
        )
        self.hold_spin.valueChanged.connect(lambda v: self._timing_edited(hold=v))
        ease_row = self._build_ease_row()
        timing_row.addWidget(self.hold_spin)
        timing_row.addStretch(1)
        timing_row.addWidget(self.ease_curve)  # above the ease fields it draws
        form.addRow("Hold", timing_row)
        form.addRow("Ease", ease_row)

        spline_row = QHBoxLayout()
        self.tcb_spins: dict[str, QDoubleSpinBox] = {}
        for name, label, tip in TCB_FIELDS:
            spin = QDoubleSpinBox()
            spin.setDecimals(2)
            set_range(spin, name)
            spin.setSingleStep(0.1)
            spin.setKeyboardTracking(False)
            spin.setToolTip(tip)
            spin.valueChanged.connect(lambda v, name=name: self._timing_edited(**{name: v}))
            caption = QLabel(label)
            caption.setToolTip(tip)
            spline_row.addWidget(caption)
            spline_row.addWidget(spin)
            self.tcb_spins[name] = spin
        self.tension_spin = self.tcb_spins["tension"]
        self.continuity_spin = self.tcb_spins["continuity"]
        self.bias_spin = self.tcb_spins["bias"]
        spline = QLabel("Spline")
        spline.setToolTip("Tension (T), continuity (C) and bias (B) of the path at this keyframe")
        spline_row.insertWidget(0, spline)
        form.addRow(spline_row)

        thr_row = QHBoxLayout()
        self.auto_threshold = QCheckBox("Auto")
        self.auto_threshold.setToolTip("Otsu's threshold, decided from the image")
        self.auto_threshold.toggled.connect(self._threshold_edited)
        self.threshold_slider = QSlider(Qt.Orientation.Horizontal)
        set_percent_range(self.threshold_slider, "threshold")
        self.threshold_slider.valueChanged.connect(self._threshold_edited)
        self.threshold_label = QLabel("0.50")
        self.threshold_label.setMinimumWidth(32)
        thr_row.addWidget(self.auto_threshold)
        thr_row.addWidget(self.threshold_slider, 1)
        thr_row.addWidget(self.threshold_label)
        form.addRow("Threshold", thr_row)

        self.invert_combo = QComboBox()
        for label, _ in INVERT_CHOICES:
            self.invert_combo.addItem(label)
        self.invert_combo.currentIndexChanged.connect(self._invert_edited)
        form.addRow("Object", self.invert_combo)

        self.smoothing_spin = QDoubleSpinBox()
        set_range(self.smoothing_spin, "smoothing")
        self.smoothing_spin.setSingleStep(0.5)
        self.smoothing_spin.setSuffix(" px")
        self.smoothing_spin.valueChanged.connect(self._smoothing_edited)
        form.addRow("Smoothing", self.smoothing_spin)

        self.mirror_check = QCheckBox("Mirror")
        self.mirror_check.setToolTip(MIRROR_TIP)
        self.mirror_check.toggled.connect(self._mirror_edited)
        form.addRow("Orientation", self.mirror_check)
        layout.addWidget(self.editor)

    # ------------------------------------------------------------------------------------------ model -> view
    def _on_doc(self, event, **data):
        if event in ("keyframes", "extracted", "keyframe", "time", "settings", "hints"):
            self.refresh()

    def set_morph_times(self, times, uids=None) -> None:
        """Show the times the current morph gives the keyframes (None while there is no morph).

        ``uids`` are the keyframes the morph went through, in its order (default: the document's
        :meth:`~app.gui.document.Document.morph_items` now). A keyframe that failed extraction is not among
        them, so times are matched by keyframe, never by position; a loop's wrap time is left over.
        """
        if times is None:
            self.morph_times = None
        else:
            uids = [k.uid for k in self.doc.morph_items()] if uids is None else list(uids)
            self.morph_times = {uid: float(t) for uid, t in zip(uids, times)}
        self.refresh()

    def selected_uid(self) -> int:
        """The selected keyframe's uid, 0 when none."""
        item = self.list.currentItem()
        return item.data(Qt.ItemDataRole.UserRole) if item is not None else 0

    def select(self, uid: int) -> None:
        """Select keyframe ``uid``."""
        for i in range(self.list.count()):
            if self.list.item(i).data(Qt.ItemDataRole.UserRole) == uid:
                self.list.setCurrentRow(i)
                return

    def _time_of(self, index: int, item) -> float | None:
        if self.doc.settings.timing == "explicit" and item.entry.time is not None:
            return item.entry.time
        if self.morph_times is not None:
            return self.morph_times.get(item.uid)
        return None

    def _thumbnail(self, k, size) -> QPixmap:
        """The thumbnail of keyframe ``k``, drawn again only when its image, outline or status changed.

        The panel refreshes on every document change (each step of the threshold slider, every reorder);
        redrawing a full-size photo into a pixmap each time would block the GUI thread.
        """
        key = (k.uid, size)
        state = (k.image, k.outline, k.status, bool(k.warnings), k.mirror_hint is not None)
        cached = self._thumbs.get(key)
        if cached is not None and all(a is b for a, b in zip(cached[0][:2], state[:2])) and cached[0][2:] == state[2:]:
            return cached[1]
        drawn = k.outline if k.artwork is None else artwork_boundaries(k.artwork)
        pix = thumbnail(k.image, drawn, size, k.status, bool(k.warnings), k.mirror_hint is not None)
        self._thumbs[key] = (state, pix)
        return pix

    def refresh(self) -> None:
        """Rebuild the thumbnails and the editor from the document."""
        live = {k.uid for k in self.doc.keyframes}
        self._thumbs = {key: v for key, v in self._thumbs.items() if key[0] in live}
        selected = self.selected_uid()
        with QSignalBlocker(self.list):
            self.list.clear()
            for i, k in enumerate(self.doc.keyframes):
                t = self._time_of(i, k)
                label = f"{i + 1}. {k.name}" + (f"\nt = {t:.3g}" if t is not None else "")
                if k.status == "error":
                    label += "\n✖ not used"
                elif k.warnings:
                    label += "\n⚠ check outline"
                if k.mirror_message:
                    label += "\n↔ faces the other way?"
                item = QListWidgetItem(self._thumbnail(k, THUMB), label)
                item.setData(Qt.ItemDataRole.UserRole, k.uid)
                tip = (
                    [str(k.entry.image) + (" (mirrored)" if k.entry.extraction.mirror else "")]
                    + ([k.error] if k.error else [])
                    + k.warnings
                    + ([f"↔ {k.mirror_message}"] if k.mirror_message else [])
                )
                item.setToolTip("\n".join(tip))
                if k.status == "error":
                    item.setForeground(QColor(200, 30, 30))
                self.list.addItem(item)
            uids = self.list.uids()
            if uids:
                self.list.setCurrentRow(uids.index(selected) if selected in uids else 0)
        self._fill_editor()
        has = bool(self.doc.keyframes)
        for w in (self.remove_button, self.up_button, self.down_button):
            w.setEnabled(has)

    def _fill_editor(self):
        uid = self.selected_uid()
        self.editor.setEnabled(bool(uid))
        if not uid:
            self.preview.setPixmap(QPixmap())
            self.message.setText("Add images with <b>Add…</b> (Ctrl+O) or drop them on the window.")
            return
        k = self.doc.item(uid)
        ex = k.entry.extraction
        blockers = [
            QSignalBlocker(w)
            for w in (
                self.time_spin,
                self.hold_spin,
                self.ease_spin,
                self.ease_out_spin,
                self.ease_link,
                *self.tcb_spins.values(),
                self.auto_threshold,
                self.threshold_slider,
                self.invert_combo,
                self.smoothing_spin,
                self.mirror_check,
            )
        ]
        t = self._time_of(self.doc.index_of(uid), k)
        self.time_spin.setValue(t if t is not None else float(self.doc.index_of(uid)))
        self.hold_spin.setValue(k.entry.hold)
        self.ease_spin.setValue(k.entry.ease)
        ease_out = k.entry.ease if k.entry.ease_out is None else k.entry.ease_out
        self.ease_out_spin.setValue(ease_out)
        self.ease_link.setChecked(k.entry.ease_out is None)
        self.ease_curve.set_eases(k.entry.ease, ease_out)
        for name, spin in self.tcb_spins.items():
            spin.setValue(getattr(k.entry, name))
        self.auto_threshold.setChecked(ex.threshold is None)
        shown = ex.threshold if ex.threshold is not None else getattr(k.info, "threshold", 0.5)
        self.threshold_slider.setValue(int(round(100 * min(max(shown, 0.01), 0.99))))
        self.threshold_slider.setEnabled(ex.threshold is not None)
        self.threshold_label.setText(f"{shown:.2f}")
        self.invert_combo.setCurrentIndex([v for _, v in INVERT_CHOICES].index(ex.invert))
        self.smoothing_spin.setValue(ex.smoothing)
        self.mirror_check.setChecked(bool(ex.mirror))
        del blockers
        self.preview.setPixmap(self._thumbnail(k, PREVIEW))
        hint = (
            f"<br><span style='color:#1e6edc'>↔ {html.escape(k.mirror_message, quote=False)}</span>"
            if k.mirror_message
            else ""
        )
        if k.entry.edited_outline:
            hint += "<br>✎ Outline edited by hand: extraction settings no longer change it (Outline view, E)"
        if k.status == "error":
            self.message.setText(
                f"<span style='color:#c81e1e'>✖ {k.error}</span><br>This keyframe "
                "is left out of the morph until its outline can be extracted."
            )
        elif k.warnings:
            self.message.setText("<span style='color:#b07000'>⚠ " + "<br>⚠ ".join(k.warnings) + "</span>" + hint)
        elif k.status == "pending":
            self.message.setText("Extracting the outline…")
        else:
            # status "ok": the outline was extracted from the image read for it
            assert k.outline is not None and k.image_size is not None
            self.message.setText(
                f"{len(k.outline)} outline points, {k.image_size[0]}×{k.image_size[1]} px"
                + topology_text(k.artwork, self.doc.settings.main_part_only)
                + (", mirrored" if ex.mirror else "")
                + hint
            )

    def _build_ease_row(self) -> QHBoxLayout:
        """Ease in and out (linked unless *Link* is unticked); their curve is made here, shown on the Hold row."""
        row = QHBoxLayout()
        self.ease_spin, self.ease_out_spin = QDoubleSpinBox(), QDoubleSpinBox()
        for spin, side, edit in (
            (self.ease_spin, "arriving at", self._ease_in_edited),
            (self.ease_out_spin, "leaving", self._ease_out_edited),
        ):
            spin.setDecimals(2)
            set_range(spin, "ease")
            spin.setSingleStep(0.1)
            spin.setKeyboardTracking(False)
            spin.setToolTip(f"Velocity {side} this keyframe: 1 the smooth path's own, 0 it slows to rest there")
            spin.valueChanged.connect(edit)
        self.ease_link = QCheckBox("Link")
        self.ease_link.setToolTip(
            "Ease in and out together (the path stays C1); unlinked they may differ: the direction stays "
            "smooth but the speed jumps at the keyframe"
        )
        self.ease_link.toggled.connect(self._ease_link_toggled)
        self.ease_curve = EaseCurve()
        for widget in (QLabel("in"), self.ease_spin, QLabel("out"), self.ease_out_spin, self.ease_link):
            row.addWidget(widget)
        return row

    def _ease_in_edited(self, value: float) -> None:
        self._timing_edited(ease=value)

    def _ease_out_edited(self, value: float) -> None:
        if self.ease_link.isChecked():  # typing a different ease out unlinks them
            self._timing_edited(ease=value)
        else:
            self._timing_edited(ease_out=value)

    def _ease_link_toggled(self, on: bool) -> None:
        uid = self.selected_uid()
        if uid:
            item = self.doc.item(uid)
            self._timing_edited(ease_out="same" if on else item.entry.ease)

    # ------------------------------------------------------------------------------------------ view -> model
    def _selected(self, row):
        self._fill_editor()
        self.selectionChanged.emit(self.selected_uid())

    def _reordered(self, uids):
        self.doc.reorder(uids)

    def _shift(self, delta):
        uid = self.selected_uid()
        if uid:
            self.doc.move(uid, self.doc.index_of(uid) + delta)
            self.select(uid)

    def remove_selected(self) -> None:
        """Remove the selected keyframe from the document."""
        uid = self.selected_uid()
        if uid:
            row = self.list.currentRow()
            self.doc.remove(uid)
            if self.list.count():
                self.list.setCurrentRow(min(row, self.list.count() - 1))

    def _time_edited(self, value):
        uid = self.selected_uid()
        if uid:
            self.doc.set_time(uid, value, fill_times=self.morph_times)

    def _timing_edited(self, **changes):
        uid = self.selected_uid()
        if uid:
            self.doc.set_timing(uid, **changes)

    def _threshold_edited(self, *args):
        uid = self.selected_uid()
        if not uid:
            return
        if self.auto_threshold.isChecked():
            self.doc.set_extraction(uid, threshold=None)
        else:
            value = self.threshold_slider.value() / 100
            self.threshold_label.setText(f"{value:.2f}")
            self.doc.set_extraction(uid, threshold=value)

    def _invert_edited(self, index):
        uid = self.selected_uid()
        if uid:
            self.doc.set_extraction(uid, invert=INVERT_CHOICES[index][1])

    def _smoothing_edited(self, value):
        uid = self.selected_uid()
        if uid:
            self.doc.set_extraction(uid, smoothing=float(value))

    def _mirror_edited(self, on):
        uid = self.selected_uid()
        if uid:
            self.doc.set_extraction(uid, mirror=bool(on))
