"""Local search of the insert-pattern optimisation: SLSQP with the exact adjoint gradient (section 5.6).

The gap constraints are linear inequalities (:func:`gap_constraint_matrix`); the gradient is that of
the closed form (:meth:`bitlab.vibration.steady.SteadyEnergy.rms_and_gradient`, an adjoint of the phasor
recursion), checked against central differences (:func:`fd_gradient`) in the tests.
"""
from __future__ import annotations

import numpy as np
import scipy.optimize

from .objective import GapConstrainedRows, RowObjective, Tracker

__all__ = ["distinct_best", "fd_gradient", "gap_constraint_matrix", "polish_from", "slsqp_row"]


def gap_constraint_matrix(n: int):
    """A x >= b for x = angles of inserts 2..N: x1 >= g, x_{k+1} - x_k >= g, 360 - x_{N-1} >= g.

    Parameters
    ----------
    n : int
        Number of inserts N of the row (>= 2).
    """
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

    Parameters
    ----------
    obj : RowObjective
        The objective (J).
    x : numpy.ndarray (N,)
        The row, degrees, first 0.
    h : float
        Central-difference step, degrees.
    """
    m = x.size
    pts = np.repeat(x[None, :], 2 * m, axis=0)
    idx = np.arange(m)
    pts[idx, idx] += h
    pts[m + idx, idx] -= h
    rows = np.concatenate([np.zeros((2 * m, 1)), pts], axis=1)
    v = obj(rows)
    return (v[:m] - v[m:]) / (2 * h)


def slsqp_row(obj: GapConstrainedRows, start_angles, note, maxiter: int = 200, ftol: float = 1e-12) -> np.ndarray:
    """SLSQP from one feasible row with the exact adjoint gradient; the one local solver of the searches.

    Parameters
    ----------
    obj : :class:`bitlab.patterns.objective.GapConstrainedRows` with ``value_and_gradient``
        The objective; variables are the angles of inserts 2..N (degrees), the gap constraints linear
        (:func:`gap_constraint_matrix`), the objective scaled by the even row's value (so it is O(1)).
    start_angles : array (N,)
        The feasible start, degrees, first 0.
    note : callable
        ``note(row (1, N), values (1,))`` is called for every new objective evaluation.
    maxiter : int
        SLSQP iterations.
    ftol : float
        SLSQP's tolerance on the scaled objective.

    Returns
    -------
    numpy.ndarray (N,)
        The row SLSQP ends on, degrees; it may violate a gap by round-off (the caller maps it back).
    """
    n = obj.n
    A = gap_constraint_matrix(n)
    b = np.full(n, obj.gap)
    b[-1] = obj.gap - 360.0
    scale = obj.even_value
    cache = {}

    def evaluate(x):
        key = x.tobytes()
        if key not in cache:
            row = np.concatenate([[0.0], x])[None, :]
            v, g = obj.value_and_gradient(row)
            note(row, v)
            cache.clear()
            cache[key] = (float(v[0]) / scale, g[0, 1:] / scale)
        return cache[key]

    x0 = np.asarray(start_angles, dtype=float)[1:]
    cons = [{"type": "ineq", "fun": lambda x: A @ x - b, "jac": lambda x: A}]
    res = scipy.optimize.minimize(lambda x: evaluate(x)[0], x0, jac=lambda x: evaluate(x)[1], method="SLSQP",
                                  constraints=cons, bounds=[(obj.gap, 360.0 - obj.gap)] * (n - 1),
                                  options={"maxiter": maxiter, "ftol": ftol})
    return np.concatenate([[0.0], res.x])


def polish_from(track: Tracker, start_angles: np.ndarray, maxiter: int = 200):
    """SLSQP (:func:`slsqp_row`) from one feasible start, recording the best row in ``track``.

    Parameters
    ----------
    track : :class:`bitlab.patterns.objective.Tracker`
        Holds the objective and the best row so far.
    start_angles : array (N,)
        The feasible start, degrees.
    maxiter : int
        SLSQP iterations.

    Returns
    -------
    numpy.ndarray (N,)
        The polished feasible row, degrees.
    """
    obj = track.obj

    def note(row, v):
        if v[0] < track.best:
            track.best, track.best_x = float(v[0]), row[0].copy()
        track.record()

    x = slsqp_row(obj, start_angles, note, maxiter)
    if not obj.feasible(x[None, :], tol=1e-9)[0]:
        x = obj.repair(x)
    return x


def distinct_best(rows: np.ndarray, values: np.ndarray, k: int, min_dist_deg: float = 1.0) -> np.ndarray:
    """The ``k`` best rows (lowest ``values``) that differ pairwise by more than ``min_dist_deg`` in some angle.

    Parameters
    ----------
    rows : numpy.ndarray (B, N)
        Candidate rows, degrees.
    values : numpy.ndarray (B,)
        Their objective values (lower is better).
    k : int
        Rows wanted.
    min_dist_deg : float
        Minimum largest-angle difference between two returned rows, degrees.
    """
    order = np.argsort(values)
    picked = []
    for i in order:
        if all(np.abs(rows[i] - rows[j]).max() > min_dist_deg for j in picked):
            picked.append(i)
        if len(picked) == k:
            break
    return rows[picked]


