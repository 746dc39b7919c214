"""The seed paper's figures (Gousenbourger, Samir & Absil, ICPR 2014, section III), reproduced as PNGs.

* Fig. 2: a C1 piecewise-Bézier curve in R^2 through four data points, and its speed.
* Figs. 3 and 4: the same construction on the sphere S^2, for a simple and a winding configuration.
* Fig. 5: a satellite's attitude interpolated on SO(3) through five observed rotations, and its angular speed.
* Figs. 6 and 7: morphs in the elastic shape space through the rabbit, turtle, bottle, heart keyframes and
  through a sequence of tissue-like blobs (data shapes black, in-between shapes red).

Every figure is built on a :class:`matplotlib.figure.Figure` created directly (no ``pyplot``, so no global
state: safe inside a GUI process) and saved with the Agg renderer. The data are fixed coordinates, so the
pictures are deterministic. The example curves behind the figures are public (:func:`example_r2`,
:func:`example_sphere`, :func:`example_so3`, :func:`example_shapes`) so tests can check the property a figure
illustrates on the very data it draws.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, cast

import numpy as np
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyBboxPatch
from numpy.typing import ArrayLike

from .atomic import atomic_file
from .bezier import PiecewiseBezier, fit_c1
from .cancel import ProgressFn
from .errors import InvalidInputError
from .manifolds import SO3, Euclidean, Sphere
from .manifolds.so3 import rotation_vector_to_matrix

if TYPE_CHECKING:
    from .shape_space import ShapeSpace

__all__ = [
    "FIGURES",
    "make_figures",
    "figure_r2",
    "figure_sphere",
    "figure_so3",
    "example_r2",
    "example_sphere",
    "example_so3",
    "example_shapes",
    "shape_speed",
    "figure_shapes_keyframes",
    "figure_shapes_tissue",
    "KEYFRAME_SHAPES",
    "TISSUE_SHAPES",
    "sample_times",
    "save_figure",
]

#: resolution of the written PNGs
DPI = 150

# the paper's colour code
DATA_COLOUR = "#d62728"  # red: data points
CONTROL_COLOUR = "#2ca02c"  # green: intermediate control points
CURVE_COLOUR = "#1f4fd8"  # blue: the curve
POLYGON_COLOUR = "0.55"  # grey: control polygon
KNOT_COLOUR = "0.6"


# ---------------------------------------------------------------------------------------------- helpers
def sample_times(times: ArrayLike, per_segment: int = 100) -> np.ndarray:
    """Evaluation times: ``per_segment`` equally spaced times in each segment, every knot included.

    Parameters
    ----------
    times : array_like of shape (n + 1,)
        Increasing knot times.
    per_segment : int
        Samples per segment (its start included, its end being the next segment's start).

    Returns
    -------
    ndarray of shape (n * per_segment + 1,)
    """
    times = np.asarray(times, dtype=float)
    s = np.arange(per_segment) / per_segment
    inner = (times[:-1, None] + s[None, :] * np.diff(times)[:, None]).ravel()
    return np.append(inner, times[-1])


def _new_figure(width: float, height: float) -> Figure:
    """A figure with constrained layout, not attached to pyplot."""
    return Figure(figsize=(width, height), dpi=DPI, layout="constrained")


def _draw_speed(ax, curve: PiecewiseBezier, ylabel: str, per_segment: int = 150) -> None:
    """Speed ``|beta'(t)|`` of ``curve`` against t, knots dashed, speed at the data times marked red."""
    ts = sample_times(curve.times, per_segment)
    ax.plot(ts, curve.speed(ts), color=CURVE_COLOUR, lw=2, label=r"speed $\|\dot\beta(t)\|$")
    for t in curve.times:
        ax.axvline(t, color=KNOT_COLOUR, lw=0.8, ls="--", zorder=0)
    ax.plot(
        curve.times,
        curve.speed(curve.times),
        "o",
        color=DATA_COLOUR,
        ms=6,
        zorder=3,
        clip_on=False,
        label=r"data times $t_i$",
    )
    ax.set_xlabel("$t$")
    ax.set_ylabel(ylabel)
    ax.set_xlim(curve.times[0], curve.times[-1])
    ax.set_ylim(bottom=0)
    ax.set_xticks(curve.times)
    ax.grid(alpha=0.25)
    ax.legend(loc="upper center", fontsize=8, framealpha=0.9)


def _intermediate_controls(curve: PiecewiseBezier) -> np.ndarray:
    """Control points of every segment except the data points, stacked, shape ``(k, *point_shape)``."""
    return np.concatenate([seg[1:-1] for seg in curve.segments], axis=0)


# ---------------------------------------------------------------------------------------------- Fig. 2: R^2
def example_r2() -> PiecewiseBezier:
    """The C1 fit drawn in Fig. 2: four data points in R^2 with sharp turns, times 0, 1, 2, 3."""
    points = np.array([[0.0, 0.0], [1.0, 2.6], [2.6, 0.4], [4.0, 2.4]])
    return fit_c1(Euclidean(2), points)


def figure_r2() -> Figure:
    """Seed Fig. 2: the C1 piecewise-Bézier curve in R^2 (top) and its speed (bottom).

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the curve with data points (red), intermediate control points (green), the control
        polygon (thin grey) and the curve (blue); below, the speed against t, continuous at the knots.
    """
    curve = example_r2()
    fig = _new_figure(6.4, 7.0)
    ax, ax_speed = fig.subplots(2, 1, height_ratios=[1.6, 1])

    for k, seg in enumerate(curve.segments):
        ax.plot(
            seg[:, 0], seg[:, 1], color=POLYGON_COLOUR, lw=0.8, zorder=1, label="control polygon" if k == 0 else None
        )
    xy = curve.evaluate(sample_times(curve.times, 200))
    ax.plot(xy[:, 0], xy[:, 1], color=CURVE_COLOUR, lw=2.2, zorder=2, label=r"C$^1$ Bézier curve $\beta$")
    ctrl = _intermediate_controls(curve)
    ax.plot(
        ctrl[:, 0],
        ctrl[:, 1],
        "o",
        color=CONTROL_COLOUR,
        ms=6,
        mec="k",
        mew=0.5,
        zorder=3,
        label="control points $b_i^\\pm$",
    )
    data = curve.data_points
    ax.plot(data[:, 0], data[:, 1], "o", color=DATA_COLOUR, ms=8, mec="k", mew=0.6, zorder=4, label="data points $p_i$")
    for i, p in enumerate(data):
        ax.annotate(
            f"$p_{i}$",
            p,
            xytext=(8, -4 if i % 2 == 0 else 4),
            textcoords="offset points",
            fontsize=11,
            va="top" if i % 2 == 0 else "bottom",
        )
    ax.set_aspect("equal")
    ax.set_xlabel("$x_1$")
    ax.set_ylabel("$x_2$")
    ax.set_title(r"C$^1$ piecewise-Bézier interpolation in $\mathbb{R}^2$")
    ax.margins(0.08)
    ax.grid(alpha=0.25)
    ax.legend(loc="upper center", fontsize=8, ncols=2, framealpha=0.9, bbox_to_anchor=(0.5, -0.14))

    _draw_speed(ax_speed, curve, r"speed $\|\dot\beta(t)\|$")
    ax_speed.set_title("Speed of the path (continuous at the knots)")
    return fig


# ---------------------------------------------------------------------------------------------- Figs. 3, 4: S^2
def _from_lat_lon(lat_lon_deg) -> np.ndarray:
    """Unit vectors from (latitude, longitude) pairs in degrees, shape ``(k, 3)``."""
    lat, lon = np.radians(np.asarray(lat_lon_deg, dtype=float)).T
    return np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)


