"""Sweeps under faults (issue 14): real processes killed by their own PIDs, corrupt files, concurrent sweeps.

Most tests use the pure-Python path (:func:`bitlab.runs.sweep.sweep`) with the tiny task :func:`probe`,
so that they take seconds; one test runs the notebook path through the command line.
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import nbformat
import pandas as pd
import pytest

from bitlab.runs import cli, executors, store
from bitlab.runs import sweep as sw
from bitlab.runs.parameters import (declared_and_injected, optimisation_parameters, optimisation_result_name,
                                    refuse_undeclared_parameters, slug)

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc, uses fork")
TESTS = Path(__file__).resolve().parent
ENV = "BITLAB_FAULT_DIR"


def probe(params):
    """Tiny task: note our PID in $BITLAB_FAULT_DIR/started-<x>.pid, hang while hang-<x> exists, return x**2."""
    d = Path(os.environ[ENV])
    with open(d / f"started-{params['x']}.pid", "a") as fh:      # one line per start
        fh.write(f"{os.getpid()}\n")
    t_end = time.monotonic() + 60.0
    while (d / f"hang-{params['x']}").exists() and time.monotonic() < t_end:
        time.sleep(0.02)
    time.sleep(params.get("sleep", 0.0))
    if params["x"] == 13:
        raise ValueError("x = 13 is unlucky")
    return {"square": params["x"] ** 2}


def alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie or a missing /proc entry counts as dead)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")


def wait_for(predicate, timeout=20.0, step=0.02):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return time.monotonic() - t0
        time.sleep(step)
    raise AssertionError(f"condition not met within {timeout} s")


def pid_of(d: Path, x) -> int:
    f = d / f"started-{x}.pid"
    wait_for(lambda: f.exists() and f.read_text().endswith("\n"))
    return int(f.read_text().split()[0])


@pytest.fixture
def fault_dir(tmp_path, monkeypatch):
    d = tmp_path / "faults"
    d.mkdir()
    monkeypatch.setenv(ENV, str(d))
    return d


PARENT = """
import json, sys
sys.path.insert(0, {tests!r})
from test_sweep_faults import probe
from bitlab.runs.sweep import sweep
df = sweep(probe, {{"x": [1, 2, 3, 4]}}, workers=2, out=sys.argv[1], fixed={{"sleep": float(sys.argv[2])}})
print(json.dumps({{"interrupted": df.attrs["interrupted"], "status": list(df["status"])}}))
"""


def start_parent(tmp_path, fault_dir, out, sleep):
    script = tmp_path / "parent.py"
    script.write_text(PARENT.format(tests=str(TESTS)))
    env = dict(os.environ, **{ENV: str(fault_dir)}, OPENBLAS_NUM_THREADS="1")
    return subprocess.Popen([sys.executable, str(script), str(out), str(sleep)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)   # its own group, as a shell job


# ---------------------------------------------------------------------- killed worker
def test_killed_worker_costs_only_its_own_run(tmp_path, fault_dir):
    (fault_dir / "hang-2").touch()
    killed = {}

    def killer():
        killed["pid"] = pid_of(fault_dir, 2)
        os.kill(killed["pid"], signal.SIGKILL)           # as the out-of-memory killer would
        (fault_dir / "hang-2").unlink()

    t = threading.Thread(target=killer)
    t.start()
    df = sw.sweep(probe, {"x": [1, 2, 3, 4, 5]}, workers=2, out=tmp_path / "o", fixed={"sleep": 0.1})
    t.join()
    by_x = df.set_index("x")
    assert list(by_x["status"]) == ["ok", "failed", "ok", "ok", "ok"]
    err = by_x.loc[2, "error"]
    assert "SIGKILL" in err and str(killed["pid"]) in err
    assert (by_x.drop(2)["square"] == by_x.drop(2).index ** 2).all()
    rec = json.loads((tmp_path / "o" / "probe" / by_x.loc[2, "run"] / "provenance.json").read_text())
    assert rec["status"] == "failed" and "SIGKILL" in rec["error"]
    assert not alive(killed["pid"])
    # the table on disk is this sweep's, and a rerun does the failed run only
    assert list(pd.read_csv(tmp_path / "o" / "probe" / "sweep.csv")["status"]) == list(df["status"])
    again = sw.sweep(probe, {"x": [1, 2, 3, 4, 5]}, workers=2, out=tmp_path / "o", fixed={"sleep": 0.1})
    assert list(again["action"]) == ["reused", "ran", "reused", "reused", "reused"]
    assert (again["status"] == "ok").all() and again.set_index("x").loc[2, "square"] == 4


def test_cli_notebook_sweep_with_a_killed_worker(tmp_path, fault_dir, capsys):
    """The notebook path: SIGKILL the worker running papermill; its kernel goes too, the other run is kept."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    params = nbformat.v4.new_code_cell("x = 1\nresult_dir = ''")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(
        "import json, os, pathlib, time\n"
        "d = pathlib.Path(os.environ['BITLAB_FAULT_DIR'])\n"
        "if x == 2:\n"
        "    (d / 'kernel.json').write_text(json.dumps({'kernel': os.getpid(), 'worker': os.getppid()}))\n"
        "    time.sleep(60)\n"
        "(pathlib.Path(result_dir) / 'result.json').write_text(json.dumps({'result': {'twice': 2 * x}}))")]
    nbformat.write(nb, tmp_path / "probe.ipynb")
    pids = {}

    def killer():
        f = fault_dir / "kernel.json"
        wait_for(lambda: f.exists() and f.read_text().endswith("}"), timeout=60)
        pids.update(json.loads(f.read_text()))
        os.kill(pids["worker"], signal.SIGKILL)

    t = threading.Thread(target=killer)
    t.start()
    rc = cli.main(["sweep", str(tmp_path / "probe.ipynb"), "--grid", "x=1,2", "--workers", "2",
                   "--out", str(tmp_path / "o"), "--no-progress"])
    t.join()
    err = capsys.readouterr().err
    assert rc == 1
    assert "failed: x=2" in err and "SIGKILL" in err and str(pids["worker"]) in err
    table = pd.read_csv(tmp_path / "o" / "probe" / "sweep.csv")
    assert list(table["status"]) == ["ok", "failed"] and table["result.twice"].iloc[0] == 2
    seconds = wait_for(lambda: not alive(pids["kernel"]), timeout=10)
    print(f"kernel gone {seconds:.2f} s after the table was written")


