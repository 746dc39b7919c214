"""The picture morph (fill "image"): mean-value coordinates, warps that undo known deformations, a keyframe
frame equal to its image, C1 blend weights, and the exports."""

import json

import av
import numpy as np
import pytest
from PIL import Image

from app.cli import main, sample_keyframe_paths
from shapes_core.contours import extract_contour, load_image
from shapes_core.keyframe_detail import blend_weights
from shapes_core.polygon import mean_value_coordinates
from shapes_core.project import OutputOptions, load_project
from shapes_core.render import RenderStyle, render_frame, warp_texture
from shapes_core.sample_shapes import rabbit


def concave():
    o = rabbit()
    idx = np.linspace(0, len(o), 120, endpoint=False).astype(int)
    o = o[idx]
    return (o - o.mean(axis=0)) / np.ptp(o, axis=0).max() * 300 + 200


def test_mean_value_coordinates_sum_to_one_and_reproduce_points_inside_a_concave_polygon():
    poly = concave()
    rng = np.random.default_rng(3)
    from matplotlib.path import Path as MplPath

    pts = rng.uniform(poly.min(axis=0), poly.max(axis=0), size=(400, 2))
    pts = pts[MplPath(poly).contains_points(pts)]
    coords = mean_value_coordinates(pts, poly)
    np.testing.assert_allclose(coords.sum(axis=1), 1.0, atol=1e-9)
    np.testing.assert_allclose(coords @ poly, pts, atol=1e-6)
    at_vertex = mean_value_coordinates(poly[5:6], poly)
    np.testing.assert_allclose(at_vertex[0], np.eye(len(poly))[5])


def coordinate_texture(size=(400, 400)):
    """A texture whose pixels hold their own centre's coordinates (x / W, y / H: colours stay within the alpha,
    1) and alpha 1: warped, it shows the map."""
    w, h = size
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    return np.stack([xs / w, ys / h, np.zeros_like(xs), np.ones_like(xs)], axis=-1).astype(np.float32)


def well_inside(polygon, size, margin):
    """Pixel centres (K, 2) inside ``polygon`` and at least ``margin`` pixels from its outline."""
    from matplotlib.path import Path as MplPath

    w, h = size
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    centres = np.stack([xs.ravel(), ys.ravel()], axis=1)
    path = MplPath(polygon)
    keep = path.contains_points(centres, radius=-2 * margin) & path.contains_points(centres, radius=2 * margin)
    return centres[keep]


def warped_values(source, frame, size=(400, 400)):
    """The map the warp applies: (H, W, 3), per frame pixel the source point (x, y) it shows and the alpha."""
    out = warp_texture(coordinate_texture(size), source, frame, size)
    return np.concatenate([out[..., :2] * np.array(size, np.float32), out[..., 3:]], axis=2)


def test_an_affine_deformation_is_undone_exactly():
    """The mesh of an affinely deformed outline is the affine image of the keyframe's grid: each frame pixel
    shows the texture at its affine preimage (to float32 rounding)."""
    source = concave()
    a = np.array([[1.1, 0.2], [-0.15, 0.9]])
    frame = (source - 200) @ a.T + [210, 190]
    out = warped_values(source, frame)
    centres = well_inside(frame, (400, 400), 1.5)
    assert len(centres) > 20000
    back = np.linalg.solve(a, (centres - [210, 190]).T).T + 200
    ix, iy = centres.astype(int).T
    np.testing.assert_allclose(out[iy, ix, 2], 1.0, atol=1e-5)
    np.testing.assert_allclose(out[iy, ix, :2], back, atol=1e-3)


