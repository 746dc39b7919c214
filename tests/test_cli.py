"""The command line end to end: every output format, keyframes overlaid in place, GIF timing, exit codes
and one-line errors for bad input."""

import json
import xml.etree.ElementTree as ET

import cv2
import numpy as np
import pytest
from PIL import Image

from app.cli import SAMPLE_DIR, main, sample_keyframe_paths
from shapes_core.contours import load_image
from shapes_core.project import KeyframeEntry, Project, save_project
from tests.hard_shapes import letter_p_image

SAMPLES = [str(p) for p in sample_keyframe_paths()]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def silhouette(path):
    """Object mask of a sample image (black object on white)."""
    return load_image(path).reshape(400, 400, -1)[..., 0] < 0.5


def iou(a, b):
    return np.logical_and(a, b).sum() / np.logical_or(a, b).sum()


@pytest.fixture(scope="module")
def png_frames(tmp_path_factory):
    out = tmp_path_factory.mktemp("frames") / "seq"
    assert main(["batch", *SAMPLES, "-o", str(out), "--frames", "7", "--quiet", "--fill", "#000000"]) == 0
    return sorted(out.glob("frame-*.png"))


def test_png_sequence_overlays_every_keyframe(png_frames):
    assert len(png_frames) == 7  # t = 0, 0.5, ..., 3: keyframes at frames 0, 2, 4, 6
    for frame_index, image in zip([0, 2, 4, 6], SAMPLES):
        with Image.open(png_frames[frame_index]) as im:
            frame = np.asarray(im.convert("L")) < 128
        assert frame.shape == (400, 400)
        assert iou(frame, silhouette(image)) > 0.97
    # an in-between frame is not any of the keyframes
    with Image.open(png_frames[1]) as im:
        mid = np.asarray(im.convert("L")) < 128
    assert max(iou(mid, silhouette(p)) for p in SAMPLES) < 0.9


@pytest.mark.parametrize("ext", [".gif", ".mp4", ".svg", ".json", ".npz"])
def test_each_format_has_the_requested_frames(tmp_path, capsys, ext):
    out = tmp_path / f"morph{ext}"
    code, _, err = run(
        capsys,
        "batch",
        *SAMPLES[:3],
        "-o",
        str(out),
        "--frames",
        "9",
        "--samples",
        "64",
        "--no-elastic",
        "--no-detail",
        "--fps",
        "12",
        "--gif-loop",
        "3",
        "--size",
        "160x120",
    )
    assert code == 0, err
    assert "wrote" in err
    if ext == ".gif":
        with Image.open(out) as im:
            assert im.n_frames == 9 and im.size == (160, 120)
            durations = []
            for k in range(im.n_frames):
                im.seek(k)
                durations.append(im.info["duration"])
            assert abs(sum(durations) - 9 / 12 * 1000) <= 10
            assert im.info["loop"] == 2  # plays 3 times: GIF stores the repeats after the first
    elif ext == ".mp4":
        cap = cv2.VideoCapture(str(out))
        assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == 9
        ok, frame = cap.read()
        assert ok and frame.shape[:2] == (120, 160)
        cap.release()
    elif ext == ".svg":
        root = ET.parse(out).getroot()
        values = [el.get("values") for el in root.iter() if el.tag.endswith("animate")]
        frames = values[0].split(";") if len(values) == 1 else []
        # linear SMIL interpolation: the 9 frames at k / 9, then the last held until the end of the cycle
        assert len(frames) == 10 and frames[-1] == frames[-2]
    elif ext == ".json":
        data = json.loads(out.read_text())
        frames = np.asarray(data["frames"])
        assert frames.shape == (9, 64, 2) and data["size"] == [160, 120]
    else:
        with np.load(out) as data:
            assert data["outlines"].shape == (9, 64, 2)
            assert data["times"].tolist() == pytest.approx(np.linspace(0, 2, 9).tolist())


