"""The user-facing layer of shapemorph: the command line and the PySide6 GUI."""

import os

# One OpenBLAS thread per process, unless the user says otherwise (read when numpy is first imported, so it is
# set here, before any of the app imports numpy). The matrices of the shape space are small (200 x 200): a
# second BLAS thread gains nothing alone (the sample fit 0.83-0.87 s either way; an elastic geodesic at N = 200
# takes 80-86 ms with one thread, 126-200 ms with two: benchmarks/bench_shape_space.py), and where the app runs work
# in several processes (the mirror check beside the fit, `batch --jobs`) the spinning BLAS threads of each
# oversubscribe the cores: the sample 1080p batch took 3.7-4.6 s with them, 2.4-2.7 s without.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
