"""The shapemorph desktop GUI (PySide6): a thin Qt layer over :mod:`shapes_core`.

Qt-free modules (importable and testable without PySide6):

- :mod:`~app.gui.document`: the plain-Python model (keyframes, settings, output options, path, dirty flag);
- :mod:`~app.gui.session`: the :class:`~app.gui.session.Session` that owns the document and decides which
  jobs its changes call for (with :mod:`~app.gui.extractions` for the per-keyframe extraction jobs), holds
  the fitted morph and its :mod:`~app.gui.frame_cache`, opens and saves projects;
- :mod:`~app.gui.export_controller`: exports from :mod:`~app.gui.export_settings`, one at a time;
- :mod:`~app.gui.jobs`: the job-runner interface they use, and a synchronous runner for tests;
- :mod:`~app.gui.compute`: the long operations as plain functions.

Qt modules: :mod:`~app.gui.workers` (QRunnable workers, cancel, generations, the Qt job runner),
:mod:`~app.gui.playback`, :mod:`~app.gui.session_view` (shows a session in the widgets),
:mod:`~app.gui.project_files`, :mod:`~app.gui.export_progress`, :mod:`~app.gui.dialogs`, the widgets
(keyframe panel, canvas, timeline, speed plot, settings panel, export dialog), and
:mod:`~app.gui.main_window` with :func:`run_gui`, which builds the widgets and connects them.
Importing this package does not import Qt; :mod:`app.gui.main_window` does.
"""
