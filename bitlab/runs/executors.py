"""Executors for sweeps: isolated worker processes that die with their parent, an in-process one, and dask.

Every executor has the same small interface, driven by one loop in :mod:`bitlab.runs.sweep`:
``submit(key, arg)`` while ``free`` > 0, ``poll(timeout)`` returning finished ``(key, ok, value)``
triples, ``terminate()`` for the runs in flight, and ``shutdown()``.

:class:`ProcessExecutor` runs each run in one of ``workers`` long-lived worker processes that it
tracks one by one, so that

* a worker that dies (SIGKILL, out-of-memory killer, segfault) costs only the run it was doing: that
  run comes back as ``ok=False`` with the reason (signal name and worker PID), a fresh worker takes
  its place and the other runs go on;
* workers die with their parent: on Linux each worker asks the kernel for SIGKILL when its parent
  thread dies (``prctl(PR_SET_PDEATHSIG)`` through :mod:`ctypes`), and on every platform a watchdog
  thread in the worker polls :func:`os.getppid` and exits within :data:`WATCHDOG_PERIOD_S` once it
  changes. Jupyter kernels started by a worker (papermill) poll their own parent the same way
  (``JPY_PARENT_PID``), so they follow within about a second;
* workers ignore SIGINT (a terminal's Ctrl-C reaches the whole process group); the parent decides.
  SIGTERM (the parent stopping a run) raises ``SystemExit`` in the worker, so the run's own clean-up
  (its kernel, its temporary folder) runs before the worker exits; SIGKILL follows after a grace time.

Worker processes are forked on Linux (start-up in milliseconds) and spawned elsewhere. The death
signal is tied to the thread that starts the workers, so drive an executor from one thread.
"""
from __future__ import annotations

import ctypes
import multiprocessing as mp
import os
import signal
import sys
import threading
import time
from multiprocessing.connection import wait as _wait_any

__all__ = ["WATCHDOG_PERIOD_S", "SCHEDULER_TIMEOUT_S", "ProcessExecutor", "InlineExecutor", "DaskExecutor",
           "make_executor", "die_with_parent"]

#: Seconds between two checks of the worker's parent PID by the watchdog thread (s).
WATCHDOG_PERIOD_S = 0.25
#: Seconds to wait for a dask scheduler to answer before refusing ``--scheduler`` (s).
SCHEDULER_TIMEOUT_S = 10.0
_PR_SET_PDEATHSIG = 1          # from <linux/prctl.h>
_INTERRUPTED = "interrupted: the run was stopped by a second interrupt (SIGINT) to the sweep"


def die_with_parent(parent_pid: int) -> None:
    """Make the calling process exit when the process ``parent_pid`` (its parent) dies.

    Parameters
    ----------
    parent_pid : int
        PID of the parent at the time the caller was started. If the parent is already gone
        (the caller has been re-parented), the caller exits at once with status 70.

    Notes
    -----
    Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)``; the kernel kills the caller when the parent
    thread that created it exits. Everywhere: a daemon thread compares :func:`os.getppid` with
    ``parent_pid`` every :data:`WATCHDOG_PERIOD_S` seconds and calls :func:`os._exit` on a change.
    """
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):   # pragma: no cover - no libc prctl: the watchdog remains
            pass
    if os.getppid() != parent_pid:
        os._exit(70)

    def watch():
        while True:
            time.sleep(WATCHDOG_PERIOD_S)
            if os.getppid() != parent_pid:
                os._exit(70)

    threading.Thread(target=watch, name="bitlab-parent-watchdog", daemon=True).start()


def _exit_on_sigterm(signum, frame):
    raise SystemExit(128 + signum)        # the run's finally blocks clean up (its kernel, its temporary folder)


def _worker_main(conn, parent_pid: int, fn) -> None:
    die_with_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    while True:
        try:
            arg = conn.recv()
        except (EOFError, OSError):
            return
        if arg is None:
            return
        try:
            out = (True, fn(arg))
        except SystemExit:                # SIGTERM from the parent: the run is stopped, the worker ends
            raise
        except BaseException as exc:  # noqa: BLE001 - a run's failure is data, never the worker's end
            out = (False, f"{type(exc).__name__}: {exc}")
        try:
            conn.send(out)
        except Exception as exc:  # noqa: BLE001 - e.g. an unpicklable result
            conn.send((False, f"the run's result could not be sent back: {type(exc).__name__}: {exc}"))


def _death_reason(pid: int, exitcode) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        why = " (as the out-of-memory killer does)" if -exitcode == signal.SIGKILL else ""
        return f"WorkerDied: worker process {pid} was killed by {name}{why} during this run"
    return f"WorkerDied: worker process {pid} exited with status {exitcode} during this run"


