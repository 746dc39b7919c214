"""Mirrored keyframes: a keyframe that faces the other way gets a hint; similar and symmetric ones never do."""

import dataclasses

import numpy as np
import pytest

from shapes_core.errors import Cancelled, InvalidInputError
from shapes_core.mirror import MirrorHint, mirror_image, mirror_outline
from shapes_core.mirror import mirror_hints as _mirror_hints

N = 64  # points per outline in the comparisons (the default 200 is slower and tells the same)


def mirror_hints(*args, **kwargs):
    kwargs.setdefault("n_samples", N)
    return _mirror_hints(*args, **kwargs)


def chaikin(poly, rounds=3):
    """Corner cutting: a smooth closed outline through the rounded corners of ``poly``."""
    p = np.asarray(poly, float)
    for _ in range(rounds):
        q = np.roll(p, -1, axis=0)
        p = np.stack([0.75 * p + 0.25 * q, 0.25 * p + 0.75 * q], axis=1).reshape(-1, 2)
    return p


def letter_p():
    """A "P" without its hole: a stem with a bowl on the upper right. No axis of symmetry at all."""
    return chaikin(np.array([(0, 0), (1, 0), (1, 2), (2, 2), (2.6, 2.5), (2.6, 3.2), (2, 3.6), (0, 3.6)]) * 50)


def quadruped():
    """A side view of a four-legged animal, head up on the right, tail on the left (image coordinates)."""
    return chaikin(
        np.array(
            [
                (20, 60),
                (40, 50),
                (110, 50),
                (130, 20),
                (150, 15),
                (160, 30),
                (140, 45),
                (135, 60),
                (135, 110),
                (125, 110),
                (122, 75),
                (100, 80),
                (98, 110),
                (88, 110),
                (88, 80),
                (60, 80),
                (58, 110),
                (48, 110),
                (48, 80),
                (38, 80),
                (35, 110),
                (25, 110),
                (28, 72),
                (5, 90),
                (0, 85),
            ],
            float,
        )
    )


def vase():
    """A left-right symmetric outline (x -> -x maps it onto itself)."""
    t = np.linspace(0, 2 * np.pi, 240, endpoint=False)
    r = 1 + 0.25 * np.cos(3 * t + np.pi / 2) + 0.1 * np.cos(2 * t)  # even in t -> pi - t: mirror symmetric
    return np.c_[r * np.cos(t), r * np.sin(t)] * 80


def rotate(xy, deg, scale=1.0, shift=(0.0, 0.0)):
    a = np.radians(deg)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return np.asarray(xy, float) @ r.T * scale + np.asarray(shift)


def deform(xy, amount=4.0):
    """A smooth, small non-mirroring deformation (bend plus a rotation, scale and shift)."""
    d = np.asarray(xy, float).copy()
    d[:, 0] += amount * np.sin(d[:, 1] / 40)
    d[:, 1] += 0.5 * amount * np.cos(d[:, 0] / 55)
    return rotate(d, 12, 1.3, (100, 20))


@pytest.mark.parametrize("shape", [letter_p, quadruped])
@pytest.mark.parametrize("elastic", [True, False])
def test_a_mirror_image_keyframe_gets_a_hint(shape, elastic):
    a = shape()
    b = rotate(mirror_outline(deform(a, 2.0)), -8, 0.7, (300, 40))  # faces the other way, elsewhere, smaller
    hints = mirror_hints([a, b], ["left", "right"], n_samples=100, elastic=elastic)
    assert len(hints) == 1
    h = hints[0]
    assert isinstance(h, MirrorHint) and h.index == 1 and h.name == "right"
    assert h.gain > 0.5 and h.gain == pytest.approx(1 - h.mirrored_distance / h.distance)
    assert h.mirrored_distance < h.distance
    with pytest.raises(dataclasses.FrozenInstanceError):
        h.gain = 0.0


@pytest.mark.parametrize("shape", [letter_p, quadruped])
def test_a_slightly_deformed_copy_facing_the_same_way_gets_none(shape):
    a = shape()
    assert mirror_hints([a, deform(a), deform(deform(a), 3.0)], n_samples=100) == []
    assert mirror_hints([a, deform(a)], n_samples=64, elastic=False) == []


