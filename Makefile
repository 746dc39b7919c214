# shapemorph: `make run` opens the GUI with the sample keyframes, `make test` runs the linters (ruff: lint and
# format), the type checker (mypy) and every test.
# Both create .venv when it is missing or older than pyproject.toml, so they work on a fresh machine.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.stamp-installed

.PHONY: run test demo figures bench clean samples

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "shapemorph needs Python >= 3.11 (found " + sys.version.split()[0] + ")")'
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

run: $(STAMP)
	@bash tools/ensure-qt-display-libs.sh
	$(VENV)/bin/shapemorph gui --sample-keyframes

test: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	$(PY) -m mypy
	QT_QPA_PLATFORM=offscreen $(PY) -m pytest

demo: $(STAMP)
	$(VENV)/bin/shapemorph batch --sample-keyframes -o out/sample-morph.gif
	@echo "wrote out/sample-morph.gif"

figures: $(STAMP)
	$(VENV)/bin/shapemorph figures -o out/figures

samples: $(STAMP)
	$(PY) sample_contours/make_samples.py

bench: $(STAMP)
	$(PY) benchmarks/bench_shape_space.py
	$(PY) benchmarks/bench_morph.py
	$(PY) benchmarks/bench_render.py --quick

clean:
	rm -rf $(VENV) out build *.egg-info
