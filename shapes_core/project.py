"""Project files: versioned JSON holding everything needed to reproduce a morph.

Format (version 1)::

    {
      "format": "shapemorph-project",
      "version": 1,
      "keyframes": [
        {"image": "rabbit.png", "time": 0.0,
         "extraction": {"threshold": null, "invert": null, "smoothing": 1.0, "mirror": false},
         "pins": [[[112.0, 40.5], [98.0, 51.0]]]},
        ...
      ],
      "settings": {"n_samples": 200, "elastic": true, "pose": "keep", "directions": "bisector",
                   "timing": "uniform", "loop": false, "max_rotation": 45.0},
      "output": {"frames": null, "fps": 24.0, "size": null, "fill": "#1f4e9c", "outline": null,
                 "background": "#ffffff", "gif_loop": 0, "ping_pong": false, "quality": 70, "margin": 0}
    }

Image paths are stored relative to the project file's folder when possible, so a project folder can be
moved. ``time`` is used when ``settings.timing`` is ``"explicit"`` (null otherwise allowed).
``hold`` (default 0) and ``ease`` (default 1) are the keyframe's timing; ``tension``, ``continuity`` and
``bias`` (each in -1..1, default 0; files written before them load unchanged) are its Kochanek–Bartels spline
controls (see :class:`shapes_core.morph.Keyframe`).
``extraction.mirror`` (default false, so files written before it existed load unchanged) flips the keyframe
image left-right before its outline is extracted (see :mod:`shapes_core.mirror`).
``pins`` (default none) are correspondence pins to the next keyframe: pairs ``[[x, y], [x, y]]`` of a point
of this keyframe's image and its partner in the next keyframe's image, in pixels of the images as extracted
(after ``mirror``); the morph's matching passes through them (:mod:`shapes_core.shape_space.pins`).
``interior_pins`` (default none) are the same kind of pairs for points *inside* the two silhouettes: the picture
morph (``fill: "image"``) lands each point of this keyframe's picture and its partner in the next one's on the
same point of the frames in between (:mod:`shapes_core.render.texture_pins`); the outlines do not change.
``boundary_pairs`` (default none: the automatic matching) say which part or hole of this keyframe becomes which
of the next one's, for artwork with several parts and holes: pairs ``[[part, hole], [part, hole]]`` (parts and
their holes numbered from 0, largest first, as ``shapemorph contour`` lists them; ``hole`` null for a part's
outer boundary), a side null for a boundary that vanishes (``[[1, null], null]``) or appears
(``[null, [0, 2]]``); the boundaries not named are matched automatically
(:func:`shapes_core.morphing.boundary_matching.match_boundaries`).
``ease_out`` (default null: the same as ``ease``) is the velocity factor leaving the keyframe, ``ease`` then
being the one arriving at it (different values make the speed jump there, the direction stays smooth).
``edited_outline`` (default none: the traced outline) is an outline edited by hand: its control points
``[[x, y], ...]`` in pixels of the image as extracted (after ``mirror``); the keyframe's outline (its main
part's outer boundary) is then the closed curve through them (:mod:`shapes_core.outline_edit`), whatever the
extraction options trace.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import write_text_atomic
from .errors import ContourError, InvalidInputError, InvalidOptionError, ProjectFileError, shown
from .limits import DEFAULT_LIMITS, Limits, check_regular_file, read_bounded
from .options import BOUNDS, DEFAULT_VIDEO_QUALITY, check_bool, check_choice, check_colour
from .outline_edit import checked_outline_edit
from .render.style import DEFAULT_FILL, FILL_RULES
from .settings import MorphSettings
from .strokes import checked_strokes

FORMAT = "shapemorph-project"
#: the ``fill`` that paints the keyframes' pictures instead of a flat colour
IMAGE_FILL = "image"
VERSION = 1


@dataclass(frozen=True)
class ExtractionOptions:
    """Per-keyframe contour extraction options (see :func:`shapes_core.contours.extract_contour`), validated.

    Attributes
    ----------
    threshold : float or None
        Manual threshold strictly between 0 and 1 (None: Otsu).
    invert : bool or None
        The object is lighter than the background (None: decided automatically).
    smoothing : float
        Boundary smoothing in pixels (``BOUNDS["smoothing"]``).
    mirror : bool
        Flip the image left-right before extraction (a keyframe that faces the other way).
    strokes : tuple of Stroke
        Include and exclude brush marks that refine the mask (:mod:`shapes_core.strokes`; image pixels, after
        ``mirror``). Saved as ``[{"include": true, "radius": 6.0, "points": [[x, y], ...]}, ...]``.
    """

    threshold: float | None = None
    invert: bool | None = None
    smoothing: float = 1.0
    mirror: bool = False
    strokes: tuple = ()

    def __post_init__(self):
        if self.threshold is not None:
            object.__setattr__(self, "threshold", BOUNDS["threshold"].check(self.threshold))
        check_bool(self.invert, "invert", allow_none=True)
        object.__setattr__(self, "smoothing", BOUNDS["smoothing"].check(self.smoothing))
        check_bool(self.mirror, "mirror")
        try:
            object.__setattr__(self, "strokes", checked_strokes(self.strokes))
        except ContourError as exc:
            raise InvalidOptionError("strokes", problem=str(exc)) from None

    def to_dict(self) -> dict:
        """Plain dict (for JSON project files; strokes only where there are some)."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "strokes"}
        if self.strokes:
            out["strokes"] = [s.to_dict() for s in self.strokes]
        return out

    @classmethod
    def from_dict(cls, data: dict) -> ExtractionOptions:
        """Build from a dict (missing keys take their defaults), rejecting unknown keys by name."""
        return cls(**_known_fields(cls, data))

    def with_(self, **changes: Any) -> ExtractionOptions:
        """A copy with some fields changed (validated)."""
        return replace(self, **changes)