def example_sphere(simple: bool = True) -> PiecewiseBezier:
    """The C1 fits drawn in Figs. 3 (``simple=True``) and 4 (``simple=False``) on S^2.

    The simple configuration has four points on one hemisphere; the complicated one has nine points on a
    spiral that winds one and a half times around the sphere from the northern to the southern latitudes.
    """
    if simple:
        lat_lon: list[tuple[float, float]] | np.ndarray = [(-25.0, -55.0), (35.0, -25.0), (-20.0, 10.0), (30.0, 50.0)]
    else:
        k = np.arange(9)
        lat_lon = np.stack([62.0 - 15.5 * k, 20.0 + 68.0 * k], axis=1)
    return fit_c1(Sphere(2), _from_lat_lon(lat_lon))


def _camera(direction, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Orthonormal view matrix with rows (screen right, screen up, towards the viewer)."""
    z = np.asarray(direction, dtype=float)
    z = z / np.linalg.norm(z)
    x = np.cross(up, z)
    if np.linalg.norm(x) < 1e-9:
        x = np.cross((0.0, 1.0, 0.0), z)
    x = x / np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z])


def _shaded_disk(n: int = 500) -> np.ndarray:
    """RGBA image of a lit unit sphere in orthographic view (Lambert + Phong highlight), shape (n, n, 4)."""
    u = np.linspace(-1.0, 1.0, n)
    x, y = np.meshgrid(u, u[::-1])
    r2 = x**2 + y**2
    inside = r2 <= 1.0
    z = np.sqrt(np.clip(1.0 - r2, 0.0, None))
    normal = np.stack([x, y, z], axis=-1)
    light = np.array([-0.45, 0.55, 0.70])
    light /= np.linalg.norm(light)
    diffuse = np.clip(normal @ light, 0.0, None)
    half = light + np.array([0.0, 0.0, 1.0])
    half /= np.linalg.norm(half)
    spec = np.clip(normal @ half, 0.0, None) ** 40
    base = np.array([0.80, 0.86, 0.95])
    shade = 0.5 + 0.5 * diffuse
    rgb = np.clip(base * shade[..., None] + 0.35 * spec[..., None], 0.0, 1.0)
    # soft edge: fade the last pixel ring for an antialiased silhouette
    alpha = np.clip((1.0 - np.sqrt(r2)) * n / 2.0 + 0.5, 0.0, 1.0) * inside
    return np.concatenate([rgb, alpha[..., None]], axis=-1)


def _split_visible(xyz_cam: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Screen polylines of the front (``z >= 0``) and back parts of a sampled curve in camera coordinates.

    Each is a list of ``(k, 2)`` arrays; the crossing of the silhouette is interpolated so runs meet there.
    """
    z = xyz_cam[:, 2]
    vis = z >= 0
    cuts = np.flatnonzero(vis[1:] != vis[:-1]) + 1  # first index of each new run
    crossings = []
    for i in cuts:  # where the chord meets the plane z = 0
        w = z[i - 1] / (z[i - 1] - z[i])
        crossings.append(xyz_cam[i - 1, :2] + w * (xyz_cam[i, :2] - xyz_cam[i - 1, :2]))
    bounds = np.concatenate([[0], cuts, [len(z)]])
    front: list[np.ndarray] = []
    back: list[np.ndarray] = []
    for r, (a, b) in enumerate(zip(bounds[:-1], bounds[1:])):
        run = [xyz_cam[a:b, :2]]
        if r > 0:
            run.insert(0, crossings[r - 1][None])
        if r < len(cuts):
            run.append(crossings[r][None])
        (front if vis[a] else back).append(np.concatenate(run))
    return front, back


def _draw_sphere_view(ax, curve: PiecewiseBezier, view: np.ndarray, title: str) -> bool:
    """Draw ``curve`` on a shaded sphere seen with the view matrix ``view`` (see :func:`_camera`).

    Visible parts are solid, hidden ones dashed, faded or hollow. Returns whether some part of the curve is
    on the hidden side.
    """
    sphere = curve.manifold

    def cam(p):
        return np.asarray(p) @ view.T

    ax.imshow(_shaded_disk(), extent=(-1, 1, -1, 1), interpolation="bilinear", zorder=0)
    ax.add_patch(Circle((0, 0), 1.0, fill=False, ec="0.35", lw=1.0, zorder=1))

    # graticule: meridians and parallels every 30 degrees, front side only
    s = np.linspace(0, 2 * np.pi, 361)
    lines = []
    for lon in np.radians(np.arange(0, 180, 30)):
        lines.append(np.stack([np.cos(s) * np.cos(lon), np.cos(s) * np.sin(lon), np.sin(s)], axis=-1))
    for lat in np.radians(np.arange(-60, 61, 30)):
        lines.append(np.stack([np.cos(lat) * np.cos(s), np.cos(lat) * np.sin(s), np.full_like(s, np.sin(lat))], -1))
    grid_segments = []
    for line in lines:
        front, _ = _split_visible(cam(line))
        grid_segments.extend(front)
    ax.add_collection(LineCollection(grid_segments, colors="0.45", linewidths=0.5, alpha=0.35, zorder=1))

    # control polygon: geodesic arcs b_0 b_1 ... b_k of every segment
    u = np.linspace(0.0, 1.0, 40)
    for seg in curve.segments:
        for a, b in zip(seg[:-1], seg[1:]):
            arc = sphere.geodesic(np.broadcast_to(a, (u.size, 3)), np.broadcast_to(b, (u.size, 3)), u)
            front, back = _split_visible(cam(arc))
            ax.add_collection(LineCollection(front, colors=POLYGON_COLOUR, linewidths=0.8, zorder=2))
            ax.add_collection(
                LineCollection(back, colors=POLYGON_COLOUR, linewidths=0.6, linestyles=":", alpha=0.6, zorder=2)
            )

    # the curve
    xyz = cam(curve.evaluate(sample_times(curve.times, 150)))
    front, back = _split_visible(xyz)
    ax.add_collection(
        LineCollection(back, colors=CURVE_COLOUR, linewidths=1.3, linestyles=(0, (4, 3)), alpha=0.45, zorder=3)
    )
    ax.add_collection(LineCollection(front, colors=CURVE_COLOUR, linewidths=2.2, zorder=4))

    def points(p, colour, size, z):
        q = cam(p)
        vis = q[:, 2] >= 0
        ax.scatter(q[vis, 0], q[vis, 1], s=size, c=colour, edgecolors="k", linewidths=0.6, zorder=z + 1)
        ax.scatter(
            q[~vis, 0],
            q[~vis, 1],
            s=size * 0.7,
            facecolors="none",
            edgecolors=colour,
            linewidths=1.0,
            alpha=0.6,
            zorder=z,
        )
        return q

    points(_intermediate_controls(curve), CONTROL_COLOUR, 30, 5)
    q = points(curve.data_points, DATA_COLOUR, 55, 7)
    for i, (x, y, z) in enumerate(q):  # labels pushed radially outwards
        r = np.hypot(x, y)
        dx, dy = (x / r, y / r) if r > 1e-6 else (1.0, 0.0)
        ax.annotate(
            f"$p_{{{i}}}$",
            (x, y),
            xytext=(11 * dx, 11 * dy),
            textcoords="offset points",
            ha="center",
            va="center",
            fontsize=10,
            alpha=1.0 if z >= 0 else 0.5,
            zorder=9,
        )
    ax.set_xlim(-1.12, 1.12)
    ax.set_ylim(-1.12, 1.12)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(title, fontsize=10)
    return bool(back)


def _sphere_legend(fig, hidden: bool) -> None:
    """Figure legend of the sphere figures (the hidden-side entry only where something is hidden)."""
    handles = [
        Line2D([], [], ls="", marker="o", color=DATA_COLOUR, mec="k", ms=7, label="data points $p_i$"),
        Line2D([], [], ls="", marker="o", color=CONTROL_COLOUR, mec="k", ms=5, label="control points"),
        Line2D([], [], color=CURVE_COLOUR, lw=2.2, label="C$^1$ Bézier curve"),
        Line2D([], [], color=CURVE_COLOUR, lw=1.3, ls=(0, (4, 3)), alpha=0.45, label="curve (hidden side)"),
        Line2D([], [], color=POLYGON_COLOUR, lw=0.8, label="control polygon"),
    ]
    if not hidden:
        del handles[3]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8, frameon=False)


