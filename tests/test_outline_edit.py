"""Outlines edited by hand (shapes_core.outline_edit): the control polygon, the curve through it, and the
edit saved in a project that overrides the traced outline in batch as in the library."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from shapes_core.contours import extract_contour, load_image
from shapes_core.errors import InvalidInputError, InvalidOptionError, ProjectFileError
from shapes_core.outline_edit import (
    MAX_CONTROL_POINTS,
    apply_outline_edit,
    checked_outline_edit,
    control_points,
    curve_distance,
    insert_control,
    mirrored_controls,
    outline_from_controls,
)
from shapes_core.pipeline import extract_keyframes
from shapes_core.project import KeyframeEntry, Project, load_project, save_project
from shapes_core.topology import Artwork, Part

SAMPLES = Path(__file__).resolve().parents[1] / "app" / "sample_contours"


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    return float(max(cKDTree(b).query(a)[0].max(), cKDTree(a).query(b)[0].max()))


def circle(radius: float, n: int, centre=(200.0, 150.0)) -> np.ndarray:
    t = 2 * np.pi * np.arange(n) / n
    return np.column_stack([centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)])


@pytest.fixture(scope="module")
def bird() -> np.ndarray:
    return extract_contour(load_image(SAMPLES / "bird.png"))


def test_the_curve_through_a_regular_polygon_is_its_circle():
    curve = outline_from_controls(circle(100.0, 12))
    radii = np.linalg.norm(curve - [200.0, 150.0], axis=1)
    assert np.abs(radii - 100.0).max() < 0.1  # a periodic cubic spline through 12 points of a circle
    steps = np.linalg.norm(np.diff(curve, axis=0, append=curve[:1]), axis=1)
    assert np.abs(steps - 1.0).max() < 0.05  # sampled a pixel apart, like a traced outline
    np.testing.assert_allclose(curve[0], [300.0, 150.0])  # it starts at the first control point


def test_the_control_polygon_is_small_and_its_curve_stays_on_the_traced_outline(bird):
    controls = control_points(bird, tolerance=1.0)
    assert 12 <= len(controls) <= len(bird) // 8  # tens of points, not a thousand
    assert hausdorff(outline_from_controls(controls), bird) < 1.05
    # every control point is a vertex of the outline, in its order, starting at its first vertex
    index = cKDTree(bird).query(controls)[1]
    assert index[0] == 0 and np.all(np.diff(index) > 0)
    # a smooth shape needs few: a circle of 2,000 vertices, a dozen or two
    assert len(control_points(circle(300.0, 2000))) <= 24


def test_the_default_tolerance_scales_with_the_outline(bird):
    small = control_points(bird)
    large = control_points(bird * 4.0)
    assert hausdorff(outline_from_controls(large), bird * 4.0) < 4 * 0.004 * np.linalg.norm(np.ptp(bird, 0)) + 0.1
    assert len(large) <= 1.5 * len(small)  # the same shape four times as large: about as many points


def test_moving_a_control_point_changes_the_curve_near_it_only():
    controls = circle(100.0, 24)
    moved = controls.copy()
    moved[0] += [30.0, 0.0]
    before, after = outline_from_controls(controls), outline_from_controls(moved)
    near_opposite = np.linalg.norm(after - controls[12], axis=1) < 40
    assert cKDTree(before).query(after[near_opposite])[0].max() < 0.05 * 30  # far side: nearly unchanged
    assert np.min(np.linalg.norm(after - moved[0], axis=1)) < 0.51  # and the curve goes through the moved point


def test_an_added_point_on_the_curve_leaves_it_as_it_was_and_goes_between_its_neighbours():
    controls = circle(100.0, 12)
    curve = outline_from_controls(controls)
    point = curve[len(curve) // 24]  # half a span after control point 0
    more, index = insert_control(controls, point)
    assert index == 1 and len(more) == 13
    assert hausdorff(outline_from_controls(more), curve) < 0.3
    assert curve_distance(controls, point) < 0.3 and curve_distance(controls, [200.0, 150.0]) > 99


def test_mirrored_controls_follow_a_mirrored_extraction(bird):
    image = load_image(SAMPLES / "bird.png")
    controls = control_points(bird)
    flipped = mirrored_controls(controls, image.shape[1])
    traced_mirrored = extract_contour(image, mirror=True)
    assert hausdorff(outline_from_controls(flipped), traced_mirrored) < 2.0


def test_an_edit_replaces_the_main_parts_outer_boundary_and_keeps_its_holes():
    outer, hole, other = circle(100.0, 600), circle(30.0, 180), circle(20.0, 120, centre=(400.0, 150.0))
    art = Artwork((Part(outer, (hole,)), Part(other)), (500, 300))
    controls = circle(110.0, 16)
    outline, edited = apply_outline_edit(outer, art, controls)
    np.testing.assert_array_equal(outline, outline_from_controls(controls))
    assert edited.parts[0].outer is outline and edited.parts[0].holes[0] is hole and edited.parts[1].outer is other
    same, untouched = apply_outline_edit(outer, art, ())
    assert same is outer and untouched is art


@pytest.mark.parametrize(
    "bad, why",
    [
        ([[0, 0], [10, 0]], "a list of 3"),
        ([[0, 0], [10, 0], [float("nan"), 3]], "finite"),
        ([[0, 0], [10, 0], [20, 0]], "no area"),
        ([[0, 0], [0, 0], [10, 10]], "same place"),
        ("0,0 1,1 2,0", "a list of 3"),
        ([[0, 0, 1], [1, 0, 1], [0, 1, 1]], "a list of 3"),
        ([[0, i] for i in range(MAX_CONTROL_POINTS + 1)], "a list of 3"),
    ],
)
def test_bad_edits_are_refused_with_the_reason(bad, why):
    with pytest.raises(InvalidOptionError, match=why):
        checked_outline_edit(bad, "edited_outline")


def test_too_few_points_for_a_curve_are_refused():
    with pytest.raises(InvalidInputError, match="at least 3"):
        outline_from_controls([[0.0, 0.0], [5.0, 5.0]])


def test_an_edited_outline_is_saved_and_overrides_the_traced_one(tmp_path):
    images = [SAMPLES / "bird.png", SAMPLES / "fish.png"]
    traced = extract_keyframes(Project([KeyframeEntry(p) for p in images]))[0]
    controls = control_points(traced[0].outline)
    controls[3] += [25.0, -10.0]  # dragged
    project = Project([KeyframeEntry(images[0], edited_outline=controls.tolist()), KeyframeEntry(images[1])])
    save_project(project, tmp_path / "p.smproj")
    saved = json.loads((tmp_path / "p.smproj").read_text())
    assert saved["keyframes"][0]["edited_outline"] == controls.tolist()
    assert "edited_outline" not in saved["keyframes"][1]  # written only where there is one
    loaded = load_project(tmp_path / "p.smproj")
    np.testing.assert_allclose(loaded.keyframes[0].edited_outline, controls)
    for main_part_only in (True, False):
        loaded.settings = loaded.settings.with_(main_part_only=main_part_only)
        keyframes, _ = extract_keyframes(loaded)
        np.testing.assert_array_equal(keyframes[0].outline, outline_from_controls(controls))
        np.testing.assert_array_equal(keyframes[1].outline, traced[1].outline)


def test_a_corrupt_edited_outline_in_a_project_names_the_field(tmp_path):
    images = [SAMPLES / "bird.png", SAMPLES / "fish.png"]
    save_project(Project([KeyframeEntry(p) for p in images]), tmp_path / "p.smproj")
    data = json.loads((tmp_path / "p.smproj").read_text())
    data["keyframes"][1]["edited_outline"] = [[0, 0], [1, 1]]
    (tmp_path / "p.smproj").write_text(json.dumps(data))
    with pytest.raises(ProjectFileError, match=r"keyframes\[1\]\.edited_outline"):
        load_project(tmp_path / "p.smproj")
