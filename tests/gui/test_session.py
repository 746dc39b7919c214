"""The session and the export controller without Qt: a synchronous job runner and a stand-in morph engine."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image, ImageDraw

from app.gui import compute
from app.gui.export_controller import ExportController, ExportListener
from app.gui.export_settings import ExportSettings
from app.gui.jobs import SyncRunner
from app.gui.session import Session, SessionListener
from shapes_core.errors import ContourError, ShapeMorphError
from shapes_core.project import load_project


# ---------------------------------------------------------------------------------------------- helpers
class FakeMorph:
    """A morph that moves a circle from keyframe to keyframe (centre and radius of each outline)."""

    N = 24

    def __init__(self, keyframes, settings):
        self.settings = settings
        self.names = [k["name"] for k in keyframes]
        self.times = [float(i) for i in range(len(keyframes))]
        self.frame_size = keyframes[0]["image_size"]
        outlines = [np.asarray(k["outline"], float) for k in keyframes]
        self.centres = np.array([o.mean(axis=0) for o in outlines])
        self.radii = np.array([np.linalg.norm(o - o.mean(axis=0), axis=1).mean() for o in outlines])
        self.keyframe_outlines = [self._circle(c, r) for c, r in zip(self.centres, self.radii)]
        self.segment_report = []  # a circle never folds (Morph.segment_report)

    def _circle(self, centre, radius):
        a = np.linspace(0, 2 * np.pi, self.N, endpoint=False)
        return centre + radius * np.stack([np.cos(a), np.sin(a)], axis=1)

    @property
    def t_start(self):
        return self.times[0]

    @property
    def t_end(self):
        return self.times[-1]

    def frame_times(self, n):
        return np.linspace(self.t_start, self.t_end, n)

    def control_outlines(self):
        return []

    def outlines(self, ts, should_stop=None):
        k = np.arange(len(self.times))
        centres = np.stack([np.interp(ts, k, self.centres[:, j]) for j in range(2)], axis=1)
        radii = np.interp(ts, k, self.radii)
        return np.stack([self._circle(c, r) for c, r in zip(centres, radii)])

    def speed(self, ts):
        return np.ones(len(ts))


class Factory:
    """A ``morph_factory`` that records its calls and can be told to fail."""

    def __init__(self):
        self.calls = []
        self.fail: str | None = None

    def __call__(self, keyframes, settings, progress, should_stop):
        self.calls.append(([k["name"] for k in keyframes], settings))
        if self.fail:
            raise ShapeMorphError(self.fail)
        return FakeMorph(keyframes, settings)


def recorder(base):
    """A listener of class ``base`` that records every call as ``(method, args)`` in ``.calls``."""
    names = [n for n in vars(base) if not n.startswith("_")]
    cls = type("Recorder", (base,), {n: (lambda self, *a, _n=n: self.calls.append((_n, a))) for n in names})
    listener = cls()
    listener.calls = []
    return listener


def called(listener, name):
    return [args for n, args in listener.calls if n == name]


def shape_image(path, kind, size=120):
    image = Image.new("L", (size, size), 255)
    draw = ImageDraw.Draw(image)
    box = (30, 30, 90, 90)
    {
        "disk": lambda: draw.ellipse(box, fill=0),
        "square": lambda: draw.rectangle(box, fill=0),
        "triangle": lambda: draw.polygon([(60, 25), (95, 90), (25, 90)], fill=0),
    }[kind]()
    image.save(path)
    return path


@pytest.fixture
def images(tmp_path):
    return [shape_image(tmp_path / f"{kind}.png", kind) for kind in ("disk", "square", "triangle")]


@pytest.fixture
def make_session(monkeypatch):
    # the mirror check is the real engine's (slow, and tested with the window): here it finds nothing
    monkeypatch.setattr(compute, "compute_mirror_hints", lambda *args, **kwargs: [])

    def make(**kwargs):
        runner, factory, listener = SyncRunner(), Factory(), recorder(SessionListener)
        session = Session(runner, listener, morph_factory=factory, **kwargs)
        session.speed_samples = 8
        session.set_output(frames=9)
        return session, runner, factory, listener

    return make


# ---------------------------------------------------------------------------------------------- session
def test_the_session_modules_import_no_qt():
    code = (
        "import sys, app.gui.session, app.gui.export_controller, app.gui.extractions, app.gui.jobs; "
        "print(sorted(m for m in sys.modules if m.startswith('PySide6')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_added_images_are_extracted_then_fitted_once_and_every_frame_computed(make_session, images):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images)
    runner.run_until_idle()
    assert [k.status for k in session.doc.keyframes] == ["ok"] * 3
    assert sorted(n for n in runner.started if n.startswith("extract")) == [
        "extract disk",
        "extract square",
        "extract triangle",
    ]
    assert [names for names, _ in factory.calls] == [["disk", "square", "triangle"]]
    assert session.frames_complete and len(session.cache) == 9
    assert len(called(listener, "morph_installed")) == 1 and len(called(listener, "frames_done")) == 1
    np.testing.assert_allclose(session.cache.get(4), session.morph.keyframe_outlines[1])
    assert session.key_frame_positions() == pytest.approx([0, 4, 8])
    assert called(listener, "speed_arrived")[-1][1].tolist() == [1.0] * 8
    statuses = [c[0] for c in called(listener, "status")]
    assert statuses[-1].startswith("Ready: 9 frames") and "still filling" not in statuses[-1]
    assert any(t.startswith("Ready: 9 frames") and t.endswith("the speed plot is still filling") for t in statuses)


def test_editing_extraction_options_re_extracts_only_that_keyframe_and_refits(make_session, images):
    session, runner, factory, listener = make_session()
    disk, square, triangle = session.add_keyframes(images)
    runner.run_until_idle()
    before = square.outline
    runner.started.clear()
    session.set_extraction(square.uid, smoothing=3.0)
    assert square.entry.extraction.smoothing == 3.0 and session.doc.dirty
    runner.run_until_idle()
    assert [n for n in runner.started if n.startswith("extract")] == ["extract square"]
    assert runner.started.count("morph fit") == 1 and len(factory.calls) == 2
    assert square.outline is not before
    assert session.frames_complete


def test_unticking_auto_threshold_at_the_threshold_it_found_computes_nothing_after_the_extraction(make_session, images):
    session, runner, factory, listener = make_session()
    disk, square, triangle = session.add_keyframes(images)
    runner.run_until_idle()
    fit, cache, outline = session.fit, session.cache, square.outline
    assert square.entry.extraction.threshold is None and square.info.threshold == 0.5
    runner.started.clear()
    listener.calls.clear()
    session.set_extraction(square.uid, threshold=square.info.threshold)  # what unticking "Auto" asks for
    assert square.entry.extraction.threshold == 0.5 and session.doc.dirty  # the option is the user's now
    runner.run_until_idle()
    # the outline must be traced again to be known the same (a manual threshold is on the grey level, "auto"
    # on the distance to the background colour); it is, so nothing else starts
    assert runner.started == ["extract square"]
    assert square.outline is outline and session.fit is fit and session.cache is cache and len(factory.calls) == 1
    assert not called(listener, "fit_started") and not called(listener, "frames_started")
    assert session.frames_complete and called(listener, "status")[-1][0].startswith("Ready: 9 frames")
    session.set_extraction(square.uid, threshold=0.3)  # another threshold: another outline, a new fit
    runner.run_until_idle()
    assert square.outline is not outline and len(factory.calls) == 2 and "morph fit" in runner.started


def test_the_playheads_frame_comes_first_alone_then_the_rest_then_the_speed_and_the_mirror_check(make_session, images):
    session, runner, factory, listener = make_session(current_frame=lambda: 5)
    session.add_keyframes(images)
    runner.run_until_idle()
    arrived = [args[1].tolist() for args in called(listener, "frames_arrived")]
    assert arrived == [[5], [6, 7, 8, 0, 1, 2, 3, 4]]  # the frame on the screen alone, then from there on
    jobs = [n for n in runner.started if not n.startswith("extract")]
    assert jobs == ["morph fit", "frames", "speed", "mirror check"]  # one after the other, the screen first


def test_a_burst_of_edits_starts_one_fit(make_session, images):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images)
    runner.run_until_idle()
    session.set_settings(n_samples=80)
    session.set_settings(elastic=False)
    session.set_time(session.doc.keyframes[2].uid, 2.5)
    assert session.morph_scheduled
    runner.run_until_idle()
    assert len(factory.calls) == 2
    settings = factory.calls[-1][1]
    assert settings.n_samples == 80 and not settings.elastic and settings.timing == "explicit"


def test_a_new_request_cancels_the_fit_in_progress_and_its_result_is_never_applied(make_session, images):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images)
    runner.run_until_idle()
    listener.calls.clear()
    session.set_settings(n_samples=80)
    session.start_morph()  # a fit is queued ...
    session.set_settings(n_samples=90)  # ... and outdated before it ran
    runner.run_until_idle()
    installed = called(listener, "morph_installed")
    assert [fit.morph.settings.n_samples for fit, _ in installed] == [90]
    assert session.morph.settings.n_samples == 90


def test_the_frame_count_recomputes_the_frames_without_a_new_fit(make_session, images):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images)
    runner.run_until_idle()
    runner.started.clear()
    session.set_output(frames=5)
    assert ("output_changed", ({"frames"},)) in listener.calls
    runner.run_until_idle()
    assert runner.started == ["frames", "speed"] and len(factory.calls) == 1
    assert len(session.cache) == 5 and session.frames_complete


def test_a_failed_fit_reports_the_error_and_keeps_the_keyframes_and_the_last_morph(make_session, images):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images)
    runner.run_until_idle()
    good = session.fit
    factory.fail = "keyframe times must increase"
    session.set_settings(n_samples=80)
    runner.run_until_idle()
    assert session.morph_error == "keyframe times must increase"
    assert called(listener, "morph_failed") == [("keyframe times must increase",)]
    assert ("Morph: keyframe times must increase", 15000) in called(listener, "notice")
    assert [k.name for k in session.doc.keyframes] == ["disk", "square", "triangle"]
    assert session.fit is good and session.cache is not None
    factory.fail = None
    session.set_settings(n_samples=90)
    runner.run_until_idle()
    assert session.morph_error is None and session.fit is not good


def test_an_image_that_cannot_be_read_is_not_added(make_session, images, tmp_path):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images[:2])
    runner.run_until_idle()
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\nthis is not a png")
    session.add_keyframes([bad])
    runner.run_until_idle()
    assert [k.name for k in session.doc.keyframes] == ["disk", "square"]
    ((title, text),) = called(listener, "error")
    assert title == "Cannot use this image" and "broken.png was not added" in text
    assert session.frames_complete and len(session.morph.keyframe_outlines) == 2


def test_a_keyframe_whose_new_options_fail_stays_marked_and_the_morph_goes_on(make_session, images, monkeypatch):
    real = compute.extract_keyframe

    def extract(path, options, *args, **kwargs):
        if options.smoothing == 7.0:
            raise ContourError("no object at this threshold")
        return real(path, options, *args, **kwargs)

    monkeypatch.setattr(compute, "extract_keyframe", extract)
    session, runner, factory, listener = make_session()
    disk, square, triangle = session.add_keyframes(images)
    runner.run_until_idle()
    session.set_extraction(triangle.uid, smoothing=7.0)
    runner.run_until_idle()
    assert triangle in session.doc.keyframes and triangle.status == "error"
    assert triangle.error == "no object at this threshold"
    assert ("triangle: no object at this threshold",) in called(listener, "status")
    assert not called(listener, "error")
    assert session.fit.names == ["disk", "square"] and session.frames_complete


def test_opening_a_project_replaces_the_keyframes_and_leaves_the_document_clean(make_session, images, tmp_path):
    first, runner, factory, _ = make_session()
    first.add_keyframes(images)
    first.set_extraction(first.doc.keyframes[1].uid, invert=False)
    runner.run_until_idle()
    path = first.save_project(tmp_path / "p.smproj")
    assert not first.doc.dirty and first.doc.path == path
    assert [k.image.name for k in load_project(path).keyframes] == ["disk.png", "square.png", "triangle.png"]

    session, runner, factory, listener = make_session()
    old = session.add_keyframes(images[:1])
    runner.run_until_idle()
    assert session.doc.dirty
    session.open_project(path)
    assert called(listener, "project_replacing") == [()]
    assert [k.name for k in session.doc.keyframes] == ["disk", "square", "triangle"]
    assert old[0] not in session.doc.keyframes
    assert not session.doc.dirty and session.doc.path == path
    assert session.doc.keyframes[1].entry.extraction.invert is False
    runner.run_until_idle()
    assert session.fit.names == ["disk", "square", "triangle"] and session.frames_complete


def test_a_project_that_cannot_be_read_changes_nothing(make_session, images, tmp_path):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images[:2])
    runner.run_until_idle()
    bad = tmp_path / "bad.smproj"
    bad.write_text("{not json")
    with pytest.raises(ShapeMorphError):
        session.open_project(bad)
    assert [k.name for k in session.doc.keyframes] == ["disk", "square"] and session.doc.dirty
    with pytest.raises(ValueError, match="never saved"):
        session.save_project()


def test_fewer_than_two_usable_keyframes_clear_the_morph(make_session, images):
    session, runner, factory, listener = make_session()
    disk, square = session.add_keyframes(images[:2])
    runner.run_until_idle()
    session.remove_keyframe(square.uid)
    runner.run_until_idle()
    assert session.fit is None and session.cache is None
    assert called(listener, "morph_cleared") == [()]
    assert called(listener, "status")[-1][0].startswith("Add at least two keyframe images")


# ---------------------------------------------------------------------------------------------- export
class Store(dict):
    """QSettings' ``value`` and ``setValue`` over a dict."""

    def value(self, key, default=None):
        return self.get(key, default)

    def setValue(self, key, value):  # noqa: N802 - the QSettings name
        self[key] = value


