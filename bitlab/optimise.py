"""Insert-pattern optimisation (thesis sections 5.2-5.6 and 6.2-6.3).

Design variables: the angles of one row's N inserts with the first at 0 degrees
(the energy does not change when the whole row turns). Constraint (section 5.4):
every cyclic gap between neighbours >= ``min_gap_deg`` (9 degrees). Objective:
the steady-state RMS of total energy (:mod:`bitlab.energy`), or for a list of
speeds the mean of the RMS values at those speeds (section 6.3). Reductions are
against the evenly spaced row under the same objective.

Methods (all seeded and deterministic):

``"ga"``
    a port of MATLAB's ``ga`` as the thesis ran it (Table 5-1 and the era's
    defaults, ``shared/reference/README.md``): population 20, 2 elites, crossover
    fraction 0.8 (14 scattered-crossover and 4 mutation children), rank fitness
    scaling (expectation proportional to 1/sqrt(rank)), stochastic uniform
    selection followed by a shuffle, 100 generations, stall limit 50 generations
    with TolFun 1e-6. Because the gap constraint is linear, MATLAB replaces the
    Gaussian mutation of Table 5-1 by ``mutationadaptfeasible`` and keeps every
    individual feasible: an infeasible crossover child is replaced by a random
    convex combination of its parents, and a mutation moves a parent along a
    random positive-basis direction (+-e_i) with the adaptive step (x4 after an
    improving generation, /4 otherwise, at most 1 = the PopInitRange width),
    halved until feasible. The initial population is the even row (the
    thesis's starting "Original" pattern) plus 19 rows drawn uniformly from the
    feasible set. Variables are the angles in degrees.
``"de"``
    :func:`scipy.optimize.differential_evolution` on a feasible
    reparametrisation: u in [0, 1]^(N-1), sorted, gives angle_k = k g + s u_(k)
    with the slack s = 360 - N g, so every point of the unit cube is a feasible
    row and every feasible row is reached. Vectorised over the population.
``"polish"``
    SLSQP from several starts on the angles with the gap constraints as linear
    inequalities and the exact gradient of the closed form
    (:meth:`bitlab.energy.PeriodicEnergy.rms_and_gradient`, an adjoint of the
    phasor recursion; checked against central differences in the tests).
``"best"`` (default)
    the screened variable-neighbourhood descent of :mod:`bitlab.search_global`
    (Sobol screening, single-insert relocation sweeps with SLSQP polish, mirror
    and kick restarts, deterministic tie-breaking in a canonical rotation); chosen
    from the comparison in :mod:`bitlab.optimise_compare` (issue 10).
``"mixed"``
    the earlier default: the GA port, differential evolution, then SLSQP polish of
    the best distinct rows; returns the best feasible row found.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.optimize

from .energy import MODES, _damping_key, energy_model
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_MIN_GAP_DEG, cyclic_gaps_deg, even_row, validate_row
from .validation import check_choice, check_int, check_positive, check_real

METHODS = ("best", "mixed", "de", "ga", "polish")


def _check_rpms(rpm):
    """One speed or a non-empty list of speeds (rpm), each finite and > 0; returns a tuple of floats."""
    items = list(rpm) if isinstance(rpm, (list, tuple, np.ndarray)) else [rpm]
    if len(items) == 0:
        raise ValueError(f"rpm = {rpm!r} must be one speed or a non-empty list of speeds")
    out = []
    for v in items:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"rpm = {rpm!r} contains {v!r}, which is not a number; allowed: finite speeds > 0 rpm")
        f = float(v)
        if not np.isfinite(f) or f <= 0:
            raise ValueError(f"rpm = {rpm!r} contains {f!r}; allowed: finite speeds > 0 rpm")
        out.append(f)
    return tuple(out)


class RowObjective:
    """Mean over ``rpms`` of the steady-state RMS energy of a row, with evaluation counting."""

    def __init__(self, string, mode: str, n_inserts: int, rpms, damping=0.01,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, min_gap_deg: float = DEFAULT_MIN_GAP_DEG):
        self.mode = check_choice("mode", mode, MODES)
        self.n = check_int("n_inserts", n_inserts, lo=2)
        self.rpms = _check_rpms(rpms)
        self.gap = check_real("min_gap_deg", min_gap_deg, lo=0.0)
        if self.n * self.gap > 360.0 + 1e-9:
            raise ValueError(f"n_inserts * min_gap_deg = {self.n} * {self.gap:g} = {self.n * self.gap:g} degrees "
                             "exceeds 360; allowed: n_inserts * min_gap_deg <= 360")
        self.ratio = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
        self.damping = _damping_key(damping)
        self.model = energy_model(string, mode, self.damping)
        self.slack = 360.0 - self.n * self.gap
        self.evaluations = 0
        self.even_value = float(self(even_row(self.n)[None, :], count=False)[0])

    # ---- parametrisations
    def angles_from_unit(self, u: np.ndarray) -> np.ndarray:
        """Feasible rows (B, N) from points of the unit cube (B, N-1) (sorted-uniform map)."""
        u = np.sort(np.clip(np.atleast_2d(u), 0.0, 1.0), axis=1)
        k = np.arange(1, self.n)
        return np.concatenate([np.zeros((u.shape[0], 1)), k * self.gap + self.slack * u], axis=1)

    def unit_from_angles(self, angles: np.ndarray) -> np.ndarray:
        a = np.atleast_2d(angles)[:, 1:]
        k = np.arange(1, self.n)
        return (a - k * self.gap) / self.slack if self.slack > 0 else np.zeros_like(a)

    def random_feasible(self, rng, count: int) -> np.ndarray:
        """Rows drawn uniformly from the feasible set (uniform spacings of the slack)."""
        return self.angles_from_unit(rng.random((count, self.n - 1)))

    def feasible(self, angles: np.ndarray, tol: float = 1e-7) -> np.ndarray:
        a = np.atleast_2d(angles)
        ok_range = (a[:, 0] == 0.0) & np.all(np.diff(a, axis=1) > 0, axis=1) & (a[:, -1] < 360.0)
        return ok_range & np.all(cyclic_gaps_deg(a) >= self.gap - tol, axis=1)

    # ---- evaluation
    def __call__(self, angles: np.ndarray, count: bool = True) -> np.ndarray:
        a = np.atleast_2d(np.asarray(angles, dtype=float))
        if count:
            self.evaluations += a.shape[0]
        total = np.zeros(a.shape[0])
        for r in self.rpms:
            total += self.model.rms_batch(a, r, self.ratio, validate=False)
        return total / len(self.rpms)

    def value_and_gradient(self, angles: np.ndarray):
        """Objective (B,) and its exact gradient w.r.t. every angle (B, N), J per degree."""
        a = np.atleast_2d(np.asarray(angles, dtype=float))
        self.evaluations += a.shape[0]
        total = np.zeros(a.shape[0])
        grad = np.zeros_like(a)
        for r in self.rpms:
            v, g = self.model.rms_and_gradient(a, r, self.ratio)
            total += v
            grad += g
        return total / len(self.rpms), grad / len(self.rpms)

    def at_speed(self, angles, rpm: float) -> float:
        return float(self.model.rms_batch(np.atleast_2d(angles), rpm, self.ratio, validate=False)[0])


@dataclass
class RowOptimum:
    """Result of :func:`optimise_row`.

    ``angles_deg`` ascending, first 0; ``energy_j`` the objective (mean RMS over
    ``rpms``, J); ``even_energy_j`` the even row's; ``reduction_pct`` = 100 (1 - E/E_even);
    ``history`` (evaluations, best objective so far) pairs.
    """

    angles_deg: np.ndarray
    energy_j: float
    even_energy_j: float
    reduction_pct: float
    mode: str
    n_inserts: int
    rpms: tuple
    method: str
    seed: int
    min_gap_deg: float
    cone_to_bit_ratio: float
    damping_ratio: object
    evaluations: int
    history: list = field(default_factory=list, repr=False)

    def cross_speed(self, string, rpms) -> dict:
        """% change of the RMS energy against the even row at each speed in ``rpms`` (thesis's
        "Change in Total Absorbed Energy" rows)."""
        m = energy_model(string, self.mode, self.damping_ratio)
        out = {}
        for r in _check_rpms(rpms):
            e = m.rms(self.angles_deg, r, self.cone_to_bit_ratio)
            e0 = m.rms(even_row(self.n_inserts), r, self.cone_to_bit_ratio)
            out[r] = 100.0 * (e / e0 - 1.0)
        return out

    def to_dict(self) -> dict:
        return {"mode": self.mode, "n_inserts": self.n_inserts, "rpm": list(self.rpms), "method": self.method,
                "seed": self.seed, "min_gap_deg": self.min_gap_deg, "cone_to_bit_ratio": self.cone_to_bit_ratio,
                "damping_ratio": self.damping_ratio if isinstance(self.damping_ratio, float) else repr(self.damping_ratio),
                "angles_deg": [float(a) for a in self.angles_deg], "energy_j": self.energy_j,
                "even_energy_j": self.even_energy_j, "reduction_pct": self.reduction_pct,
                "evaluations": self.evaluations}


class _Tracker:
    """Wraps the objective to record the best value against the evaluation count."""

    def __init__(self, obj: RowObjective):
        self.obj = obj
        self.best = np.inf
        self.best_x = None
        self.history = []

    def __call__(self, angles):
        v = self.obj(angles)
        k = int(np.argmin(v))
        if v[k] < self.best:
            self.best = float(v[k])
            self.best_x = np.atleast_2d(angles)[k].copy()
        self.history.append((self.obj.evaluations, self.best))
        return v


# ---------------------------------------------------------------------- differential evolution
def _run_de(track: _Tracker, rng_seed: int, maxiter: int, popsize: int):
    obj = track.obj
    dim = obj.n - 1

    def f(u):  # u: (dim, S) when vectorised
        return track(obj.angles_from_unit(u.T))

    res = scipy.optimize.differential_evolution(
        f, [(0.0, 1.0)] * dim, maxiter=maxiter, popsize=popsize, tol=1e-8, atol=0.0, seed=rng_seed,
        polish=False, vectorized=True, updating="deferred", init="sobol", mutation=(0.5, 1.0), recombination=0.9)
    return res


# ---------------------------------------------------------------------- SLSQP polish
def _constraint_matrix(n: int):
    """A x >= b for x = angles of inserts 2..N: x1 >= g, x_{k+1} - x_k >= g, 360 - x_{N-1} >= g."""
    m = n - 1
    A = np.zeros((n, m))
    A[0, 0] = 1.0
    for k in range(1, m):
        A[k, k] = 1.0
        A[k, k - 1] = -1.0
    A[m, m - 1] = -1.0
    return A


def fd_gradient(obj: RowObjective, x: np.ndarray, h: float = 1e-4) -> np.ndarray:
    """Central-difference gradient of the objective w.r.t. angles 2..N (J/degree), one batch call.

    The closed-form objective is exact to ~1e-13, so h = 1e-4 degree gives the
    gradient to ~1e-8 relative (checked against Richardson extrapolation in the tests).
    """
    m = x.size
    pts = np.repeat(x[None, :], 2 * m, axis=0)
    idx = np.arange(m)
    pts[idx, idx] += h
    pts[m + idx, idx] -= h
    rows = np.concatenate([np.zeros((2 * m, 1)), pts], axis=1)
    v = obj(rows)
    return (v[:m] - v[m:]) / (2 * h)


def _polish_one(track: _Tracker, start_angles: np.ndarray, maxiter: int = 200):
    """SLSQP from one feasible start with the exact adjoint gradient (gap constraints linear)."""
    obj = track.obj
    n = obj.n
    A = _constraint_matrix(n)
    b = np.full(n, obj.gap)
    b[-1] = obj.gap - 360.0
    scale = obj.even_value
    cache = {}

    def evaluate(x):
        key = x.tobytes()
        if key not in cache:
            row = np.concatenate([[0.0], x])[None, :]
            v, g = obj.value_and_gradient(row)
            if v[0] < track.best:
                track.best, track.best_x = float(v[0]), row[0].copy()
            track.history.append((obj.evaluations, track.best))
            cache.clear()
            cache[key] = (float(v[0]) / scale, g[0, 1:] / scale)
        return cache[key]

    x0 = np.asarray(start_angles, dtype=float)[1:]
    cons = [{"type": "ineq", "fun": lambda x: A @ x - b, "jac": lambda x: A}]
    res = scipy.optimize.minimize(lambda x: evaluate(x)[0], x0, jac=lambda x: evaluate(x)[1], method="SLSQP",
                                  constraints=cons, bounds=[(obj.gap, 360.0 - obj.gap)] * (n - 1),
                                  options={"maxiter": maxiter, "ftol": 1e-12})
    x = np.concatenate([[0.0], res.x])
    if not obj.feasible(x[None, :], tol=1e-9)[0]:
        x = _repair(obj, x)
    return x


def _repair(obj: RowObjective, angles: np.ndarray) -> np.ndarray:
    """Nearest-in-spirit feasible row: map to the unit cube and back (clips slight violations)."""
    u = obj.unit_from_angles(angles[None, :])
    return obj.angles_from_unit(u)[0]


def _distinct_best(rows: np.ndarray, values: np.ndarray, k: int, min_dist_deg: float = 1.0) -> np.ndarray:
    order = np.argsort(values)
    picked = []
    for i in order:
        if all(np.abs(rows[i] - rows[j]).max() > min_dist_deg for j in picked):
            picked.append(i)
        if len(picked) == k:
            break
    return rows[picked]


# ---------------------------------------------------------------------- MATLAB ga port
@dataclass(frozen=True)
class GaOptions:
    """MATLAB ga settings of the thesis (Table 5-1 and gaoptimset defaults of its era)."""

    population_size: int = 20
    elite_count: int = 2
    crossover_fraction: float = 0.8
    generations: int = 100
    stall_generations: int = 50
    tol_fun: float = 1e-6
    init_range_width: float = 1.0      # PopInitRange [0; 1]: sets the largest adaptive mutation step
    seed_with_even_row: bool = True


def _rank_expectation(values: np.ndarray, n_parents: int) -> np.ndarray:
    """fitscalingrank: expectation proportional to 1/sqrt(rank), summing to n_parents."""
    ranks = np.empty(len(values))
    ranks[np.argsort(values, kind="stable")] = np.arange(1, len(values) + 1)
    e = 1.0 / np.sqrt(ranks)
    return e * n_parents / e.sum()


def _stochastic_uniform(expectation: np.ndarray, n_parents: int, rng) -> np.ndarray:
    """selectionstochunif: one random start, equal steps along the cumulative expectation; then shuffled."""
    wheel = np.cumsum(expectation) / expectation.sum()
    step = 1.0 / n_parents
    marks = rng.random() * step + step * np.arange(n_parents)
    parents = np.searchsorted(wheel, marks, side="right")
    parents = np.minimum(parents, len(expectation) - 1)
    return parents[rng.permutation(n_parents)]


def _run_ga(track: _Tracker, seed: int, opts: GaOptions = GaOptions()):
    obj = track.obj
    rng = np.random.default_rng(seed)
    n_pop = opts.population_size
    n_elite = opts.elite_count
    n_xover = int(round(opts.crossover_fraction * (n_pop - n_elite)))
    n_mut = n_pop - n_elite - n_xover
    n_parents = 2 * n_xover + n_mut
    pop = obj.random_feasible(rng, n_pop)
    if opts.seed_with_even_row:
        pop[0] = even_row(obj.n)
    scores = track(pop)
    best_hist = [float(scores.min())]
    step = 1.0
    dim = obj.n - 1
    for gen in range(1, opts.generations + 1):
        if gen > 2:
            step = min(1.0, step * 4.0) if best_hist[-1] < best_hist[-2] else max(np.sqrt(np.finfo(float).eps), step / 4.0)
        expectation = _rank_expectation(scores, n_parents)
        parents = _stochastic_uniform(expectation, n_parents, rng)
        order = np.argsort(scores, kind="stable")
        elite = pop[order[:n_elite]]
        kids = []
        for c in range(n_xover):
            p1, p2 = pop[parents[2 * c]], pop[parents[2 * c + 1]]
            mask = rng.random(obj.n) < 0.5
            child = np.where(mask, p1, p2)
            child[0] = 0.0
            if not obj.feasible(child[None, :])[0]:      # feasible() also requires ascending angles
                a = rng.random()
                child = p1 + a * (p2 - p1)
            kids.append(child)
        for c in range(n_mut):
            parent = pop[parents[2 * n_xover + c]]
            direction = np.zeros(obj.n)
            i = rng.integers(dim)
            direction[1 + i] = 1.0 if rng.random() < 0.5 else -1.0
            length = step * opts.init_range_width
            child = parent
            for _ in range(30):
                trial = parent + length * direction
                if obj.feasible(trial[None, :])[0]:
                    child = trial
                    break
                length /= 2.0
            kids.append(child)
        kids = np.array(kids)
        kid_scores = track(kids)
        pop = np.concatenate([elite, kids])
        scores = np.concatenate([scores[order[:n_elite]], kid_scores])
        best_hist.append(float(scores.min()))
        if gen >= opts.stall_generations:
            # MATLAB's stall test: the average relative change of the best value over the last
            # StallGenLimit generations is at most TolFun
            old = best_hist[-opts.stall_generations - 1]
            if (old - best_hist[-1]) / max(abs(old), 1e-300) / opts.stall_generations <= opts.tol_fun:
                break
    return pop[int(np.argmin(scores))]


# ---------------------------------------------------------------------- public call
def optimise_row(string, mode: str, n_inserts: int, rpm, method: str = "best", seed: int = 0,
                 min_gap_deg: float = DEFAULT_MIN_GAP_DEG, damping_ratio=0.01,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, budget: str = "normal") -> RowOptimum:
    """Find the insert angles of one cone row that minimise the steady-state RMS of total energy.

    Parameters
    ----------
    string : :class:`bitlab.Drillstring`
    mode : ``"lateral"``, ``"axial"`` or ``"torsional"``
    n_inserts : inserts in the row, >= 2, with n_inserts * min_gap_deg <= 360
    rpm : one bit speed (rpm) or a list of speeds (then the mean energy over them, section 6.3)
    method : ``"best"`` (default), ``"mixed"``, ``"de"``, ``"ga"`` or ``"polish"`` (see the module docstring)
    seed : random seed; the same seed gives the same result bit for bit
    min_gap_deg : minimum cyclic gap between inserts (degrees), default 9 (section 5.4)
    damping_ratio : modal damping ratio in (0, 1) or a damping model
    cone_to_bit_ratio : cone revolutions per bit revolution (default 2)
    budget : ``"normal"``, ``"quick"`` (smaller populations and fewer iterations, for sweeps and tests) or
        ``"long"`` (method ``"best"`` only: the budget of the best-known table, ``results/best_known_rows.csv``)

    Returns
    -------
    RowOptimum
    """
    check_choice("method", method, METHODS)
    check_choice("budget", budget, ("normal", "quick", "long") if method == "best" else ("normal", "quick"))
    seed = check_int("seed", seed, lo=0)
    obj = RowObjective(string, mode, n_inserts, rpm, damping_ratio, cone_to_bit_ratio, min_gap_deg)
    track = _Tracker(obj)
    n = obj.n
    quick = budget == "quick"
    best = None
    if obj.slack <= 1e-12:
        best = even_row(n)
        track(best[None, :])
    elif method == "best":
        from .search_global import SearchTracker, global_search   # lazy: search_global builds on this module
        gtrack = SearchTracker(obj)
        best, value, gtrack = global_search(obj, seed, budget, gtrack)
        track.history = gtrack.history
    elif method == "ga":
        _run_ga(track, seed)
    elif method == "de":
        _run_de(track, seed, maxiter=60 if quick else 300, popsize=8 if quick else 15)
    elif method == "polish":
        rng = np.random.default_rng(seed)
        starts = np.concatenate([even_row(n)[None, :] + np.r_[0, rng.normal(0, 1e-3, n - 1)][None, :],
                                 obj.random_feasible(rng, 4 if quick else 12)])
        for s in starts:
            s = np.sort(s)
            s[0] = 0.0
            _polish_one(track, _repair(obj, s) if not obj.feasible(s[None, :])[0] else s)
    else:  # mixed: GA (the thesis's own search), DE, then SLSQP from many distinct good and random rows
        rng = np.random.default_rng(seed)
        ga_best = _run_ga(track, seed, GaOptions(generations=40 if quick else 100))
        small = n <= 8
        res = _run_de(track, seed, maxiter=(30 if quick else 100) if small else (8 if quick else 20),
                      popsize=(8 if quick else 15) if small else 5)
        pop_angles = obj.angles_from_unit(res.population)
        even_start = _repair(obj, even_row(n) + np.r_[0.0, rng.normal(0.0, 0.05, n - 1)])
        n_starts = 6 if quick else 24
        pool = np.concatenate([pop_angles, ga_best[None, :], even_start[None, :]])
        values = obj(pool, count=False)
        starts = [ga_best, even_start] + list(_distinct_best(pool, values, n_starts // 2))
        starts += list(obj.random_feasible(rng, n_starts - len(starts)))
        for s in starts:
            _polish_one(track, s, maxiter=100 if quick else 200)
    if method != "best" or best is None or obj.slack <= 1e-12:
        best = track.best_x
        value = track.best
    if not obj.feasible(best[None, :], tol=1e-7)[0]:  # pragma: no cover - guarded by construction
        raise RuntimeError("optimiser returned an infeasible row")
    validate_row(best, obj.gap - 1e-7)
    return RowOptimum(angles_deg=best, energy_j=value, even_energy_j=obj.even_value,
                      reduction_pct=100.0 * (1.0 - value / obj.even_value), mode=obj.mode, n_inserts=n,
                      rpms=obj.rpms, method=method, seed=seed, min_gap_deg=obj.gap,
                      cone_to_bit_ratio=obj.ratio, damping_ratio=obj.damping, evaluations=obj.evaluations,
                      history=track.history)
