"""Energy of a row whose inserts are not identical: the expected RMS energy under insert-to-insert scatter.

A real row's strikes differ (wear, rock, manufacturing): insert k's contact duration is d (1 + delta_k),
its impulse I (1 + epsilon_k) and its strike angle theta_k + eta_k, with delta, epsilon ~ N(0, s_d^2),
N(0, s_I^2) and eta ~ N(0, s_theta^2) (degrees), independent between inserts and fixed over revolutions (so
each draw is again an exact periodic steady state, :class:`bitlab.vibration.steady.SteadyEnergy`).
:class:`Scatter` is the level; :class:`RobustEnergy` draws ``samples`` seeded deviations once (common random
numbers: every row sees the same draws, so differences between rows are not Monte Carlo noise) and reports,
per row, the mean RMS energy over the draws (the expected value), its Monte Carlo standard error
(standard deviation / sqrt(samples)) and the 90th percentile. Deviations are cut at 3 standard deviations
(a duration or impulse stays positive).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_int, check_real, check_seed
from .excitation import DEFAULT_CONE_TO_BIT_RATIO
from .strikes import Excitation

__all__ = ["Scatter", "RobustEnergy"]


@dataclass(frozen=True)
class Scatter:
    """Insert-to-insert scatter of a row (module docstring).

    Parameters
    ----------
    duration : float, default 0
        Relative standard deviation of the contact durations, in [0, 0.3] (0.05 = 5 %).
    impulse : float, default 0
        Relative standard deviation of the impulses, in [0, 0.3].
    angle_deg : float, default 0
        Standard deviation of the strike angles (degrees), in [0, 3].
    samples : int, default 32
        Seeded draws, in [2, 4096].
    seed : int, default 0
        Seed of the draws.
    """

    duration: float = 0.0
    impulse: float = 0.0
    angle_deg: float = 0.0
    samples: int = 32
    seed: int = 0

    def __post_init__(self):
        check_real("duration", self.duration, lo=0.0, hi=0.3)
        check_real("impulse", self.impulse, lo=0.0, hi=0.3)
        check_real("angle_deg", self.angle_deg, lo=0.0, hi=3.0)
        check_int("samples", self.samples, lo=2, hi=4096)
        check_seed("seed", self.seed)

    @property
    def none(self) -> bool:
        """True when every level is 0 (the nominal row)."""
        return self.duration == 0.0 and self.impulse == 0.0 and self.angle_deg == 0.0

    @classmethod
    def uniform_level(cls, level: float, samples: int = 32, seed: int = 0) -> "Scatter":
        """Durations and impulses both with relative spread ``level`` (angles exact).

        Parameters
        ----------
        level : float
            Relative standard deviation, in [0, 0.3].
        samples : int, default 32
            Seeded draws.
        seed : int, default 0
            Seed of the draws.
        """
        return cls(duration=level, impulse=level, samples=samples, seed=seed)

    def draws(self, n_inserts: int):
        """The deviations (delta, epsilon, eta_deg), each (samples, n_inserts), cut at 3 standard deviations.

        Parameters
        ----------
        n_inserts : int
            Inserts in the row.
        """
        n = check_int("n_inserts", n_inserts, lo=1)
        rng = np.random.default_rng([self.seed, n])
        z = np.clip(rng.standard_normal((3, self.samples, n)), -3.0, 3.0)
        return self.duration * z[0], self.impulse * z[1], self.angle_deg * z[2]


class RobustEnergy:
    """Expected RMS energy of rows under a :class:`Scatter` (module docstring).

    Parameters
    ----------
    make_engine : callable
        ``make_engine(excitation)`` returns the :class:`bitlab.vibration.steady.SteadyEnergy` of an excitation
        (for example ``lambda e: energy_model(string, motion, damping, excitation=e, tolerance=tol)``).
    excitation : Excitation
        The nominal excitation (per-insert values are not allowed: the scatter makes them).
    scatter : Scatter
        The level and the draws.
    n_inserts : int
        Inserts per row.
    keep_engines : int, default 8
        Engines (one per draw and speed) kept between calls; more are rebuilt when needed (each holds its
        segment forms, hundreds of MB for a large model with per-insert durations).
    """

    def __init__(self, make_engine, excitation: Excitation, scatter: Scatter, n_inserts: int, keep_engines: int = 8):
        if excitation.n_inserts() is not None:
            raise ValueError("a robust energy takes a nominal excitation (one impulse and one duration for every "
                             "insert); the scatter draws the per-insert values")
        self.scatter = scatter
        self.n = check_int("n_inserts", n_inserts, lo=1)
        self.excitation = excitation
        self.delta, self.eps, self.eta = scatter.draws(self.n)
        self._make = make_engine
        self._engines = {}
        self.keep = check_int("keep_engines", keep_engines, lo=0)

    def _engine(self, k: int, rpm: float, ratio: float):
        """The engine of draw k (its durations depend on the speed when ``pulse_s="arc"``)."""
        exc = self.excitation
        arc = isinstance(exc.pulse_s, str)
        key = (k, rpm if arc else None, ratio if arc else None)
        if key not in self._engines:
            d = np.asarray(exc.durations_at(rpm, self.n, ratio)) * (1.0 + self.delta[k])
            changes = {"impulse": tuple((float(exc.impulse) * (1.0 + self.eps[k])).tolist())}
            if not exc.point_impulse:
                changes["pulse_s"] = tuple(d.tolist())
            engine = self._make(exc.replace(**changes))
            if self.keep == 0:
                return engine
            if len(self._engines) >= self.keep:                 # drop the oldest
                del self._engines[next(iter(self._engines))]
            self._engines[key] = engine
        return self._engines[key]

    def _rows(self, rows, k):
        return np.mod(rows + self.eta[k][None, :], 360.0)

    def samples_batch(self, rows, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> np.ndarray:
        """RMS energy (J) of every row under every draw, shape (samples, B).

        Parameters
        ----------
        rows : numpy.ndarray, shape (B, N)
            Rows (degrees); per-insert deviations follow each row's order.
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        p = np.atleast_2d(np.asarray(rows, dtype=float))
        return np.stack([self._engine(k, rpm, cone_to_bit_ratio).rms_batch(self._rows(p, k), rpm, cone_to_bit_ratio,
                                                                            validate=False)
                         for k in range(self.scatter.samples)])

    def summary(self, rows, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> dict:
        """Per row: ``mean`` (the expected RMS energy, J), ``standard_error`` (J) and ``p90`` (J).

        Parameters
        ----------
        rows : numpy.ndarray, shape (B, N)
            Rows (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        s = self.samples_batch(rows, rpm, cone_to_bit_ratio)
        return {"mean": s.mean(axis=0), "standard_error": s.std(axis=0, ddof=1) / np.sqrt(s.shape[0]),
                "p90": np.percentile(s, 90.0, axis=0)}

    def rms_batch(self, rows, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                  *, validate: bool = False) -> np.ndarray:
        """The expected RMS energy (J) of each row (the mean over the draws).

        Parameters
        ----------
        rows : numpy.ndarray, shape (B, N)
            Rows (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        validate : bool, default False
            Unused (the rows of the optimisers are valid); kept for the engines' call signature.
        """
        return self.samples_batch(rows, rpm, cone_to_bit_ratio).mean(axis=0)

    def rms_and_gradient(self, rows, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        """The expected RMS energy (B,) and its gradient with respect to every nominal angle (B, N), J per degree.

        Parameters
        ----------
        rows : numpy.ndarray, shape (B, N)
            Rows (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        p = np.atleast_2d(np.asarray(rows, dtype=float))
        val, grad = np.zeros(p.shape[0]), np.zeros(p.shape)
        for k in range(self.scatter.samples):
            v, g = self._engine(k, rpm, cone_to_bit_ratio).rms_and_gradient(self._rows(p, k), rpm, cone_to_bit_ratio)
            val += v
            grad += g
        return val / self.scatter.samples, grad / self.scatter.samples
