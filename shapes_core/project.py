"""Project files: versioned JSON holding everything needed to reproduce a morph.

Format (version 1)::

    {
      "format": "shapemorph-project",
      "version": 1,
      "keyframes": [
        {"image": "rabbit.png", "time": 0.0,
         "extraction": {"threshold": null, "invert": null, "smoothing": 1.0, "mirror": false}},
        ...
      ],
      "settings": {"n_samples": 200, "elastic": true, "pose": "keep", "directions": "bisector",
                   "timing": "uniform", "loop": false, "max_rotation": 45.0},
      "output": {"frames": 120, "fps": 24.0, "size": null, "fill": "#1f4e9c", "outline": null,
                 "background": "#ffffff", "gif_loop": 0, "ping_pong": false}
    }

Image paths are stored relative to the project file's folder when possible, so a project folder can be
moved. ``time`` is used when ``settings.timing`` is ``"explicit"`` (null otherwise allowed).
``extraction.mirror`` (default false, so files written before it existed load unchanged) flips the keyframe
image left-right before its outline is extracted (see :mod:`shapes_core.mirror`).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .atomic import write_text_atomic
from .errors import InvalidInputError, ProjectFileError
from .settings import MorphSettings

FORMAT = "shapemorph-project"
VERSION = 1


@dataclass
class ExtractionOptions:
    """Per-keyframe contour extraction options (see :func:`shapes_core.contours.extract_contour`)."""

    threshold: float | None = None
    invert: bool | None = None
    smoothing: float = 1.0
    #: Flip the image left-right before extraction (a keyframe that faces the other way).
    mirror: bool = False


@dataclass
class KeyframeEntry:
    """One keyframe of a project: an image file, an optional explicit time, extraction options."""

    image: Path
    time: float | None = None
    extraction: ExtractionOptions = field(default_factory=ExtractionOptions)


@dataclass
class OutputOptions:
    """How a project renders: frame count, fps, size (None = first keyframe image's size), colours."""

    frames: int = 120
    fps: float = 24.0
    size: tuple[int, int] | None = None
    fill: str = "#1f4e9c"
    outline: str | None = None
    background: str | None = "#ffffff"
    gif_loop: int = 0
    ping_pong: bool = False


@dataclass
class Project:
    """A morph project: keyframes, morph settings and output options."""

    keyframes: list[KeyframeEntry] = field(default_factory=list)
    settings: MorphSettings = field(default_factory=MorphSettings)
    output: OutputOptions = field(default_factory=OutputOptions)

    def to_json(self, base_dir=None) -> str:
        """Serialise; image paths are made relative to ``base_dir`` when they lie below it."""
        def rel(p: Path) -> str:
            p = Path(p)
            if base_dir is not None:
                try:
                    return Path(os.path.relpath(p.resolve(), Path(base_dir).resolve())).as_posix()
                except ValueError:   # another drive on Windows
                    pass
            return p.as_posix()

        out = asdict(self.output)
        out["size"] = list(self.output.size) if self.output.size else None
        data = {
            "format": FORMAT,
            "version": VERSION,
            "keyframes": [{"image": rel(k.image), "time": k.time, "extraction": asdict(k.extraction)}
                          for k in self.keyframes],
            "settings": self.settings.to_dict(),
            "output": out,
        }
        return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


def save_project(project: Project, path) -> None:
    """Write ``project`` to ``path`` atomically (image paths relative to the file's folder)."""
    path = Path(path)
    try:
        write_text_atomic(path, project.to_json(base_dir=path.parent))
    except OSError as exc:
        raise ProjectFileError(f"cannot write project file {path}: {exc.strerror or exc}") from exc


# ---------------------------------------------------------------------------------------------- loading
def _bad(path, field_name, msg):
    return ProjectFileError(f"{path}: field '{field_name}' {msg}")


def _expect(path, obj, name, types, allow_none=False):
    value = obj.get(name.rsplit(".", 1)[-1])
    if value is None and allow_none:
        return None
    if isinstance(value, bool) and bool not in (types if isinstance(types, tuple) else (types,)):
        raise _bad(path, name, f"must be {_type_name(types)}, got {json.dumps(value)}")
    if not isinstance(value, types):
        raise _bad(path, name, f"must be {_type_name(types)}, got {json.dumps(value)}")
    return value


def _type_name(types):
    names = {int: "an integer", float: "a number", str: "a string", bool: "true or false", list: "a list",
             dict: "an object"}
    types = types if isinstance(types, tuple) else (types,)
    return " or ".join(dict.fromkeys(names.get(t, t.__name__) for t in types))


def _check_keys(path, obj, prefix, allowed):
    unknown = sorted(set(obj) - set(allowed))
    if unknown:
        raise _bad(path, f"{prefix}{unknown[0]}", f"is not a known field (known: {', '.join(allowed)})")


def load_project(path) -> Project:
    """Read and validate a project file; every problem is a :class:`ProjectFileError` naming the field.

    Relative image paths are resolved against the project file's folder. The images themselves are not
    read here (a missing image is reported when the morph is built).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProjectFileError(f"project file not found: {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProjectFileError(f"cannot read project file {path}: {exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ProjectFileError(f"{path} is not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") \
            from None
    if not isinstance(data, dict):
        raise ProjectFileError(f"{path}: a project file must hold a JSON object")
    if data.get("format") != FORMAT:
        raise _bad(path, "format", f"must be \"{FORMAT}\" (is this a shapemorph project?), got "
                                   f"{json.dumps(data.get('format'))}")
    version = data.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise _bad(path, "version", f"must be an integer, got {json.dumps(version)}")
    if version > VERSION:
        raise _bad(path, "version", f"is {version}, newer than this shapemorph understands ({VERSION}); "
                                    "update shapemorph")
    if version < 1:
        raise _bad(path, "version", f"must be >= 1, got {version}")
    _check_keys(path, data, "", ["format", "version", "keyframes", "settings", "output"])

    entries = _expect(path, data, "keyframes", list)
    keyframes = []
    for i, entry in enumerate(entries):
        pre = f"keyframes[{i}]"
        if not isinstance(entry, dict):
            raise _bad(path, pre, f"must be an object, got {json.dumps(entry)}")
        _check_keys(path, entry, pre + ".", ["image", "time", "extraction"])
        image = _expect(path, entry, pre + ".image", str)
        if not image.strip():
            raise _bad(path, pre + ".image", "must not be empty")
        time = _expect(path, entry, pre + ".time", (int, float), allow_none=True)
        if time is not None and not math.isfinite(time):
            raise _bad(path, pre + ".time", f"must be a finite number, got {time}")
        ex = entry.get("extraction", {}) or {}
        if not isinstance(ex, dict):
            raise _bad(path, pre + ".extraction", f"must be an object, got {json.dumps(ex)}")
        _check_keys(path, ex, pre + ".extraction.", ["threshold", "invert", "smoothing", "mirror"])
        thr = _expect(path, ex, pre + ".extraction.threshold", (int, float), allow_none=True)
        if thr is not None and not 0 <= thr <= 1:
            raise _bad(path, pre + ".extraction.threshold", f"must be between 0 and 1, got {thr}")
        inv = _expect(path, ex, pre + ".extraction.invert", bool, allow_none=True)
        smooth = ex.get("smoothing", 1.0)
        if isinstance(smooth, bool) or not isinstance(smooth, (int, float)) or not 0 <= smooth <= 20:
            raise _bad(path, pre + ".extraction.smoothing", f"must be a number in 0..20, got {json.dumps(smooth)}")
        mirror = ex.get("mirror", False)
        if not isinstance(mirror, bool):
            raise _bad(path, pre + ".extraction.mirror", f"must be true or false, got {json.dumps(mirror)}")
        img = Path(image)
        if not img.is_absolute():
            img = path.parent / img
        keyframes.append(KeyframeEntry(img, None if time is None else float(time),
                                       ExtractionOptions(None if thr is None else float(thr), inv, float(smooth),
                                                         mirror)))

    settings_data = data.get("settings", {}) or {}
    if not isinstance(settings_data, dict):
        raise _bad(path, "settings", "must be an object")
    try:
        settings = MorphSettings.from_dict(settings_data)
    except InvalidInputError as exc:
        raise ProjectFileError(f"{path}: field 'settings': {exc}") from None

    out = data.get("output", {}) or {}
    if not isinstance(out, dict):
        raise _bad(path, "output", "must be an object")
    names = list(OutputOptions.__dataclass_fields__)
    _check_keys(path, out, "output.", names)
    defaults = OutputOptions()
    frames = out.get("frames", defaults.frames)
    if isinstance(frames, bool) or not isinstance(frames, int) or not 1 <= frames <= 100000:
        raise _bad(path, "output.frames", f"must be an integer in 1..100000, got {json.dumps(frames)}")
    fps = out.get("fps", defaults.fps)
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not 0 < fps <= 240:
        raise _bad(path, "output.fps", f"must be a number in (0, 240], got {json.dumps(fps)}")
    size = out.get("size", None)
    if size is not None:
        if (not isinstance(size, list) or len(size) != 2
                or not all(isinstance(s, int) and not isinstance(s, bool) and 1 <= s <= 16384 for s in size)):
            raise _bad(path, "output.size", f"must be [width, height] in pixels (1..16384) or null, got "
                                            f"{json.dumps(size)}")
        size = (size[0], size[1])
    colours = {}
    for name in ("fill", "outline", "background"):
        value = out.get(name, getattr(defaults, name))
        if value is not None and not isinstance(value, str):
            raise _bad(path, f"output.{name}", f"must be a colour string like \"#ff8800\" or null, got "
                                               f"{json.dumps(value)}")
        colours[name] = value
    if colours["fill"] is None:
        raise _bad(path, "output.fill", "must be a colour string, not null")
    gif_loop = out.get("gif_loop", defaults.gif_loop)
    if isinstance(gif_loop, bool) or not isinstance(gif_loop, int) or not 0 <= gif_loop <= 65535:
        raise _bad(path, "output.gif_loop", f"must be an integer in 0..65535 (0 = forever), got "
                                            f"{json.dumps(gif_loop)}")
    ping_pong = out.get("ping_pong", defaults.ping_pong)
    if not isinstance(ping_pong, bool):
        raise _bad(path, "output.ping_pong", f"must be true or false, got {json.dumps(ping_pong)}")
    output = OutputOptions(frames, float(fps), size, colours["fill"], colours["outline"], colours["background"],
                           gif_loop, ping_pong)
    project = Project(keyframes, settings, output)
    if settings.timing == "explicit":
        missing = [i for i, k in enumerate(keyframes) if k.time is None]
        if missing:
            raise _bad(path, f"keyframes[{missing[0]}].time", "is needed when settings.timing is \"explicit\"")
    return project
