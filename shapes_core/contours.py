"""Image -> outline: find the main object of a keyframe image and trace its outer boundary.

Conventions
-----------
Outlines are ndarrays of shape ``(M, 2)``, float64 ``(x, y)`` in **image pixel coordinates**: x to the right,
y down, pixel (row r, column c) covering the unit square ``[c, c + 1] x [r, r + 1]`` (its centre is at
``(c + 0.5, r + 0.5)``; the image spans ``[0, W] x [0, H]``, as in SVG and Pillow's ``ImageDraw``). The polygon
is closed (the first vertex is not repeated at the end) and its shoelace signed area computed on the numbers
``(x, y)`` as given is **positive**: counter-clockwise in math orientation of those numbers, which is
*clockwise as seen on the screen*, where y points down.

Pipeline of :func:`extract_contour`
-----------------------------------
Everything up to the tracing works at the image's own resolution on unblurred pixels, so the outline keeps
the gaps the image has: a 1 px slit that opens a cup's handle, or the gap between a tail and a leg, is never
bridged (a blur before thresholding or tracing would close it and fill what it encloses).

1. Read the image with Pillow (any format Pillow reads: PNG, JPEG, BMP, TIFF, GIF incl. palette mode; 8/16-bit,
   grey, RGB, RGBA; unicode paths; EXIF orientation applied; first frame of animations), refusing images over
   ``max_pixels`` before decoding them; with ``mirror``, flip it left-right.
2. Build a *feature* image where the object is high: the alpha channel when it is present and not constant;
   otherwise, by default, the colour distance to the background colour (the median of the border pixels),
   so black-on-white, white-on-black and coloured objects on a plain background all work; with a manual
   ``threshold`` or ``invert``, the grey level (``1 - grey`` for a dark object).
3. Choose the level that separates object from background: the manual threshold, 0.5 for alpha, or by default
   the mid-point between the typical (median) background and object values, which is where an antialiased
   edge lies. Which pixels are typical of which is decided by Otsu's threshold on a lightly blurred copy
   (robust to the noise of photos), which also tells a light object from a dark one; the blurred copy
   decides nothing else.
4. Threshold the unblurred feature at that level, label the 8-connected pieces, drop specks (pieces under
   ``min_area`` pixels or under 0.5 % of the largest), keep the largest piece and count its holes (4-connected
   background of 4 pixels or more enclosed by it; holes are ignored, only counted).
5. Trace the outer boundary of that piece at sub-pixel level with :func:`skimage.measure.find_contours` on the
   unblurred feature at the same level, seeing only the piece and the pixels next to it (whose antialiased
   values place the edge between pixels; other pieces and specks are background), with saddles split as the
   8-connected labelling does, padded with background so that a shape touching the border closes along the
   edge. The traced outline has exactly the pieces, gaps and holes of the thresholded mask.
6. Smooth the traced polyline itself (``smoothing`` > 0): resample it evenly by arc length, filter it with a
   circular Gaussian of ``smoothing`` pixels of arc length, and keep vertices about one pixel apart. This
   removes the pixel staircase of binary images and the noise of photos and rounds corners at about that
   scale but, as it averages each point with its neighbours along the curve only, it does not bridge a gap
   between two parts of the outline, however narrow.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import threading
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, overload

import cv2
import numpy as np
from numpy.typing import ArrayLike
from PIL import Image, ImageOps, UnidentifiedImageError
from scipy import ndimage
from skimage.filters import threshold_otsu
from skimage.measure import find_contours

from shapes_core.atomic import write_bytes_atomic
from shapes_core.errors import ContourError, ExportError, InvalidInputError
from shapes_core.limits import DEFAULT_LIMITS, IMAGE_FORMATS, check_regular_file
from shapes_core.polygon import signed_area
from shapes_core.strokes import Stroke, checked_strokes, refine_feature

__all__ = [
    "ContourInfo",
    "Pieces",
    "Segmentation",
    "extract_contour",
    "label_pieces",
    "largest_traced",
    "load_image",
    "save_contour",
    "segment",
    "SUPPORTED_OUTPUTS",
]

DEFAULT_MAX_PIXELS = DEFAULT_LIMITS.image_pixels
"""Default limit on width x height of an input image (a guard against decompression bombs)."""

SUPPORTED_OUTPUTS = (".svg", ".json", ".png")
"""File extensions :func:`save_contour` writes."""

_SPECK_FRACTION = 0.005  # pieces smaller than this fraction of the largest are specks
_PAD = 3  # background pixels added on every side before tracing
_MIN_SMOOTHED_AREA = 0.1  # smoothing that leaves less than this fraction of the traced area is refused
_OUTLINE_COLOUR = (255, 0, 128)  # magenta-pink: visible on black, white and most photos


@dataclass(frozen=True)
class ContourInfo:
    """What :func:`extract_contour` found and decided, for display to the user.

    Attributes
    ----------
    threshold : float
        Level at which the feature was thresholded and the outline traced, on the ``feature`` scale (0 to 1).
    inverted : bool
        True when the object is lighter than the background (e.g. white on black; for an alpha mask: False).
    feature : str
        What was thresholded: ``"alpha"``, ``"colour-distance"`` (distance to the background colour) or
        ``"grey"`` (the grey level, with a manual threshold or invert).
    n_components : int
        Number of separate pieces of foreground found, specks included.
    n_specks : int
        Number of those pieces dropped as specks.
    n_holes : int
        Number of holes of 4 pixels or more in the kept piece, counted on the thresholded (unblurred) mask
        (ignored: only the outer boundary is returned).
    touches_border : bool
        True when the kept piece reaches the edge of the image (its outline is then closed along the edge).
    image_size : tuple of int
        ``(width, height)`` of the image in pixels.
    warnings : list of str
        Human-readable remarks, e.g. ``"3 separate pieces found; kept the largest"``.
    """

    threshold: float
    inverted: bool
    feature: str
    n_components: int
    n_specks: int
    n_holes: int
    touches_border: bool
    image_size: tuple[int, int]
    warnings: list[str] = field(default_factory=list)


# --------------------------------------------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------------------------------------------
def load_image(
    path_or_array: str | os.PathLike[str] | np.ndarray, *, max_pixels: int = DEFAULT_MAX_PIXELS
) -> np.ndarray:
    """Read an image file (or check an array) into a float array scaled to [0, 1].

    Parameters
    ----------
    path_or_array : str, os.PathLike or ndarray
        A file Pillow can read, or an array of shape (H, W), (H, W, 1), (H, W, 2) (grey + alpha), (H, W, 3)
        (RGB) or (H, W, 4) (RGBA) of integer, boolean or float dtype. Integer arrays are scaled by their
        dtype's maximum; float arrays must lie in [0, 1].
    max_pixels : int, default 50_000_000
        Largest accepted ``H * W``; larger images are refused before being decoded.

    Returns
    -------
    ndarray of shape (H, W) or (H, W, C), C in {3, 4}, float64 in [0, 1]
        Grey, RGB or RGBA (grey + alpha comes back as RGBA with equal colour channels).

    Raises
    ------
    ContourError
        Missing, unreadable or non-image file; bad array; image over ``max_pixels``; empty image.
    """
    if isinstance(max_pixels, bool) or not isinstance(max_pixels, (int, np.integer)) or max_pixels < 1:
        raise ContourError(f"max_pixels must be a positive integer; got {max_pixels!r}")
    if isinstance(path_or_array, np.ndarray):
        return _check_array(path_or_array, max_pixels)
    if not isinstance(path_or_array, (str, os.PathLike)):
        raise ContourError(f"expected an image file path or a numpy array; got {type(path_or_array).__name__}")
    return _read_file(Path(path_or_array), max_pixels)


def _check_array(a: np.ndarray, max_pixels: int) -> np.ndarray:
    if a.ndim == 3 and a.shape[2] == 1:
        a = a[..., 0]
    if a.ndim == 3 and a.shape[2] == 2:  # grey + alpha: as RGBA, which the rest reads
        a = np.concatenate([a[..., :1], a[..., :1], a[..., :1], a[..., 1:]], axis=2)
    if a.ndim not in (2, 3) or (a.ndim == 3 and a.shape[2] not in (3, 4)):
        raise ContourError(
            f"image array must have shape (H, W), (H, W, 2), (H, W, 3) or (H, W, 4); got shape {a.shape}"
        )
    if a.size == 0:
        raise ContourError(f"the image is empty (shape {a.shape})")
    _check_pixels(a.shape[1], a.shape[0], max_pixels)
    if a.dtype == bool:
        return a.astype(np.float64)
    if np.issubdtype(a.dtype, np.integer):
        if np.issubdtype(a.dtype, np.signedinteger) and a.min() < 0:
            raise ContourError(f"image array of dtype {a.dtype} has negative values (min {a.min()})")
        top = np.iinfo(a.dtype).max
        if a.dtype.itemsize > 2:  # 32/64-bit integers: scale by the values present (Pillow's mode "I")
            top = max(int(a.max()), 255 if a.max() <= 255 else 65535)
        return a.astype(np.float64) / top
    if np.issubdtype(a.dtype, np.floating):
        f = a.astype(np.float64)
        if not np.all(np.isfinite(f)):
            raise ContourError("image array has NaN or infinite values")
        if f.min() < 0 or f.max() > 1:
            raise ContourError(f"float image array must lie in [0, 1]; got values in [{f.min():.4g}, {f.max():.4g}]")
        return f
    raise ContourError(f"image array has unsupported dtype {a.dtype}")


def _check_pixels(width: int, height: int, max_pixels: int) -> None:
    if width * height > max_pixels:
        raise ContourError(
            f"the image is {width} x {height} = {width * height:,} pixels, over the limit of "
            f"{max_pixels:,} (max_pixels); shrink it or raise the limit"
        )
    if width == 0 or height == 0:
        raise ContourError(f"the image is empty ({width} x {height} pixels)")


_PILLOW_LIMIT_LOCK = threading.Lock()


@contextlib.contextmanager
def _pillow_limit_at_least(max_pixels: int) -> Iterator[None]:
    """While the block runs, Pillow's own bomb limit is no lower than ours (``max_pixels``).

    ``Image.open`` refuses an image of more than twice ``Image.MAX_IMAGE_PIXELS`` (178,956,970 pixels by
    default) before we see its size: a ``max_pixels`` the user raised above that must raise Pillow's too. The
    limit is a module global, so it is changed under a lock and put back; nothing is decoded in ``open``, and
    our own limit is checked from the header right after it.
    """
    with _PILLOW_LIMIT_LOCK:
        before = Image.MAX_IMAGE_PIXELS
        if before is not None and max_pixels > before:
            Image.MAX_IMAGE_PIXELS = int(max_pixels)
        try:
            yield
        finally:
            Image.MAX_IMAGE_PIXELS = before


def _read_file(path: Path, max_pixels: int) -> np.ndarray:
    try:
        check_regular_file(path, "image file")
    except InvalidInputError as exc:
        raise ContourError(str(exc)) from None
    try:
        with warnings.catch_warnings():
            # Pillow warns (and past twice its limit raises) on huge images; we apply our own limit instead,
            # checked from the header before any pixel is decoded.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            # Pillow's other warnings (corrupt EXIF or TIFF tags it skips) would reach the terminal raw; the
            # pixels decoded are what counts, and a file it cannot decode still raises below
            warnings.simplefilter("ignore", UserWarning)
            # only the formats the README lists, recognised by content: other decoders are never reached
            with _pillow_limit_at_least(max_pixels):
                opened = Image.open(path, formats=IMAGE_FORMATS)
            with opened as im:
                _check_pixels(im.width, im.height, max_pixels)
                im.seek(0)
                a = _pil_to_array(ImageOps.exif_transpose(im))
    except ContourError:
        raise
    except Image.DecompressionBombError as exc:
        raise ContourError(f"refusing to decode {path.name}: {exc}") from None
    except UnidentifiedImageError:
        raise ContourError(
            f"{path.name} is not an image file shapemorph can read (PNG, JPEG, BMP, TIFF, GIF or WebP)"
        ) from None
    except (OSError, ValueError, SyntaxError) as exc:  # truncated or corrupt data, unreadable file
        raise ContourError(f"could not read the image {path.name}: {exc}") from None
    return _check_array(a, max_pixels)


def _pil_to_array(im: Image.Image) -> np.ndarray:
    """Decode a Pillow image into an array: grey, grey+alpha, RGB or RGBA, keeping 16-bit precision."""
    mode = im.mode
    if mode == "P":
        im = im.convert("RGBA" if "transparency" in im.info else "RGB")
    elif mode == "PA":
        im = im.convert("RGBA")
    elif mode == "1":
        im = im.convert("L")
    elif mode in ("CMYK", "YCbCr", "LAB", "HSV", "RGBX"):
        im = im.convert("RGB")
    elif mode in ("I;16", "I;16L", "I;16B", "I;16N"):
        return np.asarray(im).astype(np.uint16)
    elif mode == "I":
        return np.asarray(im).astype(np.int64)
    elif mode == "F":
        f = np.asarray(im).astype(np.float64)
        lo, hi = float(np.min(f)), float(np.max(f))
        return (f - lo) / (hi - lo) if hi > lo else np.zeros_like(f)
    elif mode == "LA":
        return np.asarray(im)
    elif mode not in ("L", "RGB", "RGBA"):
        im = im.convert("RGBA")
    return np.asarray(im)


# --------------------------------------------------------------------------------------------------------------
# Extraction
# --------------------------------------------------------------------------------------------------------------
#: the words of the extraction's notes about the pieces and holes that one outline leaves out
PIECES_FOUND = "separate pieces found"
HOLES_IGNORED = "ignored (only the outer boundary is kept)"


def is_topology_note(note: str) -> bool:
    """Whether an extraction note (:attr:`ContourInfo.warnings`) is about the other pieces or the holes, which
    the morph of artwork keeps (:mod:`shapes_core.topology`): a caller that keeps them drops the note."""
    return PIECES_FOUND in note or HOLES_IGNORED in note


@overload
def extract_contour(
    path_or_array: str | os.PathLike[str] | np.ndarray,
    *,
    threshold: float | None = ...,
    invert: bool | None = ...,
    smoothing: float = ...,
    min_area: int = ...,
    mirror: bool = ...,
    max_pixels: int = ...,
    strokes: Sequence[Stroke] = ...,
    return_info: Literal[False] = ...,
) -> np.ndarray: ...


@overload
def extract_contour(
    path_or_array: str | os.PathLike[str] | np.ndarray,
    *,
    threshold: float | None = ...,
    invert: bool | None = ...,
    smoothing: float = ...,
    min_area: int = ...,
    mirror: bool = ...,
    max_pixels: int = ...,
    strokes: Sequence[Stroke] = ...,
    return_info: Literal[True],
) -> tuple[np.ndarray, ContourInfo]: ...


@overload
def extract_contour(
    path_or_array: str | os.PathLike[str] | np.ndarray,
    *,
    threshold: float | None = ...,
    invert: bool | None = ...,
    smoothing: float = ...,
    min_area: int = ...,
    mirror: bool = ...,
    max_pixels: int = ...,
    strokes: Sequence[Stroke] = ...,
    return_info: bool = ...,
) -> np.ndarray | tuple[np.ndarray, ContourInfo]: ...


def extract_contour(
    path_or_array: str | os.PathLike[str] | np.ndarray,
    *,
    threshold: float | None = None,
    invert: bool | None = None,
    smoothing: float = 1.0,
    min_area: int = 64,
    mirror: bool = False,
    max_pixels: int = DEFAULT_MAX_PIXELS,
    strokes: Sequence[Stroke] = (),
    return_info: bool = False,
) -> np.ndarray | tuple[np.ndarray, ContourInfo]:
    """Outer boundary of the main object of an image, at sub-pixel accuracy, keeping the gaps the image has.

    The object is segmented and traced at the image's own resolution, without blurring (a blur would bridge
    1-2 px gaps, e.g. a slit that opens a cup's handle or the gap between a tail and a leg); the traced
    outline is then smoothed along its own length. See the module docstring for the pipeline.

    Parameters
    ----------
    path_or_array : str, os.PathLike or ndarray
        An image file (PNG, JPEG, BMP, TIFF, GIF, ...) or an array of shape (H, W), (H, W, 2), (H, W, 3) or
        (H, W, 4); see :func:`load_image`.
    threshold : float in (0, 1), optional
        Manual threshold on the grey level, as a fraction of the full range (0.5 is 128 of 255). With an alpha
        mask, the threshold on alpha. Default: automatic, halfway between the typical background and object
        values (told apart by Otsu's method).
    invert : bool, optional
        False: the object is darker than the background (black on white); True: the object is lighter (white
        on black). Default: decided from the border, which is taken to be background. Ignored with an alpha
        mask (opaque is the object).
    smoothing : float, default 1.0
        Standard deviation, in pixels of arc length, of the Gaussian with which the traced outline is smoothed
        along itself (0 for none: the raw sub-pixel trace). Removes the pixel staircase of binary images and
        the noise of photos and rounds corners at about this scale, but never closes a gap: the outline is
        smoothed after tracing, not the image before it.
    min_area : int, default 64
        Smallest object accepted, in pixels; smaller pieces of foreground are dropped as specks.
    mirror : bool, default False
        Flip the image left-right before anything else: the result is the outline of the mirrored image, the
        same curve as the plain outline with ``x -> W - x`` (W the image width), still with positive area.
    max_pixels : int, default 50_000_000
        Largest accepted width x height.
    strokes : sequence of Stroke, optional
        Include and exclude brush marks (image pixels, after ``mirror``) that correct the thresholded mask
        through GrabCut (:mod:`shapes_core.strokes`).
    return_info : bool, default False
        Also return a :class:`ContourInfo`.

    Returns
    -------
    xy : ndarray of shape (M, 2)
        The outline, float64 ``(x, y)`` in image pixel coordinates (x right, y down, pixel centres at
        half-integers), positive shoelace area on ``(x, y)`` as given (clockwise as seen on screen), the first
        vertex not repeated. Vertices are about one pixel apart (evenly spaced when ``smoothing > 0``).
    info : ContourInfo
        Only with ``return_info=True``.

    Raises
    ------
    ContourError
        Missing, unreadable or non-image file; empty or constant image; no object found; object smaller than
        ``min_area``; image over ``max_pixels``; bad parameter.

    Examples
    --------
    >>> import numpy as np
    >>> img = np.ones((60, 80)); img[20:40, 10:50] = 0          # a black 40 x 20 rectangle on white
    >>> xy = extract_contour(img, smoothing=0)
    >>> xy.min(axis=0).round(1), xy.max(axis=0).round(1)
    (array([10., 20.]), array([50., 40.]))
    >>> flipped = extract_contour(img, smoothing=0, mirror=True)   # columns 30..69 once mirrored
    >>> flipped.min(axis=0).round(1), flipped.max(axis=0).round(1)
    (array([30., 20.]), array([70., 40.]))
    """
    threshold, invert, smoothing, min_area, mirror = _check_params(threshold, invert, smoothing, min_area, mirror)
    seg = segment(path_or_array, threshold, invert, mirror, max_pixels, strokes)
    feature, level, inverted, name = seg.feature, seg.level, seg.inverted, seg.name
    w, h = seg.size
    piece = _largest_piece(feature > level, min_area)
    n_holes = _count_holes(piece.mask)
    xy = _trace(feature[piece.rows, piece.cols], piece.mask, level, piece.origin)
    if smoothing > 0:
        xy = _smooth_closed(xy, smoothing)

    notes = []
    n_pieces = piece.n_components - piece.n_specks
    if n_pieces > 1:
        notes.append(f"{n_pieces} {PIECES_FOUND}; kept the largest ({piece.area} pixels)")
    if piece.n_specks:
        s = "s" if piece.n_specks > 1 else ""
        notes.append(f"{piece.n_specks} speck{s} under {int(np.ceil(piece.speck_limit))} pixels dropped")
    if piece.touches_border:
        notes.append("the object touches the image border; its outline was closed along the edge")
    if n_holes:
        notes.append(f"{n_holes} hole{'s' if n_holes > 1 else ''} {HOLES_IGNORED}")
    if not return_info:
        return xy
    info = ContourInfo(
        threshold=float(level),
        inverted=inverted,
        feature=name,
        n_components=piece.n_components,
        n_specks=piece.n_specks,
        n_holes=n_holes,
        touches_border=piece.touches_border,
        image_size=(w, h),
        warnings=notes,
    )
    return xy, info


@dataclass(frozen=True)
class Segmentation:
    """An image's feature (alpha, or grey turned so that the object is high), the level that cuts the object
    from the background on it, and how they were found; see :func:`segment`."""

    feature: np.ndarray
    level: float
    name: str
    inverted: bool
    size: tuple[int, int]


def segment(
    path_or_array: str | os.PathLike[str] | np.ndarray,
    threshold: float | None,
    invert: bool | None,
    mirror: bool,
    max_pixels: int,
    strokes: Sequence[Stroke] = (),
) -> Segmentation:
    """Load the image and find its object's feature and level, as :func:`extract_contour` does (the options
    checked by it), corrected by ``strokes`` (:func:`shapes_core.strokes.refine_feature`);
    :mod:`shapes_core.topology` traces every part and hole on the same segmentation.

    Raises
    ------
    ContourError
        Unreadable or constant image, no object found.
    """
    img = load_image(path_or_array, max_pixels=max_pixels)
    if mirror:
        img = img[:, ::-1]
    h, w = img.shape[:2]
    if np.ptp(img) == 0:
        raise ContourError(f"the image is constant (every pixel has the value {img.flat[0]:.4g}): no object")
    feature, name, inverted, rough = _feature(img, threshold, invert)
    level = _level(feature, name, threshold, inverted, rough)
    feature = refine_feature(img, feature, float(level), checked_strokes(strokes))
    return Segmentation(feature, float(level), name, inverted, (w, h))


def _check_params(threshold, invert, smoothing, min_area, mirror):
    if threshold is not None:
        if isinstance(threshold, bool) or not isinstance(threshold, (int, float, np.floating, np.integer)):
            raise ContourError(f"threshold must be a number in (0, 1) or None; got {threshold!r}")
        if not 0 < threshold < 1:
            raise ContourError(
                f"threshold must be in (0, 1), a fraction of the full grey range (0.5 is 128 of 255); got {threshold!r}"
            )
        threshold = float(threshold)
    if invert is not None and not isinstance(invert, (bool, np.bool_)):
        raise ContourError(f"invert must be True, False or None; got {invert!r}")
    if isinstance(smoothing, bool) or not isinstance(smoothing, (int, float, np.floating, np.integer)):
        raise ContourError(f"smoothing must be a number >= 0 (pixels); got {smoothing!r}")
    if not (np.isfinite(smoothing) and 0 <= smoothing <= 50):
        raise ContourError(f"smoothing must be between 0 and 50 pixels; got {smoothing!r}")
    if isinstance(min_area, bool) or not isinstance(min_area, (int, np.integer)) or min_area < 1:
        raise ContourError(f"min_area must be a positive integer (pixels); got {min_area!r}")
    if not isinstance(mirror, (bool, np.bool_)):
        raise ContourError(f"mirror must be True or False; got {mirror!r}")
    return threshold, None if invert is None else bool(invert), float(smoothing), int(min_area), bool(mirror)


def _grey(img: np.ndarray) -> np.ndarray:
    if img.ndim == 2:
        return img
    if img.shape[2] == 2:
        return img[..., 0]
    return img[..., :3] @ np.array([0.299, 0.587, 0.114])


def _border(a: np.ndarray) -> np.ndarray:
    """The border pixels of an (H, W, ...) array, stacked along the first axis."""
    return np.concatenate([a[0], a[-1], a[1:-1, 0], a[1:-1, -1]], axis=0)


def _feature(img: np.ndarray, threshold, invert) -> tuple[np.ndarray, str, bool, np.ndarray | None]:
    """The image in which the object is high, its name, whether the object is lighter than the background,
    and the rough foreground (see :func:`_rough_foreground`) when it was needed to decide that, else None."""
    if img.ndim == 3 and img.shape[2] in (2, 4):
        alpha = img[..., -1]
        if np.ptp(alpha) > 0:
            return alpha, "alpha", False, None
        img = img[..., :-1] if img.shape[2] == 4 else img[..., 0]
    grey = _grey(img)
    if threshold is not None or invert is not None:
        if invert is None:  # manual threshold, polarity from the border
            invert = bool(np.median(_border(grey)) <= threshold)
        return (grey if invert else 1.0 - grey), "grey", invert, None
    colour = img if img.ndim == 3 else img[..., None]
    background = np.median(_border(colour), axis=0)
    dist = np.linalg.norm(colour - background, axis=-1) / np.sqrt(colour.shape[-1])
    if np.ptp(dist) == 0:
        raise ContourError("no object found: the image has a single colour apart from its border")
    feature = dist / dist.max()
    rough = _rough_foreground(feature)
    inverted = bool(rough.any() and grey[rough].mean() > np.median(_border(grey)))
    return feature, "colour-distance", inverted, rough


def _rough_foreground(feature: np.ndarray) -> np.ndarray:
    """Pixels over Otsu's threshold on a lightly blurred copy of ``feature``: robust to noise, but it bridges
    narrow gaps, so it only decides which pixels are typical of object and background, never the outline."""
    blurred = ndimage.gaussian_filter(feature, 1.0, mode="nearest")
    return blurred > _otsu(blurred)


def _otsu(a: np.ndarray) -> float:
    if np.ptp(a) == 0:
        raise ContourError("no object found: the image has no contrast")
    return float(threshold_otsu(a, nbins=1024))


@dataclass(frozen=True)
class _Piece:
    """The kept piece of foreground, in a window of the image around it.

    ``mask`` covers ``image[rows, cols]``: the piece's bounding box grown by one pixel on each side (clipped to
    the image), so that the window also holds the background pixels next to the piece.
    """

    mask: np.ndarray
    rows: slice
    cols: slice
    area: int
    n_components: int
    n_specks: int
    speck_limit: float
    touches_border: bool

    @property
    def origin(self) -> tuple[int, int]:
        """``(x, y)`` of the window's top-left corner in the image."""
        return self.cols.start, self.rows.start


