"""Symmetric insert rows: starting points of the long search (``optimise_row(budget="long")``).

The RMS energy of a row does not change when the whole row turns (the first insert is put at 0 for that
reason) or when its inserts are renumbered. A row with *d-fold rotational symmetry*, the same sector of
``N / d`` inserts repeated every ``360 / d`` degrees, is mapped onto itself by turning it through ``360 / d``
degrees; so the gradient of the energy at such a row is itself d-fold symmetric, and the symmetric rows hold
critical points of the energy (the principle of symmetric criticality, Palais 1979). Their excitation has
harmonics of the cone's frequency only at multiples of ``d``, which is how such a row skips the resonant
harmonics. A *mirror* row (a row equal to its mirror image, turned) is a critical point only approximately:
damping breaks the time-reversal symmetry that would make a row and its mirror image equal in energy (about
1 %, :mod:`bitlab.patterns.relocation`), but several of the best rows found for six inserts are mirror rows
to a fraction of a degree (their gap sequences read the same both ways).

Each family has few free angles (``N / d - 1`` for rotation, about ``N / 2`` for a mirror), so a scrambled
Sobol set of a few thousand points covers it far more densely than the same number of points covers all
``N - 1`` angles. :func:`symmetric_rows` returns every family's points as feasible rows (first angle 0,
ascending, every cyclic gap >= the minimum gap) for the search to evaluate in one batch and descend from.

References
----------
R. S. Palais, "The principle of symmetric criticality", Communications in Mathematical Physics 69 (1979) 19-30.
"""
from __future__ import annotations

import numpy as np

from ..checks import check_int
from .objective import GapConstrainedRows

__all__ = ["rows_from_zero", "mirror_rows", "rotational_rows", "symmetric_rows"]


def _unit(dim: int, count: int, seed: int) -> np.ndarray:
    """``count`` points of the unit cube of dimension ``dim`` (a line of points for ``dim = 1``)."""
    if dim == 1:
        return np.linspace(0.0, 1.0, min(count, 1024))[:, None]
    from scipy.stats import qmc    # here, not at import: scipy.stats costs 0.5 s of every kernel's `import bitlab`
    return qmc.Sobol(dim, scramble=True, seed=seed).random(count)


def rows_from_zero(angles_deg) -> np.ndarray:
    """Rows turned so that their smallest angle is 0, each sorted ascending, degrees in [0, 360).

    Parameters
    ----------
    angles_deg : array_like, shape (B, N)
        Rows of insert angles, degrees (any order, any turn).

    Returns
    -------
    numpy.ndarray, shape (B, N)
        The same rows, turned and sorted, degrees.
    """
    a = np.sort(np.mod(np.atleast_2d(np.asarray(angles_deg, dtype=float)), 360.0), axis=1)
    return np.sort(np.mod(a - a[:, :1], 360.0), axis=1)


def rotational_rows(n_inserts: int, folds: int, min_gap_deg: float, count: int, seed: int = 0) -> np.ndarray:
    """Rows with ``folds``-fold rotational symmetry: one sector of ``n_inserts / folds`` inserts whose gaps
    are all >= ``min_gap_deg`` (the sector's last gap included), repeated every ``360 / folds`` degrees.

    Parameters
    ----------
    n_inserts : int
        Inserts in the row, a multiple of ``folds``.
    folds : int
        The symmetry, 2 <= folds <= n_inserts (``n_inserts`` gives the even row alone).
    min_gap_deg : float
        Minimum cyclic gap, degrees.
    count : int
        Points of the sector's free angles (a scrambled Sobol set; a line of at most 1024 for one angle).
    seed : int, default 0
        Scrambles the Sobol set.

    Returns
    -------
    numpy.ndarray, shape (B, n_inserts)
        Feasible rows, degrees, first 0.
    """
    n = check_int("n_inserts", n_inserts, lo=2)
    d = check_int("folds", folds, lo=2, hi=n)
    if n % d:
        raise ValueError(f"folds = {d} does not divide n_inserts = {n}; allowed: a divisor of n_inserts >= 2")
    m = n // d
    if m == 1:
        sector = np.zeros((1, 1))
    else:   # the sector is a row of m inserts on a circle of 360 / d degrees: scale it to 360 and back
        sector = GapConstrainedRows(m, min_gap_deg * d).angles_from_unit(_unit(m - 1, count, seed)) / d
    return np.concatenate([sector + k * 360.0 / d for k in range(d)], axis=1)


