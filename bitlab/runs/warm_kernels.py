"""Warm kernels for notebook sweeps: the next run's fresh kernel started, and the notebook's imports done in it,
while the current run executes.

A papermill run of a short notebook is mostly overhead: starting the kernel (about a second), the
notebook's imports (``bitlab``, matplotlib, pandas: seconds), papermill writing the output notebook
at every cell's start and end, and the kernel's shutdown. A sweep worker
(:func:`bitlab.runs.sweep.run_notebook`) hides the first two behind the run before:

* :class:`KernelPool` (one per worker process) hands each run a kernel started for it alone, never
  used before and never used again; as soon as a run has its kernel, the pool starts the next runs'
  kernels (:data:`SPARES` ahead) and sends each the notebook's own top-level imports
  (:func:`notebook_imports`) as one silent execution (no history, no execution count, no output in the
  notebook: :func:`prewarm_code`), each import under ``try``. The kernel of the next run is therefore
  ready, with its modules loaded, when that run starts, as long as a core is free for it: a kernel's
  start and imports (about 3 CPU seconds for ``bitlab``) are moved off the run, not made cheaper;
* a prewarm that raised a warning discards its kernel for a cold one (the cold run would have shown
  the warning in the notebook's output), so a warm run's notebook is the cold run's;
* a finished run's kernel is asked to shut down and reaped during the next run (a kernel still alive
  after :data:`SHUTDOWN_WAIT_S` is killed);
* every kernel lives in a folder of its own (connection file, Unix sockets, a ``pid`` file) inside the
  sweep's kernel folder (:func:`kernel_folder`); when the sweep ends the parent kills any kernel still
  listed there (after a worker's SIGKILL, say) and removes the folder, so no kernel and no connection
  file outlives a sweep;
* :class:`SweepEngine`, the papermill engine ``"bitlab-sweep"`` (:data:`ENGINE_NAME`), writes the output
  notebook once, at the end (papermill writes it then anyway), instead of at every cell's start and end.

:func:`run_timing` is what a run reports (wall time, time in the notebook's cells, the rest, the
hidden kernel start) and :func:`overhead_line` the sweep's summary line.
"""
from __future__ import annotations

import ast
import contextlib
import json
import os
import shutil
import signal
import tempfile
import time
from pathlib import Path

from papermill.engines import NBClientEngine, papermill_engines

from . import fork_kernels
from .execution import kernel_manager

__all__ = ["ENGINE_NAME", "LAZY_IMPORTS", "PREWARM_TIMEOUT_S", "SPARES", "SHUTDOWN_WAIT_S", "SweepEngine",
           "notebook_imports", "prewarm_code", "KernelPool", "worker_pool", "kernel_folder", "reap_kernels",
           "run_timing", "overhead_line"]

#: The papermill engine of sweep runs (:class:`SweepEngine`).
ENGINE_NAME = "bitlab-sweep"
#: Longest wait for a warm kernel's imports before it is given up for a cold kernel (s).
PREWARM_TIMEOUT_S = 120.0
#: Kernels a worker keeps starting ahead of its runs (:class:`KernelPool`): one hides a kernel start and
#: imports shorter than a run, two let two starts share the cores when they take longer (05a's imports
#: take longer than its quick runs); ``BITLAB_SWEEP_SPARES`` overrides it.
SPARES = 2
#: Longest wait for a finished run's kernel to exit after its shutdown request before it is killed (s).
SHUTDOWN_WAIT_S = 5.0
_PID_FILE = "pid"
_MAX_DIR_CHARS = 60          # + "/bitlab-kernels-XXXXXXXX/k-XXXXXXXX/kernel-NNNNN" stays under 108 bytes
_CONNECTION_FILE = "kernel.json"


