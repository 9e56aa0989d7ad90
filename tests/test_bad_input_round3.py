"""Bad input, round three: errors before any work for sweeps and notebook 05a, bounds where cost explodes."""
import tracemalloc
import warnings

import numpy as np
import pytest

import bitlab
from bitlab.patterns import search
from bitlab.patterns.objective import RowObjective
from bitlab.runs import cli, single_run
from bitlab.runs import sweep as sw
from bitlab.runs.parameters import optimisation_result_name
from bitlab.vibration import energy


@pytest.fixture
def no_task_runs(monkeypatch):
    """Fail the test if a sweep's task is ever called (the refusal must come before any work)."""
    def boom(params):
        raise AssertionError(f"the task ran with {params}")
    monkeypatch.setitem(sw.TASKS, "energy", boom)
    monkeypatch.setitem(sw.TASKS, "optimise", boom)


# ---------------------------------------------------------------------- pure-Python sweeps
@pytest.mark.parametrize("task, grid, error, words", [
    ("energy", {"rpm": [150.0], "bogus": [1]}, ValueError, ["'bogus' is not a parameter of task 'energy'", "allowed"]),
    ("energy", {"rmp": [150.0]}, ValueError, ["'rmp'", "did you mean 'rpm'"]),
    ("optimise", {"n_inserts": [1]}, ValueError, ["n_inserts = 1", "[2, inf]"]),
    ("optimise", {"n_inserts": [4], "bogus": [1]}, ValueError, ["'bogus' is not a parameter of task 'optimise'"]),
    ("energy", {"rpm": []}, ValueError, ["grid['rpm'] is empty", "at least one value"]),
    ("energy", {"rpm": 150.0}, TypeError, ["grid['rpm'] = 150.0 is a float", "{'rpm': [150.0]}"]),
    ("energy", {"rpm": [150.0, -5.0]}, ValueError, ["run {'rpm': -5.0}", "rpm = -5.0", "(0, 1000]"]),
    ("energy", {"rpm": [150.0], "n_elements": [20]}, ValueError, ["n_elements = 20", "multiple of 16"]),
    ("energy", {"rpm": [150.0], "motion": ["sideways"]}, ValueError, ["motion = 'sideways'", "lateral"]),
    ("energy", {"n_inserts": [20]}, ValueError, ["needs 'rpm'"]),
    ("energy", [150.0], TypeError, ["grid = [150.0] is a list", "dict"]),
])
def test_sweep_refuses_bad_grids_before_any_folder_or_run(tmp_path, no_task_runs, task, grid, error, words):
    with pytest.raises(error) as info:
        sw.sweep(task, grid, out=tmp_path / "o")
    assert all(w in str(info.value) for w in words), str(info.value)
    assert not (tmp_path / "o").exists()                       # no folder, no sweep.csv reporting success


def test_sweep_accepts_good_energy_runs(tmp_path):
    df = sw.sweep("energy", {"rpm": [150.0], "n_inserts": [4, 20]}, fixed={"motion": "axial"})
    assert list(df["status"]) == ["ok", "ok"]
    assert df["energy_rms_j"][1] == pytest.approx(0.02126, abs=5e-6)   # the docstring's even row of 20


# ---------------------------------------------------------------------- notebook 05a's result_dir
def test_check_result_dir(tmp_path):
    params = bitlab.runs.parameters.optimisation_parameters(n_inserts=6)
    assert single_run.check_result_dir("", params) == ""
    assert single_run.check_result_dir(tmp_path / "new" / "deeper", params) == str(tmp_path / "new" / "deeper")
    assert not (tmp_path / "new").exists()                       # checked, not created
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(ValueError, match="result_dir .*a_file is a file, not a folder"):
        single_run.check_result_dir(str(tmp_path / "a_file"), params)
    with pytest.raises(ValueError, match="is a file, not a folder"):
        single_run.check_result_dir(str(tmp_path / "a_file" / "below"), params)
    with pytest.raises(ValueError, match="result_dir /proc/bitlab-results.*cannot"):   # unwritable, even for root
        single_run.check_result_dir("/proc/bitlab-results", params)
    (tmp_path / optimisation_result_name(params)).mkdir()
    with pytest.raises(ValueError, match="file name .* is a folder there"):
        single_run.check_result_dir(tmp_path, params)
    with pytest.raises(TypeError, match="result_dir = 5 is an int"):
        single_run.check_result_dir(5, params)


