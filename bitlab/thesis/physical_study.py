"""Chapter 6 on the physical model, and whether its verdicts survive the model's own uncertainties.

* :func:`physical_runs`: the 24 chapter-6 optimisations on :func:`bitlab.physical_model` (one row per run,
  the columns of :func:`bitlab.thesis.search_evidence.one_run`), stored by ``benchmarks/physical_study.py`` in
  ``results/physical_optima.csv``; :func:`physical_table` re-evaluates every stored row live.
* :func:`duration_map`: the optimum's reduction against the contact duration across the plausible band
  (crater depth 0.25-4 mm, :data:`DEPTHS_MM`) at the reference speed, nominal and under insert-to-insert scatter
  (:mod:`bitlab.vibration.robust`), per motion and insert count; stored in ``results/physical_duration_map.csv``.
* :func:`payoff_verdicts`: per motion, "pays off across the band", "only between X and Y ms" or "no", computed
  from the map with the rule of :data:`PAYOFF_PCT`.
* :func:`physical_choices_table`: each choice of the physical model turned back one at a time, and what it
  changes (notebook 05).
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

from ..defaults import MOTIONS
from ..records import at_stored_precision
from ..patterns.relocation import SMALL_ROW
from ..patterns.search import optimise_row
from ..vibration.contact import REFERENCE_RPM, contact_duration_s
from ..vibration.reduction import reduction_pct
from ..vibration.excitation import even_row
from ..vibration.fourier_reference import steady_rms_fourier
from ..vibration.physical import physical_model
from ..vibration.robust import RobustEnergy, Scatter
from ..vibration.steady import SteadyEnergy
from .chapter6 import Case, cases
from .search_evidence import (KEY, TOLERANCE_PP, agreement_summary, append_row, case_key, format_row, parse_row,
                              read_result, result_path, run_jobs, search_label, search_labels)

__all__ = ["DEFAULT_SEARCH_TABLES", "DEPTHS_MM", "MAP_SAMPLES", "MAP_TOLERANCE", "PAYOFF_PCT", "PHYSICAL_RUN_TABLES",
           "REFERENCE_SEARCH", "SCATTER_LEVELS", "arc_duration_table", "default_search_runs", "duration_map",
           "is_default_search", "map_live_check", "map_point_values", "map_recheck", "map_reference_check",
           "payoff_verdicts", "physical_best_known", "physical_choices_table", "physical_run",
           "physical_runs", "physical_seed_agreement", "physical_summary_markdown", "physical_table",
           "read_duration_map", "reference_runs", "seed_agreement_markdown", "stored_physical_runs",
           "verdict_markdown"]

#: Crater depths of the plausible band (mm): about 7.5-30 ms of contact at the reference speed.
DEPTHS_MM = (0.25, 0.5, 1.0, 2.0, 4.0)
#: Relative scatter of durations and impulses between inserts (0, 5 and 10 %).
SCATTER_LEVELS = (0.0, 0.05, 0.10)
#: A spacing "pays off" where it cuts the energy by at least this much (%) against the even row.
PAYOFF_PCT = 5.0
#: Relative RMS tolerance of the reduced evaluation in the duration map: the mesh's own 0.1 %, so a reduction
#: moves by at most about 0.2 points, far inside the threshold, and each of the map's many scattered draws
#: keeps few modes.
MAP_TOLERANCE = 1e-3
#: The stronger search behind the physical model's best-known rows, per insert count: (method, budget) of
#: :func:`bitlab.optimise_row`. The long search for 6 inserts (3-6 min a case here); for 20 inserts, whose long
#: search takes tens of minutes a case on the physical model, the quick budget of its descent (``"vnd"``).
REFERENCE_SEARCH = {6: ("best", "long"), 20: ("vnd", "quick")}
#: The stored physical-model run tables (``results/``), oldest first (a tie for the best row goes to the run that
#: found it first): seeds 0-2 of ``budget="normal"`` on the 24 cases, further seeds where they differ, the
#: stronger search of :data:`REFERENCE_SEARCH` (:func:`reference_runs`), which keeps the best-known rows from
#: being only the default search's, and seeds 0-2 of the default ``budget="auto"`` on the 12 cases of 6 inserts
#: (where it is the screened descent; on 20 inserts it is ``"normal"``).
PHYSICAL_RUN_TABLES = ("physical_optima.csv", "physical_optima_extra_seeds.csv", "physical_optima_long.csv",
                       "physical_optima_auto.csv")
#: The tables of the default search's seeds 0-2 (:func:`default_search_runs`).
DEFAULT_SEARCH_TABLES = ("physical_optima.csv", "physical_optima_auto.csv")
#: Seeded draws per scatter level in the duration map (the same draws for the optimum and the even row).
MAP_SAMPLES = 16


def is_default_search(runs: pd.DataFrame) -> pd.Series:
    """Which runs of a run table are :func:`bitlab.optimise_row`'s default search (``method="best"``,
    ``budget="auto"``): the auto runs, and the ``"normal"`` runs of rows above
    :data:`bitlab.patterns.relocation.SMALL_ROW` inserts, where ``"auto"`` is ``"normal"`` bit for bit.

    Parameters
    ----------
    runs : pandas.DataFrame
        A run table (columns method, budget, inserts).
    """
    budget = runs["budget"].astype(str)
    return (runs["method"] == "best") & ((budget == "auto") | ((budget == "normal") & (runs["inserts"] > SMALL_ROW)))


def default_search_runs(runs: pd.DataFrame | None = None) -> pd.DataFrame:
    """The default search's runs (:func:`is_default_search`) among ``runs``, in the thesis's case order.

    Parameters
    ----------
    runs : pandas.DataFrame, optional
        Run tables; default those of :data:`DEFAULT_SEARCH_TABLES`.
    """
    if runs is None:
        runs = pd.concat([read_result(n) for n in DEFAULT_SEARCH_TABLES if result_path(n).exists()],
                         ignore_index=True)
    runs = runs[is_default_search(runs)]
    order = {tuple(map(str, case_key(c))): k for k, c in enumerate(cases())}
    rank = [order[tuple(map(str, r))] for r in runs[KEY].itertuples(index=False)]
    return runs.iloc[np.argsort(rank, kind="stable")].reset_index(drop=True)


def physical_run(case: Case, seed: int = 0, budget: str = "auto", model=None, method: str = "best") -> dict:
    """One timed optimisation of ``case`` on the physical model (a row of :func:`physical_runs`).

    Parameters
    ----------
    case : Case
        The chapter-6 case.
    seed : int, default 0
        Seed of :func:`bitlab.optimise_row`.
    budget : str, default "auto"
        Its budget.
    model : PhysicalModel, optional
        Default :func:`bitlab.physical_model`.
    method : str, default "best"
        Its method.
    """
    pm = model or physical_model()
    t0 = time.perf_counter()
    r = optimise_row(motion=case.motion, n_inserts=case.n_inserts, rpm=list(case.rpms), seed=seed, budget=budget,
                     method=method, **pm.optimise_kwargs(case.motion), announce_cost=False)
    return at_stored_precision(dict(zip(KEY, case_key(case))) | {
        "method": r.method, "budget": budget, "seed": int(seed), "elements": pm.mesh(case.motion),
        "reduction_pct": r.reduction_pct, "energy_j": r.energy_j, "even_energy_j": r.even_energy_j,
        "evaluations": r.evaluations, "seconds": time.perf_counter() - t0, "angles_deg": format_row(r.angles_deg)})


def _physical_job(job) -> dict:
    case, seed, budget, method = job
    return physical_run(case, seed, budget, method=method)


def physical_runs(case_list=None, seeds=(0,), budget: str = "auto", checkpoint=None, workers: int = 1,
                  method: str = "best") -> pd.DataFrame:
    """Optimise every case on the physical model for every seed; one row per run.

    Parameters
    ----------
    case_list : list of Case, optional
        Default: all 24.
    seeds : sequence of int, default (0,)
        Seeds.
    budget : str, default "auto"
        Budget of :func:`bitlab.optimise_row`.
    checkpoint : str or Path, optional
        A CSV each finished run is appended to, in the order of the runs, as soon as it and every run before
        it have finished (:func:`bitlab.thesis.search_evidence.run_jobs`).
    workers : int, default 1
        Worker processes (:func:`bitlab.pool.map_in_processes`; the rows are the serial run's, in its order).
    method : str, default "best"
        Method of :func:`bitlab.optimise_row`.
    """
    jobs = [(c, int(s), budget, method) for s in seeds for c in list(case_list or cases())]
    return pd.DataFrame(run_jobs(_physical_job, jobs, workers, checkpoint))


def reference_runs(workers: int = 1, checkpoint=None, case_list=None) -> pd.DataFrame:
    """The stronger search of :data:`REFERENCE_SEARCH` on every case (seed 0), one row per case, so that the
    best-known rows are not only the default search's.

    Runs already in ``checkpoint`` (same case, method, budget and seed; from a study that was stopped) are kept
    and not run again; the rest are run and appended to it.

    Parameters
    ----------
    workers : int, default 1
        Worker processes, one run each.
    checkpoint : str or Path, optional
        The checkpoint CSV (read first when it exists).
    case_list : list of Case, optional
        Default: all 24.
    """
    case_list = list(case_list or cases())

    def key(case):
        return tuple(map(str, case_key(case) + REFERENCE_SEARCH[case.n_inserts]))
    kept = {}
    if checkpoint is not None and Path(checkpoint).exists():
        for row in read_result(checkpoint).to_dict("records"):
            kept[tuple(str(row[k]) for k in KEY + ["method", "budget"])] = row
    todo = [c for c in case_list if key(c) not in kept]
    if len(todo) < len(case_list):
        print(f"reference_runs: {len(case_list) - len(todo)} of {len(case_list)} runs kept from {checkpoint}")
    jobs = [(c, 0, REFERENCE_SEARCH[c.n_inserts][1], REFERENCE_SEARCH[c.n_inserts][0]) for c in todo]
    new = iter(run_jobs(_physical_job, jobs, workers, checkpoint))
    return pd.DataFrame([kept[key(c)] if key(c) in kept else next(new) for c in case_list])


def stored_physical_runs() -> pd.DataFrame:
    """Every stored physical-model run (:data:`PHYSICAL_RUN_TABLES`: seeds 0-2 of the normal budget and of the
    default ``budget="auto"`` on 6 inserts, further seeds where they differ, and the stronger search), one
    table."""
    return pd.concat([read_result(name) for name in PHYSICAL_RUN_TABLES if result_path(name).exists()],
                     ignore_index=True)


def physical_table(runs: pd.DataFrame | None = None) -> pd.DataFrame:
    """Per case, the physical model's best stored row re-evaluated live: even-row energy (J), reduction (%).

    Parameters
    ----------
    runs : pandas.DataFrame, optional
        Default: every stored run (:func:`stored_physical_runs`).

    Returns
    -------
    pandas.DataFrame
        Per case: even row and optimum (J), reduction (%), the stored reduction (%), "seeds" (runs of the
        default search) and "runs" (all runs, the stronger search's included).
    """
    runs = stored_physical_runs() if runs is None else runs
    pm = physical_model()
    by_key = {case_key(c): c for c in cases()}
    out = []
    for key, grp in runs.groupby(KEY, sort=False):
        c = by_key[tuple(key)]
        best = grp.loc[grp["reduction_pct"].idxmax()]
        row = parse_row(best["angles_deg"])
        m = pm.energy_model(c.motion)
        even = np.mean([m.rms(even_row(c.n_inserts), r) for r in c.rpms])
        value = np.mean([m.rms(row, r) for r in c.rpms])
        out.append({"table": c.table, "motion": c.motion, "inserts": c.n_inserts, "speeds (rpm)": c.pattern,
                    "even row (J)": even, "optimum (J)": value, "reduction (%)": reduction_pct(value, even),
                    "stored (%)": float(best["reduction_pct"]),
                    "seeds": int(is_default_search(grp).sum()),
                    "runs": len(grp)})
    return pd.DataFrame(out)


def physical_best_known(*tables) -> pd.DataFrame:
    """Per case, the best row of every stored physical-model run (``results/physical_best_known.csv``).

    Parameters
    ----------
    *tables : pandas.DataFrame
        Run tables (:func:`physical_runs` columns); default :func:`stored_physical_runs`.

    Returns
    -------
    pandas.DataFrame
        KEY, reduction_pct, method, budget, seed, angles_deg, in the thesis's case order.
    """
    runs = pd.concat(tables, ignore_index=True) if tables else stored_physical_runs()
    best = runs.loc[runs.groupby(KEY, sort=False)["reduction_pct"].idxmax()]
    order = {case_key(c): k for k, c in enumerate(cases())}
    best = best.iloc[np.argsort([order[tuple(r)] for r in best[KEY].itertuples(index=False)])]
    return best[KEY + ["reduction_pct", "method", "budget", "seed", "angles_deg"]].reset_index(drop=True)


def physical_seed_agreement(runs: pd.DataFrame | None = None, best: pd.DataFrame | None = None,
                            tolerance_pp: float = TOLERANCE_PP, threshold_pct: float = PAYOFF_PCT) -> pd.DataFrame:
    """Per case, how far the seeds of the physical-model search are apart, and whether they agree on the verdict.

    Parameters
    ----------
    runs : pandas.DataFrame, optional
        Default :func:`default_search_runs` (seeds 0-2 of the default search).
    best : pandas.DataFrame, optional
        Best-known rows; default ``results/physical_best_known.csv``.
    tolerance_pp : float, default 0.5
        The agreement tolerance (percentage points).
    threshold_pct : float, default ``PAYOFF_PCT``
        The reduction that counts as paying off (%).

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`bitlab.thesis.search_evidence.agreement_summary`, and "same verdict for every
        seed" (every seed on the same side of ``threshold_pct``).
    """
    runs = default_search_runs() if runs is None else runs
    best = read_result("physical_best_known.csv") if best is None else best
    table = agreement_summary(runs, best, tolerance_pp)
    above = runs.assign(method=search_labels(runs), pays=runs["reduction_pct"] >= threshold_pct).groupby(
        ["method"] + KEY, sort=False)["pays"]
    table["same verdict for every seed"] = (above.all() | ~above.any()).reindex(table.index).to_numpy()
    return table.droplevel("method")


def seed_agreement_markdown(table: pd.DataFrame, tolerance_pp: float = TOLERANCE_PP) -> str:
    """One generated sentence on :func:`physical_seed_agreement`.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`physical_seed_agreement`.
    tolerance_pp : float, default 0.5
        The tolerance its columns were computed with (percentage points).
    """
    n = len(table)
    agree = table[f"seeds agree within {tolerance_pp:g} pp"]
    near = table[f"within {tolerance_pp:g} pp of best known"]
    worst = table.loc[table["spread (pp)"].idxmax()]
    off = table[~agree]
    names = ", ".join(f"{motion} {inserts} at {speeds} rpm ({spread:.1f} pp)" for (_, motion, inserts, speeds), spread
                      in off["spread (pp)"].items()) if not off.empty else "none"
    return (f"With {int(table['seeds'].min())} seeds a case, they agree within {tolerance_pp:g} pp in {int(agree.sum())} "
            f"of {n} cases, every seed is within {tolerance_pp:g} pp of the best-known row in {int(near.sum())} of "
            f"{n}, and every seed gives the same verdict (at least {PAYOFF_PCT:g} % or not) in "
            f"{int(table['same verdict for every seed'].sum())} of {n}. The cases where the seeds differ by more: "
            f"{names}; the largest spread is {worst['spread (pp)']:.1f} pp. The verdicts below use the best row "
            f"found.")


def arc_duration_table(case_list=None) -> pd.DataFrame:
    """The contact arc's duration (ms) at every speed of the chapter-6 cases (and at the reference speed).

    Parameters
    ----------
    case_list : list of Case, optional
        Default: all 24.
    """
    speeds = sorted({r for c in (case_list or cases()) for r in c.rpms} | {REFERENCE_RPM})
    return pd.DataFrame({"bit speed (rpm)": speeds,
                         "contact duration (ms)": [1e3 * contact_duration_s(r) for r in speeds]})


def _map_point(pm, motion, n, rpm, budget, seed, levels, samples, tolerance=MAP_TOLERANCE):
    r = optimise_row(motion=motion, n_inserts=n, rpm=rpm, seed=seed, budget=budget,
                     **pm.optimise_kwargs(motion, tolerance), announce_cost=False)
    return r, map_point_values(pm, motion, r.angles_deg, rpm, levels, samples, seed, tolerance)


def map_point_values(pm, motion: str, angles_deg, rpm: float, levels=SCATTER_LEVELS, samples: int = MAP_SAMPLES,
                     seed: int = 0, tolerance: float = MAP_TOLERANCE) -> list:
    """One point of the duration map: the row's reduction against the even row, nominal and under each scatter level.

    Under scatter, the row and the even row are evaluated with the same seeded draws (common random numbers),
    each scattered row on the nominal row's checked mode count; the standard error of the reduction is the
    delta method's for the ratio of paired means.

    Parameters
    ----------
    pm : PhysicalModel
        The physical model at the point's crater depth.
    motion : str
        "lateral", "torsional" or "axial".
    angles_deg : array_like, shape (N,)
        The row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    levels : sequence of float, default ``SCATTER_LEVELS``
        Relative scatter of durations and impulses (0 = nominal).
    samples : int, default ``MAP_SAMPLES``
        Draws per scatter level.
    seed : int, default 0
        Seed of the draws.
    tolerance : float, default ``MAP_TOLERANCE``
        Relative RMS tolerance of the reduced evaluation.

    Returns
    -------
    list of dict
        Per level: "scatter (%)", "reduction (%)", "standard error (pp)".
    """
    row = np.asarray(angles_deg, dtype=float)
    n = row.size
    rows = np.stack([row, even_row(n)])
    string, exc = pm.drillstring(motion), pm.excitation(motion)
    nominal = pm.energy_model(motion, tolerance=tolerance)
    modes = nominal.modes_kept(rpm, n)

    def engine(e):      # a scattered row keeps the nominal row's checked mode count
        return SteadyEnergy(string.modal(motion), 0.01, e, tolerance).with_modes(modes)
    out = []
    for lvl in levels:
        if lvl == 0.0:
            val, even = nominal.rms_batch(rows, rpm)
            se = 0.0
        else:
            draws = RobustEnergy(engine, exc, Scatter.uniform_level(lvl, samples=samples, seed=seed), n, keep_engines=0)
            v, e = draws.samples_batch(rows, rpm).T               # paired draws (common random numbers)
            val, even = float(v.mean()), float(e.mean())
            ratio = val / even                                    # delta method for the ratio of paired means
            se = float(100.0 * np.std(v - ratio * e, ddof=1) / np.sqrt(samples) / even)
        out.append({"scatter (%)": 100.0 * lvl, "reduction (%)": reduction_pct(val, even), "standard error (pp)": se})
    return out


def map_recheck(table: pd.DataFrame | None = None, levels=None, rpm: float = REFERENCE_RPM, seed: int = 0,
                samples: int = MAP_SAMPLES, depths_mm=None) -> pd.DataFrame:
    """The stored duration map's rows re-evaluated live: stored and live reduction (%) and their difference (pp).

    Parameters
    ----------
    table : pandas.DataFrame, optional
        Default ``results/physical_duration_map.csv``.
    levels : sequence of float, optional
        Only these scatter levels (relative, e.g. ``(0.0,)``); default every level in the table.
    rpm : float, default the reference speed (110 rpm)
        The map's bit speed.
    seed, samples : int
        The map's draws (defaults as :func:`duration_map`).
    depths_mm : sequence of float, optional
        Only these crater depths (mm); default every depth in the table.
    """
    table = read_duration_map() if table is None else table
    if depths_mm is not None:
        table = table[np.isin(table["depth (mm)"], np.asarray(depths_mm, dtype=float))]
    if levels is not None:
        table = table[np.isin(np.round(table["scatter (%)"], 9), np.round(100.0 * np.asarray(levels, float), 9))]
    out = []
    for (motion, n, depth, angles), grp in table.groupby(["motion", "inserts", "depth (mm)", "angles_deg"], sort=False):
        pm = physical_model(penetration_m=depth * 1e-3)
        lv = tuple(grp["scatter (%)"] / 100.0)
        live = map_point_values(pm, motion, parse_row(angles), rpm, lv, samples, seed)
        for (_, stored), now in zip(grp.iterrows(), live):
            out.append({"motion": motion, "inserts": int(n), "depth (mm)": depth, "scatter (%)": stored["scatter (%)"],
                        "stored (%)": stored["reduction (%)"], "live (%)": now["reduction (%)"],
                        "difference (pp)": now["reduction (%)"] - stored["reduction (%)"]})
    return pd.DataFrame(out)


def duration_map(motions=MOTIONS, inserts=(6, 20), depths_mm=DEPTHS_MM, levels=SCATTER_LEVELS,
                 rpm: float = REFERENCE_RPM, budget: str = "quick", seed: int = 0, samples: int = MAP_SAMPLES,
                 checkpoint=None) -> pd.DataFrame:
    """The optimum's reduction against the contact duration, nominal and under scatter (module docstring).

    At each crater depth the row is optimised on the physical model with the arc duration of that depth
    (nominal), then it and the even row are evaluated under each scatter level with the same draws (each
    scattered row on the nominal row's checked mode count), the reduced evaluation at :data:`MAP_TOLERANCE`.

    Parameters
    ----------
    motions : sequence of str
        Motions.
    inserts : sequence of int
        Insert counts.
    depths_mm : sequence of float
        Crater depths (mm).
    levels : sequence of float
        Relative scatter of durations and impulses.
    rpm : float, default the reference speed (110 rpm)
        Bit speed (rpm = rev/min).
    budget : str, default "quick"
        Budget of each optimisation.
    seed : int, default 0
        Seed of the searches and the draws.
    samples : int, default ``MAP_SAMPLES``
        Draws per scatter level.
    checkpoint : str or Path, optional
        A CSV each finished point is appended to.
    """
    rows = []
    for motion in motions:
        for n in inserts:
            for depth in depths_mm:
                pm = physical_model(penetration_m=depth * 1e-3)
                t0 = time.perf_counter()
                r, pts = _map_point(pm, motion, int(n), rpm, budget, seed, levels, samples)
                d_ms = 1e3 * contact_duration_s(rpm, depth * 1e-3)
                for p in pts:
                    rows.append(at_stored_precision(
                        {"motion": motion, "inserts": int(n), "depth (mm)": depth, "duration (ms)": d_ms} | p
                        | {"angles_deg": format_row(r.angles_deg), "seconds": time.perf_counter() - t0}))
                    if checkpoint is not None:
                        append_row(checkpoint, rows[-1])
    return pd.DataFrame(rows)


def _runs(durations, ok) -> list:
    """The contiguous runs of durations (ms) where ``ok``, as text: "at 7.5 ms", "between 7.5 and 10.6 ms"."""
    out, start = [], None
    for i, good in enumerate(list(ok) + [False]):
        if good and start is None:
            start = i
        elif not good and start is not None:
            a, b = durations[start], durations[i - 1]
            out.append(f"at {a:.1f} ms" if start == i - 1 else f"between {a:.1f} and {b:.1f} ms")
            start = None
    return out


def payoff_verdicts(table: pd.DataFrame, threshold_pct: float = PAYOFF_PCT) -> pd.DataFrame:
    """Per motion and insert count, where across the duration band uneven spacing pays off (computed).

    A point pays off when its reduction is at least ``threshold_pct`` at every scatter level. The verdict is
    "pays off across the band" (every duration), "only between X and Y ms" (one or more sub-ranges, "at X ms"
    for a single duration) or "no".

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`duration_map`'s table.
    threshold_pct : float, default 5
        The reduction that counts (%).
    """
    out = []
    for (motion, n), grp in table.groupby(["motion", "inserts"], sort=False):
        worst = grp.groupby("duration (ms)")["reduction (%)"].min().sort_index()
        ok = worst >= threshold_pct
        if ok.all():
            verdict = "pays off across the band"
        elif not ok.any():
            verdict = "no"
        else:
            verdict = "only " + " and ".join(_runs(worst.index.to_numpy(), ok.to_numpy()))
        out.append({"motion": motion, "inserts": int(n), "worst reduction (%)": float(worst.min()),
                    "best reduction (%)": float(worst.max()), "verdict": verdict})
    return pd.DataFrame(out)


def physical_choices_table(case: Case | None = None, seed: int = 0, budget: str = "quick") -> pd.DataFrame:
    """Each choice of the physical model turned back one at a time: the even row's energy and the optimum's
    reduction of one case (default lateral 6 inserts at 60 rpm), each re-optimised.

    Parameters
    ----------
    case : Case, optional
        The case (default Table 6-2's 60 rpm column).
    seed : int, default 0
        Seed of the searches.
    budget : str, default "quick"
        Budget of the searches.
    """
    c = case or cases()[0]
    variants = [("physical model", {}),
                ("16-element mesh", {"elements": 16}),
                ("no bit body", {"bit_body": False}),
                ("15 ms at every speed", {"pulse_s": contact_duration_s()}),
                ("loading pulse", {"pulse_shape": "loading"}),
                ("1 N s a strike", {"mean_force": False}),
                ("total energy (static included)", {"part": "total"})]
    out = []
    for name, kw in variants:
        pm = physical_model(**kw)
        r = optimise_row(motion=c.motion, n_inserts=c.n_inserts, rpm=list(c.rpms), seed=seed, budget=budget,
                         **pm.optimise_kwargs(c.motion), announce_cost=False)
        out.append({"model": name, "even row (J)": r.even_energy_j, "optimum's reduction (%)": r.reduction_pct})
    return pd.DataFrame(out)


def _pct(x: float) -> str:
    """A reduction to 0.1 point, without a negative zero."""
    return f"{round(float(x), 1) + 0.0:.1f}"


def map_reference_check(table: pd.DataFrame | None = None, rpm: float = REFERENCE_RPM) -> pd.DataFrame:
    """The stored map's nominal points against the independent Fourier series (:func:`map_recheck` columns, the
    reference in "live (%)").

    The Fourier series (:func:`bitlab.vibration.fourier_reference.steady_rms_fourier`, every mode, harmonics
    to 200 times the highest pulse frequency) is the same to about 1e-12 on any BLAS kernel. The closed-form
    engine is not everywhere: on the 20-insert lateral rows of the deeper craters (2 and 4 mm) the vibration
    part (about 1/50,000 of the total energy there) loses digits to cancellation, and the even row's energy
    moves by 1e-3 to 2e-3 between kernels. A live re-evaluation of those points checks the kernel, not the map.

    Parameters
    ----------
    table : pandas.DataFrame, optional
        Default ``results/physical_duration_map.csv``.
    rpm : float, default the reference speed (110 rpm)
        The map's bit speed.
    """
    table = read_duration_map() if table is None else table
    nominal = table[np.round(table["scatter (%)"], 9) == 0.0]
    out = []
    for _, row in nominal.iterrows():
        pm = physical_model(penetration_m=row["depth (mm)"] * 1e-3)
        motion, n = row["motion"], int(row["inserts"])
        modal, exc = pm.drillstring(motion).modal(motion), pm.excitation(motion)
        opt, even = (steady_rms_fourier(modal, a, rpm, exc, 0.01) for a in (parse_row(row["angles_deg"]), even_row(n)))
        ref = reduction_pct(opt, even)
        out.append({"motion": motion, "inserts": n, "depth (mm)": row["depth (mm)"], "scatter (%)": 0.0,
                    "stored (%)": row["reduction (%)"], "live (%)": ref, "difference (pp)": ref - row["reduction (%)"]})
    return pd.DataFrame(out)


def map_live_check(table: pd.DataFrame | None = None) -> pd.DataFrame:
    """The stored map checked where a notebook can afford it (:func:`map_recheck` columns): every nominal point
    against the independent Fourier series (:func:`map_reference_check`), and every scatter level at the
    physical model's default crater depth re-evaluated live.

    Parameters
    ----------
    table : pandas.DataFrame, optional
        Default ``results/physical_duration_map.csv``.
    """
    table = read_duration_map() if table is None else table
    depth = 1e3 * physical_model().penetration_m
    scattered = [lvl / 100.0 for lvl in sorted(set(table["scatter (%)"])) if lvl > 0.0]
    return pd.concat([map_reference_check(table),
                      map_recheck(table, levels=scattered, depths_mm=(depth,))], ignore_index=True)


def read_duration_map() -> pd.DataFrame:
    """The stored duration map, ``results/physical_duration_map.csv`` (:func:`duration_map`)."""
    return read_result("physical_duration_map.csv")


def physical_summary_markdown(table: pd.DataFrame, threshold_pct: float = PAYOFF_PCT) -> str:
    """Notebook 06a's conclusion on the physical model, generated from :func:`physical_table`.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`physical_table`.
    threshold_pct : float, default 5
        The reduction that counts (%).
    """
    lines = []
    for motion, grp in table.groupby("motion", sort=False):
        red = grp["reduction (%)"]
        hit = int((red >= threshold_pct).sum())
        low = grp[red < threshold_pct]
        tail = "" if low.empty else " Below it: " + ", ".join(
            f"{int(r.inserts)} inserts at {r._4} rpm ({_pct(r._7)} %)" for r in low.itertuples()) + "."
        lines.append(f"* **{motion}**: {hit} of {len(grp)} cases gain at least {threshold_pct:g} %, median "
                     f"{_pct(red.median())} %, from {_pct(red.min())} to {_pct(red.max())} %.{tail}")
    lo, hi = int(table["seeds"].min()), int(table["seeds"].max())
    seeds = f"{lo}" if lo == hi else f"{lo} to {hi}"
    source = f"the best row of {seeds} seeds of the default search"
    if "runs" in table and (table["runs"] > table["seeds"]).all():
        r_lo, r_hi = int(table["runs"].min()), int(table["runs"].max())
        runs = f"{r_lo}" if r_lo == r_hi else f"{r_lo} to {r_hi}"
        source = (f"the best of {runs} stored runs: {seeds} seeds of the default search, and the normal budget's "
                  "seeds where that is not the default, further seeds where they differed and one stronger search ("
                  + ", ".join(f"{search_label(m, b)} for {n} inserts" for n, (m, b) in REFERENCE_SEARCH.items()) + ")")
    return (f"**On the physical model, per motion** ({source} in each case, so each reduction is a lower bound):"
            "\n\n" + "\n".join(lines))


def verdict_markdown(verdicts: pd.DataFrame) -> str:
    """Notebook 11's answer on the physical model's uncertainties, generated from :func:`payoff_verdicts`.

    Parameters
    ----------
    verdicts : pandas.DataFrame
        :func:`payoff_verdicts`.
    """
    lines = [f"* **{r.motion}, {r.inserts} inserts**: {r.verdict} (reductions {_pct(r._3)} to {_pct(r._4)} % over the "
             "durations, the worst scatter level at each)" for r in verdicts.itertuples()]
    return ("**The verdict across the physical model's uncertainties** (crater depth "
            f"{min(DEPTHS_MM):g}-{max(DEPTHS_MM):g} mm, scatter up to {100 * max(SCATTER_LEVELS):g} %):\n\n"
            + "\n".join(lines))