def figure_sphere(simple: bool = True) -> Figure:
    """Seed Figs. 3 (``simple=True``) and 4 (``simple=False``): C1 interpolation on the sphere S^2.

    The sphere is drawn shaded in orthographic projection; the curve (blue), data points (red), intermediate
    control points (green) and the geodesic control polygon (grey) are solid on the visible hemisphere and
    dashed, faded or hollow behind it.

    Returns
    -------
    matplotlib.figure.Figure
        One axes for the simple configuration (seen from above the data); two for the complicated one (the
        sphere seen from two opposite sides, so every part of the winding curve is seen in front once).
    """
    curve = example_sphere(simple)
    data = curve.data_points
    if simple:
        fig = _new_figure(5.4, 5.8)
        ax = fig.subplots()
        view = _camera(data.mean(axis=0) / np.linalg.norm(data.mean(axis=0)) + np.array([0.0, 0.0, 0.25]))
        hidden = _draw_sphere_view(ax, curve, view, "")
        fig.suptitle(r"C$^1$ piecewise-Bézier interpolation on $S^2$ (simple configuration)", fontsize=11)
    else:
        fig = _new_figure(9.6, 5.4)
        axes = fig.subplots(1, 2)
        d = np.array([1.0, -0.35, 0.45])
        hidden = False
        for ax, sign, name in zip(axes, (1.0, -1.0), ("front view", "back view (opposite side)")):
            hidden |= _draw_sphere_view(ax, curve, _camera(sign * d), name)
        fig.suptitle(
            r"C$^1$ piecewise-Bézier interpolation on $S^2$ (complicated configuration, "
            f"{len(data)} points)",
            fontsize=11,
        )
    _sphere_legend(fig, hidden)
    return fig


