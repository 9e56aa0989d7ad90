"""Seed agreement and the best-known rows of the 24 chapter-6 cases (issue 10; to become
``bitlab/thesis/search.py``).

* :func:`seed_runs` optimises every case for several seeds with :func:`bitlab.optimise_row`
  and returns one tidy row per (case, seed);
* :func:`best_known` keeps, per case, the lowest-energy row among any number of such tables
  (any method, any seed, any budget), re-evaluated exactly under the case's objective;
* :func:`agreement_summary` puts the two side by side: per case the spread over seeds and the
  shortfall of the worst seed against the best-known row, with the 0.5-percentage-point test
  of issue 10.

Stored results (``results/``, each CSV with a ``.provenance.json`` beside it naming the command,
bitlab version, git revision and date): ``seed_agreement.csv`` and ``best_known_rows.csv``, written
by ``benchmarks/search_tables.py`` (its docstring has the commands).
"""
from __future__ import annotations

import json
import time
from concurrent.futures import ProcessPoolExecutor
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pandas as pd

from . import chapter6 as c6
from . import paths, provenance
from .drillstring import thesis_drillstring
from .optimise import optimise_row
from .validation import check_int, check_real

__all__ = ["TOLERANCE_PP", "case_key", "seed_runs", "best_known", "agreement_summary", "write_table",
           "read_table", "best_known_path", "seed_agreement_path"]

TOLERANCE_PP = 0.5
_KEY = ["table", "mode", "inserts", "speeds"]


def best_known_path() -> Path:
    return paths.ROOT / "results" / "best_known_rows.csv"


def seed_agreement_path() -> Path:
    return paths.ROOT / "results" / "seed_agreement.csv"


def case_key(case: c6.Case) -> tuple:
    """(table, mode, inserts, speeds) of a chapter-6 case, the join key of every table here."""
    return (case.table, case.mode, case.n_inserts, case.pattern)


def _one(args):
    case, method, seed, budget = args
    t0 = time.perf_counter()
    r = optimise_row(thesis_drillstring(), case.mode, case.n_inserts, list(case.rpms), method=method, seed=seed,
                     budget=budget)
    return {"table": case.table, "mode": case.mode, "inserts": case.n_inserts, "speeds": case.pattern,
            "method": method, "budget": budget, "seed": seed, "reduction_pct": r.reduction_pct,
            "energy_j": r.energy_j, "even_energy_j": r.even_energy_j, "evaluations": r.evaluations,
            "seconds": time.perf_counter() - t0, "angles_deg": " ".join(f"{a:.9f}" for a in r.angles_deg)}


def seed_runs(case_list=None, seeds=range(10), method: str = "best", budget: str = "normal",
              workers: int = 1) -> pd.DataFrame:
    """Optimise every case of ``case_list`` (default: all 24) for every seed; one row per run.

    Columns: table, mode, inserts, speeds, method, budget, seed, reduction_pct, energy_j,
    even_energy_j, evaluations, seconds, angles_deg (space-separated degrees).
    """
    case_list = list(case_list or c6.cases())
    jobs = [(c, method, int(check_int("seed", s, lo=0)), budget) for c in case_list for s in seeds]
    if check_int("workers", workers, lo=1) == 1:
        rows = [_one(j) for j in jobs]
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(_one, jobs))
    return pd.DataFrame(rows)


def _rows_from_optima_json(path) -> pd.DataFrame:
    """The rows of a ``chapter6_optima.json`` (notebook 06's stored optima) as a seed-run table."""
    data = json.loads(Path(path).read_text())
    lookup = {(c.table, c.mode, c.n_inserts, tuple(c.rpms)): c for c in c6.cases()}
    out = []
    for d in data:
        c = lookup[(d["table"], d["mode"], d["n_inserts"], tuple(float(r) for r in d["rpm"]))]
        out.append({"table": c.table, "mode": c.mode, "inserts": c.n_inserts, "speeds": c.pattern,
                    "method": d["method"], "budget": "normal", "seed": d["seed"],
                    "angles_deg": " ".join(f"{a:.9f}" for a in d["angles_deg"])})
    return pd.DataFrame(out)


