"""Sweeps: the CLI, safe reruns, failures, dask against local, pure-Python sweeps."""
import json

import nbformat
import numpy as np
import pandas as pd
import pytest

import bitlab
from bitlab.runs import cli
from bitlab.runs import sweep


def tiny_notebook(path):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    params = nbformat.v4.new_code_cell("x = 1\ny = 2.0\nresult_dir = ''")
    params.metadata["tags"] = ["parameters"]
    body = nbformat.v4.new_code_cell(
        "import json, pathlib\n"
        "if x == 13:\n    raise ValueError('x = 13 is unlucky')\n"
        "pathlib.Path(result_dir).mkdir(parents=True, exist_ok=True)\n"
        "(pathlib.Path(result_dir) / 'result.json').write_text(json.dumps({'result': {'product': x * y}}))")
    nb.cells = [params, body]
    nbformat.write(nb, path)
    return path


@pytest.fixture
def nb(tmp_path):
    return tiny_notebook(tmp_path / "tiny.ipynb")


def test_parse_grid_and_product():
    g = sweep.parse_grid(["rpm=60,75.5", "motion=lateral,axial", "n=6"])
    assert g == {"rpm": [60, 75.5], "motion": ["lateral", "axial"], "n": [6]}
    assert len(sweep.grid_product(g)) == 4
    for bad in (["rpm"], ["rpm="], ["1x=3"], ["a=1", "a=2"]):
        with pytest.raises(ValueError, match="--grid"):
            sweep.parse_grid(bad)


def test_local_sweep_writes_runs_and_table_and_skips_on_rerun(nb, tmp_path):
    out = tmp_path / "out"
    s = sweep.sweep_notebook(nb, {"x": [2, 3], "y": [0.5, 4.0]}, workers=2, out=out, progress=False)
    assert (s.ok, s.failed, s.skipped) == (4, 0, 0)
    runs = sorted(p for p in (out / "tiny").iterdir() if p.is_dir())
    assert len(runs) == 4
    for r in runs:
        prov = json.loads((r / "provenance.json").read_text())
        assert prov["status"] == "ok" and prov["bitlab_version"] == bitlab.__version__
        assert {"git_revision", "packages", "start", "end", "parameters"} <= set(prov)
        assert (r / "tiny.ipynb").exists() and (r / "result.json").exists()
    table = pd.read_csv(out / "tiny" / "sweep.csv")
    assert len(table) == 4
    assert np.allclose(table["result.product"], table["param.x"] * table["param.y"])
    again = sweep.sweep_notebook(nb, {"x": [2, 3], "y": [0.5, 4.0]}, workers=2, out=out, progress=False)
    assert (again.ok, again.skipped) == (0, 4)
    (runs[0] / "provenance.json").unlink()            # as if that run had been killed
    third = sweep.sweep_notebook(nb, {"x": [2, 3], "y": [0.5, 4.0]}, workers=1, out=out, progress=False)
    assert (third.ok, third.skipped) == (1, 3)


def test_failing_run_is_recorded_and_does_not_stop_the_others(nb, tmp_path):
    s = sweep.sweep_notebook(nb, {"x": [13, 4]}, out=tmp_path / "o", progress=False)
    assert (s.ok, s.failed) == (1, 1)
    bad = s.table[s.table["status"] == "failed"].iloc[0]
    assert "unlucky" in bad["error"]
    # a rerun retries the failed run only
    again = sweep.sweep_notebook(nb, {"x": [13, 4]}, out=tmp_path / "o", progress=False)
    assert (again.ok, again.failed, again.skipped) == (0, 1, 1)


def test_dask_local_cluster_matches_local_executor(nb, tmp_path):
    pytest.importorskip("dask.distributed")
    grid = {"x": [2, 5], "y": [1.5]}
    a = sweep.sweep_notebook(nb, grid, workers=2, out=tmp_path / "local", progress=False)
    b = sweep.sweep_notebook(nb, grid, workers=2, out=tmp_path / "dask", scheduler="local", progress=False)
    cols = ["run", "status", "param.x", "param.y", "result.product"]
    pd.testing.assert_frame_equal(a.table[cols].sort_values("run").reset_index(drop=True),
                                  b.table[cols].sort_values("run").reset_index(drop=True))