def test_a_smooth_bend_is_warped_back_to_within_a_pixel():
    """Outline bent by a known smooth deformation: inside, each frame pixel shows the texture at the bend's
    preimage of its centre, within a pixel."""
    source = concave()

    def bend(p):
        return p + np.stack([6 * np.sin(p[:, 1] / 70.0), 4 * np.cos(p[:, 0] / 90.0)], axis=1)

    frame = bend(source)
    out = warped_values(source, frame)
    # near the outline (15 % of the way to the centre), where the boundary correspondence decides the warp
    # (deep inside, an interpolant of the boundary correspondence is not this bend: it is not harmonic)
    inside_source = source + (source.mean(axis=0) - source) * 0.15
    pts = bend(inside_source)  # where those points are in the frame
    ix, iy = np.floor(pts).astype(int).T
    got = out[iy, ix, :2]
    centre = np.floor(pts) + 0.5
    expected = inside_source + (centre - pts)  # to first order the bend is near identity locally
    assert len(pts) == len(source)
    error = np.hypot(*(got - expected).T)
    assert np.median(error) < 1.0 and error.max() < 2.0, (np.median(error), error.max())


def test_the_blend_weights_are_c1_across_a_keyframe():
    knots = np.array([0.0, 1.0, 2.5, 3.0])
    eps = 1e-5
    for t in (1.0, 2.5):
        w = blend_weights(knots, np.array([t - 2 * eps, t - eps, t, t + eps, t + 2 * eps]), 4)
        left, right = (w[1] - w[0]) / eps, (w[4] - w[3]) / eps
        np.testing.assert_allclose(left, right, atol=1e-3)
        assert np.allclose(w[2], np.eye(4)[list(knots).index(t)])


