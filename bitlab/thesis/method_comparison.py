"""Optimisers compared on chapter-6 cases (issue 10; thesis section 11.1.2 "other optimization methods can
be compared"), and the thesis's GA settings (Table 5-1) beside bitlab's port.

Every method runs :func:`bitlab.optimise_row` on the same objective, so evaluation counts compare (a
gradient evaluation counts as one). :func:`comparison_runs` records the best reduction against evaluations on
a common log-spaced grid (``results/optimiser_comparison.csv``); :func:`final_values` summarises it per method.
"""
from __future__ import annotations

import time

import numpy as np
import pandas as pd

from ..checks import check_int
from ..data import load_table
from ..fe.models import thesis_drillstring
from ..patterns.ga import GaOptions
from ..patterns.search import optimise_row

__all__ = ["comparison_runs", "final_values", "ga_settings_table"]


def comparison_runs(case_list, methods=("ga", "de", "polish", "best", "vnd"), seeds=(0, 1, 2),
                    budget: str = "normal", points: int = 40) -> pd.DataFrame:
    """Best reduction (%) against evaluations for each case, method and seed, on a common log grid.

    Parameters
    ----------
    case_list : list of Case
        Chapter-6 cases.
    methods : sequence of str
        Methods of :func:`bitlab.optimise_row`.
    seeds : sequence of int
        Seeds.
    budget : str
        Budget of :func:`bitlab.optimise_row`.
    points : int
        Grid points (log-spaced from 10 to the largest evaluation count), >= 2.

    Returns
    -------
    pandas.DataFrame
        Columns case (label), method, seed, evaluations, best_reduction_pct (NaN before the method's first
        evaluation, carried forward after its last), seconds (the run's wall time), final_reduction_pct.
    """
    check_int("points", points, lo=2)
    out = []
    for case in case_list:
        hist = []
        for method in methods:
            for seed in seeds:
                t0 = time.perf_counter()
                r = optimise_row(thesis_drillstring(), case.motion, case.n_inserts, list(case.rpms), method=method,
                                 seed=int(seed), budget=budget, announce_cost=False)
                ev = np.array([h[0] for h in r.history], dtype=float)
                red = 100.0 * (1.0 - np.array([h[1] for h in r.history]) / r.even_energy_j)
                hist.append((method, int(seed), ev, red, time.perf_counter() - t0, r.reduction_pct))
        top = max(float(h[2].max()) for h in hist)
        grid = np.unique(np.round(np.logspace(1.0, np.log10(max(top, 20.0)), points)))
        for method, seed, ev, red, sec, final in hist:
            k = np.searchsorted(ev, grid, side="right") - 1
            vals = np.where(k >= 0, red[np.maximum(k, 0)], np.nan)
            out += [{"case": case.label, "method": method, "seed": seed, "evaluations": int(g),
                     "best_reduction_pct": float(v), "seconds": sec, "final_reduction_pct": final}
                    for g, v in zip(grid, vals)]
    return pd.DataFrame(out)


def final_values(table: pd.DataFrame) -> pd.DataFrame:
    """Per case and method of a :func:`comparison_runs` table: min, median and max over seeds of the final
    reduction (%), the spread over seeds (pp) and the median wall time (s).

    Parameters
    ----------
    table : pandas.DataFrame
        The table of :func:`comparison_runs`.
    """
    last = table.groupby(["case", "method", "seed"], sort=False).agg(
        final=("final_reduction_pct", "first"), seconds=("seconds", "first"),
        evaluations=("evaluations", "max")).reset_index()
    g = last.groupby(["case", "method"], sort=False)
    return pd.DataFrame({"min (%)": g["final"].min(), "median (%)": g["final"].median(), "max (%)": g["final"].max(),
                         "spread (pp)": g["final"].max() - g["final"].min(), "median time (s)": g["seconds"].median()})


def ga_settings_table() -> pd.DataFrame:
    """Table 5-1 (the thesis's GA settings, ``data/thesis/``) beside bitlab's GA port
    (:class:`bitlab.patterns.ga.GaOptions`), then the settings Table 5-1 does not print (MATLAB's defaults of
    the era, marked as such). The last row is the resulting evaluation count: an inference, not printed."""
    o = GaOptions()
    t51 = load_table("5-1").set_index("specification")["description"]
    kids = o.population_size - o.elite_count
    port = {"Population type": "double vector (angles in degrees)", "Population size": str(o.population_size),
            "Fitness scaling": "rank (expectation 1/sqrt(rank))", "Selection": "stochastic uniform, then shuffled",
            "Mutation function": "mutationadaptfeasible (MATLAB's replacement under linear constraints)",
            "Mutation scale": f"{o.init_range_width:g} (largest adaptive step, degrees)",
            "Mutation shrink": "adaptive: x4 after an improving generation, /4 otherwise",
            "Cross over": "scattered; infeasible child -> convex combination of its parents",
            "Stall time Limit": "not used (deterministic limits below)"}
    rows = [{"setting": k, "Table 5-1 (thesis)": v, "bitlab GA port": port.get(k, "")} for k, v in t51.items()]
    default = "not printed (MATLAB default)"
    n_cross = round(o.crossover_fraction * kids)
    rows += [{"setting": "Elite count", "Table 5-1 (thesis)": default, "bitlab GA port": str(o.elite_count)},
             {"setting": "Crossover fraction", "Table 5-1 (thesis)": default,
              "bitlab GA port": f"{o.crossover_fraction:g} ({n_cross} crossover, {kids - n_cross} mutation children)"},
             {"setting": "Generations", "Table 5-1 (thesis)": default, "bitlab GA port": str(o.generations)},
             {"setting": "Stall generations / TolFun", "Table 5-1 (thesis)": default,
              "bitlab GA port": f"{o.stall_generations} / {o.tol_fun:g}"},
             {"setting": "Initial population", "Table 5-1 (thesis)": "not printed",
              "bitlab GA port": "even row (assumed: the thesis's 'Original') + 19 uniform feasible rows"},
             {"setting": "Evaluations (inferred)", "Table 5-1 (thesis)": "not printed",
              "bitlab GA port": f"at most {o.population_size} + {kids} x {o.generations} = "
                                f"{o.population_size + kids * o.generations:,}"}]
    return pd.DataFrame(rows).set_index("setting")
