"""The argparse types of the option values: each parses one value or says, in one line, what it expected.

The bounds are those of the project file (:data:`shapes_core.options.BOUNDS`), so the command line and a
project accept the same values.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from shapes_core.errors import ShapeMorphError


def bounded(name: str) -> Callable[[str], Any]:
    """An argparse type for the option ``name`` of :data:`shapes_core.options.BOUNDS`.

    Parameters
    ----------
    name : str
        The option's key in the bounds table (``"fps"``, ``"frames"``, ...).

    Returns
    -------
    callable (str) -> int or float
        Raises :class:`argparse.ArgumentTypeError` naming the bounds for a value outside them.
    """
    from shapes_core.options import BOUNDS

    bound = BOUNDS[name]

    def parse(text):
        try:
            return bound.parse(text)
        except ShapeMorphError:
            raise argparse.ArgumentTypeError(f"expected {bound.describe()}, got {text!r}") from None

    parse.__name__ = name  # argparse names the type in its messages
    return parse


def colour(allow_none: bool, image: bool = False) -> Callable[[str], str]:
    """An argparse type for a colour like ``#ff8800`` or ``#ff880080``.

    Parameters
    ----------
    allow_none : bool
        Also accept ``none`` / ``transparent`` (no colour), given as ``"none"``.
    image : bool
        Also accept ``image`` (the picture fill), given as ``"image"``.
    """
    from shapes_core.options import check_colour

    def parse(text):
        if allow_none and text.lower() in ("none", "transparent"):
            return "none"
        if image and text.lower() == "image":
            return "image"
        try:
            return check_colour(text, "colour")
        except ShapeMorphError:
            raise argparse.ArgumentTypeError(f"expected a colour like '#ff8800' or '#ff880080', got {text!r}") from None

    parse.__name__ = "colour"
    return parse


def frame_size(text: str) -> tuple[int, int]:
    """``--size`` values: ``WIDTHxHEIGHT`` within the bounds of ``width`` and ``height``."""
    from shapes_core.options import BOUNDS

    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT like 640x480, got {text!r}") from None
    width, height = BOUNDS["width"], BOUNDS["height"]
    if not (width.accepts(w) and height.accepts(h)):
        raise argparse.ArgumentTypeError(
            f"size must be between {width.low:g}x{height.low:g} and {width.high:g}x{height.high:g}, got {text!r}"
        )
    return (w, h)


def output_path(text: str) -> Path:
    """``-o`` values: a path, never empty (an empty path would write into the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("the output path is empty")
    return Path(text)


def keyframe_times(text: str) -> list[float]:
    """``--times`` values: comma-separated times, each within the bounds of ``time``."""
    from shapes_core.options import BOUNDS

    try:
        return [BOUNDS["time"].parse(t) for t in text.split(",")]
    except ShapeMorphError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated times like 0,1,2.5, each {BOUNDS['time'].describe()}, got {text!r}"
        ) from None


def keyframe_numbers(text: str) -> list[int]:
    """``--mirror`` values: 1-based keyframe numbers, one or a comma list (``2`` or ``2,4``)."""
    parts = [t.strip() for t in text.split(",")]
    try:
        numbers = [int(t) for t in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected keyframe numbers like 2 or 2,4 (counted from 1), got {text!r}"
        ) from None
    if any(n < 1 for n in numbers):
        raise argparse.ArgumentTypeError(f"keyframes are numbered from 1, got {text!r}")
    return numbers


def positive(kind: type[int] | type[float], what: str) -> Callable[[str], Any]:
    """An argparse type for a limit: a positive finite ``kind`` (int or float); ``what`` names it in messages."""

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            value = None
        if value is None or not 0 < value < float("inf"):
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
        return value

    parse.__name__ = what
    return parse


__all__ = ["bounded", "colour", "frame_size", "keyframe_numbers", "keyframe_times", "output_path", "positive"]
