"""Fixing an extraction with include/exclude strokes (shapes_core/strokes.py: GrabCut seeded by the threshold)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image, ImageDraw

from app.cli import main
from shapes_core.contours import extract_contour
from shapes_core.errors import ContourError, ProjectFileError
from shapes_core.project import ExtractionOptions, KeyframeEntry, Project, load_project, save_project
from shapes_core.render.raster import coverage
from shapes_core.strokes import Stroke
from shapes_core.topology import extract_artwork

SIZE = (320, 240)
BEAK = [(215, 110), (290, 125), (215, 145)]
BEAK_STROKE = Stroke(True, 4, ((235, 125), (275, 125)))


def duck(path) -> np.ndarray:
    """A light body with a dark beak on a black background (the beak's colour is near the background's, so a
    threshold cuts it off), with a little noise; returns the true object mask."""
    im = Image.new("RGB", SIZE, (8, 8, 10))
    draw = ImageDraw.Draw(im)
    draw.ellipse([60, 60, 220, 190], fill=(200, 190, 170))
    draw.polygon(BEAK, fill=(60, 40, 25))
    noisy = np.asarray(im).astype(float) + np.random.default_rng(0).normal(0, 4, (SIZE[1], SIZE[0], 3))
    Image.fromarray(np.clip(noisy, 0, 255).astype(np.uint8)).save(path)
    truth = Image.new("L", SIZE, 0)
    ImageDraw.Draw(truth).ellipse([60, 60, 220, 190], fill=255)
    ImageDraw.Draw(truth).polygon(BEAK, fill=255)
    return np.asarray(truth) > 127


def _iou(xy, truth) -> float:
    drawn = coverage(xy, SIZE) > 127
    return float((drawn & truth).sum() / (drawn | truth).sum())


def test_an_include_stroke_brings_back_the_beak_the_threshold_cut_off(tmp_path):
    truth = duck(tmp_path / "duck.png")
    plain = extract_contour(tmp_path / "duck.png")
    assert plain[:, 0].max() < 225 and _iou(plain, truth) < 0.95  # the beak is lost
    fixed = extract_contour(tmp_path / "duck.png", strokes=[BEAK_STROKE])
    assert _iou(fixed, truth) >= 0.99 and fixed[:, 0].max() == pytest.approx(290, abs=3)
    art = extract_artwork(tmp_path / "duck.png", strokes=[BEAK_STROKE])
    np.testing.assert_allclose(art.parts[0].outer, fixed, atol=1e-9)  # the same segmentation


def test_an_exclude_stroke_removes_a_shadow_the_threshold_kept(tmp_path):
    im = Image.new("RGB", SIZE, (255, 255, 255))
    draw = ImageDraw.Draw(im)
    draw.ellipse([150, 160, 300, 200], fill=(120, 120, 125))  # a grey shadow on the ground
    draw.rectangle([60, 40, 170, 190], fill=(20, 30, 90))  # the object, touching it
    im.save(tmp_path / "box.png")
    plain = extract_contour(tmp_path / "box.png")
    assert plain[:, 0].max() > 280  # the shadow came along
    fixed = extract_contour(tmp_path / "box.png", strokes=[Stroke(False, 6, ((200, 180), (290, 180)))])
    assert fixed[:, 0].max() < 175 and fixed[:, 0].min() == pytest.approx(60, abs=1.5)


def test_without_strokes_nothing_changes_and_bad_strokes_are_refused(tmp_path):
    duck(tmp_path / "duck.png")
    np.testing.assert_array_equal(
        extract_contour(tmp_path / "duck.png"), extract_contour(tmp_path / "duck.png", strokes=())
    )
    for bad in ({"include": "yes", "radius": 3, "points": [[1, 2]]}, {"include": True, "radius": 0, "points": [[1, 2]]},
                {"include": True, "radius": 3, "points": []}, {"include": True, "radius": 3, "points": [[1, "x"]]},
                {"include": True, "radius": 3, "points": [[1, 2]], "colour": "red"}):  # fmt: skip
        with pytest.raises(ContourError):
            Stroke.from_dict(bad)
    with pytest.raises(ContourError, match="exclude everything"):
        extract_contour(tmp_path / "duck.png", strokes=[Stroke(False, 500, ((160, 120),))])


def test_strokes_are_saved_in_the_project_and_batch_reproduces_them(tmp_path, capsys):
    truth = duck(tmp_path / "duck.png")
    Image.fromarray(np.where(truth, 0, 255).astype(np.uint8)).save(tmp_path / "target.png")
    entry = KeyframeEntry(tmp_path / "duck.png", extraction=ExtractionOptions(strokes=[BEAK_STROKE.to_dict()]))
    path = tmp_path / "p.smproj"
    save_project(Project([entry, KeyframeEntry(tmp_path / "target.png")]), path)
    doc = json.loads(path.read_text())
    assert doc["keyframes"][0]["extraction"]["strokes"] == [BEAK_STROKE.to_dict()]
    assert "strokes" not in doc["keyframes"][1]["extraction"]  # none: files stay as they were
    assert load_project(path).keyframes[0].extraction.strokes == (BEAK_STROKE,)
    out = tmp_path / "o.json"
    assert main(["batch", "--project", str(path), "-o", str(out), "--frames", "3", "--quiet"]) == 0
    first = np.asarray(json.loads(out.read_text())["frames"][0])
    assert first[:, 0].max() == pytest.approx(290, abs=3)  # the beak is in the keyframe's frame
    doc["keyframes"][0]["extraction"]["strokes"] = [{"include": True, "radius": -1, "points": [[1, 1]]}]
    path.write_text(json.dumps(doc))
    with pytest.raises(ProjectFileError, match="strokes"):
        load_project(path)
