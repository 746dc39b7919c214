"""Playback: which frame is current, and a timer that advances it (loop, ping-pong, fps)."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QTimer, Signal


def next_frame(index: int, direction: int, n_frames: int, loop: bool, ping_pong: bool) -> tuple[int, int, bool]:
    """The frame after ``index`` when playing in ``direction`` (+1 or -1).

    Returns
    -------
    (index, direction, keep_playing)
        With ``ping_pong`` the direction flips at either end; otherwise with ``loop`` playback wraps to
        the first frame; with neither it stops on the last frame.
    """
    if n_frames <= 1:
        return 0, 1, False
    nxt = index + direction
    if 0 <= nxt < n_frames:
        return nxt, direction, True
    if ping_pong:
        if not loop and direction < 0:
            return 0, 1, False
        direction = -direction
        return index + direction, direction, True
    if loop:
        return 0, 1, True
    return index, direction, False


def keyframe_step(positions, frame: int, direction: int, n_frames: int) -> int:
    """The frame of the previous (``direction`` -1) or next (+1) keyframe from ``frame``.

    ``positions`` are the keyframes' (fractional) frames; past the last keyframe it is the last frame,
    before the first the first frame.
    """
    frames = [int(round(p)) for p in positions]
    if direction > 0:
        later = [p for p in frames if p > frame]
        target = min(later) if later else n_frames - 1
    else:
        earlier = [p for p in frames if p < frame]
        target = max(earlier) if earlier else 0
    return min(target, n_frames - 1)


class Player(QObject):
    """The playhead: current frame, play/pause at ``fps``, loop and ping-pong.

    Parameters
    ----------
    is_ready : callable (int) -> bool, optional
        Whether a frame is computed; playback waits on a frame that is not (instead of skipping it).

    Signals
    -------
    frameChanged(int)
    playingChanged(bool)
    """

    frameChanged = Signal(int)
    playingChanged = Signal(bool)

    def __init__(self, is_ready: Callable[[int], bool] | None = None, parent=None):
        super().__init__(parent)
        self.is_ready = is_ready or (lambda k: True)
        self.n_frames = 1
        self.frame = 0
        self.direction = 1
        self.loop = True
        self.ping_pong = False
        self.fps = 24.0
        self.timer = QTimer(self)
        self.timer.setTimerType(self.timer.timerType().PreciseTimer)
        self.timer.timeout.connect(self._tick)

    @property
    def playing(self) -> bool:
        """True while the timer runs."""
        return self.timer.isActive()

    def set_frame_count(self, n: int) -> None:
        """Number of frames of the timeline (the current frame is clamped)."""
        self.n_frames = max(1, int(n))
        if self.frame >= self.n_frames:
            self.seek(self.n_frames - 1)

    def set_fps(self, fps: float) -> None:
        """Playback speed in frames per second."""
        self.fps = max(0.1, float(fps))
        self.timer.setInterval(max(1, int(round(1000 / self.fps))))

    def seek(self, frame: int) -> None:
        """Make ``frame`` current (clamped to the timeline)."""
        frame = max(0, min(int(frame), self.n_frames - 1))
        if frame != self.frame:
            self.frame = frame
        self.frameChanged.emit(self.frame)

    def step(self, delta: int) -> None:
        """Move by ``delta`` frames (clamped)."""
        self.seek(self.frame + delta)

    def play(self) -> None:
        """Start playing from the current frame (from the start when at the end and not looping)."""
        if self.playing:
            return
        if self.frame >= self.n_frames - 1 and not self.loop and not self.ping_pong:
            self.seek(0)
        self.set_fps(self.fps)
        self.timer.start()
        self.playingChanged.emit(True)

    def pause(self) -> None:
        """Stop playing (the current frame stays)."""
        if self.playing:
            self.timer.stop()
            self.playingChanged.emit(False)

    def toggle(self) -> None:
        """Play/pause."""
        self.pause() if self.playing else self.play()

    def _tick(self):
        nxt, direction, keep = next_frame(self.frame, self.direction, self.n_frames, self.loop, self.ping_pong)
        if not self.is_ready(nxt):
            return  # wait for the worker to compute it
        self.direction = direction
        self.seek(nxt)
        if not keep:
            self.pause()