def _level(
    feature: np.ndarray, name: str, threshold: float | None, inverted: bool, rough: np.ndarray | None = None
) -> float:
    """The level that separates object from background on the ``feature`` scale.

    It is both the threshold of the object mask and the level at which the outline is traced, so the traced
    outline has exactly the pieces, gaps and holes of the mask. A manual ``threshold`` is used as given; an
    alpha mask is cut at 0.5. Otherwise the level lies halfway between the typical (median) background and
    object values, which is where an antialiased edge lies; which pixels are typical of which is decided by
    the ``rough`` foreground (computed when not given), Otsu's threshold on a lightly blurred copy, which is
    robust to the noise of photos. Only that decision sees the blur: the mask is thresholded unblurred.
    """
    if threshold is not None:
        return threshold if name == "alpha" or inverted else 1.0 - threshold
    if name == "alpha":
        return 0.5
    if rough is None:
        rough = _rough_foreground(feature)
    _check_foreground(rough)
    return float(0.5 * (np.median(feature[~rough]) + np.median(feature[rough])))


def _check_foreground(fg: np.ndarray) -> None:
    if not fg.any():
        raise ContourError("no object found: nothing stands out from the background")
    if fg.all():
        raise ContourError("no object found: the whole image is foreground (try invert or threshold)")


