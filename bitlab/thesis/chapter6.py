"""The 24 optimisation cases of thesis chapter 6 and their published results.

Tables 6-2, 6-3, 6-5, 6-6, 6-8, 6-9 (one speed each of 60, 90, 150 rpm) and 6-10,
6-11 (the mean over 60, 75, 90 rpm), for the lateral, torsional and axial modes
and rows of 6 and 20 inserts. The published patterns, reductions and cross-speed
changes are read from ``data/thesis/table_6-2-to-6-11_*.csv``.

Baseline. The thesis's reductions are against the *evenly spaced* row: the
"Original" column printed in the 20-insert tables (132, 146, 183, 201, 272, 290,
309, 327 degrees among multiples of 18) is, position by position, the 150 rpm
lateral optimum of Table 6-3 rounded to whole degrees, copied into all four
tables; notebook 06 shows the published reductions fit the even baseline better.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..data import load_table
from ..fe.models import thesis_drillstring
from ..vibration.energy import energy_model
from ..vibration.reduction import cross_speed_changes_pct, reduction_pct
from ..defaults import DEFAULT_DAMPING_RATIO
from ..vibration.excitation import DEFAULT_CONE_TO_BIT_RATIO, even_row
from ..checks import check_int
from ..patterns.objective import check_rpms
from ..patterns.search import optimise_row
from ..pool import map_in_processes

__all__ = ["Case", "cases", "cross_speed_changes", "cross_table", "evaluate_pattern", "optimise_cases", "optimum_angles",
           "reduction_of", "RANGE_SPEEDS", "results_table", "rounding_spread", "SINGLE_SPEEDS",
           "thesis_cross_speed", "thesis_pattern", "thesis_reduction"]

SINGLE_SPEEDS = (60.0, 90.0, 150.0)
RANGE_SPEEDS = (60.0, 75.0, 90.0)
_TABLES = {("lateral", 6): "6-2", ("lateral", 20): "6-3", ("torsional", 6): "6-5", ("torsional", 20): "6-6",
           ("axial", 6): "6-8", ("axial", 20): "6-9"}


@dataclass(frozen=True)
class Case:
    """One chapter-6 optimisation: ``motion`` "lateral", "torsional" or "axial"; ``pattern`` "60", "90", "150"
    or "60-75-90".

    Parameters
    ----------
    table : str
        The thesis table, e.g. ``"6-9"``.
    motion : {"lateral", "torsional", "axial"}
        The motion.
    n_inserts : int
        Inserts in the row (6 or 20).
    pattern : {"60", "90", "150", "60-75-90"}
        The speed or speeds, rpm.
    """

    table: str
    motion: str
    n_inserts: int
    pattern: str

    @property
    def rpms(self) -> tuple:
        """Bit speeds of the case's objective, rpm: (60, 75, 90) for a range case, else its one speed."""
        return RANGE_SPEEDS if self.pattern == "60-75-90" else (float(self.pattern),)

    @property
    def label(self) -> str:
        """Readable name, e.g. "axial, 20 inserts, 150 rpm"."""
        speed = "60/75/90 rpm" if self.pattern == "60-75-90" else f"{self.pattern} rpm"
        return f"{self.motion}, {self.n_inserts} inserts, {speed}"


def cases() -> list:
    """The 24 cases in the thesis's order (modes x {6, 20} x {60, 90, 150, 60-75-90})."""
    out = []
    for mode in ("lateral", "torsional", "axial"):
        for n in (6, 20):
            for r in SINGLE_SPEEDS:
                out.append(Case(_TABLES[(mode, n)], mode, n, f"{r:g}"))
    for n, tab in ((6, "6-10"), (20, "6-11")):
        for mode in ("lateral", "torsional", "axial"):
            out.append(Case(tab, mode, n, "60-75-90"))
    return out


def _read(part):
    return load_table(f"6-2-to-6-11_{part}", dtype={"pattern": str, "table": str})


