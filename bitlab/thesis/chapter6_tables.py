"""The tables notebooks 06 and 06b show (thesis chapter 6): baseline, cone speed, discrepancies, the stored optima,
the cross-speed rows, the seed study.

Each function returns a DataFrame (or a dict of checks) computed from the thesis's published tables
(``data/thesis/``, through :mod:`bitlab.thesis.chapter6`) and bitlab's model; the notebooks only call,
shows and explains them.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..fe.models import thesis_drillstring
from ..patterns.local import polish_from
from ..patterns.objective import RowObjective, Tracker
from ..records import STORED_DECIMALS
from ..vibration.excitation import even_row
from . import chapter6 as c6
from .chapter6_checks import time_stepped_reduction
from .search_evidence import TOLERANCE_PP, best_known_rows, case_key

__all__ = ["KNIFE_EDGE_CASES", "RECORD_DECIMALS_PP", "RECORD_SIGNIFICANT_DIGITS", "TIME_STEPS_S", "agreement_counts", "agreement_table", "baseline_table",
           "best_known_check", "cone_ratio_summary", "CROSS_SPEED_SOURCES", "cross_speed_data", "cross_speed_summary", "decimal_columns", "discrepancy_table",
           "optima_records", "original_column_facts", "printed_column_table", "time_step_table"]

#: the cases whose time-stepped "matches" are tested for the step (motion, inserts, speeds): the three the
#: 1 ms step seems to explain, then two the exact model already matches
KNIFE_EDGE_CASES = (("torsional", 20, "90"), ("axial", 6, "150"), ("axial", 6, "90"), ("axial", 20, "150"),
                    ("lateral", 6, "150"))
#: time steps of the knife-edge test, s
TIME_STEPS_S = (0.95e-3, 1e-3, 1.05e-3)
#: the three readings of :func:`cross_speed_data` (its columns), in the order the heat map draws them
CROSS_SPEED_SOURCES = ("thesis, published (%)", "thesis row, bitlab model (%)", "bitlab optimum (%)")


def _case(motion: str, n: int, pattern: str):
    return next(c for c in c6.cases() if (c.motion, c.n_inserts, c.pattern) == (motion, n, pattern))


def original_column_facts() -> dict:
    """Where the 20-insert tables' "Original" column comes from: {check: result}."""
    lat150 = _case("lateral", 20, "150")
    printed = c6.thesis_pattern(lat150, "original")
    twenty = [c for c in c6.cases() if c.n_inserts == 20]
    return {"equals Table 6-3's 150 rpm column rounded, at all 20 positions":
            bool(np.array_equal(np.round(c6.thesis_pattern(lat150)), printed)),
            "positions where it differs from the even 18-degree row":
            [int(k) for k in np.flatnonzero(printed != even_row(20)) + 1],
            "the same column in Tables 6-3, 6-6, 6-9 and 6-11":
            all(np.array_equal(c6.thesis_pattern(c, "original"), printed) for c in twenty)}


def decimal_columns() -> dict:
    """The published rows printed with decimals (all others are whole degrees): {case label: angles, degrees}."""
    out = {}
    for c in c6.cases():
        p = c6.thesis_pattern(c)
        if np.any(p != np.round(p)):
            out[c.label] = p
    return out


def printed_column_table() -> pd.DataFrame:
    """:func:`original_column_facts` and :func:`decimal_columns` as one table of text (index: the check)."""
    rows = {f"printed 'Original' column: {k}": str(v) for k, v in original_column_facts().items()}
    rows |= {f"printed with decimals: {k}": ", ".join(f"{a:g}" for a in v) for k, v in decimal_columns().items()}
    return pd.DataFrame({"result": list(rows.values())}, index=pd.Index(list(rows), name="check"))


def baseline_table() -> pd.DataFrame:
    """Every published 20-insert row against the even row and against the printed "Original" column.

    Index: case label; columns claim (%), vs even row (%), vs printed 'Original' (%), and "even closer" (the
    even baseline's reduction is closer to the claim).
    """
    rows = []
    for c in (c for c in c6.cases() if c.n_inserts == 20):
        pat = c6.thesis_pattern(c)
        rows.append({"case": c.label, "claim (%)": c6.thesis_reduction(c),
                     "vs even row (%)": c6.evaluate_pattern(c, pat),
                     "vs printed 'Original' (%)": c6.evaluate_pattern(c, pat, baseline=c6.thesis_pattern(c, "original"))})
    t = pd.DataFrame(rows).set_index("case")
    t["even closer"] = ((t["vs even row (%)"] - t["claim (%)"]).abs()
                        < (t["vs printed 'Original' (%)"] - t["claim (%)"]).abs())
    return t