def test_notebook_05a_refuses_a_file_as_result_dir_in_its_first_cell(tmp_path):
    import papermill

    from bitlab import paths
    (tmp_path / "taken").write_text("not a folder")
    nb = paths.NOTEBOOKS / "05a-one-optimisation.ipynb"
    with pytest.raises(papermill.PapermillExecutionError) as info:
        papermill.execute_notebook(str(nb), str(tmp_path / "out.ipynb"), cwd=str(paths.NOTEBOOKS), progress_bar=False,
                                   parameters=dict(n_inserts=6, budget="quick", result_dir=str(tmp_path / "taken")))
    assert info.value.ename == "ValueError" and "is a file, not a folder" in info.value.evalue
    import nbformat
    out = nbformat.read(str(tmp_path / "out.ipynb"), as_version=4)
    code = [c for c in out.cells if c.cell_type == "code"]
    failed = [i for i, c in enumerate(code) if any(o.get("output_type") == "error" for o in c.outputs)]
    assert failed == [2] and "single_run.check_result_dir" in code[2].source   # the first cell after the parameters
    assert all(c.execution_count is None for c in code[3:])                    # no optimisation ran


# ---------------------------------------------------------------------- memory of energy_rms_batch
def test_energy_rms_batch_memory_is_bounded_per_chunk():
    s = bitlab.thesis_drillstring()
    rng = np.random.default_rng(0)
    rows = np.sort(rng.uniform(0.0, 360.0, (4 * energy.BATCH_ROWS, 20)), axis=1)
    energy.energy_rms_batch(s, "axial", rows[:8], 150.0)           # build and cache the model first
    peaks = {}
    for n in (energy.BATCH_ROWS, 4 * energy.BATCH_ROWS):
        tracemalloc.start()
        out = energy.energy_rms_batch(s, "axial", rows[:n], 150.0)
        peaks[n] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    assert out.shape == (4 * energy.BATCH_ROWS,) and np.all(out > 0)
    per_row = (peaks[4 * energy.BATCH_ROWS] - peaks[energy.BATCH_ROWS]) / (3 * energy.BATCH_ROWS)
    assert per_row < 2000                                            # bytes per extra row: the rows and results only
    assert peaks[energy.BATCH_ROWS] + per_row * 1e5 < 0.25e9         # 1e5 rows of 20 inserts: well within 1 GB
    chunk = energy.energy_rms_batch(s, "axial", rows[:3], 150.0)
    assert np.allclose(out[:3], chunk, rtol=1e-12)                   # chunked, same numbers


# ---------------------------------------------------------------------- long searches announced
def test_evaluation_estimates_bound_the_evaluations_spent():
    s = bitlab.thesis_drillstring()
    for method, n in (("de", 6), ("de", 12), ("best", 6)):
        r = bitlab.optimise_row(s, "axial", n, 150.0, method=method, budget="quick")
        est = search.estimated_evaluations(n, method, "quick")
        assert r.evaluations <= est and (method != "de" or r.evaluations == est)
    assert search.estimated_evaluations(400, "de", "quick") == 61 * 4096    # 8 x 399 rounded up to 2**12


class Stop(Exception):
    pass


def test_a_very_long_search_warns_before_it_starts():
    s = bitlab.thesis_drillstring()
    calls = []

    def stop(evaluations, best):
        calls.append(evaluations)
        raise Stop

    with pytest.warns(UserWarning, match=r"estimated at up to about \d+ min \(249,856 evaluations") as rec:
        with pytest.raises(Stop):
            bitlab.optimise_row(s, "axial", 400, 150.0, budget="quick", min_gap_deg=0.5, method="de", callback=stop)
    assert len(rec) == 1 and len(calls) == 1                        # warned, then stopped at the first evaluation
    obj = RowObjective(s, "axial", 400, 150.0, 0.01, 2.0, 0.5)
    seconds, evaluations, per_row = search.estimate_seconds(obj, "de", "quick")
    assert seconds == pytest.approx(evaluations * per_row) and seconds > search.LONG_SEARCH_S
    assert obj.evaluations == 0                                      # the timing is not counted


def test_an_ordinary_search_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = bitlab.optimise_row(bitlab.thesis_drillstring(), "axial", 6, 150.0, budget="quick")
    assert round(r.reduction_pct) == 28


# ---------------------------------------------------------------------- bitlab optimise on refined meshes
def test_optimise_warns_of_point_impulses_on_a_refined_mesh(capsys):
    argv = ["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "150", "--budget", "quick", "--method", "de"]
    assert cli.main(argv + ["--elements", "32"]) == 0
    err = capsys.readouterr().err
    assert "--elements 32 with point impulses" in err and "no mesh limit" in err and "--pulse-s arc" in err
    params = {"pulse_s": 0.0}
    assert cli.mesh_warning(params, 16) is None and cli.mesh_warning({"pulse_s": "arc"}, 1024) is None
    assert "--elements 1024" in cli.mesh_warning(params, 1024)
