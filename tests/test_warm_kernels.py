"""Warm kernels for notebook sweeps: the same notebooks as cold kernels, the overhead reported, no kernel left."""
import json
import subprocess
import sys
import os
import signal
import tempfile
import threading
import time
from pathlib import Path

import nbformat
import pandas as pd
import pytest

from bitlab.runs import cli, sweep, warm_kernels
from bitlab.runs.execution import strip_volatile

BODY = (
    "import json, os, pathlib\n"
    "import numpy as np\n"
    "import pandas as pd\n"
    "import matplotlib.pyplot as plt\n"
    "from bitlab.tables import show\n"
    "rng = np.random.default_rng(x)\n"
    "values = rng.normal(size=3)\n"
    "show(pd.DataFrame({'x': [x], 'mean': [values.mean()]}), caption='the run')\n")
FIGURE = (
    "fig, ax = plt.subplots(figsize=(3, 2))\n"
    "ax.plot(np.arange(5), np.arange(5) * x, label='line')\n"
    "ax.set_xlabel(r'$t$ (s)'); ax.legend(); ax.set_title(f'x = {x}')\n"
    "plt.show()\n")
WRITE = (
    "print('mean', round(float(values.mean()), 12), 'modules', 'bitlab.tables' in __import__('sys').modules)\n"
    "(pathlib.Path(result_dir) / 'result.json').write_text(json.dumps({'result': {'mean': float(values.mean()),"
    " 'pid': os.getpid()}}))\n")


STATE = (                                  # what a kernel is: the same in a cold, a warm and a forked kernel
    "import sys, matplotlib\n"
    "print(sys.path, os.getcwd(), os.path.basename(sys.argv[0]), sys.argv[1:2], matplotlib.get_backend())\n"
    "print(sorted(os.environ), type(get_ipython()).__name__, sorted(k for k in globals() if k[0] != '_'))\n"
    "print(sorted(m for m in sys.modules if m.split('.')[0] in ('bitlab', 'matplotlib_inline', 'ipywidgets')))\n"
    "print({k: pd.get_option(f'display.{k}') for k in ('max_columns', 'width', 'max_rows', 'html.table_schema')})\n")


def probe_notebook(path, extra=""):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    params = nbformat.v4.new_code_cell("x = 1\nresult_dir = ''")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(BODY), nbformat.v4.new_code_cell(FIGURE),
                nbformat.v4.new_code_cell(extra + WRITE)]
    nbformat.write(nb, path)
    return path


def module_notebook(tmp_path, monkeypatch, name, source, cell):
    """``tmp_path/probe.ipynb``: a parameter cell and ``cell``, which imports the module ``name`` (``source``,
    put on the kernels' PYTHONPATH)."""
    lib = tmp_path / "lib"
    lib.mkdir()
    (lib / f"{name}.py").write_text(source)
    monkeypatch.setenv("PYTHONPATH", str(lib) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    params = nbformat.v4.new_code_cell("x = 1\nresult_dir = ''")
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(cell)]
    nbformat.write(nb, tmp_path / "probe.ipynb")


@pytest.fixture
def own_tmp(monkeypatch):
    """Every temporary folder (the sweep's kernel folder too) in a new short folder, so leftovers can be seen
    (short: a kernel's Unix socket paths must stay under about 100 bytes)."""
    d = Path(tempfile.mkdtemp(prefix="bt-", dir="/tmp"))
    monkeypatch.setattr(tempfile, "tempdir", str(d))
    yield d
    monkeypatch.undo()
    import shutil
    shutil.rmtree(d, ignore_errors=True)


def kernels_under(folder) -> list:
    """PIDs of live processes whose command line names ``folder`` (a kernel's connection file there)."""
    found = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                cmd = (p / "cmdline").read_bytes().decode(errors="replace")
                state = next((ln for ln in (p / "status").read_text().splitlines() if ln.startswith("State:")), "")
            except OSError:
                continue
            if str(folder) in cmd and "zombie" not in state:
                found.append(int(p.name))
    return found