# ---------------------------------------------------------------------- killed parent
def test_killed_parent_takes_its_workers_along(tmp_path, fault_dir):
    for x in (1, 2, 3, 4):
        (fault_dir / f"hang-{x}").touch()
    out = tmp_path / "o"
    parent = start_parent(tmp_path, fault_dir, out, 0.0)
    workers = [pid_of(fault_dir, 1), pid_of(fault_dir, 2)]
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    t0 = time.monotonic()
    wait_for(lambda: not any(alive(p) for p in workers), timeout=5.0)
    print(f"workers gone {time.monotonic() - t0:.3f} s after the parent's SIGKILL")
    time.sleep(0.5)
    assert not (fault_dir / "started-3.pid").exists() and not (fault_dir / "started-4.pid").exists()
    for x in (1, 2, 3, 4):
        (fault_dir / f"hang-{x}").unlink()
    df = sw.sweep(probe, {"x": [1, 2, 3, 4]}, workers=2, out=out, fixed={"sleep": 0.0})   # the lock is free
    assert list(df["action"]) == ["ran"] * 4 and (df["status"] == "ok").all()
    assert df["note"].isna().all()          # the killed runs left no record that could pass for a result


def test_die_with_parent_exits_a_reparented_process():
    code = ("import os, sys, time\nfrom bitlab.pool import die_with_parent\n"
            "die_with_parent(os.getpid() + 10**7)\ntime.sleep(30)\n")
    t0 = time.monotonic()
    rc = subprocess.run([sys.executable, "-c", code], timeout=30).returncode
    assert rc == 70 and time.monotonic() - t0 < 20


