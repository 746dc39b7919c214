"""The seed paper's figures: files written (valid, non-blank PNGs, atomically), figure structure, and the
property each figure illustrates (C1: continuous speed at the knots) checked on the very data it draws."""

import io
import os
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from shapes_core import figures
from shapes_core.errors import InvalidInputError

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def read_rgb(path):
    with Image.open(path) as im:
        assert im.format == "PNG"
        return np.asarray(im.convert("RGB")).astype(int)


def count_colour(rgb, colour, tol=40):
    """Pixels within ``tol`` (per channel) of a hex colour."""
    target = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)])
    return int(np.sum(np.all(np.abs(rgb - target) <= tol, axis=-1)))


# ------------------------------------------------------------------ files
@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs") / "nested"  # make_figures creates missing folders
    calls = []
    paths = figures.make_figures(out, which=["fig2", "fig3", "fig4", "fig5"], progress=calls.append)
    return out, paths, calls


def test_make_figures_writes_the_requested_pngs(written):
    out, paths, _ = written
    assert [p.name for p in paths] == [figures.FIGURES[n][0] for n in ("fig2", "fig3", "fig4", "fig5")]
    assert sorted(os.listdir(out)) == sorted(p.name for p in paths)  # no temporary files left
    for p in paths:
        assert p.read_bytes()[:8] == PNG_MAGIC
        with Image.open(p) as im:
            w, h = im.size
        assert 600 <= w <= 2500 and 500 <= h <= 2500, (p.name, im.size)
        rgb = read_rgb(p)
        q = rgb // 16
        distinct = np.unique(q[..., 0] * 256 + q[..., 1] * 16 + q[..., 2]).size
        assert distinct > 50, p.name  # not blank, not flat
        assert np.mean(np.all(rgb > 245, axis=-1)) < 0.97, p.name


def test_paper_colour_code_is_visible(written):
    _, paths, _ = written
    for p in paths[:4]:
        rgb = read_rgb(p)
        assert count_colour(rgb, figures.DATA_COLOUR) > 50, p.name  # red data points / poses
        assert count_colour(rgb, figures.CURVE_COLOUR) > 300, p.name  # blue curve / speed
    for p in paths[:3]:  # R^2 and S^2: green controls
        assert count_colour(read_rgb(p), figures.CONTROL_COLOUR) > 50, p.name


def test_progress_reports_fractions_up_to_one(written):
    _, _, calls = written
    assert calls == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_every_seed_figure_is_available_by_name():
    assert list(figures.FIGURES) == ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7"]
    assert len({filename for filename, _ in figures.FIGURES.values()}) == 6


def test_unknown_figure_name_is_rejected(tmp_path):
    with pytest.raises(InvalidInputError, match="fig9"):
        figures.make_figures(tmp_path, which=["fig2", "fig9"])
    assert list(tmp_path.iterdir()) == []


def test_failing_save_leaves_no_file(tmp_path, monkeypatch):
    fig = figures.figure_r2()
    target = tmp_path / "out.png"

    def broken_savefig(self, fh, **kwargs):
        fh.write(b"\x89PNG half a picture")
        raise OSError("disk full")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(OSError, match="disk full"):
        figures.save_figure(fig, target)
    assert list(tmp_path.iterdir()) == []


def test_failing_save_keeps_the_previous_file(tmp_path, monkeypatch):
    target = tmp_path / "out.png"
    target.write_bytes(b"old picture")
    monkeypatch.setattr(Figure, "savefig", lambda self, fh, **kw: (_ for _ in ()).throw(RuntimeError("boom")))
    with pytest.raises(RuntimeError, match="boom"):
        figures.save_figure(figures.figure_r2(), target)
    assert target.read_bytes() == b"old picture"
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]


def test_figures_are_deterministic():
    def render():
        buf = io.BytesIO()
        figures.figure_r2().savefig(buf, format="png", dpi=60)
        return buf.getvalue()

    assert render() == render()


