"""Independent restarts of the insert-row search: the budget in seconds, the anytime loop and the restarts'
spread (the search record of :class:`bitlab.patterns.search.RowOptimum`).

A *restart* is one call ``fn(tracker, arg)`` of a search on a fresh :class:`bitlab.patterns.objective.Tracker`
over the shared objective: a polish start of ``optimise_row(method="best")``, or, for a budget in seconds, one
complete ``budget="quick"`` search with its own seed (:func:`restart_seed`). Restarts never see each other, so
they can run in any order or in other processes; :func:`merge` folds them into the caller's tracker in a fixed
order (the order of ``args``, or of the restart index), with the same rule as one serial search (the first
strictly lower objective wins), the same evaluation count and the same history. So a parallel run
(``workers=2``) gives the serial run's row, objective, evaluation count and history to the last bit.

Time budget (:func:`anytime`): restart ``k`` uses seed :func:`restart_seed` ``(seed, k)`` (``k = 0`` is
``seed`` itself, so restart 0 is exactly the ``budget="quick"`` search of that seed); another restart starts
while the time spent plus the mean restart's time fits in the budget; at least one restart is always complete.
Everything is seeded and deterministic except how many restarts fit in the time.
"""
from __future__ import annotations

import math
import time
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass, field
from numbers import Real

import numpy as np

from ..checks import check_int
from ..pool import map_in_processes, process_pool
from ..vibration.reduction import reduction_pct
from .objective import Tracker

__all__ = ["BUDGET_NAMES", "LONG_METHODS", "Restart", "anytime", "check_budget", "check_workers", "merge", "restart_seed",
           "run_restart", "run_restarts", "spread_pct"]

#: Named budgets of every method (``method="best"`` and ``"vnd"`` also take ``"long"``). ``"auto"`` (the default of
#: :func:`bitlab.optimise_row`) is ``"normal"``, except for rows of at most
#: :data:`bitlab.patterns.relocation.SMALL_ROW` inserts: there the screened descent with symmetric starts.
BUDGET_NAMES = ("auto", "normal", "quick")
#: The methods that also take ``budget="long"`` (the screened descent with symmetric starts).
LONG_METHODS = ("best", "vnd")


def check_budget(budget, method: str = "best"):
    """A search budget: one of the names, or a time in seconds (finite, > 0).

    Parameters
    ----------
    budget : str or float
        ``"auto"``, ``"normal"``, ``"quick"`` (``method="best"`` and ``"vnd"`` also ``"long"``) or seconds of an
        anytime search.
    method : str
        The search method (decides whether ``"long"`` is allowed).

    Returns
    -------
    str or float
        The name, or the seconds as a float.
    """
    names = BUDGET_NAMES + (("long",) if method in LONG_METHODS else ())
    allowed = f"one of {sorted(names)} or a time in seconds > 0"
    if isinstance(budget, str):
        if budget not in names:
            extra = " ('long' is for method='best' or 'vnd')" if budget == "long" else ""
            raise ValueError(f"budget = {budget!r} is not a budget{extra}; allowed: {allowed}")
        return budget
    if isinstance(budget, (bool, np.bool_)) or not isinstance(budget, Real):
        raise TypeError(f"budget = {budget!r} is neither a budget name nor a number (a {type(budget).__name__}); "
                        f"allowed: {allowed}")
    seconds = float(budget)
    if not math.isfinite(seconds) or seconds <= 0.0:
        raise ValueError(f"budget = {budget!r} s is not a finite time > 0; allowed: {allowed}")
    return seconds


def check_workers(workers) -> int:
    """Worker processes of a search: an integer in [1, 64] (1: in this process).

    Parameters
    ----------
    workers : int
        The requested number of processes.

    Returns
    -------
    int
        ``workers``, checked.
    """
    return check_int("workers", workers, lo=1, hi=64)


def restart_seed(seed: int, k: int) -> int:
    """The seed of restart ``k`` of a search seeded ``seed``: ``seed`` for ``k = 0``, else a value in
    [0, 2**32 - 1] drawn from :class:`numpy.random.SeedSequence` ``([seed, k])`` (fixed, independent of timing).

    Parameters
    ----------
    seed : int
        The search's seed.
    k : int
        The restart's index, >= 0.
    """
    return int(seed) if k == 0 else int(np.random.SeedSequence([int(seed), int(k)]).generate_state(1)[0])


@dataclass
class Restart:
    """What one restart reached.

    Attributes
    ----------
    best : float
        Its best objective, J.
    best_x : numpy.ndarray
        Its best row, degrees.
    evaluations : int
        Objective evaluations it spent.
    history : list
        (evaluations since the restart began, its best so far) pairs.
    seconds : float
        Its wall time, s.
    """

    best: float
    best_x: np.ndarray
    evaluations: int
    history: list = field(default_factory=list)
    seconds: float = 0.0


def run_restart(obj, fn, arg, callback=None) -> Restart:
    """Run ``fn(tracker, arg)`` on a fresh tracker of ``obj`` and return what it reached.

    ``obj.evaluations`` is left as it was (:func:`merge` advances it), so the same call in another process
    gives the same :class:`Restart`.

    Parameters
    ----------
    obj : RowObjective
        The objective.
    fn : callable
        ``fn(tracker, arg)``: the restart's search.
    arg : object
        Its argument (a start row, a seed).
    callback : callable, optional
        ``callback(evaluations, restart's best)`` after every evaluation (absolute evaluation count).
    """
    t0 = time.perf_counter()
    before = obj.evaluations
    sub = Tracker(obj, callback)
    fn(sub, arg)
    spent = obj.evaluations - before
    obj.evaluations = before
    return Restart(float(sub.best), sub.best_x, spent, [(e - before, b) for e, b in sub.history],
                   time.perf_counter() - t0)