#: a keyframe's Kochanek–Bartels spline controls (:class:`KeyframeEntry` fields and project file keys)
TCB_NAMES = ("tension", "continuity", "bias")


@dataclass
class KeyframeEntry:
    """One keyframe of a project: an image file, an optional explicit time, extraction options, and its timing
    (``hold``: how long the shape stays still there; ``ease``: the velocity factor at it, 0..1, ``ease_out``
    the one leaving it where it differs (None: ``ease``); ``tension``, ``continuity``, ``bias``: the spline
    controls at it, each -1..1; see :class:`shapes_core.morph.Keyframe`), its correspondence pins to the next
    keyframe (``pins``: a tuple of ``((x, y), (x, y))`` pairs, see the module docstring), and an outline
    edited by hand (``edited_outline``: control points, empty for the traced outline)."""

    image: Path
    time: float | None = None
    extraction: ExtractionOptions = field(default_factory=ExtractionOptions)
    hold: float = 0.0
    ease: float = 1.0
    pins: tuple = ()
    interior_pins: tuple = ()
    tension: float = 0.0
    continuity: float = 0.0
    bias: float = 0.0
    boundary_pairs: tuple = ()
    ease_out: float | None = None
    edited_outline: tuple = ()

    def __post_init__(self):
        if self.ease_out is not None:
            self.ease_out = float(BOUNDS["ease"].check(self.ease_out, "ease_out"))
        self.edited_outline = checked_outline_edit(self.edited_outline, "edited_outline")
        self.pins = checked_pins(self.pins, "pins")
        self.interior_pins = checked_pins(self.interior_pins, "interior_pins")
        self.boundary_pairs = checked_boundary_pairs(self.boundary_pairs, "boundary_pairs")

    def pin_array(self) -> np.ndarray | None:
        """The pins as an array of shape (m, 2, 2) (None without pins), for :class:`shapes_core.morph.Keyframe`."""
        return np.array(self.pins, dtype=float).reshape(-1, 2, 2) if self.pins else None


#: most boundary pairs between two keyframes
MAX_BOUNDARY_PAIRS = 200


