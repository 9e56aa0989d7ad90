# bitlab: two commands for a new user (see README.md)
#   make reproduce   install the pinned environment, execute every notebook, regenerate figures/ and results/
#   make test        install the pinned environment, run pytest on tests/ and nbval on notebooks/
#                    (the JupyterLab browser test runs too when a Chromium is installed; else it is skipped)
#   make test-browser  only the browser test (tests/browser), verbose
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.bitlab-installed

# One BLAS thread everywhere: multistart optimisations are sensitive to round-off, and OpenBLAS results
# depend on its thread count, so notebooks must run with the same setting that produced their outputs.
export OPENBLAS_NUM_THREADS = 1
export OMP_NUM_THREADS = 1
export MKL_NUM_THREADS = 1

.PHONY: install reproduce test test-fast test-browser lab bench kernel clean

$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

install: $(STAMP)

reproduce: $(STAMP)
	$(BIN)/bitlab reproduce

test: $(STAMP)
	$(BIN)/python -m pytest tests notebooks bitlab --nbval --doctest-modules -p no:cacheprovider

test-fast: $(STAMP)
	$(BIN)/python -m pytest tests bitlab --doctest-modules -p no:cacheprovider

test-browser: $(STAMP)
	$(BIN)/python -m pytest tests/browser -p no:cacheprovider -v -rs

lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=notebooks

kernel: $(STAMP)
	$(BIN)/python -m ipykernel install --user --name bitlab --display-name "Python (bitlab)"

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf $(VENV) results/.tmp
