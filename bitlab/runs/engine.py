"""The loop that runs a sweep's runs on an executor and keeps the store consistent under faults.

:func:`run_grid` takes the runs of a grid (name and parameters each), decides from the store
(:mod:`bitlab.runs.store`) which to reuse, runs the others on an executor
(:mod:`bitlab.runs.executors`), writes each run's provenance record in the parent as its outcome
arrives (a dead worker's run is recorded failed with the reason) and, after the last run ended,
writes the table of this grid's runs. SIGINT: the first stops new runs and waits for those in
flight, the second stops them; the table is written after either. A run writes into a staging
folder that replaces its earlier folder only once its record is written: a redo stopped by an
interrupt, a kill of its worker or of the sweep keeps the earlier record and files (``action``
"kept" in the table), and so does a redo that ran to its end but failed where the earlier run had
succeeded (the table's note and :attr:`SweepSummary.redo_failed` say so).
"""
from __future__ import annotations

import contextlib
import json
import signal
import sys
import threading
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from .. import provenance
from . import store
from .executors import InlineExecutor, make_executor

__all__ = ["RedoFailedWarning", "SweepSummary", "run_grid", "warn_redo_failed"]

_POLL_S = 0.2          # longest wait between two looks at the interrupt flags (s)


class RedoFailedWarning(RuntimeWarning):
    """A redo ran to its end but failed; the run's earlier good record was kept (:func:`warn_redo_failed`)."""


def warn_redo_failed(summary, label: str) -> None:
    """Warn of every redo of ``summary`` that failed, its earlier good record kept (a table row alone is silent).

    Parameters
    ----------
    summary : SweepSummary
        The sweep's summary (:attr:`SweepSummary.redo_failed`).
    label : str
        The sweep's name, for the message.
    """
    import warnings

    for run, error in summary.redo_failed:
        warnings.warn(f"sweep {label!r}: the redo of run {run} failed ({error}); its earlier record is kept",
                      RedoFailedWarning, stacklevel=3)


@dataclass
class SweepSummary:
    """What a sweep did.

    Attributes
    ----------
    out_dir : Path or None
        The sweep folder (None for an in-memory sweep).
    table : pandas.DataFrame
        One row per run of this grid, in grid order (``status`` is ``"not run"`` for runs an
        interrupt kept from starting).
    ok, failed, skipped : int
        Runs that ran and succeeded, ran and failed, and were reused (or kept).
    interrupted : bool
        Whether a SIGINT ended the sweep early.
    redone : list of (str, str)
        ``(run, reason)`` of finished runs done again (corrupt, changed, stale, ...); a redo that did not
        finish keeps the earlier record (``action`` "kept", counted in ``skipped``) and is not listed.
    warnings : list of str
        Problems found and ignored, e.g. an unreadable record of a run outside this grid.
    timings : list of dict
        The ``timing`` of every run that ran and reported one (notebook runs:
        :func:`bitlab.runs.warm_kernels.run_timing`), in grid order.
    redo_failed : list of (str, str)
        ``(run, error)`` of redos that ran to their end but failed where the earlier run had succeeded: the
        earlier record, files and table row are kept (``action`` "kept"); counted in ``failed``.
    """

    out_dir: Path | None
    table: pd.DataFrame
    ok: int
    failed: int
    skipped: int
    interrupted: bool = False
    redone: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    timings: list = field(default_factory=list)
    redo_failed: list = field(default_factory=list)


class _Interrupts:
    """SIGINT while the sweep runs: the first stops new runs, the second stops those in flight."""

    def __init__(self, inline: bool):
        self.count, self.inline, self.old = 0, inline, None

    def _handle(self, signum, frame):
        self.count += 1
        if self.count == 1:
            print("bitlab sweep: interrupted; waiting for the runs in flight (interrupt again to stop them)",
                  file=sys.stderr, flush=True)
        elif self.inline:
            raise KeyboardInterrupt

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self.old = signal.signal(signal.SIGINT, self._handle)
        return self

    def __exit__(self, *exc):
        if self.old is not None:
            signal.signal(signal.SIGINT, self.old)
        return False


def _drive(executor, jobs, on_result, bar, inline: bool) -> bool:
    """Feed ``jobs`` ``(key, arg)`` to ``executor`` until all ended or interrupted; True if interrupted."""
    pending = deque(jobs)
    with _Interrupts(inline) as intr:
        while pending or executor.busy:
            try:
                while pending and executor.free > 0 and not intr.count:
                    executor.submit(*pending.popleft())
                done = executor.terminate() if intr.count >= 2 else executor.poll(_POLL_S)
            except KeyboardInterrupt:
                intr.count, done = max(intr.count, 2), executor.terminate()
            for key, ok, value in done:
                on_result(key, ok, value)
                bar.update(1)
            if intr.count and not executor.busy:
                break
    return bool(intr.count)