# ---------------------------------------------------------------------- corrupt files
def test_truncated_or_edited_result_is_redone_and_reported(tmp_path, fault_dir):
    grid = {"x": [1, 2, 3]}
    first = sw.sweep(probe, grid, workers=2, out=tmp_path / "o")
    runs = tmp_path / "o" / "probe"
    r1, r2 = runs / first["run"][0] / "result.json", runs / first["run"][1] / "result.json"
    r1.write_bytes(r1.read_bytes()[:7])                                     # truncated
    r2.write_text(json.dumps({"result": {"square": 999}}))                  # edited, valid JSON
    again = sw.sweep(probe, grid, workers=2, out=tmp_path / "o")
    assert list(again["action"]) == ["ran", "ran", "reused"]
    assert all("result.json was changed or truncated" in n for n in again["note"][:2])
    assert list(again["square"]) == [1, 4, 9] and (again["status"] == "ok").all()


def test_corrupt_provenance_in_and_outside_the_grid(tmp_path, fault_dir):
    sw.sweep(probe, {"x": [1, 2]}, workers=2, out=tmp_path / "o")
    runs = tmp_path / "o" / "probe"
    (runs / "x=1" / "provenance.json").write_text('{"status": "ok", "param')    # in the grid: redone
    (runs / "x=99").mkdir()
    (runs / "x=99" / "provenance.json").write_text("{not json")                  # outside: reported, ignored
    df = sw.sweep(probe, {"x": [1, 2]}, workers=2, out=tmp_path / "o")
    assert list(df["x"]) == [1, 2] and list(df["action"]) == ["ran", "reused"]
    assert "provenance.json is not a readable record" in df["note"][0]
    assert len(df.attrs["warnings"]) == 1 and "x=99" in df.attrs["warnings"][0]
    assert len(pd.read_csv(runs / "sweep.csv")) == 2


def test_table_lists_this_grids_runs_only(tmp_path, fault_dir):
    sw.sweep(probe, {"x": [1, 2]}, workers=2, out=tmp_path / "o")
    df = sw.sweep(probe, {"x": [3]}, workers=2, out=tmp_path / "o")
    table = pd.read_csv(tmp_path / "o" / "probe" / "sweep.csv")
    assert list(table["x"]) == [3] == list(df["x"])


# ---------------------------------------------------------------------- concurrent sweeps
def test_second_sweep_on_one_folder_refuses_naming_folder_and_pid(tmp_path, fault_dir):
    (fault_dir / "hang-1").touch()
    out = tmp_path / "o"
    parent = start_parent(tmp_path, fault_dir, out, 0.0)
    pid_of(fault_dir, 1)
    with pytest.raises(store.FolderLocked, match=rf"{out / 'probe'}.*PID {parent.pid}"):
        sw.sweep(probe, {"x": [1, 2, 3, 4]}, workers=2, out=out, fixed={"sleep": 0.0})
    (fault_dir / "hang-1").unlink()
    assert parent.wait(30) == 0
    df = sw.sweep(probe, {"x": [1, 2, 3, 4]}, workers=2, out=out, fixed={"sleep": 0.0})
    assert list(df["action"]) == ["reused"] * 4
    assert [len((fault_dir / f"started-{x}.pid").read_text().split()) for x in (1, 2, 3, 4)] == [1] * 4