@dataclass(frozen=True)
class Pieces:
    """The 8-connected pieces of an object mask: their labels (1..n), areas and the speck limit.

    Attributes
    ----------
    labels : ndarray of int (H, W)
        0 on background, ``k + 1`` on piece ``k``.
    areas : ndarray of int (n,)
        Pixels of each piece.
    boxes : list of tuple of slice
        Each piece's bounding box (:func:`scipy.ndimage.find_objects`).
    speck_limit : float
        Pieces smaller than this are specks: ``min_area``, and 0.5 % of the largest piece.
    """

    labels: np.ndarray
    areas: np.ndarray
    boxes: list
    speck_limit: float

    def window(self, k: int) -> tuple[slice, slice]:
        """Piece ``k``'s bounding box grown by one pixel on each side (clipped to the image), so that it also
        holds the background pixels next to the piece."""
        box_rows, box_cols = self.boxes[k]
        h, w = self.labels.shape
        rows = slice(max(box_rows.start - 1, 0), min(box_rows.stop + 1, h))
        cols = slice(max(box_cols.start - 1, 0), min(box_cols.stop + 1, w))
        return rows, cols


def label_pieces(fg: np.ndarray, min_area: int) -> Pieces:
    """Label the 8-connected pieces of the mask ``fg`` and find the speck limit.

    Raises
    ------
    ContourError
        No foreground, all foreground, or a largest piece smaller than ``min_area``.
    """
    _check_foreground(fg)
    labels, n_components = ndimage.label(fg, structure=np.ones((3, 3), bool))
    areas = np.bincount(labels.ravel(), minlength=n_components + 1)[1:]
    largest = int(areas.max())
    if largest < min_area:
        raise ContourError(f"the object is too small: {largest} pixels, at least {min_area} needed (min_area)")
    return Pieces(labels, areas, ndimage.find_objects(labels), float(max(min_area, _SPECK_FRACTION * largest)))


