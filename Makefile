# papilio: the two entry points are `make demo` and `make test`; each creates .venv if absent.
# `make docs` builds the documentation into docs/_build/html (warnings are errors).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed
SPHINX := $(BIN)/python -m sphinx -b html -W --keep-going -q docs docs/_build/html

.PHONY: demo test test-slow lint benchmark clean docs docs-full

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/papilio demo --out out/demo --overwrite

# one pytest worker per core (pytest-xdist; a test file stays on one worker, so its module
# fixtures are computed once; tests/conftest.py hands the longest files out first); each
# worker's Numba (and XLA, tests/aero/conftest.py) runs one thread, so the workers do not
# oversubscribe the cores
test: $(STAMP)
	NUMBA_NUM_THREADS=1 $(BIN)/python -m pytest -q -n auto --dist loadfile

# the long studies (marked slow: plunge against Theodorsen, refinement studies, free flight
# with panel loads); CI runs them as its second step
test-slow: $(STAMP)
	NUMBA_NUM_THREADS=1 $(BIN)/python -m pytest -q -n auto --dist loadfile -m "slow and not gpu"

# the docs extra on top of the dev install (its own stamp, so `make test` stays as it was).
$(DOCS_STAMP): $(STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[dev,docs]'
	touch $(DOCS_STAMP)

# examples/plot_*.py run; examples/slow_*.py show their figures from the last `make docs-full`.
docs: $(DOCS_STAMP)
	$(SPHINX)

# every example runs (about ten minutes on a shared 2-core machine); the slow ones' figures are kept in docs/_static/gallery/
docs-full: $(DOCS_STAMP)
	PAPILIO_GALLERY_FULL=1 $(SPHINX)

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks

clean:
	rm -rf out .pytest_cache docs/_build docs/generated docs/auto_examples docs/_generated