# ---------------------------------------------------------------------- SIGINT
def test_sigint_waits_for_runs_in_flight_then_writes_the_table(tmp_path, fault_dir):
    out = tmp_path / "o"
    parent = start_parent(tmp_path, fault_dir, out, 1.5)
    workers = [pid_of(fault_dir, 1), pid_of(fault_dir, 2)]
    os.killpg(parent.pid, signal.SIGINT)                  # Ctrl-C: the whole job, workers included
    stdout, stderr = parent.communicate(timeout=30)
    assert parent.returncode == 0, stderr
    assert json.loads(stdout) == {"interrupted": True, "status": ["ok", "ok", "not run", "not run"]}
    table = pd.read_csv(out / "probe" / "sweep.csv")
    assert list(table["status"]) == ["ok", "ok", "not run", "not run"] and list(table["square"][:2]) == [1, 4]
    assert not (fault_dir / "started-3.pid").exists()
    assert not any(alive(p) for p in workers)


def test_second_sigint_stops_runs_in_flight(tmp_path, fault_dir):
    for x in (1, 2):
        (fault_dir / f"hang-{x}").touch()
    out = tmp_path / "o"
    parent = start_parent(tmp_path, fault_dir, out, 0.0)
    workers = [pid_of(fault_dir, 1), pid_of(fault_dir, 2)]
    os.killpg(parent.pid, signal.SIGINT)
    time.sleep(0.5)
    os.killpg(parent.pid, signal.SIGINT)
    stdout, _ = parent.communicate(timeout=20)
    assert json.loads(stdout)["status"] == ["failed", "failed", "not run", "not run"]
    table = pd.read_csv(out / "probe" / "sweep.csv")
    assert table["error"][:2].str.contains("interrupted").all()
    assert not any(alive(p) for p in workers)


# ---------------------------------------------------------------------- rerun policy
def test_rerun_policies(tmp_path, fault_dir):
    grid = {"x": [1, 13]}
    first = sw.sweep(probe, grid, out=tmp_path / "o")
    assert list(first["status"]) == ["ok", "failed"] and "unlucky" in first["error"][1]
    actions = {p: list(sw.sweep(probe, grid, out=tmp_path / "o", rerun=p)["action"]) for p in ("never", "failed")}
    assert actions == {"never": ["reused", "reused"], "failed": ["reused", "ran"]}
    prov = tmp_path / "o" / "probe" / "x=1" / "provenance.json"
    rec = json.loads(prov.read_text())
    prov.write_text(json.dumps(rec | {"git_revision": "0" * 40}))          # as if made at another revision
    assert list(sw.sweep(probe, grid, out=tmp_path / "o", rerun="failed")["action"]) == ["reused", "ran"]
    stale = sw.sweep(probe, grid, out=tmp_path / "o", rerun="stale")
    assert list(stale["action"]) == ["ran", "ran"] and "stale, made by git_revision 0000" in stale["note"][0]
    assert list(sw.sweep(probe, grid, out=tmp_path / "o", rerun="all")["action"]) == ["ran", "ran"]
    with pytest.raises(ValueError, match="rerun = 'sometimes'"):
        sw.sweep(probe, grid, out=tmp_path / "o", rerun="sometimes")


# ---------------------------------------------------------------------- names
def test_result_names_include_every_non_default_parameter():
    base = optimisation_parameters()
    names = {optimisation_result_name(optimisation_parameters(**kw)) for kw in
             ({}, {"damping_ratio": 0.02}, {"min_gap_deg": 12.0}, {"cone_to_bit_ratio": 0.5}, {"budget": "quick"},
              {"damping_ratio": 0.0100001})}
    assert len(names) == 6
    assert optimisation_result_name(base) == "motion=axial_n_inserts=20_rpm=150_method=best_seed=0.json"
    assert slug({"d": 0.01}) != slug({"d": 0.01000001}) and slug({"s": "a b"}) != slug({"s": "a_b"})
    assert len(slug({f"p{i}": "v" * 20 for i in range(20)})) <= 150


