"""The mirror decision (issue 20): a hint only where the mirrored morph is better by the morph's own measures.

A keyframe gets a hint where, matched as the morph matches the pair (the morph's keyframe alignment within
its turn limit, the distance of the aligned pair), its mirror image is closer *and* the geodesic between the
two crosses itself no more often; and the keyframes are compared along the chain as it will be once the
hints are followed (after a hint, the next keyframe is compared with the hinted one mirrored).

The procedural shapes come from ``hard_shapes``; the MPEG-7 cases of the issue run where the silhouettes are
at hand (``SHAPEMORPH_MPEG7``, default ``/work/shared/real-shapes/mpeg7``) and are skipped elsewhere.
"""

import functools
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shapes_core import mirror
from shapes_core.contours import extract_contour, load_image
from shapes_core.mirror import CROSSING_CHECKS, mirror_hints, mirror_outline
from shapes_core.morphing.keyframes import Keyframe, align_keyframes
from shapes_core.polygon import crossing_frames
from shapes_core.settings import MorphSettings
from shapes_core.shape_space import ShapeSpace

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hard_shapes as hs  # noqa: E402

LIMIT = MorphSettings().rotation_limit  # the morph's default turn limit, 45 degrees
MPEG7 = Path(os.environ.get("SHAPEMORPH_MPEG7", "/work/shared/real-shapes/mpeg7"))
needs_mpeg7 = pytest.mark.skipif(not MPEG7.is_dir(), reason="the MPEG-7 silhouettes are not at hand")


def morph_measures(a, b, n_samples, elastic=True, limit=LIMIT):
    """``(distance, crossing in-between shapes)`` of the pair ``a -> b`` as the morph matches it, from the
    definition: the pair aligned as a morph of the two aligns them (``align_keyframes``), the distance of the
    aligned pair as the morph measures it, and the in-between shapes of its geodesic at s = 0.05, 0.10, ...,
    0.95 that cross themselves."""
    settings = MorphSettings(n_samples=n_samples, elastic=elastic, max_rotation=180.0 if limit is None else 45.0)
    assert settings.rotation_limit == limit
    chain = align_keyframes([Keyframe(a), Keyframe(b)], settings)
    space = ShapeSpace(n_samples, elastic, realign=limit is None)
    d = float(space.dist(chain.q[0], chain.q[1]))
    s = np.linspace(0.0, 1.0, 21)[1:-1]
    c = int(crossing_frames(space.to_curve(space.geodesic(chain.q[0], chain.q[1], s))).sum())
    return d, c


def verdicts(outlines, n_samples, limit=LIMIT, threshold=0.15, min_difference=0.05):
    """The hints by the definition, keyframe by keyframe along the chain: ``[(i, d, d_m, c, c_m,
    previous mirrored)]``, each keyframe compared with its predecessor as the chain has it once the earlier
    hints are followed."""
    found, previous, previous_hinted = [], outlines[0], False
    for i in range(1, len(outlines)):
        current = outlines[i]
        d, c = morph_measures(previous, current, n_samples, limit=limit)
        d_m, c_m = morph_measures(previous, mirror_outline(current), n_samples, limit=limit)
        better = d_m < d and d - d_m >= min_difference and c_m <= c and (1 - d_m / d >= threshold or c_m < c)
        if better:
            found.append((i, d, d_m, c, c_m, previous_hinted))
            current = mirror_outline(current)
        previous, previous_hinted = current, better
    return found


@functools.cache
def procedural(name: str) -> np.ndarray:
    """A procedural silhouette's outline: ``horse0.25`` (gallop phase), ``deer``, ``camel``..., facing right."""
    if name.startswith("horse"):
        return np.asarray(extract_contour(hs.horse(float(name[5:]), "right")), float)
    return np.asarray(extract_contour(getattr(hs, name)(facing="right")), float)


def facing(name: str, left: bool) -> np.ndarray:
    return mirror_outline(procedural(name)) if left else procedural(name)


