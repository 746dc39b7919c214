"""Morphs between dissimilar shapes (issue 20): correspondence that avoids folds, untangling that keeps the
path moving, a fit that does not balloon, and the per-segment report. The shapes are the project's own
(:mod:`hard_shapes`); ``benchmarks/bench_dissimilar.py`` prints the whole table, MPEG-7 chains included."""

import morph_quality as mq
import numpy as np
import pytest
from hard_shapes import SHAPES

from shapes_core.morph import Morph
from shapes_core.morphing.correspondence import DISTANCE_SLACK, FOLD_CHECKS, FoldAwareChoice
from shapes_core.morphing.untangle import MIN_VELOCITY_FACTOR
from shapes_core.settings import MorphSettings
from shapes_core.shape_space import ShapeSpace, align_chain


def keyframes(*names):
    return [mq.image_keyframe(SHAPES[n](), n) for n in names]


def default_measures(*names, n_frames=61):
    """The default morph's overshoot, keyframe speed ratios and crossing share (the table's measures that
    need no other morph)."""
    morph = Morph(keyframes(*names), MorphSettings())
    frames = mq.morph_frames(morph, n_frames)
    over = mq.overshoot(frames.frames, frames.segment, morph.keyframe_outlines)
    ratios = mq.keyframe_speeds(frames.frames, frames.keyframe_frames)
    return over, ratios, mq.crossing_share(frames.frames, frames.keyframe_frames)


@pytest.fixture(scope="module")
def horse_deer_camel():
    keys = keyframes("horse", "deer", "camel")
    return keys, Morph(keys, MorphSettings())


@pytest.fixture(scope="module")
def horse_deer_camel_row(horse_deer_camel):
    return mq.sequence_row("horse -> deer -> camel", horse_deer_camel[0])


def test_horse_deer_camel_meets_every_target_of_the_table(horse_deer_camel_row):
    """Before issue 20 this morph crossed itself in 45 % of its in-between frames (the C0 geodesic of its
    correspondence 64 %) and stopped at the deer (velocity zeroed by untangling)."""
    row = horse_deer_camel_row
    assert row["crossings_default"] <= mq.CROSSING_MAX
    assert row["crossings_default"] <= min(row["crossings_naive"], row["crossings_c0"])
    assert row["resting"] == 0, row["speed_ratios"]
    assert row["size_excess"] <= mq.SIZE_EXCESS_MAX and row["extent_excess"] <= mq.EXTENT_EXCESS_MAX
    assert not mq.naive_looks_better(row)


def test_the_cup_octopus_deer_bird_morph_does_not_balloon():
    """The fit's handles stay in each segment's corridor: before, a frame here was 33 % larger than both its
    keyframes (the corridor bound of the shape path and the monotone pose track take that out)."""
    over, ratios, _ = default_measures("cup", "octopus", "deer", "bird")
    assert over.max_size_excess <= mq.SIZE_EXCESS_MAX
    assert not mq.resting_keyframes(ratios).any(), ratios


