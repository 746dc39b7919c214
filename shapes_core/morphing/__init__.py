"""The pieces of a morph behind the :class:`shapes_core.morph.Morph` facade, one job each.

Modules: :mod:`.keyframes` (:class:`~.keyframes.Keyframe`, the alignment chain), :mod:`.timing` (keyframe
times, holds, ease, user time to path time, frame times), :mod:`.untangle` (the shape path's C1 fit, velocity
taken out where it would tangle an outline), :mod:`.framing` (the frame's size, the pose path, the normalised
frame), :mod:`.fit` (:func:`~.fit.fit_path`: keyframes to a :class:`~.fit.MorphPath`), :mod:`.evaluate`
(outlines of a path at any times: warm-started, batched, thread-safe).
"""
