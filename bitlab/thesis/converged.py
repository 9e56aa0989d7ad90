"""Chapter 6 on the converged model: the 24 optima under a finite contact pulse on a converged mesh (issue 10).

The thesis's model (16 elements, point impulses) does not converge with the mesh
(:mod:`bitlab.thesis.convergence`); under the default half-sine contact pulse
(:data:`bitlab.DEFAULT_PULSE_S`) the even row's energy and the optimum's reduction change by less than 1 %
from :data:`CONVERGED_ELEMENTS` elements to twice as many. :func:`converged_runs` optimises every case on
both models for the same seeds, timing each run (``benchmarks/chapter6_search.py converged`` writes
``results/chapter6_converged_optima.csv``); :func:`five_way_table` puts, per case, the thesis's claim, its row
and bitlab's optimum on the thesis model and on the converged model side by side, every row re-evaluated;
:func:`motion_verdicts` concludes per motion.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..fe.models import thesis_drillstring
from ..vibration.contact import DEFAULT_PULSE_S
from .chapter6 import cases, evaluate_pattern, thesis_pattern, thesis_reduction
from .search_evidence import KEY, case_key, one_run, parse_row

__all__ = ["CONVERGED_ELEMENTS", "converged_drillstring", "converged_optima", "converged_runs", "converged_spread", "five_way_table",
           "motion_verdicts", "time_ratio"]

#: elements of the converged model (256 -> 512 moves the even row's energy and the optimum by < 1 %)
CONVERGED_ELEMENTS = 256


def converged_drillstring(elements: int = CONVERGED_ELEMENTS):
    """The thesis drillstring (Table 4-1 geometry) meshed with ``elements`` elements."""
    return thesis_drillstring(int(elements))


def converged_runs(case_list=None, seeds=(0, 1, 2), method: str = "best", elements: int = CONVERGED_ELEMENTS,
                   pulse_s: float = DEFAULT_PULSE_S, budget: str = "normal") -> pd.DataFrame:
    """Optimise every case on the thesis model and on the converged model, seed by seed, interleaved.

    Parameters
    ----------
    case_list : list of Case, optional
        Default: all 24.
    seeds : sequence of int
        Seeds of :func:`bitlab.optimise_row`.
    method, budget : str
        Of :func:`bitlab.optimise_row`.
    elements : int
        Elements of the converged model.
    pulse_s : float
        Contact pulse of the converged model, s.

    Returns
    -------
    pandas.DataFrame
        :func:`bitlab.thesis.search_evidence.seed_runs` columns plus ``model`` ("thesis": 16 elements, point
        impulse; "converged"); the two runs of one (case, seed) follow each other, so their ``seconds`` compare
        under the same machine load.
    """
    rows = []
    for c in list(case_list or cases()):
        for s in seeds:
            rows.append(one_run(c, method, int(s), budget, 16, 0.0) | {"model": "thesis"})
            rows.append(one_run(c, method, int(s), budget, int(elements), float(pulse_s)) | {"model": "converged"})
    return pd.DataFrame(rows)


def converged_optima(runs: pd.DataFrame) -> dict:
    """{Case: angles (degrees)} of the best converged-model row over the seeds of ``runs``."""
    conv = runs[runs["model"] == "converged"]
    by_key = {case_key(c): c for c in cases()}
    out = {}
    for key, grp in conv.groupby(KEY, sort=False):
        out[by_key[tuple(key)]] = parse_row(grp.loc[grp["reduction_pct"].idxmax(), "angles_deg"])
    return out


def converged_spread(runs: pd.DataFrame, model: str = "converged") -> pd.DataFrame:
    """Seed agreement of the ``model`` runs ("converged" or "thesis") of :func:`converged_runs`: per case (index
    KEY) the seeds, min, max and spread (pp) of the reduction, the median evaluations and seconds per run."""
    g = runs[runs["model"] == model].groupby(KEY, sort=False)
    out = pd.DataFrame({"seeds": g["seed"].nunique(), "min (%)": g["reduction_pct"].min(),
                        "max (%)": g["reduction_pct"].max()})
    out["spread (pp)"] = out["max (%)"] - out["min (%)"]
    if "evaluations" in runs:
        out["median evaluations"] = g["evaluations"].median()
    out["median time (s)"] = g["seconds"].median()
    return out


def time_ratio(runs: pd.DataFrame) -> pd.DataFrame:
    """Per motion and overall: total seconds of the converged-model runs over those of the thesis-model runs.

    Columns: thesis (s), converged (s), ratio (-); index the motions and "all".
    """
    t = runs.pivot_table(index="motion", columns="model", values="seconds", aggfunc="sum")
    t.loc["all"] = t.sum()
    out = pd.DataFrame({"thesis (s)": t["thesis"], "converged (s)": t["converged"]})
    out["ratio (-)"] = out["converged (s)"] / out["thesis (s)"]
    return out


def five_way_table(thesis_optima: dict, converged: dict, elements: int = CONVERGED_ELEMENTS,
                   pulse_s: float = DEFAULT_PULSE_S) -> pd.DataFrame:
    """Per case: the thesis's claim and four live evaluations, reductions against the even row (%).

    Parameters
    ----------
    thesis_optima : dict
        {Case: angles} of bitlab's optima on the thesis model (e.g. the best-known rows).
    converged : dict
        {Case: angles} of bitlab's optima on the converged model (:func:`converged_optima`).
    elements : int
        Elements of the converged model.
    pulse_s : float
        Contact pulse of the converged model, s.

    Returns
    -------
    pandas.DataFrame
        Index KEY; columns "claim", "thesis row, thesis model", "bitlab optimum, thesis model",
        "thesis row, converged model", "bitlab optimum, converged model" (%).
    """
    from ..vibration.energy import energy_model, reduction_pct
    from ..vibration.excitation import even_row

    string = converged_drillstring(elements)
    rows = []
    for c, best in thesis_optima.items():
        m = energy_model(string, c.motion, 0.01, 1.0, float(pulse_s), 1e-6)
        e0 = np.mean([m.rms(even_row(c.n_inserts), r, 2.0) for r in c.rpms])

        def conv(a):
            return float(reduction_pct(np.mean([m.rms(np.asarray(a, float), r, 2.0) for r in c.rpms]), e0))

        p = thesis_pattern(c)
        rows.append(dict(zip(KEY, case_key(c))) | {
            "claim": thesis_reduction(c), "thesis row, thesis model": evaluate_pattern(c, p),
            "bitlab optimum, thesis model": evaluate_pattern(c, best),
            "thesis row, converged model": conv(p), "bitlab optimum, converged model": conv(converged[c])})
    return pd.DataFrame(rows).set_index(KEY)


def motion_verdicts(table: pd.DataFrame, pays_off_pct: float = 5.0) -> pd.DataFrame:
    """Per motion, from :func:`five_way_table`: does uneven spacing still pay off on the converged model?

    Columns: cases, median reduction of bitlab's optimum on the thesis model and on the converged model (%),
    the largest converged reduction (%), cases whose converged optimum cuts the energy by at least
    ``pays_off_pct`` %, and the verdict "pays off" (at least half of the motion's cases do).
    """
    g = table.groupby(level="motion", sort=False)
    th, cv = "bitlab optimum, thesis model", "bitlab optimum, converged model"
    out = pd.DataFrame({"cases": g.size(), "median, thesis model (%)": g[th].median(),
                        "median, converged model (%)": g[cv].median(), "max, converged model (%)": g[cv].max(),
                        f"cases >= {pays_off_pct:g} %": g[cv].apply(lambda s: int((s >= pays_off_pct).sum()))})
    out["pays off"] = out[f"cases >= {pays_off_pct:g} %"] >= out["cases"] / 2
    return out
