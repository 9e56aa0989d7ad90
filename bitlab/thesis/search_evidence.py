"""Stored evidence on the chapter-6 searches: seed agreement, best-known rows, method comparison (issue 10).

The 24 chapter-6 optimisations take minutes per seed, so the studies of issue 10 are stored in
``results/`` and read here; ``benchmarks/chapter6_search.py`` regenerates them (its docstring has the
commands, each file's ``.provenance.json`` the command that wrote it, the bitlab version, git revision,
date and BLAS setting).

* ``seed_agreement.csv``: one row per (case, method, seed) of :func:`bitlab.optimise_row` on the thesis
  model (:func:`seed_runs`); methods ``"best"`` (the default) and ``"vnd"``, and ``"best"`` with
  ``budget="long"`` (the screened descent with symmetric starts);
* ``best_known_rows.csv``: per case the best row found by any method, seed and budget (:func:`best_known`);
* ``optimiser_comparison.csv``: best reduction against evaluations for several methods and seeds;
* ``chapter6_converged_optima.csv``: the converged-model optima (:mod:`bitlab.thesis.converged`).

:func:`read_result` is the one reader of all of them; :func:`agreement_summary` computes issue 10's
verdicts (seeds agree within 0.5 pp; every seed within 0.5 pp of the best known) from the stored values.
"""
from __future__ import annotations

import os
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pandas as pd

from .. import paths, provenance
from ..checks import check_int, check_real
from ..data import read_csv
from ..fe.models import thesis_drillstring
from ..patterns.search import optimise_row
from ..pool import map_in_processes
from ..records import table_at_stored_precision
from .chapter6 import Case, cases, evaluate_pattern

__all__ = ["KEY", "TOLERANCE_PP", "agreement_summary", "append_row", "best_known", "best_known_rows", "case_key",
           "format_row", "one_run", "parse_row", "read_provenance", "read_result", "result_path", "run_jobs",
           "search_label", "search_labels", "seed_runs", "write_result"]

#: issue 10's agreement tolerance, percentage points of reduction
TOLERANCE_PP = 0.5
#: the join key of every table here: (table, motion, inserts, speeds)
KEY = ["table", "motion", "inserts", "speeds"]


def result_path(name: str) -> Path:
    """``results/<name>`` in the repository (the stored evidence; :func:`bitlab.paths.results_dir` for new runs).

    Parameters
    ----------
    name : str
        File name in ``results/``.
    """
    return paths.RESULTS / name


def read_result(name_or_path) -> pd.DataFrame:
    """A stored result table (``results/<name>`` or a path): ``table`` and ``speeds`` read as text.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        The table's name in ``results/`` or its path.
    """
    p = Path(name_or_path)
    p = p if p.is_absolute() or p.exists() else result_path(str(name_or_path))
    return read_csv(p, dtype={"speeds": str, "table": str})


def read_provenance(name_or_path) -> dict:
    """The ``.provenance.json`` beside a stored result table (command, versions, date, BLAS setting).

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        The result table's name in ``results/`` or its path.
    """
    import json

    p = Path(name_or_path)
    p = p if p.is_absolute() or p.exists() else result_path(str(name_or_path))
    return json.loads(p.with_suffix(".provenance.json").read_text())