def stripped_runs(out):
    """Run folder -> (executed notebook without volatile metadata and the injected cell, result)."""
    runs = {}
    for run in sorted(p for p in out.iterdir() if p.is_dir()):
        nb = strip_volatile(json.loads((run / "probe.ipynb").read_text()))
        nb["cells"] = [c for c in nb["cells"] if "injected-parameters" not in c["metadata"].get("tags", [])]
        nb["metadata"].pop("papermill")                   # the parameters, result_dir among them
        runs[run.name] = (nb, json.loads((run / "result.json").read_text())["result"])
    return runs


def test_prewarm_reads_the_imports_and_leaves_the_namespace_alone(tmp_path):
    nb = probe_notebook(tmp_path / "probe.ipynb", extra="%time 1\nfrom . import nothing\n")
    imports = warm_kernels.notebook_imports(nb)
    assert imports == (("json", ()), ("os", ()), ("pathlib", ()), ("numpy", ()), ("pandas", ()),
                       ("matplotlib.pyplot", ()), ("bitlab.tables", ("show",)))
    ns = {}
    exec(warm_kernels.prewarm_code(imports + (("no_such_module_xyz", ()),)), ns)
    report = json.loads(eval(warm_kernels._TAKE_RESULT, ns))        # what the kernel's user expression does
    assert set(ns) == {"__builtins__"}                               # nothing left in the run's namespace
    assert report["failed"] == ["no_such_module_xyz"] and report["warnings"] == []
    assert 0 < report["seconds"] < 120 and abs(report["done"] - time.time()) < 120


def test_run_timing_and_the_summary_line():
    nb = {"cells": [{"cell_type": "code", "metadata": {"papermill": {"duration": 0.5}}},
                    {"cell_type": "markdown", "metadata": {"papermill": {"duration": 9.0}}},
                    {"cell_type": "code", "metadata": {"papermill": {"duration": 0.25}}}]}
    t = warm_kernels.run_timing(1.0, nb, {"kernel": "warm", "kernel_wait_s": 0.125, "kernel_start_s": 2.5,
                                          "prewarm_s": 1.5, "_folder": "/x"})
    assert t == {"wall_s": 1.0, "cells_s": 0.75, "overhead_s": 0.25, "kernel": "warm", "kernel_wait_s": 0.125,
                 "kernel_start_s": 2.5, "prewarm_s": 1.5}
    cold = warm_kernels.run_timing(3.0, nb, {"kernel": "cold"})
    assert cold["overhead_s"] == 2.25 and warm_kernels.run_timing(3.0, None, {})["overhead_s"] is None
    line = warm_kernels.overhead_line([cold, t, None])
    assert line.startswith("overhead: 1.25 s a run outside the notebook's cells (2.00 s a run, 0.75 s in the cells; "
                           "2 runs, 1 with a warm kernel: its start and imports, 2.50 s, ran behind the run before, "
                           "0.12 s waited for)")
    assert warm_kernels.overhead_line([]) is None