def _largest_piece(fg: np.ndarray, min_area: int) -> _Piece:
    """Label the 8-connected pieces of the mask ``fg``, count the specks and keep the largest piece."""
    pieces = label_pieces(fg, min_area)
    largest = int(np.argmax(pieces.areas))
    rows, cols = pieces.window(largest)
    box_rows, box_cols = pieces.boxes[largest]
    h, w = fg.shape
    return _Piece(
        mask=pieces.labels[rows, cols] == largest + 1,
        rows=rows,
        cols=cols,
        area=int(pieces.areas[largest]),
        n_components=len(pieces.areas),
        n_specks=int(np.sum(pieces.areas < pieces.speck_limit)),
        speck_limit=pieces.speck_limit,
        touches_border=box_rows.start == 0 or box_rows.stop == h or box_cols.start == 0 or box_cols.stop == w,
    )


def _count_holes(mask: np.ndarray) -> int:
    """Number of holes of 4 pixels or more in ``mask`` (background 4-connected, as the foreground is 8-)."""
    filled = ndimage.binary_fill_holes(mask)
    hole_labels, _ = ndimage.label(filled & ~mask)
    return int(np.sum(np.bincount(hole_labels.ravel())[1:] >= 4))


def _trace(feature: np.ndarray, mask: np.ndarray, level: float, origin: tuple[int, int]) -> np.ndarray:
    """Outer boundary of ``mask`` traced on ``feature`` at ``level``, unsmoothed, in image pixel coordinates.

    ``feature`` and ``mask`` cover the same window of the image, whose top-left pixel is at ``origin``
    ``(x, y)``, and ``mask`` is one 8-connected piece of ``feature > level``. The trace sees the feature on the
    piece and on the pixels next to it (whose antialiased values place the edge between pixels) and
    background elsewhere, so no other piece or speck can join it; it is padded with background so that a
    piece touching the image border closes along the edge. Marching squares with the object
    ``fully_connected`` splits saddles as 8-connected labelling does, so the outline has the gaps of the mask.
    """
    near = ndimage.binary_dilation(mask, structure=np.ones((3, 3), bool))
    background = 0.0  # every feature is >= 0 and 0 on pure background
    f = np.pad(np.where(near, feature, background), _PAD, constant_values=background)
    contours = find_contours(f, level, fully_connected="high")
    if not contours:
        raise ContourError(f"could not trace the object at level {level:.4g}: the image has no contrast there")
    return largest_traced(contours, origin)


