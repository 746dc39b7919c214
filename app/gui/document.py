"""The GUI's document: keyframes, morph settings, output options, file path and dirty flag.

Plain Python, no Qt (as napari keeps its model free of Qt): widgets *observe* a :class:`Document` through
:meth:`Document.subscribe` and change it only through its methods, which validate, set the dirty flag and
notify observers. The same object converts to and from a :class:`shapes_core.project.Project`, so what the
GUI saves is exactly what ``shapemorph batch --project`` renders.

Events sent to observers, as ``callback(event, **data)``:

``"keyframes"``
    keyframes were added, removed or reordered.
``"keyframe"`` (``uid``)
    one keyframe's extraction options changed; its outline must be extracted again.
``"time"`` (``uid``)
    a keyframe's explicit time changed.
``"pins"`` (``uid``)
    the correspondence pins from keyframe ``uid`` to the next one changed (the morph must be aligned again).
``"interior_pins"`` (``uid``)
    its interior pins changed (only the picture fill changes).
``"extracted"`` (``uid``)
    one keyframe's outline changed: an extraction result (outline or error) arrived, or its outline was
    edited by hand (:meth:`Document.set_outline_edit`).
``"hints"``
    the mirror hints changed (:meth:`Document.set_mirror_hints`; they are dropped, with this event, whenever
    the keyframes, their order, their extraction options or their outlines change).
``"settings"``
    the morph settings changed.
``"output"`` (``fields``)
    output options changed (frame count, fps, colours ...); ``fields`` is the set of changed names.
``"dirty"``, ``"path"``
    the dirty flag or the project file path changed.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import itertools
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shapes_core.options import BOUNDS
from shapes_core.outline_edit import apply_outline_edit, checked_outline_edit, mirrored_controls
from shapes_core.project import KeyframeEntry, OutputOptions, Project, checked_pins
from shapes_core.settings import MorphSettings

#: the two kinds of pins a keyframe has to the next (KeyframeEntry fields, and the events that say they changed)
PIN_KINDS = ("pins", "interior_pins")

Observer = Callable[..., None]
_uids = itertools.count(1)


@dataclass
class KeyframeItem:
    """One keyframe in the document: its project entry and, once extracted, its outline.

    Attributes
    ----------
    uid : int
        Identity that survives reordering (indices do not).
    entry : KeyframeEntry
        Image path, optional explicit time and extraction options (what is saved).
    outline : ndarray of shape (M, 2) or None
        Extracted outline in image pixel coordinates, None until extracted or after an error.
    info : ContourInfo or None
        What the extraction found (threshold used, warnings ...).
    image : ndarray of shape (H, W, 4), uint8, or None
        The image as straight RGBA, for thumbnails and previews.
    error : str or None
        Why the last extraction failed (a user-readable message), None when it did not.
    artwork : Artwork or None
        Every part and hole the extraction found (:class:`~shapes_core.topology.Artwork`; ``outline`` is its
        first part's outer boundary), None until extracted.
    image_mirrored : bool
        ``image`` is shown flipped left-right (it was extracted with the ``mirror`` option), so that the
        outline overlays it.
    mirror_hint : MirrorHint or None
        Set when this keyframe matches the one before it clearly better mirrored
        (:func:`shapes_core.mirror.mirror_hints`); ``mirror_message`` is the sentence shown to the user.
    traced : tuple (outline, artwork) or None
        What the extraction traced; ``outline`` and ``artwork`` are these with the entry's
        ``edited_outline`` applied (:func:`shapes_core.outline_edit.apply_outline_edit`), the same objects
        without one.
    """

    uid: int
    entry: KeyframeEntry
    outline: np.ndarray | None = None
    info: object | None = None
    image: np.ndarray | None = None
    error: str | None = None
    image_mirrored: bool = False
    mirror_hint: object | None = None
    mirror_message: str | None = None
    artwork: object | None = None
    traced: tuple | None = None
    applied_edit: tuple | None = None  # (traced outline, traced artwork, edit) that outline/artwork were made of

    @property
    def name(self) -> str:
        """The image file's name without extension (``rabbit`` for ``rabbit.png``)."""
        return Path(self.entry.image).stem

    @property
    def status(self) -> str:
        """``"pending"`` (being extracted), ``"ok"`` or ``"error"``."""
        if self.error is not None:
            return "error"
        return "ok" if self.outline is not None else "pending"

    @property
    def warnings(self) -> list[str]:
        """The extraction's warnings (several pieces, holes, touching the border ...), possibly empty."""
        return list(getattr(self.info, "warnings", []) or [])

    @property
    def image_size(self) -> tuple[int, int] | None:
        """``(width, height)`` of the image, once read."""
        if self.image is None:
            return None
        return (int(self.image.shape[1]), int(self.image.shape[0]))


@dataclass(frozen=True)
class Snapshot:
    """What undo puts back: the keyframes (the items themselves, so their extracted outlines come back with
    them, and a copy of each entry), the morph settings and the output options."""

    keyframes: tuple[tuple[KeyframeItem, KeyframeEntry], ...]
    settings: MorphSettings
    output: OutputOptions

    def without(self, item: KeyframeItem) -> Snapshot:
        """This snapshot as if ``item`` had never been added."""
        return Snapshot(tuple(p for p in self.keyframes if p[0] is not item), self.settings, self.output)

    def same_as(self, other: Snapshot) -> bool:
        """Whether putting back ``other`` would change nothing of this one."""
        return (
            len(self.keyframes) == len(other.keyframes)
            and all(a is c and b == d for (a, b), (c, d) in zip(self.keyframes, other.keyframes))
            and self.settings == other.settings
            and self.output == other.output
        )


EditListener = Callable[[str, Snapshot, Snapshot], None]


def _interpolate_times(keyframes: list[KeyframeItem], missing: list[int]) -> None:
    """Times for the keyframes at positions ``missing``: linear by position between the nearest keyframes
    with a time, one unit per keyframe beyond the ends, the position itself when no keyframe has one."""
    known = [(i, k.entry.time) for i, k in enumerate(keyframes) if k.entry.time is not None]
    for i in missing:
        below = [(j, t) for j, t in known if j < i]
        above = [(j, t) for j, t in known if j > i]
        if below and above:
            (j0, t0), (j1, t1) = below[-1], above[0]
            t = t0 + (t1 - t0) * (i - j0) / (j1 - j0)
        elif below:
            t = below[-1][1] + (i - below[-1][0])
        elif above:
            t = above[0][1] - (above[0][0] - i)
        else:
            t = i
        keyframes[i].entry.time = float(t)


def apply_edit(item: KeyframeItem) -> bool:
    """Make ``item.outline`` and ``item.artwork`` its traced ones with its entry's outline edit; True when they
    changed (they keep their identity while neither the traced outline nor the edit changes)."""
    if item.traced is None:
        return False
    outline, artwork = item.traced
    edit = item.entry.edited_outline
    applied = item.applied_edit
    if applied is not None and applied[0] is outline and applied[1] is artwork and applied[2] == edit:
        return False
    item.outline, item.artwork = apply_outline_edit(outline, artwork, edit)
    item.applied_edit = (outline, artwork, edit)
    return True


def mirror_marks(keyframes: list[KeyframeItem], item: KeyframeItem) -> list[tuple[str, int]]:
    """Flip what was placed on ``item``'s image left-right with it: its pins and the previous keyframe's pins
    to it (``x -> width - 1 - x``) and its edited outline (:func:`~shapes_core.outline_edit.mirrored_controls`).
    Without an image size they are dropped. Returns the ``(pin kind, uid)`` of the pins that changed."""
    size = item.image_size
    i = keyframes.index(item)
    previous = keyframes[i - 1] if i > 0 else None
    changed = []
    for owner, end in ((item, 0), (previous, 1)):
        for kind in PIN_KINDS:
            if owner is None or not getattr(owner.entry, kind):
                continue
            changed.append((kind, owner.uid))
            flipped = []
            if size is not None:  # without an image size the pins are dropped
                for pair in getattr(owner.entry, kind):
                    ends = list(pair)
                    ends[end] = (size[0] - 1 - ends[end][0], ends[end][1])
                    flipped.append(tuple(ends))
            setattr(owner.entry, kind, tuple(flipped))
    if item.entry.edited_outline:
        edit = () if size is None else mirrored_controls(item.entry.edited_outline, size[0])
        item.entry.edited_outline = checked_outline_edit(edit, "edited_outline")
    return changed


def _shift_times(items: list[KeyframeItem], by: float) -> None:
    """Move the explicit times of ``items`` by ``by`` (those without a time keep none)."""
    for item in items:
        if item.entry.time is not None and by:
            item.entry.time = round(item.entry.time + by, 9)


@dataclass
class Document:
    """The project being edited, observable.

    Parameters
    ----------
    settings : MorphSettings, optional
    output : OutputOptions, optional
    """

    settings: MorphSettings = field(default_factory=MorphSettings)
    output: OutputOptions = field(default_factory=OutputOptions)
    keyframes: list[KeyframeItem] = field(default_factory=list)
    path: Path | None = None
    dirty: bool = False
    _observers: list[Observer] = field(default_factory=list, repr=False)
    #: ``on_edit(label, before, after)`` after every edit the user made (the undo stack records it)
    on_edit: EditListener | None = field(default=None, repr=False)
    #: ``on_refused(item)`` after :meth:`remove` took out a refused keyframe (the undo stack forgets it)
    on_refused: Callable[[KeyframeItem], None] | None = field(default=None, repr=False)

    # ------------------------------------------------------------------------------------------ observers
    def subscribe(self, callback: Observer) -> Callable[[], None]:
        """Call ``callback(event, **data)`` on every change; returns a function that unsubscribes."""
        self._observers.append(callback)

        def unsubscribe():
            if callback in self._observers:
                self._observers.remove(callback)

        return unsubscribe

    def _emit(self, event: str, **data) -> None:
        for callback in list(self._observers):
            callback(event, **data)

    def _clear_hints(self) -> None:
        """Drop the mirror hints (their keyframes changed); observers hear ``"hints"`` when there were any."""
        had = False
        for item in self.keyframes:
            had = had or item.mirror_hint is not None
            item.mirror_hint = item.mirror_message = None
        if had:
            self._emit("hints")

    def set_mirror_hints(self, hints: Mapping[int, tuple]) -> None:
        """Show the mirror hints: ``{uid: (MirrorHint, message)}``; every other keyframe has none.

        Derived state, like the outlines: it does not make the document dirty and is not saved.
        """
        for item in self.keyframes:
            item.mirror_hint, item.mirror_message = hints.get(item.uid, (None, None))
        self._emit("hints")

    @contextlib.contextmanager
    def _edit(self, label: str) -> Iterator[None]:
        """Wrap one user edit: :attr:`on_edit` hears its name and the document before and after it."""
        before = self.snapshot() if self.on_edit is not None else None
        yield
        if before is not None and self.on_edit is not None:
            self.on_edit(label, before, self.snapshot())

    def snapshot(self) -> Snapshot:
        """The document's editable state now (for undo)."""
        return Snapshot(tuple((k, copy.deepcopy(k.entry)) for k in self.keyframes), self.settings, self.output)

    def restore(self, snap: Snapshot) -> None:
        """Put the document back as it was in ``snap`` (undo and redo); it becomes dirty.

        Keyframes come back with the outlines they had, so nothing is extracted again, except a keyframe whose
        extraction options differ from the ones its outline was extracted with (it hears ``"keyframe"``).
        Observers hear ``"keyframes"``, ``"settings"`` and ``"output"`` (the fields that changed).
        """
        again = [item.uid for item, entry in snap.keyframes if item.entry.extraction != entry.extraction]
        for item, entry in snap.keyframes:
            item.entry = copy.deepcopy(entry)
        self.keyframes = [item for item, _ in snap.keyframes]
        changed = {
            f.name
            for f in dataclasses.fields(OutputOptions)
            if getattr(self.output, f.name) != getattr(snap.output, f.name)
        }
        self.settings, self.output = snap.settings, snap.output
        self._clear_hints()
        self._touch()
        self._emit("keyframes")
        self._emit("settings")
        if changed:
            self._emit("output", fields=changed)
        for uid in again:
            self._emit("keyframe", uid=uid)
        for item in self.keyframes:  # an outline edit undone or redone
            if apply_edit(item):
                self._emit("extracted", uid=item.uid)

    def _touch(self) -> None:
        if not self.dirty:
            self.dirty = True
            self._emit("dirty")

    # ------------------------------------------------------------------------------------------ keyframes
    def item(self, uid: int) -> KeyframeItem:
        """The keyframe with identity ``uid``; KeyError when it was removed."""
        for item in self.keyframes:
            if item.uid == uid:
                return item
        raise KeyError(uid)

    def index_of(self, uid: int) -> int:
        """Position of keyframe ``uid`` in morph order."""
        return self.keyframes.index(self.item(uid))

    def add_images(
        self, paths: Iterable, index: int | None = None, time: float | None = None, fill_times=None
    ) -> list[KeyframeItem]:
        """Append (or insert at ``index``) one keyframe per image path; returns the new items. With ``time``
        (one image: a keyframe from the playhead) it gets that time, in the same undoable edit, as with
        :meth:`set_time` (``fill_times`` for the others).

        The images are not read here: the GUI extracts them in the background and reports a bad one with
        :meth:`set_extraction_error` (or removes it with :meth:`remove`).
        """
        new = [KeyframeItem(next(_uids), KeyframeEntry(Path(p))) for p in paths]
        if not new:
            return []
        at = len(self.keyframes) if index is None else max(0, min(index, len(self.keyframes)))
        with self._edit("Add keyframe" if len(new) == 1 else f"Add {len(new)} keyframes"):
            nexts = self._next_uids()
            self.keyframes[at:at] = new
            self._drop_unpaired_pins(nexts)
            if time is not None:
                self._set_time(new[0].uid, time, fill_times)
            self._clear_hints()
            self._touch()
            self._emit("keyframes")
        return new

    def remove(self, uid: int, refused: bool = False) -> None:
        """Remove keyframe ``uid``; ``refused``: as if it had never been added (its image cannot be used), no
        edit: :attr:`on_refused` lets the history forget it, an add of it alone then being no step at all."""
        item = self.item(uid)
        with contextlib.nullcontext() if refused else self._edit(f"Remove keyframe {item.name}"):
            nexts = self._next_uids()
            self.keyframes.remove(item)
            self._drop_unpaired_pins(nexts)
            self._clear_hints()
            if not refused:
                self._touch()
            self._emit("keyframes")
        if refused and self.on_refused is not None:
            self.on_refused(item)

    def move(self, uid: int, new_index: int) -> None:
        """Move keyframe ``uid`` to position ``new_index`` in morph order."""
        item = self.item(uid)
        old = self.keyframes.index(item)
        new_index = max(0, min(new_index, len(self.keyframes) - 1))
        if old == new_index:
            return
        with self._edit(f"Move keyframe {item.name}"):
            nexts = self._next_uids()
            self.keyframes.pop(old)
            self.keyframes.insert(new_index, item)
            self._drop_unpaired_pins(nexts)
            self._clear_hints()
            self._touch()
            self._emit("keyframes")

    def reorder(self, uids: list[int]) -> None:
        """Put the keyframes in the order of ``uids`` (a permutation of the current identities)."""
        if sorted(uids) != sorted(k.uid for k in self.keyframes):
            raise ValueError("reorder needs a permutation of the keyframes")
        if uids == [k.uid for k in self.keyframes]:
            return
        by_uid = {k.uid: k for k in self.keyframes}
        with self._edit("Reorder keyframes"):
            nexts = self._next_uids()
            self.keyframes = [by_uid[u] for u in uids]
            self._drop_unpaired_pins(nexts)
            self._clear_hints()
            self._touch()
            self._emit("keyframes")

    def set_extraction(self, uid: int, **changes) -> None:
        """Change a keyframe's extraction options (``threshold``, ``invert``, ``smoothing``, ``mirror``).

        Mirroring flips the keyframe's pin points and edited outline with the image (or drops them while its
        size is unknown).
        """
        item = self.item(uid)
        new = dataclasses.replace(item.entry.extraction, **changes)
        if new == item.entry.extraction:
            return
        label = ("Mirror" if new.mirror else "Unmirror") if set(changes) == {"mirror"} else "Change extraction of"
        with self._edit(f"{label} keyframe {item.name}"):
            flipped = mirror_marks(self.keyframes, item) if new.mirror != item.entry.extraction.mirror else []
            item.entry.extraction = new
            self._clear_hints()
            self._touch()
            for kind, owner in flipped:
                self._emit(kind, uid=owner)
            self._emit("keyframe", uid=uid)

    def set_outline_edit(self, uid: int, controls, label: str = "Edit outline of") -> None:
        """Give keyframe ``uid`` an outline edited by hand (control points, :mod:`shapes_core.outline_edit`),
        or take it back (empty: the traced outline again): one undoable edit, ``label`` and the keyframe's
        name; observers hear ``"extracted"``. A bad edit raises its ``InvalidOptionError`` and changes nothing.
        """
        item = self.item(uid)
        new = checked_outline_edit(controls, "edited_outline")
        if new == item.entry.edited_outline:
            return
        with self._edit(f"{label} keyframe {item.name}"):
            item.entry.edited_outline = new
            apply_edit(item)
            self._clear_hints()
            self._touch()
            self._emit("extracted", uid=uid)

    # ------------------------------------------------------------------------------------------ pins
    def next_item(self, uid: int) -> KeyframeItem | None:
        """The keyframe after ``uid`` in morph order (None for the last)."""
        i = self.index_of(uid)
        return self.keyframes[i + 1] if i + 1 < len(self.keyframes) else None

    def set_pins(self, uid: int, pins, label: str = "Change pins", kind: str = "pins") -> None:
        """Set the correspondence pins from keyframe ``uid`` to the next one: pairs ``((x, y), (x, y))`` in
        the two images' pixels (validated by :func:`shapes_core.project.checked_pins`). ``label`` names the
        edit for undo ("Add pin 3"). ``kind``: ``"pins"`` (on the outlines: the matching goes through them)
        or ``"interior_pins"`` (inside the silhouettes: the picture fill lands them together). Observers hear
        ``kind``.

        Raises
        ------
        ValueError
            ``uid`` is the last keyframe (it has no next one to pin to).
        """
        if kind not in PIN_KINDS:
            raise ValueError(f"unknown kind of pins {kind!r}")
        item = self.item(uid)
        new = checked_pins(pins, kind)
        if new == getattr(item.entry, kind):
            return
        if new and self.next_item(uid) is None:
            raise ValueError("the last keyframe has no next keyframe to pin to")
        with self._edit(label):
            setattr(item.entry, kind, new)
            self._touch()
            self._emit(kind, uid=uid)

    def _next_uids(self) -> dict[int, int | None]:
        return {k.uid: (n.uid if n else None) for k, n in zip(self.keyframes, [*self.keyframes[1:], None])}

    def _drop_unpaired_pins(self, before: dict[int, int | None]) -> None:
        """Pins of keyframes whose next keyframe is no longer the one they were placed for are dropped."""
        now = self._next_uids()
        for item in self.keyframes:
            if now[item.uid] != before.get(item.uid):
                item.entry.pins = item.entry.interior_pins = ()

    def set_time(self, uid: int, time: float, fill_times: Mapping[int, float] | None = None) -> None:
        """Give keyframe ``uid`` an explicit time; switches the timing to ``"explicit"``.

        Parameters
        ----------
        uid : int
        time : float
        fill_times : mapping of uid to float, optional
            Times for the keyframes that have none yet, by keyframe (for example the times the current morph
            gives the keyframes it went through), so that switching to explicit timing keeps the others where
            they were. A keyframe still without a time (one the morph left out) gets a time between its
            neighbours', by its position, so that the times stay in order.
        """
        with self._edit(f"Change time of keyframe {self.item(uid).name}"):
            self._set_time(uid, time, fill_times)

    def set_timing(
        self,
        uid: int,
        *,
        hold: float | None = None,
        ease: float | None = None,
        tension: float | None = None,
        continuity: float | None = None,
        bias: float | None = None,
        ease_out: float | str | None = None,
    ) -> None:
        """Change keyframe ``uid``'s timing: how long it holds still (``hold``), its velocity factor (``ease``,
        0..1; arriving, and leaving too unless ``ease_out`` differs; ``ease_out="same"`` links them again) and
        its spline controls (``tension``, ``continuity``, ``bias``, each -1..1; see
        :class:`shapes_core.morph.Keyframe`). None leaves a value as it is.

        Validated with :data:`shapes_core.options.BOUNDS`; one undoable edit named after the first value that
        changed; observers hear ``"settings"`` (the morph is refitted). With explicit times a longer (shorter)
        hold moves every later keyframe later (earlier) by as much, as a hold does in the other timings, so
        the segment after it keeps its duration.
        """
        item = self.item(uid)
        asked = {"hold": hold, "ease": ease, "tension": tension, "continuity": continuity, "bias": bias}
        new = {
            name: getattr(item.entry, name) if value is None else BOUNDS[name].check(value)
            for name, value in asked.items()
        }
        if ease_out is None:
            new["ease_out"] = item.entry.ease_out
        else:
            new["ease_out"] = None if ease_out == "same" else BOUNDS["ease"].check(ease_out)
        changed = [name for name, value in new.items() if value != getattr(item.entry, name)]
        if not changed:
            return
        with self._edit(f"Change {changed[0]} of keyframe {item.name}"):
            if self.settings.timing == "explicit":
                _shift_times(self.keyframes[self.keyframes.index(item) + 1 :], new["hold"] - item.entry.hold)
            for name in changed:
                setattr(item.entry, name, new[name])
            self._touch()
            self._emit("settings")

    def _set_time(self, uid: int, time: float, fill_times: Mapping[int, float] | None) -> None:
        fills = dict(fill_times) if fill_times is not None else {}
        explicit = self.settings.timing == "explicit"
        missing = []
        for i, item in enumerate(self.keyframes):
            if item.entry.time is None or (not explicit and item.uid != uid):
                item.entry.time = float(fills[item.uid]) if item.uid in fills else None
                if item.entry.time is None and item.uid != uid:
                    missing.append(i)
        self.item(uid).entry.time = float(time)
        _interpolate_times(self.keyframes, missing)
        if not explicit:
            self.settings = self.settings.with_(timing="explicit")
            self._emit("settings")
        self._touch()
        self._emit("time", uid=uid)

    def set_extraction_result(self, uid: int, outline, info, image, mirrored: bool = False, artwork=None) -> None:
        """Store a successful extraction (does not make the document dirty).

        ``mirrored``: ``image`` is the display copy flipped left-right (the ``mirror`` option was on);
        ``artwork``: every part and hole found (:class:`~shapes_core.topology.Artwork`).
        """
        item = self.item(uid)
        item.info, item.image, item.error = info, image, None
        item.traced = (np.asarray(outline, float), artwork)
        apply_edit(item)
        item.image_mirrored = bool(mirrored)
        self._clear_hints()
        self._emit("extracted", uid=uid)

    def set_extraction_error(self, uid: int, message: str, image=None) -> None:
        """Record why a keyframe's extraction failed (the keyframe stays, marked as failing)."""
        item = self.item(uid)
        item.outline, item.info, item.error, item.artwork = None, None, str(message), None
        item.traced = item.applied_edit = None
        if image is not None:
            item.image, item.image_mirrored = image, False
        self._clear_hints()
        self._emit("extracted", uid=uid)

    # ------------------------------------------------------------------------------------------ settings
    def set_settings(self, **changes) -> None:
        """Change morph settings (validated by :class:`MorphSettings`; raises its error when invalid)."""
        new = self.settings.with_(**changes)
        if new == self.settings:
            return
        with self._edit("Change " + ", ".join(name.replace("_", " ") for name in sorted(changes))):
            if new.timing == "explicit" and self.settings.timing != "explicit":
                for i, item in enumerate(self.keyframes):
                    if item.entry.time is None:
                        item.entry.time = float(i)
            self.settings = new
            self._touch()
            self._emit("settings")

    def set_output(self, **changes) -> None:
        """Change output options (frame count, fps, size, colours, GIF loop, ping-pong).

        Validated by :class:`OutputOptions` (the bounds of :data:`shapes_core.options.BOUNDS`): a bad value
        raises its :class:`~shapes_core.errors.InvalidOptionError` and changes nothing.
        """
        unknown = set(changes) - {f.name for f in dataclasses.fields(OutputOptions)}
        if unknown:
            raise ValueError(f"unknown output option(s): {', '.join(sorted(unknown))}")
        changed = {k for k, v in changes.items() if getattr(self.output, k) != v}
        if not changed:
            return
        new = self.output.with_(**{k: changes[k] for k in changed})
        with self._edit("Change " + ", ".join(name.replace("_", " ") for name in sorted(changed))):
            self.output = new
            self._touch()
            self._emit("output", fields=changed)

    # ------------------------------------------------------------------------------------------ morph input
    def morph_items(self) -> list[KeyframeItem]:
        """The keyframes that take part in the morph: those extracted successfully, in order."""
        return [k for k in self.keyframes if k.status == "ok"]

    def pending(self) -> bool:
        """True while some keyframe is still being extracted."""
        return any(k.status == "pending" for k in self.keyframes)

    # ------------------------------------------------------------------------------------------ files
    def to_project(self) -> Project:
        """A :class:`Project` with copies of the keyframe entries, settings and output options."""
        return Project([copy.deepcopy(k.entry) for k in self.keyframes], self.settings, self.output)

    def replace_with_project(self, project: Project, path=None) -> list[KeyframeItem]:
        """Replace everything by ``project`` (read from ``path``); the document is then clean.

        The keyframes are new (new uids, not extracted yet); observers hear ``"keyframes"``, ``"settings"``,
        ``"output"`` (every field), ``"path"`` and ``"dirty"``. Reading the file is
        :func:`shapes_core.project.load_project`'s job (or :meth:`app.gui.session.Session.open_project`'s).
        """
        self.keyframes = [KeyframeItem(next(_uids), copy.deepcopy(e)) for e in project.keyframes]
        self.settings = project.settings
        self.output = project.output
        self.path = None if path is None else Path(path)
        self.dirty = False
        for event in ("keyframes", "settings"):
            self._emit(event)
        self._emit("output", fields={f.name for f in dataclasses.fields(OutputOptions)})
        self._emit("path")
        self._emit("dirty")
        return list(self.keyframes)

    def mark_saved(self, path, saved: bool = True) -> None:
        """Record that the document was written to ``path``; with ``saved`` False, that it is the project
        ``path`` (None: untitled) with changes no file holds (restored after a crash, :mod:`.recovery`)."""
        path = None if path is None else Path(path)
        if path != self.path:
            self.path = path
            self._emit("path")
        if not saved:
            self._touch()
        elif self.dirty:
            self.dirty = False
            self._emit("dirty")

    def mark_clean(self) -> None:
        """Record that nothing needs saving (the state the app started with)."""
        if self.dirty:
            self.dirty = False
            self._emit("dirty")

    def title(self) -> str:
        """Window title: the project name with ``*`` when there are unsaved changes."""
        name = self.path.name if self.path else "Untitled"
        return f"{name}{' *' if self.dirty else ''} — shapemorph"
