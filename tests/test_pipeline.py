"""The shared pipeline: mirrored extraction, the render report (mirror hints, crossing frames), its one-liners."""

import numpy as np
import pytest

from app.cli import SAMPLE_DIR
from shapes_core.contours import extract_contour, load_image
from shapes_core.pipeline import RenderReport, crossing_summary, extract_outline, frame_ranges, render_project
from shapes_core.polygon import crossing_frames
from shapes_core.project import ExtractionOptions, KeyframeEntry, Project
from shapes_core.settings import MorphSettings


@pytest.mark.parametrize(
    "frames, expected",
    [
        ([17, 18], "17-18"),
        ([17, 18, 19, 20, 25], "17-20, 25"),
        ([5], "5"),
        ([3, 1, 2, 2], "1-3"),
        ([1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23], "1, 3, 5, 7, 9, 11, 13, 15, 17, 19, ..."),
        ([], ""),
    ],
)
def test_frame_ranges_compress_runs(frames, expected):
    assert frame_ranges(frames) == expected


def test_frame_ranges_limit_counts_ranges_as_items():
    assert frame_ranges([1, 2, 3, 10, 20, 21], limit=2) == "1-3, 10, ..."
    assert frame_ranges(list(range(1, 100))) == "1-99"


def test_crossing_summary_wording():
    flags = np.zeros(61, bool)
    flags[[16, 17]] = True
    assert crossing_summary(flags) == "2 of 61 frames have an outline that crosses itself: 17-18"
    flags[:] = False
    flags[16] = True
    assert crossing_summary(flags) == "1 of 61 frames has an outline that crosses itself: 17"
    assert crossing_summary(np.zeros(61, bool)) == "no frame's outline crosses itself"
    many = np.zeros(100, bool)
    many[::3] = True
    assert crossing_summary(many).endswith(", ...") and crossing_summary(many).startswith("34 of 100 frames")


def test_crossing_frames_of_morph_outlines_flag_a_bow_tie():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    bow_tie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float)
    np.testing.assert_array_equal(crossing_frames(np.stack([square, bow_tie, square])), [False, True, False])


def test_extract_outline_with_mirror_is_the_outline_of_the_flipped_image():
    image = load_image(SAMPLE_DIR / "rabbit.png")
    flipped = extract_outline(image, ExtractionOptions(mirror=True))
    np.testing.assert_allclose(flipped, extract_contour(np.ascontiguousarray(image[:, ::-1])))
    plain = extract_outline(image, ExtractionOptions())
    np.testing.assert_allclose(plain, extract_contour(image))
    w = image.shape[1]
    # the same shape, reflected about the image's vertical centre line
    assert abs(np.mean(flipped[:, 0]) - (w - np.mean(plain[:, 0]))) < 1.0


def test_render_project_fills_the_report_and_returns_the_path(tmp_path):
    hand, flipped = SAMPLE_DIR / "hand.png", tmp_path / "hand-flipped.png"
    from PIL import Image

    with Image.open(hand) as im:
        im.transpose(Image.Transpose.FLIP_LEFT_RIGHT).save(flipped)
    project = Project(
        [KeyframeEntry(hand), KeyframeEntry(flipped), KeyframeEntry(SAMPLE_DIR / "star.png")],
        MorphSettings(n_samples=64),
    )
    project.output = project.output.with_(frames=9)
    report, warned, stages = RenderReport(), [], []
    path = render_project(project, tmp_path / "m.json", stage=stages.append, report=report, warn=warned.append)
    assert path == tmp_path / "m.json" and path.exists() and report.path == path
    assert [h.index for h in report.mirror_hints] == [1] and report.mirror_hints[0].name == "hand-flipped"
    assert warned == report.mirror_messages and warned[0].startswith("keyframe 2 (hand-flipped) faces the other way")
    assert "comparing keyframes" in stages and stages.index("comparing keyframes") < stages.index("fitting the path")
    assert report.crossing.shape == (9,) and report.crossing.dtype == bool
    assert report.crossing_summary == crossing_summary(report.crossing)
    # mirrored, the keyframe matches: no hint, and the message of a mirrored keyframe says how to undo it
    project.keyframes[1].extraction = ExtractionOptions(mirror=True)
    report = RenderReport()
    render_project(project, tmp_path / "m2.json", report=report)
    assert report.mirror_hints == []
    # the hand mirrored after the hand: the hint says to take the mirror off
    project = Project(
        [KeyframeEntry(hand), KeyframeEntry(hand, extraction=ExtractionOptions(mirror=True))],
        MorphSettings(n_samples=64),
    )
    project.output = project.output.with_(frames=3)
    report = RenderReport()
    render_project(project, tmp_path / "m3.json", report=report)
    assert [h.index for h in report.mirror_hints] == [1]
    assert "mirrored now: take the mirror off" in report.mirror_messages[0]


