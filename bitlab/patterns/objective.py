"""The objective of the insert-pattern search (thesis sections 5.2-5.4, 6.3).

Design variables: the angles of one row's N inserts with the first at 0 degrees (the energy does not
change when the whole row turns). Constraint (section 5.4): every cyclic gap between neighbours >=
``min_gap_deg`` (9 degrees). Objective: the steady-state RMS of total energy
(:mod:`bitlab.vibration.energy`), or for a list of speeds the mean of the RMS values at those speeds
(section 6.3).

:class:`GapConstrainedRows` holds the feasible set and its sorted-uniform parametrisation, which every
objective of :mod:`bitlab.patterns` shares; :class:`RowObjective` adds the energy; :class:`Tracker`
records the best value against the evaluation count for any of them.
"""
from __future__ import annotations


import numpy as np

from ..checks import check_choice, check_int
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..vibration.energy import damping_key, energy_model, excitation_of
from ..vibration.robust import RobustEnergy, Scatter
from ..vibration.excitation import (check_cone_to_bit_ratio, check_drillstring, check_min_gap,
                                   cyclic_gaps_deg, even_row)
from ..vibration.excitation import check_rpms as check_speeds
from ..vibration.reduced import DEFAULT_TOLERANCE, check_tolerance

__all__ = ["GapConstrainedRows", "RowObjective", "RowResult", "Tracker", "check_rpms"]


