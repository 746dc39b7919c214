"""Procedural silhouettes with thin parts, like the MPEG-7 animals, for the matching-quality tests.

Every function returns a binary image: a ``uint8`` array of shape ``(H, W)`` with the object **255 (white) on a
0 (black) background**, as in MPEG-7's silhouettes. They are drawn with OpenCV (filled polygons and ellipses,
no antialiasing), deterministically from their parameters (no randomness), at 200-500 pixels a side.
:func:`shapes_core.contours.extract_contour` traces them directly (it takes arrays and finds the polarity
from the border).

The thin parts are genuinely thin relative to the perimeter: a horse's legs are 6.5 pixels wide below the knee
(15 at the top of a hind leg) and about 80 long, its tail strands 4-9 pixels, on an outline of about 1,650
pixels; a deer's antlers are 3-4 pixels thick on 1,760. 200 uniform samples (one every 8-9 pixels) do not
resolve them. Parts do not touch each other except where they are joined on purpose (legs to the body,
antlers to the head, the cup's handle to the cup); the standing horse (pose 0) has two deliberately narrow
gaps, 2-4 pixels, as real silhouettes do: between its front legs at the hooves and between its tail and a
hind leg.

Shapes: :func:`horse` (``pose`` = gallop phase, ``facing``), :func:`deer`, :func:`camel`, :func:`elephant`,
:func:`bird` (a small image, 240 x 200), :func:`fish`, :func:`bat` (wings spread, 480 x 300, larger than
the bird), :func:`cup` (handle loop), :func:`octopus` (8 wavy tentacles). :data:`HORSE_POSES` are the poses of
four clearly different horses; :func:`four_horses` draws them. :data:`SHAPES` maps names to the functions.

Run ``python tests/hard_shapes.py [out.png]`` to write a contact sheet of all of them.

Also here, for the tests that compare outlines with these images: :func:`fill_outline` (the pixels whose
centres lie inside an outline) and :func:`letter_p_image` (an image file of a shape with no axis of symmetry).
"""

from __future__ import annotations

import cv2
import numpy as np

__all__ = [
    "HORSE_POSES",
    "SHAPES",
    "apple",
    "bat",
    "bird",
    "bottle",
    "camel",
    "car",
    "contact_sheet",
    "cup",
    "deer",
    "duck",
    "elephant",
    "fill_outline",
    "fish",
    "four_horses",
    "heart",
    "horse",
    "letter",
    "letter_p_image",
    "mask",
    "octopus",
    "photo",
]

FG = 255
#: gallop phases of four clearly different horses (see :func:`horse`)
HORSE_POSES = (0.0, 0.25, 0.5, 0.75)


# ------------------------------------------------------------------ drawing helpers
def _canvas(w, h):
    return np.zeros((h, w), np.uint8)


def _pts(p):
    return np.round(np.asarray(p, dtype=float)).astype(np.int32)


def _poly(img, pts):
    cv2.fillPoly(img, [_pts(pts)], FG, cv2.LINE_8)


def _ellipse(img, centre, axes, angle=0.0):
    cv2.ellipse(
        img,
        tuple(int(round(c)) for c in centre),
        tuple(int(round(a)) for a in axes),
        float(angle),
        0.0,
        360.0,
        FG,
        -1,
        cv2.LINE_8,
    )


def _disc(img, centre, r):
    cv2.circle(img, tuple(int(round(c)) for c in centre), int(round(r)), FG, -1, cv2.LINE_8)