class SweepEngine(NBClientEngine):
    """papermill's nbclient engine, writing the output notebook before and after the cells, not at every cell.

    papermill's engine writes the notebook at its start, at every cell's start and end, and at its end
    (also after a crash: a dead kernel leaves the notebook as far as it got); this one writes it at the
    start and the end only, so the notebook written is the same.
    """

    @classmethod
    def execute_managed_notebook(cls, nb_man, kernel_name, **kwargs):
        """:meth:`papermill.engines.NBClientEngine.execute_managed_notebook` with the per-cell saves off.

        Parameters
        ----------
        nb_man : papermill.engines.NotebookExecutionManager
            The execution's state; its ``output_path`` is put back before papermill's final save.
        kernel_name : str
            The kernel spec.
        **kwargs
            Passed on to the nbclient engine (``km``, ``log_output``, ...).
        """
        path, nb_man.output_path = nb_man.output_path, None
        try:
            return super().execute_managed_notebook(nb_man, kernel_name, **kwargs)
        finally:
            nb_man.output_path = path


papermill_engines.register(ENGINE_NAME, SweepEngine)


# ---------------------------------------------------------------------- what to import
def _cell_imports(tree) -> list:
    found = []
    for node in tree.body:
        if isinstance(node, ast.Import):
            found += [(a.name, ()) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.module, tuple(a.name for a in node.names if a.name != "*")))
    return found


def notebook_imports(notebook) -> tuple:
    """The top-level imports of a notebook's code cells, in order: ``((module, (name, ...)), ...)``.

    ``import a.b`` gives ``("a.b", ())``, ``from a import b, c`` gives ``("a", ("b", "c"))``; the cell
    tagged ``parameters``, cells that are not Python (magics) and relative imports are left out.

    Parameters
    ----------
    notebook : str or Path
        The ``.ipynb`` file.
    """
    nb = json.loads(Path(notebook).read_text())
    seen = []
    for cell in nb.get("cells", []):
        if cell.get("cell_type") != "code" or "parameters" in cell.get("metadata", {}).get("tags", []):
            continue
        src = cell.get("source", "")
        try:
            tree = ast.parse("".join(src) if isinstance(src, list) else src)
        except SyntaxError:
            continue
        seen += [item for item in _cell_imports(tree) if item not in seen]
    return tuple(seen)


_PREWARM = """\
def _bitlab_prewarm(modules):
    import importlib, io, sys, time, warnings
    t0 = time.perf_counter()
    failed = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for name, names in modules:
            try:
                mod = importlib.import_module(name)
                for sub in names:
                    if not hasattr(mod, sub):
                        importlib.import_module(name + "." + sub)
            except Exception:
                failed.append(name)
        for top, extra in {lazy!r}:
            if top in sys.modules:
                try:
                    importlib.import_module(extra)
                except Exception:
                    failed.append(extra)
        if "matplotlib" in sys.modules:
            try:
                import matplotlib
                from matplotlib.backends.backend_agg import FigureCanvasAgg
                from matplotlib.figure import Figure
                with matplotlib.rc_context():
                    fig = Figure(figsize=(2, 1), dpi=72)
                    FigureCanvasAgg(fig)
                    ax = fig.add_subplot()
                    ax.plot([0, 1], [0, 1], label="a")
                    ax.set_xlabel(r"$t$ (s)")
                    ax.set_title("w")
                    ax.legend()
                    fig.savefig(io.BytesIO(), format="png")
            except Exception:
                failed.append("a matplotlib figure")
    return {{"seconds": time.perf_counter() - t0, "done": time.time(), "warnings": [str(w.message) for w in caught],
            "failed": failed}}
_bitlab_prewarm_result = _bitlab_prewarm({modules!r})
del _bitlab_prewarm
"""

#: Modules imported lazily, inside functions, by the packages of the first element: imported too when that
#: package was (pandas's ``Styler``, which :func:`bitlab.tables.show` returns, imports jinja2; bitlab's searches
#: import ``scipy.stats`` for their Sobol starts, about 1.4 s, which ``import bitlab`` leaves out).
LAZY_IMPORTS = (("pandas", "pandas.io.formats.style"), ("PIL", "PIL.PngImagePlugin"), ("bitlab", "scipy.stats"))