def test_fold_aware_choice_picks_a_near_alignment_that_folds_less():
    keys = keyframes("horse", "deer", "camel")
    outlines = [k.outline for k in keys]
    settings = MorphSettings()
    space = ShapeSpace(settings.n_samples, True, realign=False)
    limit = settings.rotation_limit
    plain = align_chain(outlines, settings.n_samples, True, max_rotation=limit)
    chosen = align_chain(outlines, settings.n_samples, True, max_rotation=limit, choose=FoldAwareChoice(space))
    folds = chosen.folds
    assert np.all(folds[0] == -1)  # the first keyframe is aligned to nothing
    assert np.all(folds[1:, 1] <= folds[1:, 0])  # never more folds than the best alignment
    improved = np.flatnonzero(folds[1:, 1] < folds[1:, 0]) + 1
    assert improved.size > 0
    choice = FoldAwareChoice(space)
    bounded = 0
    for i in improved:  # the counts are those of the geodesics, recomputed independently here
        shapes = space.geodesic(chosen.q[i - 1], chosen.q[i], FOLD_CHECKS)
        from shapes_core.polygon import crossing_frames

        assert crossing_frames(space.to_curve(shapes)).sum() == folds[i, 1]
        if np.array_equal(chosen.q[i - 1], plain.q[i - 1]):  # the same reference: the slack bounds the choice
            best_d = float(space.dist(plain.q[i - 1], plain.q[i]))
            assert float(space.dist(chosen.q[i - 1], chosen.q[i])) <= (1 + DISTANCE_SLACK) * best_d + 1e-6
            bounded += 1
    assert bounded > 0
    assert choice.slack == DISTANCE_SLACK
    # the elastic distance the library reports is the best alignment's, not the morph's choice
    # (at any rotation; the morph's pair, chosen to fold less within the turn limit, is never shorter)
    free = ShapeSpace(settings.n_samples, True)
    for i in improved:
        d = float(free.distance(outlines[i - 1], outlines[i]))
        assert d <= float(space.dist(chosen.q[i - 1], chosen.q[i])) + 1e-6


def test_a_pair_whose_best_alignment_does_not_fold_keeps_it():
    keys = keyframes("heart", "apple")
    outlines = [k.outline for k in keys]
    space = ShapeSpace(200, True)
    plain = align_chain(outlines, 200, True)
    chosen = align_chain(outlines, 200, True, choose=FoldAwareChoice(space))
    assert tuple(chosen.folds[1]) == (0, 0, 0)
    np.testing.assert_array_equal(chosen.q, plain.q)


def test_untangling_keeps_the_keyframes_moving_and_c1(horse_deer_camel):
    _, morph = horse_deer_camel
    assert np.all(morph.velocity_scale >= MIN_VELOCITY_FACTOR)
    curve = morph.shape_curve
    space = morph.space
    for j, t in enumerate(curve.times[1:-1]):  # one-sided velocities at the interior keyframe agree
        eps = 1e-5
        left = space.log(curve.evaluate(np.array([t]))[0], curve.evaluate(np.array([t - eps]))[0]) / -eps
        right = space.log(curve.evaluate(np.array([t]))[0], curve.evaluate(np.array([t + eps]))[0]) / eps
        assert np.linalg.norm(left - right) <= 1e-2 * np.linalg.norm(right)
        assert np.linalg.norm(right) > 0.1 * np.linalg.norm(curve.knot_velocities[j]) > 0


def test_the_pull_moves_a_segment_towards_its_geodesic_and_leaves_the_knots():
    keys = keyframes("octopus", "bat", "horse")
    morph = Morph(keys, MorphSettings())
    pulled = [f for f in morph.path.segment_fits if f.pull > 0]
    assert pulled, [f for f in morph.path.segment_fits]
    curve = morph.shape_curve
    k = pulled[0].index
    s = np.array([0.5])
    geo = morph.space.geodesic(curve.segments[k][0], curve.segments[k][-1], s)
    unpulled_pull, curve.geodesic_pull = curve.geodesic_pull, None
    try:
        plain_mid = curve.evaluate_local(np.array([k]), s)[0]
        plain_ends = curve.evaluate_local(np.array([k, k]), np.array([0.0, 1.0]))
    finally:
        curve.geodesic_pull = unpulled_pull
    mid = curve.evaluate_local(np.array([k]), s)[0]
    ends = curve.evaluate_local(np.array([k, k]), np.array([0.0, 1.0]))
    np.testing.assert_allclose(ends, plain_ends, atol=1e-12)
    assert morph.space.dist(mid, geo[0]) < morph.space.dist(plain_mid, geo[0])


