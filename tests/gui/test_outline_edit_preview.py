"""An outline edit (a threshold change) aligns again only from the edited keyframe on, with the same result
as aligning everything, and shows a quick preview of the playhead's frame while the exact fit runs."""

import numpy as np

from app.cli import sample_keyframe_paths
from app.gui import compute
from app.gui.jobs import SyncRunner
from app.gui.session import Session, SessionListener
from shapes_core.morph import Keyframe, align_keyframes


class Listener(SessionListener):
    def __init__(self):
        self.events = []

    def preview_frame(self, outline):
        self.events.append(("preview", np.asarray(outline)))

    def morph_installed(self, fit, uids):
        self.events.append(("morph", fit))


def session_with_samples(monkeypatch):
    monkeypatch.setattr(compute, "compute_mirror_hints", lambda *args, **kwargs: [])
    runner, listener = SyncRunner(), Listener()
    session = Session(runner, listener, current_frame=lambda: 50)
    session.set_settings(n_samples=64)
    session.add_keyframes(sample_keyframe_paths())
    runner.run_until_idle()
    return session, runner, listener


def test_a_threshold_edit_previews_then_fits_exactly_what_a_full_alignment_gives(monkeypatch):
    session, runner, listener = session_with_samples(monkeypatch)
    assert [e for e, _ in listener.events] == ["morph"]  # the first fit has nothing to reuse: no preview
    turtle = session.doc.keyframes[1]
    session.set_extraction(turtle.uid, threshold=0.3)
    runner.run_until_idle()
    kinds = [e for e, _ in listener.events[1:]]
    assert kinds == ["preview", "morph"]  # the preview first, then the exact morph replaces it
    preview, fit = listener.events[1][1], listener.events[2][1]
    morph = fit.morph
    keyframes = [Keyframe(k.outline) for k in session.doc.keyframes]
    full = align_keyframes(keyframes, session.doc.settings)
    np.testing.assert_array_equal(morph.chain.params, full.params)  # the prefix reuse changes nothing
    exact = morph.outlines(session.frame_times()[50:51])[0]
    assert preview.shape == exact.shape
    size = np.ptp(exact, axis=0).max()
    assert np.abs(preview - exact).max() < 0.2 * size  # an approximation of the same frame


def test_a_settings_edit_realigns_everything_without_a_preview(monkeypatch):
    session, runner, listener = session_with_samples(monkeypatch)
    session.set_settings(n_samples=72)
    runner.run_until_idle()
    assert [e for e, _ in listener.events[1:]] == ["morph"]