def checked_boundary_pairs(pairs: Any, where: str) -> tuple:
    """``pairs`` as a tuple of ``(side, side)``, each side ``(part, hole or None)`` or None (module docstring).

    Raises
    ------
    InvalidOptionError
        Not a list of such pairs of non-negative integers, both sides null, or too many.
    """
    expected = "a list of pairs [[part, hole], [part, hole]] (hole null for an outer boundary; a side null)"
    _check_list(pairs, where, expected, MAX_BOUNDARY_PAIRS, "pairs")
    out = []
    for pair in pairs:
        if isinstance(pair, (str, bytes, dict)) or not hasattr(pair, "__len__") or len(pair) != 2:
            raise InvalidOptionError(where, expected, pair)
        sides = tuple(_boundary_ref(side, where, expected) for side in pair)
        if sides == (None, None):
            raise InvalidOptionError(where, expected + ", not both", pair)
        out.append(sides)
    return tuple(out)


def _boundary_ref(side: Any, where: str, expected: str) -> tuple[int, int | None] | None:
    if side is None:
        return None
    if isinstance(side, (str, bytes, dict)) or not hasattr(side, "__len__") or len(side) != 2:
        raise InvalidOptionError(where, expected, side)
    part, hole = side
    for value in (part, hole):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0):
            raise InvalidOptionError(where, expected, side)
    if part is None:
        raise InvalidOptionError(where, expected, side)
    return (int(part), None if hole is None else int(hole))


def framed_size(frame_size: tuple[int, int], margin: int) -> tuple[int, int]:
    """A morph's frame ``(w, h)`` grown by ``margin`` pixels on every side (:attr:`OutputOptions.margin`)."""
    return int(frame_size[0]) + 2 * margin, int(frame_size[1]) + 2 * margin


@dataclass(frozen=True)
class OutputOptions:
    """How a project renders, validated: frame count, fps, size, colours, GIF loop count, ping-pong.

    Attributes
    ----------
    frames : int or None
        Number of frames (``BOUNDS["frames"]``); None (the default): the morph's
        :meth:`~shapes_core.morph.Morph.default_frame_count`, 40 frame steps per keyframe segment, so that
        every keyframe is on a frame and the segments have equal frame counts (121 frames for 4 keyframes).
    fps : float
        Frames per second (``BOUNDS["fps"]``; a GIF plays at most 50).
    size : tuple of int or None
        ``(width, height)`` in pixels; None: the union of the keyframe images' rectangles.
    fill, outline, background : str or None
        Colours ``"#rrggbb"`` / ``"#rrggbbaa"``; no outline, and a transparent background, are None. A fill
        of ``"image"`` (:data:`IMAGE_FILL`) fills every frame with the keyframes' pictures, warped along the
        correspondence and blended (:mod:`shapes_core.render.texture`; raster formats).
    gif_loop : int
        GIF loop count, 0 = forever.
    ping_pong : bool
        Play forward then backward.
    quality : int
        Video quality 1..100, higher is better (MP4 and WebM; ``BOUNDS["quality"]``).
    margin : int
        Pixels added to the morph's frame on every side (``BOUNDS["margin"]``; default 0), for in-between
        frames that reach outside the union of the keyframe images: the content moves by ``margin`` to the
        right and down. With ``size`` the grown frame is scaled into that size.
    fill_rule : {"non-zero", "even-odd"}
        How a frame's parts and holes fill (:attr:`shapes_core.render.style.RenderStyle.fill_rule`).
    """

    frames: int | None = None
    fps: float = 24.0
    size: tuple[int, int] | None = None
    fill: str = DEFAULT_FILL
    outline: str | None = None
    background: str | None = "#ffffff"
    gif_loop: int = 0
    ping_pong: bool = False
    quality: int = DEFAULT_VIDEO_QUALITY
    margin: int = 0
    fill_rule: str = "non-zero"

    def __post_init__(self):
        if self.frames is not None:
            object.__setattr__(self, "frames", BOUNDS["frames"].check(self.frames))
        object.__setattr__(self, "fps", BOUNDS["fps"].check(self.fps))
        if self.size is not None:
            if isinstance(self.size, (str, bytes)) or not hasattr(self.size, "__len__") or len(self.size) != 2:
                raise InvalidOptionError("size", "[width, height] in pixels or null", self.size)
            object.__setattr__(
                self,
                "size",
                (
                    BOUNDS["width"].check(self.size[0], "size width"),
                    BOUNDS["height"].check(self.size[1], "size height"),
                ),
            )
        if self.fill != IMAGE_FILL:
            check_colour(self.fill, "fill")
        check_colour(self.outline, "outline", allow_none=True)
        check_colour(self.background, "background", allow_none=True)
        object.__setattr__(self, "gif_loop", BOUNDS["gif_loop"].check(self.gif_loop))
        check_bool(self.ping_pong, "ping_pong")
        object.__setattr__(self, "quality", BOUNDS["quality"].check(self.quality))
        object.__setattr__(self, "margin", BOUNDS["margin"].check(self.margin))
        check_choice(self.fill_rule, "fill_rule", FILL_RULES)

    def frame_times(self, morph: Any) -> np.ndarray:
        """The times of the frames to render of ``morph``: :attr:`frames` evenly spaced
        (:meth:`~shapes_core.morph.Morph.frame_times`), or by default one on every keyframe
        (:meth:`~shapes_core.morph.Morph.default_frame_times`)."""
        return morph.frame_times(self.frames) if self.frames is not None else morph.default_frame_times()

    def to_dict(self) -> dict:
        """Plain dict (for JSON project files; the size as a list)."""
        out = asdict(self)
        out["size"] = list(self.size) if self.size else None
        return out

    @classmethod
    def from_dict(cls, data: dict) -> OutputOptions:
        """Build from a dict (missing keys take their defaults), rejecting unknown keys by name."""
        return cls(**_known_fields(cls, data))

    def with_(self, **changes: Any) -> OutputOptions:
        """A copy with some fields changed (validated)."""
        return replace(self, **changes)


