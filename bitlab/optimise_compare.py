"""Optimisers compared on one insert-row problem: best reduction against objective evaluations
(issue 10, thesis section 11.1.2 "other optimization methods can be compared"; to become
``bitlab/patterns/compare.py``).

Methods (each seeded, each on the same :class:`bitlab.optimise.RowObjective`, so the evaluation
counts are comparable; a gradient evaluation counts as one evaluation):

``"ga"``      the port of MATLAB's ``ga`` with the thesis's settings (Table 5-1), :func:`bitlab.optimise_row`
``"de"``      :func:`scipy.optimize.differential_evolution` on the sorted-uniform feasible map
``"msl"``     multistart SLSQP with the exact adjoint gradient from an unscreened scrambled Sobol set of
              feasible rows (the local phase of MLSL, Rinnooy Kan & Timmer 1987, without its clustering)
``"mixed"``   the earlier default of :func:`bitlab.optimise_row`: GA, DE, then SLSQP polish
``"best"``    the screened variable-neighbourhood descent of :mod:`bitlab.search_global` (the default)
"""
from __future__ import annotations

import time

import numpy as np
import pandas as pd
import scipy.stats.qmc as qmc

from . import provenance
from .optimise import RowObjective, optimise_row
from .search_global import SearchTracker, polish_row
from .validation import check_choice, check_int

__all__ = ["COMPARE_METHODS", "multistart_slsqp", "method_histories", "compare_methods", "final_values",
           "plot_method_comparison", "write_comparison", "ga_settings_table"]

COMPARE_METHODS = ("ga", "de", "msl", "mixed", "best")
_COLORS = {"ga": "tab:blue", "de": "tab:orange", "msl": "tab:green", "mixed": "tab:purple", "best": "tab:red"}


def multistart_slsqp(obj: RowObjective, seed: int = 0, starts: int = 64, maxiter: int = 200):
    """SLSQP with the exact gradient from ``starts`` scrambled-Sobol feasible rows; returns
    (best row, its objective, the :class:`bitlab.search_global.SearchTracker`)."""
    check_int("starts", starts, lo=1)
    track = SearchTracker(obj)
    m = int(2 ** np.ceil(np.log2(starts)))
    rows = obj.angles_from_unit(qmc.Sobol(obj.n - 1, scramble=True, seed=check_int("seed", seed, lo=0)).random(m))
    for r in rows[:starts]:
        polish_row(track, r, maxiter)
    return track.best_x, track.best, track


def method_histories(string, mode: str, n_inserts: int, rpm, methods=COMPARE_METHODS, seeds=(0, 1, 2),
                     budget: str = "normal", msl_starts: int = 64) -> pd.DataFrame:
    """One row per (method, seed) with the full history: columns method, seed, evaluations (array),
    best_reduction_pct (array), seconds, final_reduction_pct, angles_deg."""
    rows = []
    for method in methods:
        check_choice("methods", method, COMPARE_METHODS)
        for seed in seeds:
            t0 = time.perf_counter()
            if method == "msl":
                obj = RowObjective(string, mode, n_inserts, rpm)
                x, v, track = multistart_slsqp(obj, seed, msl_starts)
                hist, even = track.history, obj.even_value
                final = 100.0 * (1.0 - v / even)
            else:
                res = optimise_row(string, mode, n_inserts, rpm, method=method, seed=seed, budget=budget)
                hist, even, x, final = res.history, res.even_energy_j, res.angles_deg, res.reduction_pct
            ev = np.array([h[0] for h in hist], dtype=float)
            red = 100.0 * (1.0 - np.array([h[1] for h in hist]) / even)
            rows.append({"method": method, "seed": int(seed), "evaluations": ev, "best_reduction_pct": red,
                         "seconds": time.perf_counter() - t0, "final_reduction_pct": float(final),
                         "angles_deg": np.asarray(x, dtype=float)})
    return pd.DataFrame(rows)


def compare_methods(string, mode: str, n_inserts: int, rpm, methods=COMPARE_METHODS, seeds=(0, 1, 2),
                    budget: str = "normal", points: int = 40, msl_starts: int = 64, label: str | None = None) -> pd.DataFrame:
    """Best reduction (%) against evaluations, as a tidy table on a common log-spaced evaluation grid.

    Columns: case, method, seed, evaluations, best_reduction_pct (NaN before the method's first
    evaluation and carried forward after its last), seconds (the run's wall time), final_reduction_pct.
    """
    check_int("points", points, lo=2)
    hist = method_histories(string, mode, n_inserts, rpm, methods, seeds, budget, msl_starts)
    top = max(float(h.max()) for h in hist["evaluations"])
    grid = np.unique(np.round(np.logspace(1.0, np.log10(max(top, 20.0)), points)))
    speeds = rpm if isinstance(rpm, (list, tuple)) else [rpm]
    label = label or f"{mode}, {n_inserts} inserts, {'/'.join(f'{float(r):g}' for r in speeds)} rpm"
    out = []
    for _, h in hist.iterrows():
        k = np.searchsorted(h["evaluations"], grid, side="right") - 1
        vals = np.where(k >= 0, h["best_reduction_pct"][np.maximum(k, 0)], np.nan)
        for g, v in zip(grid, vals):
            out.append({"case": label, "method": h["method"], "seed": h["seed"], "evaluations": int(g),
                        "best_reduction_pct": float(v), "seconds": h["seconds"],
                        "final_reduction_pct": h["final_reduction_pct"]})
    return pd.DataFrame(out)


