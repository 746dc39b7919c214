"""Test shapes made with numpy: ellipses, star-like radial curves, random smooth blobs (not a test module)."""

import numpy as np


def radial(radius, n=2000, rot=0.0, start=0.0, scale=1.0, shift=(0.0, 0.0), warp=None):
    """Closed curve ``r(theta)`` sampled at ``n`` angles from ``start``; optionally warped angles.

    ``warp(s)`` maps [0, 2 pi) onto itself increasingly: the curve is then sampled non-uniformly
    (a reparametrisation of the same outline).
    """
    s = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    t = (warp(s) if warp is not None else s) + start
    r = radius(t)
    xy = np.stack([r * np.cos(t + rot), r * np.sin(t + rot)], axis=1)
    return scale * xy + np.asarray(shift, dtype=float)


def ellipse(a=2.0, b=1.0, n=2000, **kw):
    return radial(lambda t: a * b / np.sqrt((b * np.cos(t)) ** 2 + (a * np.sin(t)) ** 2), n=n, **kw)


def star(k=3, amp=0.3, n=2000, **kw):
    return radial(lambda t: 1.0 + amp * np.cos(k * t), n=n, **kw)


def blob(seed, n=2000, n_modes=4, amp=0.15, **kw):
    """Random smooth star-shaped blob: r = 1 + sum of a few random Fourier modes (always positive)."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=n_modes) * amp / np.arange(1, n_modes + 1)
    b = rng.normal(size=n_modes) * amp / np.arange(1, n_modes + 1)
    k = np.arange(1, n_modes + 1)

    def radius(t):
        t = np.asarray(t)[..., None]
        return 1.0 + np.clip(np.sum(a * np.cos(k * t) + b * np.sin(k * t), axis=-1), -0.6, 0.6)

    return radial(radius, n=n, **kw)


def smooth_warp(s, eps=0.25):
    """An increasing map of [0, 2 pi) onto itself (a smooth reparametrisation)."""
    return s + eps * np.sin(s)
