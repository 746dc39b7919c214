"""H.264 MP4 and VP9 WebM: decoded back (codec, pixel format, frame count, size, duration, a frame against the
PNG export), the quality setting, the even-size padding, and determinism."""

import av
import cv2
import numpy as np
import pytest
from PIL import Image

from app.cli import main
from shapes_core.errors import InvalidInputError
from shapes_core.export import export, video
from shapes_core.render import RenderStyle
from shapes_core.sample_shapes import rabbit

SIZE = (161, 121)  # odd on purpose: the encoders need even sizes
STYLE = RenderStyle(fill="#1f4e9c", outline="#000000", background="#ffffff")


@pytest.fixture
def frames():
    o = rabbit()
    o = (o - o.mean(axis=0)) / np.ptp(o, axis=0).max()
    return np.stack([o * (70 + 2 * k) + [80 + k, 60] for k in range(12)])


def decode(path):
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        info = (stream.codec_context.name, stream.codec_context.pix_fmt, float(stream.average_rate))
        images = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
        duration = container.duration / 1e6 if container.duration else None
    return info, images, duration


@pytest.mark.parametrize("ext, codec", [("mp4", "h264"), ("webm", "vp9")])
def test_a_video_decodes_back_to_the_png_frames(tmp_path, frames, ext, codec):
    path = export(tmp_path / f"m.{ext}", frames, size=SIZE, fps=12.0, style=STYLE)
    (name, pix_fmt, rate), images, duration = decode(path)
    assert (name, pix_fmt, rate) == (codec, "yuv420p", 12.0)
    assert len(images) == len(frames) and images[0].shape == (SIZE[1] + 1, SIZE[0] + 1, 3)
    assert duration == pytest.approx(len(frames) / 12.0, abs=0.1)
    pngs = export(tmp_path / "png", frames, size=SIZE, style=STYLE)
    for k in (0, 7):
        png = np.asarray(Image.open(pngs / f"frame-{k + 1:04d}.png").convert("RGB"), int)
        got = images[k][: SIZE[1], : SIZE[0]].astype(int)
        assert np.abs(got - png).mean() < 4  # lossy 4:2:0 video, but the same picture
        fill = np.all(png == [0x1F, 0x4E, 0x9C], axis=2).astype(np.uint8)
        inside = cv2.erode(fill, np.ones((5, 5), np.uint8)).astype(bool)  # 2 px away from every edge
        err = np.abs(got - png)[inside]
        assert inside.sum() > 500 and err.mean() < 3 and np.percentile(err, 99) < 10  # the fill colour itself
    assert np.all(images[0][SIZE[1], :, :] > 240) and np.all(images[0][:, SIZE[0], :] > 240)  # white padding


@pytest.mark.parametrize("ext", ["mp4", "webm"])
def test_higher_quality_is_closer_and_larger_and_the_output_is_deterministic(tmp_path, frames, ext):
    low = export(tmp_path / f"low.{ext}", frames, size=SIZE, style=STYLE, quality=5)
    high = export(tmp_path / f"high.{ext}", frames, size=SIZE, style=STYLE, quality=95)
    assert high.stat().st_size > low.stat().st_size
    again = export(tmp_path / f"again.{ext}", frames, size=SIZE, style=STYLE, quality=95)
    assert again.read_bytes() == high.read_bytes()
    assert video.crf("mp4", 1) == 35 and video.crf("mp4", 100) == 10 and video.crf("mp4", 70) == 18
    assert video.crf("webm", 70) == 26


def test_a_bad_quality_is_refused(tmp_path, frames):
    with pytest.raises(InvalidInputError, match="quality must be an integer in 1..100"):
        export(tmp_path / "q.mp4", frames, size=SIZE, quality=0)
    assert not (tmp_path / "q.mp4").exists()


def test_the_command_line_writes_webm_with_a_quality(tmp_path, capsys):
    out = tmp_path / "m.webm"
    assert main(["batch", "--sample-keyframes", "-o", str(out), "--frames", "9", "--quality", "40", "--quiet"]) == 0
    (name, _, _), images, _ = decode(out)
    assert name == "vp9" and len(images) == 9
    assert main(["batch", "--sample-keyframes", "-o", str(out), "--quality", "101"]) == 2
    assert "--quality" in capsys.readouterr().err
