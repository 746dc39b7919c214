"""Shows a :class:`~app.gui.session.Session` in the window's widgets: canvas, timeline, speed plot, keyframe panel.

:class:`SessionView` is the session's :class:`~app.gui.session.SessionListener` on the Qt side: it installs
a fitted morph's overlays, fills the timeline ruler as frames arrive (ready strip, red ticks for frames
whose outline crosses itself), draws the current frame (a stale one, greyed, while it is being computed)
with its onion-skin ghosts, and keeps the speed plot's playhead on the current time. It holds no state of
the morph itself; what it shows comes from the session.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from shapes_core.project import IMAGE_FILL
from shapes_core.render.style import DEFAULT_FILL

from .picture_fill import CanvasPictures
from .session import Session, SessionListener

#: Onion skin: ghosts shown before and after the current frame.
ONION_GHOSTS = 3
EMPTY_MESSAGE = "Add keyframe images: Ctrl+O, or drop them here"


class SessionView(SessionListener):
    """Keeps the widgets in step with ``session``.

    Parameters
    ----------
    session : Session
    canvas : MorphCanvas
    timeline : TimelinePanel
    speed_plot : SpeedPlot or SpeedPlotSlot
    keyframe_panel : KeyframePanel
    player : Player
        The playhead (its frame is the one drawn).
    status, notice, error : callable
        ``status(text)``, ``notice(text, timeout_ms)``, ``error(title, text)``: the window's status line,
        transient status-bar messages and message boxes.
    on_morph, on_frames_complete : callable, optional
        ``on_morph(fit)`` when a morph is installed, ``on_frames_complete()`` when all its frames are in.
    """

    def __init__(
        self,
        session: Session,
        *,
        canvas,
        timeline,
        speed_plot,
        keyframe_panel,
        player,
        status: Callable[[str], None],
        notice: Callable[[str, int], None],
        error: Callable[[str, str], None],
        on_morph=None,
        on_frames_complete=None,
    ):
        self.session = session
        self.canvas, self.timeline, self.speed_plot = canvas, timeline, speed_plot
        self.keyframe_panel, self.player = keyframe_panel, player
        self._status, self._notice, self._error = status, notice, error
        self._on_morph = on_morph or (lambda fit: None)
        self._on_frames_complete = on_frames_complete or (lambda: None)
        # the last frame drawn, shown greyed while the current one is computed
        self._last_outline: np.ndarray | None = None
        self.pictures = CanvasPictures(
            session, problem=lambda text: self._notice(text, 15000), ready=lambda: self.show_frame(self.player.frame)
        )
        canvas.zoomed = self._zoomed
        session.doc.subscribe(self._on_doc)

    # ------------------------------------------------------------------------------------------ messages
    def status(self, text):  # noqa: D102 - SessionListener
        self._status(text)

    def notice(self, text, timeout_ms):  # noqa: D102 - SessionListener
        self._notice(text, timeout_ms)

    def error(self, title, text):  # noqa: D102 - SessionListener
        self._error(title, text)

    # ------------------------------------------------------------------------------------------ document
    def sync_output(self) -> None:
        """Show the document's output options (fps, frame count, ping-pong, colours)."""
        out = self.session.doc.output
        self.timeline.set_values(fps=out.fps, frames=out.frames or 0, ping_pong=out.ping_pong)
        self.player.set_fps(out.fps)
        self.player.ping_pong = out.ping_pong
        self.player.set_frame_count(self.session.n_frames)
        # with the picture fill, frames not yet computed (stale, previews) show in the default colour
        fill = DEFAULT_FILL if out.fill == IMAGE_FILL else out.fill
        self.canvas.set_style(fill, out.outline, out.background)

    def output_changed(self, fields):  # noqa: D102 - SessionListener
        self.sync_output()
        if "frames" in fields and self.session.fit is not None:
            return  # new frames follow (frames_started)
        if "frames" in fields:  # no morph yet: the ruler still shows the frame count
            self.timeline.ruler.set_frames(self.session.n_frames)
        self.show_frame(self.player.frame)

    def project_replacing(self):  # noqa: D102 - SessionListener
        self.player.pause()
        self.player.seek(0)

    # ------------------------------------------------------------------------------------------ morph
    def fit_started(self):  # noqa: D102 - SessionListener
        self.canvas.set_message("Computing the morph…")
        if self._last_outline is not None:
            self.canvas.set_frame(self._last_outline, stale=True)

    def morph_installed(self, fit, uids):  # noqa: D102 - SessionListener
        morph = fit.morph
        self.canvas.set_frame_size(morph.frame_size)
        self.canvas.set_layout(getattr(morph, "layout", None))
        self.canvas.set_keyframe_outlines(fit.keyframe_outlines)
        self.canvas.set_control_outlines(fit.control_outlines)
        self.keyframe_panel.set_morph_times(morph.times, uids)
        self.speed_plot.set_data(None, None, [], [])
        self._on_morph(fit)

    def preview_frame(self, outline):  # noqa: D102 - SessionListener
        self._last_outline = outline  # shown (dimmed) until the exact frame replaces it, not the old frame again
        self.canvas.set_frame(outline, stale=True)

    def morph_cleared(self):  # noqa: D102 - SessionListener
        self.canvas.set_keyframe_outlines([])
        self.canvas.set_control_outlines([])
        self.canvas.set_frame(None)
        self.canvas.set_ghosts([], [])
        self.canvas.set_message(
            EMPTY_MESSAGE if not self.session.doc.keyframes else "A morph needs at least two usable keyframes"
        )
        self.timeline.ruler.set_keyframes([], [])
        self.timeline.ruler.set_frames(self.session.n_frames)
        self.speed_plot.set_data(None, None, [], [])
        self.keyframe_panel.set_morph_times(None)

    def morph_failed(self, message):  # noqa: D102 - SessionListener
        self.canvas.set_message("The morph could not be computed (see the status bar)")

    # ------------------------------------------------------------------------------------------ frames
    def frames_started(self, cache):  # noqa: D102 - SessionListener
        n = self.session.n_frames
        self.player.set_frame_count(n)
        self.timeline.ruler.set_frames(n, cache.ready, cache.crossing)
        assert self.session.fit is not None  # frames are only computed for a fitted morph
        self.timeline.ruler.set_keyframes(self.session.key_frame_positions(), self.session.fit.names)
        self.show_frame(self.player.frame)

    def frames_arrived(self, cache, indices, crossing):  # noqa: D102 - SessionListener
        ruler = self.timeline.ruler
        ruler.set_ready(cache.ready)
        if np.any(crossing) or ruler.crossing_count:
            ruler.set_crossing(cache.crossing)
        current = self.player.frame
        if self.canvas.stale or current in indices or self.canvas.drawn_outline() is None or self.canvas.show_onion:
            self.show_frame(current)

    def frames_done(self, cache):  # noqa: D102 - SessionListener
        self.canvas.set_message("")
        self.timeline.ruler.set_crossing(cache.crossing)
        self._on_frames_complete()

    def speed_arrived(self, times, speed, key_times, names, span):  # noqa: D102 - SessionListener
        self.speed_plot.set_data(times, speed, key_times, names, span)
        self.speed_plot.set_time(self.current_time())

    def speed_done(self):  # noqa: D102 - SessionListener
        self.speed_plot.flush()

    # ------------------------------------------------------------------------------------------ the frame drawn
    def current_time(self) -> float | None:
        """Morph time of the playhead's frame (None without frames)."""
        return self.session.frame_time(self.player.frame)

    def show_frame(self, frame: int) -> None:
        """Draw ``frame`` (and its ghosts), move the timeline's and the speed plot's playheads to it."""
        session, canvas, n = self.session, self.canvas, self.session.n_frames
        self.timeline.set_position(frame, n, self.current_time())
        self.speed_plot.set_time(self.current_time())
        cache = session.cache
        if cache is None:
            if session.fit is None and not session.fitting:
                canvas.set_message(EMPTY_MESSAGE if not session.doc.keyframes else canvas.message)
            return
        outline = cache.get(frame)
        if outline is None:
            if self._last_outline is not None:
                canvas.set_frame(self._last_outline, stale=True)
            canvas.set_message("Computing this frame…")
        else:
            self._last_outline = outline
            canvas.set_frame(outline, picture=self._picture(frame, outline))
            if not session.fitting:
                canvas.set_message("")
        if canvas.show_onion:
            self.show_ghosts(frame)

    def _picture(self, frame: int, outline) -> np.ndarray | None:
        """The frame filled with the keyframes' pictures at the canvas's resolution, when the fill is "image"."""
        if self.session.doc.output.fill != IMAGE_FILL:
            return None
        return self.pictures.picture(frame, np.asarray(outline, float), self.canvas.display_scale())

    def _on_doc(self, event, **data) -> None:
        if event == "interior_pins" and self.session.doc.output.fill == IMAGE_FILL:
            self.show_frame(self.player.frame)  # the picture changes, the outlines do not

    def _zoomed(self) -> None:
        if self.canvas.shows_picture:  # repainted at the new resolution
            self.show_frame(self.player.frame)

    def show_ghosts(self, frame: int) -> None:
        """Onion skin: the computed frames before and after ``frame``, a thirtieth of the timeline apart."""
        cache = self.session.cache
        if cache is None:
            return
        step = max(1, self.session.n_frames // 30)
        past = [cache.get(frame - step * j) for j in range(1, ONION_GHOSTS + 1)]
        future = [cache.get(frame + step * j) for j in range(1, ONION_GHOSTS + 1)]
        self.canvas.set_ghosts([o for o in past if o is not None], [o for o in future if o is not None])