# ---------------------------------------------------------------------------------------------- Fig. 5: SO(3)
def _euler(yaw, pitch, roll) -> np.ndarray:
    """Rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` from angles in degrees."""
    z, y, x = np.radians([yaw, pitch, roll])
    return (
        rotation_vector_to_matrix(np.array([0.0, 0.0, z]))
        @ rotation_vector_to_matrix(np.array([0.0, y, 0.0]))
        @ rotation_vector_to_matrix(np.array([x, 0.0, 0.0]))
    )


def example_so3() -> PiecewiseBezier:
    """The C1 fit drawn in Fig. 5: five observed attitudes of a satellite on SO(3), times 0..4."""
    rotations = np.stack(
        [_euler(0, 0, 0), _euler(40, 20, 30), _euler(80, -15, 75), _euler(125, 25, 40), _euler(165, 0, -10)]
    )
    return fit_c1(SO3(), rotations)


def _box_faces(centre, half, colour, cells=(1, 1)):
    """Faces of an axis-aligned box, each face subdivided into ``cells`` quads (better depth sorting).

    Returns a list of ``(vertices (4, 3), outward normal (3,), colour)``.
    """
    centre = np.asarray(centre, dtype=float)
    half = np.asarray(half, dtype=float)
    faces = []
    for axis in range(3):
        a, b = [k for k in range(3) if k != axis]
        for sign in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            ua = np.linspace(-1, 1, cells[0] + 1)
            ub = np.linspace(-1, 1, cells[1] + 1)
            for i in range(cells[0]):
                for j in range(cells[1]):
                    quad = np.zeros((4, 3))
                    quad[:, axis] = sign
                    quad[:, a] = [ua[i], ua[i + 1], ua[i + 1], ua[i]]
                    quad[:, b] = [ub[j], ub[j], ub[j + 1], ub[j + 1]]
                    faces.append((centre + quad * half, normal, colour))
    return faces