def mirror_rows(n_inserts: int, min_gap_deg: float, count: int, seed: int = 0) -> np.ndarray:
    """Rows equal to their mirror image: inserts at +-phi about an axis (and, for an odd row, one on it;
    for an even row either none or two, at 0 and 180 degrees), every cyclic gap >= ``min_gap_deg``.

    Parameters
    ----------
    n_inserts : int
        Inserts in the row, >= 3.
    min_gap_deg : float
        Minimum cyclic gap, degrees.
    count : int
        Points of each family's free angles (a scrambled Sobol set).
    seed : int, default 0
        Scrambles the Sobol sets.

    Returns
    -------
    numpy.ndarray, shape (B, n_inserts)
        Feasible rows turned to 0 (:func:`rows_from_zero`), degrees.
    """
    n = check_int("n_inserts", n_inserts, lo=3)
    g = float(min_gap_deg)
    families = []     # (pairs, angles on the axis, first pair's least angle): the axis is 0-180 degrees
    if n % 2:
        families.append(((n - 1) // 2, (0.0,), g))
    else:
        families.append((n // 2, (), g / 2))
        families.append(((n - 2) // 2, (0.0, 180.0), g))
    out = []
    for pairs, on_axis, first in families:
        last = 180.0 - (g if 180.0 in on_axis else g / 2)       # the last pair's greatest angle
        slack = last - first - (pairs - 1) * g
        if pairs < 1 or slack < 0:
            continue
        phi = first + np.arange(pairs) * g + slack * np.sort(_unit(pairs, count, seed), axis=1)
        axis = np.broadcast_to(np.array(on_axis), (phi.shape[0], len(on_axis)))
        out.append(rows_from_zero(np.concatenate([axis, phi, -phi], axis=1)))
    return np.concatenate(out) if out else np.empty((0, n))


def symmetric_rows(n_inserts: int, min_gap_deg: float, count: int, seed: int = 0) -> np.ndarray:
    """Every rotational family (each divisor ``d`` of ``n_inserts`` with 2 <= d < n_inserts) and the mirror
    families, ``count`` points each, as one batch of feasible rows.

    Parameters
    ----------
    n_inserts : int
        Inserts in the row, >= 2.
    min_gap_deg : float
        Minimum cyclic gap, degrees.
    count : int
        Points of each family (>= 1).
    seed : int, default 0
        Scrambles the Sobol sets.

    Returns
    -------
    numpy.ndarray, shape (B, n_inserts)
        Feasible rows, degrees, first 0 (B = 0 for a row with no such family, e.g. two inserts).

    Examples
    --------
    >>> rows = symmetric_rows(6, 9.0, 64)
    >>> rows.shape[1], bool((rows[:, 0] == 0).all())
    (6, True)
    """
    n = check_int("n_inserts", n_inserts, lo=2)
    count = check_int("count", count, lo=1)
    rows = GapConstrainedRows(n, min_gap_deg)          # checks the gap against the row
    out = [rotational_rows(n, d, rows.gap, count, seed) for d in range(2, n) if n % d == 0]
    if n >= 3:
        out.append(mirror_rows(n, rows.gap, count, seed))
    if not out:
        return np.empty((0, n))
    batch = np.concatenate(out)
    return batch[rows.feasible(batch, tol=1e-9)]