def test_warm_sweep_gives_the_cold_sweeps_notebooks_and_reports_its_overhead(tmp_path, own_tmp, capsys):
    """Warm kernels, forked from a server that did the imports where the system can fork, give the notebooks
    and the kernel state (paths, folder, environment, namespace, modules) of cold kernels."""
    nb = probe_notebook(tmp_path / "probe.ipynb", extra=STATE)
    grid = {"x": [1, 2, 3]}
    cold = sweep.sweep_notebook(nb, grid, out=tmp_path / "cold", progress=False, warm=False)
    assert cold.ok == 3 and [t["kernel"] for t in cold.timings] == ["cold"] * 3
    rc = cli.main(["sweep", str(nb), "--grid", "x=1,2,3", "--out", str(tmp_path / "warm"), "--no-progress"])
    printed = capsys.readouterr().out
    assert rc == 0
    a, b = stripped_runs(tmp_path / "cold" / "probe"), stripped_runs(tmp_path / "warm" / "probe")
    assert list(a) == list(b) == ["x=1", "x=2", "x=3"]
    for run in a:
        assert a[run][0] == b[run][0], run                       # outputs, figure bytes, execution counts
        assert a[run][1]["mean"] == b[run][1]["mean"]
    pids = {b[r][1]["pid"] for r in b} | {a[r][1]["pid"] for r in a}
    assert len(pids) == 6                                         # a fresh kernel for every run
    # the overhead: measured per run, stored in the record and the table, printed
    table = pd.read_csv(tmp_path / "warm" / "probe" / "sweep.csv")
    assert list(table["kernel"]) == ["cold", "warm", "warm"]
    recs = [json.loads((tmp_path / "warm" / "probe" / r / "provenance.json").read_text()) for r in table["run"]]
    for rec, over in zip(recs, table["overhead_s"]):
        t = rec["timing"]
        assert t["wall_s"] >= t["cells_s"] > 0 and abs(t["overhead_s"] - (t["wall_s"] - t["cells_s"])) < 1e-3
        assert over == pytest.approx(t["overhead_s"])
    assert all(r["timing"]["kernel_start_s"] > 0 for r in recs[1:])
    assert [r["timing"].get("forked", False) for r in recs] == [False, True, True]      # POSIX: forked
    line = next(ln for ln in printed.splitlines() if ln.startswith("overhead:"))
    assert "3 runs, 2 with a warm kernel" in line
    print(line)
    print("cold:", warm_kernels.overhead_line(cold.timings))
    # nothing left: no kernel process, no kernel folder or connection file
    assert kernels_under(own_tmp) == [] and list(own_tmp.iterdir()) == []


def test_a_killed_worker_leaves_no_kernel_and_no_file(tmp_path, own_tmp):
    """SIGKILL a worker during a run: its kernels (the run's and the spares) are killed when the sweep ends."""
    flag = tmp_path / "worker.json"
    nb = probe_notebook(tmp_path / "probe.ipynb", extra=(
        "if x == 2:\n"
        f"    pathlib.Path({str(flag)!r}).write_text(json.dumps({{'worker': int(os.environ['JPY_PARENT_PID'])}}))\n"
        "    import time; time.sleep(60)\n"))
    seen = {}

    def killer():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (flag.exists() and flag.read_text().endswith("}")):
            time.sleep(0.05)
        time.sleep(1.0)                                  # the spares are starting by then
        seen["kernels"] = kernels_under(own_tmp)
        os.kill(json.loads(flag.read_text())["worker"], signal.SIGKILL)

    t = threading.Thread(target=killer)
    t.start()
    s = sweep.sweep_notebook(nb, {"x": [1, 2]}, out=tmp_path / "o", progress=False)
    t.join()
    assert (s.ok, s.failed) == (1, 1)
    assert "SIGKILL" in s.table.set_index("run").loc["x=2", "error"]
    assert len(seen["kernels"]) >= 2                     # the run's kernel and at least one spare were alive
    assert kernels_under(own_tmp) == [] and list(own_tmp.iterdir()) == []


def test_imports_that_warn_get_a_cold_kernel_and_the_warning_stays_in_the_notebook(tmp_path, own_tmp, monkeypatch):
    module_notebook(tmp_path, monkeypatch, "warnme", "import warnings\nwarnings.warn('warnme: imported', UserWarning)\n",
                    "import warnme\nprint(x)")
    s = sweep.sweep_notebook(tmp_path / "probe.ipynb", {"x": [1, 2]}, out=tmp_path / "o", progress=False)
    assert s.ok == 2
    assert [t["kernel"] for t in s.timings] == ["cold", "cold"]
    assert s.timings[1]["cold_reason"] == "the imports warned"
    out = json.loads((tmp_path / "o" / "probe" / "x=2" / "probe.ipynb").read_text())["cells"][-1]["outputs"]
    assert any("warnme: imported" in "".join(o.get("text", "")) for o in out if o.get("name") == "stderr")
    assert kernels_under(own_tmp) == [] and list(own_tmp.iterdir()) == []


