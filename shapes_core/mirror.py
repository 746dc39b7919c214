"""Keyframes that face the other way: detect them, so the user can mirror them.

Elastic shape distance is invariant to translation, scale, rotation, start point and reparametrisation,
but not to reflection: a horse galloping left and one rearing right are matched head to tail, and the morph
turns one inside out into the other. :func:`mirror_hints` compares each consecutive pair of keyframe
outlines as they are with the pair where the later one is mirrored (x -> -x); where the mirror matches
clearly better it returns a :class:`MirrorHint`, which the command line prints as a warning and the GUI
shows on the keyframe. Nothing is ever flipped here: the fix is the keyframe's ``mirror`` extraction option
(:attr:`shapes_core.project.ExtractionOptions.mirror`), which the user sets.

:func:`mirror_image` flips an image array left-right (what the ``mirror`` option does before extraction).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .cancel import ProgressFn, StopFn, check_stop
from .errors import InvalidInputError

#: The pairs are first compared at this many samples (about ten times cheaper); only a pair whose mirror image is
#: within :data:`SCREEN_MARGIN` of a hint there is compared again at the morph's samples, which decide.
SCREEN_SAMPLES = 64
#: how far below the threshold the coarse comparison's gain may be and the pair still be compared in full
SCREEN_MARGIN = 0.1
#: Default relative improvement of the shape distance above which a mirrored keyframe is suggested.
DEFAULT_THRESHOLD = 0.15
#: Default absolute improvement (radians of shape distance) a hint needs as well: a nearly symmetric shape
#: differs from its mirror image by less than the discretisation noise of the distance (up to about 0.04 at
#: 64 samples without elastic matching), and mirroring it changes nothing visible.
DEFAULT_MIN_DIFFERENCE = 0.05


@dataclass(frozen=True)
class MirrorHint:
    """Keyframe ``index`` matches its predecessor clearly better mirrored.

    Attributes
    ----------
    index : int
        0-based position of the keyframe in the outlines given to :func:`mirror_hints` (>= 1; the keyframe
        compared with ``index - 1``).
    name : str or None
        Its name (the image file's stem), when names were given.
    distance : float
        Shape distance to the previous keyframe as it is.
    mirrored_distance : float
        Shape distance to the previous keyframe with this one mirrored.
    gain : float
        ``1 - mirrored_distance / distance``: 0.27 means the mirrored keyframe is 27 % closer.
    """

    index: int
    name: str | None
    distance: float
    mirrored_distance: float
    gain: float

    def message(self, number: int | None = None, previous: int | None = None, mirrored: bool = False) -> str:
        """The user-facing sentence.

        Parameters
        ----------
        number, previous : int, optional
            1-based numbers of this keyframe and of the one it was compared with, as the user sees them
            (default ``index + 1`` and ``index``; the GUI passes the panel's numbers, which differ when a
            keyframe that failed extraction lies between).
        mirrored : bool
            The keyframe is mirrored already (then the fix is to take the mirror off).

        Examples
        --------
        ``keyframe 3 (horse-7) faces the other way from keyframe 2: mirrored it matches 27 % better; mirror
        it with --mirror 3 or the keyframe's Mirror box``
        """
        number = self.index + 1 if number is None else int(number)
        previous = self.index if previous is None else int(previous)
        who = f"keyframe {number}" + (f" ({self.name})" if self.name else "")
        percent = int(math.floor(100 * self.gain))
        if mirrored:
            fix = (
                f"it is mirrored now: take the mirror off (drop {number} from --mirror, or clear the "
                "keyframe's Mirror box)"
            )
        else:
            fix = f"mirror it with --mirror {number} or the keyframe's Mirror box"
        return f"{who} faces the other way from keyframe {previous}: mirrored it matches {percent} % better; {fix}"


def mirror_image(image: np.ndarray) -> np.ndarray:
    """The image flipped left-right (columns reversed), as a contiguous copy; any channel layout."""
    a = np.asarray(image)
    if a.ndim < 2:
        raise InvalidInputError(f"an image must have at least 2 dimensions, got shape {a.shape}")
    return np.ascontiguousarray(a[:, ::-1])


def mirror_outline(xy: ArrayLike) -> np.ndarray:
    """The outline mirrored about the vertical axis x = 0 (x -> -x); shape distances ignore the offset."""
    xy = np.array(xy, dtype=float)
    xy[:, 0] = -xy[:, 0]
    return xy


class _Comparison:
    """Shape distances of a keyframe and of its mirror image to the previous keyframe, measured at any rotation
    and, with a turn limit, also as the morph measures them (:func:`~shapes_core.shape_space.align_chain`
    with that limit, geodesics that keep the aligned rotation)."""

    def __init__(self, n_samples: int, elastic: bool, max_rotation: float | None):
        from .shape_space import ShapeSpace

        self.n_samples, self.elastic = n_samples, elastic
        self.ways: list[tuple[object, float | None]] = [(ShapeSpace(n_samples=n_samples, elastic=elastic), None)]
        if max_rotation is not None:
            self.ways.append((ShapeSpace(n_samples=n_samples, elastic=elastic, realign=False), max_rotation))

    def _distance(self, space, limit, a, b) -> float:
        if limit is None:
            return float(space.distance(a, b))
        from .shape_space import align_chain

        chain = align_chain([a, b], self.n_samples, self.elastic, max_rotation=limit)
        return float(space.dist(chain.q[0], chain.q[1]))

    def best(self, a: np.ndarray, b: np.ndarray, should_stop: StopFn = None) -> tuple[float, float]:
        """``(d, d_m)``: the distances to ``b`` and to ``b`` mirrored, of the way of measuring that favours
        the mirror most (largest ``1 - d_m / d``)."""
        found = []
        for space, limit in self.ways:
            check_stop(should_stop, "cancelled while comparing keyframes")
            d = self._distance(space, limit, a, b)
            check_stop(should_stop, "cancelled while comparing keyframes")
            d_m = self._distance(space, limit, a, mirror_outline(b))
            found.append((1.0 - d_m / d if d > 0 else -math.inf, d, d_m))
        _, d, d_m = max(found)
        return d, d_m


def mirror_hints(
    outlines: Sequence[ArrayLike] | np.ndarray,
    names: Sequence[str | None] | None = None,
    n_samples: int = 200,
    elastic: bool = True,
    threshold: float = DEFAULT_THRESHOLD,
    *,
    max_rotation: float | None = None,
    min_difference: float = DEFAULT_MIN_DIFFERENCE,
    should_stop: StopFn = None,
    progress: ProgressFn = None,
) -> list[MirrorHint]:
    """Keyframes that match their predecessor clearly better mirrored.

    For each ``i >= 1`` the shape distance ``d = ShapeSpace(n_samples, elastic).distance(outlines[i-1],
    outlines[i])`` is compared with ``d_m``, the distance to ``outlines[i]`` mirrored (x -> -x; the distance
    ignores translation, so any vertical axis gives the same). A pair whose mirror image is no better by a
    wide margin at :data:`SCREEN_SAMPLES` samples (its gain below ``threshold - SCREEN_MARGIN``) is not
    compared at ``n_samples``: the costly comparison is made only where a hint is possible. Where
    ``1 - d_m / d >= threshold`` and ``d - d_m >= min_difference`` a hint names keyframe ``i``. The outlines
    are used as given, so a keyframe the user mirrored already is compared mirrored.

    Parameters
    ----------
    outlines : sequence of array_like (M_i, 2)
        Keyframe outlines in morph order (any point counts, any pose).
    names : sequence of str, optional
        A name per outline (for the messages).
    n_samples : int
        Points per outline of the shape space (as the morph's setting).
    elastic : bool
        Elastic matching (as the morph's setting).
    threshold : float in [0, 1)
        Smallest relative improvement reported (default 0.15: the mirror is at least 15 % closer).
    max_rotation : float, optional
        The turn limit of the morph, in radians (:attr:`~shapes_core.settings.MorphSettings.rotation_limit`,
        the morph's default with pose "keep"). The pair is then also compared as the morph measures it
        (:func:`~shapes_core.shape_space.align_chain` with that limit), and the comparison that favours the
        mirror more decides: a keyframe facing the other way cannot be matched turned over within the limit,
        so the morph matches it head to tail even where the best match at any rotation is not much worse
        than the mirror's (MPEG-7 horse-1 -> deer-1: 9 % at any rotation, 26 % within 45 degrees). Default:
        any rotation only.
    min_difference : float >= 0
        Smallest absolute improvement ``d - d_m`` reported (default 0.05): a (nearly) left-right symmetric
        shape is as close to its mirror image as the distance can tell, and never gets a hint.
    should_stop : callable, optional
        Polled before each distance; raises :class:`~shapes_core.errors.Cancelled`.
    progress : callable, optional
        ``progress(fraction)`` after each pair.

    Returns
    -------
    list of MirrorHint
        In keyframe order; empty with fewer than two outlines.

    Raises
    ------
    InvalidInputError
        A bad outline (naming it), names of the wrong length, a bad ``threshold`` or ``n_samples``;
        :class:`~shapes_core.errors.DegenerateShapeError` for an outline that is no shape.
    """
    from .shape_space import prepare_outline

    if isinstance(outlines, np.ndarray) and outlines.ndim == 3:
        outlines = list(outlines)
    if isinstance(outlines, (str, bytes)) or not isinstance(outlines, (Sequence, np.ndarray)):
        raise InvalidInputError(f"outlines must be a sequence of (M, 2) arrays, got {type(outlines).__name__}")
    outlines = list(outlines)
    if names is None:
        names = [None] * len(outlines)
    else:
        if isinstance(names, str):
            raise InvalidInputError("names must be a sequence of names, one per outline, not one string")
        names = [None if n is None else str(n) for n in names]
        if len(names) != len(outlines):
            raise InvalidInputError(f"names has {len(names)} entries for {len(outlines)} outlines")
    if isinstance(threshold, bool) or not isinstance(threshold, (int, float)) or not 0 <= threshold < 1:
        raise InvalidInputError(f"threshold must be a number in [0, 1), got {threshold!r}")
    if (
        isinstance(min_difference, bool)
        or not isinstance(min_difference, (int, float))
        or not 0 <= min_difference < math.inf
    ):
        raise InvalidInputError(f"min_difference must be a finite number >= 0, got {min_difference!r}")
    if not isinstance(elastic, (bool, np.bool_)):
        raise InvalidInputError(f"elastic must be true or false, got {elastic!r}")
    if max_rotation is not None and not (isinstance(max_rotation, (int, float)) and 0 <= max_rotation < math.inf):
        raise InvalidInputError(f"max_rotation must be None or a finite angle >= 0 in radians, got {max_rotation!r}")
    space = _Comparison(n_samples, bool(elastic), max_rotation)
    # validated once, naming the outline; the distances below then only meet valid shapes
    arrays = [
        prepare_outline(xy, f"outlines[{i}]" + (f" ({n})" if n else ""))
        for i, (xy, n) in enumerate(zip(outlines, names))
    ]

    screen = _Comparison(min(SCREEN_SAMPLES, n_samples), bool(elastic), max_rotation)

    def clearly_not_mirrored(a, b) -> bool:
        """At :data:`SCREEN_SAMPLES` samples the mirror image is no better by a wide margin: no hint."""
        if screen.n_samples >= n_samples:
            return False
        d, d_m = screen.best(a, b, should_stop)
        return d <= 0 or 1.0 - d_m / d < threshold - SCREEN_MARGIN

    hints = []
    pairs = len(arrays) - 1
    for i in range(1, len(arrays)):
        if clearly_not_mirrored(arrays[i - 1], arrays[i]):
            if progress is not None:
                progress(i / pairs)
            continue
        d, d_m = space.best(arrays[i - 1], arrays[i], should_stop)
        gain = 1.0 - d_m / d if d > 0 else 0.0
        if d > 0 and gain >= threshold and d - d_m >= min_difference:
            hints.append(MirrorHint(i, names[i], float(d), float(d_m), float(gain)))
        if progress is not None:
            progress(i / pairs)
    return hints