@pytest.fixture
def fitted(make_session, images):
    session, runner, factory, listener = make_session()
    session.add_keyframes(images)
    runner.run_until_idle()
    return session, runner


def test_export_writes_the_file_and_remembers_the_settings(fitted, tmp_path):
    session, runner = fitted
    store, listener = Store(), recorder(ExportListener)
    exporter = ExportController(session, runner, store, listener)
    target = tmp_path / "m.gif"
    settings = dataclasses.replace(exporter.default_settings(), path=str(target), fill="#ff0000")
    assert exporter.start(settings) and exporter.running
    runner.run_until_idle()
    assert called(listener, "export_finished") == [(target,)] and target.exists(), listener.calls
    assert not exporter.running
    assert json.loads(store["export/last"])["path"] == str(target) and store["folders/export"] == str(target.parent)
    assert session.doc.output.fill == "#ff0000"  # what was exported is saved with the project
    again = ExportController(session, runner, store).again_settings()  # remembered across controllers (runs)
    assert again.path == str(target) and (again.start, again.stop) == (0, 9)
    session.set_output(frames=5)
    runner.run_until_idle()
    assert (exporter.again_settings().start, exporter.again_settings().stop) == (0, 5)


def test_an_export_that_cannot_start_changes_nothing(fitted, tmp_path, make_session):
    session, runner = fitted
    store, listener = Store(), recorder(ExportListener)
    exporter = ExportController(session, runner, store, listener)
    bad = ExportSettings(path=str(tmp_path / "x.gif"), stop=9)
    object.__setattr__(bad, "fill", "not a colour")  # ExportSettings refuses it; the controller checks again
    assert not exporter.start(bad)
    assert called(listener, "error")[0][0] == "Cannot export" and "export/last" not in store
    assert exporter.last is None and exporter.again_settings() is None
    empty, empty_runner, _, _ = make_session()
    nothing = ExportController(empty, empty_runner, store, listener)
    assert not nothing.can_export and not nothing.start(ExportSettings(path=str(tmp_path / "y.gif")))
    assert called(listener, "error")[-1][0] == "Nothing to export"


