"""Library calls a hostile script makes (issue 25): every bad value is a ShapeMorphError naming it, never a
plain ValueError, a silent truncation, or gigabytes of memory."""

import numpy as np
import pytest

from shapes_core.bezier import fit_c1
from shapes_core.errors import InvalidInputError, ShapeMorphError
from shapes_core.manifolds import Euclidean, Sphere
from shapes_core.morph import Keyframe, Morph
from shapes_core.sample_shapes import SAMPLE_SHAPES
from shapes_core.settings import MorphSettings
from shapes_core.shape_space import ShapeSpace
from shapes_core.shape_space.space import MAX_PATH_STEPS
from shapes_core.shape_space.srv import MAX_SAMPLES


@pytest.fixture(scope="module")
def morph():
    keys = [Keyframe(SAMPLE_SHAPES[n]()) for n in ("rabbit", "heart")]
    return Morph(keys, MorphSettings(n_samples=48, elastic=False, detail=False))


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "12", None, 0, -3, 2.5, True])
def test_frame_times_refuses_anything_but_a_positive_integer(morph, bad):
    with pytest.raises(InvalidInputError, match="n_frames must be a positive integer"):
        morph.frame_times(bad)


def test_frame_times_takes_an_integral_float_and_a_numpy_integer(morph):
    np.testing.assert_array_equal(morph.frame_times(5.0), morph.frame_times(np.int64(5)))


@pytest.mark.parametrize("manifold", [Sphere, Euclidean])
@pytest.mark.parametrize("bad", [0, -1, 1.5, float("nan"), "2", None, True])
def test_a_manifold_of_a_bad_dimension_is_an_input_error(manifold, bad):
    with pytest.raises(InvalidInputError, match="dim must be a positive integer"):
        manifold(bad)
    assert issubclass(InvalidInputError, ShapeMorphError)


def test_a_shape_space_of_a_billion_samples_is_refused_before_it_allocates():
    with pytest.raises(InvalidInputError, match=f"n_samples must be an integer in 8..{MAX_SAMPLES}"):
        ShapeSpace(n_samples=10**9)
    assert ShapeSpace(n_samples=MAX_SAMPLES).n_samples == MAX_SAMPLES


def test_a_billion_geodesic_steps_are_refused_at_once():
    a, b = SAMPLE_SHAPES["rabbit"](), SAMPLE_SHAPES["heart"]()
    with pytest.raises(InvalidInputError, match=f"n_steps must be an integer in 2..{MAX_PATH_STEPS}"):
        ShapeSpace(n_samples=48, elastic=False).geodesic_curves(a, b, 10**9)


def test_a_complex_outline_is_refused_not_truncated_to_its_real_part():
    heart = SAMPLE_SHAPES["heart"]()
    bent = heart + 1j * heart[:, ::-1]
    with pytest.raises(InvalidInputError, match="real numbers"):
        ShapeSpace(n_samples=48, elastic=False).distance(heart, bent)
    with pytest.raises(InvalidInputError, match="real numbers"):
        Morph([Keyframe(heart), Keyframe(bent)], MorphSettings(n_samples=48, elastic=False))
    with pytest.raises(InvalidInputError, match="real numbers"):
        fit_c1(Euclidean(2), np.array([[0, 0], [1, 1j], [2, 0]]))


def test_a_grey_and_alpha_png_keyframe_is_read_by_its_alpha(tmp_path):
    """The README lists grey with alpha among the keyframe images; it was refused ("got shape (H, W, 2)")."""
    from PIL import Image

    from shapes_core.contours import extract_contour, load_image

    la = np.zeros((80, 80, 2), np.uint8)
    la[..., 0] = 90  # one grey everywhere: the object is where the alpha is
    la[20:50, 30:70, 1] = 255
    Image.fromarray(la, "LA").save(tmp_path / "la.png")
    image = load_image(tmp_path / "la.png")
    assert image.shape == (80, 80, 4)
    outline = extract_contour(image)
    np.testing.assert_allclose(outline.min(axis=0), [30, 20], atol=1.0)
    np.testing.assert_allclose(outline.max(axis=0), [70, 50], atol=1.0)


def test_a_project_with_an_integer_of_5000_digits_is_a_project_error_and_batch_exits_cleanly(tmp_path, capsys):
    from app.cli import main
    from shapes_core.errors import ProjectFileError
    from shapes_core.project import load_project

    path = tmp_path / "huge.smproj"
    path.write_text('{"format": "shapemorph-project", "version": ' + "9" * 5000 + ', "keyframes": []}')
    with pytest.raises(ProjectFileError, match="a number too long to read"):
        load_project(path)
    code = main(["batch", "--project", str(path), "-o", str(tmp_path / "out.gif")])
    err = capsys.readouterr().err
    assert code not in (0, 70) and "number too long" in err and "Traceback" not in err


def test_a_pixel_limit_above_pillow_s_own_raises_pillow_s_with_it(tmp_path, monkeypatch):
    from PIL import Image

    from shapes_core.contours import load_image

    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 1000)  # Pillow refuses over 2,000 pixels
    path = tmp_path / "big.png"
    canvas = np.zeros((100, 100), np.uint8)
    canvas[30:70, 30:70] = 255
    Image.fromarray(canvas).save(path)
    assert load_image(path, max_pixels=20_000).shape == (100, 100)  # ours allows it: Pillow follows
    with pytest.raises(ShapeMorphError, match="over the limit of 5,000"):
        load_image(path, max_pixels=5000)  # and ours is the one that refuses, naming itself
    assert Image.MAX_IMAGE_PIXELS == 1000  # put back


def test_extraction_takes_the_pixel_limit_the_image_was_loaded_with():
    from shapes_core.pipeline import extract_outline
    from shapes_core.project import ExtractionOptions

    image = np.zeros((100, 100))
    image[30:70, 30:70] = 1.0
    assert len(extract_outline(image, ExtractionOptions(), max_pixels=10_000)) > 20
    with pytest.raises(ShapeMorphError, match="over the limit of 9,999"):
        extract_outline(image, ExtractionOptions(), max_pixels=9_999)
