"""The picture morph: every keyframe's image warped along the elastic correspondence and blended (``fill="image"``).

For a frame at time t with outline ``F`` (output pixels, the dense outline the frame is drawn with) and keyframe
i with outline ``S_i`` (its own image's pixels, at the same points: point k of ``F`` corresponds to point k of
``S_i``; :mod:`shapes_core.keyframe_detail`):

* **Warp.** Keyframe i's mesh (:mod:`shapes_core.render.mesh`) has its corners sent to the frame by the
  mean-value coordinates of ``S_i`` applied to ``F``, and Skia draws the mesh textured with the keyframe image
  (piecewise-affine texture mapping, bilinear sampling). Interior pins move the corners further
  (:mod:`shapes_core.render.texture_pins`).
* **Blend.** The warped images are added with :func:`~shapes_core.keyframe_detail.blend_weights` (a C1 partition of
  unity: exactly keyframe i at its own time, no jump in rate of change at a keyframe) as their alpha, each
  premultiplied by its own silhouette's coverage, in floating point, and the sum is divided by the summed
  coverage, so the background of a keyframe image never bleeds in (and where two triangles of a folded map
  overlap they average). The frame's own silhouette (the dense outline, antialiased) is the alpha that puts
  the picture over the background.

At a keyframe's time the frame is that keyframe's image inside its silhouette (pose "keep", output size the
image's): the mesh is the identity.

Speed (``benchmarks/bench_render.py``, four textured sample keyframes, two of them in a frame): 800x600 in
10-12 ms, 400x400 in 6-9 ms. The mean-value coordinates were first computed per frame on a grid of the
*frame* and sent back through ``cv2.remap`` (78-104 ms at 800x600): most of that time was the coordinates,
which depend on the frame's outline; on the keyframe's side they are computed once.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING

import cv2
import numpy as np
import skia

from .mesh import GRID_STEP, SourceMesh, source_mesh
from .raster import coverage
from .texture_pins import pair_pins

if TYPE_CHECKING:
    from ..morph import Morph

#: pixels the keyframe's colours are carried out beyond its silhouette (within the mesh, which reaches a cell
#: beyond), so that a frame pixel the warp sends just outside the silhouette still gets the object's colour
PAD = GRID_STEP - 2
#: summed weight below which a frame pixel has no picture (black): a pixel no keyframe's padded picture reaches
MIN_COVER = 1e-3


def _points(xy: np.ndarray) -> list:
    return [skia.Point(x, y) for x, y in xy.tolist()]


def padded_colours(image: np.ndarray, mask: np.ndarray, pad: int = PAD) -> tuple[np.ndarray, np.ndarray]:
    """The colours of a keyframe image inside its silhouette, carried ``pad`` pixels outward.

    Each ring outward is the mean of its covered neighbours. The silhouette's own edge pixels are replaced too:
    in the image they mix the object with its background, and the frame's antialiased edge does that itself
    (over the output's background).

    Parameters
    ----------
    image : ndarray of shape (H, W, 3), uint8
        The keyframe image.
    mask : ndarray of shape (H, W)
        Its silhouette's coverage, 0..1; a pixel's colour is kept where it is covered whole.
    pad : int, optional
        Rings of pixels the colours are carried out by. Default :data:`PAD`.

    Returns
    -------
    colour : ndarray of shape (H, W, 3), float32
        RGB in 0..1 (0 where ``known`` is False).
    known : ndarray of shape (H, W), bool
        Where ``colour`` holds a colour.
    """
    colour = np.asarray(image, np.float32) / 255.0
    known = np.asarray(mask) >= 0.999
    colour = colour * known[..., None]
    kernel = np.ones((3, 3), np.float32)
    for _ in range(pad):
        weight = cv2.filter2D(known.astype(np.float32), -1, kernel, borderType=cv2.BORDER_CONSTANT)
        ring = (weight > 0) & ~known
        if not ring.any():
            break
        total = cv2.filter2D(colour, -1, kernel, borderType=cv2.BORDER_CONSTANT)
        colour[ring] = total[ring] / weight[ring, None]
        known = known | ring
    return colour, known


def premultiplied_texture(image: np.ndarray, mask: np.ndarray, pad: int = PAD) -> skia.Image:
    """The texture of a keyframe: its :func:`padded_colours`, alpha 1 where they are and 0 elsewhere.

    Parameters
    ----------
    image : ndarray of shape (H, W, 3), uint8
        The keyframe image.
    mask : ndarray of shape (H, W)
        Its silhouette's coverage, 0..1.
    pad : int, optional
        As :func:`padded_colours` takes it.

    Returns
    -------
    skia.Image
        RGBA in 32-bit floats, premultiplied.
    """
    colour, known = padded_colours(image, mask, pad)
    rgba = np.concatenate([colour, known[..., None].astype(np.float32)], axis=2)
    return skia.Image.fromarray(
        np.ascontiguousarray(rgba),
        colorType=skia.ColorType.kRGBA_F32_ColorType,
        alphaType=skia.AlphaType.kPremul_AlphaType,
    )


_SAMPLING = skia.SamplingOptions(skia.FilterMode.kLinear)


def _shader(texture: skia.Image) -> skia.Shader:
    return texture.makeShader(skia.TileMode.kDecal, skia.TileMode.kDecal, _SAMPLING)


class _WarpedTexture:
    """A texture with its mesh (and the mesh's texture coordinates), drawn warped onto a frame's outline."""

    def __init__(self, mesh: SourceMesh, texture: skia.Image):
        self.mesh, self.shader = mesh, _shader(texture)
        self.texture_coords = _points(mesh.corners)
        self.indices = mesh.triangles.tolist()

    def draw(
        self, canvas: skia.Canvas, frame_outline: np.ndarray, weight: float, offsets: np.ndarray | None = None
    ) -> None:
        """Add the texture warped onto ``frame_outline``, times ``weight``, to ``canvas``; ``offsets`` (G, 2)
        move the mesh's corners further (interior pins)."""
        corners = self.mesh.corners_in(frame_outline)
        if offsets is not None:
            corners = corners + offsets.astype(np.float32)
        vertices = skia.Vertices.MakeCopy(
            skia.Vertices.kTriangles_VertexMode,
            _points(corners),
            self.texture_coords,
            None,
            self.indices,
        )
        paint = skia.Paint(Shader=self.shader)
        paint.setAlphaf(weight)
        paint.setBlendMode(skia.BlendMode.kPlus)
        canvas.drawVertices(vertices, paint)


def warp_texture(
    texture: np.ndarray, source_outline: np.ndarray, frame_outline: np.ndarray, size: tuple[int, int]
) -> np.ndarray:
    """Warp a texture by the mesh of an outline onto a corresponding outline: the painter's warp, for any values.

    A texture of its own pixel coordinates shows the map.

    Parameters
    ----------
    texture : ndarray of shape (H, W, 4), float32
        Premultiplied values.
    source_outline : ndarray of shape (P, 2)
        The outline in the texture's pixels whose mesh (:func:`~shapes_core.render.mesh.source_mesh`) is warped.
    frame_outline : ndarray of shape (P, 2)
        Where it goes, point for point, in the frame's pixels.
    size : tuple of int
        The frame's ``(W, H)``.

    Returns
    -------
    ndarray of shape (H, W, 4), float32
        The warped texture, zero where no triangle of the mesh lands.
    """
    image = skia.Image.fromarray(
        np.ascontiguousarray(texture, np.float32),
        colorType=skia.ColorType.kRGBA_F32_ColorType,
        alphaType=skia.AlphaType.kPremul_AlphaType,
    )
    warped = _WarpedTexture(source_mesh(source_outline, texture.shape[:2]), image)
    w, h = size
    out = np.zeros((h, w, 4), np.float32)
    surface = skia.Surface.MakeRasterDirect(_f32_info(w, h, skia.AlphaType.kPremul_AlphaType), out)
    warped.draw(surface.getCanvas(), np.asarray(frame_outline, float), 1.0)
    return out


def _f32_info(w: int, h: int, alpha_type) -> skia.ImageInfo:
    return skia.ImageInfo.Make(w, h, skia.ColorType.kRGBA_F32_ColorType, alpha_type)


class KeyframePictures:
    """The keyframes' pictures, ready to be warped onto any frame outline (meshes and textures made once).

    Parameters
    ----------
    images : sequence of ndarray (H_i, W_i, 3) uint8
        The keyframe images, as the outlines were extracted from them (mirrored ones mirrored).
    sources : sequence of ndarray (P, 2)
        Each keyframe's outline in its image's pixels, at the frames' points.
    masks : sequence of ndarray (H_i, W_i) float32
        Each keyframe's silhouette coverage in its image (0..1).
    interior_pins : sequence of (int, array_like (m, 2, 2)), optional
        ``(a, pins)``: points inside keyframe ``a``'s picture and their partners inside keyframe ``a + 1``'s
        (image pixels), which land on the same frame point in between (:mod:`shapes_core.render.texture_pins`).
    names : sequence of str, optional
        The keyframes' names, for the errors.

    Raises
    ------
    InteriorPinError
        An interior pin outside its keyframe's silhouette, or of a keyframe that has no next one.
    """

    def __init__(
        self,
        images: Sequence[np.ndarray],
        sources: Sequence[np.ndarray],
        masks: Sequence[np.ndarray],
        interior_pins: Sequence[tuple[int, np.ndarray]] = (),
        names: Sequence[str] | None = None,
    ):
        self.keyframes = [
            _WarpedTexture(source_mesh(s, m.shape), premultiplied_texture(im, m))
            for im, m, s in zip(images, masks, sources)
        ]
        self.every = self.keyframes[0].mesh.every if self.keyframes else 1
        self.pairs = pair_pins(
            interior_pins,
            [k.mesh.corners for k in self.keyframes],
            [np.asarray(s, float)[:: k.mesh.every] for s, k in zip(sources, self.keyframes)],
            masks,
            [k.mesh.step for k in self.keyframes],
            names,
        )

    def _pin_offsets(self, outline: np.ndarray, weights: np.ndarray) -> dict[int, np.ndarray]:
        """Each keyframe's corner offsets from the interior pins of the pairs in this frame."""
        offsets: dict[int, np.ndarray] = {}
        if self.pairs:
            frame_points = np.asarray(outline, float)[:: self.every]
            for pair in self.pairs:
                for k, move in pair.offsets(weights, frame_points).items():
                    offsets[k] = offsets[k] + move if k in offsets else move
        return offsets

    def paint(
        self,
        outline: np.ndarray,
        weights: np.ndarray,
        size: tuple[int, int],
        background: tuple[int, int, int, int] | None,
        holes: Sequence[np.ndarray] = (),
    ) -> np.ndarray:
        """The frame whose outline is ``outline`` (P, 2) in pixels of a ``size`` ``(W, H)`` frame, filled with
        the keyframes' pictures mixed by ``weights`` (n,), over ``background`` (RGBA, None: transparent):
        straight RGBA uint8 (H, W, 4). ``holes`` (boundaries running the other way round) are cut out."""
        return paint_parts([(self, outline, holes)], weights, size, background)

    def picture(
        self, outline: np.ndarray, weights: np.ndarray, box: tuple[int, int, int, int], holes: Sequence[np.ndarray] = ()
    ) -> skia.Image:
        """The blended warped pictures over the box ``(x0, y0, bw, bh)``, the frame's silhouette (``outline``
        without ``holes``) as alpha."""
        x0, y0, bw, bh = box
        mix = np.zeros((bh, bw, 4), np.float32)
        surface = skia.Surface.MakeRasterDirect(_f32_info(bw, bh, skia.AlphaType.kPremul_AlphaType), mix)
        canvas = surface.getCanvas()
        canvas.translate(-x0, -y0)
        offsets = self._pin_offsets(outline, weights)
        for i in np.flatnonzero(weights > 1e-9).tolist():
            self.keyframes[i].draw(canvas, outline, float(weights[i]), offsets.get(i))
        colour = np.empty((bh, bw, 4), np.uint8)  # the mix divided by its coverage (Skia unpremultiplies)
        surface.readPixels(_info_8888(bw, bh, skia.AlphaType.kUnpremul_AlphaType), colour, 0, 0)
        colour[mix[..., 3] < MIN_COVER] = 0  # no keyframe's picture reaches there: no colour, not rounding noise
        shift = np.array([x0, y0], float)
        silhouette = [outline - shift, *(h - shift for h in holes)] if holes else outline - shift
        colour[..., 3] = coverage(silhouette, (bw, bh))
        return skia.Image.fromarray(colour, colorType=skia.ColorType.kRGBA_8888_ColorType)


#: one part of a frame for :func:`paint_parts`: its pictures, its outer boundary (P, 2), its holes
PicturePart = tuple[KeyframePictures, np.ndarray, Sequence[np.ndarray]]


def paint_parts(
    parts: Sequence[PicturePart],
    weights: np.ndarray,
    size: tuple[int, int],
    background: tuple[int, int, int, int] | None,
) -> np.ndarray:
    """A frame of several parts, each filled with its own keyframes' pictures (each part's correspondence
    warps them) mixed by ``weights``, its holes cut out, drawn in order over ``background`` (RGBA, None:
    transparent): straight RGBA uint8 (H, W, 4). A part shrunk to a point draws nothing."""
    w, h = size
    out = np.empty((h, w, 4), np.uint8)
    surface = skia.Surface.MakeRasterDirect(_info_8888(w, h, skia.AlphaType.kPremul_AlphaType), out)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorTRANSPARENT if background is None else skia.Color(*background))
    for pictures, outline, holes in parts:
        lo = np.maximum(np.floor(outline.min(axis=0)).astype(int) - 1, 0)
        hi = np.minimum(np.ceil(outline.max(axis=0)).astype(int) + 1, (w, h))
        (x0, y0), (bw, bh) = lo.tolist(), (hi - lo).tolist()
        if bw > 0 and bh > 0 and np.ptp(outline, axis=0).max() > 0:
            canvas.drawImage(pictures.picture(outline, weights, (x0, y0, bw, bh), holes), x0, y0)
    if background is not None and background[3] == 255:
        return out  # opaque: premultiplied and straight alpha are the same
    straight = np.empty_like(out)  # (a premultiplied pixel of alpha 0 is all 0, so is its straight one)
    surface.readPixels(_info_8888(w, h, skia.AlphaType.kUnpremul_AlphaType), straight, 0, 0)
    return straight


class TexturePainter:
    """Frames of a morph filled with its keyframes' pictures (see the module docstring): the painter of the
    exports (``CheckedExport.painter``).

    Parameters
    ----------
    pictures : KeyframePictures
    frames : ndarray (F, P, 2)
        The frames' outlines as drawn, in output pixels (their silhouettes are the picture's alpha), in
        correspondence with the pictures' sources.
    weights : ndarray (F, n)
        Keyframe weights per frame (:func:`~shapes_core.keyframe_detail.blend_weights`).
    size : tuple of int
        Output ``(W, H)``.
    background : tuple or None
        RGBA background (None: transparent).
    """

    def __init__(
        self,
        pictures: KeyframePictures,
        frames: np.ndarray,
        weights: np.ndarray,
        size: tuple[int, int],
        background: tuple[int, int, int, int] | None,
    ):
        self.pictures, self.frames, self.weights, self.size, self.background = (
            pictures,
            frames,
            weights,
            size,
            background,
        )

    def frame(self, k: int) -> np.ndarray:
        """Frame ``k`` as straight RGBA uint8 (H, W, 4)."""
        return self.pictures.paint(self.frames[k], self.weights[k], self.size, self.background)

    def frames_at(self, indices: np.ndarray) -> Iterator[np.ndarray]:
        """The frames ``indices``, one at a time."""
        for k in indices:
            yield self.frame(int(k))


def _info_8888(w: int, h: int, alpha_type) -> skia.ImageInfo:
    return skia.ImageInfo.Make(w, h, skia.ColorType.kRGBA_8888_ColorType, alpha_type)


def keyframe_pictures(
    morph: Morph,
    images: Sequence[np.ndarray],
    interior_pins: Sequence[tuple[int, np.ndarray]] = (),
    max_side: int | None = None,
    sources: Sequence[np.ndarray] | None = None,
    holes: Sequence[Sequence[np.ndarray]] | None = None,
) -> KeyframePictures:
    """The :class:`KeyframePictures` of a morph's keyframes.

    Parameters
    ----------
    morph : Morph
        The fitted morph (its keyframes' outlines in their images' pixels, and their names).
    images : sequence of ndarray of shape (H_i, W_i, 3), uint8
        The keyframes' images, in the morph's keyframe order (mirrored keyframes' images mirrored).
    interior_pins : sequence of (int, array_like of shape (m, 2, 2)), optional
        As :class:`KeyframePictures` takes them.
    max_side : int, optional
        An image larger than that is used scaled down to it (its outline and pins with it), for a preview that
        is quick to prepare; the frames it paints are in the same frame coordinates.
    sources : sequence of ndarray (P, 2), optional
        The keyframes' outlines in their images' pixels at the frames' points; default
        ``morph.keyframe_image_outlines()`` (one part of artwork gives its own,
        :meth:`~shapes_core.artwork_morph.ArtworkMorph.part_pictures`).
    holes : sequence of sequences of ndarray (K, 2), optional
        Per keyframe, holes of the silhouette (image pixels): their pixels are no part of the picture, so no
        frame in between shows a keyframe's background through its ink.

    Returns
    -------
    KeyframePictures

    Raises
    ------
    InteriorPinError
        An interior pin outside its keyframe's silhouette, or of a keyframe that has no next one.
    """
    given = morph.keyframe_image_outlines() if sources is None else sources
    sources = [np.asarray(s, float) for s in given]  # the frames' dense outlines
    cut = [[np.asarray(h, float) for h in k] for k in holes] if holes is not None else [[] for _ in sources]
    images, pins = list(images), [(k, np.asarray(p, float)) for k, p in interior_pins]
    if max_side is not None:
        for i, im in enumerate(images):
            factor = max_side / max(im.shape[:2])
            if factor < 1:
                size = (max(1, round(im.shape[1] * factor)), max(1, round(im.shape[0] * factor)))
                images[i] = cv2.resize(im, size, interpolation=cv2.INTER_AREA)
                scale = np.array([size[0] / im.shape[1], size[1] / im.shape[0]])
                sources[i] = sources[i] * scale
                cut[i] = [h * scale for h in cut[i]]
                one = np.ones(2)
                pins = [(k, p * np.stack([scale if k == i else one, scale if k + 1 == i else one])) for k, p in pins]
    masks = [
        coverage([s, *c] if c else s, (im.shape[1], im.shape[0])).astype(np.float32) / 255.0
        for s, c, im in zip(sources, cut, images)
    ]
    names = [k.name for k in morph.keyframes]
    return KeyframePictures(images, sources, masks, pins, names)


def texture_painter(
    morph: Morph,
    images: Sequence[np.ndarray],
    times: np.ndarray,
    frames: np.ndarray,
    size: tuple[int, int],
    background: tuple[int, int, int, int] | None,
    interior_pins: Sequence[tuple[int, np.ndarray]] = (),
) -> TexturePainter:
    """A :class:`TexturePainter` for a morph's frames at ``times``.

    Parameters
    ----------
    morph : Morph
        The fitted morph.
    images : sequence of ndarray of shape (H_i, W_i, 3), uint8
        The keyframes' images, in the morph's keyframe order.
    times : ndarray of shape (F,)
        The frames' morph times.
    frames : ndarray of shape (F, P, 2)
        Those frames' outlines as the export draws them (``morph.outlines(times)`` mapped to output pixels by
        :func:`shapes_core.pipeline.to_output_pixels`).
    size : tuple of int
        Output ``(W, H)``.
    background : tuple of 4 int or None
        RGBA background (None: transparent).
    interior_pins : sequence of (int, array_like of shape (m, 2, 2)), optional
        As :class:`KeyframePictures` takes them.

    Returns
    -------
    TexturePainter

    Raises
    ------
    InteriorPinError
        An interior pin outside its keyframe's silhouette, or of a keyframe that has no next one.
    """
    pictures = keyframe_pictures(morph, images, interior_pins)
    return TexturePainter(pictures, frames, morph.keyframe_weights(times), size, background)


__all__ = [
    "KeyframePictures",
    "TexturePainter",
    "PicturePart",
    "keyframe_pictures",
    "paint_parts",
    "padded_colours",
    "premultiplied_texture",
    "texture_painter",
    "warp_texture",
]