@pytest.mark.parametrize("elastic", [True, False])
def test_a_left_right_symmetric_shape_gets_none(elastic):
    v = vase()
    np.testing.assert_allclose(np.sort(mirror_outline(v), axis=0), np.sort(v, axis=0), atol=1e-9)  # symmetric
    for n in (48, 100):
        assert (
            mirror_hints([v, mirror_outline(v), rotate(v, 30, 1.5, (5, 5)), deform(v)], n_samples=n, elastic=elastic)
            == []
        )


def test_the_message_names_the_keyframe_and_the_fix():
    a = letter_p()
    (h,) = mirror_hints([a, deform(a), mirror_outline(a)], ["p-1", "p-2", "horse-7"])
    assert h.index == 2
    text = h.message()
    percent = int(np.floor(100 * h.gain))
    assert text == (
        f"keyframe 3 (horse-7) faces the other way from keyframe 2: mirrored it matches {percent} % "
        "better; mirror it with --mirror 3 or the keyframe's Mirror box"
    )
    assert h.message(number=5, previous=3).startswith("keyframe 5 (horse-7) faces the other way from keyframe 3")
    assert "--mirror 5 " in h.message(number=5, previous=3)
    assert "mirrored now" in h.message(mirrored=True) and "take the mirror off" in h.message(mirrored=True)
    (unnamed,) = mirror_hints([a, mirror_outline(a)])
    assert unnamed.name is None and unnamed.message().startswith("keyframe 2 faces the other way from keyframe 1:")


def test_the_outlines_are_compared_as_the_user_has_them():
    a, m = letter_p(), mirror_outline(letter_p())
    # along the chain as it will be once the hints are followed: with the second keyframe mirrored, the
    # third (facing as the second did) faces the other way from it, and one facing as the first does not
    first, second = mirror_hints([a, m, m])
    assert (first.index, first.previous_mirrored) == (1, False)
    assert (second.index, second.previous_mirrored) == (2, True)
    assert [h.index for h in mirror_hints([a, m, a])] == [1]
    assert mirror_hints([m, mirror_outline(m)]) != []  # a mirrored first keyframe too
    assert mirror_hints([m, m + 7]) == []


def test_threshold_decides():
    a = letter_p()
    b = mirror_outline(a)
    assert mirror_hints([a, b], threshold=0.99, min_difference=0.0)  # gain is ~1
    assert all(h.gain < 0.15 for h in mirror_hints([a, deform(a)], threshold=0.0, min_difference=0.0))


def test_fewer_than_two_outlines_give_no_hint():
    assert mirror_hints([]) == []
    assert mirror_hints([letter_p()], ["only"]) == []


