"""The pieces of a morph behind the :class:`shapes_core.morph.Morph` facade, one job each.

Modules: :mod:`.keyframes` (:class:`~.keyframes.Keyframe`, the alignment chain), :mod:`.timing` (keyframe
times, holds, ease, user time to path time, frame times), :mod:`.correspondence` (among near-optimal
alignments of a pair, one whose geodesic does not fold), :mod:`.shape_fit` (the C1 fit kept in each segment's
corridor, with the keyframes' tension, continuity and bias), :mod:`.untangle` (the fit pulled towards the
geodesic where it would tangle an outline that the geodesic does not), :mod:`.segment_report` (per segment:
what folds, what was done, why), :mod:`.framing` (the frame's size, the pose path, the normalised
frame), :mod:`.fit` (:func:`~.fit.fit_path`: keyframes to a :class:`~.fit.MorphPath`), :mod:`.evaluate`
(outlines of a path at any times: warm-started, batched, thread-safe).
"""