def test_reaping_finds_a_kernel_whose_pid_file_was_never_written(own_tmp):
    """A worker killed while its kernel started leaves a kernel with no PID file: the reaper finds it in /proc."""
    root = own_tmp / "sweep-kernels"
    (root / "k-1").mkdir(parents=True)
    conn = root / "k-1" / "kernel.json"
    proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)", "-f", str(conn)])
    try:
        deadline = time.monotonic() + 10
        while proc.pid not in kernels_under(root) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert warm_kernels.reap_kernels(root) == [proc.pid]
        assert proc.wait(timeout=10) == -signal.SIGKILL
        assert not root.exists() and kernels_under(root) == []
    finally:
        if proc.poll() is None:
            proc.kill()


def test_imports_that_ask_for_the_shell_get_a_kernel_started_the_usual_way(tmp_path, own_tmp, monkeypatch):
    """A module that looks for the IPython shell when imported (as ipywidgets and tqdm.auto do) would find none
    in the fork server: the server says so, and the warm kernels are started, not forked."""
    module_notebook(tmp_path, monkeypatch, "askshell", "from IPython import get_ipython\n"
                    "SHELL = type(get_ipython()).__name__\n", "import askshell\nprint(askshell.SHELL)")
    s = sweep.sweep_notebook(tmp_path / "probe.ipynb", {"x": [1, 2, 3]}, out=tmp_path / "o", progress=False)
    assert s.ok == 3 and [t["kernel"] for t in s.timings] == ["cold", "warm", "warm"]
    assert [t.get("forked", False) for t in s.timings] == [False, False, False]
    for run in ("x=1", "x=2", "x=3"):
        out = json.loads((tmp_path / "o" / "probe" / run / "probe.ipynb").read_text())["cells"][-1]["outputs"]
        assert "".join(out[0]["text"]) == "ZMQInteractiveShell\n"
    assert kernels_under(own_tmp) == [] and list(own_tmp.iterdir()) == []


def forked_kernel(server, folder, cwd):
    """A kernel manager and client of a kernel forked from ``server``, its connection file in ``folder``."""
    from bitlab.runs import fork_kernels
    from bitlab.runs.execution import kernel_manager

    folder.mkdir(parents=True)
    km = kernel_manager("python3", ipc_dir=folder)
    fork_kernels.forked_manager(km, server)
    km.start_kernel(cwd=str(cwd))
    kc = km.client()
    kc.start_channels()
    kc.wait_for_ready(timeout=60)
    return km, kc