# ---------------------------------------------------------------------- undeclared papermill parameters
def test_undeclared_papermill_parameter_is_refused():
    history = ["", "import numpy", "motion = 'axial'\nrpm = 150.0\nrpm_min, rpm_max = 30.0, 200.0",
               "# Parameters\nspeed = 90\n", "refuse()"]
    assert declared_and_injected(history) == (["motion", "rpm", "rpm_min", "rpm_max"], ["speed"])
    with pytest.raises(ValueError, match=r"parameter 'speed' is not declared.*declared: \['motion', 'rpm'"):
        refuse_undeclared_parameters(history)
    # the old name of a renamed parameter names the new one (its spelling is too far for difflib)
    with pytest.raises(ValueError, match=r"parameter 'mode' is not declared .*\(did you mean 'motion'\?\)"):
        refuse_undeclared_parameters(history[:3] + ["# Parameters\nmode = 'lateral'\n"])
    refuse_undeclared_parameters(history[:3] + ["# Parameters\nrpm = 90\nrpm_max = 1.0\n"])   # declared: fine
    refuse_undeclared_parameters(history[:3])                                              # nothing injected


# ---------------------------------------------------------------------- command line
@pytest.mark.parametrize("argv, words", [
    (["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "60", "--cross", "-5"], ["--cross = -5"]),
    (["optimise", "--motion", "axial", "--inserts", "50", "--rpm", "60"], ["--inserts * --min-gap"]),
    (["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "60", "--damping", "2"], ["--damping = 2"]),
    (["sweep", "05", "--grid", "rpm=60", "-p", "rpm=90"], ["'rpm' is given both", "--param", "--grid"]),
    (["sweep", "05", "-p", "result_dir=/tmp/elsewhere"], ["'result_dir' is set by the sweep", "--out"]),
    (["sweep", "05", "-p", "speed=90"], ["'speed' is not in", "did you mean 'seed'"]),
    (["sweep", "05", "-p", "mode=lateral"], ["'mode' is not in", "did you mean 'motion'"]),
    (["sweep", "05", "-p", "speed", "90"], ["--param item 'speed' is not NAME="]),
    (["sweep", "05", "--grid", "rpm=60,60"], ["two runs of the grid map to the same folder"]),
])
def test_cli_refuses_before_any_work(argv, words, tmp_path, capsys):
    out = tmp_path / "never-made"
    t0 = time.perf_counter()
    with pytest.raises(SystemExit) as exc:
        cli.main(argv + (["--out", str(out)] if argv[0] == "sweep" else []))
    assert exc.value.code == 2 and time.perf_counter() - t0 < 10
    err = capsys.readouterr().err
    for w in words:
        assert w in err
    assert "Traceback" not in err
    if argv[0] == "optimise":                                   # the user's flags, not library keywords
        assert "n_inserts" not in err and "min_gap_deg" not in err and "damping_ratio" not in err
    assert not out.exists()                                     # no empty folder left behind


def test_cli_refuses_bad_out_and_unreachable_scheduler(tmp_path, capsys, monkeypatch):
    nb = tmp_path / "tiny.ipynb"
    cell = nbformat.v4.new_code_cell("x = 1")
    cell.metadata["tags"] = ["parameters"]
    nbformat.write(nbformat.v4.new_notebook(cells=[cell], metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}}), nb)
    a_file = tmp_path / "a-file"
    a_file.write_text("")
    locked = tmp_path / "read-only"
    locked.mkdir(mode=0o500)
    unwritable = locked / "o" if os.geteuid() != 0 else Path("/sys/bitlab-cannot-write-here")
    monkeypatch.setattr(executors, "SCHEDULER_TIMEOUT_S", 1.0)
    for argv, word in ((["--out", str(a_file)], "is a file, not a folder"),
                       (["--out", str(unwritable)], "--out"),
                       (["--out", str(tmp_path / "s"), "--scheduler", "tcp://127.0.0.1:9"], "--scheduler")):
        with pytest.raises(SystemExit) as exc:
            cli.main(["sweep", str(nb), "--grid", "x=1", "--no-progress"] + argv)
        err = capsys.readouterr().err
        assert exc.value.code == 2 and word in err and "Traceback" not in err
    assert not (tmp_path / "s").exists() and not unwritable.exists()
