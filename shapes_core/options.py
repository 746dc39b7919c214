"""One table of the bounds of every user-facing option, read by every place that accepts one.

The command line (argparse types), the project file loader, the value objects (:class:`~.settings.MorphSettings`,
:class:`~.project.OutputOptions`, :class:`~.project.ExtractionOptions`) and the GUI's spin boxes all take their
ranges from :data:`BOUNDS`, so a value one of them accepts the others accept too, and every refusal says
the same thing (``"fps must be a number in 0.5..240, got 0.1"``).

A :class:`Bound` checks one value (:meth:`Bound.check`) and describes its range in words
(:meth:`Bound.describe`); :func:`check_colour` and :func:`check_choice` do the same for colours and names.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass
from typing import Any

from .errors import InvalidInputError, InvalidOptionError, shown
from .render.style import parse_color


@dataclass(frozen=True)
class Bound:
    """The range of one numeric option.

    Attributes
    ----------
    name : str
        The option's name in messages (and its field name in project files).
    integer : bool
        Whole numbers only (``3.0`` is accepted as 3, ``3.5`` is not).
    low, high : float
        Smallest and largest value.
    open_low, open_high : bool
        The end itself is excluded (``threshold`` is strictly between 0 and 1).
    unit : str
        Unit named in the description (``"pixels"``), or ``""``.
    """

    name: str
    integer: bool
    low: float
    high: float
    open_low: bool = False
    open_high: bool = False
    unit: str = ""

    def describe(self) -> str:
        """The range in words: ``"an integer in 1..100000"``, ``"a number strictly between 0 and 1"``."""
        kind = "an integer" if self.integer else "a number"
        low, high = _fmt(self.low), _fmt(self.high)
        if self.open_low and self.open_high:
            text = f"{kind} strictly between {low} and {high}"
        elif self.open_low:
            text = f"{kind} in ({low}, {high}]"
        elif self.open_high:
            text = f"{kind} in [{low}, {high})"
        else:
            text = f"{kind} in {low}..{high}"
        return f"{text} {self.unit}".rstrip()

    def accepts(self, value: object) -> bool:
        """Whether ``value`` (a number, not a bool) lies in the range."""
        if isinstance(value, bool) or not isinstance(value, (int, float)) and not hasattr(value, "__float__"):
            return False
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError):
            return False
        if not math.isfinite(v) or (self.integer and v != int(v)):
            return False
        above = v > self.low if self.open_low else v >= self.low
        below = v < self.high if self.open_high else v <= self.high
        return above and below

    def check(self, value: Any, name: str | None = None) -> int | float:
        """``value`` as an int or float if it is in the range, else :class:`InvalidInputError`.

        Parameters
        ----------
        value : object
            The value to check (bools, strings, NaN and infinities are refused).
        name : str, optional
            The name used in the message (default :attr:`name`; a project file passes the field path).
        """
        if not self.accepts(value):
            raise InvalidOptionError(name or self.name, self.describe(), value)
        return int(value) if self.integer else float(value)

    def parse(self, text: str) -> int | float:
        """``check`` of a command-line string (``"24"``, ``"12.5"``); raises :class:`InvalidInputError`."""
        try:
            value = int(text) if self.integer else float(text)
        except ValueError:
            try:
                value = float(text)  # "3.0" for an integer option: checked (and refused if 3.5)
            except ValueError:
                raise InvalidOptionError(self.name, self.describe(), text) from None
        return self.check(value)


def _fmt(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


#: every numeric option, by name
#: the quality of a video export when none is given (H.264 CRF 18, VP9 CRF 26; see shapes_core.export.video)
DEFAULT_VIDEO_QUALITY = 70

BOUNDS: dict[str, Bound] = {
    b.name: b
    for b in (
        # morph settings (MorphSettings)
        Bound("n_samples", True, 32, 2000),
        Bound("max_rotation", False, 1, 180, unit="degrees"),
        # output (OutputOptions, the GUI's timeline and export dialog, the CLI)
        Bound("frames", True, 1, 100000),
        Bound("fps", False, 0.5, 240),
        Bound("width", True, 1, 16384, unit="pixels"),
        Bound("height", True, 1, 16384, unit="pixels"),
        Bound("margin", True, 0, 4096, unit="pixels"),  # grows the output frame on every side
        Bound("gif_loop", True, 0, 65535),
        Bound("quality", True, 1, 100),  # video (H.264, VP9): constant quality, higher is better
        # extraction (ExtractionOptions, the keyframe panel, the CLI)
        Bound("threshold", False, 0, 1, open_low=True, open_high=True),
        Bound("smoothing", False, 0, 50, unit="pixels"),
        # a keyframe's explicit time
        Bound("time", False, -1e6, 1e6),
        # how long a keyframe holds still, and the velocity factor at it
        Bound("hold", False, 0, 1e6),
        Bound("ease", False, 0, 1),
        # the animator's spline controls at a keyframe (Kochanek-Bartels)
        Bound("tension", False, -1, 1),
        Bound("continuity", False, -1, 1),
        Bound("bias", False, -1, 1),
    )
}


def check_bool(value: object, name: str, allow_none: bool = False) -> bool | None:
    """``value`` if it is True or False (or None with ``allow_none``), else :class:`InvalidOptionError`."""
    if value is None and allow_none:
        return None
    if not isinstance(value, bool):
        raise InvalidOptionError(name, "true or false", value)
    return value


def check_choice(value: object, name: str, allowed: Collection[str]) -> str:
    """``value`` if it is one of ``allowed``, else :class:`InvalidOptionError` listing them."""
    if not isinstance(value, str) or value not in allowed:
        raise InvalidOptionError(name, f"one of {', '.join(allowed)}", value)
    return value


def check_colour(value: object, name: str, allow_none: bool = False) -> str | None:
    """A colour string as :func:`~shapes_core.render.style.parse_color` reads it (``"#rrggbb"`` or ``"#rrggbbaa"``),
    returned unchanged; None (no colour: no outline, a transparent background) only with ``allow_none``."""
    if value is None:
        if allow_none:
            return None
        raise InvalidOptionError(name, problem='must be a colour like "#ff8800", not null')
    expected = 'a colour like "#ff8800" or "#ff880080"'
    if not isinstance(value, str):
        raise InvalidOptionError(name, expected, value)
    try:
        parse_color(value, name=name)
    except InvalidInputError:
        raise InvalidOptionError(name, expected, value) from None
    return value


__all__ = ["BOUNDS", "Bound", "check_bool", "check_choice", "check_colour", "shown"]