#: most correspondence pins between two keyframes
MAX_PINS = 200


def _check_list(value: Any, where: str, expected: str, most: int, what: str) -> None:
    """:class:`InvalidOptionError` unless ``value`` is a list (not a string or a mapping) of at most ``most``."""
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__"):
        raise InvalidOptionError(where, expected, value)
    if len(value) > most:
        raise InvalidOptionError(where, problem=f"has {len(value)} {what}; at most {most} are allowed")


def checked_pins(pins: Any, where: str) -> tuple:
    """``pins`` as a tuple of ``((x, y), (x, y))`` float pairs, at most :data:`MAX_PINS`.

    Raises
    ------
    InvalidOptionError
        Not a list of pairs of points of finite numbers, or too many.
    """
    expected = "a list of pin pairs [[x, y], [x, y]] of numbers"
    _check_list(pins, where, expected, MAX_PINS, "pins")
    out = []
    for pair in pins:
        try:
            arr = np.asarray(pair, dtype=float)
        except (TypeError, ValueError):
            raise InvalidOptionError(where, expected, pair) from None
        if arr.shape != (2, 2) or not np.all(np.isfinite(arr)) or np.any(np.abs(arr) > BOUNDS["width"].high):
            raise InvalidOptionError(where, expected + " within the image size limit", pair)
        out.append((tuple(arr[0].tolist()), tuple(arr[1].tolist())))
    return tuple(out)


def _known_fields(cls, data: dict) -> dict:
    """``data`` if every key is a field of dataclass ``cls``; else :class:`InvalidOptionError` on the first other."""
    known = [f.name for f in fields(cls)]
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise InvalidOptionError(unknown[0], problem=f"is not a known field (known: {', '.join(known)})")
    return dict(data)