def _interrupted(value) -> bool:
    """Whether a worker's outcome is a notebook stopped by SIGINT (its kernel raised KeyboardInterrupt)."""
    error = value.get("error") if isinstance(value, dict) else None
    return isinstance(error, dict) and error.get("ename") == "KeyboardInterrupt"


def _error_text(error) -> str:
    """A run's ``error`` (a notebook's cell, ename and evalue, or a task's text) in one line."""
    if isinstance(error, dict):
        cell = f" in cell {error['cell']}" if error.get("cell") is not None else ""
        return f"{error.get('ename')}: {error.get('evalue')}{cell}"
    return str(error)


def _cell(v):
    return json.dumps(v) if isinstance(v, (list, dict)) else v


def _row(name, params, rec, res, action, note, flat: bool, stored: bool) -> dict:
    status = rec.get("status", "not run")
    error = rec.get("error")
    error = error.get("evalue") if isinstance(error, dict) else error
    if flat:
        row = ({"run": name} if stored else {}) | dict(params) | dict(res) | {"status": status, "error": error}
        return row | ({"action": action, "note": note} if stored else {})
    timing = rec.get("timing") if isinstance(rec.get("timing"), dict) else {}
    row = {"run": name, "status": status, "action": action, "note": note, "seconds": rec.get("seconds"),
           "overhead_s": timing.get("overhead_s"), "kernel": timing.get("kernel"),
           "bitlab_version": rec.get("bitlab_version"), "git_revision": rec.get("git_revision"), "error": error}
    row |= {f"param.{k}": _cell(v) for k, v in params.items()}
    return row | {f"result.{k}": _cell(v) for k, v in res.items()}


def run_grid(runs, sweep_dir, worker_fn, make_arg, *, workers: int = 1, scheduler=None, rerun: str = "failed",
             progress: bool = False, label: str = "sweep", flat: bool = True) -> SweepSummary:
    """Run ``runs`` and build the table.

    Parameters
    ----------
    runs : list of (str, dict)
        Name (the run folder's) and parameters of every run of the grid, in grid order.
    sweep_dir : Path or None
        The sweep folder (locked while the sweep runs); None keeps everything in memory.
    worker_fn : callable
        ``worker_fn(arg) -> dict`` run in a worker; the dict has ``status``, ``error`` and either
        ``files`` (names it wrote in the run folder) or ``result`` (fields, written as ``result.json``).
    make_arg : callable
        ``make_arg(folder, params) -> arg`` for ``worker_fn``; ``folder`` is where the run writes, relative to
        ``sweep_dir``: its staging folder (:func:`bitlab.runs.store.stage_name`), moved into place
        as ``sweep_dir/name`` once its record is written (the run's name itself for an in-memory sweep).
    workers, scheduler : int, str or None
        See :func:`bitlab.runs.executors.make_executor`.
    rerun : {"never", "failed", "stale", "all"}
        Reuse policy (:data:`bitlab.runs.store.RERUN_POLICIES`).
    progress : bool
        Show a progress bar.
    label : str
        Name of the sweep (recorded, shown on the progress bar).
    flat : bool
        Table columns: parameters and results side by side (True) or prefixed ``param.``/``result.``.
    """
    if rerun not in store.RERUN_POLICIES:
        raise ValueError(f"rerun = {rerun!r}; allowed: {list(store.RERUN_POLICIES)}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r}; allowed: an integer >= 1")
    names = [n for n, _ in runs]
    if len(set(names)) != len(names):
        raise ValueError("two runs of the grid map to the same folder; give distinct parameter values")
    state = _Grid(runs, sweep_dir, label, flat)
    with contextlib.ExitStack() as stack:
        made = store.missing_ancestors(sweep_dir) if sweep_dir is not None else []
        if sweep_dir is not None:
            stack.enter_context(store.lock_folder(sweep_dir))
        todo = state.plan(rerun, make_arg)
        try:
            executor = make_executor(workers, scheduler, worker_fn,
                                     inline_ok=workers == 1 and not scheduler and sweep_dir is None) if todo else None
        except ValueError:
            stack.close()
            store.remove_empty(made)
            raise
        if executor is not None:
            stack.callback(executor.shutdown)
            state.interrupted = _drive_with_bar(executor, todo, state, progress, isinstance(executor, InlineExecutor))
        return state.finish()


def _drive_with_bar(executor, todo, state, progress: bool, inline: bool) -> bool:
    from tqdm import tqdm

    with tqdm(total=len(state.runs), initial=len(state.runs) - len(todo), disable=not progress, unit="run",
              desc=state.label[:24]) as bar:
        interrupted = _drive(executor, todo, state.on_result, bar, inline)
    executor.shutdown()
    return interrupted