def test_a_forked_kernel_runs_code_is_interrupted_alone_and_dies_with_its_server(own_tmp):
    """One kernel forked by hand: a child of the server, in a session of its own (an interrupt stops its cell
    and nothing else), unharmed by a sibling that fails to start, leaving through the interpreter's exit
    (atexit handlers run), and nothing left once the server's pipe is closed."""
    from bitlab.runs import fork_kernels

    root = own_tmp / "sweep-kernels"
    server = fork_kernels.fork_server("python3", str(own_tmp), warm_kernels.prewarm_code((("numpy", ()),)),
                                      str(root))
    assert server.ready(60.0) and server.report["asked_for_the_shell"] == [] and server.report["failed"] == []
    km, kc = forked_kernel(server, root / "k-1", own_tmp)
    try:
        assert km.provisioner.forked and km.is_alive()
        pid, seen = km.provisioner.pid, []
        reply = kc.execute_interactive("import os, sys; print(os.getppid(), os.getpid() == os.getpgid(0), "
                                       "'numpy' in sys.modules, os.getcwd())", timeout=30,
                                       output_hook=lambda m: seen.append(m))
        assert reply["content"]["status"] == "ok"
        text = "".join(m["content"].get("text", "") for m in seen if m["msg_type"] == "stream")
        assert text.split() == [str(server.pid), "True", "True", str(own_tmp)]
        msg_id = kc.execute("import time; time.sleep(30)")
        time.sleep(1.0)
        km.interrupt_kernel()
        deadline = time.monotonic() + 20
        while True:
            msg = kc.get_shell_msg(timeout=max(deadline - time.monotonic(), 0.1))
            if msg["parent_header"].get("msg_id") == msg_id:
                break
        assert msg["content"]["status"] == "error" and msg["content"]["ename"] == "KeyboardInterrupt"
        assert server.alive() and km.is_alive()
        # a kernel that cannot start (its folder does not exist) ends at once and harms no other kernel
        bad = server.fork(["-f", str(root / "k-2" / "kernel.json")], dict(os.environ), str(own_tmp / "nowhere"))
        deadline = time.monotonic() + 10
        while bad in kernels_under(root) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert bad not in kernels_under(root) and server.alive() and km.is_alive()
        exit_file = own_tmp / "atexit.txt"        # a kernel's shutdown is the interpreter's exit: atexit runs
        kc.execute_interactive(f"import atexit, pathlib; atexit.register(pathlib.Path({str(exit_file)!r})"
                               ".write_text, 'ran')", timeout=30)
        km.shutdown_kernel(now=False)
        assert exit_file.read_text() == "ran" and not km.is_alive()
    finally:
        kc.stop_channels()
    server.close()
    deadline = time.monotonic() + 10
    while km.is_alive() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not server.alive() and pid not in kernels_under(root)


def test_the_servers_own_folders_outlive_its_kernels(own_tmp, monkeypatch):
    """A folder the server's imports made and registered for removal at exit (as matplotlib does with its
    config folder where HOME is not writable) is the server's: a kernel's exit leaves it, the server's removes it."""
    from bitlab.runs import fork_kernels

    lib = own_tmp / "lib"
    lib.mkdir()
    (lib / "tmpmaker.py").write_text("import atexit, shutil, tempfile\nFOLDER = tempfile.mkdtemp(dir=%r)\n"
                                     "atexit.register(shutil.rmtree, FOLDER)\n" % str(own_tmp))
    monkeypatch.setenv("PYTHONPATH", str(lib) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    root = own_tmp / "sweep-kernels"
    server = fork_kernels.fork_server("python3", str(own_tmp), warm_kernels.prewarm_code((("tmpmaker", ()),)),
                                      str(root))
    assert server.ready(60.0)
    km, kc = forked_kernel(server, root / "k-1", own_tmp)
    seen = []
    kc.execute_interactive("import tmpmaker; print(tmpmaker.FOLDER)", timeout=30, output_hook=seen.append)
    folder = Path("".join(m["content"].get("text", "") for m in seen if m["msg_type"] == "stream").strip())
    kc.stop_channels()
    km.shutdown_kernel(now=False)
    assert not km.is_alive() and folder.is_dir()
    server.close()
    assert not folder.exists()


def test_a_server_stuck_in_its_imports_is_given_up(own_tmp, monkeypatch):
    """Imports that do not finish within READY_TIMEOUT_S: the server is closed and reported unusable, so no
    later run waits for it again."""
    from bitlab.runs import fork_kernels

    lib = own_tmp / "lib"
    lib.mkdir()
    (lib / "stuck.py").write_text("import time\ntime.sleep(60)\n")
    monkeypatch.setenv("PYTHONPATH", str(lib) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    monkeypatch.setattr(fork_kernels, "READY_TIMEOUT_S", 1.0)
    server = fork_kernels.fork_server("python3", str(own_tmp), warm_kernels.prewarm_code((("stuck", ()),)),
                                      str(own_tmp / "sweep-kernels"))
    t0 = time.monotonic()
    assert not server.ready(1.0) and time.monotonic() - t0 < 10
    assert server.report == {"error": "no report in 1 s"} and not server.alive() and not server.pending()