def test_a_cancelled_or_failed_export_reports_its_end_and_writes_nothing(fitted, tmp_path):
    session, runner = fitted
    listener = recorder(ExportListener)
    exporter = ExportController(session, runner, Store(), listener)
    target = tmp_path / "c.gif"
    exporter.start(ExportSettings(path=str(target), stop=9, width=120, height=120))
    exporter.cancel()
    assert called(listener, "export_cancelled") == [(target,)]
    runner.run_until_idle()
    assert not target.exists() and not called(listener, "export_finished")

    blocker = tmp_path / "file"
    blocker.write_text("a file, not a folder")
    exporter.start(ExportSettings(path=str(blocker / "f.gif"), stop=9, width=120, height=120))
    runner.run_until_idle()
    (message,) = [args[0] for args in called(listener, "export_failed")]
    assert message and not (blocker / "f.gif").exists() and not exporter.running


def test_a_mirror_hint_goes_to_the_document_and_is_told_once(make_session, images, monkeypatch):
    from shapes_core.mirror import MirrorHint

    checked = []

    def hints(outlines, names, settings, progress=None, should_stop=None):
        checked.append(list(names))
        return [MirrorHint(1, names[1], 0.4, 0.1, 0.75)]

    monkeypatch.setattr(compute, "compute_mirror_hints", hints)
    session, runner, factory, listener = make_session()
    disk, square, triangle = session.add_keyframes(images)
    runner.run_until_idle()
    assert checked == [["disk", "square", "triangle"]]
    assert session.mirror_hint_messages() == [square.mirror_message]
    assert square.mirror_message.startswith("keyframe 2 (square) faces the other way from keyframe 1")
    assert (square.mirror_message, 12000) in called(listener, "notice")
    session.set_output(frames=5)  # the keyframes did not change: no new check
    session.set_settings(pose="normalize")
    runner.run_until_idle()
    assert len(checked) == 1 and session.mirror_hint_messages()
    session.set_extraction(square.uid, mirror=True)  # they did: the hint goes at once, the check runs again
    assert square.mirror_message is None
    runner.run_until_idle()
    assert len(checked) == 2


def test_an_edit_that_extracts_the_same_outline_brings_the_mirror_hint_back_without_a_new_check(
    make_session, images, monkeypatch
):
    from shapes_core.mirror import MirrorHint

    checked = []

    def hints(outlines, names, settings, progress=None, should_stop=None):
        checked.append(list(names))
        return [MirrorHint(1, names[1], 0.4, 0.1, 0.75)]

    monkeypatch.setattr(compute, "compute_mirror_hints", hints)
    session, runner, factory, listener = make_session()
    disk, square, triangle = session.add_keyframes(images)
    runner.run_until_idle()
    message = square.mirror_message
    assert message and len(checked) == 1
    listener.calls.clear()
    session.set_extraction(square.uid, threshold=square.info.threshold)
    assert square.mirror_message is None  # dropped with the edit, as any option change drops it
    runner.run_until_idle()
    assert square.mirror_message == message and len(checked) == 1  # the same outline: the same answer
    assert (message, 12000) not in called(listener, "notice")  # told once, when it was found