@functools.cache
def mpeg7(name: str) -> np.ndarray:
    return np.asarray(extract_contour(load_image(MPEG7 / f"{name}.gif")), float)


# ------------------------------------------------------------------ the chain (procedural)
N = 64  # samples of the procedural cases (nothing is screened at 64)


def test_a_keyframe_after_a_mirrored_one_is_compared_with_it_mirrored():
    """A standing horse facing right, a galloping one facing left, a rearing one facing left. The galloping
    horse faces the other way: a hint. Once it is mirrored the rearing horse faces the other way from it: a
    hint too, which comparing the keyframes pair by pair as given could not see (it faces as the galloping
    horse does). With the galloping horse mirrored by the user, the rearing one gets the same hint on its
    own."""
    standing, galloping, camel = facing("horse0.0", False), facing("horse0.75", True), facing("horse0.5", True)
    hints = mirror_hints([standing, galloping, camel], ["stand", "gallop", "rear"], n_samples=N, max_rotation=LIMIT)
    assert [(h.index, h.previous_mirrored) for h in hints] == [(1, False), (2, True)]
    camel_hint = hints[1]
    assert camel_hint.gain > mirror.DEFAULT_THRESHOLD and camel_hint.checked == len(CROSSING_CHECKS)
    assert camel_hint.mirrored_crossings <= camel_hint.crossings
    assert camel_hint.message().startswith(
        "keyframe 3 (rear) faces the other way from keyframe 2 once that one is flipped as suggested: mirrored "
    )
    # the user followed the first hint: the camel's hint stands alone, with the same numbers
    (alone,) = mirror_hints([standing, mirror_outline(galloping), camel], n_samples=N, max_rotation=LIMIT)
    assert alone.index == 2 and not alone.previous_mirrored
    assert alone.distance == pytest.approx(camel_hint.distance, rel=1e-6)
    assert (alone.crossings, alone.mirrored_crossings) == (camel_hint.crossings, camel_hint.mirrored_crossings)


def test_fewer_crossing_shapes_make_a_smaller_gain_count():
    """A standing horse facing right, a rearing one facing left, a deer facing left: once the rearing horse
    is mirrored, the deer mirrored is only 13 % closer, below the threshold, but its morph has no crossing
    in-between shape where the one as it is has 11 of 19: a hint."""
    standing, rearing, elephant = facing("horse0.0", False), facing("horse0.5", True), facing("deer", True)
    hints = mirror_hints([standing, rearing, elephant], n_samples=N, max_rotation=LIMIT)
    assert [(h.index, h.previous_mirrored) for h in hints] == [(1, False), (2, True)]
    h = hints[1]
    assert h.gain < mirror.DEFAULT_THRESHOLD and h.mirrored_crossings < h.crossings
    assert f"({h.crossings} of 19 in-between outlines cross themselves, mirrored {h.mirrored_crossings})" in (
        h.message()
    )


def test_a_keyframe_that_looked_better_mirrored_only_because_of_its_predecessor_gets_no_hint():
    """Three horses, the second facing the other way. Compared as given, the third (facing as the first)
    also matches the second better mirrored; once the second is mirrored it matches as it is."""
    a, b, c = facing("horse0.0", False), facing("horse0.5", True), facing("horse0.75", False)
    assert [h.index for h in mirror_hints([b, c], n_samples=N, max_rotation=LIMIT)] == [1]  # the pair alone
    assert [h.index for h in mirror_hints([a, b, c], n_samples=N, max_rotation=LIMIT)] == [1]


