"""Connects the window's timeline to its player, speed plot and Playback menu.

- The player's state shows on the timeline: the play/pause icon, the play range (drawn on the ruler), the frame
  rate achieved (beside the fps box).
- The timeline's play-range actions (Alt+I, Alt+O, Alt+X, its buttons and right-click menu) set the player's
  range; the range lives in the window only: it is not saved in the project, and opening another project (or a
  new one) clears it and shows every frame again.
- The speed plot shows the zoomed ruler's range of time, so that a time stays at the same x in both.
- The Playback menu lists the play range's actions, Go to frame (Ctrl+G) and the timeline's zoom to the play
  range and to all frames (and so does Help ▸ Keyboard shortcuts).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from PySide6.QtWidgets import QMenu

    from .session import Session
    from .timeline import TimelineRuler

#: the timeline's actions in the Playback menu, with their keys in the window's ``actions_by_key``
MENU_ACTIONS = (
    ("set_in", "set_in"),
    ("set_out", "set_out"),
    ("clear_range", "clear_range"),
    (None, None),
    ("go_to_frame", "go_to_frame"),
    ("zoom_range", "timeline_zoom_range"),
    ("zoom_fit", "timeline_zoom_fit"),
)


def visible_times(session: Session, ruler: TimelineRuler) -> tuple[float, float] | None:
    """The morph times at the ends of the zoomed ruler (None when it shows every frame, or without a morph)."""
    if not ruler.zoomed:
        return None
    start, end = ruler.visible_range()
    lo, hi = session.position_time(start), session.position_time(end)
    return None if lo is None or hi is None else (lo, hi)


def connect_timeline(window, play_menu: QMenu) -> None:
    """Wire ``window``'s timeline, player and speed plot together and add the timeline's actions to
    ``play_menu`` and to ``window.actions_by_key``."""
    timeline, player = window.timeline, window.player
    player.playingChanged.connect(timeline.set_playing)
    player.rangeChanged.connect(timeline.set_play_range)
    player.fpsMeasured.connect(timeline.set_measured_fps)
    timeline.inPointRequested.connect(player.set_in)
    timeline.outPointRequested.connect(player.set_out)
    timeline.rangeClearRequested.connect(player.clear_play_range)
    ruler = timeline.ruler
    ruler.viewChanged.connect(lambda *_: window.speed_plot.set_view(visible_times(window.session, ruler)))
    replaced = window.session.on_replaced  # the undo history's reset

    def on_replaced() -> None:  # another project: its own frames, all shown, no play range
        if replaced is not None:
            replaced()
        player.clear_play_range()
        ruler.fit()

    window.session.on_replaced = on_replaced
    play_menu.addSeparator()
    for key, window_key in MENU_ACTIONS:
        if key is None:
            play_menu.addSeparator()
            continue
        action = timeline.actions_by_key[key]
        play_menu.addAction(action)
        window.actions_by_key[window_key] = action
