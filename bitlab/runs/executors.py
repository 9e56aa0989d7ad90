"""Executors for sweeps: isolated worker processes that die with their parent, an in-process one, and dask.

Every executor has the same small interface, driven by one loop in :mod:`bitlab.runs.engine`:
``submit(key, arg)`` while ``free`` > 0, ``poll(timeout)`` returning finished ``(key, ok, value)``
triples, ``terminate()`` for the runs in flight, and ``shutdown()``.

:class:`ProcessExecutor` runs each run as a task of bitlab's one process pool (:func:`bitlab.pool.process_pool`,
pebble workers that die with the sweep, ignore SIGINT and clean up on SIGTERM). A worker that dies (SIGKILL,
out-of-memory killer, segfault) costs only its run, which comes back as ``ok=False`` with the reason (signal
name and worker PID); pebble replaces the worker and the other runs go on. Runs that no worker had taken when
pebble gave up on a pool whose idle workers all died are given once more to a new pool.
"""
from __future__ import annotations

import pickle
import signal
from concurrent.futures import FIRST_COMPLETED, wait
from concurrent.futures.process import BrokenProcessPool

from pebble import ProcessExpired

from ..pool import process_pool

__all__ = ["SCHEDULER_TIMEOUT_S", "ProcessExecutor", "InlineExecutor", "DaskExecutor", "make_executor"]

#: Seconds to wait for a dask scheduler to answer before refusing ``--scheduler`` (s).
SCHEDULER_TIMEOUT_S = 10.0
_INTERRUPTED = "interrupted: the run was stopped by a second interrupt (SIGINT) to the sweep"
_WORKER = {}                     # in a worker: the run function, set once by the pool's initializer


def _remember(fn) -> None:
    _WORKER["fn"] = fn


def _call(arg) -> tuple:
    """One run in a worker: ``(True, fn(arg))``, or ``(False, reason)`` when it raised or cannot be sent back."""
    try:
        out = (True, _WORKER["fn"](arg))
    except SystemExit:                # SIGTERM from the parent: the run is stopped, the worker ends
        raise
    except BaseException as exc:  # noqa: BLE001 - a run's failure is data, never the worker's end
        return False, f"{type(exc).__name__}: {exc}"
    try:
        pickle.dumps(out)
    except Exception as exc:  # noqa: BLE001 - e.g. an unpicklable result
        return False, f"the run's result could not be sent back: {type(exc).__name__}: {exc}"
    return out


def _death_reason(pid: int, exitcode) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        why = " (as the out-of-memory killer does)" if -exitcode == signal.SIGKILL else ""
        return f"WorkerDied: worker process {pid} was killed by {name}{why} during this run"
    return f"WorkerDied: worker process {pid} exited with status {exitcode} during this run"


def _outcome(future) -> tuple:
    try:
        return future.result()
    except ProcessExpired as exc:
        return False, _death_reason(exc.pid, exc.exitcode)
    except Exception as exc:  # noqa: BLE001 - the pool's own failure (a broken pool, a cancelled task)
        return False, f"{type(exc).__name__}: {exc}"


class ProcessExecutor:
    """``workers`` runs at once in a :func:`bitlab.pool.process_pool`, each ``fn(arg)`` one task.

    Parameters
    ----------
    workers : int
        Number of worker processes (>= 1).
    fn : callable
        ``fn(arg) -> value``, run in the workers (picklable when workers are spawned).
    """

    def __init__(self, workers: int, fn):
        self._workers, self._fn, self._futures, self._redone = workers, fn, {}, set()
        self._pool = process_pool(workers, _remember, (fn,))

    @property
    def busy(self) -> int:
        """Runs in flight."""
        return len(self._futures)

    @property
    def free(self) -> int:
        """Idle workers."""
        return self._workers - len(self._futures)

    def submit(self, key, arg) -> None:
        """Give ``arg`` to the pool; ``key`` comes back with its outcome.

        Parameters
        ----------
        key : hashable
            Run identity, returned with the outcome.
        arg : object
            Argument of the task function (picklable).
        """
        try:
            future = self._pool.schedule(_call, args=(arg,))
        except RuntimeError:          # pebble broke the pool (every worker died while none had a task)
            self._restart()
            future = self._pool.schedule(_call, args=(arg,))
        self._futures[future] = (key, arg)

    def poll(self, timeout: float) -> list:
        """Wait up to ``timeout`` s; return ``(key, ok, value)`` of every run that ended.

        Parameters
        ----------
        timeout : float
            Longest wait, s.
        """
        if not self._futures:
            return []
        done, _ = wait(self._futures, timeout=timeout, return_when=FIRST_COMPLETED)
        out = []
        for f in [f for f in self._futures if f in done]:          # in the order the runs were given
            key, arg = self._futures.pop(f)
            if isinstance(f.exception(), BrokenProcessPool) and key not in self._redone:
                self._redone.add(key)     # pebble gave up on a run no worker had taken (its idle workers died)
                self.submit(key, arg)
            else:
                out.append((key, *_outcome(f)))
        return out

    def _restart(self) -> None:
        self._pool.stop()
        self._pool.join()
        self._pool = process_pool(self._workers, _remember, (self._fn,))

    def terminate(self) -> list:
        """Stop the runs in flight (SIGTERM, then SIGKILL) with every worker; return the runs as interrupted."""
        keys, self._futures = [key for key, _ in self._futures.values()], {}
        self._restart()               # the new pool starts its workers only when it is given a run
        return [(key, False, _INTERRUPTED) for key in keys]

    def shutdown(self) -> None:
        """Stop every worker (SIGTERM: an idle worker exits at once, a busy one after its run's clean-up)."""
        self._futures = {}
        self._pool.stop()
        self._pool.join()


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
        self._closed = False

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