#: The user expression that takes the prewarm's result out of the kernel's namespace (JSON text).
_TAKE_RESULT = "__import__('json').dumps(globals().pop('_bitlab_prewarm_result', None))"


def prewarm_code(imports) -> str:
    """The code a warm kernel runs silently before its run: import ``imports``, report time, warnings, failures.

    Then :data:`LAZY_IMPORTS` of the packages loaded, and, when matplotlib was loaded, one small figure
    (a :class:`matplotlib.figure.Figure` on an Agg canvas, outside pyplot, under
    :func:`matplotlib.rc_context` so that no setting changes) drawn to PNG in memory: the first figure's
    one-time costs (font look-ups, the mathtext parser, the PNG writer) are paid here, not in the run.
    The code defines and deletes one function and leaves one name, taken out again by the user expression
    that reads the report, so the run's namespace is the cold kernel's.

    Parameters
    ----------
    imports : sequence of (str, sequence of str)
        :func:`notebook_imports`.
    """
    modules = [(str(m), tuple(str(n) for n in names)) for m, names in imports]
    return _PREWARM.format(modules=modules, lazy=LAZY_IMPORTS)


# ---------------------------------------------------------------------- one kernel
def _short_dir(folder=None):
    """``folder`` (default the system's temporary folder), or ``/tmp`` when the kernel's Unix socket paths in
    a folder made there could pass the length limit of a socket address (about 100 bytes)."""
    folder = folder or tempfile.gettempdir()
    return folder if len(str(folder)) <= _MAX_DIR_CHARS or not os.path.isdir("/tmp") else "/tmp"


def _launch(kernel_name: str, cwd: str, root, server=None) -> tuple:
    """Start a kernel in a folder of its own under ``root`` (None: the system's temporary folder), forked
    from ``server`` (a ready :class:`~bitlab.runs.fork_kernels.ForkServer`) when given."""
    # without a root, named as execution.kernel_dir names them (owner PID): stale ones are found and removed
    folder = tempfile.mkdtemp(prefix="k-" if root else f"bitlab-kernel-{os.getpid()}-", dir=root or _short_dir())
    km = kernel_manager(kernel_name, ipc_dir=folder)
    km.connection_file = os.path.join(folder, _CONNECTION_FILE)
    if server is not None:
        fork_kernels.forked_manager(km, server)
    try:
        km.start_kernel(cwd=cwd)
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    pid = getattr(km.provisioner, "pid", None)
    if pid:
        Path(folder, _PID_FILE).write_text(str(pid))
    return km, folder


def _kill(km, folder) -> None:
    """Kill a kernel at once (SIGKILL) and remove its files; never raises."""
    with contextlib.suppress(Exception):
        if km.has_kernel:
            km.shutdown_kernel(now=True)
    with contextlib.suppress(Exception):
        km.cleanup_resources()
    shutil.rmtree(folder, ignore_errors=True)


