"""Composite objectives of the insert-pattern search (thesis section 11.1.2, future work).

A composite objective is a weighted sum of even-row-normalised energies,
sum_t w_t * mean_s E_t(angles + delta_s) / E_t(even row), over terms t (a motion at a speed with a
damping ratio) and angle perturbations delta_s (manufacturing tolerance). It is dimensionless: the even
row scores sum(w_t) without perturbations. It shares the feasible set of :class:`GapConstrainedRows`
with :class:`bitlab.patterns.objective.RowObjective` by composition of energy models, not by inheriting
the single-motion objective.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..checks import check_int, check_positive, check_seed
from ..records import Record
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG
from ..vibration.energy import energy_model
from ..vibration.reduction import reduction_pct
from ..vibration.excitation import even_row
from .local import polish_from
from .objective import GapConstrainedRows, RowResult, Tracker

__all__ = ["CompositeObjective", "CompositeOptimum", "Term", "optimise_composite"]


@dataclass(frozen=True)
class Term(Record):
    """One part of a composite objective: the RMS energy of ``motion`` at ``rpm`` with ``weight``.

    Attributes
    ----------
    motion : {"lateral", "axial", "torsional"}
        The motion whose energy the term holds.
    rpm : float
        Bit speed, rev/min.
    weight : float
        Weight of the even-row-normalised energy (dimensionless, default 1).
    damping_ratio : float
        Modal damping ratio (default 0.01).
    """

    motion: str
    rpm: float
    weight: float = 1.0
    damping_ratio: float = DEFAULT_DAMPING_RATIO


class CompositeObjective(GapConstrainedRows):
    """Sum of weighted, even-row-normalised energies, each averaged over angle perturbations (dimensionless).

    Parameters
    ----------
    drillstring : :class:`bitlab.Drillstring`
        The string.
    n_inserts : int
        Inserts in the row.
    terms : sequence of :class:`Term`
        The weighted terms of the objective.
    perturbations : array (S, N) or None
        Added to the row's angles (degrees; column 0 must be zero); None means none.
    min_gap_deg, cone_to_bit_ratio : float
        As for :class:`bitlab.patterns.objective.RowObjective`.
    """

    def __init__(self, drillstring, n_inserts: int, terms, perturbations=None, min_gap_deg: float = DEFAULT_MIN_GAP_DEG,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        self.drillstring = string = drillstring
        self.terms = list(terms)
        if not self.terms:
            raise ValueError("terms = [] is empty; allowed: at least one Term")
        n = check_int("n_inserts", n_inserts, lo=2)
        self.delta = np.zeros((1, n)) if perturbations is None else np.atleast_2d(np.asarray(perturbations, float))
        if self.delta.shape[1] != n or np.any(self.delta[:, 0] != 0):
            raise ValueError(f"perturbations must have shape (S, {n}) with a zero first column")
        self.models = [energy_model(string, t.motion, t.damping_ratio) for t in self.terms]
        self.ratio = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
        self.norm = [float(m.rms_batch(even_row(n)[None, :], t.rpm, self.ratio, validate=False)[0])
                     for m, t in zip(self.models, self.terms)]
        super().__init__(n, min_gap_deg)
        self.even_value = float(self(even_row(self.n)[None, :], count=False)[0])

    def _perturbed(self, angles):
        a = np.atleast_2d(np.asarray(angles, dtype=float))
        B, N = a.shape
        return a, (a[:, None, :] + self.delta[None, :, :]).reshape(B * self.delta.shape[0], N)

    def value_and_gradient(self, angles):
        """Objective (B,) and its exact gradient w.r.t. every angle (B, N), per degree.

        Parameters
        ----------
        angles : numpy.ndarray
            Rows of insert angles, degrees, shape (B, N) or (N,).
        """
        a, rows = self._perturbed(angles)
        B, N = a.shape
        S = self.delta.shape[0]
        self.evaluations += B * S * len(self.terms)
        val = np.zeros(B)
        grad = np.zeros_like(a)
        for m, t, e0 in zip(self.models, self.terms, self.norm):
            v, g = m.rms_and_gradient(rows, t.rpm, self.ratio)
            val += t.weight / e0 * v.reshape(B, S).mean(axis=1)
            grad += t.weight / e0 * g.reshape(B, S, N).mean(axis=1)
        return val, grad

    def __call__(self, angles, count: bool = True):
        """Objective (B,) of rows ``angles`` (B, N), degrees."""
        a, rows = self._perturbed(angles)
        B = a.shape[0]
        S = self.delta.shape[0]
        if count:
            self.evaluations += B * S * len(self.terms)
        val = np.zeros(B)
        for m, t, e0 in zip(self.models, self.terms, self.norm):
            v = m.rms_batch(rows, t.rpm, self.ratio, validate=False)
            val += t.weight / e0 * v.reshape(B, S).mean(axis=1)
        return val


@dataclass(frozen=True)
class CompositeOptimum(RowResult, Record):
    """Result of :func:`optimise_composite` (a :class:`bitlab.records.Record`: a table, a figure and a file).

    ``objective`` and ``even_objective`` are dimensionless (the even row scores sum of weights without
    perturbations); ``reduction_pct`` = 100 (1 - objective / even_objective); ``terms`` are :class:`Term`
    records; ``history`` holds (evaluations, best objective so far) pairs and is not written by ``to_dict``.

    Parameters
    ----------
    angles_deg : numpy.ndarray
        The optimum row, degrees.
    objective : float
        Its composite objective (-).
    even_objective : float
        The even row's (-).
    reduction_pct : float
        100 (1 - objective / even_objective), %.
    terms : tuple of Term
        The weighted terms of the objective.
    n_inserts : int
        Inserts in the row.
    seed : int
        Optimiser seed.
    min_gap_deg : float
        Smallest gap, degrees.
    cone_to_bit_ratio : float
        Cone speed / bit speed.
    evaluations : int
        Objective evaluations.
    history : list
        (evaluations, best objective so far) pairs (not written by ``to_dict``).
    """

    angles_deg: np.ndarray
    objective: float
    even_objective: float
    reduction_pct: float
    terms: tuple
    n_inserts: int
    seed: int
    min_gap_deg: float
    cone_to_bit_ratio: float
    evaluations: int
    history: list = field(default_factory=list, repr=False, compare=False, metadata={"record": False})

    def row_title(self) -> str:
        """The row's inserts, terms and reduction of the composite objective (the plot's title)."""
        return f"{self.n_inserts} inserts, {len(self.terms)} terms: {self.reduction_pct:.1f} % below the even row"

    @classmethod
    def from_dict(cls, data: dict) -> "CompositeOptimum":
        """Rebuild from :meth:`to_dict`'s dict, the terms as :class:`Term` records.

        Parameters
        ----------
        data : dict
            Keys as :meth:`to_dict` writes them.

        Returns
        -------
        CompositeOptimum
        """
        out = super().from_dict(data)
        terms = tuple(t if isinstance(t, Term) else Term.from_dict(t) for t in out.terms)
        object.__setattr__(out, "terms", terms)
        return out


def optimise_composite(obj: CompositeObjective, starts=(), random_starts: int = 8, seed: int = 0,
                       maxiter: int = 200) -> CompositeOptimum:
    """SLSQP with the exact gradient from the given starts, the even row (perturbed) and random feasible rows.

    Parameters
    ----------
    obj : CompositeObjective
        The objective.
    starts : sequence of arrays (N,)
        Rows to polish first, degrees.
    random_starts : int
        Seeded random feasible starts added.
    seed : int
        Seed of the random starts and of the even row's perturbation.
    maxiter : int
        SLSQP iterations per start.
    """
    rng = np.random.default_rng(check_seed("seed", seed))
    track = Tracker(obj)
    n = obj.n
    pool = [np.asarray(s, dtype=float) for s in starts]
    pool.append(obj.repair(even_row(n) + np.r_[0.0, rng.normal(0, 0.05, n - 1)]))
    pool += list(obj.random_feasible(rng, random_starts))
    for s in pool:
        s = s if obj.feasible(s[None, :])[0] else obj.repair(np.sort(s))
        polish_from(track, s, maxiter=maxiter)
    even_value = float(obj(even_row(n)[None, :], count=False)[0])
    return CompositeOptimum(track.best_x, track.best, even_value, reduction_pct(track.best, even_value),
                            tuple(obj.terms), n, seed, obj.gap, obj.ratio, obj.evaluations, track.history)