def cone_ratio_summary(ratios=(2.0, 0.5)) -> pd.DataFrame:
    """Every published row under each reading of eq. 4-1: median |reduction - claim| (pp) and the rows that
    beat the even row, out of 24. Index: cone-to-bit ratio.

    Parameters
    ----------
    ratios : sequence of float, default (2.0, 0.5)
        The cone-to-bit ratios of the readings of eq. 4-1 compared.
    """
    claim = np.array([c6.thesis_reduction(c) for c in c6.cases()])
    rows = []
    for q in ratios:
        red = np.array([c6.evaluate_pattern(c, c6.thesis_pattern(c), cone_to_bit_ratio=q) for c in c6.cases()])
        rows.append({"cone-to-bit ratio": q, "median |reduction - claim| (pp)": float(np.median(np.abs(red - claim))),
                     "published rows beating the even row": int((red > 0).sum())})
    return pd.DataFrame(rows).set_index("cone-to-bit ratio")


def discrepancy_table(results: pd.DataFrame, worst: int = 6, samples: int = 200) -> pd.DataFrame:
    """The ``worst`` cases by |claim - thesis row in bitlab|: rounding spread and time-stepped readings.

    Parameters
    ----------
    results : pandas.DataFrame
        :func:`bitlab.thesis.chapter6.results_table`.
    worst : int
        How many cases.
    samples : int
        Draws of the +-0.5 degree rounding test (:func:`bitlab.thesis.chapter6.rounding_spread`, seed 1).

    Returns
    -------
    pandas.DataFrame
        Index case label; claim, exact, rounding 5 % and 95 % points, time-stepped at 1 ms and 0.5 ms (%).
    """
    gap = (results["thesis claim (%)"] - results["thesis pattern in bitlab (%)"]).abs()
    keys = {tuple(r) for r in results.loc[gap.sort_values(ascending=False).index[:worst],
                                          ["table", "motion", "speeds"]].itertuples(index=False)}
    rows = []
    for c in (c for c in c6.cases() if (c.table, c.motion, c.pattern) in keys):
        pat = c6.thesis_pattern(c)
        spread = c6.rounding_spread(c, pat, 0.5, samples=samples, seed=1)
        rows.append({"case": c.label, "claim (%)": c6.thesis_reduction(c), "exact (%)": c6.evaluate_pattern(c, pat),
                     "rounding 5 % point (%)": np.percentile(spread, 5),
                     "rounding 95 % point (%)": np.percentile(spread, 95),
                     "time-stepped, dt = 1 ms (%)": time_stepped_reduction(c, pat, 1e-3),
                     "time-stepped, dt = 0.5 ms (%)": time_stepped_reduction(c, pat, 5e-4)})
    return pd.DataFrame(rows).set_index("case")


def time_step_table(case_keys=KNIFE_EDGE_CASES, steps_s=TIME_STEPS_S) -> pd.DataFrame:
    """The published rows of ``case_keys`` as time-stepped simulations with steps ``steps_s`` would report them.

    Columns: claim (%), exact (%), and one "dt = <ms> ms (%)" column per step. Index: case label.

    Parameters
    ----------
    case_keys : sequence of (str, int, str)
        Cases as (motion, inserts, speed pattern).
    steps_s : sequence of float
        Time steps, s.
    """
    rows = []
    for key in case_keys:
        c = _case(*key)
        p = c6.thesis_pattern(c)
        rows.append({"case": c.label, "claim (%)": c6.thesis_reduction(c), "exact (%)": c6.evaluate_pattern(c, p)}
                    | {f"dt = {dt * 1e3:g} ms (%)": time_stepped_reduction(c, p, dt) for dt in steps_s})
    return pd.DataFrame(rows).set_index("case")