def _satellite_model():
    """The satellite's faces in body coordinates: a gold box body, two blue solar panels on booms along
    ±y, and a white antenna dish on a mast on the +z face (which makes the attitude readable).

    Returns
    -------
    verts : ndarray of shape (F, 4, 3) ; normals : ndarray of shape (F, 3) ; colours : ndarray (F, 3)
    two_sided : ndarray of bool, shape (F,)
    """
    gold, grey, blue, white = (0.86, 0.66, 0.18), (0.6, 0.6, 0.62), (0.16, 0.27, 0.62), (0.93, 0.93, 0.9)
    faces = _box_faces((0, 0, 0), (0.32, 0.32, 0.45), gold, cells=(2, 2))
    for sign in (-1.0, 1.0):
        faces += _box_faces((0, sign * 0.45, 0), (0.03, 0.13, 0.03), grey)
        faces += _box_faces((0, sign * 0.98, 0), (0.26, 0.40, 0.015), blue, cells=(1, 3))
    faces += _box_faces((0, 0, 0.55), (0.025, 0.025, 0.10), grey)
    two_sided = [False] * len(faces)
    # dish: a shallow cone of triangles (as degenerate quads) opening towards +z
    k = 16
    ang = np.linspace(0, 2 * np.pi, k + 1)
    rim = np.stack([0.26 * np.cos(ang), 0.26 * np.sin(ang), np.full_like(ang, 0.74)], axis=-1)
    apex = np.array([0.0, 0.0, 0.64])
    for i in range(k):
        tri = np.stack([apex, rim[i], rim[i + 1], rim[i + 1]])
        normal = np.cross(rim[i] - apex, rim[i + 1] - apex)
        faces.append((tri, normal / np.linalg.norm(normal), white))
        two_sided.append(True)
    verts = np.stack([f[0] for f in faces])
    normals = np.stack([f[1] for f in faces])
    colours = np.array([f[2] for f in faces], dtype=float)
    return verts, normals, colours, np.array(two_sided)