def merge(track: Tracker, r: Restart) -> None:
    """Fold restart ``r`` into ``track`` as if it had run there: evaluations advanced, history extended with
    the running best, the best row taken if strictly lower.

    Parameters
    ----------
    track : Tracker
        The caller's tracker (its objective's ``evaluations`` is advanced); a
        :class:`bitlab.patterns.relocation.SearchTracker` too (the descents of ``method="vnd"``).
    r : Restart
        The restart, from :func:`run_restart` (or a descent's, :mod:`bitlab.patterns.relocation`).
    """
    base, best = track.obj.evaluations, track.best
    track.history.extend((base + e, min(best, b)) for e, b in r.history)
    track.obj.evaluations = base + r.evaluations
    if r.best < track.best:
        track.best, track.best_x = r.best, r.best_x


def _forward(track: Tracker):
    """The callback of a restart run in this process: the caller's callback with the caller's running best."""
    if track.callback is None:
        return None
    best = track.best
    return lambda e, b: track.callback(e, min(best, b))


_WORKER = {}


def _init_worker(obj, fn) -> None:
    _WORKER["obj"], _WORKER["fn"] = obj, fn


def _in_worker(arg) -> Restart:
    return run_restart(_WORKER["obj"], _WORKER["fn"], arg)


def run_restarts(track: Tracker, fn, args, workers: int = 1, bar=None) -> list:
    """Run ``fn(tracker, arg)`` for every ``arg`` as independent restarts and merge them into ``track`` in the
    order of ``args``; in ``workers`` processes when ``workers`` > 1 (and no callback), with the same result.

    Parameters
    ----------
    track : Tracker
        The caller's tracker (its objective and best so far).
    fn : callable
        ``fn(tracker, arg)``, a module-level function (or a partial of one) when ``workers`` > 1.
    args : sequence
        One argument per restart.
    workers : int
        Processes (1: in this process).
    bar : callable, optional
        ``bar(iterable, total)``: a progress bar over the finished restarts.

    Returns
    -------
    list of Restart
        In the order of ``args``.
    """
    args = list(args)
    bar = bar or (lambda it, total: it)
    if workers <= 1 or len(args) < 2 or track.callback is not None:
        out = []
        for a in bar(args, len(args)):
            out.append(run_restart(track.obj, fn, a, _forward(track)))
            merge(track, out[-1])
        return out
    out = map_in_processes(_in_worker, args, workers, _init_worker, (track.obj, fn), bar)
    for r in out:
        merge(track, r)
    return out


def anytime(track: Tracker, fn, seed: int, seconds: float, workers: int = 1) -> list:
    """Restarts ``fn(tracker, restart_seed(seed, k))``, k = 0, 1, ..., until ``seconds`` are spent (at least one
    complete); merged into ``track`` in the order of k. Returns the restarts (list of :class:`Restart`).

    A restart starts while the time spent plus the mean restart's time fits in ``seconds``, so the search ends
    within ``seconds`` plus one restart. With ``workers`` > 1 (and no callback) ``workers`` restarts run at once
    in processes (the first ``workers`` always); the result is the serial run's with the same number of
    restarts, to the last bit.

    Parameters
    ----------
    track : Tracker
        The caller's tracker.
    fn : callable
        ``fn(tracker, seed)``: one complete restart (module-level, or a partial of one, for workers > 1).
    seed : int
        The search's seed (restart 0's).
    seconds : float
        The time budget, s.
    workers : int
        Processes (1: in this process).
    """
    start = time.perf_counter()
    if workers <= 1 or track.callback is not None:
        out = []
        while not out or (time.perf_counter() - start) * (len(out) + 1) / len(out) <= seconds:
            out.append(run_restart(track.obj, fn, restart_seed(seed, len(out)), _forward(track)))
            merge(track, out[-1])
        return out
    done, running, k = {}, {}, 0
    with process_pool(workers, _init_worker, (track.obj, fn)) as pool:
        while running or k == 0:
            while len(running) < workers and (k < workers or _fits(start, done, seconds)):
                running[pool.schedule(_in_worker, args=(restart_seed(seed, k),))] = k
                k += 1
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for f in finished:
                done[running.pop(f)] = f.result()
    out = [done[i] for i in range(k)]
    for r in out:
        merge(track, r)
    return out


def _fits(start: float, done: dict, seconds: float) -> bool:
    """Whether one more restart of the mean measured time ends within ``seconds`` of ``start``."""
    if not done:
        return False
    mean = sum(r.seconds for r in done.values()) / len(done)
    return time.perf_counter() - start + mean <= seconds


def spread_pct(finals, even_value: float) -> tuple:
    """(best, median, worst) reduction (%) against the even row of the restarts' final objectives (J).

    Parameters
    ----------
    finals : sequence of float
        Each restart's final (best) objective, J.
    even_value : float
        The even row's objective, J.
    """
    e = np.asarray(finals, dtype=float)
    return tuple(float(reduction_pct(v, even_value)) for v in (e.min(), np.median(e), e.max()))