def thesis_pattern(case: Case, column: str | None = None) -> np.ndarray:
    """Published angles (degrees) of ``case`` (or of its table's ``column``, e.g. "original").

    Parameters
    ----------
    case : Case
        The chapter-6 case.
    column : str or None
        A column of its table (e.g. "original"); None: the case's own pattern.
    """
    df = _read("patterns")
    col = column or case.pattern
    # the "original" column of Tables 6-10 and 6-11 is shared by the three modes (mode "all")
    mode_ok = df["mode"].isin([case.motion, "all"])
    sel = df[(df["table"] == case.table) & (df["pattern"] == col) & mode_ok].sort_values("insert")
    if len(sel) != case.n_inserts:
        raise ValueError(f"no published column {col!r} for {case}")
    return sel["angle_deg"].to_numpy(dtype=float)


def thesis_reduction(case: Case) -> float:
    """The reduction (%) the thesis claims for ``case``.

    Parameters
    ----------
    case : Case
        One of :func:`cases`.
    """
    df = _read("reductions")
    sel = df[(df["table"] == case.table) & (df["mode"] == case.motion) & (df["pattern"] == case.pattern)]
    return float(sel["claimed_reduction_pct"].iloc[0])


def thesis_cross_speed(case: Case) -> dict:
    """Published "Change in Total Absorbed Energy" (%) of the case's pattern at each listed speed.

    Parameters
    ----------
    case : Case
        One of :func:`cases`.
    """
    df = _read("cross_speed")
    sel = df[(df["table"] == case.table) & (df["mode"] == case.motion) & (df["pattern"] == case.pattern)]
    return {float(r): (None if pd.isna(v) else float(v)) for r, v in zip(sel["evaluated_rpm"], sel["change_pct"])}


def reduction_of(motion: str, n_inserts: int, rpms, angles, drillstring=None,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, damping_ratio: float = DEFAULT_DAMPING_RATIO,
                 baseline=None) -> float:
    """Reduction (%) of the mean RMS energy over ``rpms`` of a row against the even row (chapter 6's objective).

    100 (1 - E / E_0), E the mean over ``rpms`` of the steady-state RMS of total energy (sections 3.6, 5.2)
    of ``angles``, E_0 that of the even row of ``n_inserts`` (or of ``baseline``).

    Parameters
    ----------
    motion : str
        "lateral", "torsional" or "axial".
    n_inserts : int
        Inserts of the row (the even baseline has as many), >= 1; ``angles`` must have as many.
    rpms : float or sequence of float
        Bit speed(s), rpm.
    angles : array_like
        Insert angles of the row, degrees.
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, eq. 4-1 as bitlab reads it).
    damping_ratio : float
        Modal damping ratio (default 1 %, section 5.5).
    baseline : array_like, optional
        Angles of the reference row instead of the even one, degrees.

    Returns
    -------
    float
        The reduction, % (negative: more energy than the baseline).
    """
    n = check_int("n_inserts", n_inserts, lo=1)
    row = np.asarray(angles, dtype=float)
    if row.shape != (n,):
        raise ValueError(f"angles has shape {row.shape}; allowed: ({n},) for n_inserts = {n}")
    speeds = check_rpms(rpms)
    m = energy_model(drillstring or thesis_drillstring(), motion, damping_ratio)
    base = even_row(n) if baseline is None else np.asarray(baseline, dtype=float)
    e = np.mean([m.rms(row, r, cone_to_bit_ratio) for r in speeds])
    e0 = np.mean([m.rms(base, r, cone_to_bit_ratio) for r in speeds])
    return float(reduction_pct(e, e0))


def evaluate_pattern(case: Case, angles, drillstring=None, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                     damping_ratio: float = DEFAULT_DAMPING_RATIO, baseline=None) -> float:
    """Reduction (%) of ``angles`` against the even row (or ``baseline`` angles) under the case's objective.

    :func:`reduction_of` with the case's mode, insert count and speeds (same parameters otherwise).

    Parameters
    ----------
    case : Case
        The chapter-6 case (motion, inserts, speeds).
    angles : array_like
        The row, degrees.
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, eq. 4-1).
    damping_ratio : float
        Modal damping ratio (default 0.01).
    baseline : array_like or None
        Angles of the baseline row, degrees (default the even row).
    """
    return reduction_of(case.motion, case.n_inserts, case.rpms, angles, drillstring, cone_to_bit_ratio, damping_ratio,
                        baseline)


