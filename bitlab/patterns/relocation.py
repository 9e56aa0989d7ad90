"""A screened variable-neighbourhood search for one insert row (``optimise_row(method="vnd")``, and
``budget="long"`` of the default method).

The objective of :mod:`bitlab.patterns.search` (the RMS energy of eqs. 3-20..3-22 under a
row of impulses, section 5.3, with the 9-degree gap constraint of section 5.4) is
very rugged: SLSQP with the exact gradient from 128 uniform feasible starts lands
within 0.5 percentage points of the best known row in 1-2 % of the starts
(measured for torsional 20 inserts at 90 rpm, lateral 20 at 45 rpm, axial 20 at
120 rpm, lateral 6 at 75 rpm). The energy is, to first order, a sum of pair
interactions between inserts (its mean over a revolution is exactly
``sum_{j,l} C(theta_j - theta_l)`` by Parseval), so a move that takes *one* insert
out of the row and puts it back anywhere else is the natural neighbourhood, as
in particle-placement problems. The search here is a variable-neighbourhood
descent (Mladenovic & Hansen 1997) on that neighbourhood, with SLSQP polish on
the exact adjoint gradient:

1. **screen**: ``screen`` points of a scrambled Sobol sequence (``scipy.stats.qmc``,
   scrambled with ``seed``) in the unit cube, mapped to feasible rows by the sorted-uniform
   map of :class:`bitlab.patterns.objective.RowObjective`, evaluated in batches; with
   ``symmetric`` (the ``"long"`` budgets) also every rotationally and mirror symmetric family of rows
   (:func:`bitlab.patterns.symmetric.symmetric_rows`, ``symmetric`` points each), whose few free angles
   a screen covers densely;
2. **descend** from each of the ``symmetric_chains`` best distinct symmetric rows and the ``chains``
   best distinct screened rows of both screens: polish with
   SLSQP; then evaluate every single-insert relocation on a ``step_deg`` grid (one batch,
   ``N * 360 / step_deg`` rows), polish the ``polish_per_sweep`` best distinct ones and
   move to the best polished row if it is lower; stop when a sweep finds nothing lower
   (a local minimum for both the continuous and the relocation neighbourhood);
3. **mirror**: the row's mirror image has nearly the same energy (damping breaks the
   time-reversal symmetry by ~1 %), so the best row's mirror is descended too;
4. **decide deterministically**: every result is put in a canonical rotation
   (:func:`canonical_row`), its objective rounded to a relative 1e-9 of the even row's
   energy; the lowest rounded value wins and ties go to the lexicographically smallest
   canonical gap sequence, so round-off in the last bits (another BLAS kernel or thread
   count) cannot pick a different optimum among equivalent ones.

The seed changes the screened points, so seed agreement is a real test of the search;
everything else is deterministic.

With ``workers`` > 1 the descents of step 2 run in that many processes at once, and so do the kicks, several
at a time from the same best row: a kick after one that found a lower row is discarded and run again from the
new row (the kicks' random draws do not depend on the row, so their generator is rewound to where the serial
search would be). Every descent is merged into the tracker in the serial order (evaluations, history, best
row), so the result is the serial search's to the last bit, whatever ``workers``.
"""
from __future__ import annotations

from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from ..checks import check_int, check_positive
from ..pool import process_pool
from ..vibration.excitation import cyclic_gaps_deg, even_row
from .local import slsqp_row
from .restarts import Restart, merge
from .symmetric import symmetric_rows

__all__ = ["GlobalBudget", "BUDGETS", "SMALL_ROW", "SearchTracker", "canonical_row", "same_row", "polish_row",
           "relocation_moves", "descend", "global_search"]

_BATCH = 2048          # rows per objective call when evaluating large batches
_REL_TIE = 1e-9        # objective values closer than this (relative to the even row) are ties