def textured_keyframes(folder):
    folder.mkdir()
    paths = []
    for i, p in enumerate(sample_keyframe_paths()[:3]):
        grey = load_image(p)
        grey = grey if grey.ndim == 2 else grey[..., 0]
        mask = grey < 0.5
        yy, xx = np.mgrid[0 : mask.shape[0], 0 : mask.shape[1]]
        tex = np.stack(
            [127 + 120 * np.sin(xx / 9.0), 127 + 120 * np.sin(yy / 13.0 + i), (xx // 20 + yy // 20) % 2 * 200], -1
        )
        out = np.full(mask.shape + (3,), 255, np.uint8)
        out[mask] = tex[mask].astype(np.uint8)
        Image.fromarray(out).save(folder / f"k{i}.png")
        paths.append(folder / f"k{i}.png")
    return paths


def psnr(a, b):
    mse = np.mean((a.astype(float) - b.astype(float)) ** 2)
    return 10 * np.log10(255.0**2 / max(mse, 1e-12))


def test_a_keyframe_frame_is_its_image_and_an_in_between_is_a_picture(tmp_path):
    keys = textured_keyframes(tmp_path / "keys")
    out = tmp_path / "frames"
    assert main(["batch", *map(str, keys), "-o", str(out), "--fill", "image", "--frames", "9", "--quiet"]) == 0
    for frame_number, key in ((1, 0), (5, 1), (9, 2)):
        frame = np.asarray(Image.open(out / f"frame-{frame_number:04d}.png").convert("RGB"))
        image = np.asarray(Image.open(keys[key]).convert("RGB"))
        # inside the silhouette the morph uses: the keyframe outline's full-coverage pixels
        outline = extract_contour(load_image(keys[key]))
        inside = render_frame(outline, (400, 400), RenderStyle(fill="#000000", background=None))[..., 3] == 255
        assert inside.sum() > 20000 and psnr(frame[inside], image[inside]) >= 40
    middle = np.asarray(Image.open(out / "frame-0003.png").convert("RGB")).astype(int)
    assert middle.std() > 30 and len(np.unique(middle.reshape(-1, 3), axis=0)) > 1000  # a picture, not a flat fill


def test_fill_image_in_a_project_and_in_video(tmp_path):
    keys = textured_keyframes(tmp_path / "keys")
    assert OutputOptions(fill="image").fill == "image"
    with pytest.raises(Exception, match="fill"):
        OutputOptions(fill="picture")
    project = tmp_path / "p.json"
    assert (
        main(["batch", *map(str, keys), "-o", str(tmp_path / "a.mp4"), "--fill", "image", "--frames", "9", "--quiet"])
        == 0
    )
    with av.open(str(tmp_path / "a.mp4")) as container:
        frames = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
    assert len(frames) == 9
    png = tmp_path / "png"
    assert main(["batch", *map(str, keys), "-o", str(png), "--fill", "image", "--frames", "9", "--quiet"]) == 0
    first = np.asarray(Image.open(png / "frame-0001.png").convert("RGB"))
    assert psnr(frames[0][:400, :400], first) > 30  # the video shows the same picture
    data = {
        "format": "shapemorph-project",
        "version": 1,
        "keyframes": [{"image": str(k)} for k in keys],
        "output": {"fill": "image", "frames": 5},
    }
    project.write_text(json.dumps(data))
    assert load_project(project).output.fill == "image"
    assert main(["batch", "--project", str(project), "-o", str(tmp_path / "p.gif"), "--quiet"]) == 0


@pytest.mark.parametrize("ext", ["svg", "json", "npz"])
def test_the_picture_fill_is_refused_for_outline_formats_before_any_work(tmp_path, capsys, ext):
    keys = textured_keyframes(tmp_path / "keys")
    code = main(["batch", *map(str, keys[:2]), "-o", str(tmp_path / f"a.{ext}"), "--fill", "image"])
    assert code == 2 and "raster format" in capsys.readouterr().err
    assert not (tmp_path / f"a.{ext}").exists()


def test_the_library_refuses_a_painter_for_an_outline_format(tmp_path):
    from shapes_core.errors import ExportError
    from shapes_core.export import export

    outline = np.array([[10, 10], [30, 10], [30, 30], [10, 30]], float)
    with pytest.raises(ExportError, match="cannot show the picture fill"):
        export(tmp_path / "a.svg", outline[None], size=(40, 40), painter=lambda idx: iter([]))


def test_a_project_with_interior_pins_renders_them_and_a_pin_outside_is_refused_by_name(tmp_path, capsys):
    """Batch: a project's interior pins change the in-between pictures (not the keyframe frames); a pin outside
    its silhouette stops the render with a message naming the keyframe and the pin."""
    keys = textured_keyframes(tmp_path / "keys")
    outlines = [extract_contour(load_image(k)) for k in keys[:2]]
    inside = [o.mean(axis=0) for o in outlines]  # the sample silhouettes hold their centroids

    def render(pins, out):
        first = {"image": str(keys[0]), **({"interior_pins": pins} if pins else {})}
        data = {
            "format": "shapemorph-project",
            "version": 1,
            "keyframes": [first, {"image": str(keys[1])}],
            "output": {"fill": "image", "frames": 5},
        }
        (tmp_path / "p.json").write_text(json.dumps(data))
        return main(["batch", "--project", str(tmp_path / "p.json"), "-o", str(out), "--quiet"])

    assert render(None, tmp_path / "free") == 0
    pin = [inside[0].tolist(), (inside[1] + [15, -10]).tolist()]
    assert render([pin], tmp_path / "pinned") == 0
    read = lambda d, k: np.asarray(Image.open(d / f"frame-{k:04d}.png").convert("RGB")).astype(int)  # noqa: E731
    assert np.array_equal(read(tmp_path / "free", 1), read(tmp_path / "pinned", 1))  # keyframe frames: the images
    assert np.array_equal(read(tmp_path / "free", 5), read(tmp_path / "pinned", 5))
    assert np.abs(read(tmp_path / "free", 3) - read(tmp_path / "pinned", 3)).max() > 40  # in between: moved
    capsys.readouterr()
    assert render([[inside[0].tolist(), [2.0, 2.0]]], tmp_path / "bad") != 0
    err = capsys.readouterr().err
    assert "keyframe 2" in err and "interior pin 1" in err and "not inside the silhouette" in err, err
    assert not (tmp_path / "bad").exists()