def largest_traced(contours: list[np.ndarray], origin: tuple[int, int]) -> np.ndarray:
    """The largest of ``find_contours``' (row, col) ``contours`` of a window padded by ``_PAD`` whose top-left
    pixel is at ``origin``, as a closed outline in image pixel coordinates with positive area (the repeated
    first vertex and repeated points dropped)."""
    areas = [_signed_area(c[:, ::-1]) for c in contours]
    rc = contours[int(np.argmax(np.abs(areas)))]
    if np.allclose(rc[0], rc[-1]):
        rc = rc[:-1]
    xy = rc[:, ::-1] - _PAD + 0.5 + np.asarray(origin, dtype=float)
    moved = np.r_[True, np.any(np.abs(np.diff(xy, axis=0)) > 1e-9, axis=1)]
    xy = xy[moved]
    if _signed_area(xy) < 0:
        xy = xy[::-1]
    return np.ascontiguousarray(xy)


def _smooth_closed(xy: np.ndarray, sigma: float) -> np.ndarray:
    """Smooth a closed polyline along itself by a Gaussian of ``sigma`` pixels of arc length.

    The polyline is resampled evenly by arc length at about half a pixel, filtered with wrap-around (the curve
    is closed) and every other vertex kept, so the result has evenly spaced vertices about one pixel apart.
    Smoothing along the curve removes the staircase of binary images and the noise of photos and rounds corners
    at about ``sigma`` pixels, but cannot bridge a gap between two parts of the outline, however narrow.

    Raises
    ------
    ContourError
        When ``sigma`` is so large for the object that smoothing would shrink it to (almost) nothing.
    """
    closed = np.vstack([xy, xy[:1]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    length = float(s[-1])
    n_out = max(int(round(length)), 8)
    step = length / (2 * n_out)
    t = np.arange(2 * n_out) * step
    fine = np.column_stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])])
    fine = ndimage.gaussian_filter1d(fine, sigma / step, axis=0, mode="wrap")
    out = np.ascontiguousarray(fine[::2])
    if _signed_area(out) < _MIN_SMOOTHED_AREA * _signed_area(xy):
        raise ContourError(
            f"smoothing of {sigma:g} px is too strong for an object whose outline is {length:.0f} px long: it "
            f"would shrink it to almost nothing; use less smoothing"
        )
    return out