@dataclass(frozen=True)
class GlobalBudget:
    """Settings of :func:`global_search`.

    ``screen`` Sobol points (a power of two), ``chains`` descents, relocation grid ``step_deg``
    (degrees), ``polish_per_sweep`` SLSQP polishes per relocation sweep, at most ``max_sweeps``
    sweeps per descent, SLSQP ``maxiter`` and ``ftol`` (relative to the even row's energy) for the
    polishes inside the descents (the winner gets a final polish to 1e-12), a descent from the best
    row's ``mirror`` image, then ``kicks`` restarts from the best row with ``kick_inserts`` inserts moved.

    Parameters
    ----------
    screen : int, default 4096
        Sobol points screened (a power of two).
    chains : int, default 3
        Descents.
    step_deg : float, default 2
        Relocation grid, degrees.
    polish_per_sweep : int, default 3
        SLSQP polishes per relocation sweep.
    max_sweeps : int, default 40
        Most sweeps per descent.
    maxiter : int, default 60
        SLSQP iterations of each polish inside the descents.
    ftol : float, default 1e-9
        SLSQP tolerance, relative to the even row's energy.
    mirror : bool, default True
        A descent from the best row's mirror image.
    kicks : int, default 4
        Restarts from the best row.
    kick_inserts : int, default 2
        Inserts moved at each restart.
    symmetric : int, default 0
        Points of each symmetric family screened beside the Sobol set
        (:func:`bitlab.patterns.symmetric.symmetric_rows`; 0: none).
    symmetric_chains : int, default 0
        Of the descents, how many start from the best distinct symmetric rows (the others from the best
        distinct rows of both screens).
    """

    screen: int = 4096
    chains: int = 3
    step_deg: float = 2.0
    polish_per_sweep: int = 3
    max_sweeps: int = 40
    maxiter: int = 60
    ftol: float = 1e-9
    mirror: bool = True
    kicks: int = 4
    kick_inserts: int = 2
    symmetric: int = 0
    symmetric_chains: int = 0


#: budgets by name; rows of at most ``SMALL_ROW`` inserts use the ``"<name>-small"`` entry: their
#: descents are cheap (N * 180 relocations) and their landscape has many narrow basins in few
#: dimensions, so they get a larger screen and more descents for the same time
SMALL_ROW = 8
BUDGETS = {"normal": GlobalBudget(),
           "normal-small": GlobalBudget(screen=16384, chains=12, kicks=8),
           "quick-small": GlobalBudget(screen=4096, chains=4, step_deg=3.0, polish_per_sweep=3, max_sweeps=15,
                                       maxiter=60, kicks=2),
           # budget="auto" of a small row (the default search there): normal-small with the symmetric screen of
           # the long budget, which finds the rows a Sobol screen misses (torsional 6 inserts at 110 rpm on the
           # thesis model: 54.6 % for seeds 0-2, against 54.0, 48.7 and 54.6 % without it)
           "auto-small": GlobalBudget(screen=16384, chains=12, kicks=8, symmetric=4096, symmetric_chains=4),
           "long-small": GlobalBudget(screen=65536, chains=32, polish_per_sweep=6, max_sweeps=60, kicks=24,
                                      maxiter=100, symmetric=4096, symmetric_chains=6),
           "quick": GlobalBudget(screen=1024, chains=2, step_deg=3.0, polish_per_sweep=3, max_sweeps=15, maxiter=100,
                                 kicks=2),
           "long": GlobalBudget(screen=16384, chains=8, step_deg=2.0, polish_per_sweep=6, max_sweeps=60, kicks=16,
                                maxiter=100, symmetric=4096, symmetric_chains=6)}


class SearchTracker:
    """Evaluates an objective in batches and records the best value against the evaluation count.

    ``history`` is a list of (evaluations, best objective so far) pairs, as in
    :class:`bitlab.patterns.search.RowOptimum`; ``finals`` the final objective of every descent of
    :func:`global_search` (J), the winner's replaced by the returned row's.

    Parameters
    ----------
    obj : RowObjective
        The objective, evaluated in batches.
    callback : callable, optional
        ``callback(evaluations, best)`` after every recorded batch, as for
        :class:`bitlab.patterns.objective.Tracker`; an exception it raises stops the search.
    """

    def __init__(self, obj, callback=None):
        self.obj = obj
        self.best = np.inf
        self.best_x = None
        self.history = []
        self.finals = []
        self.callback = callback

    def note(self, rows, values):
        """Record the batch ``rows`` with their objective ``values`` (keeps the best).

        Parameters
        ----------
        rows : array_like, shape (B, N)
            Rows evaluated (degrees).
        values : array_like, shape (B,)
            Their objective values.
        """
        k = int(np.argmin(values))
        if values[k] < self.best:
            self.best = float(values[k])
            self.best_x = np.atleast_2d(rows)[k].copy()
        self.history.append((self.obj.evaluations, self.best))
        if self.callback is not None:
            self.callback(self.obj.evaluations, self.best)

    def __call__(self, rows) -> np.ndarray:
        """The objective of ``rows`` (B, N), degrees, evaluated in batches and recorded."""
        rows = np.atleast_2d(rows)
        out = np.concatenate([self.obj(rows[i:i + _BATCH]) for i in range(0, rows.shape[0], _BATCH)])
        self.note(rows, out)
        return out