class _Worker:
    def __init__(self, ctx, fn):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker_main, args=(child, os.getpid(), fn), daemon=True,
                                name="bitlab-sweep-worker")
        self.proc.start()
        child.close()
        self.key = None

    def stop(self, grace_s: float) -> None:
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(grace_s)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(grace_s)
        self.conn.close()


class ProcessExecutor:
    """``workers`` tracked worker processes running ``fn(arg)`` one run at a time each.

    Parameters
    ----------
    workers : int
        Number of worker processes (>= 1).
    fn : callable
        ``fn(arg) -> value``, run in the workers (picklable when workers are spawned).
    """

    def __init__(self, workers: int, fn):
        method = "fork" if sys.platform.startswith("linux") else "spawn"
        self._ctx = mp.get_context(method)
        self._fn = fn
        self._workers = [_Worker(self._ctx, fn) for _ in range(workers)]

    @property
    def pids(self) -> list:
        """PIDs of the current worker processes."""
        return [w.proc.pid for w in self._workers]

    @property
    def busy(self) -> int:
        """Runs in flight."""
        return sum(w.key is not None for w in self._workers)

    @property
    def free(self) -> int:
        """Idle workers."""
        return len(self._workers) - self.busy

    def submit(self, key, arg) -> None:
        """Send ``arg`` to an idle worker; ``key`` comes back with its outcome.

        Parameters
        ----------
        key : hashable
            Run identity, returned with the outcome.
        arg : object
            Argument of the task function (picklable).
        """
        i, w = next((i, w) for i, w in enumerate(self._workers) if w.key is None)
        if not w.proc.is_alive():           # died while idle: replace it before it takes a run
            w.stop(1.0)
            w = self._workers[i] = _Worker(self._ctx, self._fn)
        w.key = key
        try:
            w.conn.send(arg)
        except (BrokenPipeError, OSError):
            pass                        # the worker is already dead: poll() reports it

    def poll(self, timeout: float) -> list:
        """Wait up to ``timeout`` s; return ``(key, ok, value)`` of every run that ended.

        Parameters
        ----------
        timeout : float
            Longest wait, s.
        """
        busy = [w for w in self._workers if w.key is not None]
        if not busy:
            return []
        ready = set(_wait_any([w.conn for w in busy] + [w.proc.sentinel for w in busy], timeout))
        done = []
        for i, w in enumerate(self._workers):
            if w.key is None or (w.conn not in ready and w.proc.sentinel not in ready):
                continue
            outcome = None
            try:
                if w.conn.poll():
                    outcome = w.conn.recv()
            except (EOFError, OSError):
                outcome = None
            key = w.key
            if outcome is None:            # no answer: the worker died
                w.proc.join(5.0)
                outcome = (False, _death_reason(w.proc.pid, w.proc.exitcode))
                w.stop(1.0)
                self._workers[i] = _Worker(self._ctx, self._fn)
            else:
                w.key = None
            done.append((key, *outcome))
        return done

    def terminate(self) -> list:
        """Stop the runs in flight (SIGTERM, then SIGKILL) and drop their workers; return the runs as interrupted."""
        busy = [w for w in self._workers if w.key is not None]
        for w in busy:
            w.stop(3.0)
        self._workers = [w for w in self._workers if w.key is None]
        return [(w.key, False, _INTERRUPTED) for w in busy]

    def shutdown(self) -> None:
        """Stop every worker (idle ones are asked to exit, busy ones terminated)."""
        for w in self._workers:
            if w.key is None:
                try:
                    w.conn.send(None)
                except (BrokenPipeError, OSError):
                    pass
        deadline = time.monotonic() + 3.0
        for w in self._workers:
            w.proc.join(max(0.0, deadline - time.monotonic()))
            w.stop(1.0)
        self._workers = []


class InlineExecutor:
    """Runs ``fn(arg)`` in the calling process, one run per :meth:`poll` (no isolation).

    Parameters
    ----------
    fn : callable
        ``fn(arg)``, run for each submitted argument.
    """

    def __init__(self, fn):
        self._fn = fn
        self._job = None
        self.pids = [os.getpid()]

    @property
    def busy(self) -> int:
        """Runs in flight (0 or 1)."""
        return int(self._job is not None)

    @property
    def free(self) -> int:
        """Free slots (0 or 1)."""
        return 1 - self.busy

    def submit(self, key, arg) -> None:
        """Start ``fn(arg)`` for the run ``key``.

        Parameters
        ----------
        key : hashable
            Run identity, returned with the outcome.
        arg : object
            Argument of the task function.
        """
        self._job = (key, arg)

    def poll(self, timeout: float) -> list:
        """Finished runs as (key, ok, value) tuples, waiting up to ``timeout`` seconds.

        Parameters
        ----------
        timeout : float
            Longest wait, s (an inline run ends before the call returns).
        """
        if self._job is None:
            return []
        (key, arg), self._job = self._job, None
        try:
            return [(key, True, self._fn(arg))]
        except KeyboardInterrupt:
            return [(key, False, _INTERRUPTED)]
        except Exception as exc:  # noqa: BLE001
            return [(key, False, f"{type(exc).__name__}: {exc}")]

    def terminate(self) -> list:
        """Stop every run in flight; returns them as failed (key, False, reason) tuples."""
        return []

    def shutdown(self) -> None:
        """Release the executor's resources."""
        pass