# ------------------------------------------------------------------ frames outside the output frame, margin
class _FrameOnly:
    """What the placement functions read of a morph: its frame size."""

    def __init__(self, w, h):
        self.frame_size = (w, h)


def test_a_margin_grows_the_frame_on_every_side_and_moves_the_content():
    from shapes_core.pipeline import output_size, to_output_pixels

    morph = _FrameOnly(200, 100)
    square = np.array([[[10.0, 10.0], [50.0, 10.0], [50.0, 50.0], [10.0, 50.0]]])
    assert output_size(morph) == (200, 100) and output_size(morph, margin=30) == (260, 160)
    np.testing.assert_allclose(to_output_pixels(morph, square, (260, 160), 30), square + 30)
    np.testing.assert_allclose(to_output_pixels(morph, square, (200, 100)), square)
    # a requested size: the grown frame (260 x 160) is scaled into it, centred (scale 0.5 from the width)
    placed = to_output_pixels(morph, square, (130, 100), 30)
    np.testing.assert_allclose(placed, (square + 30) * 0.5 + [0.0, (100 - 80) / 2])
    assert output_size(morph, (130, 100), 30) == (130, 100)


def test_frames_outside_measures_the_farthest_point_beyond_any_edge():
    from shapes_core.pipeline import frames_outside

    inside = np.array([[1.0, 1.0], [99.0, 1.0], [99.0, 49.0], [1.0, 49.0]])
    frames = np.stack([inside, inside + [-7.0, 0.0], inside + [0.0, 12.5], inside * [1.0, 1.0] + [3.0, -2.0]])
    np.testing.assert_allclose(frames_outside(frames, (100, 50)), [0.0, 6.0, 11.5, 2.0])


def test_outside_summary_names_the_frames_and_the_margin_that_holds_them():
    from shapes_core.pipeline import outside_summary

    over = np.zeros(61)
    over[[1, 2, 3, 9]] = [4.0, 12.2, 0.4, 30.0]  # frame 4 (0.4 px, antialiasing) does not count
    assert outside_summary(over) == (
        "3 of 61 frames reach outside the output frame, by up to 30 px: 2-3, 10; margin 30 holds them"
    )
    # output pixels at scale 2 of morph pixels, with a margin of 5 already: 30 output px are 15 more morph px
    assert outside_summary(over, scale=2.0, margin=5).endswith("by up to 30 px: 2-3, 10; margin 20 holds them")
    assert outside_summary(np.full(5, 0.5)) is None


def test_the_suggested_margin_holds_every_frame(tmp_path):
    """Three squares at three corners of their images, in a loop: the C1 path bulges past the top edge. The
    report's margin, given back as the project's margin, leaves no frame outside (and moves every frame by
    it)."""
    import cv2

    from shapes_core.pipeline import frames_outside, outside_summary

    paths = []
    for name, (x, y) in {"a": (0, 0), "b": (160, 0), "c": (80, 160)}.items():
        img = np.zeros((200, 200), np.uint8)
        cv2.rectangle(img, (x, y), (x + 39, y + 39), 255, -1)
        cv2.imwrite(str(tmp_path / f"{name}.png"), img)
        paths.append(tmp_path / f"{name}.png")
    project = Project([KeyframeEntry(p) for p in paths], MorphSettings(n_samples=64, loop=True))
    project.output = project.output.with_(frames=30)
    report = RenderReport()
    render_project(project, tmp_path / "m.npz", report=report)
    line = report.outside_summary
    assert line is not None and line.startswith(f"{int((report.outside > 0.5).sum())} of 30 frames")
    needed = int(line.rsplit("margin ", 1)[1].split()[0])
    assert needed >= report.outside.max() - 1.0
    project.output = project.output.with_(margin=needed)
    again = RenderReport()
    render_project(project, tmp_path / "m2.npz", report=again)
    assert again.outside_summary is None and again.outside.max() <= 0.5
    first, second = np.load(tmp_path / "m.npz"), np.load(tmp_path / "m2.npz")
    np.testing.assert_allclose(second["outlines"], first["outlines"] + needed, atol=1e-9)
    assert tuple(second["size"]) == (200 + 2 * needed, 200 + 2 * needed)
    assert outside_summary(frames_outside(second["outlines"], tuple(second["size"]))) is None