def canonical_row(angles_deg) -> np.ndarray:
    """The row turned so that its first insert follows its largest gap (degrees, ascending, first 0).

    Among rotations whose preceding gaps tie within 1e-6 degree, the one whose gap sequence is
    lexicographically largest is taken, so every rotation of a row gives the same result.

    Parameters
    ----------
    angles_deg : array_like
        Insert angles of one row, degrees.
    """
    a = np.sort(np.mod(np.asarray(angles_deg, dtype=float), 360.0))
    gaps = cyclic_gaps_deg(a)                      # gaps[k]: from a[k] to a[k+1]
    before = np.roll(gaps, 1)                      # before[k]: gap ending at a[k]
    cands = np.flatnonzero(before >= before.max() - 1e-6)
    if cands.size > 1:
        seqs = [tuple(np.round(np.roll(gaps, -k), 6)) for k in cands]
        k0 = int(cands[max(range(len(cands)), key=lambda i: seqs[i])])
    else:
        k0 = int(cands[0])
    out = np.mod(np.roll(a, -k0) - a[k0], 360.0)
    out[0] = 0.0
    out[1:] = np.where(out[1:] == 0.0, 360.0, out[1:])   # guard round-off at the wrap
    return np.sort(out) if np.any(np.diff(out) < 0) else out


def same_row(a, b, tol_deg: float = 1e-3) -> bool:
    """Whether rows ``a`` and ``b`` are the same up to a rotation, every gap within ``tol_deg``.

    Parameters
    ----------
    a, b : array (N,)
        Rows, degrees.
    tol_deg : float
        Largest allowed gap difference, degrees.
    """
    ga, gb = cyclic_gaps_deg(np.sort(np.mod(a, 360.0))), cyclic_gaps_deg(np.sort(np.mod(b, 360.0)))
    if ga.size != gb.size:
        return False
    return any(np.abs(ga - np.roll(gb, k)).max() <= tol_deg for k in range(ga.size))


def polish_row(track: SearchTracker, start_deg, maxiter: int = 200, ftol: float = 1e-12) -> tuple:
    """SLSQP from one feasible row with the exact adjoint gradient; returns (row, objective).

    Variables are the angles of inserts 2..N (degrees), the gap constraints linear, the objective
    scaled by the even row's energy (so its values are O(1)). A result that violates a gap by
    round-off is mapped back through the unit cube.

    Parameters
    ----------
    track : SearchTracker
        Holds the objective and the best rows.
    start_deg : array (N,)
        The feasible start, degrees.
    maxiter : int
        SLSQP iterations.
    ftol : float
        SLSQP tolerance on the objective scaled by the even row's.
    """
    obj = track.obj
    row = slsqp_row(obj, start_deg, track.note, maxiter, ftol)
    if not obj.feasible(row[None, :], tol=1e-9)[0]:
        row = obj.angles_from_unit(obj.unit_from_angles(row[None, :]))[0]
    value = float(obj(row[None, :], count=False)[0])
    track.note(row[None, :], np.array([value]))
    return row, value


def relocation_moves(row_deg, min_gap_deg: float, step_deg: float = 1.0) -> np.ndarray:
    """Every row obtained by taking one insert out and putting it on a ``step_deg`` grid point
    that keeps all gaps >= ``min_gap_deg``; rows sorted, first at 0 (shape (M, N)).

    Parameters
    ----------
    row_deg : array (N,)
        The row, degrees.
    min_gap_deg : float
        Minimum gap, degrees.
    step_deg : float
        Grid step of the new positions, degrees.
    """
    x = np.sort(np.asarray(row_deg, dtype=float))
    n = x.size
    grid = np.arange(0.0, 360.0, check_positive("step_deg", step_deg))
    out = []
    for j in range(n):
        rest = np.delete(x, j)
        d = np.abs((grid[:, None] - rest[None, :] + 180.0) % 360.0 - 180.0).min(axis=1)
        ok = grid[d >= min_gap_deg - 1e-9]
        if ok.size:
            rows = np.sort(np.concatenate([np.repeat(rest[None, :], ok.size, 0), ok[:, None]], axis=1), axis=1)
            out.append(np.mod(rows - rows[:, :1], 360.0))
    return np.concatenate(out) if out else np.empty((0, n))


def _distinct(rows, values, k: int, min_dist_deg: float) -> list:
    """Indices of the k lowest values whose rows differ by more than ``min_dist_deg`` somewhere."""
    picked = []
    for i in np.lexsort((np.arange(len(values)), values)):
        if all(np.abs(rows[i] - rows[j]).max() > min_dist_deg for j in picked):
            picked.append(int(i))
        if len(picked) == k:
            break
    return picked