def write_result(table: pd.DataFrame, path, command: str, **extra) -> Path:
    """Write ``table`` as CSV, its numbers at the precision they have (:func:`bitlab.records.table_at_stored_precision`),
    and ``<path>.provenance.json`` beside it.

    Parameters
    ----------
    table : pandas.DataFrame
        The result.
    path : str or Path
        The CSV to write.
    command : str
        The command that produced it (recorded in the provenance).
    **extra
        Further provenance fields (e.g. ``note``, ``inputs``).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    provenance.write_text_atomic(path, table_at_stored_precision(table).to_csv(index=False))
    env = {k: os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OPENBLAS_CORETYPE", "OMP_NUM_THREADS")}
    date = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    provenance.write_json_atomic(path.with_suffix(".provenance.json"),
                                 provenance.stamp() | {"command": command, "environment": env, "date_utc": date}
                                 | extra)
    return path


def case_key(case: Case) -> tuple:
    """(table, motion, inserts, speeds) of a chapter-6 case, the join key of the tables here.

    Parameters
    ----------
    case : Case
        A chapter-6 case.
    """
    return (case.table, case.motion, case.n_inserts, case.pattern)


def format_row(angles) -> str:
    """A row as stored: space-separated angles, degrees, 9 decimals.

    Parameters
    ----------
    angles : array_like
        Insert angles, degrees.
    """
    return " ".join(f"{a:.9f}" for a in np.asarray(angles, dtype=float))


def parse_row(text: str) -> np.ndarray:
    """The angles (degrees) of a stored row (:func:`format_row`).

    Parameters
    ----------
    text : str
        A row as :func:`format_row` writes it.
    """
    return np.array(str(text).split(), dtype=float)


def one_run(case: Case, method: str = "best", seed: int = 0, budget: str = "normal", elements: int = 16,
            pulse_s: float = 0.0) -> dict:
    """One timed :func:`bitlab.optimise_row` run of ``case`` (a row of :func:`seed_runs`; same parameters).

    Parameters
    ----------
    case : Case
        The chapter-6 case.
    method : str
        Of :func:`bitlab.optimise_row`.
    seed : int
        Its seed.
    budget : str
        Of :func:`bitlab.optimise_row`.
    elements : int
        Elements of the thesis drillstring (a multiple of 16).
    pulse_s : float
        Contact pulse duration, s (0 = point impulse).
    """
    string = thesis_drillstring() if elements == 16 else thesis_drillstring(int(elements))
    t0 = time.perf_counter()
    r = optimise_row(string, case.motion, case.n_inserts, list(case.rpms), method=method, seed=seed, budget=budget,
                     pulse_s=pulse_s, announce_cost=False)
    return dict(zip(KEY, case_key(case))) | {
        "method": method, "budget": budget, "seed": int(seed), "elements": int(elements), "pulse_s": float(pulse_s),
        "reduction_pct": r.reduction_pct, "energy_j": r.energy_j, "even_energy_j": r.even_energy_j,
        "evaluations": r.evaluations, "seconds": time.perf_counter() - t0, "angles_deg": format_row(r.angles_deg)}


def _run_job(job):
    return one_run(*job)


def append_row(path, row: dict) -> None:
    """Append one run (a dict) to the CSV ``path`` (header written when the file is new): a checkpoint.

    Parameters
    ----------
    path : str or Path
        The checkpoint CSV.
    row : dict
        One run's fields.
    """
    path = Path(path)
    pd.DataFrame([row]).to_csv(path, mode="a", header=not path.exists(), index=False)


def run_jobs(fn, jobs, workers: int = 1, checkpoint=None) -> list:
    """``[fn(j) for j in jobs]``, serially or in :func:`bitlab.pool.map_in_processes`, each result appended to
    ``checkpoint`` as soon as it and every job before it have finished (so a stopped study keeps them).

    Parameters
    ----------
    fn : callable
        A module-level function of one job, returning a dict (one row).
    jobs : list
        The jobs, in the order of the rows.
    workers : int, default 1
        Processes (1: in this process).
    checkpoint : str or Path, optional
        A CSV the finished rows are appended to (:func:`append_row`).

    Returns
    -------
    list of dict
        The rows, in the order of ``jobs`` (the serial run's, whatever ``workers``).
    """
    workers = check_int("workers", workers, lo=1)

    def keep(rows, total=None):
        for row in rows:
            if checkpoint is not None:
                append_row(checkpoint, row)
            yield row
    if workers == 1:
        return list(keep(map(fn, jobs)))
    return map_in_processes(fn, jobs, workers, bar=keep)


def seed_runs(case_list=None, seeds=range(10), method: str = "best", budget: str = "normal", workers: int = 1,
              elements: int = 16, pulse_s: float = 0.0, checkpoint=None) -> pd.DataFrame:
    """Optimise every case for every seed with :func:`bitlab.optimise_row`; one row per run.

    Parameters
    ----------
    case_list : list of Case, optional
        Default: all 24 (:func:`bitlab.thesis.chapter6.cases`).
    seeds : iterable of int
        Seeds, >= 0.
    method, budget : str
        Of :func:`bitlab.optimise_row`.
    workers : int
        Processes (1: in this process, in order).
    elements : int
        Elements of the thesis model (16: the thesis's mesh; else :func:`bitlab.thesis_drillstring` refined).
    pulse_s : float
        Contact pulse, s (0: the thesis's point impulse).
    checkpoint : str or Path, optional
        A CSV each finished run is appended to, in the order of the runs (seed by seed over all cases), as
        soon as it and every run before it have finished (:func:`run_jobs`).

    Returns
    -------
    pandas.DataFrame
        Columns table, motion, inserts, speeds, method, budget, seed, elements, pulse_s, reduction_pct,
        energy_j, even_energy_j, evaluations, seconds (wall time of the run), angles_deg (:func:`format_row`).
    """
    case_list = list(case_list or cases())
    check_int("elements", elements, lo=16)
    jobs = [(c, method, check_int("seed", s, lo=0), budget, elements, float(pulse_s)) for s in seeds for c in case_list]
    return pd.DataFrame(run_jobs(_run_job, jobs, workers, checkpoint))


def best_known(*tables) -> pd.DataFrame:
    """Per case, the best row among all rows of ``tables`` (run tables with KEY, method, budget, seed and
    angles_deg columns), each re-evaluated exactly on the thesis model (:func:`evaluate_pattern`).

    Ties (reductions equal to 1e-9 pp) go to the first row. Columns: KEY, reduction_pct, method, budget,
    seed, angles_deg, in the thesis's case order.

    Parameters
    ----------
    *tables : pandas.DataFrame
        Run tables with KEY, method, budget, seed and angles_deg columns.
    """
    rows = pd.concat([t[KEY + ["method", "budget", "seed", "angles_deg"]] for t in tables], ignore_index=True)
    by_key = {case_key(c): c for c in cases()}
    best = []
    for c_key, case in by_key.items():
        grp = rows[(rows[KEY] == pd.Series(c_key, index=KEY)).all(axis=1)]
        if grp.empty:
            continue
        reds = np.array([evaluate_pattern(case, parse_row(a)) for a in grp["angles_deg"]])
        k = int(np.argmax(np.round(reds, 9)))
        best.append(grp.iloc[k].to_dict() | {"reduction_pct": float(reds[k])})
    return pd.DataFrame(best)[KEY + ["reduction_pct", "method", "budget", "seed", "angles_deg"]]


def best_known_rows(table: pd.DataFrame | None = None) -> dict:
    """{Case: angles (degrees)} of the best-known rows (default: ``results/best_known_rows.csv``).

    Parameters
    ----------
    table : pandas.DataFrame, optional
        The table of :func:`best_known` (default: ``results/best_known_rows.csv``).
    """
    table = read_result("best_known_rows.csv") if table is None else table
    by_key = {case_key(c): c for c in cases()}
    return {by_key[tuple(r[k] for k in KEY)]: parse_row(r["angles_deg"]) for _, r in table.iterrows()}


def search_label(method: str, budget: str = "normal") -> str:
    """A search's label: its method, with the budget in brackets when that is not "normal".

    Parameters
    ----------
    method, budget : str
        Of :func:`bitlab.optimise_row`.

    Returns
    -------
    str
        E.g. ``"best"``, ``"vnd"``, ``"best (long)"``.
    """
    return method if budget == "normal" else f"{method} ({budget})"


def search_labels(runs: pd.DataFrame) -> pd.Series:
    """:func:`search_label` of every run.

    Parameters
    ----------
    runs : pandas.DataFrame
        Seed runs with a ``method`` column (and optionally ``budget``).

    Returns
    -------
    pandas.Series of str
        E.g. ``"best"``, ``"vnd"``, ``"best (long)"``.
    """
    budgets = runs["budget"].astype(str) if "budget" in runs else ["normal"] * len(runs)
    return pd.Series([search_label(m, b) for m, b in zip(runs["method"].astype(str), budgets)], index=runs.index)


def agreement_summary(runs: pd.DataFrame, best: pd.DataFrame, tolerance_pp: float = TOLERANCE_PP) -> pd.DataFrame:
    """Issue 10's seed-agreement test per case and method, computed from stored runs.

    Parameters
    ----------
    runs : pandas.DataFrame
        Seed runs (:func:`seed_runs` columns).
    best : pandas.DataFrame
        Best-known rows (:func:`best_known` columns).
    tolerance_pp : float
        The tolerance, percentage points (default 0.5).

    Returns
    -------
    pandas.DataFrame
        Index (method, KEY), the method labelled with its budget when that is not "normal" (e.g.
        ``"best (long)"``; runs without a budget column are "normal"); columns seeds, min (%), max (%),
        spread (pp), best known (%), worst shortfall (pp)
        (best known - min), the verdicts "seeds agree within <tol> pp" (spread <= tol) and "within <tol> pp of
        best known" (shortfall <= tol), and median time (s).
    """
    tol = check_real("tolerance_pp", tolerance_pp, lo=0.0)
    g = runs.assign(method=search_labels(runs)).groupby(["method"] + KEY, sort=False)
    s = pd.DataFrame({"seeds": g["seed"].nunique(), "min (%)": g["reduction_pct"].min(),
                      "max (%)": g["reduction_pct"].max(), "median time (s)": g["seconds"].median()})
    s["spread (pp)"] = s["max (%)"] - s["min (%)"]
    bk = best.set_index(KEY)["reduction_pct"]
    s["best known (%)"] = bk.reindex(s.index.droplevel(0)).to_numpy()
    s["worst shortfall (pp)"] = s["best known (%)"] - s["min (%)"]
    s[f"seeds agree within {tol:g} pp"] = s["spread (pp)"] <= tol
    s[f"within {tol:g} pp of best known"] = s["worst shortfall (pp)"] <= tol
    return s[["seeds", "min (%)", "max (%)", "spread (pp)", "best known (%)", "worst shortfall (pp)",
              f"seeds agree within {tol:g} pp", f"within {tol:g} pp of best known", "median time (s)"]]