class RowResult:
    """The table and figure of a result whose answer is a row of inserts (``angles_deg``, degrees): mixed into
    :class:`bitlab.patterns.search.RowOptimum` and :class:`bitlab.patterns.composite.CompositeOptimum`, which
    give :meth:`row_title`."""

    def row_title(self) -> str:
        """What the row is (the figure's title)."""
        raise NotImplementedError

    def to_pandas(self):
        """The row's inserts: ``insert`` (1-based), ``angle_deg`` and ``gap_deg`` (to the next insert, the last
        one's across 360 degrees); the scalars of ``to_dict`` in ``DataFrame.attrs``.

        Returns
        -------
        pandas.DataFrame
            One row per insert.
        """
        import pandas as pd
        a = np.asarray(self.angles_deg, dtype=float)
        frame = pd.DataFrame({"insert": np.arange(1, a.size + 1), "angle_deg": a,
                              "gap_deg": np.diff(np.r_[a, a[0] + 360.0])})
        frame.attrs.update({k: v for k, v in self.to_dict().items() if not isinstance(v, (list, dict))})
        return frame

    def plot(self, ax=None):
        """The row on polar axes, titled with :meth:`row_title`.

        Parameters
        ----------
        ax : matplotlib.projections.polar.PolarAxes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        from ..plotting import polar_row
        from ..records import plot_axes
        ax = plot_axes(ax, "polar")
        polar_row(ax, self.angles_deg)
        ax.set_title(self.row_title())
        return ax


def check_rpms(rpm):
    """One speed or a non-empty list of speeds (rpm), each in (0, MAX_RPM]; returns a tuple of floats
    (:func:`bitlab.vibration.excitation.check_rpms`).

    Parameters
    ----------
    rpm : float or sequence of float
        Bit speed or speeds, rpm.
    """
    return check_speeds(rpm)


class GapConstrainedRows:
    """The feasible rows of ``n_inserts`` angles (degrees, first 0, ascending) whose cyclic gaps are all
    >= ``min_gap_deg`` (section 5.4), and the sorted-uniform map of the unit cube onto them.

    Parameters
    ----------
    n_inserts : int
        Inserts in the row, >= 2, with ``n_inserts * min_gap_deg <= 360``.
    min_gap_deg : float
        Minimum cyclic gap between neighbouring inserts (degrees), >= 0.
    """

    def __init__(self, n_inserts: int, min_gap_deg: float = DEFAULT_MIN_GAP_DEG):
        self.n = check_int("n_inserts", n_inserts, lo=2)
        self.gap = check_min_gap(min_gap_deg, self.n, count_name="n_inserts")
        if self.n * self.gap > 360.0 + 1e-9:
            raise ValueError(f"n_inserts * min_gap_deg = {self.n} * {self.gap:g} = {self.n * self.gap:g} degrees "
                             "exceeds 360; allowed: n_inserts * min_gap_deg <= 360")
        self.slack = 360.0 - self.n * self.gap
        self.evaluations = 0

    def angles_from_unit(self, u: np.ndarray) -> np.ndarray:
        """Feasible rows (B, N) from points of the unit cube (B, N-1) (sorted-uniform map).

        Parameters
        ----------
        u : numpy.ndarray
            Points of the unit cube, shape (B, N-1).
        """
        u = np.sort(np.clip(np.atleast_2d(u), 0.0, 1.0), axis=1)
        k = np.arange(1, self.n)
        return np.concatenate([np.zeros((u.shape[0], 1)), k * self.gap + self.slack * u], axis=1)

    def unit_from_angles(self, angles: np.ndarray) -> np.ndarray:
        """Points of the unit cube (B, N-1) of feasible rows (B, N), degrees: the inverse of :meth:`angles_from_unit`.

        Parameters
        ----------
        angles : numpy.ndarray
            Feasible rows, degrees, shape (B, N).
        """
        a = np.atleast_2d(angles)[:, 1:]
        k = np.arange(1, self.n)
        return (a - k * self.gap) / self.slack if self.slack > 0 else np.zeros_like(a)

    def random_feasible(self, rng, count: int) -> np.ndarray:
        """Rows drawn uniformly from the feasible set (uniform spacings of the slack).

        Parameters
        ----------
        rng : numpy.random.Generator
            Random generator.
        count : int
            Rows drawn.
        """
        return self.angles_from_unit(rng.random((count, self.n - 1)))

    def feasible(self, angles: np.ndarray, tol: float = 1e-7) -> np.ndarray:
        """Which rows (B, N) are feasible: first angle 0, ascending, below 360 degrees, every cyclic gap >= the minimum gap - ``tol`` (degrees).

        Parameters
        ----------
        angles : numpy.ndarray, shape (B, N) or (N,)
            Rows (degrees).
        tol : float, default 1e-7
            Tolerance on the minimum gap (degrees).
        """
        a = np.atleast_2d(angles)
        ok_range = (a[:, 0] == 0.0) & np.all(np.diff(a, axis=1) > 0, axis=1) & (a[:, -1] < 360.0)
        return ok_range & np.all(cyclic_gaps_deg(a) >= self.gap - tol, axis=1)

    def repair(self, angles: np.ndarray) -> np.ndarray:
        """Nearest-in-spirit feasible row: map to the unit cube and back (clips slight violations).

        Parameters
        ----------
        angles : numpy.ndarray
            Rows, degrees, shape (B, N), feasible or slightly off.
        """
        u = self.unit_from_angles(np.asarray(angles, dtype=float)[None, :])
        return self.angles_from_unit(u)[0]


class RowObjective(GapConstrainedRows):
    """Mean over ``rpms`` of the steady-state RMS energy (J) of a row, with evaluation counting.

    Parameters
    ----------
    drillstring : :class:`bitlab.Drillstring`
        The string.
    motion : {"lateral", "axial", "torsional"}
        The motion whose energy is minimised (attribute ``motion``).
    n_inserts : int
        Inserts in the row.
    rpms : float or sequence of float
        Bit speed(s), rpm; the objective is the mean RMS over them (section 6.3).
    damping : float or damping model
        Modal damping ratio (default 0.01) or a model of :mod:`bitlab.vibration.damping`.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, eq. 4-1).
    min_gap_deg : float
        Minimum cyclic gap (degrees, default 9).
    pulse_s : float, sequence of float or "arc"
        Contact duration of each insert's pulse (s); 0 (default) = the thesis's point impulse; "arc" = the
        contact arc's duration at each speed (a cross-speed objective gets one duration per speed).
    tolerance : float or None
        Relative RMS error allowed to the reduced evaluation under a pulse (default 1e-6; None: exact).
    excitation : Excitation, optional
        The whole excitation at once (:class:`bitlab.Excitation`), in place of pulse_s, impulse, pulse_shape, part.
    impulse, pulse_shape, part
        As for :class:`bitlab.Excitation` (impulse per strike, N s; "half-sine" or "loading"; "total" or "vibration").
    robust : Scatter, optional
        Minimise the expected RMS energy under this insert-to-insert scatter (:mod:`bitlab.vibration.robust`).
    """

    def __init__(self, drillstring, motion: str, n_inserts: int, rpms, damping=DEFAULT_DAMPING_RATIO,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, min_gap_deg: float = DEFAULT_MIN_GAP_DEG,
                 pulse_s=0.0, tolerance=DEFAULT_TOLERANCE, *, excitation=None, impulse=1.0,
                 pulse_shape="half-sine", part="total", robust=None):
        string = check_drillstring(drillstring, "drillstring")
        motion = self.motion = check_choice("motion", motion, MOTIONS)
        super().__init__(n_inserts, min_gap_deg)
        self.rpms = check_rpms(rpms)
        self.ratio = check_cone_to_bit_ratio(cone_to_bit_ratio)
        self.damping = damping_key(damping)
        self.excitation = excitation_of(excitation, impulse=impulse, pulse_s=pulse_s, pulse_shape=pulse_shape,
                                        part=part)
        self.tolerance = None if tolerance is None or self.excitation.point_impulse else check_tolerance(tolerance)
        if robust is not None and not isinstance(robust, Scatter):
            raise TypeError(f"robust = {robust!r} is not a bitlab.vibration.robust.Scatter; allowed: None or a Scatter")
        self.robust = None if robust is None or robust.none else robust
        for r in self.rpms:                       # no pulse longer than a cone revolution, before any work
            self.excitation.at_speed(r, self.n, self.ratio)

        def engine(exc):
            return energy_model(string, motion, self.damping, excitation=exc, tolerance=self.tolerance)
        self.model = engine(self.excitation) if self.robust is None else \
            RobustEnergy(engine, self.excitation, self.robust, self.n)
        self.even_value = float(self(even_row(self.n)[None, :], count=False)[0])

    @property
    def pulse_s(self):
        """The excitation's contact duration (s, one per insert, or "arc")."""
        return self.excitation.pulse_s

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
        """Objective (B,) and its exact gradient w.r.t. every angle (B, N), J per degree.

        Parameters
        ----------
        angles : numpy.ndarray
            Rows of insert angles, degrees, shape (B, N) or (N,).
        """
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
        """Steady-state RMS of total energy (J) of one row (degrees) at one bit speed (rpm), uncounted.

        Parameters
        ----------
        angles : array_like
            One row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        """
        return float(self.model.rms_batch(np.atleast_2d(angles), rpm, self.ratio, validate=False)[0])