def test_project_file_renders_like_the_images(tmp_path, capsys):
    project = Project([KeyframeEntry(p) for p in sample_keyframe_paths()[:2]])
    project.settings = project.settings.with_(n_samples=64, elastic=False)
    project.output = project.output.with_(frames=5)
    save_project(project, tmp_path / "p.json")
    code, _, err = run(capsys, "batch", "--project", str(tmp_path / "p.json"), "-o", str(tmp_path / "a.npz"), "--quiet")
    assert code == 0, err
    code, _, err = run(
        capsys,
        "batch",
        *SAMPLES[:2],
        "-o",
        str(tmp_path / "b.npz"),
        "--frames",
        "5",
        "--samples",
        "64",
        "--no-elastic",
        "--quiet",
    )
    assert code == 0, err
    with np.load(tmp_path / "a.npz") as a, np.load(tmp_path / "b.npz") as b:
        np.testing.assert_array_equal(a["outlines"], b["outlines"])


def test_loop_option_makes_a_periodic_animation(tmp_path, capsys):
    out = tmp_path / "loop.npz"
    code, _, err = run(
        capsys,
        "batch",
        *SAMPLES[:3],
        "-o",
        str(out),
        "--frames",
        "12",
        "--loop",
        "--samples",
        "64",
        "--no-elastic",
        "--quiet",
    )
    assert code == 0, err
    with np.load(out) as data:
        frames = data["outlines"]
        times = data["times"]
    assert times[-1] < 3.0 and len(frames) == 12
    steps = np.abs(np.diff(np.concatenate([frames, frames[:1]]), axis=0)).max(axis=(1, 2))
    assert steps[-1] < 2.0 * np.median(steps)  # the wrap is no bigger a step than the others


@pytest.mark.parametrize(
    "argv, code, message",
    [
        (["batch", "missing.png", SAMPLES[0], "-o", "x.gif"], 1, "keyframe 1 .*missing.png"),
        (["batch", SAMPLES[0], "-o", "x.gif"], 1, "at least 2 keyframes"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--size", "big"], 2, "WIDTHxHEIGHT"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--frames", "0"], 2, "an integer in 1..100000"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--fps", "-3"], 2, "a number in 0.5..240"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--fps", "100"], 2, "at most 50"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--gif-loop", "-1"], 2, "an integer in 0..65535"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--samples", "5"], 2, "--samples: expected an integer in 32..2000"),
        (
            ["batch", *SAMPLES[:2], "-o", "x.gif", "--max-rotation", "200"],
            2,
            "--max-rotation: expected a number in 1..180 degrees",
        ),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--times", "0,1,2"], 2, "3 values for 2 keyframes"),
        (["batch", *SAMPLES[:3], "-o", "x.gif", "--times", "0,2,1"], 1, "must increase"),
        (["batch", *SAMPLES[:2], "-o", "x.gif", "--fill", "blueish"], 2, "--fill: expected a colour"),
        (["batch", *SAMPLES[:2], "-o", "x.docx"], 2, "docx|use \\.gif"),  # bad usage (issue 25)
        (["batch", "-o", "x.gif"], 2, "exactly one"),
        (["batch", *SAMPLES[:2]], 2, "required"),
        (["contour", "missing.png", "-o", "x.svg"], 1, "missing.png"),
        (["figures", "-o", "figs", "--only", "fig99"], 1, "fig99"),
    ],
)
def test_bad_input_gives_one_line_and_the_exit_code(tmp_path, monkeypatch, capsys, argv, code, message):
    monkeypatch.chdir(tmp_path)
    got, _, err = run(capsys, *argv)
    assert got == code
    assert "Traceback" not in err
    assert __import__("re").search(message, err), err
    if code == 1:
        lines = err.strip().splitlines()
        assert lines[-1].startswith("shapemorph: error:")
        assert sum("error" in line for line in lines) == 1
    assert not list(tmp_path.glob("x.*"))  # nothing half-written


def test_corrupt_image_and_project_are_refused(tmp_path, capsys):
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n garbage")
    code, _, err = run(capsys, "batch", str(bad), SAMPLES[0], "-o", str(tmp_path / "x.gif"))
    assert code == 1 and "keyframe 1" in err and "bad.png" in err
    proj = tmp_path / "p.json"
    proj.write_text('{"format": "shapemorph-project", "version": 1, "keyframes": [{"image": 5}]}')
    code, _, err = run(capsys, "batch", "--project", str(proj), "-o", str(tmp_path / "x.gif"))
    assert code == 1 and "keyframes[0].image" in err