def cross_speed_data(optima: dict, drillstring=None, case_list=None) -> pd.DataFrame:
    """The cross-speed rows of Tables 6-2, 6-3, 6-5, 6-6 and 6-8 to 6-11 in one long table (the heat map's data).

    Each case's row applied at every speed of its table (60, 90 and 150 rpm; 60, 75 and 90 rpm for Tables
    6-10 and 6-11): the change in RMS energy against the even row at that speed (%) in the thesis's sign
    convention (negative: less energy than the even row), three ways: as the thesis printed it, its published
    row in bitlab's thesis model, and bitlab's optimum (:func:`bitlab.thesis.chapter6.cross_speed_changes`).

    Parameters
    ----------
    optima : dict
        {Case: RowOptimum or angles (degrees)} of bitlab's optima on the thesis model.
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).
    case_list : list of Case, optional
        The cases (default :func:`bitlab.thesis.chapter6.cases`, the thesis's order).

    Returns
    -------
    pandas.DataFrame
        Index ("table", "motion", "inserts", "optimised for", "applied at (rpm)"); columns
        :data:`CROSS_SPEED_SOURCES`, changes in %; the published value is NaN where the thesis prints "-"
        (the speed the row was optimised for); column "design speed" is True at the optimisation's own speed(s).
    """
    string = drillstring or thesis_drillstring()
    chosen = list(case_list or c6.cases())
    missing = [c.label for c in chosen if c not in optima]
    if missing:
        raise ValueError(f"optima has no row for {missing}; it must hold every case of case_list")
    rows = []
    for c in chosen:
        speeds = c6.RANGE_SPEEDS if c.pattern == "60-75-90" else c6.SINGLE_SPEEDS
        pub = c6.thesis_cross_speed(c)
        th = c6.cross_speed_changes(c, c6.thesis_pattern(c), speeds, string)
        bl = c6.cross_speed_changes(c, c6.optimum_angles(optima[c]), speeds, string)
        for s in speeds:
            published = pub.get(s)
            rows.append({"table": c.table, "motion": c.motion, "inserts": c.n_inserts,
                         "optimised for": c.pattern.replace("-", "/") + " rpm", "applied at (rpm)": float(s),
                         CROSS_SPEED_SOURCES[0]: np.nan if published is None else published,
                         CROSS_SPEED_SOURCES[1]: th[s], CROSS_SPEED_SOURCES[2]: bl[s],
                         "design speed": s in c.rpms})
    return pd.DataFrame(rows).set_index(["table", "motion", "inserts", "optimised for", "applied at (rpm)"])


def cross_speed_summary(optima: dict) -> pd.DataFrame:
    """Each of bitlab's optima applied at its table's other speeds (thesis model): the largest change in RMS
    energy against the even row there (%), and whether it lowers the energy at every speed of its table.

    Index case label; columns "worst change at the table's speeds (%)", "at (rpm)", "lower at every speed".

    Parameters
    ----------
    optima : dict
        {Case: RowOptimum or angles (degrees)}.
    """
    rows = []
    for c, a in optima.items():
        speeds = c6.RANGE_SPEEDS if c.pattern == "60-75-90" else c6.SINGLE_SPEEDS
        ch = c6.cross_speed_changes(c, c6.optimum_angles(a), speeds)
        r = max(ch, key=ch.get)
        rows.append({"case": c.label, "worst change at the table's speeds (%)": ch[r], "at (rpm)": r,
                     "lower at every speed": all(v < 0 for v in ch.values())})
    return pd.DataFrame(rows).set_index("case")


def best_known_check(rows: dict | None = None, stored: pd.DataFrame | None = None, polish_iterations: int = 20,
                     tolerance_pp: float = 0.05) -> pd.DataFrame:
    """Each best-known row re-evaluated live and polished briefly (SLSQP, exact gradient), to test its optimality.

    Parameters
    ----------
    rows : dict, optional
        {Case: angles}; default :func:`bitlab.thesis.search_evidence.best_known_rows`.
    stored : pandas.DataFrame, optional
        The stored table (its ``reduction_pct`` is compared); default ``results/best_known_rows.csv``.
    polish_iterations : int
        SLSQP iterations of the polish.
    tolerance_pp : float
        Largest gain of the polish (pp) for the row to count as polished.

    Returns
    -------
    pandas.DataFrame
        Index case label; stored (%), re-evaluated (%), after polish (%), polish gain (pp), "polished" (gain <=
        tolerance), "re-evaluated = stored" (within half a unit of the stored decimals,
        :data:`bitlab.records.STORED_DECIMALS`, given in ``attrs["stored_tolerance_pp"]``).
    """
    from .search_evidence import read_result

    stored = read_result("best_known_rows.csv") if stored is None else stored
    rows = best_known_rows(stored) if rows is None else rows
    stored_red = {tuple(r): v for *r, v in stored[["table", "motion", "inserts", "speeds", "reduction_pct"]]
                  .itertuples(index=False)}
    out = []
    for c, a in rows.items():
        obj = RowObjective(thesis_drillstring(), c.motion, c.n_inserts, list(c.rpms))
        track = Tracker(obj)
        v0 = float(track(np.asarray(a, dtype=float)[None, :])[0])
        polish_from(track, np.asarray(a, dtype=float), maxiter=polish_iterations)
        now, after = 100.0 * (1.0 - v0 / obj.even_value), 100.0 * (1.0 - track.best / obj.even_value)
        out.append({"case": c.label, "stored (%)": stored_red[case_key(c)], "re-evaluated (%)": now,
                    "after polish (%)": after, "polish gain (pp)": after - now})
    t = pd.DataFrame(out).set_index("case")
    t["polished"] = t["polish gain (pp)"] <= tolerance_pp
    stored_tol = 0.5 * 10.0 ** -STORED_DECIMALS["reduction_pct"]      # the file keeps 4 decimals
    t["re-evaluated = stored"] = (t["re-evaluated (%)"] - t["stored (%)"]).abs() <= stored_tol + 1e-9
    t.attrs["stored_tolerance_pp"] = stored_tol
    return t