class _Spare:
    """A kernel started for the next run, its prewarm in flight; with a fork server still importing, started
    (forked) when the server is ready or the run comes."""

    def __init__(self, key, root, server=None):
        self.key, self.root, self.server, self.km, self.kc, self.folder = key, root, server, None, None, None
        self.t0, self.forked = time.time(), False
        if server is None or not server.pending():
            self.start()

    def start(self) -> None:
        """Start (or fork, from a ready server) the kernel and send it the prewarm; on failure, nothing left."""
        kernel_name, cwd, imports = self.key
        server = self.server if self.server is not None and self.server.ready(0.0) else None
        self.t0 = time.time()
        self.km, self.folder = _launch(kernel_name, cwd, self.root, server)
        try:
            self.forked = bool(getattr(self.km.provisioner, "forked", False))
            self.kc = self.km.client()
            self.kc.start_channels()
            self.msg_id = self.kc.execute(prewarm_code(imports), silent=True, store_history=False,
                                          user_expressions={"r": _TAKE_RESULT}, allow_stdin=False)
        except BaseException:
            self.kill()
            self.km = None
            raise

    def wait(self, timeout: float):
        """The prewarm's report once it finished (dict), or None (timed out, died, failed)."""
        deadline = time.monotonic() + timeout
        if self.km is None:                       # waiting for the server's imports
            self.server.ready(timeout)
            self.start()
        while time.monotonic() < deadline:
            try:
                msg = self.kc.get_shell_msg(timeout=min(1.0, max(0.01, deadline - time.monotonic())))
            except Exception:  # noqa: BLE001 - queue.Empty: still importing
                if not self.km.is_alive():
                    return None
                continue
            if msg.get("parent_header", {}).get("msg_id") != self.msg_id:
                continue
            content = msg.get("content", {})
            data = content.get("user_expressions", {}).get("r", {}).get("data", {}).get("text/plain")
            if content.get("status") != "ok" or data is None:
                return None
            with contextlib.suppress(ValueError, SyntaxError):
                return json.loads(ast.literal_eval(data))
            return None
        return None

    def release(self) -> None:
        """Close the prewarm's client (the run's client is papermill's)."""
        with contextlib.suppress(Exception):
            if self.kc is not None:
                self.kc.stop_channels()

    def kill(self) -> None:
        """Close the client and kill the kernel, if it was started; never raises."""
        self.release()
        if self.km is not None:
            _kill(self.km, self.folder)