@pytest.mark.parametrize(
    "args, kwargs, match",
    [
        (([np.zeros((5, 3)), np.zeros((5, 2))],), {}, r"outlines\[0\].*shape \(M, 2\)"),
        (([letter_p(), np.full((20, 2), np.nan)],), {}, r"outlines\[1\].*NaN"),
        (([letter_p(), "abc"],), {}, r"outlines\[1\]"),
        (("abc",), {}, "sequence"),
        (([letter_p(), letter_p()], ["a"]), {}, "names has 1 entries for 2 outlines"),
        (([letter_p(), letter_p()],), {"threshold": 1.5}, "threshold"),
        (([letter_p(), letter_p()],), {"threshold": True}, "threshold"),
        (([letter_p(), letter_p()],), {"min_difference": -1}, "min_difference"),
        (([letter_p(), letter_p()],), {"n_samples": 3}, "n_samples"),
        (([letter_p(), letter_p()],), {"elastic": "yes"}, "elastic"),
    ],
)
def test_bad_input_is_a_clear_error(args, kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        mirror_hints(*args, **kwargs)


def test_a_degenerate_outline_is_named():
    line = np.c_[np.linspace(0, 100, 30), np.zeros(30)]
    with pytest.raises(InvalidInputError, match=r"outlines\[1\] \(flat\)"):
        mirror_hints([letter_p(), line], ["p", "flat"])


def test_stop_and_progress():
    a = letter_p()
    seen = []
    mirror_hints([a, a + 1, a + 2], progress=seen.append)
    assert seen == [0.5, 1.0]
    with pytest.raises(Cancelled):
        mirror_hints([a, a + 1], should_stop=lambda: True)


def test_mirror_image_flips_columns_and_mirror_outline_negates_x():
    img = np.arange(2 * 3 * 4).reshape(2, 3, 4)
    flipped = mirror_image(img)
    assert flipped.flags.c_contiguous and np.array_equal(flipped, img[:, ::-1])
    assert np.array_equal(mirror_image(img[..., 0]), img[:, ::-1, 0])
    np.testing.assert_array_equal(mirror_outline([[1.0, 2.0], [3.0, 4.0]]), [[-1.0, 2.0], [-3.0, 4.0]])


def test_the_coarse_screen_changes_no_verdict(monkeypatch):
    """With the morph's 120 samples, pairs whose mirror is clearly no better at 64 samples are not compared at
    120: the hints are exactly those of comparing every pair in full, mirrored keyframes included."""
    from shapes_core import mirror

    sequence = [
        quadruped(),
        mirror_outline(deform(rotate(quadruped(), 8))),  # faces the other way: a hint
        deform(rotate(mirror_outline(quadruped()), -5), 3.0),  # faces as the one before: none
        letter_p(),
        mirror_outline(deform(letter_p())),  # a hint
        vase(),  # symmetric: none
        deform(vase()),
    ]
    screened = [h.index for h in mirror.mirror_hints(sequence, n_samples=120)]
    monkeypatch.setattr(mirror, "SCREEN_SAMPLES", 10**6)  # no screen: every pair compared at 120 samples
    full = [h.index for h in mirror.mirror_hints(sequence, n_samples=120)]
    assert screened == full and 1 in full and 4 in full


def test_with_the_morph_s_turn_limit_the_hint_also_compares_the_matches_the_morph_makes():
    """A deer facing left before a rearing horse facing right (the procedural test shapes): at any rotation
    the mirrored horse is 10 % closer, within the morph's 45 degrees 18 % (the deer cannot be turned over onto
    the horse, so the morph matches head to tail); no in-between shape crosses itself either way. The pair is
    matched as the morph matches it, with or without the limit, and the distances are the morph's own
    (``Morph.distances``, an independent path through the keyframe chain)."""
    import math
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import hard_shapes as hs

    from shapes_core.contours import extract_contour
    from shapes_core.morph import Keyframe, Morph
    from shapes_core.settings import MorphSettings

    deer = extract_contour(hs.deer(0.15, "left"))
    horse = extract_contour(hs.horse(0.25, "right"))
    settings = MorphSettings(n_samples=N)
    limit = settings.rotation_limit
    assert limit == pytest.approx(math.radians(45.0))
    free = mirror_hints([deer, horse], threshold=0.0, min_difference=0.0)
    limited = mirror_hints([deer, horse], threshold=0.0, min_difference=0.0, max_rotation=limit)
    assert len(free) == 1 and len(limited) == 1
    assert limited[0].gain > free[0].gain + 0.01, (free, limited)
    for hint, morph_settings in ((limited[0], settings), (free[0], MorphSettings(n_samples=N, max_rotation=180))):
        morph_d = Morph([Keyframe(deer), Keyframe(horse)], morph_settings).distances[0]
        morph_d_m = Morph([Keyframe(deer), Keyframe(mirror_outline(horse))], morph_settings).distances[0]
        assert hint.distance == pytest.approx(morph_d, rel=1e-9)
        assert hint.mirrored_distance == pytest.approx(morph_d_m, rel=1e-9)
        assert hint.crossings == hint.mirrored_crossings  # the distances decide
    # a threshold between the two gains: only the comparison with the morph's limit gives the hint
    between = (free[0].gain + limited[0].gain) / 2
    assert mirror_hints([deer, horse], threshold=between, min_difference=0.0) == []
    assert [
        h.index for h in mirror_hints([deer, horse], threshold=between, min_difference=0.0, max_rotation=limit)
    ] == [1]
    # same-facing keyframes get no hint either way
    left = extract_contour(hs.horse(0.25, "left"))
    assert mirror_hints([deer, left], max_rotation=limit) == mirror_hints([deer, left]) == []


def test_a_bad_max_rotation_is_refused_by_name():
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [0, 5], [5, 5], [5, 2], [2, 2]], float)
    for bad in (-0.1, float("nan"), float("inf"), "45"):
        with pytest.raises(InvalidInputError, match="max_rotation"):
            mirror_hints([square, square], max_rotation=bad)
