"""Nothing lost when a sweep, a notebook run or ``bitlab reproduce`` is interrupted or killed.

Real signals to real processes: every test starts a subprocess and sends it SIGINT or SIGKILL by its PID,
then checks what is on disk. Every file is written under pytest's ``tmp_path`` (the subprocesses get it
as their ``TMPDIR`` too, so the kernel folders they make can be counted).
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pandas as pd
import pytest

from bitlab.runs import store
from bitlab.runs import sweep as sw

TESTS = Path(__file__).resolve().parent
sys.path.insert(0, str(TESTS))                      # the workers of these sweeps import probe from there
from test_sweep_faults import ENV, alive, fault_dir, pid_of, probe, wait_for  # noqa: E402,F401 (fault_dir: a fixture)

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc, uses fork")
GRID = {"x": [1, 2, 3, 4]}

PARENT = """
import json, sys
sys.path.insert(0, {tests!r})
from test_sweep_faults import probe
from bitlab.runs.sweep import sweep
df = sweep(probe, {{"x": [1, 2, 3, 4]}}, workers=2, out=sys.argv[1], rerun=sys.argv[2])
print(json.dumps({{"status": list(df["status"]), "action": list(df["action"])}}))
"""


def start(tmp_path, fault_dir, out, rerun):
    script = tmp_path / "parent.py"
    script.write_text(PARENT.format(tests=str(TESTS)))
    env = dict(os.environ, **{ENV: str(fault_dir)}, OPENBLAS_NUM_THREADS="1", TMPDIR=str(tmp_path))
    return subprocess.Popen([sys.executable, str(script), str(out), rerun], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, preexec_fn=as_from_a_shell)


def finished_sweep(out, fault_dir):
    """A sweep of four good runs, then the runs 1 and 2 set to hang when redone."""
    first = sw.sweep(probe, GRID, out=out)
    assert list(first["status"]) == ["ok"] * 4
    for f in fault_dir.glob("started-*.pid"):
        f.unlink()
    for x in (1, 2):
        (fault_dir / f"hang-{x}").touch()
    runs = out / "probe"
    return {p.name: p.read_bytes() for p in runs.rglob("*") if p.is_file() and p.name != store.LOCK_FILE}


def assert_untouched(out, before):
    runs = out / "probe"
    after = {p.name: p.read_bytes() for p in runs.rglob("*") if p.is_file() and p.name != store.LOCK_FILE}
    assert after == before                              # every record, result and sweep.csv byte for byte
    for x in (1, 2, 3, 4):
        rec, problem = store.verified_record(runs / f"x={x}", {"x": x})
        assert problem is None and rec["status"] == "ok"


# ---------------------------------------------------------------------- --rerun all, then SIGKILL
def test_rerun_all_killed_loses_no_record(tmp_path, fault_dir):
    out = tmp_path / "o"
    before = finished_sweep(out, fault_dir)
    parent = start(tmp_path, fault_dir, out, "all")
    try:
        wait_for(lambda: all((fault_dir / f"started-{x}.pid").exists() for x in (1, 2)), timeout=60)
        workers = [pid_of(fault_dir, 1), pid_of(fault_dir, 2)]      # both redos in flight
    finally:
        os.kill(parent.pid, signal.SIGKILL)
        parent.communicate(timeout=20)
    wait_for(lambda: not any(alive(p) for p in workers), timeout=10)
    assert_untouched(out, before)
    for x in (1, 2):
        (fault_dir / f"hang-{x}").unlink()
    again = sw.sweep(probe, GRID, out=out, rerun="never")
    assert list(again["action"]) == ["reused"] * 4 and list(again["square"]) == [1, 4, 9, 16]
    assert not (out / "probe" / store.STAGING_DIR).exists()        # the killed sweep's staging folders went


def test_rerun_never_after_a_kill_recomputes_only_what_is_missing(tmp_path, fault_dir):
    out = tmp_path / "o"
    finished_sweep(out, fault_dir)
    for x in (1, 2):
        (fault_dir / f"hang-{x}").unlink()
    (out / "probe" / "x=3" / store.PROVENANCE_FILE).unlink()          # a record lost some other way
    again = sw.sweep(probe, GRID, out=out, rerun="never")
    assert list(again["action"]) == ["reused", "reused", "ran", "reused"]
    assert list(again["square"]) == [1, 4, 9, 16]


# ---------------------------------------------------------------------- --rerun all, then two Ctrl-Cs
def test_rerun_all_interrupted_twice_keeps_the_good_rows(tmp_path, fault_dir):
    out = tmp_path / "o"
    before = finished_sweep(out, fault_dir)
    table_before = pd.read_csv(out / "probe" / "sweep.csv")
    parent = start(tmp_path, fault_dir, out, "all")
    try:
        wait_for(lambda: all((fault_dir / f"started-{x}.pid").exists() for x in (1, 2)), timeout=60)
        workers = [pid_of(fault_dir, 1), pid_of(fault_dir, 2)]
        os.killpg(parent.pid, signal.SIGINT)
        time.sleep(0.5)
        os.killpg(parent.pid, signal.SIGINT)
        stdout, stderr = parent.communicate(timeout=30)
    finally:
        if parent.poll() is None:
            os.killpg(parent.pid, signal.SIGKILL)
    assert json.loads(stdout) == {"status": ["ok"] * 4, "action": ["kept"] * 4}, stderr
    assert not any(alive(p) for p in workers)
    table = pd.read_csv(out / "probe" / "sweep.csv")
    assert list(table["status"]) == ["ok"] * 4 and list(table["square"]) == list(table_before["square"])
    assert table["note"].str.contains("earlier record is kept").all()
    before.pop("sweep.csv")
    before.pop("sweep.parquet", None)
    after = {p.name: p.read_bytes() for p in (out / "probe").rglob("*") if p.is_file()
             and p.name not in (store.LOCK_FILE, "sweep.csv", "sweep.parquet")}
    assert after == before                                            # records and results as they were
    assert not (out / "probe" / store.STAGING_DIR).exists()


def test_a_swap_cut_between_its_renames_is_undone(tmp_path, fault_dir):
    out = tmp_path / "o"
    finished_sweep(out, fault_dir)
    runs = out / "probe"
    (runs / store.STAGING_DIR / "old").mkdir(parents=True)
    os.rename(runs / "x=2", runs / store.STAGING_DIR / "old" / "x=2")    # killed after the first rename
    (runs / store.stage_name("x=2")).mkdir(parents=True)
    (runs / store.stage_name("x=2") / "result.json").write_text("{}")     # the redo's half-made folder
    for x in (1, 2):
        (fault_dir / f"hang-{x}").unlink()
    again = sw.sweep(probe, GRID, out=out, rerun="never")
    assert list(again["action"]) == ["reused"] * 4 and list(again["square"]) == [1, 4, 9, 16]
    assert not (runs / store.STAGING_DIR).exists()


def test_a_finished_redo_replaces_the_record(tmp_path, fault_dir):
    out = tmp_path / "o"
    finished_sweep(out, fault_dir)
    for x in (1, 2):
        (fault_dir / f"hang-{x}").unlink()
    again = sw.sweep(probe, GRID, out=out, rerun="all")
    assert list(again["action"]) == ["ran"] * 4 and list(again["square"]) == [1, 4, 9, 16]
    assert all((fault_dir / f"started-{x}.pid").exists() for x in GRID["x"])      # every run was done again
    new = json.loads((out / "probe" / "x=1" / store.PROVENANCE_FILE).read_text())
    assert store.verified_record(out / "probe" / "x=1", {"x": 1})[0] == new


# ---------------------------------------------------------------------- notebooks executed in place

def as_from_a_shell():
    """``preexec_fn``: start the child as a terminal's shell would, SIGINT at its default and no signal
    blocked. A child inherits an ignored SIGINT and the blocked-signal mask of the process that starts it,
    and a pytest-xdist worker that has run kernels and dask clusters is not a shell."""
    signal.pthread_sigmask(signal.SIG_SETMASK, [])
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def slow_notebook(path: Path, marker: Path, outputs: bool) -> bytes:
    """A three-cell notebook whose second cell announces itself in ``marker`` and then sleeps a minute."""
    cells = [nbformat.v4.new_code_cell("print('first')"),
             nbformat.v4.new_code_cell(f"import pathlib, time\npathlib.Path({str(marker)!r}).touch()\ntime.sleep(60)"),
             nbformat.v4.new_code_cell("print('last')")]
    if outputs:                                             # as a complete earlier execution left it
        for k, c in enumerate(cells, 1):
            c.execution_count = k
            c.outputs = [nbformat.v4.new_output("stream", name="stdout", text=f"old output {k}\n")]
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, str(path))
    return path.read_bytes()


def kernel_dirs(tmp: Path) -> list:
    return sorted(tmp.glob("bitlab-kernel-*"))


REPRODUCE = """
import sys
from pathlib import Path
from bitlab import paths
paths.NOTEBOOKS = Path(sys.argv[1])               # a notebooks folder of the test's own
from bitlab.runs import cli
sys.exit(cli.main(["reproduce", "--only", "01"]))
"""


def test_ctrl_c_during_reproduce_leaves_the_notebook_and_exits_130(tmp_path, request):
    import tempfile
    books, tmp = tmp_path / "notebooks", Path(tempfile.mkdtemp(prefix="bt-", dir="/tmp"))   # short: see below
    request.addfinalizer(lambda: shutil.rmtree(tmp, ignore_errors=True))
    books.mkdir()
    before = slow_notebook(books / "01-slow.ipynb", tmp_path / "in-cell-2", outputs=True)
    script = tmp_path / "reproduce.py"
    script.write_text(REPRODUCE)
    env = dict(os.environ, BITLAB_OUTPUT_DIR=str(tmp_path / "out"), TMPDIR=str(tmp), OPENBLAS_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, str(script), str(books)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=as_from_a_shell)
    try:
        wait_for(lambda: (tmp_path / "in-cell-2").exists(), timeout=120)   # the kernel is in the second cell
        proc.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        # within seconds on an idle machine; the bound leaves room for a CI machine busy with both workers
        stdout, stderr = proc.communicate(timeout=120)
        assert time.monotonic() - t0 < 120
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr
    assert stderr.strip().count("\n") == 0 and "interrupted during 01-slow.ipynb" in stderr
    assert (books / "01-slow.ipynb").read_bytes() == before            # not rewritten half-executed
    assert sorted(p.name for p in books.iterdir()) == ["01-slow.ipynb"]   # no temporary notebook left
    assert kernel_dirs(tmp) == []


KILLED = """
import sys
from bitlab.runs.execution import execute_notebook
execute_notebook(sys.argv[1], sys.argv[2], cwd=sys.argv[3])
"""


def test_killed_execution_keeps_the_complete_output_notebook(tmp_path, request):
    import tempfile
    tmp = Path(tempfile.mkdtemp(prefix="bt-", dir="/tmp"))      # short enough for the kernel's sockets
    request.addfinalizer(lambda: shutil.rmtree(tmp, ignore_errors=True))
    src, dst = tmp_path / "src.ipynb", tmp_path / "dst.ipynb"
    slow_notebook(src, tmp_path / "in-cell-2", outputs=False)
    before = slow_notebook(dst, tmp_path / "unused", outputs=True)      # a complete earlier output
    script = tmp_path / "killed.py"
    script.write_text(KILLED)
    env = dict(os.environ, TMPDIR=str(tmp), OPENBLAS_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, str(script), str(src), str(dst), str(tmp_path)], env=env,
                            stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: (tmp_path / "in-cell-2").exists(), timeout=120)
        assert len(kernel_dirs(tmp)) == 1
    finally:
        proc.kill()
        proc.communicate(timeout=30)
    assert dst.read_bytes() == before                                   # not the partial notebook
    assert list(tmp_path.glob(".*.running.ipynb")) == []                # written only when it finished
    (tmp_path / f".dst.{proc.pid}.running.ipynb").write_text("{}")     # as an older kill could leave
    from bitlab.runs import execution
    assert execution.remove_stale_kernel_dirs(tmp) and kernel_dirs(tmp) == []   # its owner is gone
    quick = tmp_path / "quick.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1 + 1")],
                                            metadata={"kernelspec": {"name": "python3", "display_name": "P",
                                                                     "language": "python"}}), str(quick))
    subprocess.run([sys.executable, str(script), str(quick), str(tmp_path / "dst2.ipynb"), str(tmp_path)], env=env,
                   check=True, timeout=120)        # not in this process: a fork after a kernel here can hang
    assert list(tmp_path.glob(".*.running.ipynb")) == []              # the next run removed the dead one's
    assert json.loads((tmp_path / "dst2.ipynb").read_text())["cells"][0]["outputs"][0]["data"]["text/plain"] in ("2", ["2"])


# ---------------------------------------------------------------------- notebook sweeps: kernels and their folders
def hanging_notebook(path: Path) -> Path:
    """Notebook ``x``: notes its start in $BITLAB_FAULT_DIR, waits while hang-<x> exists, writes 2 x."""
    cells = [nbformat.v4.new_code_cell("x = 1\nresult_dir = ''", metadata={"tags": ["parameters"]}),
             nbformat.v4.new_code_cell(
                 "import json, os, pathlib, time\nd = pathlib.Path(os.environ['BITLAB_FAULT_DIR'])\n"
                 "(d / f'started-{x}.pid').write_text(f'{os.getpid()}\\n')\n"
                 "while (d / f'hang-{x}').exists():\n    time.sleep(0.05)"),
             nbformat.v4.new_code_cell(
                 "(pathlib.Path(result_dir) / 'result.json').write_text(json.dumps({'result': {'twice': 2 * x}}))")]
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, str(path))
    return path


def test_notebook_sweep_interrupted_twice_keeps_records_and_leaves_no_kernel_files(tmp_path, fault_dir, monkeypatch,
                                                                                 request):
    # one kernel per run, started by the run (--cold-kernels), so the folders in TMPDIR are exactly the runs';
    # the warm path's spare kernels and their clean-up on a killed worker: tests/test_warm_kernels.py
    import tempfile
    # a short temporary folder: kernel sockets live in it, and pytest-xdist's tmp_path is too long for them
    tmp, out = Path(tempfile.mkdtemp(prefix="bt-", dir="/tmp")), tmp_path / "o"
    request.addfinalizer(lambda: shutil.rmtree(tmp, ignore_errors=True))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    nb = hanging_notebook(tmp_path / "hang.ipynb")
    env = dict(os.environ, TMPDIR=str(tmp), OPENBLAS_NUM_THREADS="1", **{ENV: str(fault_dir)})
    bitlab = Path(sys.executable).with_name("bitlab")
    sweep = [str(bitlab), "sweep", str(nb), "--grid", "x=1,2", "--workers", "2", "--out", str(out), "--no-progress",
             "--cold-kernels"]
    # the first sweep in a process of its own too: its workers are forked, and a fork of a process that has
    # already run a Jupyter kernel (this pytest worker, after other tests) can hang with the sweep's lock held
    first = subprocess.run(sweep, env=env, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr
    runs = out / "hang"
    assert list(pd.read_csv(runs / "sweep.csv")["status"]) == ["ok", "ok"]
    before = {p.relative_to(runs): p.read_bytes() for p in runs.rglob("*") if p.is_file()
              and p.name not in (store.LOCK_FILE, "sweep.csv", "sweep.parquet")}
    for x in (1, 2):
        (fault_dir / f"started-{x}.pid").unlink()
        (fault_dir / f"hang-{x}").touch()
    proc = subprocess.Popen(sweep + ["--rerun", "all"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, preexec_fn=as_from_a_shell)
    try:
        try:
            wait_for(lambda: all((fault_dir / f"started-{x}.pid").exists() for x in (1, 2)), timeout=120)
        except AssertionError:
            os.killpg(proc.pid, signal.SIGKILL)
            raise AssertionError(f"the sweep's runs did not start: {proc.communicate(timeout=30)[1]}") from None
        kernels = [pid_of(fault_dir, 1), pid_of(fault_dir, 2)]       # both kernels inside their second cell
        assert len(kernel_dirs(tmp)) == 2
        os.killpg(proc.pid, signal.SIGINT)                            # Ctrl-C twice, to the whole job
        time.sleep(0.5)
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, stderr
    wait_for(lambda: not any(alive(p) for p in kernels), timeout=10)
    assert kernel_dirs(tmp) == [] and list(tmp.rglob("kernel*.json")) == []
    table = pd.read_csv(runs / "sweep.csv")
    assert list(table["status"]) == ["ok", "ok"] and list(table["action"]) == ["kept", "kept"]
    assert list(table["result.twice"]) == [2, 4]
    after = {p.relative_to(runs): p.read_bytes() for p in runs.rglob("*") if p.is_file()
             and p.name not in (store.LOCK_FILE, "sweep.csv", "sweep.parquet")}
    assert after == before and not (runs / store.STAGING_DIR).exists()


def test_stale_kernel_folders_of_dead_owners_are_removed(tmp_path):
    from bitlab.runs import execution
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f"bitlab-kernel-{int(dead.stdout)}-abc"
    live = tmp_path / f"bitlab-kernel-{os.getpid()}-def"
    other = tmp_path / "bitlab-kernel-nopid"
    for d in (stale, live, other):
        d.mkdir()
        (d / "kernel.json").write_text("{}")
    assert execution.remove_stale_kernel_dirs(tmp_path) == [stale]
    assert not stale.exists() and live.exists() and other.exists()


def test_a_long_temporary_folder_does_not_stop_kernels(tmp_path, monkeypatch):
    """A TMPDIR too long for a Unix socket address (107 bytes) puts the kernel folders in /tmp instead."""
    import tempfile
    from bitlab.runs import execution
    deep = tmp_path / ("d" * 80)
    deep.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(deep))
    assert execution.kernel_parent_dir() == "/tmp"
    folder = execution.kernel_dir()
    try:
        assert folder.parent == Path("/tmp") and len(str(folder / "kernel-99999")) < 100
    finally:
        shutil.rmtree(folder)
    monkeypatch.setattr(tempfile, "tempdir", "/tmp")
    assert execution.kernel_parent_dir() == "/tmp"
