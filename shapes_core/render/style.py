"""How outlines are drawn: colours (:func:`parse_color`), the default fill and :class:`RenderStyle`.

This module imports nothing of the rasterisers, so the option table (:mod:`shapes_core.options`) and the project
files (:mod:`shapes_core.project`) can read colours and styles without loading Skia.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, cast

import numpy as np

from ..errors import InvalidInputError

#: An RGBA colour, each channel an int in 0..255.
RGBA = tuple[int, int, int, int]
#: A colour as :func:`parse_color` reads it: ``'#rrggbb'``, ``'#rrggbbaa'``, or 3 or 4 ints in 0..255.
ColorLike = str | tuple[int, ...] | list[int] | np.ndarray

#: how several boundaries (parts and holes) fill: SVG's ``fill-rule`` values
FillRule = Literal["non-zero", "even-odd"]
FILL_RULES: tuple[str, ...] = ("non-zero", "even-odd")

#: the one default fill colour of a morph (render style, project files, the command line, the GUI)
DEFAULT_FILL = "#1f4e9c"

_HEX_COLOUR = re.compile(r"#([0-9a-fA-F]{6}|[0-9a-fA-F]{8})")


def parse_color(value: ColorLike, *, name: str = "colour") -> RGBA:
    """Parse a colour into an RGBA tuple of ints in 0..255.

    Parameters
    ----------
    value : str or sequence of int
        ``'#rrggbb'`` (opaque), ``'#rrggbbaa'``, or a tuple/list of 3 (opaque) or 4 integers in 0..255.
    name : str, optional
        Name of the parameter, used in the error message.

    Returns
    -------
    tuple of 4 int
        ``(r, g, b, a)``, each in 0..255.

    Raises
    ------
    InvalidInputError
        If ``value`` is not one of the accepted forms.

    Examples
    --------
    >>> parse_color('#ff8000')
    (255, 128, 0, 255)
    >>> parse_color((0, 0, 255, 128))
    (0, 0, 255, 128)
    """
    expected = "'#rrggbb', '#rrggbbaa' or a tuple of 3 or 4 integers in 0..255"
    if isinstance(value, str):
        if not _HEX_COLOUR.fullmatch(value.strip()):
            raise InvalidInputError(f"{name} must be {expected}; got {value!r}")
        digits = value.strip()[1:]
        channels = [int(digits[k : k + 2], 16) for k in range(0, len(digits), 2)]
    elif isinstance(value, (tuple, list, np.ndarray)):
        channels = list(value)
        ok = len(channels) in (3, 4) and all(
            isinstance(c, (int, np.integer)) and not isinstance(c, bool) and 0 <= c <= 255 for c in channels
        )
        if not ok:
            raise InvalidInputError(f"{name} must be {expected}; got {value!r}")
        channels = [int(c) for c in channels]
    else:
        raise InvalidInputError(f"{name} must be {expected}; got {value!r}")
    if len(channels) == 3:
        channels.append(255)
    r, g, b, a = channels
    return r, g, b, a


def color_to_hex(color: RGBA) -> str:
    """Format an RGBA colour as ``'#rrggbb'``.

    Parameters
    ----------
    color : tuple of 4 int
        ``(r, g, b, a)``, each in 0..255.

    Returns
    -------
    str
        ``'#rrggbb'``; the alpha channel is dropped.
    """
    return "#{:02x}{:02x}{:02x}".format(*color[:3])


@dataclass(frozen=True)
class RenderStyle:
    """How outlines are drawn.

    Colours may be given as ``'#rrggbb'``, ``'#rrggbbaa'`` or tuples of 3 or 4 ints in 0..255; they are
    stored as RGBA tuples.

    Attributes
    ----------
    fill : RGBA
        Fill colour of the shape. Default :data:`DEFAULT_FILL` (``'#1f4e9c'``).
    outline : RGBA or None
        Outline (stroke) colour, or None for no outline. Default None.
    outline_width : float
        Outline width in output pixels, centred on the polygon edges. Default 2.0.
    background : RGBA or None
        Background colour, or None for a transparent background. Default opaque white.
    supersample : int
        Scanlines per pixel row of the outline drawn by the exact reference rasteriser of the tests and
        benchmarks (``tests/reference_raster.py``; 1..32; its fill is always exact). The frames' own rasteriser
        (:mod:`shapes_core.render.raster`) does not read it. Default 5.
    fill_rule : {"non-zero", "even-odd"}
        How the boundaries of a frame with several parts and holes fill (one outline fills alike with both).
        Default "non-zero" (SVG's default).

    Raises
    ------
    InvalidInputError
        On a bad colour, a negative or non-finite ``outline_width``, or ``supersample`` outside 1..32.
    """

    # the defaults are ColorLike strings, like any colour given: __post_init__ stores them as RGBA
    fill: RGBA = cast(RGBA, DEFAULT_FILL)
    outline: RGBA | None = None
    outline_width: float = 2.0
    background: RGBA | None = cast(RGBA, "#ffffff")
    supersample: int = 5
    fill_rule: FillRule = "non-zero"

    if TYPE_CHECKING:  # what the generated __init__ accepts: colours as any ColorLike

        def __init__(
            self,
            fill: ColorLike = DEFAULT_FILL,
            outline: ColorLike | None = None,
            outline_width: float = 2.0,
            background: ColorLike | None = "#ffffff",
            supersample: int = 5,
            fill_rule: FillRule = "non-zero",
        ) -> None: ...

    def __post_init__(self) -> None:
        object.__setattr__(self, "fill", parse_color(self.fill, name="fill"))
        if self.outline is not None:
            object.__setattr__(self, "outline", parse_color(self.outline, name="outline"))
        if self.background is not None:
            object.__setattr__(self, "background", parse_color(self.background, name="background"))
        width = self.outline_width
        if (
            isinstance(width, bool)
            or not isinstance(width, (int, float, np.number))
            or not (np.isfinite(width) and width >= 0)
        ):
            raise InvalidInputError(f"outline_width must be a finite number >= 0 (pixels); got {width!r}")
        object.__setattr__(self, "outline_width", float(width))
        ss = self.supersample
        if isinstance(ss, bool) or not isinstance(ss, (int, np.integer)) or not 1 <= ss <= 32:
            raise InvalidInputError(f"supersample must be an integer in 1..32; got {ss!r}")
        object.__setattr__(self, "supersample", int(ss))
        if self.fill_rule not in FILL_RULES:
            raise InvalidInputError(f"fill_rule must be one of {', '.join(FILL_RULES)}; got {self.fill_rule!r}")

    @property
    def transparent(self) -> bool:
        """True when the background is transparent (``background is None``)."""
        return self.background is None


def validate_style(style: RenderStyle | None) -> RenderStyle:
    """Check a render style: ``None`` gives the default ``RenderStyle()``; anything else must be a RenderStyle.

    Parameters
    ----------
    style : RenderStyle or None

    Returns
    -------
    RenderStyle

    Raises
    ------
    InvalidInputError
        If ``style`` is neither None nor a :class:`RenderStyle`.
    """
    if style is None:
        return RenderStyle()
    if not isinstance(style, RenderStyle):
        raise InvalidInputError(f"style must be a RenderStyle; got {type(style).__name__}")
    return style


__all__ = [
    "DEFAULT_FILL",
    "FILL_RULES",
    "RGBA",
    "FillRule",
    "ColorLike",
    "RenderStyle",
    "color_to_hex",
    "parse_color",
    "validate_style",
]