def _smooth_path(ctrl, n=48):
    """A smooth centreline through control points (Catmull-Rom), ``n`` points."""
    c = np.asarray(ctrl, dtype=float)
    if len(c) == 2:
        return c[0] + np.linspace(0, 1, n)[:, None] * (c[1] - c[0])
    p = np.vstack([2 * c[0] - c[1], c, 2 * c[-1] - c[-2]])
    out = []
    seg = len(c) - 1
    for i in range(seg):
        p0, p1, p2, p3 = p[i], p[i + 1], p[i + 2], p[i + 3]
        for t in np.linspace(0, 1, max(2, n // seg), endpoint=i == seg - 1):
            out.append(
                0.5
                * (
                    (2 * p1)
                    + (-p0 + p2) * t
                    + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2
                    + (-p0 + 3 * p1 - 3 * p2 + p3) * t**3
                )
            )
    return np.array(out)


def _limb(img, ctrl, w0, w1=None, round_tip=True, smooth=True):
    """A limb of width ``w0`` at its start tapering to ``w1`` at its end, along a (smoothed) centreline."""
    w1 = w0 if w1 is None else w1
    c = _smooth_path(ctrl) if smooth else np.asarray(ctrl, dtype=float)
    d = np.gradient(c, axis=0)
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)
    nrm = np.stack([-d[:, 1], d[:, 0]], axis=1)
    half = 0.5 * np.linspace(w0, w1, len(c))[:, None]
    _poly(img, np.vstack([c + half * nrm, (c - half * nrm)[::-1]]))
    _disc(img, c[0], 0.5 * w0)
    if round_tip:
        _disc(img, c[-1], 0.5 * w1)


def _polar(origin, length, angle_deg):
    """The point ``length`` from ``origin`` in direction ``angle_deg`` (0 = straight down, positive = forward, +x)."""
    a = np.radians(angle_deg)
    return np.asarray(origin, dtype=float) + length * np.array([np.sin(a), np.cos(a)])


def _leg(img, root, upper, lower, hip, bend, w_top, w_low, hoof=None, hock=False):
    """A two-segment leg from ``root``: thigh at ``hip`` degrees, lower leg ``bend`` degrees further back
    (``hock``: bent forward, as a hind leg's hock is)."""
    knee = _polar(root, upper, hip)
    foot = _polar(knee, lower, hip + (bend if hock else -bend))
    _limb(img, [root, knee], w_top, w_low, smooth=False)
    _limb(img, [knee, foot], w_low, w_low, smooth=False)
    if hoof is not None:
        _disc(img, foot, hoof)
    return foot


def _fill_pinholes(img, largest=16):
    """Fill background specks enclosed by the object (rasterisation pinholes where parts join)."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats((img == 0).astype(np.uint8), connectivity=4)
    for i in range(1, n):
        if stats[i, cv2.CC_STAT_AREA] <= largest:
            img[labels == i] = FG
    return img


def _finish(img, facing="right"):
    if facing not in ("left", "right"):
        raise ValueError(f"facing must be 'left' or 'right', got {facing!r}")
    img = _fill_pinholes(img)
    return np.ascontiguousarray(img[:, ::-1]) if facing == "left" else img


def _gait(pose):
    """Leg angles (hip, bend) for the four legs at gallop phase ``pose``: front near/far, back near/far.

    Within a pair the leg whose root is further forward always swings at least as far forward, so the two
    legs of a pair diverge and never cross.
    """
    ph = 2 * np.pi * float(pose)
    front = 28.0 * np.sin(ph)  # + forward
    back = -26.0 * np.sin(ph + 0.9)
    spread = 9.0 + 7.0 * np.cos(ph)
    fbend = 10.0 + 45.0 * max(0.0, np.cos(ph + 0.5))
    bbend = 8.0 + 28.0 * max(0.0, -np.cos(ph + 0.4))
    return (
        (front + spread, fbend),
        (front - spread, fbend * 0.7),
        (back + spread * 0.8, bbend),
        (back - spread * 0.8, bbend * 0.8),
    )


# ------------------------------------------------------------------ quadrupeds
#: canonical horse poses at gallop phases 0, 0.25, 0.5, 0.75 (interpolated linearly, cyclically, in between):
#: body pitch (degrees, negative = nose up), the legs' (hip, bend) in degrees -- front-root then back-root leg of
#: the fore pair, the same for the hind pair -- and the head and tail swings
_HORSE_KEYS = np.array(
    [
        # pitch, fore1 hip, bend, fore2 hip, bend, hind1 hip, bend, hind2 hip, bend, head, tail
        [0.0, -2.0, 2.0, 6.0, 3.0, 2.0, 14.0, -10.0, 14.0, 0.0, -16.0],  # standing (narrow gaps)
        [-4.0, 62.0, 14.0, 40.0, 40.0, -30.0, 10.0, -54.0, 6.0, -14.0, -78.0],  # stretched out, in flight
        [4.0, 20.0, 70.0, 0.0, 40.0, 18.0, 12.0, 4.0, 16.0, 10.0, -40.0],  # gathered, legs under the body
        [-28.0, 76.0, 100.0, 22.0, 66.0, 24.0, 30.0, 4.0, 24.0, 14.0, -8.0],  # rearing
    ]
)


def _horse_params(pose):
    k = np.mod(float(pose), 1.0) * len(_HORSE_KEYS)
    i = int(np.floor(k)) % len(_HORSE_KEYS)
    f = k - np.floor(k)
    return (1 - f) * _HORSE_KEYS[i] + f * _HORSE_KEYS[(i + 1) % len(_HORSE_KEYS)]


def horse(pose=0.0, facing="right"):
    """A horse, 460 x 380: body, arched neck, head with two ears, a jagged mane, four legs 6-9 px wide and
    about 80 px long with hooves, and a tail of three strands 4-5 px thick.

    Parameters
    ----------
    pose : float
        Gait phase in [0, 1), cyclic: 0 standing, 0.25 stretched out in flight, 0.5 gathered with the legs
        under the body, 0.75 rearing (body pitched up 28 degrees), linearly interpolated in between
        (:data:`HORSE_POSES` are these four).
    facing : {"right", "left"}
        Which way the head points ("left" is the exact mirror image of "right").
    """
    img = _canvas(460, 380)
    pitch, f1, fb1, f2, fb2, h1, hb1, h2, hb2, head, tail = _horse_params(pose)
    pivot = np.array([130.0, 232.0])  # the hind hip: rearing turns about it
    c, s = np.cos(np.radians(pitch)), np.sin(np.radians(pitch))
    rot = np.array([[c, -s], [s, c]])

    def T(*pts):  # body frame -> image
        return [rot @ (np.asarray(p, float) - pivot) + pivot for p in pts]

    def ell(centre, axes, angle=0.0):
        _ellipse(img, T(centre)[0], axes, angle + pitch)

    ell((200, 222), (80, 34))  # barrel
    ell((138, 220), (40, 35), -8)  # rump
    ell((258, 224), (33, 37), 10)  # chest
    # head swing: turn the head about the poll
    poll = np.array([300.0, 154.0])
    hc, hs = np.cos(np.radians(head)), np.sin(np.radians(head))
    hrot = np.array([[hc, -hs], [hs, hc]])

    def HT(*pts):
        return T(*[hrot @ (np.asarray(p, float) - poll) + poll for p in pts])

    _limb(img, T((252, 222), (274, 190), (300, 154)), 46, 22)  # neck
    _limb(img, HT((300, 154), (326, 172), (348, 194)), 26, 15)  # head
    _poly(img, HT((290, 146), (294, 122), (302, 144)))  # ears
    _poly(img, HT((298, 148), (306, 126), (310, 150)))
    for k in range(5):  # mane tufts
        a = np.array([272 - 8 * k, 172 + 9 * k], float)
        _poly(img, T(a + (-2, -2), a + (-14, -10), a + (6, -6)))
    ft = T((268, 244), (246, 246))
    ht = T((152, 240), (128, 238))
    for root, (hip, bend), hock, top in (
        (ft[0], (f1, fb1), False, 11),
        (ft[1], (f2, fb2), False, 11),
        (ht[0], (h1, hb1), True, 15),
        (ht[1], (h2, hb2), True, 15),
    ):
        _leg(img, root, 40, 40, hip, bend, top, 6.5, hoof=4.5, hock=hock)
    # tail: three strands from the dock, fanning out from the direction `tail` (0 = hanging down, negative =
    # streaming back), each curving down a little
    dock = T((106, 206))[0]
    for ln, fan, w in ((78, -14, 7), (92, 0, 9), (74, 14, 7)):
        mid = _polar(dock, 0.5 * ln, tail + fan)
        _limb(img, [dock, mid, _polar(mid, 0.5 * ln, tail + fan + 14)], w, 4)
    return _finish(img, facing)


def four_horses(facing="right"):
    """The four horses of :data:`HORSE_POSES`."""
    return [horse(p, facing) for p in HORSE_POSES]


def deer(pose=0.15, facing="right"):
    """A deer, 400 x 340: a slim quadruped (legs 6-7 px wide, ~78 px long), upright neck, branching antlers
    3-4 px thick."""
    img = _canvas(400, 340)
    oy = 90
    _ellipse(img, (180, oy + 110), (74, 31))
    _ellipse(img, (126, oy + 106), (34, 31), -10)
    _ellipse(img, (236, oy + 110), (30, 33), 10)
    _limb(img, [(236, oy + 100), (252, oy + 66), (262, oy + 34)], 40, 22)  # neck
    _limb(img, [(262, oy + 30), (286, oy + 42), (306, oy + 56)], 22, 11)  # head
    _poly(img, [(252, oy + 28), (236, oy + 14), (256, oy + 20)])  # ear
    (fa, fb), (fa2, fb2), (ba, bb), (ba2, bb2) = _gait(pose)
    _leg(img, (250, oy + 130), 40, 40, fa * 0.6, fb * 0.6, 9, 6, hoof=3.5)
    _leg(img, (228, oy + 132), 40, 40, fa2 * 0.6, fb2 * 0.6, 9, 6, hoof=3.5)
    _leg(img, (142, oy + 128), 42, 40, ba * 0.6, bb * 0.6, 12, 6, hoof=3.5, hock=True)
    _leg(img, (116, oy + 126), 42, 40, ba2 * 0.6, bb2 * 0.6, 12, 6, hoof=3.5, hock=True)
    _limb(img, [(94, oy + 94), (82, oy + 86), (76, oy + 76)], 9, 5)  # short tail up
    # antlers: two beams from the crown, each with three tines, 4 px then 3 px thick
    for base, lean, s in (((262, oy + 22), -1.0, 1.0), ((274, oy + 24), 1.0, 0.85)):
        bx, by = base
        beam = [
            (bx, by),
            (bx + 10 * lean - 6, by - 30 * s),
            (bx + 26 * lean - 4, by - 58 * s),
            (bx + 46 * lean, by - 84 * s),
        ]
        _limb(img, beam, 4, 3)
        path = _smooth_path(beam)
        for frac, ang, ln in ((0.22, 75, 20), (0.5, 45, 26), (0.75, 15, 22)):
            p = path[int(frac * (len(path) - 1))]
            a = np.radians(-90 + lean * ang)  # up, fanning out to the lean's side
            tip = p + ln * s * np.array([np.cos(a), np.sin(a)])
            _limb(img, [p, 0.5 * (p + tip) + np.array([lean * 3.0, 0.0]), tip], 3, 3)
    return _finish(img, facing)


def camel(facing="right"):
    """A camel, 420 x 380: two humps, a long neck dropping forward then rising to the head, long thin legs."""
    img = _canvas(420, 380)
    _ellipse(img, (190, 190), (80, 38))
    _ellipse(img, (160, 155), (30, 32))  # hump 1
    _ellipse(img, (224, 158), (28, 28))  # hump 2
    _ellipse(img, (130, 190), (34, 34))
    _limb(img, [(258, 185), (290, 200), (312, 170), (320, 118)], 36, 18)  # neck
    _limb(img, [(318, 112), (344, 116), (362, 126)], 22, 13)  # head
    _poly(img, [(312, 106), (314, 92), (322, 104)])
    _leg(img, (250, 212), 44, 46, 6, 8, 12, 8, hoof=6)
    _leg(img, (226, 214), 44, 46, -6, 4, 12, 8, hoof=6)
    _leg(img, (146, 212), 46, 46, 8, 10, 14, 8, hoof=6, hock=True)
    _leg(img, (118, 210), 46, 46, -8, 8, 14, 8, hoof=6, hock=True)
    _limb(img, [(98, 182), (86, 200), (84, 232)], 7, 4)  # tail
    return _finish(img, facing)


def elephant(facing="right"):
    """An elephant, 460 x 360: big body, thick legs, a big ear, a long curled trunk, a tusk and a thin tail."""
    img = _canvas(460, 360)
    _ellipse(img, (200, 160), (110, 72))
    _ellipse(img, (312, 132), (48, 50))  # head
    _ellipse(img, (280, 118), (40, 62), 12)  # big ear, standing out above the neck
    _limb(img, [(345, 150), (366, 196), (368, 250), (382, 284), (398, 280)], 28, 9)  # trunk
    _limb(img, [(334, 168), (360, 194), (384, 194)], 8, 4)  # tusk
    for x, dx in ((118, -6), (150, 2), (250, -2), (282, 6)):
        _limb(img, [(x, 200), (x + dx, 300)], 34, 30, smooth=False)
        _ellipse(img, (x + dx, 304), (17, 8))
    _limb(img, [(100, 140), (80, 164), (74, 200)], 6, 4)  # thin tail
    _ellipse(img, (74, 204), (5, 8))
    return _finish(img, facing)


# ------------------------------------------------------------------ other animals and objects
def bird(facing="right"):
    """A small perched bird, 240 x 200: body, head, beak, tail, thin legs (3 px) with toes."""
    img = _canvas(240, 200)
    _ellipse(img, (110, 95), (50, 30), -20)
    _disc(img, (155, 62), 20)
    _poly(img, [(170, 56), (196, 64), (170, 70)])  # beak
    _poly(img, [(70, 108), (28, 140), (36, 148), (80, 120)])  # tail
    for x in (98, 126):
        _limb(img, [(x, 118), (x - 2, 162)], 3, 3, smooth=False)
        for ang in (-60, 0, 60):
            tip = _polar((x - 2, 162), 8, ang + 90)
            _limb(img, [(x - 2, 162), tip], 3, 3, smooth=False)
    return _finish(img, facing)


def fish(facing="right"):
    """A fish, 320 x 200: body, forked tail, dorsal and pectoral fins."""
    img = _canvas(320, 200)
    _ellipse(img, (170, 100), (95, 40))
    _poly(img, [(82, 100), (34, 52), (46, 98), (30, 150)])  # forked tail
    _poly(img, [(140, 66), (176, 28), (206, 66)])  # dorsal fin
    _poly(img, [(150, 130), (130, 168), (176, 134)])  # pelvic fin
    _poly(img, [(200, 110), (184, 138), (214, 112)])  # pectoral fin
    return _finish(img, facing)


def bat(facing="right"):
    """A bat with wings spread, 480 x 300 (a larger image than the bird's): scalloped wings, ears, feet."""
    img = _canvas(480, 300)
    cx = 240
    _ellipse(img, (cx, 150), (24, 50))  # body
    _disc(img, (cx, 96), 20)  # head
    _poly(img, [(cx - 16, 86), (cx - 22, 56), (cx - 4, 80)])  # ears
    _poly(img, [(cx + 16, 86), (cx + 22, 56), (cx + 4, 80)])
    for side in (-1, 1):
        wrist = (cx + side * 120, 84)
        tips = [(cx + side * 226, 120), (cx + side * 200, 190), (cx + side * 140, 228), (cx + side * 60, 214)]
        _limb(img, [(cx + side * 14, 122), (cx + side * 70, 96), wrist], 9, 6)  # arm
        for tip in tips:  # fingers
            _limb(img, [wrist, tip], 5, 3, smooth=False)
        pts = [(cx + side * 18, 120), wrist]  # membrane, scalloped
        for a, b in zip(tips[:-1], tips[1:]):
            mid = 0.5 * (np.array(a) + np.array(b))
            pts += [a, mid + 0.22 * (np.array([cx, 130]) - mid)]
        pts += [tips[-1], (cx + side * 18, 178)]
        _poly(img, pts)
    for side in (-1, 1):
        _limb(img, [(cx + side * 10, 194), (cx + side * 16, 226)], 5, 3, smooth=False)
    return _finish(img, facing)


def cup(facing="right"):
    """A mug, 340 x 300: a slightly tapered body and a loop handle (its hole is not part of the outline)."""
    img = _canvas(340, 300)
    _poly(img, [(70, 50), (230, 50), (222, 260), (78, 260)])
    _ellipse(img, (150, 260), (72, 12))
    cv2.ellipse(img, (222, 150), (62, 64), 0.0, -90.0, 90.0, FG, 14, cv2.LINE_8)  # handle loop
    return _finish(img, facing)


def octopus():
    """An octopus, 360 x 340: a round head and eight wavy tentacles, 11 px at the root tapering to 4 px."""
    img = _canvas(360, 340)
    _ellipse(img, (180, 100), (86, 74))
    _ellipse(img, (180, 150), (72, 30))
    for k in range(8):
        x0 = 180 + (k - 3.5) * 19
        spread = (k - 3.5) * 9.0
        ys = np.linspace(160, 320, 9)
        xs = x0 + spread * (ys - 160) / 160 + 6.0 * np.sin((ys - 160) / 24.0 + k * 0.8)
        _limb(img, np.column_stack([xs, ys]), 11, 4)
    return _finish(img)


# ------------------------------------------------------------------ shapes of other classes (issue 20)
def heart():
    """A heart, 400 x 360: the classic parametric curve, two round lobes over a pointed tip."""
    img = _canvas(400, 360)
    t = np.linspace(0.0, 2.0 * np.pi, 400, endpoint=False)
    x = 16.0 * np.sin(t) ** 3
    y = 13.0 * np.cos(t) - 5.0 * np.cos(2 * t) - 2.0 * np.cos(3 * t) - np.cos(4 * t)
    _poly(img, np.column_stack([200.0 + 11.0 * x, 170.0 - 11.0 * y]))
    return _finish(img)


def apple(facing="right"):
    """An apple, 360 x 400: a round body wider at the top, with a dimple on top and a smaller one below, a thin
    stem (5 px wide, about 60 px long, curving right) and a leaf (26 px wide) on a short stalk off the stem.

    The stem is what balloons in today's cross-class morphs: it is thin on a large round outline.
    """
    img = _canvas(360, 400)
    phi = np.linspace(-np.pi, np.pi, 720, endpoint=False)  # 0 = straight up, clockwise on screen
    r = 140.0 * (
        1.0
        - 0.15 * np.exp(-((phi / 0.30) ** 2))  # the dimple round the stem
        - 0.05 * np.exp(-(((np.abs(phi) - np.pi) / 0.35) ** 2))  # the small dimple at the bottom
        + 0.04 * np.cos(2.0 * phi)  # wider across the shoulders than through the middle
    )
    centre = np.array([180.0, 245.0])
    _poly(img, centre + r[:, None] * np.column_stack([np.sin(phi), -np.cos(phi)]))
    top = centre + np.array([0.0, -140.0 * 0.86 + 8.0])  # inside the dimple: the stem grows out of the body
    _limb(img, [top, top + (2, -30), top + (12, -62)], 6, 4.5)  # stem
    stalk = top + (4, -40)
    tip = stalk + (78, -26)
    _limb(img, [stalk, stalk + (12, -4)], 4, 4, smooth=False)
    _leaf(img, stalk + (10, -3), tip, 26)
    return _finish(img, facing)


def _leaf(img, base, tip, width):
    """An almond-shaped leaf from ``base`` to ``tip``, ``width`` px across at its middle."""
    base, tip = np.asarray(base, float), np.asarray(tip, float)
    u = np.linspace(0.0, 1.0, 60)
    along = tip - base
    across = np.array([-along[1], along[0]]) / np.linalg.norm(along)
    half = 0.5 * width * np.sin(np.pi * u) ** 0.8
    mid = base + u[:, None] * along
    _poly(img, np.vstack([mid + half[:, None] * across, (mid - half[:, None] * across)[::-1]]))


def bottle(facing="right"):
    """A wine bottle, 240 x 480: a tall body (100 px wide), rounded shoulders, a long neck (28 px wide, 120 px
    long) and a lip."""
    img = _canvas(240, 480)
    cx = 120.0
    s = np.linspace(0.0, 1.0, 40)
    shoulder_y = 230.0 - 80.0 * s  # body top to neck bottom
    shoulder_half = 14.0 + 36.0 * np.cos(0.5 * np.pi * s) ** 1.5
    right = np.column_stack([cx + shoulder_half, shoulder_y])
    left = np.column_stack([cx - shoulder_half, shoulder_y])[::-1]
    _poly(
        img,
        np.vstack(
            [
                [(cx - 50, 440), (cx - 44, 452), (cx + 44, 452), (cx + 50, 440)],  # bottom, corners cut
                right,
                [(cx + 14, 42), (cx + 17, 42), (cx + 17, 28), (cx - 17, 28), (cx - 17, 42), (cx - 14, 42)],  # lip
                left,
            ]
        ),
    )
    return _finish(img, facing)


def duck(facing="right"):
    """A duck seen from the side, 400 x 300: a long body with a pointed, raised tail, a neck, a round head
    and a flat bill."""
    img = _canvas(400, 300)
    _ellipse(img, (185, 195), (110, 52), -4)  # body
    _poly(img, [(90, 160), (46, 128), (60, 170), (100, 214)])  # tail, pointing up and back
    _ellipse(img, (210, 178), (62, 26), -12)  # folded wing on the back
    _limb(img, [(262, 190), (282, 150), (292, 116)], 52, 40)  # neck
    _disc(img, (298, 98), 40)  # head
    _poly(img, [(330, 94), (372, 100), (382, 110), (372, 118), (330, 120)])  # bill
    return _finish(img, facing)


def car(facing="right"):
    """A car seen from the side, 480 x 260: a long body with a bonnet and a boot, a cabin with a sloping
    windscreen and rear window, and two wheels standing out below the body."""
    img = _canvas(480, 260)
    body = [(28, 160), (34, 128), (120, 116), (170, 66), (300, 62), (362, 114), (444, 124), (454, 150), (450, 182)]
    body += [(30, 182)]
    _poly(img, body)
    for x in (118, 366):
        _disc(img, (x, 186), 36)  # wheels: they stand out below the body's bottom
    return _finish(img, facing)


def letter(ch="S", font=cv2.FONT_HERSHEY_DUPLEX, thickness=30):
    """One glyph drawn by :func:`cv2.putText` in a thick Hershey font, about 300 px tall, on a canvas of
    200-500 px a side (only its outer outline matters: holes, as in "R", are filled by :func:`mask`).

    Parameters
    ----------
    ch : str
        The glyph (one character, default "S"); glyphs of several pieces ("i", "%") are drawn, but only their
        largest piece is what :func:`shapes_core.contours.extract_contour` traces.
    font : int
        A ``cv2.FONT_HERSHEY_*`` constant.
    thickness : int
        Stroke width in pixels.
    """
    scale = 9.0
    (w, h), base = cv2.getTextSize(ch, font, scale, thickness)
    margin = 30 + thickness // 2
    width = int(np.clip(w + 2 * margin, 200, 500))
    height = int(np.clip(h + base + 2 * margin, 200, 500))
    img = _canvas(width, height)
    origin = ((width - w) // 2, margin + h)
    cv2.putText(img, ch, origin, font, scale, FG, thickness, cv2.LINE_8)
    return _finish(img)


def photo(image, seed=0):
    """A synthetic colour *photo* of a silhouette: the object painted and shaded, on a cluttered background.

    The object (the image's white pixels) is painted yellow-orange with a texture of soft spots, shaded as
    a dome lit from the upper left, with a soft (antialiased) edge; the background is a blue-grey to brown
    gradient with blotches, low-contrast clutter (rectangles, discs, lines in background-like colours) all
    over and a few dark, high-contrast objects kept at least 12 px away from the object; sensor noise
    everywhere. :func:`shapes_core.contours.extract_contour` still recovers the object's outline (its colour
    distance to the border's median colour separates it; the dark clutter are separate, smaller pieces).

    Parameters
    ----------
    image : ndarray of shape (H, W), uint8
        A silhouette, white on black (one of :data:`SHAPES`).
    seed : int
        Seed of the clutter and the noise (deterministic for a given seed).

    Returns
    -------
    ndarray of shape (H, W, 3), uint8
        RGB.
    """
    obj = np.asarray(image) > 127
    h, w = obj.shape
    rng = np.random.default_rng(seed)
    picture = _cluttered_background(h, w, obj, rng)
    alpha = cv2.GaussianBlur(obj.astype(np.float64), (0, 0), 0.6)[..., None]
    out = (1.0 - alpha) * picture + alpha * _painted_object(obj, rng)
    out += 4.0 * rng.standard_normal(out.shape)
    return np.clip(np.round(out), 0, 255).astype(np.uint8)


def _cluttered_background(h, w, obj, rng):
    """Gradient, blotches, low-contrast clutter anywhere and dark clutter away from the object (float RGB)."""
    yy, xx = np.mgrid[0:h, 0:w] / max(h, w)
    ramp = np.clip(0.6 * xx + 0.4 * yy, 0.0, 1.0)[..., None]
    bg = (1.0 - ramp) * np.array([96.0, 110.0, 126.0]) + ramp * np.array([138.0, 124.0, 100.0])
    blotches = cv2.GaussianBlur(rng.standard_normal((h, w)), (0, 0), 10.0)
    bg += (10.0 / max(blotches.std(), 1e-9)) * blotches[..., None]
    faint = np.zeros((h, w, 3))
    for _ in range(24):
        colour = tuple(float(c) for c in rng.uniform(-30.0, 30.0, 3))
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        size = int(rng.integers(8, 40))
        kind = int(rng.integers(0, 3))
        if kind == 0:
            cv2.rectangle(faint, (x, y), (x + size, y + size // 2), colour, -1)
        elif kind == 1:
            cv2.circle(faint, (x, y), size // 2, colour, -1)
        else:
            cv2.line(faint, (x, y), (x + 3 * size, y + size), colour, 3)
    bg += faint
    dark = np.zeros((h, w), np.uint8)
    for _ in range(5):
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        if rng.random() < 0.5:
            cv2.circle(dark, (x, y), int(rng.integers(4, 10)), 255, -1)
        else:
            cv2.line(dark, (x, y), (x + int(rng.integers(-50, 50)), y + int(rng.integers(-50, 50))), 255, 2)
    away = cv2.distanceTransform((~obj).astype(np.uint8), cv2.DIST_L2, 5) > 12
    bg[(dark > 0) & away] = (34.0, 30.0, 40.0)
    return bg


def _painted_object(obj, rng):
    """The object painted yellow-orange with soft spots, shaded as a dome lit from the upper left (float RGB)."""
    h, w = obj.shape
    depth = cv2.distanceTransform(obj.astype(np.uint8), cv2.DIST_L2, 5)
    height = cv2.GaussianBlur(np.sqrt(np.minimum(depth, 40.0)), (0, 0), 2.0)
    gy, gx = np.gradient(height)
    normal = np.dstack([-gx, -gy, np.full_like(gx, 0.25)])
    normal /= np.linalg.norm(normal, axis=2, keepdims=True)
    light = np.array([-0.5, -0.6, 0.62]) / np.linalg.norm([-0.5, -0.6, 0.62])
    shade = 0.72 + 0.28 * np.clip(normal @ light, 0.0, 1.0)
    spots = cv2.GaussianBlur(rng.standard_normal((h, w)), (0, 0), 4.0)
    spots = np.clip(spots / max(spots.std(), 1e-9), -2.0, 2.0)[..., None]
    paint = np.array([236.0, 176.0, 58.0]) + spots * np.array([10.0, 14.0, 8.0])
    return paint * shade[..., None]


SHAPES = {
    "horse": horse,
    "deer": deer,
    "camel": camel,
    "elephant": elephant,
    "bird": bird,
    "fish": fish,
    "bat": bat,
    "cup": cup,
    "octopus": octopus,
    "heart": heart,
    "apple": apple,
    "bottle": bottle,
    "duck": duck,
    "car": car,
    "letter": letter,
}


def mask(img):
    """Boolean silhouette mask of one of these images, holes filled (what an outer outline can enclose).

    Only the cup has a hole (inside its handle); every other shape is one simply connected region.
    """
    from scipy import ndimage

    return ndimage.binary_fill_holes(np.asarray(img) > 127)


def fill_outline(xy, shape):
    """Boolean mask of shape ``(H, W)`` of the pixels whose centres lie inside the closed polygon ``xy`` (even-odd).

    ``xy`` in pixel coordinates (x right, y down, pixel centres at half-integers); an exact scanline fill.
    """
    h, w = shape
    p = np.asarray(xy, dtype=float)
    q = np.roll(p, -1, axis=0)
    lo, hi = np.minimum(p[:, 1], q[:, 1]), np.maximum(p[:, 1], q[:, 1])
    # rows whose centre r + 0.5 lies in [lo, hi): the half-open rule counts each vertex once
    r0 = np.clip(np.ceil(lo - 0.5), 0, h).astype(np.intp)
    r1 = np.clip(np.ceil(hi - 0.5), 0, h).astype(np.intp)
    n = np.maximum(r1 - r0, 0)
    edge = np.repeat(np.arange(len(p)), n)
    row = r0[edge] + (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n))
    t = (row + 0.5 - p[edge, 1]) / (q[edge, 1] - p[edge, 1])
    x = p[edge, 0] + t * (q[edge, 0] - p[edge, 0])
    order = np.lexsort((x, row))
    row, x = row[order], x[order]
    start = np.clip(np.ceil(x[0::2] - 0.5), 0, w).astype(np.intp)  # spans [x_in, x_out) of each row
    stop = np.clip(np.ceil(x[1::2] - 0.5), 0, w).astype(np.intp)
    diff = np.zeros((h, w + 1), np.int32)
    np.add.at(diff, (row[0::2], start), 1)
    np.add.at(diff, (row[0::2], stop), -1)
    return np.cumsum(diff[:, :w], axis=1) > 0


def letter_p_image(path, flip=False, offset=(0, 0), size=(240, 200)):
    """Write a black "P" (no hole: a stem with a bowl on the upper right) on white to ``path`` and return ``path``.

    It has no axis of symmetry, so its mirror image (``flip=True``) faces the other way.
    """
    from PIL import Image, ImageDraw

    im = Image.new("L", size, 255)
    draw = ImageDraw.Draw(im)
    ox, oy = 40 + offset[0], 30 + offset[1]
    draw.rectangle([ox, oy, ox + 30, oy + 140], fill=0)
    draw.ellipse([ox, oy, ox + 90, oy + 75], fill=0)
    if flip:
        im = im.transpose(Image.Transpose.FLIP_LEFT_RIGHT)
    im.save(path)
    return path


#: the glyphs and the photographed silhouettes the contact sheet shows besides :data:`SHAPES`
SHEET_LETTERS = ("S", "G", "R", "e")
SHEET_PHOTOS = ("duck", "car", "cup")


def contact_sheet(path, tile=240):
    """Write every shape (the four horses, a horse facing left, some letters, and photos with the outline that
    :func:`shapes_core.contours.extract_contour` recovers from them, in magenta) to a PNG contact sheet."""
    images = [(f"horse {p}", horse(p)) for p in HORSE_POSES] + [("horse left", horse(0.0, "left"))]
    images += [(name, f()) for name, f in SHAPES.items() if name not in ("horse", "letter")]
    images += [(f"letter {ch}", letter(ch)) for ch in SHEET_LETTERS]
    images += [(f"photo {name}", _photo_with_outline(SHAPES[name]())) for name in SHEET_PHOTOS]
    tiles = []
    for name, im in images:
        h, w = im.shape[:2]
        colour = cv2.cvtColor(im, cv2.COLOR_GRAY2BGR) if im.ndim == 2 else im[..., ::-1]
        s = (tile - 20) / max(w, h)
        small = cv2.resize(colour, (max(1, int(w * s)), max(1, int(h * s))), interpolation=cv2.INTER_AREA)
        t = np.full((tile, tile, 3), 60, np.uint8)
        t[20 : 20 + small.shape[0], : small.shape[1]] = small
        cv2.putText(t, f"{name} {w}x{h}", (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (200, 200, 200), 1, cv2.LINE_AA)
        tiles.append(t)
    cols = 6
    while len(tiles) % cols:
        tiles.append(np.full((tile, tile, 3), 60, np.uint8))
    rows = [np.hstack(tiles[i : i + cols]) for i in range(0, len(tiles), cols)]
    cv2.imwrite(str(path), np.vstack(rows))


def _photo_with_outline(silhouette):
    """:func:`photo` of ``silhouette`` (RGB) with the outline that ``extract_contour`` finds in it, in magenta."""
    from shapes_core.contours import extract_contour

    picture = photo(silhouette)
    xy = extract_contour(picture)
    out = np.ascontiguousarray(picture)
    cv2.polylines(out, [np.round(xy - 0.5).astype(np.int32)], True, (255, 0, 255), 1, cv2.LINE_AA)
    return out


if __name__ == "__main__":  # pragma: no cover - a preview by hand
    import sys

    contact_sheet(sys.argv[1] if len(sys.argv) > 1 else "hard_shapes.png")
