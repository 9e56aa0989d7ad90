# bitlab: two commands for a new user (see README.md)
#   make reproduce   install the pinned environment, execute every notebook, regenerate figures/ and results/
#   make test        install the pinned environment, run pytest on tests/ and nbval on notebooks/
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.bitlab-installed

# One BLAS thread everywhere: multistart optimisations are sensitive to round-off, and OpenBLAS results
# depend on its thread count, so notebooks must run with the same setting that produced their outputs.
export OPENBLAS_NUM_THREADS = 1
export OMP_NUM_THREADS = 1
export MKL_NUM_THREADS = 1

.PHONY: install reproduce test test-fast test-portability lab bench kernel clean

$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

install: $(STAMP)

reproduce: $(STAMP)
	$(BIN)/bitlab reproduce

test: $(STAMP)
	$(BIN)/python -m pytest tests notebooks --nbval -p no:cacheprovider

# issue 10: the stored outputs of notebooks 06 and 11 must not depend on the BLAS thread count or kernel
test-portability: $(STAMP)
	OPENBLAS_NUM_THREADS=2 $(BIN)/python -m pytest --nbval notebooks/06-*.ipynb notebooks/11-*.ipynb -p no:cacheprovider
	OPENBLAS_CORETYPE=Haswell $(BIN)/python -m pytest --nbval notebooks/06-*.ipynb notebooks/11-*.ipynb -p no:cacheprovider

test-fast: $(STAMP)
	$(BIN)/python -m pytest tests -p no:cacheprovider

lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=notebooks

kernel: $(STAMP)
	$(BIN)/python -m ipykernel install --user --name bitlab --display-name "Python (bitlab)"

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf $(VENV) results/.tmp
