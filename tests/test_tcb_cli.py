"""``shapemorph batch --tension/--continuity/--bias``: every keyframe's spline controls from the command line,
over a project's, with a usage error for a value outside -1..1."""

from __future__ import annotations

import numpy as np
import pytest

from app.cli import SAMPLE_DIR, main
from shapes_core.project import KeyframeEntry, Project, save_project

IMAGES = [str(SAMPLE_DIR / f"{n}.png") for n in ("rabbit", "turtle", "heart")]
FAST = ["--frames", "21", "--samples", "48", "--no-elastic", "--no-detail", "--quiet"]


def render(tmp_path, name, *options):
    out = tmp_path / f"{name}.npz"
    assert main(["batch", *IMAGES, "-o", str(out), *FAST, *options]) == 0
    with np.load(out) as data:
        return data["times"], data["outlines"]


def step(frames, i):
    """How far the shape moves from frame ``i - 1`` to frame ``i + 1`` (largest point displacement, pixels)."""
    return float(np.abs(frames[i + 1] - frames[i - 1]).max())


def test_tension_1_stops_the_shape_at_every_keyframe_and_bias_changes_the_frames(tmp_path):
    times, plain = render(tmp_path, "plain")
    _, tense = render(tmp_path, "tense", "--tension", "1")
    np.testing.assert_allclose(times, np.linspace(0, 2, 21))  # frame 10 is keyframe 2, at t = 1
    np.testing.assert_allclose(tense[[0, 10, 20]], plain[[0, 10, 20]], atol=1e-6)  # still through the keyframes
    # tension 1: at rest at keyframe 2, so it moves much less around it than by default (O(dt^2), not O(dt))
    assert step(tense, 10) < 0.2 * step(plain, 10)
    assert step(tense, 5) > 0.5 * step(plain, 5)  # and still moves between the keyframes
    _, loose = render(tmp_path, "loose", "--tension", "-1")
    assert step(loose, 10) > 1.3 * step(plain, 10)  # tension < 0: faster through the keyframe
    _, biased = render(tmp_path, "biased", "--bias", "0.8", "--continuity", "-0.5")
    assert np.abs(biased[7] - plain[7]).max() > 1.0  # other in-betweens (pixels)


def test_the_options_override_every_keyframe_of_a_project_even_at_0(tmp_path, monkeypatch):
    import shapes_core.pipeline as pipeline

    project = Project([KeyframeEntry(p, tension=0.5, bias=-0.5) for p in IMAGES])
    save_project(project, tmp_path / "p.smproj")
    seen = []
    monkeypatch.setattr(
        pipeline,
        "render_project",
        lambda proj, out, **kw: seen.append([(k.tension, k.continuity, k.bias) for k in proj.keyframes]) or out,
    )
    base = ["batch", "--project", str(tmp_path / "p.smproj"), "-o", str(tmp_path / "x.gif"), "--quiet"]
    assert main(base) == 0
    assert main([*base, "--tension", "0", "--continuity", "-1"]) == 0
    assert seen == [[(0.5, 0.0, -0.5)] * 3, [(0.0, -1.0, -0.5)] * 3]


@pytest.mark.parametrize(
    "option, value",
    [("--tension", "1.5"), ("--continuity", "-1.01"), ("--bias", "lots"), ("--tension", "nan")],
)
def test_a_value_outside_minus_1_to_1_is_a_usage_error(tmp_path, capsys, option, value):
    out = tmp_path / "x.npz"
    code = main(["batch", *IMAGES, "-o", str(out), "--quiet", option, value])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{option}: expected a number in -1..1, got '{value}'" in err
    assert "Traceback" not in err and not out.exists()


def test_the_help_says_what_each_option_does(capsys):
    assert main(["batch", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--tension T spline tension at every keyframe, -1..1" in text and "tightens the path" in text
    assert "--continuity C spline continuity at every keyframe, -1..1" in text and "a corner" in text
    assert "--bias B spline bias at every keyframe, -1..1" in text and "on the way out" in text
