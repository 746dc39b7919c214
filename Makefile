# shapemorph: `make run` opens the GUI with the sample keyframes, `make test` runs the linters (ruff: lint and
# format), the type checker (mypy) and every test.
# Both create .venv when it is missing or older than pyproject.toml or the lock, so they work on a fresh machine,
# and install the exact versions of requirements.lock (pip constraints; the build backend too, so nothing unpinned
# is fetched). `make upgrade` moves the lock to the newest versions pyproject.toml allows and runs the tests.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.stamp-installed
LOCK   := requirements.lock
PIP    := $(PY) -m pip --disable-pip-version-check
# pytest-xdist workers: one more than the cores (`make test TEST_JOBS=0` runs the suite in one process). The GUI
# tests wait on Qt timers and the command-line tests on the programs they start, so a worker often waits: with
# a third worker on this 2-core machine the suite took 3 min 45 s instead of 4 min 15 s (2,043 tests)
TEST_JOBS ?= $(shell $(PYTHON) -c 'import os; print((os.cpu_count() or 1) + 1)')
# one BLAS/OpenMP thread per test process: the xdist workers already fill the cores, and OpenBLAS's threads of
# two workers competing for two cores made the suite 60 % slower (measured: 4 min 11 s against 2 min 36 s)
TEST_THREADS = OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

.PHONY: run test upgrade demo figures bench clean samples check-python

check-python:
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "shapemorph needs Python >= 3.11 (found " + sys.version.split()[0] + ")")'

$(STAMP): pyproject.toml $(LOCK)
	@$(MAKE) --no-print-directory check-python
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet -c $(LOCK) pip setuptools wheel
	$(PIP) install --quiet --no-build-isolation -c $(LOCK) -e '.[test]'
	@touch $(STAMP)

# A fresh .venv with the newest versions pyproject.toml allows, the lock rewritten from it (the changes printed),
# then every test on those versions. If the tests fail, `git checkout requirements.lock && make clean test`
# goes back to the versions that passed.
upgrade: check-python
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet --upgrade pip setuptools wheel
	$(PIP) install --quiet --upgrade --no-build-isolation -e '.[test]'
	$(PY) tools/update_lock.py $(LOCK)
	@touch $(STAMP)
	$(MAKE) --no-print-directory test

run: $(STAMP)
	@bash tools/ensure-qt-display-libs.sh
	$(VENV)/bin/shapemorph gui --sample-keyframes

test: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	$(PY) -m mypy
	$(TEST_THREADS) QT_QPA_PLATFORM=offscreen $(PY) -m pytest -n $(TEST_JOBS)

demo: $(STAMP)
	$(VENV)/bin/shapemorph batch --sample-keyframes -o out/sample-morph.gif
	@echo "wrote out/sample-morph.gif"

figures: $(STAMP)
	$(VENV)/bin/shapemorph figures -o out/figures

samples: $(STAMP)
	$(PY) app/sample_contours/make_samples.py

bench: $(STAMP)
	$(PY) benchmarks/bench_shape_space.py
	$(PY) benchmarks/bench_morph.py
	$(PY) benchmarks/bench_render.py --quick

clean:
	rm -rf $(VENV) out build *.egg-info
