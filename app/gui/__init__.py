"""The shapemorph desktop GUI (PySide6): a thin Qt layer over :mod:`shapes_core`.

Modules: :mod:`~app.gui.document` (the plain-Python model), :mod:`~app.gui.compute` (the long operations
as plain functions), :mod:`~app.gui.workers` (QRunnable workers, cancel, generations),
:mod:`~app.gui.frame_cache`, :mod:`~app.gui.playback`, and the widgets: keyframe panel, canvas, timeline,
speed plot, settings panel, export dialog, and :mod:`~app.gui.main_window` with :func:`run_gui`.
Importing this package does not import Qt; :mod:`app.gui.main_window` does.
"""
