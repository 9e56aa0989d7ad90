"""Worker processes that die with their parent: the one process pool of bitlab (:class:`pebble.ProcessPool`).

Sweeps (:mod:`bitlab.runs.executors`), independent restarts (:mod:`bitlab.patterns.restarts`) and the
chapter-6 studies (:mod:`bitlab.thesis.chapter6`, :mod:`bitlab.thesis.search_evidence`) all run their
processes in a pool made by :func:`process_pool`, whose workers

* die with their parent (:func:`die_with_parent`, the pool's initializer): the kernel sends them SIGTERM
  when the thread that started them ends (``prctl(PR_SET_PDEATHSIG)`` on Linux), and a watchdog thread in
  each exits within :data:`WATCHDOG_PERIOD_S` once the parent process is gone;
* ignore SIGINT (pebble's workers do: a terminal's Ctrl-C reaches the whole process group, the parent
  decides) and turn the first SIGTERM into ``SystemExit``, so a stopped run's own clean-up (its kernel, its
  temporary folder) runs before the worker exits;
* are replaced by pebble when one dies (SIGKILL, out-of-memory killer): the task it ran fails with
  :class:`pebble.ProcessExpired`, the others go on.

Leaving a ``with process_pool(...)`` block by an exception (Ctrl-C's ``KeyboardInterrupt`` among them) stops
the workers at once (SIGTERM, SIGKILL after pebble's 3 s) instead of waiting for the tasks still queued.
Workers are forked on Linux and spawned elsewhere.
"""
from __future__ import annotations

import ctypes
import multiprocessing as mp
import os
import signal
import sys
import threading
import time

import pebble
import pebble.common

__all__ = ["WATCHDOG_PERIOD_S", "die_with_parent", "map_in_processes", "process_pool"]

#: Seconds between two checks of the worker's parent PID by the watchdog thread (s).
WATCHDOG_PERIOD_S = 0.25
_PR_SET_PDEATHSIG = 1          # from <linux/prctl.h>


def die_with_parent(parent_pid: int, signum: int = signal.SIGKILL) -> None:
    """Make the calling process exit when the process ``parent_pid`` (its parent) dies.

    Parameters
    ----------
    parent_pid : int
        PID of the parent at the time the caller was started. If the parent is already gone
        (the caller has been re-parented), the caller exits at once with status 70.
    signum : int
        The signal the kernel sends on Linux when the parent thread that started the caller ends
        (default SIGKILL; pool workers ask for SIGTERM, so that their clean-up runs).

    Notes
    -----
    Linux: ``prctl(PR_SET_PDEATHSIG, signum)``. Everywhere: a daemon thread compares :func:`os.getppid`
    with ``parent_pid`` every :data:`WATCHDOG_PERIOD_S` seconds and calls :func:`os._exit` (status 70) on a
    change, also when a handler of ``signum`` did not end the process.
    """
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signum), 0, 0, 0)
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
    signal.signal(signal.SIGTERM, signal.SIG_IGN)    # once: a second SIGTERM must not cut the clean-up short
    raise SystemExit(128 + signum)                   # the run's finally blocks clean up


def _start_worker(parent_pid: int, initializer, initargs) -> None:
    """pebble's initializer of every worker: die with the parent, SIGTERM as SystemExit, then ``initializer``."""
    die_with_parent(parent_pid, signal.SIGTERM)
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    if initializer is not None:
        initializer(*initargs)


def _run_task(fn, *args, **kwargs):
    """A task in a worker: ``fn(*args, **kwargs)``; on ``SystemExit`` (the first SIGTERM) the worker ends."""
    try:
        return fn(*args, **kwargs)
    except SystemExit as exc:   # the run's clean-up has run; end as pebble ends a terminated worker
        code = exc.code if isinstance(exc.code, int) and exc.code else 1   # pebble ignores a worker ending with 0
        pebble.common.process_exit(code)


class _Pool(pebble.ProcessPool):
    """A :class:`pebble.ProcessPool` whose tasks end their worker on SIGTERM and which stops its workers
    when its ``with`` block ends by an exception."""

    def schedule(self, function, args=(), kwargs={}, timeout=None):  # noqa: B006 - pebble's signature
        """:meth:`pebble.ProcessPool.schedule` of ``function`` run by :func:`_run_task`."""
        return super().schedule(_run_task, args=(function, *args), kwargs=kwargs, timeout=timeout)

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.stop()
        self.close()
        self.join()


def process_pool(workers: int, initializer=None, initargs=()) -> pebble.ProcessPool:
    """A pool of ``workers`` processes that die with this one; see the module's notes.

    Parameters
    ----------
    workers : int
        Worker processes (>= 1).
    initializer : callable, optional
        ``initializer(*initargs)``, run once in every worker when it starts (a replacement too).
    initargs : tuple
        Its arguments (picklable where workers are spawned).

    Returns
    -------
    pebble.ProcessPool
        Used as a context manager; ``close()`` then ``join()`` (or ``stop()`` then ``join()``) otherwise.
        Give tasks with ``schedule(fn, args=...)`` (pebble's ``submit`` takes a timeout first).
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r}; allowed: an integer >= 1")
    ctx = mp.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    return _Pool(max_workers=workers, initializer=_start_worker, initargs=(os.getpid(), initializer, tuple(initargs)),
                 context=ctx)


def map_in_processes(fn, args, workers: int, initializer=None, initargs=(), bar=None) -> list:
    """``[fn(a) for a in args]`` in a :func:`process_pool` of ``workers`` processes, in the order of ``args``.

    Parameters
    ----------
    fn : callable
        A module-level function (or a partial of one).
    args : iterable
        One argument per task.
    workers : int
        Worker processes (>= 1; at most one per task is started).
    initializer, initargs
        Of :func:`process_pool`.
    bar : callable, optional
        ``bar(iterable, total)``: a progress bar over the results as they arrive in order.

    Returns
    -------
    list
        The results; the first task that failed raises its exception here (the others are stopped).
    """
    args = list(args)
    bar = bar or (lambda it, total: it)
    if not args:
        return []
    with process_pool(max(1, min(workers, len(args))), initializer, initargs) as pool:
        futures = [pool.schedule(fn, args=(a,)) for a in args]
        return list(bar((f.result() for f in futures), len(futures)))
