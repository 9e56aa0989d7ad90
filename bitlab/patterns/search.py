"""Insert-pattern optimisation (thesis sections 5.2-5.6 and 6.2-6.3).

Design variables: the angles of one row's N inserts with the first at 0 degrees
(the energy does not change when the whole row turns). Constraint (section 5.4):
every cyclic gap between neighbours >= ``min_gap_deg`` (9 degrees). Objective:
the steady-state RMS of total energy (:mod:`bitlab.vibration.energy`), or for a list of
speeds the mean of the RMS values at those speeds (section 6.3). Reductions are
against the evenly spaced row under the same objective.

Methods (all seeded and deterministic):

``"ga"``
    the port of MATLAB's ``ga`` as the thesis ran it (Table 5-1 with the era's defaults and
    ``mutationadaptfeasible`` under the linear gap constraints): :mod:`bitlab.patterns.ga`.
``"de"``
    :func:`scipy.optimize.differential_evolution` on a feasible
    reparametrisation: u in [0, 1]^(N-1), sorted, gives angle_k = k g + s u_(k)
    with the slack s = 360 - N g, so every point of the unit cube is a feasible
    row and every feasible row is reached. Vectorised over the population.
``"polish"``
    SLSQP from several starts on the angles with the gap constraints as linear
    inequalities and the exact gradient of the closed form
    (:meth:`bitlab.vibration.steady.SteadyEnergy.rms_and_gradient`, an adjoint of the
    phasor recursion; checked against central differences in the tests).
``"best"`` (default)
    the GA port (the thesis's own search), differential evolution, then SLSQP polish from the best
    distinct rows found and random feasible rows; returns the best feasible row found. With
    ``budget="long"``, and with the default ``budget="auto"`` on rows of at most 8 inserts: the search of
    ``"vnd"`` with that budget (below).
``"vnd"``
    the screened variable-neighbourhood descent of :mod:`bitlab.patterns.relocation` (Sobol screening,
    single-insert relocation sweeps with SLSQP polish, mirror and kick restarts, a deterministic
    tie-break in a canonical rotation); budgets "quick", "normal", "long" and "auto". Slower (about 25-40 s a
    case of 20 inserts) and better on the cases measured, so it is the default only on rows of at most 8
    inserts (``budget="auto"``). Its ``"long"`` budget, and ``"auto"`` on rows of at most 8 inserts, also screen
    the rotationally and mirror symmetric rows (:mod:`bitlab.patterns.symmetric`) and descends from the best
    of them.

Budgets: ``"auto"`` (the default), ``"quick"``, ``"normal"``, ``"long"`` (``"best"`` and ``"vnd"``), or a time in
seconds. ``"auto"`` is ``"normal"``, except for rows of at most 8 inserts
(:data:`bitlab.patterns.relocation.SMALL_ROW`), where ``"best"`` and ``"vnd"`` run the screened descent with
symmetric starts (``"auto-small"``): there the descent costs a few seconds and reaches rows that the GA, DE and
polish of ``"normal"`` miss (on the 12 six-insert cases of chapter 6 on the thesis model the worst of its seeds
0-2 lies 2.7-9.2 points above the worst of the normal budget's seeds 0-9, ``results/seed_agreement_auto.csv``,
at a median 5.7 s a run). A time in seconds is an *anytime* search that
repeats complete ``budget="quick"`` searches, restart ``k`` with the seed
:func:`bitlab.patterns.restarts.restart_seed` ``(seed, k)`` (restart 0 is the ``budget="quick"`` search of
``seed`` itself), while the time spent plus one mean restart fits, at least one, and returns the best row of
all. It is seeded and deterministic in everything but how many restarts fit in the time; it is never worse
than ``budget="quick"`` with the same seed (the same row when no later restart is strictly lower).

Every result carries its search record: evaluations, wall time, the budget, the restarts and the spread of
their final objectives (:attr:`RowOptimum.restarts`; the restarts are the polish starts of ``"best"`` and
``"polish"``, the descents of ``"vnd"``, of ``budget="long"`` and of ``budget="auto"`` on rows of at most 8
inserts, the one run of ``"ga"`` and ``"de"``, or the quick searches of a time budget). ``workers=2`` runs the independent restarts (polish starts, descents, quick searches) in two
processes, with the serial run's result to the last bit (:mod:`bitlab.patterns.restarts`,
:mod:`bitlab.patterns.relocation`).
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from functools import partial

import numpy as np
import scipy.optimize

from ..checks import check_choice, check_seed
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..records import Record
from ..vibration.energy import energy_model
from ..vibration.reduction import cross_speed_changes_pct, reduction_pct
from ..vibration.robust import Scatter
from ..vibration.strikes import Excitation
from ..vibration.excitation import even_row, validate_row
from .ga import GaOptions, run_ga
from .local import distinct_best, polish_from
from ..vibration.reduced import DEFAULT_TOLERANCE
from .objective import RowObjective, RowResult, Tracker, check_rpms
from .relocation import BUDGETS, SMALL_ROW, SearchTracker, global_search
from .restarts import LONG_METHODS, anytime, check_budget, check_workers, run_restarts, spread_pct

__all__ = ["AUTO_SMALL_EVALUATIONS", "METHODS", "LONG_SEARCH_S", "RowOptimum", "SEARCH_RECORD", "effective_budget",
           "estimate_seconds", "estimated_evaluations", "optimise_row", "run_de", "vars_of"]

METHODS = ("best", "de", "ga", "polish", "vnd")
#: A search :func:`estimate_seconds` puts above this many seconds warns before it starts (s).
LONG_SEARCH_S = 120.0
#: Row evaluations of ``budget="auto"`` on a row of at most 8 inserts (the descent of ``"auto-small"``): at most
#: 94,317 on the 12 six-insert cases of chapter 6, seeds 0-2 (``results/seed_agreement_auto.csv``), rounded up.
AUTO_SMALL_EVALUATIONS = 120_000
_GRADIENT_ROWS = 3          # cost of one value-and-gradient evaluation, in row evaluations (adjoint; measured ~2-3)


@dataclass(frozen=True)
class RowOptimum(RowResult, Record):
    """Result of :func:`optimise_row` (a :class:`bitlab.records.Record`: a table, a figure and a file).

    Attributes
    ----------
    motion : str
        The motion optimised, "lateral", "torsional" or "axial".
    n_inserts : int
        Inserts of the row.
    rpms : tuple of float
        Bit speeds of the objective, rpm (written as ``"rpm"`` by :meth:`to_dict`).
    method, seed : str, int
        The search and its seed.
    min_gap_deg : float
        Minimum gap between neighbouring inserts, degrees (section 5.4).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution.
    damping_ratio : float or damping model
        Modal damping (section 5.5).
    angles_deg : numpy.ndarray
        The optimum row, degrees, ascending, first 0.
    energy_j, even_energy_j : float
        The objective (mean steady-state RMS of total energy over ``rpms``, J) of the row and of the even row.
    reduction_pct : float
        100 (1 - E / E_even), %.
    evaluations : int
        Objective evaluations spent.
    history : list
        (evaluations, best objective so far) pairs; not written by :meth:`to_dict`.
    pulse_s, tolerance, part, pulse_shape, impulse : object
        The excitation (:class:`bitlab.Excitation`) and the reduced evaluation's tolerance.
    robust : dict or None
        The scatter whose expected energy was minimised (fields of :class:`bitlab.vibration.robust.Scatter`).
    budget : str, float or None
        The search's budget: a name, or seconds of an anytime search (None: not recorded).
    wall_time_s : float or None
        Wall time of the search, s (varies from run to run: not compared by ``==``, not in the repr).
    restarts : int or None
        Independent restarts whose final objectives give the spread (see :mod:`bitlab.patterns.search`).
    restart_best_pct, restart_median_pct, restart_worst_pct : float or None
        Best, median and worst of the restarts' final reductions against the even row, %; the best is
        :attr:`reduction_pct` (the row returned is the best restart's).
    restart_energies_j : tuple
        Each restart's final objective, J, in restart order; not written by :meth:`to_dict`.

    The search-record fields are None in records stored before they existed, and are then left out by
    :meth:`to_dict` (the schema of the stored records is kept).
    """

    motion: str
    n_inserts: int
    rpms: tuple = field(metadata={"key": "rpm"})
    method: str
    seed: int
    min_gap_deg: float
    cone_to_bit_ratio: float
    damping_ratio: object
    angles_deg: np.ndarray
    energy_j: float
    even_energy_j: float
    reduction_pct: float
    evaluations: int
    history: list = field(default_factory=list, repr=False, compare=False, metadata={"record": False})
    pulse_s: object = 0.0
    tolerance: object = DEFAULT_TOLERANCE
    part: str = "total"
    pulse_shape: str = "half-sine"
    impulse: object = 1.0
    robust: object = None
    budget: object = None
    wall_time_s: float = field(default=None, repr=False, compare=False)
    restarts: int = None
    restart_best_pct: float = None
    restart_median_pct: float = None
    restart_worst_pct: float = None
    restart_energies_j: tuple = field(default=(), repr=False, compare=False, metadata={"record": False})

    def cross_speed(self, drillstring, rpms) -> dict:
        """% change of the RMS energy against the even row at each speed (the thesis's "Change in Total
        Absorbed Energy" rows of Tables 6-2 ... 6-11), under the optimum's own excitation.

        Parameters
        ----------
        drillstring : Drillstring
            The model the row is evaluated on.
        rpms : float or sequence of float
            Bit speeds, rpm.

        Returns
        -------
        dict
            {rpm: change in %}, positive for more energy than the even row.
        """
        model = energy_model(drillstring, self.motion, self.damping_ratio, excitation=self.excitation,
                             tolerance=None if self.excitation.point_impulse else self.tolerance)
        return cross_speed_changes_pct(model, self.angles_deg, check_rpms(rpms), self.cone_to_bit_ratio)

    @property
    def excitation(self) -> Excitation:
        """The nominal excitation the row was optimised under."""
        imp = tuple(self.impulse) if isinstance(self.impulse, (list, tuple)) else self.impulse
        pul = tuple(self.pulse_s) if isinstance(self.pulse_s, (list, tuple)) else self.pulse_s
        return Excitation(impulse=imp, pulse_s=pul, pulse_shape=self.pulse_shape, part=self.part)

    def to_dict(self) -> dict:
        """JSON-ready dict (:meth:`bitlab.records.Record.to_dict`); a damping model is written as its repr, and
        ``pulse_s`` / ``tolerance`` only for a contact pulse (point-impulse records keep their schema)."""
        out = super().to_dict()
        if not isinstance(self.damping_ratio, (float, str)):      # a damping model: its repr (a loaded one is that)
            out["damping_ratio"] = repr(self.damping_ratio)
        if self.pulse_s == 0.0:
            out.pop("pulse_s", None)
            out.pop("tolerance", None)
        for key, default in (("part", "total"), ("pulse_shape", "half-sine"), ("impulse", 1.0), ("robust", None)):
            if out.get(key) == default:
                out.pop(key, None)
        for key in ("pulse_s", "impulse"):
            if isinstance(out.get(key), tuple):
                out[key] = list(out[key])
        for key in SEARCH_RECORD:
            if out.get(key) is None:
                out.pop(key, None)
        return out

    def row_title(self) -> str:
        """The case and the reduction against the even row (the plot's title)."""
        speeds = "-".join(f"{r:g}" for r in self.rpms)
        return f"{self.motion}, {self.n_inserts} inserts at {speeds} rpm: {self.reduction_pct:.1f} % below the even row"

    def search_lines(self) -> list:
        """The search record in words (what ``bitlab optimise`` prints after the result).

        Returns
        -------
        list of str
            ``"search: budget ..., N evaluations, T s"`` and ``"restarts: K, final reductions a-b % (median m %)"``
            (only what the record holds).
        """
        budget = "" if self.budget is None else (f"budget {self.budget:g} s, " if isinstance(self.budget, float)
                                                  else f"budget {self.budget}, ")
        wall = "" if self.wall_time_s is None else f", {self.wall_time_s:.2f} s"
        lines = [f"search: {budget}{self.evaluations} evaluations{wall}"]
        if self.restarts is not None:
            lines.append(f"restarts: {self.restarts}, final reductions {self.restart_worst_pct:.1f}-"
                         f"{self.restart_best_pct:.1f} % (median {self.restart_median_pct:.1f} %)")
        return lines


#: The fields of a :class:`RowOptimum`'s search record that older stored records lack (None there).
SEARCH_RECORD = ("budget", "wall_time_s", "restarts", "restart_best_pct", "restart_median_pct", "restart_worst_pct")


def vars_of(scatter: Scatter) -> dict:
    """The fields of a :class:`Scatter` as a dict (the record's ``robust``).

    Parameters
    ----------
    scatter : Scatter
        The insert scatter of a robust optimisation.
    """
    return {k: getattr(scatter, k) for k in ("duration", "impulse", "angle_deg", "samples", "seed")}


# ---------------------------------------------------------------------- differential evolution
def run_de(track: Tracker, rng_seed: int, maxiter: int, popsize: int):
    """Differential evolution over the unit cube of feasible rows (scipy, vectorised, Sobol start).

    Parameters
    ----------
    track : Tracker
        The wrapped objective; its best row is the result.
    rng_seed : int
        Seed of the search.
    maxiter, popsize : int
        Generations and population size per dimension (scipy's meaning).

    Returns
    -------
    scipy.optimize.OptimizeResult
        With the final ``population`` in unit-cube coordinates.
    """
    obj = track.obj
    dim = obj.n - 1

    def f(u):  # u: (dim, S) when vectorised
        return track(obj.angles_from_unit(u.T))

    res = scipy.optimize.differential_evolution(
        f, [(0.0, 1.0)] * dim, maxiter=maxiter, popsize=popsize, tol=1e-8, atol=0.0, seed=rng_seed,
        polish=False, vectorized=True, updating="deferred", init="sobol", mutation=(0.5, 1.0), recombination=0.9)
    return res


def _polish_start(track: Tracker, start, maxiter: int = 200) -> None:
    """One restart of the polish: SLSQP from ``start`` (:func:`bitlab.patterns.local.polish_from`)."""
    polish_from(track, start, maxiter=maxiter)


def _search_polish(obj: RowObjective, track: Tracker, seed: int, quick: bool, workers: int = 1) -> list:
    """Method "polish": SLSQP from the (slightly perturbed) even row and random feasible rows; the starts'
    final objectives (J)."""
    n = obj.n
    rng = np.random.default_rng(seed)
    starts = np.concatenate([even_row(n)[None, :] + np.r_[0, rng.normal(0, 1e-3, n - 1)][None, :],
                             obj.random_feasible(rng, 4 if quick else 12)])
    fixed = []
    for s in starts:
        s = np.sort(s)
        s[0] = 0.0
        fixed.append(obj.repair(s) if not obj.feasible(s[None, :])[0] else s)
    return [r.best for r in run_restarts(track, _polish_start, fixed, workers)]


def _search_best(obj: RowObjective, track: Tracker, seed: int, quick: bool, progress: bool = False,
                 workers: int = 1) -> list:
    """Method "best": GA (the thesis's own search), DE, then SLSQP from many distinct good and random rows;
    the polish starts' final objectives (J)."""
    n = obj.n
    rng = np.random.default_rng(seed)
    ga_best = run_ga(track, seed, GaOptions(generations=40 if quick else 100))
    small = n <= 8
    res = run_de(track, seed, maxiter=(30 if quick else 100) if small else (8 if quick else 20),
                 popsize=(8 if quick else 15) if small else 5)
    pop_angles = obj.angles_from_unit(res.population)
    even_start = obj.repair(even_row(n) + np.r_[0.0, rng.normal(0.0, 0.05, n - 1)])
    n_starts = 6 if quick else 24
    pool = np.concatenate([pop_angles, ga_best[None, :], even_start[None, :]])
    values = obj(pool, count=False)
    starts = [ga_best, even_start] + list(distinct_best(pool, values, n_starts // 2))
    starts += list(obj.random_feasible(rng, n_starts - len(starts)))
    from ..progress import progress as progress_bar

    def bar(it, total):
        return progress_bar(it, total=total, desc="polish starts", unit="start", disable=not progress or None)
    runs = run_restarts(track, partial(_polish_start, maxiter=100 if quick else 200), starts, workers, bar)
    return [r.best for r in runs]


def _run_method(obj: RowObjective, track: Tracker, method: str, seed: int, budget: str, progress: bool,
                workers: int = 1) -> list:
    """Run ``method`` on ``track``'s objective (a row with no slack has one feasible point, the even row);
    returns the final objectives (J) of its restarts."""
    budget = effective_budget(method, budget, obj.n)
    quick = budget == "quick"
    if obj.slack <= 1e-12:
        track(even_row(obj.n)[None, :])
    elif method == "ga":
        run_ga(track, seed)
    elif method == "de":
        run_de(track, seed, maxiter=60 if quick else 300, popsize=8 if quick else 15)
    elif method == "polish":
        return _search_polish(obj, track, seed, quick, workers)
    elif method == "vnd" or budget in ("long", "auto-small"):
        named = BUDGETS["auto-small"] if budget == "auto-small" else budget    # other names: sized by global_search
        row, value, found = global_search(obj, seed, named, SearchTracker(obj, track.callback),
                                          workers if track.callback is None else 1)
        track.best, track.best_x, track.history = value, row, found.history
        return list(found.finals) or [value]
    else:
        return _search_best(obj, track, seed, quick, progress, workers)
    return [track.best]


def _quick_restart(track: Tracker, seed: int, method: str) -> None:
    """One restart of an anytime search: the complete ``budget="quick"`` search of ``method`` with ``seed``."""
    _run_method(track.obj, track, method, seed, "quick", False)


def _search(obj: RowObjective, track: Tracker, method: str, seed: int, budget, progress: bool, workers: int):
    """The search of ``budget`` (a name or seconds); returns the restarts' final objectives (J)."""
    if isinstance(budget, str):
        return _run_method(obj, track, method, seed, budget, progress, workers)
    return [r.best for r in anytime(track, partial(_quick_restart, method=method), seed, budget, workers)]


def effective_budget(method: str, budget, n_inserts: int):
    """The budget :func:`optimise_row` runs: ``"auto"`` is ``"auto-small"`` (the descent of
    :data:`bitlab.patterns.relocation.BUDGETS`) for methods best and vnd on rows of at most
    :data:`bitlab.patterns.relocation.SMALL_ROW` inserts, else ``"normal"``; any other budget is itself.

    Parameters
    ----------
    method : str
        The search method.
    budget : str or float
        The budget given (a name or seconds).
    n_inserts : int
        Inserts of the row.
    """
    if budget != "auto":
        return budget
    return "auto-small" if n_inserts <= SMALL_ROW and method in LONG_METHODS else "normal"


def estimated_evaluations(n_inserts: int, method: str, budget: str):
    """The most row evaluations ``method`` spends on ``n_inserts`` inserts under ``budget`` (None for "vnd" and
    "long"; for ``"auto"`` on a small row :data:`AUTO_SMALL_EVALUATIONS`).

    Differential evolution: (generations + 1) x its population (population per dimension x (N - 1), rounded
    up to a power of 2 by the Sobol start); the GA: its population x (generations + 1); SLSQP polish:
    starts x iterations x :data:`_GRADIENT_ROWS`. Searches that converge stop earlier, so this is an upper
    bound of the count, the figure of a long run.

    Parameters
    ----------
    n_inserts : int
        Inserts of the row (>= 2).
    method, budget : str
        As for :func:`optimise_row`.
    """
    budget = effective_budget(method, budget, n_inserts)
    if budget == "auto-small":
        return AUTO_SMALL_EVALUATIONS
    quick, dim = budget == "quick", n_inserts - 1
    ga = GaOptions()

    def de(generations, per_dim):
        return (generations + 1) * 2 ** int(np.ceil(np.log2(per_dim * dim)))

    if method == "de":
        return de(60 if quick else 300, 8 if quick else 15)
    if method == "ga":
        return ga.population_size * (ga.generations + 1)
    if method == "polish":
        return (1 + (4 if quick else 12)) * 200 * _GRADIENT_ROWS
    if method == "best" and budget != "long":
        small = n_inserts <= 8
        return (ga.population_size * ((40 if quick else 100) + 1)
                + de((30 if quick else 100) if small else (8 if quick else 20), (8 if quick else 15) if small else 5)
                + (6 if quick else 24) * (100 if quick else 200) * _GRADIENT_ROWS)
    return None


def estimate_seconds(obj: RowObjective, method: str, budget: str):
    """``(seconds, evaluations, seconds per row)`` a search is estimated to take on this machine, or None.

    The objective is timed on 16 random feasible rows, after one that builds its caches (none counted in its
    evaluations; a generator of its own, so the search's result does not change), and multiplied by
    :func:`estimated_evaluations`.

    Parameters
    ----------
    obj : RowObjective
        The search's objective.
    method, budget : str
        As for :func:`optimise_row`.
    """
    evaluations = estimated_evaluations(obj.n, method, budget)
    if evaluations is None or obj.slack <= 1e-12:
        return None
    rows = obj.random_feasible(np.random.default_rng(20240601), 17)
    obj(rows[:1], count=False)             # the first evaluation builds the model's caches: not a search's cost
    t0 = time.perf_counter()
    obj(rows[1:], count=False)
    per_row = (time.perf_counter() - t0) / (len(rows) - 1)
    return evaluations * per_row, evaluations, per_row


def _warn_if_long(obj: RowObjective, method: str, budget) -> None:
    # a budget in seconds runs at least one complete quick search: that is what may be long
    est = estimate_seconds(obj, method, budget if isinstance(budget, str) else "quick")
    if est is not None and est[0] > LONG_SEARCH_S:
        seconds, evaluations, per_row = est
        faster = ["fewer inserts", "a larger min_gap_deg (less slack)", "a coarser mesh"] + (
            ["budget='quick'"] if isinstance(budget, str) and budget != "quick" else [])
        faster = ", ".join(faster[:-1]) + " or " + faster[-1]
        warnings.warn(f"optimise_row: method={method!r}, budget={budget!r} on {obj.n} inserts is estimated at up to "
                      f"about {seconds / 60:.0f} min ({evaluations:,} evaluations at {per_row * 1e3:.2g} ms each on "
                      f"this machine); {faster} is faster",
                      UserWarning, stacklevel=3)       # the caller of optimise_row


# ---------------------------------------------------------------------- public call
def optimise_row(drillstring, motion: str, n_inserts: int, rpm, method: str = "best", seed: int = 0,
                 min_gap_deg: float = DEFAULT_MIN_GAP_DEG, damping_ratio=DEFAULT_DAMPING_RATIO,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, budget="auto",
                 callback=None, progress: bool = False, *, pulse_s=0.0,
                 tolerance=DEFAULT_TOLERANCE, excitation=None, impulse=1.0, pulse_shape="half-sine",
                 part="total", robust=None, workers: int = 1, announce_cost: bool = True) -> RowOptimum:
    """Find the insert angles of one cone row that minimise the steady-state RMS of total energy
    (sections 5.2-5.4); returns a :class:`RowOptimum`.

    Parameters
    ----------
    drillstring : Drillstring
        :class:`bitlab.Drillstring`
    motion : str
        ``"lateral"``, ``"axial"`` or ``"torsional"``
    n_inserts : int
        Inserts in the row, >= 2, with n_inserts * min_gap_deg <= 360
    rpm : float or list of float
        One bit speed (rpm) or a list of speeds (then the mean energy over them, section 6.3)
    method : str, default "best"
        ``"best"`` (default), ``"de"``, ``"ga"``, ``"polish"`` or ``"vnd"`` (see the module docstring)
    seed : int, default 0
        Random seed; the same seed gives the same result bit for bit
    min_gap_deg : float, default 9
        Minimum cyclic gap between inserts (degrees), default 9 (section 5.4)
    damping_ratio : float or DampingModel, default 0.01
        Modal damping ratio in [1e-6, 0.999] or a damping model
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution (default 2)
    budget : str or float, default "auto"
        ``"auto"``: ``"normal"``, except that for rows of at most :data:`bitlab.patterns.relocation.SMALL_ROW` (8)
        inserts methods ``"best"`` and ``"vnd"`` run the screened descent with symmetric starts (``"auto-small"``
        of :data:`bitlab.patterns.relocation.BUDGETS`, a few seconds on the thesis model), which reaches rows
        the GA, DE and polish of ``"normal"`` miss in so few dimensions;
        ``"normal"`` or ``"quick"`` (smaller populations and fewer iterations, for sweeps and tests);
        ``"long"`` (methods ``"best"`` and ``"vnd"``): the screened descent of :mod:`bitlab.patterns.relocation`
        with symmetric starts (:mod:`bitlab.patterns.symmetric`), the search that reaches the best rows
        known; or a time in seconds (finite, > 0): an anytime search of
        ``budget="quick"`` restarts with seeds fixed by ``seed`` until the time is spent (at least one
        restart; it ends within ``budget`` plus one restart), never worse than ``budget="quick"``; seeded
        and deterministic in everything but how many restarts fit in the time
    callback : callable, optional
        Optional ``callback(evaluations, best_energy_j)`` after every evaluation; an exception it
        raises stops the search (see :class:`bitlab.patterns.objective.Tracker`)
    progress : bool, default False
        A progress bar over the polish starts of ``method="best"`` (``bitlab optimise`` shows one)
    pulse_s : float, sequence of float or "arc", default 0
        Contact pulse of each insert (s, <= one cone revolution); 0 = point impulse (thesis); one per insert;
        "arc" = the contact arc's duration at each speed
    tolerance : float or None, default 1e-6
        Relative RMS error of the reduced evaluation under a pulse, in (0, 0.1); None: exact
    excitation : Excitation, optional
        The whole excitation (:class:`bitlab.Excitation`) in place of pulse_s, impulse, pulse_shape and part
    impulse : float or sequence of float, default 1
        Impulse of each strike (N s, or N m s in torsion)
    pulse_shape : str, default "half-sine"
        ``"half-sine"`` or ``"loading"`` (:mod:`bitlab.vibration.pulse_shape`)
    part : str, default "total"
        ``"total"`` (the thesis's objective) or ``"vibration"`` (about the static deflection under the mean force)
    robust : Scatter, optional
        Minimise the expected RMS energy under this insert-to-insert scatter (:mod:`bitlab.vibration.robust`)
    workers : int, default 1
        Processes for the independent restarts (the polish starts of "best" and "polish", the descents and
        kicks of "vnd", of ``budget="long"`` and of ``budget="auto"`` on rows of at most 8 inserts, the quick
        searches of a time budget); the result is the serial
        run's to the last bit. With a ``callback`` the search runs in this process.
    announce_cost : bool, default True
        Warn before a search estimated above :data:`LONG_SEARCH_S`. bitlab's own studies pass False: their
        cost is stated with them, and a warning that depends on the machine's speed must not reach a
        notebook's stored output.

    Returns
    -------
    RowOptimum
        The best row, with its search record (evaluations, wall time, restarts and their spread).

    Warns
    -----
    UserWarning
        Before the search, with ``announce_cost``, when :func:`estimate_seconds` puts it above :data:`LONG_SEARCH_S` (e.g. 400
        inserts 0.5 degrees apart: about 195,000 evaluations of a few ms each).

    Examples
    --------
    >>> import bitlab; r = bitlab.optimise_row(bitlab.thesis_drillstring(), "axial", 6, 150.0, budget="quick")
    >>> round(r.reduction_pct), r.angles_deg.size, bool(r.angles_deg[0] == 0.0)
    (28, 6, True)
    """
    check_choice("motion", motion, MOTIONS)
    check_choice("method", method, METHODS)
    budget = check_budget(budget, method)
    workers = check_workers(workers)
    seed = check_seed("seed", seed)
    obj = RowObjective(drillstring, motion, n_inserts, rpm, damping_ratio, cone_to_bit_ratio, min_gap_deg,
                       pulse_s=pulse_s, tolerance=tolerance, excitation=excitation, impulse=impulse,
                       pulse_shape=pulse_shape, part=part, robust=robust)
    if announce_cost:
        _warn_if_long(obj, method, budget)
    track = Tracker(obj, callback)
    t0 = time.perf_counter()
    finals = _search(obj, track, method, seed, budget, progress, workers)
    wall = time.perf_counter() - t0
    best, value = track.best_x, track.best
    if not obj.feasible(best[None, :], tol=1e-7)[0]:  # pragma: no cover - guarded by construction
        raise RuntimeError("optimiser returned an infeasible row")
    validate_row(best, max(obj.gap - 1e-7, 0.0))
    spread = spread_pct(finals, obj.even_value)
    return RowOptimum(angles_deg=best, energy_j=value, even_energy_j=obj.even_value,
                      reduction_pct=reduction_pct(value, obj.even_value), motion=obj.motion, n_inserts=obj.n,
                      rpms=obj.rpms, method=method, seed=seed, min_gap_deg=obj.gap,
                      cone_to_bit_ratio=obj.ratio, damping_ratio=obj.damping, evaluations=obj.evaluations,
                      history=track.history, pulse_s=obj.excitation.pulse_s, tolerance=obj.tolerance,
                      part=obj.excitation.part, pulse_shape=obj.excitation.pulse_shape.name,
                      impulse=obj.excitation.impulse, robust=None if obj.robust is None else vars_of(obj.robust),
                      budget=budget, wall_time_s=wall, restarts=len(finals),
                      restart_best_pct=reduction_pct(value, obj.even_value), restart_median_pct=spread[1],
                      restart_worst_pct=spread[2], restart_energies_j=tuple(float(f) for f in finals))