class DaskExecutor:
    """Runs on dask.distributed: ``"local"`` (a LocalCluster of ``workers`` processes) or an address.

    Parameters
    ----------
    scheduler : str
        ``"local"`` or a scheduler's address.
    workers : int
        Worker processes of a local cluster.
    fn : callable
        ``fn(arg)``, run for each submitted argument.
    timeout_s : float, optional
        Longest wait for the scheduler, s (default :data:`SCHEDULER_TIMEOUT_S`).

    Raises
    ------
    ValueError
        When dask is not installed or no scheduler answers at ``scheduler`` within ``timeout_s``
        (default :data:`SCHEDULER_TIMEOUT_S`; the message names ``--scheduler``).
    """

    def __init__(self, scheduler: str, workers: int, fn, timeout_s: float | None = None):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ValueError("--scheduler needs the optional extra: pip install 'bitlab[dask]'") from exc
        self._fn, self._futures, self._limit = fn, {}, workers
        self.cluster = None
        try:
            if scheduler == "local":
                self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                            dashboard_address=None)
                self.client = Client(self.cluster)
            else:
                self.client = Client(scheduler, timeout=f"{timeout_s or SCHEDULER_TIMEOUT_S}s")
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            if self.cluster is not None:
                self.cluster.close()
            raise ValueError(f"--scheduler {scheduler!r}: no dask scheduler answered there "
                             f"({type(exc).__name__}: {exc}); give 'local' or a running scheduler's "
                             "address such as tcp://host:8786") from None
        self.pids, self._closed = [], False

    @property
    def busy(self) -> int:
        """Runs in flight."""
        return len(self._futures)

    @property
    def free(self) -> int:
        """Free worker slots."""
        return self._limit - len(self._futures)

    def submit(self, key, arg) -> None:
        """Start ``fn(arg)`` for the run ``key``.

        Parameters
        ----------
        key : hashable
            Run identity, returned with the outcome.
        arg : object
            Argument of the task function (sent to the dask cluster).
        """
        self._futures[self.client.submit(self._fn, arg, pure=False)] = key

    def poll(self, timeout: float) -> list:
        """Finished runs as (key, ok, value) tuples, waiting up to ``timeout`` seconds.

        Parameters
        ----------
        timeout : float
            Longest wait, s.
        """
        from dask.distributed import wait

        if not self._futures:
            return []
        try:
            wait(list(self._futures), timeout=timeout, return_when="FIRST_COMPLETED")
        except TimeoutError:
            return []
        done = []
        for fut in [f for f in self._futures if f.done()]:
            key = self._futures.pop(fut)
            try:
                done.append((key, True, fut.result()))
            except Exception as exc:  # noqa: BLE001 - KilledWorker, CancelledError, ...
                done.append((key, False, f"{type(exc).__name__}: {exc}"))
        return done

    def terminate(self) -> list:
        """Stop every run in flight; returns them as failed (key, False, reason) tuples."""
        done = [(key, False, _INTERRUPTED) for key in self._futures.values()]
        for fut in self._futures:
            fut.cancel()
        self._futures = {}
        return done

    def shutdown(self) -> None:
        """Release the executor's resources."""
        if self._closed:
            return
        self._closed = True
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def make_executor(workers: int, scheduler: str | None, fn, inline_ok: bool = False):
    """The executor for ``workers`` and ``scheduler``.

    Parameters
    ----------
    workers : int
        Parallel runs (>= 1).
    scheduler : str or None
        dask scheduler (``"local"`` or an address); None for local worker processes.
    fn : callable
        The run function ``fn(arg) -> value``.
    inline_ok : bool
        Run in the calling process when ``workers == 1`` and no scheduler is given.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r}; allowed: an integer >= 1")
    if scheduler:
        return DaskExecutor(scheduler, workers, fn)
    if inline_ok and workers == 1:
        return InlineExecutor(fn)
    return ProcessExecutor(workers, fn)