def test_no_pyplot_state_is_used(tmp_path):
    code = (
        "import sys; from shapes_core.figures import make_figures; "
        f"make_figures({str(tmp_path)!r}, ['fig2']); "
        "sys.exit(int('matplotlib.pyplot' in sys.modules))"
    )
    env = dict(os.environ, MPLBACKEND="")  # no backend forced from outside either
    env.pop("MPLBACKEND")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / figures.FIGURES["fig2"][0]).exists()


# ------------------------------------------------------------------ figure structure
@pytest.mark.parametrize(
    "build, n_axes",
    [
        (figures.figure_r2, 2),
        (lambda: figures.figure_sphere(simple=True), 1),
        (lambda: figures.figure_sphere(simple=False), 2),
        (figures.figure_so3, 2),
    ],
)
def test_figure_functions_return_figures_with_expected_axes(build, n_axes):
    fig = build()
    assert isinstance(fig, Figure)
    assert len(fig.axes) == n_axes


def test_fig2_draws_the_fitted_curve_and_its_control_points():
    curve = figures.example_r2()
    ax = figures.figure_r2().axes[0]
    by_label = {line.get_label(): line for line in ax.lines}
    data = by_label["data points $p_i$"].get_xydata()
    np.testing.assert_allclose(data, curve.data_points)
    ctrl = by_label["control points $b_i^\\pm$"].get_xydata()
    assert ctrl.shape == (4, 2)  # 1 + 2 + 1 intermediate points for 3 segments
    drawn = by_label[r"C$^1$ Bézier curve $\beta$"].get_xydata()
    np.testing.assert_allclose(drawn[0], curve.data_points[0])
    np.testing.assert_allclose(drawn[-1], curve.data_points[-1])


