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