# ---------------------------------------------------------------------- the pool of one worker
class KernelPool:
    """Fresh kernels for the runs of one worker process, each started (and warmed) during the run before.

    Parameters
    ----------
    root : str or Path, optional
        The sweep's kernel folder (:func:`kernel_folder`); None: a folder per kernel in the system's
        temporary folder.
    spares : int, default :data:`SPARES`
        Kernels kept starting ahead of the runs (more hide a kernel start longer than a run).
    """

    def __init__(self, root=None, spares: int = None):
        self.root = str(root) if root and os.path.isdir(root) else None
        self.spares, self.retiring = [], []
        self.depth = SPARES if spares is None else int(spares)
        if self.depth < 1:
            raise ValueError(f"spares = {spares!r}; allowed: an integer >= 1")
        self.pid = os.getpid()
        self.server, self.server_key = None, None

    def _server(self, key):
        """The fork server of ``key`` (started at the first call; None without a sweep folder, where kernels
        cannot be forked, or after the server failed)."""
        if self.root is None:
            return None
        if self.server_key != key:
            self._close_server()
            self.server_key = key
            kernel_name, cwd, imports = key
            with contextlib.suppress(Exception):
                self.server = fork_kernels.fork_server(kernel_name, cwd, prewarm_code(imports), self.root)
        if self.server is not None and not self.server.alive():
            self._close_server()
        return self.server

    def _close_server(self) -> None:
        if self.server is not None:
            self.server.close()
        self.server = None

    def take(self, kernel_name: str, cwd: str, imports=()) -> tuple:
        """A kernel manager with a started kernel for one run, and how it was obtained.

        The spare kernel, if it was started for the same kernel spec, folder and imports and its
        imports finished without a warning within :data:`PREWARM_TIMEOUT_S`; else a new kernel (cold).

        Parameters
        ----------
        kernel_name : str
            The kernel spec.
        cwd : str
            The kernel's working folder.
        imports : sequence of (str, sequence of str)
            :func:`notebook_imports` of the run's notebook.

        Returns
        -------
        (KernelManager, dict)
            The manager (give it back to :meth:`retire`) and ``kernel`` ("warm" or "cold"),
            ``kernel_wait_s`` (s this run waited for its kernel's imports), ``kernel_start_s`` (s from
            the warm kernel's launch to its imports' end, hidden behind the run before) and
            ``prewarm_s`` (s of those imports); ``cold_reason`` when a spare was given up.
        """
        self._reap(0.0)
        key, t0 = (kernel_name, str(cwd), tuple(imports)), time.perf_counter()
        spare = self.spares.pop(0) if self.spares else None
        info = {"kernel": "cold", "kernel_wait_s": 0.0, "kernel_start_s": None, "prewarm_s": None}
        if spare is not None:
            report = spare.wait(PREWARM_TIMEOUT_S) if spare.key == key else None
            spare.release()
            info["kernel_wait_s"] = time.perf_counter() - t0
            if report is not None and not report["warnings"]:
                info.update(kernel="warm", kernel_start_s=max(float(report["done"]) - spare.t0, 0.0),
                            prewarm_s=report["seconds"], forked=spare.forked)
                return spare.km, info | {"_folder": spare.folder}
            info["cold_reason"] = ("another notebook or kernel" if spare.key != key else
                                   "the imports warned" if report else "the warm kernel did not answer")
            spare.kill()
        km, folder = _launch(kernel_name, str(cwd), self.root)
        return km, info | {"_folder": folder}

    def prepare(self, kernel_name: str, cwd: str, imports=()) -> None:
        """Start the next run's kernel and its imports (returns at once; :meth:`take` waits for them).

        Parameters
        ----------
        kernel_name, cwd, imports
            As for :meth:`take`.
        """
        key = (kernel_name, str(cwd), tuple(imports))
        for spare in [s for s in self.spares if s.key != key]:      # another notebook now: those are no use
            self.spares.remove(spare)
            spare.kill()
        server = self._server(key)
        for spare in list(self.spares):           # put off while the server was importing: start them now
            if spare.km is None and (server is None or not server.pending()):
                try:
                    spare.start()
                except Exception:  # noqa: BLE001 - no spare: the next run starts cold
                    self.spares.remove(spare)
        while len(self.spares) < self.depth:
            try:
                self.spares.append(_Spare(key, self.root, server))
            except Exception:  # noqa: BLE001 - no spare: the next run starts cold
                break

    def retire(self, km, info: dict) -> None:
        """Ask a finished run's kernel to shut down; it is reaped during the next run (or by :meth:`close`).

        Parameters
        ----------
        km : KernelManager
            From :meth:`take`.
        info : dict
            The dict :meth:`take` returned with it.
        """
        folder = info.get("_folder")
        try:
            if km.has_kernel:
                km.request_shutdown()
                self.retiring.append((km, folder, time.monotonic()))
                return
        except Exception:  # noqa: BLE001 - could not ask: kill it
            pass
        finally:
            self.guard()
        _kill(km, folder)

    def guard(self) -> None:
        """Kill this pool's kernels on SIGTERM (between runs; nbclient handles SIGTERM during one), then die of it."""
        import threading

        if threading.current_thread() is not threading.main_thread():
            return
        pool = self

        def handler(signum, frame):
            for pid in pool.kernel_pids():
                with contextlib.suppress(OSError):
                    os.kill(pid, signal.SIGKILL)
            for folder in [s.folder for s in pool.spares if s.folder] + [f for _, f, _ in pool.retiring]:
                shutil.rmtree(folder, ignore_errors=True)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            os.kill(os.getpid(), signal.SIGTERM)

        signal.signal(signal.SIGTERM, handler)

    def _reap(self, wait_s: float) -> None:
        deadline, keep = time.monotonic() + wait_s, []
        for km, folder, asked in self.retiring:
            while km.is_alive() and time.monotonic() < deadline:
                time.sleep(0.02)
            if km.is_alive() and time.monotonic() - asked < SHUTDOWN_WAIT_S and wait_s == 0.0:
                keep.append((km, folder, asked))
                continue
            _kill(km, folder)
        self.retiring = keep

    def close(self) -> None:
        """Kill the spare kernels, reap the retiring ones (killing those still alive after 1 s)."""
        spares, self.spares = self.spares, []
        for spare in spares:
            spare.kill()
        self._reap(1.0)
        self._close_server()

    def kernel_pids(self) -> list:
        """PIDs of the kernels this pool holds (the spare's and the retiring ones)."""
        kms = [s.km for s in self.spares if s.km is not None] + [km for km, _, _ in self.retiring]
        pids = [p for p in (getattr(km.provisioner, "pid", None) for km in kms if km.has_kernel) if p]
        return pids + ([self.server.pid] if self.server is not None else [])