def _better(v_new: float, v_old: float, scale: float) -> bool:
    return v_new < v_old - _REL_TIE * scale


def descend(track: SearchTracker, start_deg, budget: GlobalBudget) -> tuple:
    """Variable-neighbourhood descent from one row: SLSQP polish, then single-insert relocation
    sweeps until none gives a lower polished row. Returns (row, objective, sweeps).

    Parameters
    ----------
    track : SearchTracker
        Holds the objective and the best rows.
    start_deg : array (N,)
        The feasible start, degrees.
    budget : GlobalBudget
        Sweeps, polishes per sweep, step and SLSQP settings.
    """
    obj = track.obj
    x, fx = polish_row(track, start_deg, budget.maxiter, budget.ftol)
    sweeps = 0
    for sweeps in range(1, budget.max_sweeps + 1):
        cand = relocation_moves(x, obj.gap, budget.step_deg)
        v = track(cand)
        best = (fx, x)
        for i in _distinct(cand, v, budget.polish_per_sweep, 2.0 * budget.step_deg):
            y, fy = polish_row(track, cand[i], budget.maxiter, budget.ftol)
            if _better(fy, best[0], obj.even_value):
                best = (fy, y)
        if not _better(best[0], fx, obj.even_value):
            break
        fx, x = best
    return x, fx, sweeps


def _kick(row, gap: float, k: int, rng) -> np.ndarray:
    """Move ``k`` randomly chosen inserts to random positions that keep every gap >= ``gap``."""
    x = np.sort(np.asarray(row, dtype=float))
    for j in rng.choice(x.size, size=min(k, x.size), replace=False):
        rest = np.delete(x, np.flatnonzero(x == x[j])[:1])
        grid = rng.uniform(0.0, 360.0, 256)
        d = np.abs((grid[:, None] - rest[None, :] + 180.0) % 360.0 - 180.0).min(axis=1)
        ok = grid[d >= gap]
        x = np.sort(np.append(rest, ok[0] if ok.size else x[j]))
    return np.mod(x - x[0], 360.0)


def _key(value: float, row, scale: float):
    """Deterministic ordering: objective rounded to a relative 1e-9, then the canonical gap sequence."""
    c = canonical_row(row)
    return (round(value / scale / _REL_TIE), tuple(np.round(cyclic_gaps_deg(c), 6)))


def _fresh_descent(obj, start, budget: GlobalBudget) -> tuple:
    """:func:`descend` from ``start`` on a fresh tracker: (row, objective, the
    :class:`bitlab.patterns.restarts.Restart` of what the tracker recorded); ``obj.evaluations`` is left as it
    was, for :func:`bitlab.patterns.restarts.merge` to advance."""
    before = obj.evaluations
    sub = SearchTracker(obj)
    x, fx, _ = descend(sub, start, budget)
    spent, obj.evaluations = obj.evaluations - before, before
    return x, fx, Restart(float(sub.best), sub.best_x, spent, [(e - before, b) for e, b in sub.history])


_WORKER = {}


def _init_worker(obj, budget) -> None:
    _WORKER["obj"], _WORKER["budget"] = obj, budget


def _descent_in_worker(start) -> tuple:
    return _fresh_descent(_WORKER["obj"], start, _WORKER["budget"])


def _descents(track: SearchTracker, pool, starts, budget: GlobalBudget):
    """The (row, objective) of a descent from every start, in order, each merged into ``track`` just before it
    is yielded, so a consumer that stops early leaves the later ones unmerged, as if never run; in ``pool``'s
    processes when it is not None."""
    if pool is None:
        for start in starts:
            yield descend(track, start, budget)[:2]
        return
    for f in [pool.schedule(_descent_in_worker, args=(start,)) for start in starts]:
        x, fx, record = f.result()
        merge(track, record)
        yield x, fx


def _kicks(track: SearchTracker, pool, workers: int, x, fx, winner: int, budget: GlobalBudget, rng) -> tuple:
    """The ``budget.kicks`` kicked descents from the best row (``winner``: its index in ``track.finals``);
    returns the best (row, objective, winner). In ``pool``, ``workers`` kicks at a time from the same row; the
    kicks after one that finds a lower row are discarded and run again from it (module docstring)."""
    obj, scale, done = track.obj, track.obj.even_value, 0
    while done < budget.kicks:
        states, starts = [], []
        for _ in range(1 if pool is None else min(workers, budget.kicks - done)):
            states.append(rng.bit_generator.state)
            starts.append(_kick(x, obj.gap, budget.kick_inserts, rng))
        for i, (y, fy) in enumerate(_descents(track, pool, starts, budget)):
            track.finals.append(fy)
            done += 1
            if _key(fy, y, scale) < _key(fx, x, scale):
                fx, x, winner = fy, y, len(track.finals) - 1
                if i + 1 < len(states):             # the later kicks started from the old row: run them again
                    rng.bit_generator.state = states[i + 1]
                    break
    return x, fx, winner


