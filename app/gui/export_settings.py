"""What the export dialog decides, as plain data (remembered between runs through QSettings as a dict)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class ExportFormat:
    """One entry of the export dialog's format list."""

    key: str            # 'gif', 'png', 'mp4', 'svg', 'json', 'npz'
    label: str
    suffix: str         # '' for a folder of numbered files
    transparency: bool  # the format can have a transparent background
    loops: bool         # the format has a loop count
    colours: bool       # the format draws colours (JSON/NPZ store outlines only)


FORMATS = (
    ExportFormat("gif", "GIF animation", ".gif", True, True, True),
    ExportFormat("png", "PNG sequence (folder)", "", True, False, True),
    ExportFormat("mp4", "MP4 video", ".mp4", False, False, True),
    ExportFormat("svg", "SVG (animated)", ".svg", True, True, True),
    ExportFormat("json", "JSON outlines", ".json", False, False, False),
    ExportFormat("npz", "NPZ outlines (NumPy)", ".npz", False, False, False),
)
FORMAT_BY_KEY = {f.key: f for f in FORMATS}


def path_for_format(path: str, key: str) -> str:
    """``path`` with the extension of format ``key`` (a PNG sequence is a folder: no extension)."""
    if not path:
        return path
    p = Path(path)
    fmt = FORMAT_BY_KEY[key]
    known = {f.suffix for f in FORMATS if f.suffix}
    if p.suffix.lower() in known:
        p = p.with_suffix("")
    return str(p) + fmt.suffix


@dataclass(frozen=True)
class ExportSettings:
    """Everything the export dialog asks for.

    Attributes
    ----------
    format : str
        Key of :data:`FORMATS`.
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
    outline : str or None
    ping_pong : bool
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
    fill: str = "#1f4e9c"
    outline: str | None = None
    ping_pong: bool = False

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
    def from_dict(cls, data) -> "ExportSettings":
        """Build from a stored dict, ignoring unknown keys and values of the wrong type."""
        defaults = cls()
        kwargs = {}
        for f in dataclasses.fields(cls):
            if not isinstance(data, dict) or f.name not in data:
                continue
            value, default = data[f.name], getattr(defaults, f.name)
            if default is None or value is None:
                if f.name in ("background", "outline") and (value is None or isinstance(value, str)):
                    kwargs[f.name] = value
                continue
            try:
                kwargs[f.name] = type(default)(value) if not isinstance(default, bool) else \
                    (value if isinstance(value, bool) else str(value).lower() == "true")
            except (TypeError, ValueError):
                pass
        if kwargs.get("format") not in FORMAT_BY_KEY:
            kwargs.pop("format", None)
        return cls(**kwargs)