@dataclass
class Project:
    """A morph project: keyframes, morph settings and output options."""

    keyframes: list[KeyframeEntry] = field(default_factory=list)
    settings: MorphSettings = field(default_factory=MorphSettings)
    output: OutputOptions = field(default_factory=OutputOptions)

    def to_json(self, base_dir: str | os.PathLike[str] | None = None) -> str:
        """Serialise; image paths are made relative to ``base_dir`` when they lie below it."""

        def rel(p: Path) -> str:
            p = Path(p)
            if base_dir is not None:
                try:
                    return Path(os.path.relpath(p.resolve(), Path(base_dir).resolve())).as_posix()
                except ValueError:  # another drive on Windows
                    pass
            return p.as_posix()

        data = {
            "format": FORMAT,
            "version": VERSION,
            "keyframes": [
                {
                    "image": rel(k.image),
                    "time": k.time,
                    "hold": k.hold,
                    "ease": k.ease,
                    **({"ease_out": k.ease_out} if k.ease_out is not None else {}),
                    # written only where set, so a project without them opens in a shapemorph before them
                    **{name: getattr(k, name) for name in TCB_NAMES if getattr(k, name)},
                    "extraction": k.extraction.to_dict(),
                    **({"pins": [[list(a), list(b)] for a, b in k.pins]} if k.pins else {}),
                    **({"interior_pins": [[list(a), list(b)] for a, b in k.interior_pins]} if k.interior_pins else {}),
                    **({"boundary_pairs": _pairs_json(k.boundary_pairs)} if k.boundary_pairs else {}),
                    **({"edited_outline": [list(p) for p in k.edited_outline]} if k.edited_outline else {}),
                }
                for k in self.keyframes
            ],
            "settings": self.settings.to_dict(),
            "output": self.output.to_dict(),
        }
        return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


def _pairs_json(pairs: tuple) -> list:
    return [[None if side is None else list(side) for side in pair] for pair in pairs]


def save_project(project: Project, path: str | os.PathLike[str]) -> None:
    """Write ``project`` to ``path`` atomically (image paths relative to the file's folder)."""
    path = Path(path)
    try:
        write_text_atomic(path, project.to_json(base_dir=path.parent))
    except OSError as exc:
        raise ProjectFileError(f"cannot write project file {path}: {exc.strerror or exc}") from exc


# ---------------------------------------------------------------------------------------------- loading
def _bad(path, field_name, msg):
    return ProjectFileError(f"{path}: field '{field_name}' {msg}")