def cross_speed_changes(case: Case, angles, speeds, drillstring=None, damping_ratio: float = DEFAULT_DAMPING_RATIO,
                        cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> dict:
    """% change in RMS energy of ``angles`` against the even row at each speed.

    Parameters
    ----------
    case : Case
        The chapter-6 case (its motion).
    angles : array_like
        The row, degrees.
    speeds : sequence of float
        Bit speeds, rpm.
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).
    damping_ratio : float
        Modal damping ratio (default 0.01).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, eq. 4-1).
    """
    string = drillstring or thesis_drillstring()
    return cross_speed_changes_pct(energy_model(string, case.motion, damping_ratio), angles, speeds, cone_to_bit_ratio)


def cross_table(table_id: str, speeds, optima: dict, drillstring=None, case_list=None) -> pd.DataFrame:
    """The "Change in Total Absorbed Energy" rows of one chapter-6 table, three ways.

    For each case of Table ``table_id`` (one column block per case: its speed, or its mode in Tables 6-10
    and 6-11) and each speed in ``speeds``: the published change (%), the change of the published row in
    bitlab's model, and the change of bitlab's optimum, all against the even row.

    Parameters
    ----------
    table_id : str
        "6-2", "6-3", "6-5", "6-6", "6-8", "6-9", "6-10" or "6-11".
    speeds : sequence of float
        Bit speeds the rows are applied at, rpm.
    optima : dict
        {Case: RowOptimum or angles (degrees)} of bitlab's optima (point impulse, the thesis's excitation).
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).
    case_list : list of Case, optional
        The cases to pick from (default :func:`cases`).

    Returns
    -------
    pandas.DataFrame
        Index "applied at" ("60 rpm", ...); columns (block, "thesis, published" | "thesis row (bitlab model)" |
        "bitlab optimum"), changes in % (published values as printed, NaN for "-"); the block is
        "optimised for <speed> rpm", or the motion for Tables 6-10 and 6-11.
    """
    string = drillstring or thesis_drillstring()
    chosen = [c for c in (case_list or cases()) if c.table == table_id]
    if not chosen:
        raise ValueError(f"table_id = {table_id!r} is not a chapter-6 table; allowed: {sorted(set(_TABLES.values()))} "
                         "and '6-10', '6-11'")
    blocks = {}
    for c in chosen:
        pub = thesis_cross_speed(c)
        th = cross_speed_changes(c, thesis_pattern(c), speeds, string)
        bl = cross_speed_changes(c, optimum_angles(optima[c]), speeds, string)
        col = f"optimised for {c.pattern} rpm" if c.pattern != "60-75-90" else c.motion
        blocks[col] = pd.DataFrame({"thesis, published": [pub.get(s) for s in speeds],
                                    "thesis row (bitlab model)": [th[s] for s in speeds],
                                    "bitlab optimum": [bl[s] for s in speeds]},
                                   index=pd.Index([f"{s:g} rpm" for s in speeds], name="applied at"))
    return pd.concat(blocks, axis=1)


def _run(args):
    case, method, seed, budget, elements, pulse_s, tolerance = args
    res = optimise_row(thesis_drillstring(elements), case.motion, case.n_inserts, list(case.rpms), method=method,
                       seed=seed, budget=budget, pulse_s=pulse_s, tolerance=tolerance, announce_cost=False)
    return case, res


def optimise_cases(case_list=None, method: str = "best", seed: int = 0, workers: int = 2, budget: str = "normal",
                   elements: int = 16, pulse_s: float = 0.0, tolerance: float = 1e-6):
    """Optimise every case (in parallel processes when ``workers`` > 1); returns {Case: RowOptimum}.

    Parameters
    ----------
    case_list : list of Case or None
        The cases (default: all 24 of :func:`cases`).
    method : str
        Of :func:`bitlab.optimise_row`.
    seed : int
        Seed of every optimisation.
    workers : int
        Worker processes (1: in this process).
    budget : str
        Of :func:`bitlab.optimise_row`.
    elements : int
        Elements of the thesis drillstring (16 = the thesis model; a multiple of 16).
    pulse_s : float
        Contact pulse duration, s (0 = the thesis's point impulse).
    tolerance : float
        Relative RMS error allowed to the reduced evaluation under a pulse (:func:`bitlab.optimise_row`).

    Returns
    -------
    dict
        {Case: :class:`bitlab.RowOptimum`}.
    """
    case_list = list(case_list or cases())
    thesis_drillstring(elements)                       # a bad element count refused before any work
    jobs = [(c, method, seed, budget, elements, pulse_s, tolerance) for c in case_list]
    from ..progress import progress
    if workers <= 1:
        results = [_run(j) for j in progress(jobs, desc="chapter-6 optimisations", unit="case")]
    else:
        results = map_in_processes(_run, jobs, workers, bar=lambda it, total: progress(
            it, total=total, desc="chapter-6 optimisations", unit="case"))
    return dict(results)


def rounding_spread(case: Case, angles, half_width_deg: float = 0.5, samples: int = 200, seed: int = 0):
    """Reductions (%) of ``angles`` with every angle but the first moved by U(-w, w) degrees:
    how much the thesis's rounding to whole degrees can move a published reduction.

    Parameters
    ----------
    case : Case
        The chapter-6 case.
    angles : array_like
        The row, degrees.
    half_width_deg : float
        Half-width w of the uniform angle error, degrees (0.5 = rounding to whole degrees).
    samples : int
        Perturbed rows.
    seed : int
        Seed of the perturbations.
    """
    rng = np.random.default_rng(seed)
    a = np.asarray(angles, dtype=float)
    out = []
    for _ in range(samples):
        b = a.copy()
        b[1:] += rng.uniform(-half_width_deg, half_width_deg, a.size - 1)
        out.append(evaluate_pattern(case, np.sort(b)))
    return np.array(out)


def optimum_angles(optimum) -> np.ndarray:
    """The angles (degrees) of an optimum given as a :class:`bitlab.RowOptimum` or as the angles themselves.

    Parameters
    ----------
    optimum : RowOptimum or array_like
        An optimum, or its angles in degrees.
    """
    return np.asarray(getattr(optimum, "angles_deg", optimum), dtype=float)


def results_table(optima: dict) -> pd.DataFrame:
    """One row per case: the thesis's claim, its pattern in bitlab's model, bitlab's optimum (re-evaluated).

    ``optima`` is {Case: RowOptimum or angles (degrees)}; every row is evaluated on the thesis model with
    :func:`evaluate_pattern`, so a stored row gives the same number on any machine (to round-off).
    Columns: table, motion, inserts, speeds, thesis claim (%), thesis pattern in bitlab (%), bitlab optimum (%),
    optimum - thesis pattern, optimum - claim (rounded to 0.1).

    Parameters
    ----------
    optima : dict
        {Case: RowOptimum or angles (degrees)}.
    """
    rows = []
    for case, res in optima.items():
        th = evaluate_pattern(case, thesis_pattern(case))
        opt = evaluate_pattern(case, optimum_angles(res))
        claim = thesis_reduction(case)
        rows.append({"table": case.table, "motion": case.motion, "inserts": case.n_inserts, "speeds": case.pattern,
                     "thesis claim (%)": claim, "thesis pattern in bitlab (%)": round(th, 1),
                     "bitlab optimum (%)": round(opt, 1),
                     "optimum - thesis pattern": round(opt - th, 1),
                     "optimum - claim": round(opt - claim, 1)})
    return pd.DataFrame(rows)