def test_sphere_examples_lie_on_the_sphere_and_interpolate():
    for simple, n in ((True, 4), (False, 9)):
        curve = figures.example_sphere(simple)
        assert curve.data_points.shape == (n, 3)
        pts = curve.evaluate(figures.sample_times(curve.times, 20))
        np.testing.assert_allclose(np.linalg.norm(pts, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(curve.evaluate(curve.times), curve.data_points, atol=1e-12)


def test_so3_example_has_five_data_rotations():
    curve = figures.example_so3()
    rots = curve.data_points
    assert rots.shape == (5, 3, 3)
    np.testing.assert_allclose(rots @ np.swapaxes(rots, 1, 2), np.broadcast_to(np.eye(3), (5, 3, 3)), atol=1e-12)


# ------------------------------------------------------------------ the property the figures illustrate
def plotted_speed(fig):
    """The speed line of a figure's speed axes, as (t, speed)."""
    line = next(ln for ln in fig.axes[1].lines if ln.get_label().startswith("speed"))
    return line.get_xdata(), line.get_ydata()


@pytest.mark.parametrize(
    "example, build", [(figures.example_r2, figures.figure_r2), (figures.example_so3, figures.figure_so3)]
)
def test_plotted_speed_is_continuous_at_the_knots(example, build):
    curve = example()
    t, s = plotted_speed(build())
    np.testing.assert_allclose(s, curve.speed(t), rtol=1e-12)  # the plot shows this curve's speed
    steps = np.abs(np.diff(s))
    typical = np.median(steps)
    for i, knot in enumerate(curve.times[1:-1], start=1):
        k = int(np.flatnonzero(np.isclose(t, knot))[0])  # every knot is a sample time
        # no jump in the plotted samples across the knot
        assert abs(s[k] - s[k - 1]) < 5 * typical and abs(s[k + 1] - s[k]) < 5 * typical
        # left and right limits agree: finite differences just inside each segment ...
        eps = 1e-6
        left, right = curve.speed([knot - eps, knot + eps])
        assert abs(left - right) < 1e-4 * np.max(s)
        # ... and the exact one-sided velocities of the two Bézier segments meeting there
        m = curve.manifold
        v_left, v_right = curve.knot_velocity(i, "left"), curve.knot_velocity(i, "right")
        p = curve.data_points[i]
        np.testing.assert_allclose(m.norm(p, v_left), m.norm(p, v_right), rtol=1e-9)
        np.testing.assert_allclose(v_left, v_right, atol=1e-9 * np.max(s))


def test_sample_times_include_every_knot():
    times = np.array([0.0, 0.5, 2.0, 3.0])
    ts = figures.sample_times(times, 10)
    assert ts.shape == (31,)
    assert np.all(np.diff(ts) > 0)
    assert all(np.any(ts == t) for t in times)


# ------------------------------------------------------------------ shape-space figures (Figs. 6 and 7)
@pytest.fixture(scope="module")
def shape_figures(tmp_path_factory):
    """make_figures for fig6 and fig7, keeping the Figure objects it drew (one build of each)."""
    out = tmp_path_factory.mktemp("shape_figs")
    built, original = {}, dict(figures.FIGURES)
    try:
        for name in ("fig6", "fig7"):
            filename, build = original[name]
            figures.FIGURES[name] = (filename, lambda build=build, name=name: built.setdefault(name, build()))
        paths = figures.make_figures(out, which=["fig6", "fig7"])
    finally:
        figures.FIGURES.clear()
        figures.FIGURES.update(original)
    return dict(zip(("fig6", "fig7"), paths)), built


@pytest.mark.slow
def test_shape_figures_are_written_with_black_data_and_red_path(shape_figures):
    paths, _ = shape_figures
    assert paths["fig6"].name == "fig6_shapes_keyframes.png" and paths["fig7"].name == "fig7_shapes_tissue.png"
    for p in paths.values():
        assert p.read_bytes()[:8] == PNG_MAGIC
        rgb = read_rgb(p)
        assert 600 <= rgb.shape[1] <= 2500
        assert count_colour(rgb, "#000000", tol=30) > 500  # black data outlines
        assert count_colour(rgb, figures.DATA_COLOUR) > 500  # red in-between outlines
        assert count_colour(rgb, figures.CURVE_COLOUR) > 300  # blue speed


@pytest.mark.slow
@pytest.mark.parametrize("name, n_data, per_interval", [("fig6", 4, 3), ("fig7", 6, 2)])
def test_shape_figures_draw_data_and_in_between_shapes(shape_figures, name, n_data, per_interval):
    _, built = shape_figures
    fig = built[name]
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    patches = fig.axes[0].patches
    assert len(patches) == n_data + (n_data - 1) * per_interval
    edges = [tuple(np.round(p.get_edgecolor()[:3], 3)) for p in patches]
    assert edges.count((0.0, 0.0, 0.0)) == n_data  # data shapes in black
    assert edges[:: per_interval + 1] == [(0.0, 0.0, 0.0)] * n_data  # ... at the keyframe times


@pytest.mark.slow
@pytest.mark.parametrize("name, shapes", [("fig6", figures.KEYFRAME_SHAPES), ("fig7", figures.TISSUE_SHAPES)])
def test_shape_path_speed_is_continuous_at_the_knots(shape_figures, name, shapes):
    _, built = shape_figures
    t, s = plotted_speed(built[name])
    curve = figures.example_shapes(shapes)
    steps = np.abs(np.diff(s))
    for i, knot in enumerate(curve.times[1:-1], start=1):
        j = int(np.searchsorted(t, knot))  # t[j-1] < knot < t[j]
        assert abs(s[j] - s[j - 1]) < 3 * np.median(steps) + 1e-12  # no jump in the plotted speed
        m, p = curve.manifold, curve.data_points[i]
        v_left, v_right = curve.knot_velocity(i, "left"), curve.knot_velocity(i, "right")
        assert m.norm(p, v_left) > 0.01
        np.testing.assert_allclose(m.norm(p, v_left), m.norm(p, v_right), rtol=1e-6)
        assert m.norm(p, v_left - v_right) < 1e-6 * m.norm(p, v_left)