def best_known(*tables, sources=None) -> pd.DataFrame:
    """Per case, the lowest-energy row among all rows of ``tables`` (seed-run tables, or paths of
    CSV tables / ``chapter6_optima.json`` files), each re-evaluated exactly with
    :func:`bitlab.chapter6.evaluate_pattern`.

    Columns: table, mode, inserts, speeds, reduction_pct, method, budget, seed, source, angles_deg.
    ``sources`` names each table (default: its path or its position).
    """
    frames = []
    for i, t in enumerate(tables):
        name = (sources[i] if sources else (str(t) if not isinstance(t, pd.DataFrame) else f"table {i}"))
        if isinstance(t, (str, Path)):
            t = _rows_from_optima_json(t) if str(t).endswith(".json") else read_table(t)
        frames.append(t.assign(source=name)[_KEY + ["method", "budget", "seed", "angles_deg", "source"]])
    allrows = pd.concat(frames, ignore_index=True)
    cases = {case_key(c): c for c in c6.cases()}
    best = []
    for key, grp in allrows.groupby(_KEY, sort=False):
        case = cases[tuple(key)]
        reds = [c6.evaluate_pattern(case, np.array(a.split(), dtype=float)) for a in grp["angles_deg"]]
        k = int(np.argmax(np.round(reds, 9)))
        best.append(grp.iloc[k][_KEY + ["method", "budget", "seed", "source", "angles_deg"]].to_dict()
                    | {"reduction_pct": reds[k]})
    order = {case_key(c): i for i, c in enumerate(c6.cases())}
    out = pd.DataFrame(best)
    out = out.iloc[np.argsort([order[tuple(r)] for r in out[_KEY].itertuples(index=False)])]
    return out[_KEY + ["reduction_pct", "method", "budget", "seed", "source", "angles_deg"]].reset_index(drop=True)


def agreement_summary(runs: pd.DataFrame, best: pd.DataFrame, tolerance_pp: float = TOLERANCE_PP) -> pd.DataFrame:
    """Per case: min, max and spread over seeds of the reduction (%), the best-known reduction,
    the worst seed's shortfall against it (pp), the median time per run (s), and whether the
    spread and the shortfall are both within ``tolerance_pp``."""
    tol = check_real("tolerance_pp", tolerance_pp, lo=0.0)
    g = runs.groupby(_KEY, sort=False)
    s = pd.DataFrame({"seeds": g["seed"].nunique(), "min (%)": g["reduction_pct"].min(),
                      "max (%)": g["reduction_pct"].max(), "median time (s)": g["seconds"].median()})
    s["spread (pp)"] = s["max (%)"] - s["min (%)"]
    bk = best.set_index(_KEY)["reduction_pct"]
    s["best known (%)"] = bk.reindex(s.index).to_numpy()
    s["worst shortfall (pp)"] = s["best known (%)"] - s["min (%)"]
    s["agree"] = (s["spread (pp)"] <= tol) & (s["worst shortfall (pp)"] <= tol)
    return s[["seeds", "min (%)", "max (%)", "spread (pp)", "best known (%)", "worst shortfall (pp)", "agree",
              "median time (s)"]]


def write_table(table: pd.DataFrame, path, command: str, **extra) -> Path:
    """Write ``table`` as CSV and ``<path without .csv>.provenance.json`` beside it (command, bitlab
    version, git revision, package versions, UTC date, BLAS environment, any ``extra`` fields)."""
    import os

    path = Path(path)
    provenance.write_text_atomic(path, table.to_csv(index=False))
    env = {k: os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OPENBLAS_CORETYPE", "OMP_NUM_THREADS")}
    provenance.write_json_atomic(path.with_suffix(".provenance.json"),
                                 provenance.stamp() | {"command": command, "environment": env,
                                                       "date_utc": datetime.now(timezone.utc).strftime(
                                                           "%Y-%m-%dT%H:%M:%SZ")} | extra)
    return path


def read_table(path) -> pd.DataFrame:
    """A table written by :func:`write_table` (``speeds`` and ``table`` read as text)."""
    return pd.read_csv(path, dtype={"speeds": str, "table": str})
