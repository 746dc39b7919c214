"""The picture morph (fill "image"): mean-value coordinates, warps that undo known deformations, a keyframe
frame equal to its image, C1 blend weights, and the exports."""

import json

import av
import numpy as np
import pytest
from PIL import Image

from app.cli import main, sample_keyframe_paths
from shapes_core.contours import extract_contour, load_image
from shapes_core.detail import blend_weights
from shapes_core.project import OutputOptions, load_project
from shapes_core.render import RenderStyle, render_frame
from shapes_core.sample_shapes import rabbit
from shapes_core.texture import mean_value_coordinates, warp_maps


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


def test_an_affine_deformation_is_undone_exactly():
    source = concave()
    a = np.array([[1.1, 0.2], [-0.15, 0.9]])
    frame = (source - 200) @ a.T + [210, 190]
    box = (100, 80, 320, 300)
    map_x, map_y = warp_maps(frame, source, box)
    ys, xs = np.mgrid[box[1] : box[3], box[0] : box[2]] + 0.5
    back = np.linalg.solve(a, np.stack([xs.ravel() - 210, ys.ravel() - 190])).T + 200
    got = np.stack([map_x.ravel(), map_y.ravel()], axis=1) + 0.5  # OpenCV indices -> pixel coordinates
    np.testing.assert_allclose(got, back, atol=1e-3)


def test_a_smooth_bend_is_warped_back_to_within_a_pixel():
    source = concave()

    def bend(p):
        return p + np.stack([6 * np.sin(p[:, 1] / 70.0), 4 * np.cos(p[:, 0] / 90.0)], axis=1)

    frame = bend(source)
    box = (90, 90, 310, 310)
    map_x, map_y = warp_maps(frame, source, box)
    from matplotlib.path import Path as MplPath

    inside_source = source + (source.mean(axis=0) - source) * 0.15  # well inside
    pts = bend(inside_source)  # where those points are in the frame
    ix, iy = np.floor(pts[:, 0]).astype(int) - box[0], np.floor(pts[:, 1]).astype(int) - box[1]
    ok = (ix >= 0) & (iy >= 0) & (ix < box[2] - box[0]) & (iy < box[3] - box[1])
    ok &= MplPath(frame).contains_points(pts)
    got = np.stack([map_x[iy[ok], ix[ok]], map_y[iy[ok], ix[ok]]], axis=1) + 0.5
    # the pixel centre of the frame pixel holding each point, sent back, lands within a pixel of the point
    centre = np.stack([np.floor(pts[ok, 0]) + 0.5, np.floor(pts[ok, 1]) + 0.5], axis=1)
    expected = inside_source[ok] + (centre - pts[ok])  # to first order the bend is near identity locally
    assert ok.sum() > 50
    assert np.median(np.hypot(*(got - expected).T)) < 1.0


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
