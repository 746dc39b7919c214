"""Outlines -> RGBA frames: the style, the flat-colour frames and the picture morph.

Modules
-------
* :mod:`.style`: colours, :data:`DEFAULT_FILL` and :class:`RenderStyle` (imports no rasteriser);
* :mod:`.validate`: the checks of an output size and of outlines;
* :mod:`.fit`: outlines in any coordinates mapped into an output frame;
* :mod:`.frames`: outlines -> frames (:func:`render_frame`, :func:`render_frames`, :func:`iter_frames`);
* :mod:`.raster`: the Skia rasteriser the frames are drawn with;
* :mod:`.mesh`: the warp mesh of a keyframe's picture;
* :mod:`.texture`: the picture morph (``fill="image"``): keyframe pictures warped and blended;
* :mod:`.texture_pins`: interior pins of the picture morph.

The style's names are imported with the package; the others when first used (:pep:`562`), so that a module
needing only the style (:mod:`shapes_core.options`, :mod:`shapes_core.project`) does not load the rasteriser.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .style import DEFAULT_FILL, RGBA, ColorLike, RenderStyle, color_to_hex, parse_color, validate_style

if TYPE_CHECKING:
    from .fit import fit_outlines_to_size
    from .frames import iter_checked_frames, iter_frames, render_frame, render_frames
    from .texture import KeyframePictures, TexturePainter, keyframe_pictures, texture_painter, warp_texture
    from .texture_pins import InteriorPinError
    from .validate import validate_outlines, validate_size

#: the module of each name imported when first used
_LAZY = {
    "fit_outlines_to_size": "fit",
    "iter_checked_frames": "frames",
    "iter_frames": "frames",
    "render_frame": "frames",
    "render_frames": "frames",
    "KeyframePictures": "texture",
    "TexturePainter": "texture",
    "keyframe_pictures": "texture",
    "texture_painter": "texture",
    "warp_texture": "texture",
    "InteriorPinError": "texture_pins",
    "validate_outlines": "validate",
    "validate_size": "validate",
}


def __getattr__(name: str) -> Any:
    """A public name of a module other than the style's, imported on first use."""
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "DEFAULT_FILL",
    "RGBA",
    "ColorLike",
    "InteriorPinError",
    "KeyframePictures",
    "RenderStyle",
    "TexturePainter",
    "color_to_hex",
    "fit_outlines_to_size",
    "iter_checked_frames",
    "iter_frames",
    "keyframe_pictures",
    "parse_color",
    "render_frame",
    "render_frames",
    "texture_painter",
    "validate_outlines",
    "validate_size",
    "validate_style",
    "warp_texture",
]