def global_search(obj, seed: int = 0, budget: GlobalBudget | str = "normal", track: SearchTracker | None = None,
                  workers: int = 1):
    """Global minimum of ``obj`` (a :class:`bitlab.patterns.objective.RowObjective`) by screened VND.

    Parameters
    ----------
    obj : RowObjective
        RowObjective (its ``evaluations`` counter is advanced)
    seed : int, default 0
        Scrambles the Sobol screening set (integer >= 0)
    budget : GlobalBudget or str, default "normal"
        A :class:`GlobalBudget` or one of ``"quick"``, ``"normal"``, ``"long"``, ``"auto"`` (for rows of at most
        ``SMALL_ROW`` inserts the ``"-small"`` variant of that name; ``"auto"`` is ``"normal"`` for larger rows)
    track : SearchTracker, optional
        Optional :class:`SearchTracker` to record the history in
    workers : int, default 1
        Processes for the descents and kicks (1: in this process); the result is the serial search's to the
        last bit (module docstring).

    Returns
    -------
    tuple
        (row, value, track): the best row in canonical rotation (degrees), its objective (J) and the tracker.
    """
    seed = check_int("seed", seed, lo=0)
    workers = check_int("workers", workers, lo=1, hi=64)
    if isinstance(budget, str):
        if budget not in ("auto", "quick", "normal", "long"):
            raise ValueError(f"budget = {budget!r} is not one of ['auto', 'long', 'normal', 'quick']")
        if obj.n <= SMALL_ROW:
            budget = BUDGETS[budget + "-small"]
        else:
            budget = BUDGETS["normal" if budget == "auto" else budget]
    track = track or SearchTracker(obj)
    n, scale = obj.n, obj.even_value
    if obj.slack <= 1e-12:
        row = even_row(n)
        return row, float(track(row[None, :])[0]), track
    m = int(2 ** np.ceil(np.log2(max(budget.screen, 2))))
    from scipy.stats import qmc    # here, not at import: scipy.stats costs 0.5 s of every kernel's `import bitlab`
    u = qmc.Sobol(n - 1, scramble=True, seed=seed).random(m)
    rows = obj.angles_from_unit(u)
    values = track(rows)
    starts = []
    if budget.symmetric:
        sym = symmetric_rows(n, obj.gap, budget.symmetric, seed)
        sym_values = track(sym) if len(sym) else np.empty(0)
        starts = [sym[i] for i in _distinct(sym, sym_values, budget.symmetric_chains, 5.0)]
        rows, values = np.concatenate([rows, sym]), np.concatenate([values, sym_values])
    for i in _distinct(rows, values, budget.chains, 5.0):
        # a symmetric row may be among the best of both screens: descend from it once
        if not (budget.symmetric and any(same_row(rows[i], s) for s in starts)):
            starts.append(rows[i])
    pool_cm = process_pool(workers, _init_worker, (obj, budget)) if workers > 1 else nullcontext()
    with pool_cm as pool:
        results = [(fx, x) for x, fx in _descents(track, pool, starts, budget)]
        if budget.mirror:
            fx, x = min(results, key=lambda r: _key(r[0], r[1], scale))
            mirror = np.sort(np.mod(-x, 360.0))
            mirror = np.mod(mirror - mirror[0], 360.0)
            y, fy, _ = descend(track, mirror, budget)
            results.append((fy, y))
        first = len(track.finals)
        track.finals.extend(r[0] for r in results)
        winner = first + min(range(len(results)), key=lambda i: _key(results[i][0], results[i][1], scale))
        fx, x = results[winner - first]
        x, fx, winner = _kicks(track, pool, workers, x, fx, winner, budget, np.random.default_rng(seed))
    y, fy = polish_row(track, x, 200, 1e-12)
    if _key(fy, y, scale) < _key(fx, x, scale):
        fx, x = fy, y
    row = canonical_row(x)
    value = float(obj(row[None, :], count=False)[0])
    track.finals[winner] = value                   # the winning descent ends on the returned row
    return row, value, track