# ------------------------------------------------------------------ the MPEG-7 cases
@needs_mpeg7
def test_mpeg7_a_closer_mirror_whose_morph_crosses_itself_more_gets_no_hint():
    """MPEG-7 elephant-7 -> elephant-8: mirrored, the second elephant is 27 % closer at any rotation, which
    used to decide (a hint for keyframe 2). As the morph matches the pair (within the turn limit, choosing
    among near alignments one that folds less) the mirror is closer, but less than the threshold, and its
    morph crosses itself no less often (4 of the 19 in-between shapes either way; with the exact best match
    it was 10 mirrored against 4). No hint."""
    chain = [mpeg7(f"elephant-{k}") for k in (7, 8, 9, 10)]
    d, c = morph_measures(chain[0], chain[1], 200)
    d_m, c_m = morph_measures(chain[0], mirror_outline(chain[1]), 200)
    assert d_m < d and 1 - d_m / d < mirror.DEFAULT_THRESHOLD and c_m >= c  # closer, not clearly, no fewer folds
    assert mirror_hints(chain, max_rotation=LIMIT) == []


@needs_mpeg7
def test_mpeg7_horse_deer_camel_the_camel_gets_a_hint_with_the_deer_s():
    """MPEG-7 horse-2 -> deer-2 -> camel-2: the deer faces the other way from the horse, and the camel as the
    deer. Compared pair by pair as given, only the deer got a hint (the camel got its own only once the deer
    was mirrored); along the chain both get one at once, the camel's compared with the deer mirrored: 7 of
    the 19 in-between shapes cross themselves, none mirrored."""
    names = ["horse-2", "deer-2", "camel-2"]
    horse, deer, camel = (mpeg7(n) for n in names)
    both = mirror_hints([horse, deer, camel], names, max_rotation=LIMIT)
    assert [(h.index, h.previous_mirrored) for h in both] == [(1, False), (2, True)]
    assert both[1].mirrored_crossings < both[1].crossings
    (alone,) = mirror_hints([horse, mirror_outline(deer), camel], names, max_rotation=LIMIT)
    assert alone.index == 2 and alone.distance == pytest.approx(both[1].distance, rel=1e-6)


# ------------------------------------------------------------------ the property
POOL = ["horse0.0", "horse0.25", "horse0.5", "horse0.75", "deer", "camel", "elephant", "bird", "fish", "cup"]


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    chain=st.lists(st.tuples(st.sampled_from(POOL), st.booleans()), min_size=2, max_size=4),
    limited=st.booleans(),
)
def test_the_hints_are_exactly_where_the_mirrored_morph_is_better_along_the_chain(chain, limited):
    """Random chains of procedural animals, each facing left or right, with and without the turn limit (64
    samples, where nothing is screened): every hint's mirrored pair has the shorter matched distance and no
    more crossing in-between shapes, measured independently from the definition along the chain, and the
    hints are exactly the keyframes where that holds clearly."""
    outlines = [facing(name, left) for name, left in chain]
    limit = LIMIT if limited else None
    hints = mirror_hints(outlines, n_samples=64, max_rotation=limit)
    expected = verdicts(outlines, 64, limit=limit)
    assert [h.index for h in hints] == [v[0] for v in expected], (chain, hints, expected)
    for h, (_, d, d_m, c, c_m, previous_mirrored) in zip(hints, expected):
        assert h.mirrored_distance < h.distance and h.mirrored_crossings <= h.crossings
        assert (h.distance, h.mirrored_distance) == pytest.approx((d, d_m), rel=1e-9)
        assert (h.crossings, h.mirrored_crossings, h.previous_mirrored) == (c, c_m, previous_mirrored)