def agreement_counts(summary: pd.DataFrame, tolerance_pp: float = TOLERANCE_PP) -> pd.DataFrame:
    """Per method of :func:`bitlab.thesis.search_evidence.agreement_summary`: cases, how many meet each verdict
    and both, the worst spread and shortfall (pp), the median time per run (s).

    Parameters
    ----------
    summary : pandas.DataFrame
        Of :func:`bitlab.thesis.search_evidence.agreement_summary`.
    tolerance_pp : float
        Agreement tolerance, percentage points (default 0.5, issue 10).
    """
    a, b = f"seeds agree within {tolerance_pp:g} pp", f"within {tolerance_pp:g} pp of best known"
    g = summary.groupby(level="method", sort=False)
    return pd.DataFrame({"cases": g.size(), "seeds (min)": g["seeds"].min(), a: g[a].sum(), b: g[b].sum(),
                         "both": g.apply(lambda s: int((s[a] & s[b]).sum())), "worst spread (pp)": g["spread (pp)"].max(),
                         "worst shortfall (pp)": g["worst shortfall (pp)"].max(),
                         "median time per run (s)": g["median time (s)"].median()})


def agreement_table(summary: pd.DataFrame, methods=None) -> pd.DataFrame:
    """:func:`bitlab.thesis.search_evidence.agreement_summary` with the methods side by side: per case the
    best-known reduction (%), then per method the seeds, the spread and the worst shortfall (pp, to 0.01) and
    whether both verdicts hold.

    Parameters
    ----------
    summary : pandas.DataFrame
        Of :func:`bitlab.thesis.search_evidence.agreement_summary`.
    methods : sequence of str, optional
        The methods shown side by side (labels of the summary's ``method`` level; default: all, in order).
    """
    if methods is None:
        methods = list(dict.fromkeys(summary.index.get_level_values("method")))
    cols = [c for c in summary.columns if c.startswith("seeds agree") or c.startswith("within")]
    blocks = {}
    for m in methods:
        s = summary.xs(m, level="method")
        blocks[m] = pd.DataFrame({"seeds": s["seeds"], "spread (pp)": s["spread (pp)"].round(2),
                                  "worst shortfall (pp)": s["worst shortfall (pp)"].round(2),
                                  "both within tolerance": s[cols[0]] & s[cols[1]]})
    best = summary.xs(methods[0], level="method")["best known (%)"]
    return pd.concat({"": best.to_frame()} | blocks, axis=1)


def optima_records(rows: dict, method: str = "best known", seed: int = 0) -> list:
    """JSON-ready records of bitlab's optima (the ``results/chapter6_optima.json`` schema of
    :meth:`bitlab.RowOptimum.to_dict` plus ``table``), each row re-evaluated on the thesis model.

    Parameters
    ----------
    rows : dict
        {Case: angles (degrees)}.
    method : str
        Method label written into each record.
    seed : int
        Seed written into each record.
    """
    out = []
    for c, a in rows.items():
        obj = RowObjective(thesis_drillstring(), c.motion, c.n_inserts, list(c.rpms))
        e = float(obj(np.asarray(a, dtype=float)[None, :], count=False)[0])
        out.append({"motion": c.motion, "n_inserts": c.n_inserts, "rpm": list(c.rpms), "method": method, "seed": seed,
                    "min_gap_deg": obj.gap, "cone_to_bit_ratio": obj.ratio, "damping_ratio": obj.damping,
                    "angles_deg": [float(x) for x in a], "energy_j": _sig(e), "even_energy_j": _sig(obj.even_value),
                    "reduction_pct": round(100.0 * (1.0 - e / obj.even_value), RECORD_DECIMALS_PP),
                    "evaluations": 0, "table": c.table})
    return out


#: Significant digits of the stored energies: the closed form's rounding (about 1e-13 relative, and up to 1e-9 near
#: a resonance of a pulse) changes the 15th-17th digit from one BLAS kernel or machine to another.
RECORD_SIGNIFICANT_DIGITS = 9
#: Decimals of the stored reductions (points).
RECORD_DECIMALS_PP = 6


def _sig(x: float) -> float:
    return float(f"{x:.{RECORD_SIGNIFICANT_DIGITS}g}")