def _render_rigid_body(model, rotation, view, light) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
    """Project the rotated model: visible faces sorted far to near, with Lambert shading.

    Returns the screen polygons (list of ``(4, 2)`` arrays), their RGB face colours and edge colours.
    """
    verts, normals, colours, two_sided = model
    world = verts @ rotation.T @ view.T  # camera coordinates
    nrm = normals @ rotation.T @ view.T
    facing = nrm[:, 2]
    keep = two_sided | (facing > 1e-9)
    nrm = np.where((two_sided & (facing < 0))[:, None], -nrm, nrm)
    depth = world[..., 2].mean(axis=1)
    order = [i for i in np.argsort(depth) if keep[i]]
    shade = 0.35 + 0.65 * np.clip(nrm @ light, 0.0, None)
    rgb = np.clip(colours * shade[:, None], 0.0, 1.0)
    edge = rgb * np.where(two_sided, 0.8, 0.45)[:, None]
    return [world[i, :, :2] for i in order], rgb[order], edge[order]


def figure_so3() -> Figure:
    """Seed Fig. 5: a satellite's attitude along the C1 Bézier curve on SO(3) through 5 data rotations.

    Top: the satellite drawn at 17 equally spaced times ``t = 0, 0.25, ..., 4`` in two rows (reading order);
    the five data attitudes (``t = 0, 1, 2, 3, 4``) are boxed in red. Bottom: the angular speed
    ``|omega(t)| = |beta'(t)|`` (rad per unit time), continuous at the knots.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the pose sequence and the speed plot.
    """
    curve = example_so3()
    per_unit = 4
    ts = np.linspace(curve.times[0], curve.times[-1], per_unit * (len(curve.times) - 1) + 1)
    rotations = curve.evaluate(ts)
    model = _satellite_model()
    view = _camera((1.0, 0.55, 0.45))
    light = np.array([-0.35, 0.55, 0.76])
    light /= np.linalg.norm(light)

    n_cols = 9
    n_rows = (len(ts) + n_cols - 1) // n_cols
    cell, row_gap = 3.2, 1.12  # cell side (model units), row pitch / cell side
    fig = _new_figure(11.0, 6.4)
    ax, ax_speed = fig.subplots(2, 1, height_ratios=[1.45, 1])
    polys, colours, edges = [], [], []
    for k, (t, rot) in enumerate(zip(ts, rotations)):
        row, col = divmod(k, n_cols)
        centre = np.array([col * cell, -row * cell * row_gap])
        is_data = bool(np.any(np.isclose(t, curve.times)))
        if is_data:
            ax.add_patch(
                FancyBboxPatch(
                    (centre[0] - 0.47 * cell, centre[1] - 0.47 * cell),
                    0.94 * cell,
                    0.94 * cell,
                    boxstyle="round,pad=0,rounding_size=0.25",
                    fc="#fdeaea",
                    ec=DATA_COLOUR,
                    lw=1.3,
                    zorder=0,
                )
            )
        p, c, e = _render_rigid_body(model, rot, view, light)
        polys += [q + centre for q in p]
        colours.append(c)
        edges.append(e)
        i = int(np.argmin(np.abs(curve.times - t)))
        label = f"$p_{i}$  ($t={t:g}$)" if is_data else f"$t={t:g}$"
        ax.text(
            centre[0],
            centre[1] - 0.56 * cell,
            label,
            ha="center",
            va="center",
            fontsize=8,
            color=DATA_COLOUR if is_data else "0.3",
        )
    ax.add_collection(
        PolyCollection(
            polys, facecolors=np.concatenate(colours), edgecolors=np.concatenate(edges), linewidths=0.3, zorder=2
        )
    )
    ax.set_xlim(-0.5 * cell, (n_cols - 0.5) * cell)
    ax.set_ylim(-((n_rows - 1) * row_gap + 0.65) * cell, 0.5 * cell)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(
        "Satellite attitude along the C$^1$ Bézier curve on SO(3) at equally spaced times "
        "(data rotations boxed in red)",
        fontsize=10,
    )

    _draw_speed(ax_speed, curve, r"angular speed $\|\dot\beta(t)\|$ (rad / unit time)")
    ax_speed.set_title("Angular speed along the interpolation curve (continuous at the knots)", fontsize=10)
    return fig


# ---------------------------------------------------------------------------------------------- Figs. 6, 7: shapes
#: keyframes of Fig. 6 and Fig. 7 (names in :data:`shapes_core.sample_shapes.SAMPLE_SHAPES`)
KEYFRAME_SHAPES = ("rabbit", "turtle", "bottle", "heart")
TISSUE_SHAPES = tuple(f"blob-{i}" for i in range(1, 7))
#: samples per curve of the shape-space figures
SHAPE_SAMPLES = 200