class Tracker:
    """Wraps an objective to record the best value against the evaluation count.

    ``callback(evaluations, best)``, if given, is called after every recorded evaluation (or batch) with
    the running count and the best objective so far; an exception it raises stops the search and
    propagates to the caller (cooperative cancel, used by :mod:`bitlab.explore`).

    Parameters
    ----------
    obj : GapConstrainedRows
        The objective.
    callback : callable, optional
        ``callback(evaluations, best)`` after every recorded evaluation; an exception it raises stops the search.
    """

    def __init__(self, obj: GapConstrainedRows, callback=None):
        if callback is not None and not callable(callback):
            raise TypeError(f"callback = {callback!r} is not callable; allowed: None or callback(evaluations, best)")
        self.obj = obj
        self.best = np.inf
        self.best_x = None
        self.history = []
        self.callback = callback

    def record(self) -> None:
        """Append (evaluations, best so far) to the history and tell the callback."""
        self.history.append((self.obj.evaluations, self.best))
        if self.callback is not None:
            self.callback(self.obj.evaluations, self.best)

    def __call__(self, angles):
        v = self.obj(angles)
        k = int(np.argmin(v))
        if v[k] < self.best:
            self.best = float(v[k])
            self.best_x = np.atleast_2d(angles)[k].copy()
        self.record()
        return v