def test_parameters_are_validated_before_any_kernel(tmp_path):
    with pytest.raises(ValueError, match="rpm"):
        sweep.sweep_notebook("05", {"rpm": [60, -1]}, out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="'speed' is not in"):
        sweep.sweep_notebook("05", {"speed": [60]}, out=tmp_path, progress=False)
    assert not any(tmp_path.rglob("provenance.json"))


def test_cli_sweep_and_bad_arguments(nb, tmp_path, capsys):
    rc = cli.main(["sweep", str(nb), "--grid", "x=3", "-p", "y=2", "--out", str(tmp_path / "c"), "--no-progress"])
    assert rc == 0
    assert "1 ran" in capsys.readouterr().out
    for argv, word in ((["sweep", str(nb), "--grid", "x"], "--grid"),
                       (["sweep", "nonexistent-notebook"], "NOTEBOOK"),
                       (["sweep", str(nb), "--workers", "0"], "--workers"),
                       (["optimise", "--motion", "axial", "--inserts", "50", "--rpm", "60"], "--inserts * --min-gap"),
                       (["optimise", "--motion", "sideways", "--inserts", "6", "--rpm", "60"], "--motion"),
                       (["frobnicate"], "invalid choice")):
        with pytest.raises(SystemExit) as exc:
            cli.main(argv)
        assert exc.value.code == 2
        assert word in capsys.readouterr().err


def test_cli_optimise_json(capsys):
    assert cli.main(["optimise", "--motion", "torsional", "--inserts", "6", "--rpm", "90", "--method", "ga", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    direct = bitlab.optimise_row(bitlab.thesis_drillstring(), "torsional", 6, 90.0, method="ga")
    assert out["reduction_pct"] == pytest.approx(direct.reduction_pct, rel=1e-12)
    assert set(out["cross_speed_change_pct"]) == {"60", "90", "150"}


def test_pure_python_sweep_energy_matches_direct_calls_and_dask():
    grid = {"motion": ["axial", "lateral"], "rpm": [60.0, 150.0], "n_inserts": [6]}
    local = sweep.sweep("energy", grid)
    s = bitlab.thesis_drillstring()
    for _, r in local.iterrows():
        assert r["energy_rms_j"] == pytest.approx(bitlab.energy_rms(s, r["motion"], bitlab.even_row(6), r["rpm"]), rel=1e-12)
    pytest.importorskip("dask.distributed")
    remote = sweep.sweep("energy", grid, workers=2, scheduler="local")
    pd.testing.assert_frame_equal(local, remote)


def test_pure_python_sweep_refuses_a_bad_row_before_any_run(monkeypatch):
    calls = []
    monkeypatch.setitem(sweep.TASKS, "optimise", lambda params: calls.append(params) or {})
    with pytest.raises(ValueError, match=r"run \{.*'n_inserts': 50.*\}: n_inserts \* min_gap_deg = 50 \* 9 exceeds 360"):
        sweep.sweep("optimise", {"motion": ["axial"], "n_inserts": [6, 50], "rpm": [60.0], "method": ["ga"]})
    assert calls == []                                  # not even the good row ran


def test_pure_python_sweep_records_failures():
    df = sweep.sweep(failing_task, {"x": [1, 13]})
    assert list(df["status"]) == ["ok", "failed"] and "x = 13 is unlucky" in df["error"].iloc[1]


def failing_task(params):
    if params["x"] == 13:
        raise ValueError("x = 13 is unlucky")
    return {"y": params["x"]}


def test_sweep_kernels_use_encrypted_transport(nb, tmp_path):
    """The kernels of a sweep talk over Unix sockets (no TCP port race, no "TCP without encryption" warning)."""
    import subprocess
    import sys
    code = ("import sys; from bitlab.runs import sweep; "
            "s = sweep.sweep_notebook(sys.argv[1], {'x': [2]}, workers=1, out=sys.argv[2], progress=False); "
            "print(s.ok)")
    r = subprocess.run([sys.executable, "-c", code, str(nb), str(tmp_path / "out")], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().endswith("1")
    assert "without encryption" not in r.stderr