def example_shapes(names: Sequence[str] = KEYFRAME_SHAPES, n_samples: int = SHAPE_SAMPLES) -> PiecewiseBezier:
    """The C1 fit of Figs. 6 and 7 in the elastic shape space, through sample outlines at times 0, 1, ...

    The outlines are aligned along the chain first (each to the previous one: rotation, starting point and
    elastic reparametrisation, :func:`~shapes_core.shape_space.align_chain`), as the seed does before applying
    the method; the fit is then :func:`~shapes_core.bezier.fit_c1` on :class:`~shapes_core.shape_space.ShapeSpace`.

    Parameters
    ----------
    names : sequence of str
        Sample shape names (default the Fig. 6 keyframes; :data:`TISSUE_SHAPES` for Fig. 7).
    n_samples : int
        Samples per curve.

    Returns
    -------
    PiecewiseBezier
        On ``ShapeSpace(n_samples)``; ``curve.manifold.to_curve(curve.evaluate(ts))`` gives the outlines.
    """
    from .sample_shapes import SAMPLE_SHAPES
    from .shape_space import ShapeSpace, align_chain

    space = ShapeSpace(n_samples=n_samples, elastic=True)
    chain = align_chain([SAMPLE_SHAPES[name]() for name in names], n_samples=n_samples, elastic=True)
    return fit_c1(space, chain.q)


