"""Notebooks 05 and 05a as papermill-parameterised runs.

Notebook 05 walks through chapter 5 and ends with one optimisation; notebook 05a is that optimisation alone, the
notebook sweeps run. Both declare the same parameters and write the same record, so a full run with other
parameters is made of 05a (seconds), and notebook 05's parameters are checked through its validation cell, which
stops a bad run before any study (its full default run is nbval's)."""
import json
import time

import numpy as np
import papermill
import pytest

import bitlab
from bitlab import paths

NB = paths.NOTEBOOKS / "05-excitation-objective-and-optimisation.ipynb"
NB_05A = paths.NOTEBOOKS / "05a-one-optimisation.ipynb"
# the runs' figures go to the test's temporary folder, not to build/outputs where nbval writes notebook 05's
pytestmark = pytest.mark.usefixtures("own_output_dir")


def test_notebooks_05_and_05a_declare_the_same_parameters():
    """What a papermill run of 05a checks holds for 05: each of 05's parameters, with its type and default, is one
    of 05a's (05a adds the excitation's ``part`` and ``pulse_shape``)."""
    def declared(nb):
        return {k: (v["inferred_type_name"], v["default"]) for k, v in papermill.inspect_notebook(str(nb)).items()}
    d05, d05a = declared(NB), declared(NB_05A)
    assert {k: d05a.get(k) for k in d05} == d05
    assert set(d05a) - set(d05) == {"part", "pulse_shape"}
    assert {"motion", "n_inserts", "rpm", "method", "seed", "min_gap_deg", "result_dir"} <= set(d05)


def test_papermill_run_with_other_parameters_writes_a_checked_result(tmp_path):
    params = dict(motion="torsional", n_inserts=6, rpm=[60.0, 90.0], method="polish", seed=4, budget="quick",
                  min_gap_deg=12.0, result_dir=str(tmp_path))
    papermill.execute_notebook(str(NB_05A), str(tmp_path / "out.ipynb"), parameters=params,
                               cwd=str(paths.NOTEBOOKS), kernel_name="python3", progress_bar=False)
    files = list(tmp_path.glob("*.json"))
    assert len(files) == 1
    rec = json.loads(files[0].read_text())
    assert rec["parameters"]["motion"] == "torsional" and rec["parameters"]["rpm"] == [60.0, 90.0]
    assert rec["parameters"]["min_gap_deg"] == 12.0
    assert rec["provenance"]["bitlab_version"] == bitlab.__version__
    assert len(rec["provenance"]["git_revision"]) >= 7
    res = rec["result"]
    angles = np.array(res["angles_deg"])
    assert angles[0] == 0.0 and np.all(np.diff(np.r_[angles, 360.0]) >= 12.0 - 1e-7)
    # the recorded reduction is what bitlab computes for the recorded row, independently of the notebook
    s = bitlab.thesis_drillstring()
    e = np.mean([bitlab.energy_rms(s, "torsional", angles, r) for r in (60.0, 90.0)])
    e0 = np.mean([bitlab.energy_rms(s, "torsional", bitlab.even_row(6), r) for r in (60.0, 90.0)])
    assert res["reduction_pct"] == pytest.approx(100 * (1 - e / e0), abs=5e-5)   # stored to 1e-4 pp
    assert res["reduction_pct"] > 0


def test_papermill_bad_parameter_is_a_clear_error(tmp_path):
    with pytest.raises(papermill.PapermillExecutionError, match=r"rpm = -5"):
        papermill.execute_notebook(str(NB), str(tmp_path / "bad.ipynb"), parameters=dict(rpm=-5.0),
                                   cwd=str(paths.NOTEBOOKS), kernel_name="python3", progress_bar=False)


@pytest.mark.parametrize("name, value, meant", [("speed", 90.0, "seed"), ("mode", "lateral", "motion")])
def test_papermill_parameter_the_notebook_does_not_declare_is_refused(tmp_path, name, value, meant):
    """papermill only warns about ``-p speed 90`` (or the old ``-p mode lateral``); the notebook refuses it before
    any long work, naming the parameter meant."""
    t0 = time.perf_counter()
    with pytest.raises(papermill.PapermillExecutionError, match=rf"'{name}' is not declared.*did you mean '{meant}'"):
        papermill.execute_notebook(str(NB), str(tmp_path / "typo.ipynb"), parameters={name: value},
                                   cwd=str(paths.NOTEBOOKS), kernel_name="python3", progress_bar=False)
    assert time.perf_counter() - t0 < 30          # stopped in the validation cell, not after the optimisation
    assert not list(tmp_path.glob("*.json"))