def test_verbose_shows_the_traceback(tmp_path, capsys):
    code, _, err = run(capsys, "--verbose", "contour", str(tmp_path / "none.png"), "-o", str(tmp_path / "x.svg"))
    assert code == 1 and "Traceback" in err


def test_interrupt_exits_130(monkeypatch, tmp_path, capsys):
    import shapes_core.pipeline as pipeline

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(pipeline, "render_project", interrupted)
    code, _, err = run(capsys, "batch", *SAMPLES[:2], "-o", str(tmp_path / "x.gif"), "--quiet")
    assert code == 130 and "interrupted" in err


def test_progress_bar_goes_to_stderr_and_quiet_silences_it(tmp_path, capsys):
    argv = ["batch", *SAMPLES[:2], "-o", str(tmp_path / "x.json"), "--frames", "3", "--samples", "40", "--no-elastic"]
    code, out, err = run(capsys, *argv)
    assert code == 0 and "computing frames" in err and "100%" in err and out == ""
    code, out, err = run(capsys, *argv, "--quiet")
    assert code == 0 and err == "" and out == ""


@pytest.mark.parametrize("ext", [".svg", ".json", ".png"])
def test_contour_command(tmp_path, capsys, ext):
    out = tmp_path / f"rabbit{ext}"
    code, stdout, err = run(capsys, "contour", SAMPLES[0], "-o", str(out))
    assert code == 0, err
    assert out.exists() and "points" in stdout
    if ext == ".png":
        with Image.open(out) as im:
            assert im.size == (400, 400)


def test_figures_command(tmp_path, capsys):
    code, out, _ = run(capsys, "figures", "-o", str(tmp_path), "--only", "fig2")
    assert code == 0
    assert (tmp_path / "fig2_r2.png").exists() and "fig2_r2.png" in out