def shape_speed(curve: PiecewiseBezier, per_segment: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Speed of a shape-space curve, ``dist(beta(t), beta(t + dt)) / dt`` (design note, section 6).

    Parameters
    ----------
    curve : PiecewiseBezier
        A curve on a :class:`~shapes_core.shape_space.ShapeSpace`.
    per_segment : int
        Steps per segment; the knots are step ends, so no difference straddles a knot.

    Returns
    -------
    t_mid : ndarray of shape (n * per_segment,)
        Midpoints of the steps.
    speed : ndarray of shape (n * per_segment,)
    """
    ts = sample_times(curve.times, per_segment)
    q = curve.evaluate(ts)
    d = curve.manifold.dist(q[:-1], q[1:])
    return 0.5 * (ts[1:] + ts[:-1]), d / np.diff(ts)


def _figure_shapes(curve: PiecewiseBezier, names, per_interval: int, title: str) -> Figure:
    """A row of shapes along the curve (data black, in-between red) above the curve's speed, same time axis."""
    space = cast("ShapeSpace", curve.manifold)  # the curve of example_shapes
    times = curve.times
    n_int = len(times) - 1
    ts = sample_times(times, per_interval + 1)
    outlines = space.to_curve(curve.evaluate(ts))
    slot = (times[-1] - times[0]) / (n_int * (per_interval + 1))  # time between drawn shapes
    extent = np.max(np.ptp(outlines, axis=1))
    scale = 0.85 * slot / extent
    n = len(ts)
    fig = _new_figure(max(8.0, 0.82 * n + 1.2), 4.3)
    ax, ax_speed = fig.subplots(2, 1, height_ratios=[1.0, 2.0])
    for t, xy in zip(ts, outlines):
        is_data = bool(np.any(np.isclose(t, times)))
        xy = (xy - 0.5 * (xy.max(axis=0) + xy.min(axis=0))) * scale + np.array([t, 0.0])
        ax.fill(
            xy[:, 0],
            xy[:, 1],
            fc="0.85" if is_data else "#fbe1e1",
            ec="k" if is_data else DATA_COLOUR,
            lw=1.5 if is_data else 1.1,
            zorder=3 if is_data else 2,
        )
    ax.set_xlim(times[0] - 0.5 * slot, times[-1] + 0.5 * slot)
    ax.set_ylim(-0.52 * slot, 0.52 * slot)
    ax.set_aspect("equal", adjustable="box")  # the row is wider than tall: it keeps the speed plot's width
    ax.set_yticks([])
    ax.set_xticks(times, [f"{name}\n$t={t:g}$" for name, t in zip(names, times)], fontsize=8)
    ax.tick_params(axis="x", length=0)
    for side in ("left", "right", "top"):
        ax.spines[side].set_visible(False)
    fig.suptitle(title + "\n(data shapes in black, shapes along the path in red, at equally spaced times)", fontsize=10)

    t_mid, speed = shape_speed(curve)
    ax_speed.plot(
        t_mid, speed, color=CURVE_COLOUR, lw=2, marker=".", ms=3, label=r"speed $d(\beta(t), \beta(t+\delta))/\delta$"
    )
    for t in times:
        ax_speed.axvline(t, color=KNOT_COLOUR, lw=0.8, ls="--", zorder=0)
    ax_speed.set_xlim(ax.get_xlim())
    ax_speed.set_ylim(0, 1.15 * speed.max())
    ax_speed.set_xticks(times)
    ax_speed.set_xlabel("$t$")
    ax_speed.set_ylabel("speed in shape space")
    ax_speed.grid(alpha=0.25)
    ax_speed.legend(loc="lower right", fontsize=8, framealpha=0.9)
    ax_speed.set_title("Speed of the path in the elastic shape space (continuous at the knots)", fontsize=10)
    return fig


def figure_shapes_keyframes() -> Figure:
    """Seed Fig. 6: C1 interpolation in shape space through a rabbit, a turtle, a bottle and a heart.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the data shapes (black) and three in-between shapes per interval (red) along a time axis,
        each outline in normalised pose (aligned along the chain); below, the speed of the path.
    """
    return _figure_shapes(
        example_shapes(KEYFRAME_SHAPES),
        KEYFRAME_SHAPES,
        3,
        "C$^1$ piecewise-Bézier path in the elastic shape space: rabbit, turtle, bottle, heart",
    )


def figure_shapes_tissue() -> Figure:
    """Seed Fig. 7: C1 interpolation in shape space through six observations of a tissue-like blob.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: the observed shapes (black) and two in-between shapes per interval (red) along a time axis;
        below, the speed of the path.
    """
    names = [f"obs. {i}" for i in range(1, len(TISSUE_SHAPES) + 1)]
    return _figure_shapes(
        example_shapes(TISSUE_SHAPES),
        names,
        2,
        "C$^1$ piecewise-Bézier path in the elastic shape space through observed tissues",
    )


# ---------------------------------------------------------------------------------------------- writing
def save_figure(fig: Figure, path: str | os.PathLike[str], dpi: int = DPI) -> pathlib.Path:
    """Save ``fig`` as a PNG at ``path`` atomically.

    The image is written to a temporary file in the same folder and moved over ``path`` with
    :func:`os.replace`, so ``path`` is either the complete new picture or untouched (a failing save leaves
    no file, and no temporary file, behind).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or os.PathLike
    dpi : int

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = pathlib.Path(path)
    with atomic_file(path) as tmp, open(tmp, "wb") as fh:
        fig.savefig(fh, format="png", dpi=dpi, facecolor="white")
    return path


#: figure name -> (file name, builder)
FIGURES: dict[str, tuple[str, Callable[[], Figure]]] = {
    "fig2": ("fig2_r2.png", figure_r2),
    "fig3": ("fig3_sphere_simple.png", lambda: figure_sphere(simple=True)),
    "fig4": ("fig4_sphere_complicated.png", lambda: figure_sphere(simple=False)),
    "fig5": ("fig5_so3_satellite.png", figure_so3),
    "fig6": ("fig6_shapes_keyframes.png", figure_shapes_keyframes),
    "fig7": ("fig7_shapes_tissue.png", figure_shapes_tissue),
}


def make_figures(
    out_dir: str | os.PathLike[str], which: Iterable[str] | None = None, progress: ProgressFn = None
) -> list[pathlib.Path]:
    """Write the seed paper's figures as PNG files.

    Parameters
    ----------
    out_dir : str or os.PathLike
        Folder for the PNGs (created if missing).
    which : iterable of str, optional
        Figure names among ``"fig2"`` .. ``"fig7"`` (see :data:`FIGURES`); default all, in order.
        Figs. 2-5 take well under a second each; the shape-space Figs. 6 and 7 a few seconds each.
    progress : callable, optional
        Called as ``progress(fraction)`` with 0.0 before the first figure and after each figure with the
        fraction done (1.0 at the end).

    Returns
    -------
    list of pathlib.Path
        The written files, in the order of ``which``.

    Raises
    ------
    InvalidInputError
        An unknown figure name.
    """
    names = list(FIGURES) if which is None else list(which)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise InvalidInputError(
            f"unknown figure name(s) {', '.join(map(repr, unknown))}; choose among {', '.join(FIGURES)}"
        )
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    if progress is not None:
        progress(0.0)
    for k, name in enumerate(names):
        filename, build = FIGURES[name]
        written.append(save_figure(build(), out / filename))
        if progress is not None:
            progress((k + 1) / len(names))
    return written
