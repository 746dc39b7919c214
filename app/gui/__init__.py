"""The shapemorph desktop GUI (PySide6): a thin Qt layer over :mod:`shapes_core`.

Qt-free modules (importable and testable without PySide6):

- :mod:`~app.gui.document`: the plain-Python model (keyframes, settings, output options, path, dirty flag);
- :mod:`~app.gui.session`: the :class:`~app.gui.session.Session` that owns the document and decides which
  jobs its changes call for, holds the fitted morph and its :mod:`~app.gui.frame_cache`, opens and saves
  projects; with :mod:`~app.gui.extractions` (the per-keyframe extraction jobs), :mod:`~app.gui.mirror_checks`
  (the background check for mirrored keyframes) and :mod:`~app.gui.alignment_memo` (the last fit's alignment,
  so that an edit aligns again only what it changed);
- :mod:`~app.gui.export_controller`: exports from :mod:`~app.gui.export_settings`, one at a time;
- :mod:`~app.gui.jobs`: the job-runner interface they use, and a synchronous runner for tests;
- :mod:`~app.gui.compute`: the long operations as plain functions;
- :mod:`~app.gui.timeline_positions` (where the frames and keyframes sit on the timeline) and
  :mod:`~app.gui.option_ranges` (the widgets' ranges, from the one table of option bounds);
- the glue that drives the widgets and dialogs it is handed, without importing Qt itself:
  :mod:`~app.gui.session_view` (shows a session in the widgets), :mod:`~app.gui.project_files` (the user's
  image and project files) and :mod:`~app.gui.picture_fill` (the picture fill's keyframe images and the
  canvas's picture of a frame; its menu action imports Qt when it is built).

Qt modules: :mod:`~app.gui.workers` (QRunnable workers, cancel, generations, the Qt job runner),
:mod:`~app.gui.playback`, :mod:`~app.gui.undo` (undo and redo on a ``QUndoStack``), :mod:`~app.gui.dialogs`,
:mod:`~app.gui.export_progress`, :mod:`~app.gui.focus`, :mod:`~app.gui.help_texts`, :mod:`~app.gui.qt_draw`
(numpy to ``QImage`` and ``QPainterPath``), the widgets (:mod:`~app.gui.keyframe_panel`, :mod:`~app.gui.canvas`,
:mod:`~app.gui.pin_editor`, :mod:`~app.gui.timeline`, :mod:`~app.gui.speed_plot` (built with the first morph,
:mod:`~app.gui.speed_plot_slot` stands in for it until then), :mod:`~app.gui.settings_panel`,
:mod:`~app.gui.export_dialog`), and :mod:`~app.gui.main_window` with :func:`~app.gui.main_window.run_gui`, which
builds the widgets and connects them. Importing this package does not import Qt; :mod:`app.gui.main_window` does.
"""