@needs_mpeg7
@pytest.mark.parametrize(
    "names",
    [
        ("elephant-15", "elephant-16", "elephant-17", "elephant-18"),
        ("cup-4", "cup-5", "cup-6", "cup-7"),
        ("camel-14", "camel-15", "camel-16", "camel-17"),
    ],
)
def test_mpeg7_every_hint_s_mirrored_pair_is_closer_and_crosses_itself_no_more(names):
    """Real chains at the morph's 200 samples (screened at 64): each hint holds by the definition, along the
    chain with the earlier hints followed."""
    outlines = [mpeg7(n) for n in names]
    hints = mirror_hints(outlines, names, max_rotation=LIMIT)
    assert hints
    hinted = {h.index for h in hints}
    for h in hints:
        previous = outlines[h.index - 1]
        if h.index - 1 in hinted:
            previous = mirror_outline(previous)
        assert h.previous_mirrored == (h.index - 1 in hinted)
        d, c = morph_measures(previous, outlines[h.index], 200)
        d_m, c_m = morph_measures(previous, mirror_outline(outlines[h.index]), 200)
        assert d_m < d and c_m <= c
        assert (h.distance, h.mirrored_distance, h.crossings, h.mirrored_crossings) == (
            pytest.approx(d, rel=1e-9),
            pytest.approx(d_m, rel=1e-9),
            c,
            c_m,
        )


# ------------------------------------------------------------------ the rule, on given measures
def test_the_rule_needs_a_shorter_distance_and_no_more_crossings(monkeypatch):
    """The decision on given measures (``(d, d_m, c, c_m)`` per pair): 30 % closer but crossing more: no
    hint; 8 % closer with fewer crossings: a hint; closer by less than ``min_difference``: none; the next
    pair is measured against the hinted keyframe mirrored."""
    seen = []
    table = iter(
        [
            (1.0, 0.7, 2, 3),  # keyframe 1: the false hint of old (30 % closer, crosses more): none
            (0.8, 0.735, 3, 0),  # keyframe 2: 8 % closer, 0.065 shorter, fewer crossings: a hint
            (0.8, 0.5, 0, 0),  # keyframe 3 (against keyframe 2 mirrored): a hint
            (0.80, 0.77, 5, 0),  # keyframe 4: fewer crossings but only 0.03 shorter: none
        ]
    )

    def both(self, a, b, should_stop=None):
        seen.append(float(np.mean(a[:, 0])))  # which keyframe, which way: keyframe k is the cup times k + 1
        return next(table)

    monkeypatch.setattr(mirror._Comparison, "both", both)
    monkeypatch.setattr(mirror, "SCREEN_SAMPLES", 10**6)  # no screen: the table is the full comparison's
    cup = procedural("cup")
    hints = mirror_hints([cup * (k + 1) for k in range(5)], n_samples=64)
    assert [(h.index, h.previous_mirrored) for h in hints] == [(2, False), (3, True)]
    assert (hints[0].crossings, hints[0].mirrored_crossings, hints[0].checked) == (3, 0, 19)
    # the predecessor each keyframe was compared with: keyframes 0, 1 as given, 2 and 3 mirrored (hinted)
    x = float(np.mean(cup[:, 0]))
    np.testing.assert_allclose(seen, [x, 2 * x, -3 * x, -4 * x], rtol=1e-9)


def test_the_message_tells_the_crossings_only_where_they_decide():
    h = mirror.MirrorHint(2, "camel", 0.8, 0.7, 0.125, crossings=3, mirrored_crossings=0, checked=19)
    assert h.message() == (
        "keyframe 3 (camel) faces the other way from keyframe 2: mirrored it matches 12 % better (3 of 19 "
        "in-between outlines cross themselves, mirrored 0); mirror it with --mirror 3 or the keyframe's Mirror box"
    )
    same = mirror.MirrorHint(2, None, 0.8, 0.5, 0.375, crossings=1, mirrored_crossings=1, checked=19)
    assert "in-between" not in same.message() and "once" not in same.message()
    after = mirror.MirrorHint(2, None, 0.8, 0.5, 0.375, previous_mirrored=True)
    assert after.message(mirrored=True).startswith(
        "keyframe 3 faces the other way from keyframe 2 once that one is flipped as suggested: mirrored it "
        "matches 37 % better; it is mirrored now: take the mirror off"
    )
    assert math.isclose(mirror.MirrorHint(1, None, 1.0, 0.5, 0.5).checked, 0)