def _read_json(path: Path, limits: Limits = DEFAULT_LIMITS):
    """The JSON value of a project file: a regular file of at most ``limits.project_bytes``."""
    try:
        check_regular_file(path, "project file")
        text = read_bounded(path, limits.project_bytes, "project file").decode("utf-8")
    except InvalidInputError as exc:
        raise ProjectFileError(str(exc)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProjectFileError(f"cannot read project file {path}: {exc}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ProjectFileError(f"{path} is not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    except RecursionError:
        raise ProjectFileError(f"{path} is not a project file: its JSON is nested too deeply") from None
    except ValueError:  # an integer literal longer than Python converts (4300 digits)
        raise ProjectFileError(f"{path} is not a project file: it holds a number too long to read") from None


def _check_header(path: Path, data) -> None:
    if not isinstance(data, dict):
        raise ProjectFileError(f"{path}: a project file must hold a JSON object")
    if data.get("format") != FORMAT:
        raise _bad(
            path, "format", f'must be "{FORMAT}" (is this a shapemorph project?), got {_json(data.get("format"))}'
        )
    version = data.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise _bad(path, "version", f"must be an integer, got {_json(version)}")
    if version > VERSION:
        raise _bad(
            path, "version", f"is {version}, newer than this shapemorph understands ({VERSION}); update shapemorph"
        )
    if version < 1:
        raise _bad(path, "version", f"must be >= 1, got {version}")
    _object(path, data, "", ["format", "version", "keyframes", "settings", "output"])


def _object(path, value, where: str, known=None) -> dict:
    """``value`` if it is a JSON object (None reads as empty) whose keys are all ``known``."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise _bad(path, where.rstrip("."), f"must be an object, got {_json(value)}")
    unknown = sorted(set(value) - set(known or value))
    if unknown:
        raise _bad(path, f"{where}{unknown[0]}", f"is not a known field (known: {', '.join(known)})")
    return value


def _build(path, where: str, make):
    """``make()``, with an option error re-raised as a :class:`ProjectFileError` naming the field."""
    try:
        return make()
    except InvalidOptionError as exc:
        problem = exc.problem if exc.expected is None else f"must be {exc.expected}, got {_json(exc.value)}"
        raise _bad(path, f"{where}{exc.field}", problem) from None


def _json(value) -> str:
    """A value as it reads in the file (``"true"`` for a string, ``true`` for a bool), cut to one short line."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):
        return shown(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _keyframe(path: Path, i: int, entry) -> KeyframeEntry:
    pre = f"keyframes[{i}]."
    known = [
        "image",
        "time",
        "hold",
        "ease",
        "ease_out",
        *TCB_NAMES,
        "extraction",
        "pins",
        "interior_pins",
        "boundary_pairs",
        "edited_outline",
    ]
    entry = _object(path, entry, pre, known)
    image = entry.get("image")
    if not isinstance(image, str) or not image.strip():
        raise _bad(path, pre + "image", f"must be a file name, got {_json(image)}")
    time = entry.get("time")
    if time is not None:
        time = _build(path, pre, lambda: BOUNDS["time"].check(time))
    extraction = _object(path, entry.get("extraction"), pre + "extraction.")
    options = _build(path, pre + "extraction.", lambda: ExtractionOptions.from_dict(extraction))
    hold = _build(path, pre, lambda: BOUNDS["hold"].check(entry.get("hold", 0.0), "hold"))
    ease = _build(path, pre, lambda: BOUNDS["ease"].check(entry.get("ease", 1.0), "ease"))
    tcb = {
        name: _build(path, pre, lambda name=name: BOUNDS[name].check(entry.get(name, 0.0), name)) for name in TCB_NAMES
    }
    pins = _build(path, pre, lambda: checked_pins(entry.get("pins") or [], "pins"))
    inner = _build(path, pre, lambda: checked_pins(entry.get("interior_pins") or [], "interior_pins"))
    pairs = _build(path, pre, lambda: checked_boundary_pairs(entry.get("boundary_pairs") or [], "boundary_pairs"))
    ease_out = entry.get("ease_out")
    if ease_out is not None:
        ease_out = _build(path, pre, lambda: BOUNDS["ease"].check(ease_out, "ease_out"))
    edited = _build(path, pre, lambda: checked_outline_edit(entry.get("edited_outline") or [], "edited_outline"))
    img = Path(image)
    image_path = img if img.is_absolute() else path.parent / img
    return KeyframeEntry(
        image_path,
        time,
        options,
        hold,
        ease,
        pins,
        inner,
        **tcb,
        boundary_pairs=pairs,
        ease_out=ease_out,
        edited_outline=edited,
    )


def load_project(path: str | os.PathLike[str], limits: Limits = DEFAULT_LIMITS) -> Project:
    """Read and validate a project file; every problem is a :class:`ProjectFileError` naming the field.

    The values are checked by the option objects themselves (:class:`ExtractionOptions`,
    :class:`~shapes_core.settings.MorphSettings`, :class:`OutputOptions`, with the bounds of
    :data:`shapes_core.options.BOUNDS`), so a project file accepts and refuses what the command line does.
    Relative image paths are resolved against the project file's folder. The images themselves are not
    read here (a missing image is reported when the morph is built).
    """
    path = Path(path)
    data = _read_json(path, limits)
    _check_header(path, data)
    entries = data.get("keyframes")
    if not isinstance(entries, list):
        raise _bad(path, "keyframes", f"must be a list, got {_json(entries)}")
    if len(entries) > limits.keyframes:
        raise _bad(path, "keyframes", f"has {len(entries)} keyframes; a morph may have at most {limits.keyframes}")
    keyframes = [_keyframe(path, i, entry) for i, entry in enumerate(entries)]
    settings_data = _object(path, data.get("settings"), "settings.")
    settings = _build(path, "settings.", lambda: MorphSettings.from_dict(settings_data))
    output_data = _object(path, data.get("output"), "output.")
    output = _build(path, "output.", lambda: OutputOptions.from_dict(output_data))
    if settings.timing == "explicit":
        missing = [i for i, k in enumerate(keyframes) if k.time is None]
        if missing:
            raise _bad(path, f"keyframes[{missing[0]}].time", 'is needed when settings.timing is "explicit"')
    return Project(keyframes, settings, output)
