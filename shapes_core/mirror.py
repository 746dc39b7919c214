"""Keyframes that face the other way: detect them, so the user can mirror them.

Elastic shape distance is invariant to translation, scale, rotation, start point and reparametrisation,
but not to reflection: a horse galloping left and one rearing right are matched head to tail, and the morph
turns one inside out into the other. :func:`mirror_hints` goes along the keyframes and matches each one with
its predecessor as the morph does (its samples, elastic matching and turn limit), as it is and mirrored
(x -> -x); where the mirrored morph is clearly better by the morph's own measures, a shorter matched distance
and no more in-between shapes that cross themselves, it returns a :class:`MirrorHint`, which the command line
prints as a warning and the GUI shows on the keyframe. The next keyframe is then compared with the hinted
one mirrored, as the chain will be once the hint is followed. Nothing is ever flipped here: the fix is the
keyframe's ``mirror`` extraction option (:attr:`shapes_core.project.ExtractionOptions.mirror`), which the
user sets.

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

#: The pairs are first compared at this many samples (distances only, several times cheaper); only a pair whose
#: mirror image is within :data:`SCREEN_MARGIN` of the smallest gain a hint can have is compared again at the
#: morph's samples, with the crossing check, which decide.
SCREEN_SAMPLES = 64
#: how far below the smallest gain of a hint the coarse comparison's gain may be and the pair still be compared
#: in full (on 324 MPEG-7 pairs, consecutive silhouettes of a class either way round, a third were screened
#: out, and the coarse gain of every pair with a hint was at least 0.07 above the screen's bound)
SCREEN_MARGIN = 0.1
#: Local parameters of the in-between shapes of a pair's geodesic that are checked for crossings: s = 0.05,
#: 0.10, ..., 0.95 (19 shapes).
CROSSING_CHECKS = np.linspace(0.0, 1.0, 21)[1:-1]
#: Default relative improvement of the shape distance above which a mirrored keyframe is suggested.
DEFAULT_THRESHOLD = 0.15
#: Default absolute improvement (radians of shape distance) a hint needs as well: a nearly symmetric shape
#: differs from its mirror image by less than the discretisation noise of the distance (up to about 0.04 at
#: 64 samples without elastic matching), and mirroring it changes nothing visible.
DEFAULT_MIN_DIFFERENCE = 0.05


@dataclass(frozen=True)
class MirrorHint:
    """Keyframe ``index`` makes a clearly better morph from its predecessor mirrored.

    Attributes
    ----------
    index : int
        0-based position of the keyframe in the outlines given to :func:`mirror_hints` (>= 1; the keyframe
        compared with ``index - 1``).
    name : str or None
        Its name (the image file's stem), when names were given.
    distance : float
        Shape distance to the previous keyframe as it is (as the morph matches the pair).
    mirrored_distance : float
        Shape distance to the previous keyframe with this one mirrored.
    gain : float
        ``1 - mirrored_distance / distance``: 0.27 means the mirrored keyframe is 27 % closer.
    crossings, mirrored_crossings : int
        How many of the ``checked`` in-between shapes of the pair's geodesic cross themselves, as it is and
        with this keyframe mirrored (``mirrored_crossings <= crossings`` in every hint).
    checked : int
        How many in-between shapes were checked (:data:`CROSSING_CHECKS`; 0: not checked).
    previous_mirrored : bool
        The previous keyframe has a hint too, and this one was compared with it mirrored (as the chain will be
        once that hint is followed).
    """

    index: int
    name: str | None
    distance: float
    mirrored_distance: float
    gain: float
    crossings: int = 0
    mirrored_crossings: int = 0
    checked: int = 0
    previous_mirrored: bool = False

    def message(
        self, number: int | None = None, previous: int | None = None, mirrored: bool = False, app: bool = False
    ) -> str:
        """The user-facing sentence.

        Parameters
        ----------
        number, previous : int, optional
            1-based numbers of this keyframe and of the one it was compared with, as the user sees them
            (default ``index + 1`` and ``index``; the GUI passes the panel's numbers, which differ when a
            keyframe that failed extraction lies between).
        mirrored : bool
            The keyframe is mirrored already (then the fix is to take the mirror off).
        app : bool
            Said in the desktop app: the fix names the keyframe's Mirror box only (no command-line option).

        Examples
        --------
        ``keyframe 3 (horse-7) faces the other way from keyframe 2: mirrored it matches 27 % better; mirror
        it with --mirror 3 or the keyframe's Mirror box``; with fewer crossing in-between shapes mirrored and
        a predecessor that has a hint too: ``keyframe 3 (camel-1) faces the other way from keyframe 2 once
        that one is flipped as suggested: mirrored it matches 9 % better (3 of 19 in-between outlines cross
        themselves, mirrored 0); ...``
        """
        number = self.index + 1 if number is None else int(number)
        previous = self.index if previous is None else int(previous)
        who = f"keyframe {number}" + (f" ({self.name})" if self.name else "")
        percent = int(math.floor(100 * self.gain))
        after = " once that one is flipped as suggested" if self.previous_mirrored else ""
        crossings = ""
        if self.crossings > self.mirrored_crossings:
            crossings = (
                f" ({self.crossings} of {self.checked} in-between outlines cross themselves, "
                f"mirrored {self.mirrored_crossings})"
            )
        if mirrored and app:
            fix = "it is mirrored now: clear its Mirror box"
        elif mirrored:
            fix = (
                f"it is mirrored now: take the mirror off (drop {number} from --mirror, or clear the "
                "keyframe's Mirror box)"
            )
        elif app:
            fix = "tick its Mirror box to flip it"
        else:
            fix = f"mirror it with --mirror {number} or the keyframe's Mirror box"
        return (
            f"{who} faces the other way from keyframe {previous}{after}: mirrored it matches {percent} % better"
            f"{crossings}; {fix}"
        )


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
    """A keyframe pair as the morph matches it, then the distance of the matched pair and (with
    ``crossings``) how many of the :data:`CROSSING_CHECKS` in-between shapes of its geodesic cross themselves.

    With ``morph`` the two outlines are aligned by the morph's own keyframe alignment
    (:func:`~shapes_core.morphing.keyframes.align_keyframes` with a morph's settings of these samples,
    matching and turn limit: :func:`~shapes_core.shape_space.align_chain` with, for elastic matching, the
    fold-aware choice among near-optimal alignments); without it, or where those settings do not exist
    (fewer than 32 or more than 2000 samples, a turn limit below 1 degree or above 180), by ``align_chain``
    alone (the best alignment). The distance is ``ShapeSpace(realign=limit is None).dist`` of the aligned
    pair, the length of the morph's segment.
    """

    def __init__(
        self, n_samples: int, elastic: bool, max_rotation: float | None, crossings: bool = True, morph: bool = True
    ):
        from .shape_space import ShapeSpace

        self.n_samples, self.elastic, self.limit, self.crossings = n_samples, elastic, max_rotation, crossings
        self.space = ShapeSpace(n_samples=n_samples, elastic=elastic, realign=max_rotation is None)
        self.settings = _morph_settings(n_samples, elastic, max_rotation) if morph else None

    @property
    def slack(self) -> float:
        """How much longer (relative) than the best alignment the one this comparison uses may be."""
        if self.settings is None or not self.elastic:
            return 0.0
        from .morphing.correspondence import DISTANCE_SLACK

        return float(DISTANCE_SLACK)

    def _chain(self, a: np.ndarray, b: np.ndarray):
        if self.settings is not None:
            from .morphing.keyframes import Keyframe, align_keyframes

            return align_keyframes([Keyframe(a), Keyframe(b)], self.settings)
        from .shape_space import align_chain

        return align_chain([a, b], self.n_samples, self.elastic, max_rotation=self.limit)

    def measure(self, a: np.ndarray, b: np.ndarray, should_stop: StopFn = None) -> tuple[float, int]:
        """``(distance, crossing shapes)`` of the pair ``a -> b`` (crossings 0 without ``crossings``)."""
        from .polygon import crossing_frames

        check_stop(should_stop, "cancelled while comparing keyframes")
        chain = self._chain(a, b)
        check_stop(should_stop, "cancelled while comparing keyframes")
        d = float(self.space.dist(chain.q[0], chain.q[1]))
        if not self.crossings:
            return d, 0
        check_stop(should_stop, "cancelled while comparing keyframes")
        shapes = self.space.geodesic(chain.q[0], chain.q[1], CROSSING_CHECKS)
        return d, int(np.count_nonzero(crossing_frames(self.space.to_curve(shapes))))

    def both(self, a: np.ndarray, b: np.ndarray, should_stop: StopFn = None) -> tuple[float, float, int, int]:
        """``(d, d_m, c, c_m)``: distance and crossing shapes of ``a -> b`` and of ``a -> b`` mirrored."""
        d, c = self.measure(a, b, should_stop)
        d_m, c_m = self.measure(a, mirror_outline(b), should_stop)
        return d, d_m, c, c_m


def _morph_settings(n_samples: int, elastic: bool, max_rotation: float | None):
    """The morph settings with these samples, matching and turn limit (radians), or None where there are none."""
    from .errors import ShapeMorphError
    from .settings import MorphSettings

    degrees = 180.0 if max_rotation is None else math.degrees(max_rotation)
    try:
        settings = MorphSettings(n_samples=n_samples, elastic=elastic, max_rotation=degrees)
    except ShapeMorphError:
        return None
    limit = settings.rotation_limit
    if (limit is None) != (max_rotation is None):
        return None
    if limit is not None and max_rotation is not None and not math.isclose(limit, max_rotation, rel_tol=1e-12):
        return None
    return settings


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
    """Keyframes that make a clearly better morph from their predecessor mirrored.

    Each pair is measured as the morph matches it: the two outlines aligned by the morph's own keyframe
    alignment (:func:`~shapes_core.morphing.keyframes.align_keyframes` with ``n_samples``, ``elastic`` and
    the turn limit ``max_rotation``: :func:`~shapes_core.shape_space.align_chain` within the limit, with
    elastic matching the fold-aware choice among near-optimal alignments), ``d`` the distance of the aligned
    pair (``ShapeSpace(n_samples, elastic, realign=max_rotation is None).dist``, the length of the morph's
    segment), ``c`` how many of the :data:`CROSSING_CHECKS` in-between shapes of its geodesic cross
    themselves (:func:`~shapes_core.polygon.crossing_frames`); ``d_m`` and ``c_m`` the same with keyframe
    ``i`` mirrored (x -> -x; the measures ignore translation, so any vertical axis gives the same). Keyframe
    ``i`` gets a hint where the mirrored morph is better by both measures: ``d - d_m >= min_difference`` and
    ``c_m <= c``, and either ``1 - d_m / d >= threshold`` or ``c_m < c`` (fewer crossing in-between shapes
    make a smaller gain count). A clearly shorter mirror whose morph crosses itself more often gets none.
    (Where no morph has these settings, with fewer than 32 or more than 2000 samples or a limit below 1 or
    above 180 degrees, the pair is aligned by ``align_chain`` alone.)

    The keyframes are taken in order, each compared with its predecessor as the chain will be once the
    hints are followed: after a hint for keyframe ``i``, keyframe ``i + 1`` is compared with keyframe ``i``
    mirrored. So a keyframe that faces like a hinted predecessor gets a hint of its own (it faces the other
    way from the fixed chain), and one that only looked better mirrored because its predecessor faced the
    other way gets none. Otherwise the outlines are used as given: a keyframe the user mirrored already is
    compared mirrored.

    A pair whose mirror image is no better by a wide margin at :data:`SCREEN_SAMPLES` samples is not compared
    at ``n_samples``: the costly comparison is made only where a hint is possible. The screen aligns by the
    best alignment and measures distances only; its gain, with the distance as it is raised by the slack the
    fold-aware choice may take (:data:`~shapes_core.morphing.correspondence.DISTANCE_SLACK`), must reach
    ``min(threshold, min_difference / d) - SCREEN_MARGIN``, the smallest gain a hint can have less the
    margin.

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
        Smallest relative improvement reported where the mirror does not cross itself less (default 0.15: the
        mirror is at least 15 % closer).
    max_rotation : float, optional
        The turn limit of the morph, in radians (:attr:`~shapes_core.settings.MorphSettings.rotation_limit`,
        the morph's default with pose "keep"): the pairs are matched within it, as the morph matches them. A
        keyframe facing the other way cannot be matched turned over within the limit, so the morph matches
        it head to tail even where the best match at any rotation is not much worse than the mirror's
        (MPEG-7 horse-1 -> deer-1: 9 % at any rotation, 26 % within 45 degrees). Default: any rotation (the
        morph's with pose "normalize" or no limit).
    min_difference : float >= 0
        Smallest absolute improvement ``d - d_m`` reported (default 0.05): a (nearly) left-right symmetric
        shape is as close to its mirror image as the distance can tell, and never gets a hint.
    should_stop : callable, optional
        Polled before each alignment, distance and crossing check; raises :class:`~shapes_core.errors.Cancelled`.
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
    # the best alignments at few samples; the morph's own alignment of the pair as it is may be up to
    # ``space.slack`` longer than the best (never shorter), which raises the gain the mirror can have
    screen = _Comparison(min(SCREEN_SAMPLES, n_samples), bool(elastic), max_rotation, crossings=False, morph=False)
    slack = space.slack

    def clearly_not_mirrored(a, b) -> bool:
        """At :data:`SCREEN_SAMPLES` samples the mirror image is no better by a wide margin: no hint."""
        if screen.n_samples >= n_samples:
            return False
        d, d_m, _, _ = screen.both(a, b, should_stop)
        return d <= 0 or 1.0 - d_m / ((1.0 + slack) * d) < min(threshold, min_difference / d) - SCREEN_MARGIN

    hints: list[MirrorHint] = []
    if len(arrays) < 2:
        return hints
    pairs = len(arrays) - 1
    previous, previous_hinted = arrays[0], False  # keyframe i - 1 as the chain will have it (mirrored if hinted)
    for i in range(1, len(arrays)):
        current, hinted = arrays[i], False
        if not clearly_not_mirrored(previous, current):
            d, d_m, c, c_m = space.both(previous, current, should_stop)
            gain = 1.0 - d_m / d if d > 0 else 0.0
            if _mirror_is_better(d, d_m, c, c_m, threshold, min_difference):
                hints.append(
                    MirrorHint(
                        i,
                        names[i],
                        float(d),
                        float(d_m),
                        float(gain),
                        crossings=c,
                        mirrored_crossings=c_m,
                        checked=len(CROSSING_CHECKS),
                        previous_mirrored=previous_hinted,
                    )
                )
                current, hinted = mirror_outline(current), True
        previous, previous_hinted = current, hinted
        if progress is not None:
            progress(i / pairs)
    return hints


def _mirror_is_better(d: float, d_m: float, c: int, c_m: int, threshold: float, min_difference: float) -> bool:
    """The mirrored pair is the better morph: shorter by at least ``min_difference`` and with no more crossing
    in-between shapes, and either shorter by ``threshold`` (relative) or with fewer crossing shapes."""
    if not (d > 0 and d_m < d and d - d_m >= min_difference and c_m <= c):
        return False
    return 1.0 - d_m / d >= threshold or c_m < c
