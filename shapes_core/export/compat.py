"""What an export format can hold of what the options ask for: the one place that decides it.

:func:`conflicts` compares the options of an export with its format's entry in the registry
(:class:`~shapes_core.export.registry.ExportFormat`): a frame rate faster than the format plays, a picture fill in a
format of outlines, a transparent background in a format without transparency or with 1-bit transparency. Each
:class:`Conflict` says whether the export cannot be made as asked (``blocking``) and words it for each audience:

* :func:`shapes_core.export.export` refuses a blocking one (:func:`check_compatible`; ``error``);
* ``shapemorph batch`` refuses it before any work is done (``app/cli/checks.py``; ``usage`` names the options);
* the export dialog shows every one as a note (``note``), and disables Export for a blocking one in what it
  would export (a picture fill it replaces by the fill colour in a format of outlines, as its note says).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..errors import ExportError, InvalidInputError

if TYPE_CHECKING:
    from .registry import ExportFormat

#: a frame rate faster than the format plays (blocking)
FPS = "fps"
#: a picture fill (``fill="image"``) in a format that stores outlines, not pixels (blocking)
PICTURE = "picture"
#: a transparent background in a format without transparency: it becomes white
OPAQUE = "opaque"
#: a transparent background in a format with 1-bit transparency: edges are thresholded
BINARY_ALPHA = "binary-alpha"

#: the raster formats, in words (the picture fill's messages)
RASTER_FORMATS = "GIF, APNG, WebP, PNG frames, MP4, WebM"


@dataclass(frozen=True)
class Conflict:
    """One thing a format cannot do as the options ask.

    Attributes
    ----------
    kind : str
        :data:`FPS`, :data:`PICTURE`, :data:`OPAQUE` or :data:`BINARY_ALPHA`.
    blocking : bool
        The export cannot be made as asked (it is refused); otherwise it is made differently (the note says how).
    note : str
        The export dialog's sentence.
    error : str
        The library's one-line message (``{path}`` stands for the target).
    usage : str
        The command line's one-line message (it names the options).
    """

    kind: str
    blocking: bool
    note: str
    error: str = ""
    usage: str = ""


def fps_conflict(name: str, fps: float, max_fps: float | None, reason: str = "") -> Conflict | None:
    """The :data:`FPS` conflict of playing ``fps`` in format ``name`` (e.g. ``'GIF'``), which plays at most
    ``max_fps`` (None: any) because of ``reason``; None when there is none."""
    if max_fps is None or not fps > max_fps:
        return None
    because = f": {reason}" if reason else ""
    return Conflict(
        FPS,
        True,
        note=f"{name} plays at most {max_fps:g} fps{f' ({reason})' if reason else ''}.",
        error=f"{name} cannot play at {fps:g} fps{because}; use fps <= {max_fps:g}, or MP4",
        usage=f"{name} cannot play at {fps:g} fps (at most {max_fps:g}); use a lower --fps, or MP4",
    )


def conflicts(
    fmt: ExportFormat, *, fps: float, picture: bool = False, transparent: bool = False
) -> tuple[Conflict, ...]:
    """What format ``fmt`` cannot do of what the options ask for (in the order the export dialog shows them).

    Parameters
    ----------
    fmt : ExportFormat
    fps : float
        Frames per second (a checked number).
    picture : bool, optional
        The frames are to be filled with the keyframes' pictures.
    transparent : bool, optional
        The background is to be transparent.

    Returns
    -------
    tuple of Conflict
    """
    name = fmt.key.upper()
    found: list[Conflict] = []
    too_fast = fps_conflict(name, fps, fmt.max_fps, fmt.max_fps_reason)
    if too_fast is not None:
        found.append(too_fast)
    if transparent and fmt.transparency and not fmt.partial_alpha:
        found.append(
            Conflict(
                BINARY_ALPHA, False, note=f"{name} transparency is 1-bit: edges are not antialiased against the page."
            )
        )
    if transparent and fmt.colours and not fmt.transparency:
        found.append(Conflict(OPAQUE, False, note=f"{name} has no transparency: the background will be white."))
    if picture and not fmt.raster:
        found.append(
            Conflict(
                PICTURE,
                True,
                note=f"{name} stores outlines, not pixels: its frames are filled with the colour.",
                error=f"cannot export to {{path}}: {fmt.label} stores outlines, not pixels, so it cannot show the "
                f"picture fill; use a raster format ({RASTER_FORMATS}) or a flat fill colour",
                usage=f"--fill image needs a raster format ({RASTER_FORMATS}); {fmt.label} stores outlines",
            )
        )
    return tuple(found)


def check_compatible(fmt: ExportFormat, path: object, *, fps: float, picture: bool = False) -> None:
    """Refuse an export that :func:`conflicts` blocks.

    Raises
    ------
    InvalidInputError
        A frame rate the format cannot play.
    ExportError
        A picture fill in a format of outlines.
    """
    for conflict in conflicts(fmt, fps=fps, picture=picture):
        if conflict.blocking:
            error = InvalidInputError if conflict.kind == FPS else ExportError
            raise error(conflict.error.replace("{path}", str(path)))


__all__ = [
    "BINARY_ALPHA",
    "FPS",
    "OPAQUE",
    "PICTURE",
    "RASTER_FORMATS",
    "Conflict",
    "check_compatible",
    "conflicts",
    "fps_conflict",
]