_POOL = {}


def worker_pool(root=None) -> KernelPool:
    """This process's :class:`KernelPool` (made at the first call; closed when the worker process exits).

    The pool is closed by a :class:`multiprocessing.util.Finalize` hook (a worker returning from its
    loop) and by a SIGTERM handler (a worker terminated between runs) that kills the pool's kernels.

    Parameters
    ----------
    root : str or Path, optional
        The sweep's kernel folder; a new folder gives a new pool (the old one is closed).
    """
    from multiprocessing import util

    key = str(root) if root and os.path.isdir(root) else None
    pool = _POOL.get("pool")
    if pool is not None and pool.pid != os.getpid():       # inherited through a fork: not this process's kernels
        pool = None
    elif pool is not None and pool.root != key:
        pool.close()
        pool = None
    if pool is None:
        text = os.environ.get("BITLAB_SWEEP_SPARES", "").strip()
        if text and not text.isdigit():
            raise ValueError(f"BITLAB_SWEEP_SPARES = {text!r}; allowed: an integer >= 1")
        pool = _POOL["pool"] = KernelPool(root, int(text) if text else None)
        util.Finalize(pool, pool.close, exitpriority=10)
    pool.guard()
    return pool



# ---------------------------------------------------------------------- the sweep's kernel folder
def _forked_marker(root) -> str:
    """What the command line of a fork server of the kernel folder ``root``, and of its kernels, contains."""
    return f"{fork_kernels.MARKER}\0{root}\0"


def _is_kernel_of(pid: int, folder: Path) -> bool:
    """Whether process ``pid`` is the kernel whose connection file is in ``folder``, or a kernel forked for
    the kernel folder above it (False if unsure)."""
    try:
        cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
    except OSError:
        return False
    return str(folder / _CONNECTION_FILE) in cmdline or _forked_marker(folder.parent) in cmdline


def reap_kernels(root) -> list:
    """Kill every kernel still listed in the kernel folder ``root`` (SIGKILL) and remove the folder.

    A kernel is killed only when its command line names its own connection file in ``root``, or, for a
    forked kernel, the fork server of ``root`` (a PID reused by another process is left alone); so is a
    kernel not listed, whose starter was killed before it wrote the PID file, and a fork server (found by
    their command lines in ``/proc``). Returns the PIDs killed.

    Parameters
    ----------
    root : str or Path
        A folder made by :func:`kernel_folder`.
    """
    root, killed = Path(root), []
    for pid_file in root.glob(f"*/{_PID_FILE}"):
        try:
            pid = int(pid_file.read_text())
        except (OSError, ValueError):
            continue
        if _is_kernel_of(pid, pid_file.parent):
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
    for pid in _unlisted_kernels(root, set(killed)):   # started by a worker killed before it wrote the PID file
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)
    shutil.rmtree(root, ignore_errors=True)
    return killed


