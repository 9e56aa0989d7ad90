import numpy as np
import pytest

import bitlab
from bitlab import paths


@pytest.fixture(scope="session")
def thesis():
    return bitlab.thesis_drillstring()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture
def own_output_dir(tmp_path, monkeypatch):
    """``$BITLAB_OUTPUT_DIR`` in the test's temporary folder, for the kernels it starts too: a notebook run by a
    test (papermill) writes its figures there, not into ``build/outputs``, where nbval's run of the same notebook
    writes the same files, under pytest-xdist maybe at the same moment in the other worker."""
    out = tmp_path / "outputs"
    monkeypatch.setenv(paths.OUTPUT_ENV, str(out))
    return out


# ------------------------------------------------------------------- pytest-xdist: the longest files first
# `make test` runs two pytest-xdist workers with --dist loadfile: a file runs whole in one worker (a notebook's
# cells in order in one kernel, as nbval needs; a module's fixtures made once), and --no-loadscope-reorder: files
# are handed out in collection order. Here the longest files come first, so that they start at once on separate
# workers and the short ones fill in at the end (longest processing time first); in the collection order the long
# notebooks 08 and 11 come last and can meet in one worker. Seconds: one serial `make test` on the project's
# 2-core machine (sum over the file's tests). A file not listed counts as short; a stale figure costs balance,
# never a result. A serial run keeps the collection order.
LONGEST_FILES = {
    "notebooks/11-conclusions-and-future-work.ipynb": 315,
    "notebooks/08-bit-dynamics-and-bearing-design.ipynb": 180,
    "notebooks/10-experimental-set-up.ipynb": 72,
    "notebooks/05-excitation-objective-and-optimisation.ipynb": 71,
    "notebooks/06-optimisation-results.ipynb": 45,
    "notebooks/06a-converged-and-physical-models.ipynb": 22,
    "tests/test_interruptions.py": 60,
    "tests/test_papermill.py": 20,
    "tests/test_steady_engine.py": 47,
    "tests/test_sweep.py": 35,
    "tests/test_sweep_faults.py": 30,
    "tests/test_warm_kernels.py": 30,
    "tests/test_search_record.py": 24,
    "tests/test_bad_input_round3.py": 22,
    "tests/browser/test_lab.py": 23,
    "tests/test_relocation.py": 19,
    "notebooks/00-summary.ipynb": 18,
    "tests/test_search_evidence.py": 12,
}


#: Files whose tests start kernels, worker processes or signals, or drive a browser: marker ``integration``
#: (with every notebook and everything in tests/browser). ``pytest -m "not integration"`` runs the package alone.
INTEGRATION_FILES = {"tests/test_interruptions.py", "tests/test_papermill.py", "tests/test_sweep.py",
                     "tests/test_sweep_faults.py", "tests/test_warm_kernels.py", "tests/test_publication.py",
                     "tests/test_book_offline.py", "tests/test_packaging.py", "tests/test_notebook_metadata.py"}
#: Tests of other files that take more than about 5 s on the project's 2-core machine, or start a kernel or
#: processes: marker ``slow`` (``make test-fast`` leaves out both markers; ``make test`` runs everything).
SLOW_TESTS = {"tests/test_relocation.py::test_seeds_agree_on_a_representative_case",
              "tests/test_steady_engine.py::test_engine_matches_fourier_series_256_elements",
              "tests/test_bad_input_round3.py::test_a_very_long_search_warns_before_it_starts",
              "tests/test_bad_input_round3.py::test_notebook_05a_refuses_a_file_as_result_dir_in_its_first_cell",
              "tests/test_search_evidence.py::test_summary_converged_verdicts_follow_the_stored_runs",
              "tests/test_search_evidence.py::test_two_processes_give_the_serial_chapter6_runs_to_the_last_bit",
              "tests/test_cli_excitation.py::test_papermill_05a_vibration_part_with_arc_pulses",
              "tests/test_energy.py::test_lsim_reference_converges_to_closed_form",
              "tests/test_budget_auto.py::test_auto_reaches_the_best_known_row_where_the_normal_budget_does_not"}


def _add_markers(items):
    for item in items:
        path, _, name = item.nodeid.partition("::")
        if path.endswith(".ipynb"):
            item.add_marker(pytest.mark.integration)
            item.add_marker(pytest.mark.slow)
        elif path in INTEGRATION_FILES or path.startswith("tests/browser/"):
            item.add_marker(pytest.mark.integration)
        if f"{path}::{name.split('[', 1)[0]}" in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)


def pytest_collection_modifyitems(config, items):
    _add_markers(items)
    if not hasattr(config, "workerinput"):          # not a pytest-xdist worker
        return
    # a stable sort: each file's tests stay together and in their order; every worker sorts the same way
    items.sort(key=lambda item: -LONGEST_FILES.get(item.nodeid.split("::", 1)[0], 0))


# ---------------------------------------------------------------------- runs write only where they are told
def _tracked_changes():
    import subprocess
    from bitlab import paths
    try:
        out = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=paths.ROOT,
                             capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout if out.returncode == 0 else None


def pytest_sessionstart(session):
    if hasattr(session.config, "workerinput"):      # pytest-xdist: the controller checks the whole run
        return
    session.config._bitlab_tree_before = _tracked_changes()


def pytest_sessionfinish(session, exitstatus):
    """Fail the run when tests or nbval changed a tracked file or left an unignored file in the repository.

    Under pytest-xdist only the controller checks, before the workers start and after they have all finished: a
    worker's own check would see the other worker's files mid-run, and the controller ignores a worker's status."""
    before = getattr(session.config, "_bitlab_tree_before", None)
    after = _tracked_changes()
    if before is None or after is None or before == after:
        return
    new = sorted(set(after.splitlines()) - set(before.splitlines()))
    if new:
        print("\nbitlab: this test run wrote into the repository (runs must write only into build/outputs or a "
              "temporary folder):\n  " + "\n  ".join(new))
        session.exitstatus = 1