class _Grid:
    """The runs of one sweep: what to reuse, the records as outcomes arrive, the table at the end."""

    def __init__(self, runs, sweep_dir, label, flat):
        self.runs, self.dir, self.label, self.flat = runs, sweep_dir, label, flat
        self.stamp = provenance.stamp()
        self.records, self.notes, self.actions, self.results, self.redone = {}, {}, {}, {}, []
        self.kept = {}                    # index -> the earlier verified record of a run being redone
        self.redo_failed = []             # (run, error) of redos that failed, their earlier good record kept
        self.interrupted = False

    def plan(self, rerun: str, make_arg) -> list:
        """Reuse what verifies; return ``(index, arg)`` of the runs to do, each run writing into its staging
        folder (``make_arg`` gets that folder relative to the sweep folder); an earlier record that verifies
        is kept until the redo's record replaces it."""
        todo = []
        if self.dir is not None:
            store.recover_staging(self.dir)
        for i, (name, params) in enumerate(self.runs):
            rec, note = (None, None) if self.dir is None else store.assess(self.dir / name, params, rerun, self.stamp)
            if rec is not None:
                self.records[i], self.actions[i] = rec, "reused"
                continue
            if note:
                self.notes[i] = note
                self.redone.append((name, note))
            if self.dir is not None:
                kept, _ = store.verified_record(self.dir / name, params)
                if kept is not None:
                    self.kept[i] = kept
            todo.append((i, make_arg(name if self.dir is None else store.stage_name(name), params)))
        return todo

    def _keep(self, i: int, why: str, failed: bool = False) -> None:
        """A redo of run ``i`` that did not finish, or (``failed``) finished but failed: its earlier record
        and files stay as they were."""
        name = self.runs[i][0]
        store.discard_stage(self.dir, name)
        self.redone = [(n, w) for n, w in self.redone if n != name]
        self.records[i], self.actions[i] = self.kept[i], "kept"
        self.notes[i] = (f"the redo failed ({why}); the earlier record is kept" if failed else
                         f"the redo did not finish ({why}); the earlier record is kept")
        if failed:
            self.redo_failed.append((name, why))

    def on_result(self, i: int, ok: bool, value) -> None:
        """Record run ``i``'s outcome (a worker's dict, or the reason it has none) in the parent; a run
        stopped part-way (the reason, or a notebook interrupted by SIGINT), or a redo that failed where the
        earlier run had succeeded, keeps its earlier record."""
        name, params = self.runs[i]
        if i in self.kept and (not ok or _interrupted(value)):
            return self._keep(i, value if not ok else "interrupted (KeyboardInterrupt)")
        if i in self.kept and self.kept[i].get("status") == "ok" and value.get("status") != "ok":
            return self._keep(i, _error_text(value.get("error")), failed=True)
        if not ok:
            value = {"status": "failed", "error": value if self.flat else
                     {"cell": None, "ename": value.split(":")[0], "evalue": value}}
        rec = {"name": self.label, "parameters": json.loads(json.dumps(params, default=float)),
               **{k: v for k, v in value.items() if k not in ("files", "result")}, **self.stamp}
        files = list(value.get("files", []))
        if "result" in value:
            self.results[i] = value["result"]
            if self.dir is not None and value["status"] == "ok":
                stage = self.dir / store.stage_name(name)
                stage.mkdir(parents=True, exist_ok=True)
                provenance.write_json_atomic(stage / "result.json", {"result": value["result"]})
                files.append("result.json")
        if self.dir is not None:
            rec = store.commit_run(self.dir, name, rec, files)
        self.records[i], self.actions[i] = rec, "ran"

    def finish(self) -> SweepSummary:
        """The table of this grid's runs (written atomically when stored) and the summary."""
        rows, warnings = [], []
        for i in sorted(set(self.kept) - set(self.actions)):  # an interrupt kept these redos from starting
            self._keep(i, "the sweep was interrupted before it started")
        for i, (name, params) in enumerate(self.runs):
            rec = self.records.get(i, {})
            res = self.results.get(i, {}) if self.dir is None else store.read_results(self.dir / name, rec)
            rows.append(_row(name, params, rec, res, self.actions.get(i, "not run"), self.notes.get(i), self.flat,
                             self.dir is not None))
        table = pd.DataFrame(rows)
        if self.dir is not None:
            for name, _ in self.runs:
                store.clean_temporaries(self.dir / name)
            store.recover_staging(self.dir)
            warnings = store.foreign_problems(self.dir, {n for n, _ in self.runs})
            store.write_table(table, self.dir)
        ran = [i for i, a in self.actions.items() if a == "ran"]
        ok, bad = sum(self.records[i]["status"] == "ok" for i in ran), len(self.redo_failed)
        timings = [self.records[i]["timing"] for i in sorted(ran) if isinstance(self.records[i].get("timing"), dict)]
        return SweepSummary(self.dir, table, ok, len(ran) - ok + bad, len(self.actions) - len(ran) - bad,
                            self.interrupted, self.redone, warnings, timings, list(self.redo_failed))
