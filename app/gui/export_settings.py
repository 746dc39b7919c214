"""What the export dialog decides, as plain data (remembered between runs through QSettings as a dict)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from shapes_core.errors import InvalidInputError, InvalidOptionError
from shapes_core.export import ExportFormat, path_formats
from shapes_core.export.compat import PICTURE, conflicts
from shapes_core.options import BOUNDS, DEFAULT_VIDEO_QUALITY, check_bool, check_colour
from shapes_core.project import IMAGE_FILL, OutputOptions
from shapes_core.render.style import DEFAULT_FILL

#: The dialog's formats by key: the formats of the export registry that a path selects
#: (:func:`shapes_core.export.path_formats`), in the registry's order.
FORMAT_BY_KEY = {f.key: f for f in path_formats()}


def format_label(fmt: ExportFormat) -> str:
    """The dialog's name for a format, e.g. ``'GIF animation'``, ``'PNG sequence (folder)'``."""
    return f"{fmt.label} (folder)" if fmt.folder else fmt.label


def path_for_format(path: str, key: str) -> str:
    """``path`` with the extension of format ``key`` (a PNG sequence is a folder: no extension)."""
    if not path:
        return path
    p = Path(path)
    fmt = FORMAT_BY_KEY[key]
    known = {f.suffix for f in FORMAT_BY_KEY.values() if f.suffix}
    if p.suffix.lower() in known:
        p = p.with_suffix("")
    return str(p) + fmt.suffix


@dataclass(frozen=True)
class ExportSettings:
    """Everything the export dialog asks for.

    Attributes
    ----------
    format : str
        Key of :data:`FORMAT_BY_KEY` (a format of the export registry).
    path : str
        Target file (or folder for a PNG sequence).
    start, stop : int
        Frame range, Python slice convention (``start <= k < stop``, 0-based).
    width, height : int
        Output size in pixels.
    fps : float
    gif_loop : int
        Number of plays, 0 = forever.
    background : str or None
        ``'#rrggbb'``, or None for transparent.
    fill : str
        ``'#rrggbb'``, or ``'image'`` (:data:`~shapes_core.project.IMAGE_FILL`): the keyframes' pictures, for the
        raster formats.
    outline : str or None
    ping_pong : bool
    quality : int
        Video quality 1..100 (MP4, WebM).
    margin : int
        Pixels added to the morph's frame on every side before it is scaled to ``width`` x ``height``
        (:attr:`shapes_core.project.OutputOptions.margin`).
    """

    format: str = "gif"
    path: str = ""
    start: int = 0
    stop: int = 120
    width: int = 400
    height: int = 400
    fps: float = 24.0
    gif_loop: int = 0
    background: str | None = "#ffffff"
    fill: str = DEFAULT_FILL
    outline: str | None = None
    ping_pong: bool = False
    quality: int = DEFAULT_VIDEO_QUALITY
    margin: int = 0

    def __post_init__(self):
        frames = BOUNDS["frames"]
        start = _check(frames.check, self.start + 1, "start") - 1  # frames are shown counted from 1
        stop = _check(frames.check, self.stop, "stop")
        if start >= stop:
            raise InvalidOptionError("start", f"before stop ({stop})", start)
        for name in ("width", "height", "fps", "gif_loop", "quality", "margin"):
            object.__setattr__(self, name, BOUNDS[name].check(getattr(self, name)))
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "stop", stop)
        if self.fill != IMAGE_FILL:
            check_colour(self.fill, "fill")
        check_colour(self.outline, "outline", allow_none=True)
        check_colour(self.background, "background", allow_none=True)
        check_bool(self.ping_pong, "ping_pong")

    @property
    def picture(self) -> bool:
        """Whether the frames are filled with the keyframes' pictures (asked for, and the format can show them:
        :func:`shapes_core.export.compat.conflicts`)."""
        if self.fill != IMAGE_FILL:
            return False
        return all(c.kind != PICTURE for c in conflicts(FORMAT_BY_KEY[self.format], fps=self.fps, picture=True))

    def output_fields(self) -> dict:
        """The fields shared with the project's output options (:data:`OUTPUT_FIELDS`), by name."""
        return {name: getattr(self, name) for name in OUTPUT_FIELDS}

    def output_options(self) -> OutputOptions:
        """What the export writes, as the project's :class:`~shapes_core.project.OutputOptions`: the size, and
        the fill colour where the format cannot show the pictures (the dialog's note says so).

        Raises
        ------
        InvalidOptionError
            A field the output options refuse (bad colours).
        """
        fields = self.output_fields()
        if fields["fill"] == IMAGE_FILL and not self.picture:
            fields["fill"] = DEFAULT_FILL
        return OutputOptions(size=(self.width, self.height), **fields)

    @classmethod
    def for_output(cls, output: OutputOptions, size: tuple[int, int], **fields) -> ExportSettings:
        """Settings of the project's output options ``output`` (:data:`OUTPUT_FIELDS`) at ``size``, with the
        other ``fields`` (format, path, range) given."""
        shared = {name: getattr(output, name) for name in OUTPUT_FIELDS}
        return cls(width=int(size[0]), height=int(size[1]), **shared, **fields)

    @property
    def n_frames(self) -> int:
        """Frames written, ping-pong included."""
        n = max(0, self.stop - self.start)
        return n + max(0, n - 2) if self.ping_pong and n > 2 else n

    @property
    def duration(self) -> float:
        """Seconds the animation lasts."""
        return self.n_frames / self.fps if self.fps > 0 else 0.0

    def to_dict(self) -> dict:
        """Plain dict (for QSettings)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data) -> ExportSettings:
        """Build from a stored dict, ignoring unknown keys and values that are not valid (a remembered choice
        from an older version must never stop the dialog from opening)."""
        kwargs: dict = {}
        if not isinstance(data, dict):
            return cls()
        defaults = cls()
        for f in dataclasses.fields(cls):
            if f.name not in data:
                continue
            value = _stored(data[f.name], getattr(defaults, f.name))
            try:
                cls(**{**kwargs, f.name: value})
            except (InvalidInputError, TypeError, ValueError):
                continue
            kwargs[f.name] = value
        if kwargs.get("format") not in FORMAT_BY_KEY:
            kwargs.pop("format", None)
        return cls(**kwargs)


#: The export settings that are the project's output options too (:class:`~shapes_core.project.OutputOptions`),
#: in its order: fps, colours, GIF loop, ping-pong, quality, margin. Read from both classes, so a new output
#: option is listed nowhere else; the size is the settings' ``width`` and ``height``.
OUTPUT_FIELDS = tuple(
    f.name for f in dataclasses.fields(OutputOptions) if f.name in {g.name for g in dataclasses.fields(ExportSettings)}
)


def _stored(value, default):
    """A value as QSettings gives it back (some platforms store everything as text) in the default's type."""
    if value is None or default is None:
        return value
    if isinstance(default, bool):
        return value if isinstance(value, bool) else str(value).lower() == "true"
    try:
        return type(default)(value)
    except (TypeError, ValueError):
        return value


def _check(check, value, name):
    """``check(value, name)`` for an int (a bool or a float is not a frame number)."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidOptionError(name, "a whole frame number", value)
    return check(value, name)