def test_gui_without_a_display_says_how_to_run_headless(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("QT_QPA_PLATFORM", "xcb")
    code, _, err = run(capsys, "gui")
    assert code == 1
    assert len(err.strip().splitlines()) == 1 and "no display" in err and "batch" in err


def test_keyframe_detail_is_on_by_default_and_no_detail_gives_samples_points(tmp_path, capsys):
    from shapes_core.contours import extract_contour

    dense, coarse = tmp_path / "d.npz", tmp_path / "c.npz"
    for out, extra in ((dense, []), (coarse, ["--no-detail"])):
        code, _, err = run(
            capsys, "batch", *SAMPLES[:2], "-o", str(out), "--frames", "3", "--samples", "64", "--quiet", *extra
        )
        assert code == 0, err
    with np.load(dense) as d, np.load(coarse) as c:
        assert c["outlines"].shape == (3, 64, 2)
        frames = d["outlines"]
    assert frames.shape[1] > 4 * 64
    # the first frame is the first keyframe's own outline: every point on it, within a small fraction of a pixel
    outline = extract_contour(SAMPLES[0])
    seg_a, seg_b = outline, np.roll(outline, -1, axis=0)
    ab = seg_b - seg_a
    t = np.clip(np.einsum("pkc,kc->pk", frames[0][:, None] - seg_a, ab) / np.sum(ab * ab, axis=1), 0, 1)
    gap = np.linalg.norm(frames[0][:, None] - (seg_a + t[..., None] * ab), axis=-1).min(axis=1)
    assert gap.max() < 1e-6


def test_normalized_pose_centres_every_exported_frame(tmp_path, capsys):
    from shapes_core.polygon import area_centroid

    out = tmp_path / "n.npz"
    code, _, err = run(
        capsys,
        "batch",
        *SAMPLES,
        "-o",
        str(out),
        "--frames",
        "7",
        "--pose",
        "normalize",
        "--samples",
        "64",
        "--quiet",
        "--size",
        "300x200",
    )
    assert code == 0, err
    with np.load(out) as data:
        frames = data["outlines"]
    np.testing.assert_allclose(area_centroid(frames), np.tile([150.0, 100.0], (7, 1)), atol=1e-6)
    lengths = np.sum(np.linalg.norm(np.roll(frames, -1, axis=1) - frames, axis=-1), axis=1)
    np.testing.assert_allclose(lengths, lengths[0], rtol=1e-9)  # one size for every frame
    assert frames.min() > 0 and frames[..., 0].max() < 300 and frames[..., 1].max() < 200


def test_mp4_export_does_not_spill_encoder_noise(tmp_path, capfd):
    """FFmpeg's libraries (through PyAV) may log to the process's stderr; an MP4 export shows none of it."""
    assert (
        main(
            [
                "batch",
                *SAMPLES[:2],
                "-o",
                str(tmp_path / "m.mp4"),
                "--frames",
                "4",
                "--samples",
                "40",
                "--no-elastic",
                "--quiet",
            ]
        )
        == 0
    )
    out, err = capfd.readouterr()
    assert err == "" and out == ""


def test_command_line_extraction_options_override_the_project_even_at_their_defaults(tmp_path, monkeypatch):
    import shapes_core.pipeline as pipeline
    from shapes_core.project import ExtractionOptions

    project = Project(
        [KeyframeEntry(p, extraction=ExtractionOptions(smoothing=3.0)) for p in sample_keyframe_paths()[:2]]
    )
    save_project(project, tmp_path / "p.json")
    seen = []
    monkeypatch.setattr(
        pipeline, "render_project", lambda proj, out, **kw: seen.append([k.extraction for k in proj.keyframes]) or out
    )
    assert main(["batch", "--project", str(tmp_path / "p.json"), "-o", str(tmp_path / "x.gif"), "--quiet"]) == 0
    assert (
        main(
            [
                "batch",
                "--project",
                str(tmp_path / "p.json"),
                "-o",
                str(tmp_path / "x.gif"),
                "--quiet",
                "--smoothing",
                "1.0",
            ]
        )
        == 0
    )
    assert [e.smoothing for e in seen[0]] == [3.0, 3.0]
    assert [e.smoothing for e in seen[1]] == [1.0, 1.0]


# ---------------------------------------------------------------------------------------------- mirrored keyframes
@pytest.fixture
def facing_pair(tmp_path):
    """Two keyframes, the second facing the other way (and somewhere else in its image)."""
    return (
        str(letter_p_image(tmp_path / "p-left.png")),
        str(letter_p_image(tmp_path / "p-right.png", flip=True, offset=(25, 10))),
    )


def test_a_keyframe_facing_the_other_way_is_named_on_stderr_even_with_quiet(tmp_path, capsys, facing_pair):
    out = tmp_path / "m.json"
    code, stdout, err = run(
        capsys, "batch", *facing_pair, "-o", str(out), "--frames", "5", "--samples", "64", "--quiet"
    )
    assert code == 0 and stdout == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(
        "warning: keyframe 2 (p-right) faces the other way from keyframe 1: mirrored it matches "
    )
    assert "--mirror 2" in lines[0] and "Mirror box" in lines[0]
    assert out.exists()  # the morph is still written, exit code unchanged


def test_mirror_option_flips_the_keyframe_and_its_frame_overlays_the_flipped_image(tmp_path, capsys, facing_pair):
    out = tmp_path / "seq"
    code, _, err = run(
        capsys,
        "batch",
        *facing_pair,
        "-o",
        str(out),
        "--frames",
        "3",
        "--samples",
        "64",
        "--fill",
        "#000000",
        "--mirror",
        "2",
    )
    assert code == 0, err
    assert "faces the other way" not in err
    frames = sorted(out.glob("frame-*.png"))
    with Image.open(frames[-1]) as im:
        last = np.asarray(im.convert("L")) < 128
    mask = np.asarray(Image.open(facing_pair[1]).convert("L")) < 128
    assert iou(last, mask[:, ::-1]) > 0.97  # pose keep: the mirrored image's outline, in place
    assert iou(last, mask) < 0.5
    with Image.open(frames[0]) as im:
        first = np.asarray(im.convert("L")) < 128
    assert iou(first, np.asarray(Image.open(facing_pair[0]).convert("L")) < 128) > 0.97  # the other one is not


def test_mirror_numbers_are_repeatable_comma_lists_and_add_to_the_project(tmp_path, monkeypatch, capsys):
    import shapes_core.pipeline as pipeline
    from shapes_core.project import ExtractionOptions

    seen = []
    monkeypatch.setattr(
        pipeline,
        "render_project",
        lambda proj, out, **kw: seen.append([k.extraction.mirror for k in proj.keyframes]) or out,
    )
    assert main(["batch", *SAMPLES, "-o", str(tmp_path / "x.gif"), "--mirror", "2,4", "--quiet"]) == 0
    assert main(["batch", *SAMPLES, "-o", str(tmp_path / "x.gif"), "--mirror", "1", "--mirror", "3,1", "--quiet"]) == 0
    project = Project(
        [
            KeyframeEntry(p, extraction=ExtractionOptions(mirror=(i == 0)))
            for i, p in enumerate(sample_keyframe_paths()[:3])
        ]
    )
    save_project(project, tmp_path / "p.json")
    assert main(["batch", "--project", str(tmp_path / "p.json"), "-o", str(tmp_path / "x.gif"), "--quiet"]) == 0
    assert (
        main(
            [
                "batch",
                "--project",
                str(tmp_path / "p.json"),
                "-o",
                str(tmp_path / "x.gif"),
                "--quiet",
                "--mirror",
                "3",
                "--smoothing",
                "2",
            ]
        )
        == 0
    )
    assert seen == [[False, True, False, True], [True, False, True, False], [True, False, False], [True, False, True]]


@pytest.mark.parametrize(
    "value, message",
    [
        ("5", "--mirror 5: there is no keyframe 5, the 4 keyframes are numbered 1..4"),
        ("2,7", "--mirror 7: there is no keyframe 7"),
        ("0", "keyframes are numbered from 1"),
        ("two", "expected keyframe numbers like 2 or 2,4"),
        ("2,", "expected keyframe numbers"),
    ],
)
def test_bad_mirror_numbers_are_a_usage_error(tmp_path, capsys, value, message):
    code, _, err = run(capsys, "batch", *SAMPLES, "-o", str(tmp_path / "x.gif"), "--mirror", value)
    assert code == 2 and message in err
    assert "Traceback" not in err and not (tmp_path / "x.gif").exists()


# ---------------------------------------------------------------------------------------------- tangle report
def test_frames_that_cross_themselves_are_reported_in_one_line(tmp_path, monkeypatch, capsys):
    import shapes_core.pipeline as pipeline

    flagged = np.zeros(12, bool)
    flagged[[1, 2, 3, 7]] = True
    calls = []

    def fake(outlines):
        calls.append(np.shape(outlines))
        return flagged[: len(outlines)]

    monkeypatch.setattr(pipeline, "crossing_frames", fake)  # the report's check, not the fit's
    argv = ["batch", *SAMPLES[:2], "-o", str(tmp_path / "x.json"), "--frames", "12", "--samples", "40", "--no-elastic"]
    code, out, err = run(capsys, *argv, "--quiet")
    assert code == 0 and out == ""
    assert err == "warning: 4 of 12 frames have an outline that crosses itself: 2-4, 8\n"
    assert calls and calls[0][0] == 12  # all the computed frames, in one call
    code, out, err = run(capsys, *argv)
    assert code == 0
    lines = err.strip().splitlines()
    assert "warning: 4 of 12 frames have an outline that crosses itself: 2-4, 8" in lines
    assert lines.index("warning: 4 of 12 frames have an outline that crosses itself: 2-4, 8") == len(lines) - 2
    assert lines[-1].startswith("wrote ")


def test_the_tangle_report_matches_the_written_frames(tmp_path, capsys):
    """Real plumbing: a morph that (with rotation-only matching, few samples) tangles between hand and star."""
    from shapes_core.pipeline import crossing_summary
    from shapes_core.polygon import crossing_frames

    out = tmp_path / "t.json"
    code, _, err = run(
        capsys,
        "batch",
        str(SAMPLE_DIR / "hand.png"),
        str(SAMPLE_DIR / "star.png"),
        "-o",
        str(out),
        "--frames",
        "21",
        "--samples",
        "64",
        "--no-elastic",
    )
    assert code == 0, err
    frames = np.asarray(json.loads(out.read_text())["frames"])
    expected = crossing_summary(crossing_frames(frames))
    assert expected in err
    if crossing_frames(frames).any():
        assert f"warning: {expected}" in err


def test_no_crossing_says_so_without_quiet_and_nothing_with_it(tmp_path, monkeypatch, capsys):
    import shapes_core.polygon as polygon

    monkeypatch.setattr(polygon, "crossing_frames", lambda outlines: np.zeros(len(outlines), bool))
    argv = ["batch", *SAMPLES[:2], "-o", str(tmp_path / "x.json"), "--frames", "3", "--samples", "40", "--no-elastic"]
    code, _, err = run(capsys, *argv)
    assert code == 0 and "no frame's outline crosses itself" in err
    code, _, err = run(capsys, *argv, "--quiet")
    assert code == 0 and err == ""


def test_version_prints_the_one_version_string(capsys):
    import shapes_core

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"shapemorph {shapes_core.__version__}"
    from importlib.metadata import version

    assert version("shapemorph") == shapes_core.__version__  # the package metadata reads the same string


def test_an_unexpected_crash_exits_70_with_its_traceback_not_1(monkeypatch, capsys):
    import app.cli as cli
    from shapes_core.errors import ShapeMorphError

    def broken(args, should_stop):
        raise ZeroDivisionError("a bug")

    monkeypatch.setitem(cli.COMMANDS, "figures", broken)
    assert main(["figures", "-o", "x"]) == cli.EXIT_CRASH == 70
    err = capsys.readouterr().err
    assert "ZeroDivisionError: a bug" in err and "internal error" in err

    # a user error still exits 1 with one line and no traceback
    def refused(args, should_stop):
        raise ShapeMorphError("no such thing")

    monkeypatch.setitem(cli.COMMANDS, "figures", refused)
    assert main(["figures", "-o", "x"]) == 1
    err = capsys.readouterr().err
    assert err.strip() == "shapemorph: error: no such thing"


def test_frames_outside_the_output_frame_get_a_warning_naming_the_margin_that_holds_them(tmp_path, capsys):
    """Squares at three corners of their images, in a loop: the path bulges past the top edge. The warning
    (also with --quiet) names the margin; with that --margin the frames fit and the warning is gone."""
    import cv2

    paths = []
    for name, (x, y) in {"a": (0, 0), "b": (160, 0), "c": (80, 160)}.items():
        img = np.zeros((200, 200), np.uint8)
        cv2.rectangle(img, (x, y), (x + 39, y + 39), 255, -1)
        cv2.imwrite(str(tmp_path / f"{name}.png"), img)
        paths.append(str(tmp_path / f"{name}.png"))
    argv = ["batch", *paths, "--loop", "--frames", "30", "--samples", "64", "--quiet"]
    code, out, err = run(capsys, *argv, "-o", str(tmp_path / "m.npz"))
    assert code == 0 and out == ""
    lines = [line for line in err.splitlines() if "outside the output frame" in line]
    assert len(lines) == 1 and lines[0].startswith("warning: ") and lines[0].endswith(" holds them (--margin)")
    margin = lines[0].rsplit("margin ", 1)[1].split()[0]
    code, _, err = run(capsys, *argv, "-o", str(tmp_path / "m2.npz"), "--margin", margin)
    assert code == 0 and "outside the output frame" not in err
    assert tuple(np.load(tmp_path / "m2.npz")["size"]) == (200 + 2 * int(margin),) * 2
    code, _, err = run(capsys, *argv, "-o", str(tmp_path / "m3.npz"), "--margin", "-1")
    assert code == 2 and "--margin" in err
