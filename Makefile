# bitlab: two commands for a new user (see README.md)
#   make reproduce   install the pinned environment, execute every notebook, regenerate figures/ and results/
#   make test        install the pinned environment, run pytest on tests/ and nbval on notebooks/, on two cores
#                    (the JupyterLab browser test runs too when a Chromium is installed; else it is skipped)
#   make test-browser  only the browser test (tests/browser), verbose
#   make test-portability  nbval of every notebook under 2 OpenBLAS threads with the SandyBridge kernel, and under Nehalem
#   make html        build the compendium as a static web site in build/html (offline, nbconvert)
#   make lab         JupyterLab at the repository root, opened on notebooks/00-summary.ipynb
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.bitlab-installed

# One BLAS thread everywhere: multistart optimisations are sensitive to round-off, and OpenBLAS results
# depend on its thread count, so notebooks must run with the same setting that produced their outputs.
export OPENBLAS_NUM_THREADS = 1
export OMP_NUM_THREADS = 1
export MKL_NUM_THREADS = 1
# progress bars off where outputs are stored or compared (their timings would change every run)
export BITLAB_PROGRESS ?= 0
# JupyterLab refuses to run as root unless told; containers and CI machines often run as root
LAB_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root,)

.PHONY: install reproduce test test-fast test-browser test-portability lab bench kernel clean html check-clean

# the venv's own python3 kernel spec carries the pinned BLAS setting: Lab, papermill and nbval kernels all get it.
# The lock pins every package, so pip installs it as it is (--no-deps, no resolution) and `pip check` then proves
# it complete. Byte-compiling stays: where PYTHONDONTWRITEBYTECODE is set, no first import would write the .pyc,
# and every kernel would compile IPython and the rest again (pip --no-compile made the kernel tests 2-3x slower).
$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps -r requirements.lock
	$(BIN)/python -m pip check --quiet --disable-pip-version-check
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 --display-name "Python 3" \
		--env OPENBLAS_NUM_THREADS 1 --env OMP_NUM_THREADS 1 --env MKL_NUM_THREADS 1 > /dev/null
	touch $(STAMP)

install: $(STAMP)

reproduce: $(STAMP)
	$(BIN)/bitlab reproduce

# pytest-xdist: one worker per core of the project's 2-core machines (TEST_WORKERS=0: serial, in one process).
# --dist loadfile runs each file whole in one worker: a notebook's cells in order in one kernel (nbval), a module's
# fixtures once; --no-loadscope-reorder hands the files out in collection order, where tests/conftest.py puts the
# longest first. Each worker starts its own kernels, from the same pinned python3 kernel spec. --durations=20: the
# 20 slowest tests.
TEST_WORKERS ?= 2
PYTEST_RUN := $(BIN)/python -m pytest -p no:cacheprovider -n $(TEST_WORKERS) --dist loadfile --no-loadscope-reorder \
	--durations=20

test: $(STAMP)
	$(PYTEST_RUN) tests notebooks bitlab --nbval --doctest-modules

test-fast: $(STAMP)
	$(PYTEST_RUN) tests bitlab --doctest-modules -m "not slow and not integration"

# the stored outputs must not depend on the BLAS thread count or kernel (issue 10): each variant gets its own
# kernel spec (the pinned python3 kernel's spec would override the environment)
# Every notebook, against its committed outputs, under one other BLAS setting at a time. The kernels are
# ones every x86-64 machine can run (AVX, SSE4.2); Haswell is not among them because it is the kernel
# OpenBLAS picks on the machines bitlab is developed on (AVX2), so it would repeat the default run.
PORTABLE_NOTEBOOKS := notebooks
# one variant per word, its settings joined by commas: with make test (1 thread, the native kernel) this covers
# 1 and 2 threads and two other kernels, in two runs instead of three
PORTABLE_VARIANTS  := OPENBLAS_NUM_THREADS=2,OPENBLAS_CORETYPE=SandyBridge OPENBLAS_CORETYPE=Nehalem
test-portability: $(STAMP)
	@for v in $(PORTABLE_VARIANTS); do BIN=$(BIN) .ci/nbval-variant $$(echo $$v | tr , ' ') -- $(PORTABLE_NOTEBOOKS) || exit 1; done

test-browser: $(STAMP)
	$(BIN)/python -m pytest tests/browser -p no:cacheprovider -v -rs

lab: $(STAMP)
	BITLAB_PROGRESS=1 $(BIN)/jupyter lab $(LAB_ROOT) --ServerApp.root_dir=. notebooks/00-summary.ipynb

html: $(STAMP)
	$(BIN)/python -m bitlab.runs.book build --out build/html

# after `make reproduce` on a clean clone: fail if anything but a real result changed
check-clean:
	$(BIN)/python .ci/check_clean.py

kernel: $(STAMP)
	$(BIN)/python -m ipykernel install --user --name bitlab --display-name "Python (bitlab)"

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf $(VENV) results/.tmp build
