"""Playback: which frame is current, and a timer that advances it (loop, ping-pong, fps), within an optional
in/out play range, with a meter of the frame rate actually achieved.

The play range is the window's, not the project's: it is not saved (a working aid, like the timeline's zoom).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable

from PySide6.QtCore import QObject, QTimer, Signal

#: A play range: the first and the last frame played (0-based, inclusive, first < last); None: every frame.
PlayRange = tuple[int, int] | None

#: The frame rate is measured over the frames shown in the last this many seconds.
FPS_WINDOW_S = 1.0
#: While playing, the measured rate is reported at most this often (a readout that stays readable).
FPS_REPORT_S = 0.25


def next_frame(
    index: int, direction: int, n_frames: int, loop: bool, ping_pong: bool, *, play_range: PlayRange = None
) -> tuple[int, int, bool]:
    """The frame after ``index`` when playing in ``direction`` (+1 or -1).

    Returns
    -------
    (index, direction, keep_playing)
        With ``ping_pong`` the direction flips at either end; otherwise with ``loop`` playback wraps to
        the first frame; with neither it stops on the last frame. With a ``play_range`` (first, last) its
        ends are the ends, and a frame outside it goes to its first frame.
    """
    first, last = (0, n_frames - 1) if play_range is None else play_range
    if last <= first:
        return first, 1, False
    if not first <= index <= last:
        return first, 1, True
    nxt = index + direction
    if first <= nxt <= last:
        return nxt, direction, True
    if ping_pong:
        if not loop and direction < 0:
            return first, 1, False
        direction = -direction
        return index + direction, direction, True
    if loop:
        return first, 1, True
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


def clamp_range(play_range: PlayRange, n_frames: int) -> PlayRange:
    """``play_range`` on a timeline of ``n_frames``: its last frame held on the timeline; None when less than
    two of its frames are left."""
    if play_range is None:
        return None
    first, last = max(0, int(play_range[0])), min(int(play_range[1]), n_frames - 1)
    return (first, last) if first < last else None


def range_with_in(play_range: PlayRange, frame: int, n_frames: int) -> PlayRange:
    """The range with its In point (first frame) at ``frame``: the Out point stays when it is after ``frame``,
    else it is the last frame. Unchanged when ``frame`` is the last frame (a range has two frames or more)."""
    last = play_range[1] if play_range is not None and play_range[1] > frame else n_frames - 1
    return clamp_range((frame, last), n_frames) if frame < last else play_range


def range_with_out(play_range: PlayRange, frame: int, n_frames: int) -> PlayRange:
    """The range with its Out point (last frame) at ``frame``: the In point stays when it is before ``frame``,
    else it is the first frame. Unchanged when ``frame`` is the first frame."""
    first = play_range[0] if play_range is not None and play_range[0] < frame else 0
    return clamp_range((first, frame), n_frames) if first < frame else play_range


def jump_target(frame: int, direction: int, n_frames: int, play_range: PlayRange = None) -> int:
    """Where Home (``direction`` -1) and End (+1) go from ``frame``: the first or last frame, or with a play range
    its In or Out point (and from the In or Out point itself, on to the first or last frame)."""
    end = 0 if direction < 0 else n_frames - 1
    if play_range is None:
        return end
    mark = play_range[0] if direction < 0 else play_range[1]
    return end if frame == mark else mark


class FpsMeter:
    """The frame rate actually shown: frames per second over the last :data:`FPS_WINDOW_S` seconds.

    Parameters
    ----------
    clock : callable () -> float
        Seconds (default :func:`time.perf_counter`; tests pass their own).
    window : float
        Seconds of history the rate is measured over.
    """

    def __init__(self, clock: Callable[[], float] = time.perf_counter, window: float = FPS_WINDOW_S):
        self.clock, self.window = clock, float(window)
        self.stamps: deque[float] = deque()
        self.started: float | None = None

    def reset(self) -> None:
        """Playback starts: no frames shown yet."""
        self.stamps.clear()
        self.started = self.clock()

    def frame_shown(self) -> None:
        """A frame was shown now."""
        self.stamps.append(self.clock())

    def rate(self) -> float | None:
        """Frames per second over the last :attr:`window` seconds up to now: the frames shown after the first
        one of them over the time since it, so that a wait for frames not yet computed lowers the rate as it
        lasts (0 when nothing was shown for a whole window). None until two frames were shown (or, without
        any, a window has passed)."""
        now = self.clock()
        while self.stamps and self.stamps[0] < now - self.window - 1e-9:
            self.stamps.popleft()
        if len(self.stamps) >= 2 and now > self.stamps[0]:
            return (len(self.stamps) - 1) / (now - self.stamps[0])
        if self.started is not None and now - self.started >= self.window:
            return 0.0
        return None


class Player(QObject):
    """The playhead: current frame, play/pause at ``fps``, loop and ping-pong, within an optional play range.

    Parameters
    ----------
    is_ready : callable (int) -> bool, optional
        Whether a frame is computed; playback waits on a frame that is not (instead of skipping it).
    clock : callable () -> float, optional
        Seconds, for the frame-rate meter (default :func:`time.perf_counter`).

    Signals
    -------
    frameChanged(int)
    playingChanged(bool)
    rangeChanged(object)
        The play range, ``(first, last)`` or None.
    fpsMeasured(object)
        The frame rate achieved (float), at most every :data:`FPS_REPORT_S` while playing; None on pause.
    """

    frameChanged = Signal(int)
    playingChanged = Signal(bool)
    rangeChanged = Signal(object)
    fpsMeasured = Signal(object)

    def __init__(self, is_ready: Callable[[int], bool] | None = None, parent=None, clock=time.perf_counter):
        super().__init__(parent)
        self.is_ready = is_ready or (lambda k: True)
        self.n_frames = 1
        self.frame = 0
        self.direction = 1
        self.loop = True
        self.ping_pong = False
        self.fps = 24.0
        self.play_range: PlayRange = None
        self.meter = FpsMeter(clock)
        self._reported = -float("inf")  # clock of the last fpsMeasured
        self.timer = QTimer(self)
        self.timer.setTimerType(self.timer.timerType().PreciseTimer)
        self.timer.timeout.connect(self._tick)

    @property
    def playing(self) -> bool:
        """True while the timer runs."""
        return self.timer.isActive()

    def set_frame_count(self, n: int) -> None:
        """Number of frames of the timeline (the current frame and the play range are clamped)."""
        self.n_frames = max(1, int(n))
        self.set_play_range(self.play_range)
        if self.frame >= self.n_frames:
            self.seek(self.n_frames - 1)

    def set_fps(self, fps: float) -> None:
        """Playback speed in frames per second."""
        self.fps = max(0.1, float(fps))
        self.timer.setInterval(max(1, int(round(1000 / self.fps))))

    # ------------------------------------------------------------------------------------------ play range
    def set_play_range(self, play_range: PlayRange) -> None:
        """Play only frames ``(first, last)`` (clamped to the timeline; None, or fewer than two frames: all)."""
        play_range = clamp_range(play_range, self.n_frames)
        if play_range != self.play_range:
            self.play_range = play_range
            self.rangeChanged.emit(play_range)

    def set_in(self, frame: int | None = None) -> None:
        """The play range starts at ``frame`` (default the current one): :func:`range_with_in`."""
        self.set_play_range(range_with_in(self.play_range, self.frame if frame is None else frame, self.n_frames))

    def set_out(self, frame: int | None = None) -> None:
        """The play range ends at ``frame`` (default the current one): :func:`range_with_out`."""
        self.set_play_range(range_with_out(self.play_range, self.frame if frame is None else frame, self.n_frames))

    def clear_play_range(self) -> None:
        """Play every frame again."""
        self.set_play_range(None)

    @property
    def bounds(self) -> tuple[int, int]:
        """The first and last frame played: the play range's, or the timeline's."""
        return (0, self.n_frames - 1) if self.play_range is None else self.play_range

    # ------------------------------------------------------------------------------------------ moving
    def seek(self, frame: int) -> None:
        """Make ``frame`` current (clamped to the timeline)."""
        frame = max(0, min(int(frame), self.n_frames - 1))
        if frame != self.frame:
            self.frame = frame
        self.frameChanged.emit(self.frame)

    def step(self, delta: int) -> None:
        """Move by ``delta`` frames (clamped)."""
        self.seek(self.frame + delta)

    def to_start(self) -> None:
        """Home: the first frame, or the play range's In point (from the In point: the first frame)."""
        self.seek(jump_target(self.frame, -1, self.n_frames, self.play_range))

    def to_end(self) -> None:
        """End: the last frame, or the play range's Out point (from the Out point: the last frame)."""
        self.seek(jump_target(self.frame, 1, self.n_frames, self.play_range))

    def play(self) -> None:
        """Start playing from the current frame (from the range's start when outside it, or at its end and not
        looping)."""
        if self.playing:
            return
        first, last = self.bounds
        if not first <= self.frame <= last or (self.frame >= last and not self.loop and not self.ping_pong):
            self.seek(first)
        self.set_fps(self.fps)
        self.meter.reset()
        self._reported = self.meter.clock()
        self.timer.start()
        self.playingChanged.emit(True)

    def pause(self) -> None:
        """Stop playing (the current frame stays)."""
        if self.playing:
            self.timer.stop()
            self.playingChanged.emit(False)
            self.fpsMeasured.emit(None)

    def toggle(self) -> None:
        """Play/pause."""
        self.pause() if self.playing else self.play()

    @property
    def measured_fps(self) -> float | None:
        """Frames per second shown over the last second of playback (:class:`FpsMeter`)."""
        return self.meter.rate()

    def _tick(self):
        nxt, direction, keep = next_frame(
            self.frame, self.direction, self.n_frames, self.loop, self.ping_pong, play_range=self.play_range
        )
        if self.is_ready(nxt):
            self.direction = direction
            if keep or nxt != self.frame:
                self.seek(nxt)
                self.meter.frame_shown()
            if not keep:
                self.pause()
                return
        # else: wait for the worker to compute it (the measured rate drops meanwhile)
        now = self.meter.clock()
        if now - self._reported >= FPS_REPORT_S:
            self._reported = now
            self.fpsMeasured.emit(self.meter.rate())