def test_the_segment_report_names_what_folds_and_why(horse_deer_camel):
    keys, morph = horse_deer_camel
    report = morph.segment_report
    assert [r.index for r in report] == [0, 1]
    assert [r.names for r in report] == [("horse", "deer"), ("deer", "camel")]
    for r, fit in zip(report, morph.path.segment_fits):
        assert (r.path_folds, r.pull, r.velocity_factor) == (fit.path_folds, fit.pull, fit.velocity_factor)
        assert r.message.startswith(f"{r.names[0]} -> {r.names[1]}: ")
    chosen = [r for r in report if r.best_alignment_folds]
    assert chosen and all("alignment" in r.message or "geodesic" in r.message for r in chosen)


def test_a_segment_whose_every_candidate_folds_says_so():
    morph = Morph(keyframes("camel", "octopus", "bird"), MorphSettings())
    folding = [r for r in morph.segment_report if r.geodesic_folds > 0 and r.candidates_compared]
    assert folding
    assert all("the geodesic itself folds at every alignment tried" in r.message for r in folding)


def test_a_pulled_morph_stays_c1_the_velocity_jump_halves_with_each_doubling_of_frames():
    morph = Morph(keyframes("octopus", "bat", "horse"), MorphSettings())
    assert any(f.pull > 0 for f in morph.path.segment_fits)
    t = float(morph.times[1])
    jumps = []
    for h in (0.02, 0.01, 0.005):
        before, at, after = morph.outlines(np.array([t - h, t, t + h]))
        jumps.append(np.abs((after - at) - (at - before)).max() / h)
    speed = np.abs(morph.outlines(np.array([t + 0.005]))[0] - morph.outlines(np.array([t]))[0]).max() / 0.005
    assert speed > 0
    ratios = np.array(jumps[1:]) / np.array(jumps[:-1])
    assert np.all(ratios < 0.6), (jumps, ratios)


def test_batch_prints_the_segment_report_on_stderr(tmp_path, capsys):
    import cv2

    from app.cli import main

    paths = []
    for name in ("camel", "octopus", "bird"):
        path = tmp_path / f"{name}.png"
        cv2.imwrite(str(path), SHAPES[name]())
        paths.append(str(path))
    out = tmp_path / "m.npz"
    assert main(["batch", *paths, "-o", str(out), "--frames", "21", "--quiet"]) == 0
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith("segment ")]
    assert lines and all(" -> " in line for line in lines)
    assert any("the geodesic itself folds at every alignment tried" in line for line in lines)


def test_matching_the_smoothed_outlines_finds_a_correspondence_that_does_not_fold(monkeypatch):
    """Horse -> fish: every exact elastic match folds the legs on the way (9-14 of 19 in-between shapes); the
    match of both outlines smoothed (2 % of the perimeter) warps the legs less and its geodesic does not fold."""
    from shapes_core.shape_space import align as align_module

    outlines = [k.outline for k in keyframes("horse", "fish")]
    settings = MorphSettings()
    space = ShapeSpace(settings.n_samples, True, realign=False)

    def chain():
        return align_chain(
            outlines, settings.n_samples, True, max_rotation=settings.rotation_limit, choose=FoldAwareChoice(space)
        )

    best, chosen, compared = chain().folds[1]
    assert best > 0 and chosen == 0 and compared > 0
    monkeypatch.setattr(align_module, "CANDIDATE_SMOOTHING", ())
    assert chain().folds[1][1] > 0  # without the smoothed matches every candidate folds


def test_horse_fish_bird_cup_neither_folds_nor_swells():
    """Before issue 20: 19 % of the in-between frames crossed themselves (every exact match of horse and fish
    folds the legs) and a frame was 14 % larger in area than both its keyframes (the radius of gyration, all
    the pose interpolated, stays monotone while the legs fill in). The smoothed-match correspondence and the
    pose's size (extent and root area) take both out."""
    over, _, crossings = default_measures("horse", "fish", "bird", "cup")
    assert crossings <= mq.CROSSING_MAX
    assert over.max_size_excess <= mq.SIZE_EXCESS_MAX and over.max_extent_excess <= mq.EXTENT_EXCESS_MAX
