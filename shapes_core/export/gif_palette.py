"""The GIF palette: one adaptive palette shared by all frames, and a fast nearest-colour look-up."""

from __future__ import annotations

from typing import cast

import numpy as np
from PIL import Image


def pack(rgb: np.ndarray) -> np.ndarray:
    """RGB uint8 (..., 3) as one uint32 ``0xRRGGBB`` per pixel."""
    rgb = rgb.astype(np.uint32)
    return (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]


def unpack(packed: np.ndarray) -> np.ndarray:
    """The inverse of :func:`pack`."""
    return np.stack([(packed >> 16) & 255, (packed >> 8) & 255, packed & 255], axis=-1).astype(np.uint8)


def gif_palette(sample: np.ndarray, max_colours: int) -> np.ndarray:
    """An adaptive palette of at most ``max_colours`` for opaque pixels ``sample`` of shape (M, 3) uint8.

    When the frames hold few enough distinct colours the palette is exact. Otherwise it keeps the 16 most
    frequent colours exactly (the flat fill, outline and background) and adds a median-cut palette of the
    rest (the antialiased blends), so flat areas never change colour.
    """
    uniq, counts = np.unique(pack(sample), return_counts=True)
    if len(uniq) <= max_colours:
        return unpack(uniq)
    keys = uniq[np.argsort(counts)[::-1][:16]]
    side = int(np.ceil(np.sqrt(len(sample))))
    img = np.zeros((side * side, 3), np.uint8)
    img[: len(sample)] = sample
    img[len(sample) :] = sample[0]
    quant = Image.fromarray(img.reshape(side, side, 3)).quantize(
        colors=max_colours - len(keys), method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    # Pillow types these for any mode; a "P" image of at most max_colours colours has a palette and gives
    # (count, palette index) pairs
    used = sorted(c for _, c in cast(list[tuple[int, int]], quant.getcolors(max_colours)))
    palette = cast(list[int], quant.getpalette())
    blends = np.asarray(palette[: 3 * (max(used) + 1)], np.uint8).reshape(-1, 3)[used]
    packed = np.concatenate([keys, pack(blends)])
    _, first = np.unique(packed, return_index=True)
    return unpack(packed[np.sort(first)])


def nearest_colours(colours: np.ndarray, palette: np.ndarray) -> np.ndarray:
    """Index of the nearest palette colour (Euclidean RGB) for each of ``colours`` (M, 3); no dither."""
    colours = colours.astype(np.int32)
    pal = palette.astype(np.int32)
    best = np.empty(len(colours), np.int64)
    for lo in range(0, len(colours), 4096):  # bounded memory: chunks of colours
        d = np.sum((colours[lo : lo + 4096, None, :] - pal[None, :, :]) ** 2, axis=-1)
        best[lo : lo + 4096] = np.argmin(d, axis=1)
    return best


class PaletteIndex:
    """Maps packed RGB pixels to ``offset +`` the index of their nearest palette colour.

    Each distinct colour is matched once, the first time it appears, and remembered in a table over all
    2**24 colours (32 MiB), so later frames cost one table look-up per pixel.
    """

    def __init__(self, palette: np.ndarray, offset: int = 0):
        self._palette = palette
        self._offset = offset
        self._table = np.full(1 << 24, -1, np.int16)

    def __call__(self, packed: np.ndarray) -> np.ndarray:
        index = self._table[packed]
        missing = index < 0
        if missing.any():
            new = np.unique(packed[missing])
            self._table[new] = nearest_colours(unpack(new), self._palette) + self._offset
            index = self._table[packed]
        return index