def final_values(table: pd.DataFrame) -> pd.DataFrame:
    """Per case and method: min, median and max over seeds of the final reduction (%), the worst
    spread over seeds (pp) and the median wall time (s)."""
    last = table.groupby(["case", "method", "seed"], sort=False).agg(
        final=("final_reduction_pct", "first"), seconds=("seconds", "first"),
        evaluations=("evaluations", "max")).reset_index()
    g = last.groupby(["case", "method"], sort=False)
    return pd.DataFrame({"min (%)": g["final"].min(), "median (%)": g["final"].median(), "max (%)": g["final"].max(),
                         "spread (pp)": g["final"].max() - g["final"].min(), "median time (s)": g["seconds"].median()})


def plot_method_comparison(table: pd.DataFrame, axes=None, reference: dict | None = None):
    """One panel per case: median over seeds of the best reduction against evaluations (line) and the
    min-max band over seeds; ``reference`` {case: best-known reduction (%)} draws a dashed line."""
    import matplotlib.pyplot as plt

    cases = list(dict.fromkeys(table["case"]))
    if axes is None:
        _, axes = plt.subplots(1, len(cases), figsize=(5.2 * len(cases), 3.8), squeeze=False)
        axes = axes[0]
    for ax, case in zip(np.atleast_1d(axes), cases):
        sub = table[table["case"] == case]
        for method in dict.fromkeys(sub["method"]):
            m = sub[sub["method"] == method].pivot_table(index="evaluations", columns="seed",
                                                          values="best_reduction_pct", dropna=False)
            c = _COLORS.get(method, None)
            ax.fill_between(m.index, m.min(axis=1), m.max(axis=1), color=c, alpha=0.15, lw=0)
            ax.semilogx(m.index, m.median(axis=1), color=c, lw=1.3, label=method)
        if reference and case in reference:
            ax.axhline(reference[case], color="k", ls="--", lw=0.8, label="best known")
        ax.set_title(case, fontsize=9)
        ax.set_xlabel("objective evaluations")
        ax.set_ylabel("best reduction (%)")
        lo = np.nanpercentile(sub["best_reduction_pct"], 5)
        ax.set_ylim(bottom=max(0.0, lo))
        ax.legend(fontsize=7, loc="lower right")
    return axes


def write_comparison(table: pd.DataFrame, path, command: str) -> None:
    """Write ``table`` as CSV with a JSON provenance file beside it (``<path>.provenance.json``)."""
    from pathlib import Path

    path = Path(path)
    provenance.write_text_atomic(path, table.to_csv(index=False))
    provenance.write_json_atomic(path.with_suffix(".provenance.json"),
                                 provenance.stamp() | {"command": command, "date_utc": _now()})


def ga_settings_table() -> pd.DataFrame:
    """Table 5-1 (the thesis's GA settings, from ``data/thesis/``) beside the settings of bitlab's GA port
    (:class:`bitlab.optimise.GaOptions`), plus the settings Table 5-1 does not print (MATLAB defaults of
    the era, marked as such). The last row is the resulting evaluation count: an inference, not printed."""
    from .optimise import GaOptions
    from .thesis_data import load_table

    o = GaOptions()
    t51 = load_table("5-1").set_index("specification")["description"]
    n_kids = o.population_size - o.elite_count
    port = {"Population type": "double vector (angles in degrees)",
            "Population size": str(o.population_size),
            "Fitness scaling": "rank (expectation 1/sqrt(rank))",
            "Selection": "stochastic uniform, then shuffled",
            "Mutation function": "mutationadaptfeasible (MATLAB's replacement under linear constraints)",
            "Mutation scale": f"{o.init_range_width:g} (largest adaptive step, degrees)",
            "Mutation shrink": "adaptive: x4 after an improving generation, /4 otherwise",
            "Cross over": "scattered; infeasible child -> convex combination of its parents",
            "Stall time Limit": "not used (deterministic limits below)"}
    rows = [{"setting": k, "Table 5-1 (thesis)": v, "bitlab GA port": port.get(k, "")} for k, v in t51.items()]
    default = "not printed (MATLAB default)"
    rows += [{"setting": "Elite count", "Table 5-1 (thesis)": default, "bitlab GA port": str(o.elite_count)},
             {"setting": "Crossover fraction", "Table 5-1 (thesis)": default,
              "bitlab GA port": f"{o.crossover_fraction:g} ({round(o.crossover_fraction * n_kids)} crossover, "
                                f"{n_kids - round(o.crossover_fraction * n_kids)} mutation children)"},
             {"setting": "Generations", "Table 5-1 (thesis)": default, "bitlab GA port": str(o.generations)},
             {"setting": "Stall generations / TolFun", "Table 5-1 (thesis)": default,
              "bitlab GA port": f"{o.stall_generations} / {o.tol_fun:g}"},
             {"setting": "Initial population", "Table 5-1 (thesis)": "not printed",
              "bitlab GA port": "even row (assumed: the thesis's 'Original') + 19 uniform feasible rows"},
             {"setting": "Evaluations (inferred)", "Table 5-1 (thesis)": "not printed",
              "bitlab GA port": f"at most {o.population_size} + {n_kids} x {o.generations} = "
                                f"{o.population_size + n_kids * o.generations:,}"}]
    return pd.DataFrame(rows).set_index("setting")


def _now() -> str:
    from datetime import datetime, timezone

    return datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
