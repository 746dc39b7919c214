"""The window computes nothing again that cannot change (the real engine, the sample keyframes)."""

import pytest

from app.gui import workers

pytestmark = pytest.mark.gui


@pytest.fixture
def started(monkeypatch):
    """The names of the jobs the windows start from now on (``extract turtle``, ``morph fit``, ``frames`` ...)."""
    names = []
    start = workers.JobSlot.start

    def recording(slot, fn, **callbacks):
        names.append(slot.name)
        return start(slot, fn, **callbacks)

    monkeypatch.setattr(workers.JobSlot, "start", recording)
    return names


def _settled(w) -> bool:
    """No job of the window is due or under way (the extraction's delay and the fit's included)."""
    session = w.session
    timers = [*session.extractions.timers.values(), session.morph_timer, session.extracted_timer]
    return not any(t.active for t in timers) and not any(slot.busy for slot in session.jobs())


def test_unticking_auto_threshold_at_the_threshold_it_found_fits_nothing_again(
    qtbot, make_window, wait_for_frames, started
):
    w = make_window(samples=True)
    wait_for_frames(w)
    qtbot.waitUntil(lambda: _settled(w), timeout=20000)  # the speed curve and the mirror check too
    turtle = w.doc.keyframes[1]
    w.keyframe_panel.select(turtle.uid)
    panel, session = w.keyframe_panel, w.session
    fit, cache, outline = session.fit, session.cache, turtle.outline
    assert panel.auto_threshold.isChecked() and turtle.info.threshold == pytest.approx(0.5)
    started.clear()
    panel.auto_threshold.setChecked(False)  # the slider stays where "auto" put it
    assert turtle.entry.extraction.threshold == pytest.approx(0.5) and w.doc.dirty
    qtbot.waitUntil(lambda: "extract turtle" in started and _settled(w), timeout=10000)
    qtbot.wait(100)  # anything the extraction's result would start has started by now
    assert _settled(w)
    # the one job: tracing the outline with the manual threshold, which finds the same outline
    assert started == ["extract turtle"]
    assert turtle.outline is outline and session.fit is fit and session.cache is cache
    assert session.frames_complete and w.status_label.text().startswith("Ready:")
    assert not w.canvas.stale