def _unlisted_kernels(root: Path, known: set) -> list:
    """PIDs of live processes (Linux ``/proc``) whose command line names a connection file under ``root``, or
    that are a fork server of ``root`` or one of its kernels."""
    proc, found, marker, forked = Path("/proc"), [], f"{root}{os.sep}", _forked_marker(root)
    if not proc.is_dir():
        return found
    for entry in proc.iterdir():
        if not entry.name.isdigit() or int(entry.name) in known or int(entry.name) == os.getpid():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().decode(errors="replace")
        except OSError:
            continue
        if (marker in cmdline and _CONNECTION_FILE in cmdline) or forked in cmdline:
            found.append(int(entry.name))
    return found


@contextlib.contextmanager
def kernel_folder():
    """A temporary folder for a sweep's kernels; on exit, :func:`reap_kernels` (no kernel, no file left).

    Yields
    ------
    str
        The folder (in ``/tmp`` when the system's temporary folder has too long a path for Unix sockets).
    """
    root = tempfile.mkdtemp(prefix="bitlab-kernels-", dir=_short_dir())
    try:
        yield root
    finally:
        reap_kernels(root)


# ---------------------------------------------------------------------- what a run reports
def run_timing(wall_s: float, nb, info: dict) -> dict:
    """A run's timing: wall time, time in the notebook's cells, the rest, and how its kernel was had.

    Parameters
    ----------
    wall_s : float
        Seconds from the run's start to its end in the worker (kernel, papermill, shutdown request).
    nb : nbformat.NotebookNode or None
        The executed notebook (papermill's ``duration`` of each cell), None if papermill raised.
    info : dict
        :meth:`KernelPool.take`'s dict, or ``{"kernel": "cold"}``.

    Returns
    -------
    dict
        ``wall_s``, ``cells_s`` (None without a notebook), ``overhead_s`` = wall - cells (kernel
        start and wait, papermill's reading, parameters and writing, shutdown: what the run spent
        outside its cells), ``kernel``, ``kernel_wait_s``, ``kernel_start_s`` (hidden), ``prewarm_s``,
        and ``cold_reason`` when given.
    """
    cells = None
    if nb is not None:
        cells = sum(float((c.get("metadata", {}).get("papermill", {}) or {}).get("duration") or 0.0)
                    for c in nb.get("cells", []) if c.get("cell_type") == "code")
    out = {"wall_s": round(wall_s, 4), "cells_s": None if cells is None else round(cells, 4),
           "overhead_s": None if cells is None else round(max(wall_s - cells, 0.0), 4)}
    for k in ("kernel", "forked", "kernel_wait_s", "kernel_start_s", "prewarm_s", "cold_reason"):
        if info.get(k) is not None:
            out[k] = round(info[k], 4) if isinstance(info[k], float) else info[k]
    return out


def overhead_line(timings) -> str | None:
    """The sweep's summary of its runs' overhead, e.g. ``"overhead: 0.31 s a run outside the cells ..."``.

    Parameters
    ----------
    timings : iterable of dict or None
        :func:`run_timing` of the runs that ran (None entries are skipped).

    Returns
    -------
    str or None
        None when no run reported a timing.
    """
    ts = [t for t in timings if isinstance(t, dict) and t.get("overhead_s") is not None]
    if not ts:
        return None
    n = len(ts)
    mean = lambda k: sum(float(t.get(k) or 0.0) for t in ts) / n  # noqa: E731
    warm = [t for t in ts if t.get("kernel") == "warm"]
    line = (f"overhead: {mean('overhead_s'):.2f} s a run outside the notebook's cells "
            f"({mean('wall_s'):.2f} s a run, {mean('cells_s'):.2f} s in the cells; {n} runs")
    if warm:
        hidden = sum(float(t["kernel_start_s"]) for t in warm) / len(warm)
        waited = sum(float(t.get("kernel_wait_s") or 0.0) for t in warm) / len(warm)
        forked = sum(bool(t.get("forked")) for t in warm)
        line += (f", {len(warm)} with a warm kernel{f' ({forked} forked)' if forked else ''}: its start and "
                 f"imports, {hidden:.2f} s, ran behind the run "
                 f"before, {waited:.2f} s waited for")
    return line + ")"