def _signed_area(xy: np.ndarray) -> float:
    return float(signed_area(xy))


# --------------------------------------------------------------------------------------------------------------
# Saving
# --------------------------------------------------------------------------------------------------------------
def save_contour(
    xy: ArrayLike,
    out_path: str | os.PathLike[str],
    image: str | os.PathLike[str] | np.ndarray | None = None,
    others: Sequence[tuple[str, np.ndarray]] = (),
) -> Path:
    """Write an outline as SVG, JSON or a PNG overlay, picked by the extension of ``out_path``.

    Parameters
    ----------
    xy : array_like of shape (M, 2)
        Outline in image pixel coordinates (as returned by :func:`extract_contour`), M >= 3.
    out_path : str or os.PathLike
        Destination; ``.svg`` (a path, viewBox = image size), ``.json``
        (``{"format": "shapemorph-outline", "version": 1, "points": [[x, y], ...], "image_size": [w, h]}``),
        or ``.png`` (the image with the outline drawn over it, antialiased).
    others : sequence of (str, ndarray (K, 2)), optional
        The artwork's other boundaries (:class:`~shapes_core.topology.Artwork`), each with its name (``"part 1"``,
        ``"hole 0 of part 0"``): drawn too (SVG, PNG; holes in another colour), and listed in the JSON's
        ``boundaries`` (``[{"name": ..., "points": [...]}, ...]``; ``points`` stays the main outline).
    image : str, os.PathLike or ndarray, optional
        The image the outline came from: gives the size (SVG, JSON) and the picture (PNG). Without it the size
        is the outline's bounding box rounded up (JSON: ``image_size`` is null) and the PNG background is
        white.

    Returns
    -------
    Path
        ``out_path``.

    Raises
    ------
    ContourError
        Unsupported extension (the message lists the supported ones), bad ``xy``, unreadable ``image``.
    ExportError
        The file could not be written; no partial file is left behind.
    """
    out_path = Path(out_path)
    ext = out_path.suffix.lower()
    if ext not in SUPPORTED_OUTPUTS:
        raise ContourError(
            f"cannot save an outline as {ext or 'a file without extension'!r} ({out_path.name}); "
            f"supported: {', '.join(SUPPORTED_OUTPUTS)}"
        )
    pts = np.asarray(xy, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise ContourError(f"xy must have shape (M, 2) with M >= 3; got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise ContourError("xy has NaN or infinite values")
    img = None if image is None else load_image(image)
    if img is not None:
        size = (img.shape[1], img.shape[0])
    else:
        width, height = (int(v) for v in np.ceil(np.maximum(pts.max(axis=0), 1.0)))
        size = (width, height)
    rest = [(name, np.asarray(b, float)) for name, b in others]
    if ext == ".svg":
        data = _svg(pts, size, rest).encode("utf-8")
    elif ext == ".json":
        doc: dict = {
            "format": "shapemorph-outline",
            "version": 1,
            "points": pts.tolist(),
            "image_size": list(size) if img is not None else None,
        }
        if rest:
            doc["boundaries"] = [{"name": name, "points": b.tolist()} for name, b in rest]
        data = json.dumps(doc).encode("utf-8")
    else:
        data = _png_overlay(pts, img, size, rest)
    _atomic_write(out_path, data)
    return out_path


#: the colour of holes drawn by :func:`save_contour` (outer boundaries: the outline's colour)
_HOLE_COLOUR = (0, 160, 90)


def _svg(pts: np.ndarray, size: tuple[int, int], others: Sequence[tuple[str, np.ndarray]] = ()) -> str:
    w, h = size
    width = f"{max(1.0, min(w, h) / 200):.2f}"
    paths = []
    for name, ring in [("main", pts), *others]:
        coords = " L ".join(f"{x:.3f},{y:.3f}" for x, y in ring)
        colour = "#00a05a" if name.startswith("hole") else "#ff0080"
        paths.append(f'  <path d="M {coords} Z" fill="none" stroke="{colour}" stroke-width="{width}"/>\n')
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">\n'
        + "".join(paths)
        + "</svg>\n"
    )


def _png_overlay(
    pts: np.ndarray, img: np.ndarray | None, size: tuple[int, int], others: Sequence[tuple[str, np.ndarray]] = ()
) -> bytes:
    w, h = size
    if img is None:
        rgb = np.full((h, w, 3), 255, np.uint8)
    else:
        if img.ndim == 2:
            base = np.repeat(img[..., None], 3, axis=2)
        elif img.shape[2] == 2:
            base = img[..., :1] * img[..., 1:] + (1 - img[..., 1:])
            base = np.repeat(base, 3, axis=2)
        elif img.shape[2] == 4:
            base = img[..., :3] * img[..., 3:] + (1 - img[..., 3:])  # composite over white
        else:
            base = img
        rgb = np.round(base * 255).astype(np.uint8)
    rgb = np.ascontiguousarray(rgb)
    shift = 4
    poly = np.round((pts - 0.5) * (1 << shift)).astype(np.int32)  # cv2 puts pixel centres at integers
    thickness = max(1, round(min(w, h) / 250))
    cv2.polylines(rgb, [poly], True, _OUTLINE_COLOUR, thickness, cv2.LINE_AA, shift)
    for name, ring in others:
        colour = _HOLE_COLOUR if name.startswith("hole") else _OUTLINE_COLOUR
        fixed = np.round((ring - 0.5) * (1 << shift)).astype(np.int32)
        cv2.polylines(rgb, [fixed], True, colour, thickness, cv2.LINE_AA, shift)
    start = tuple(int(v) for v in poly[0])
    cv2.circle(rgb, start, (thickness + 2) << shift, _OUTLINE_COLOUR, -1, cv2.LINE_AA, shift)
    buf = io.BytesIO()
    Image.fromarray(rgb, "RGB").save(buf, format="PNG")
    return buf.getvalue()


def _atomic_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see :mod:`shapes_core.atomic`); OSError becomes ExportError."""
    try:
        write_bytes_atomic(path, data)
    except OSError as exc:
        raise ExportError(f"could not write {path}: {exc.strerror or exc}") from None
