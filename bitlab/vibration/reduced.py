"""Reduced evaluation of the pulse-train energy for mesh-converged models (issue 15).

The exact closed form (:mod:`bitlab.vibration.pulse`) costs about 2N (3m)^2 complex products per row
for m modes: right for the 30-mode thesis model, 1000x too much for a 512-element string.
Under a finite contact pulse most of those modes carry almost nothing:

* a mode far above the pulse's corner frequency Omega = pi / d responds quasi-statically,
  q_i ~ phi_i f(t) / omega_i^2; its energy is f^2 phi_i^2 / (2 omega_i^2);
* what is left, the ringing that the pulse's kinks start, has an amplitude
  ~ phi_i Omega^2 / omega_i^3 (the half-sine spectrum falls as (Omega / omega)^2).

The reduced model keeps the lowest ``m`` modes exactly and adds the omitted modes'
quasi-static energy through the residual flexibility at the bit,
G_r = (K^-1)_bit,bit - sum_{kept} phi_i^2 / omega_i^2 (a *static correction*; the energy
stays an exact closed form, see ``residual_flexibility`` in :class:`bitlab.vibration.pulse.PulseEnergy`).

Tolerance (checked, per speed and insert count). ``tolerance`` is the relative error of
the RMS energy. Because the omitted energy falls steeply with the cut-off (about m^-4 in
the tests), the error of the model with m modes is estimated by its difference to the
model with 2m modes, on a probe set of rows (the even row and six seeded random rows).
``m`` starts at the modes below 8 Omega (at least 16) and doubles until that difference is
below ``tolerance / 10`` (the model with 2m modes, or the exact model once 2m reaches every
mode, is then the *reference*); a bisection then takes the smallest m whose difference to
the reference is below ``tolerance / 3``, so the estimated error is below
tolerance / 3 + tolerance / 10. The check is cached per (cone period, insert count). Near a resonance of the pulse's corner frequency
Omega with a lightly damped mode the closed form itself carries a rounding floor (its
homogeneous and particular parts cancel; about 1e-7 relative for the even row of 20
overlapping pulses on the first axial mode): when the doubling reaches the full model,
the floor is measured (the same model with its modes summed in reverse order) and
differences below twice that floor count as converged, as long as the floor stays below
tolerance / 6. It is a check, not a proof: the tests compare the
reduced value against the full exact one on random rows of every motion.
A point impulse (``pulse_s = 0``) has no valid reduction (every mode carries energy); the
optimisers then use the exact :class:`bitlab.vibration.energy.PeriodicEnergy`.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s, even_row, validate_row, validate_rows
from .pulse import PulseEnergy, check_pulse_s
from ..defaults import DEFAULT_DAMPING_RATIO
from ..checks import check_int, check_real

__all__ = ["ReducedPulseEnergy", "check_tolerance", "check_pulse_and_tolerance", "DEFAULT_TOLERANCE", "SMALL_MODEL_MODES"]

#: Default relative error of the RMS energy for the reduced evaluation.
DEFAULT_TOLERANCE = 1e-6
#: Models with at most this many modes are always evaluated exactly (reduction would not pay).
SMALL_MODEL_MODES = 48


def check_tolerance(tolerance) -> float:
    """A relative RMS error in the open interval (0, 0.1)."""
    return check_real("tolerance", tolerance, lo=0.0, hi=0.1, lo_open=True, hi_open=True)


def check_pulse_and_tolerance(pulse_s, tolerance, rpm: float, cone_to_bit_ratio: float) -> float:
    """Validate ``pulse_s`` (at most one cone revolution at ``rpm``) and ``tolerance`` (or None); returns pulse_s.

    Parameters
    ----------
    pulse_s : float
        Contact-pulse duration (s), >= 0.
    tolerance : float or None
        Relative tolerance of the reduced model.
    rpm : float
        Bit speed (rpm = rev/min).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution.
    """
    d = check_pulse_s(pulse_s)
    if tolerance is not None:
        check_tolerance(tolerance)
    if d > 0.0:
        check_pulse_s(d, cone_period_s(rpm, cone_to_bit_ratio))
    return d


class ReducedPulseEnergy:
    """Truncated modal basis plus static correction, with a checked tolerance.

    Parameters
    ----------
    modal : ModalModel
        :class:`bitlab.fe.modal.ModalModel` with all modes
    damping : float or DampingModel, default 0.01
        Modal damping ratio or a damping model
    pulse_s : float, default 1e-3
        Contact duration (s), > 0
    tolerance : float, default 1e-6
        Relative error of the RMS energy, in (0, 0.1), default 1e-6
    impulse : float, default 1
        Area of each pulse (N s, or N m s in torsion)
    probe_rows : int, default 6
        Random rows per check (default 6), seeded
    """

    def __init__(self, modal, damping=DEFAULT_DAMPING_RATIO, pulse_s: float = 1e-3, tolerance: float = DEFAULT_TOLERANCE,
                 impulse: float = 1.0, probe_rows: int = 6):
        d = check_pulse_s(pulse_s)
        if d == 0.0:
            raise ValueError("pulse_s = 0 (point impulse) has no valid modal reduction; allowed here: pulse_s > 0")
        self.modal = modal
        self.damping = damping
        self.pulse_s = d
        self.tolerance = check_tolerance(tolerance)
        self.impulse = impulse
        self.probe_rows = check_int("probe_rows", probe_rows, lo=1, hi=100)
        self.n = modal.n_modes
        phi = modal.shapes[modal.bit_dof]
        e = np.zeros(modal.K.shape[0])
        e[modal.bit_dof] = 1.0
        g_full = float(np.linalg.solve(modal.K, e)[modal.bit_dof])
        self._g_kept = np.concatenate([[0.0], np.cumsum(phi**2 / modal.omega**2)])
        self._g_full = g_full
        self._models = {}
        self._choice = {}
        self.noise = {}      # (period, N) -> rounding floor measured on the probes, when it was needed
        self.checks = {}     # (period, N) -> list of (m, reference m, max relative difference on the probes)

    def model(self, m: int) -> PulseEnergy:
        """The reduced :class:`PulseEnergy` with the lowest ``m`` modes (``m = n``: the exact model)."""
        m = check_int("m", m, lo=1, hi=self.n)
        if m not in self._models:
            if m == self.n:
                self._models[m] = PulseEnergy(self.modal, self.damping, self.pulse_s, self.impulse)
            else:
                gr = max(self._g_full - self._g_kept[m], 0.0)
                self._models[m] = PulseEnergy(self.modal.truncated(m), self.damping, self.pulse_s, self.impulse,
                                              residual_flexibility=gr)
        return self._models[m]

    def modes_kept(self, rpm: float, n_inserts: int, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> int:
        """The mode count the tolerance check chooses at ``rpm`` for rows of ``n_inserts``.

        Parameters
        ----------
        rpm : float
            Bit speed (rpm = rev/min).
        n_inserts : int
            Inserts per row, >= 1.
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        period = cone_period_s(rpm, cone_to_bit_ratio)
        return self._modes_for(period, check_int("n_inserts", n_inserts, lo=1))

    def _modes_for(self, period: float, n_inserts: int) -> int:
        key = (round(period, 15), n_inserts)
        if key in self._choice:
            return self._choice[key]
        check_pulse_s(self.pulse_s, period)
        if self.n <= SMALL_MODEL_MODES:
            self._choice[key] = self.n
            return self.n
        rng = np.random.default_rng(20240515 + n_inserts)
        probes = np.concatenate([even_row(n_inserts)[None, :],
                                 np.sort(rng.uniform(0.0, 360.0, (self.probe_rows, n_inserts)), axis=1)])
        rpm, log, values = 60.0 / period, [], {}
        m = int(max(16, np.searchsorted(self.modal.omega, 8.0 * np.pi / self.pulse_s)))

        def rms(k):
            if k not in values:
                values[k] = self.model(k).rms_batch(probes, rpm, 1.0, validate=False)
            return values[k]

        def diff(k, ref):
            return float(np.max(np.abs(rms(k) / rms(ref) - 1.0)))

        def noise(k):
            return self._rounding_floor(k, probes, rpm, rms(k))

        # 1. a reference: double m until the m -> 2m change is below tolerance / 10
        floor = 0.0
        while True:
            if 2 * m >= self.n:
                ref = self.n
                break
            err = diff(m, 2 * m)
            log.append((m, 2 * m, err))
            if err <= self.tolerance / 10.0:
                ref = 2 * m
                break
            if err < self.tolerance / 2.0:   # is the change above the rounding floor?
                floor = noise(2 * m)
                self.noise[key] = floor
                if err <= 2.0 * floor and floor < self.tolerance / 6.0:
                    ref = 2 * m
                    break
            m *= 2
        # 2. the smallest m (bisection) within tolerance / 3 of the reference
        lo, hi = max(1, m // 2), ref
        if ref < self.n or hi > SMALL_MODEL_MODES:
            while hi - lo > max(2, hi // 16):
                mid = (lo + hi) // 2
                e = diff(mid, ref)
                log.append((mid, ref, e))
                if e <= max(self.tolerance / 3.0, 2.0 * floor) and e < self.tolerance / 2.0:
                    hi = mid
                else:
                    lo = mid
        m = hi
        self._choice[key] = m
        self.checks[key] = log
        return m

    def _rounding_floor(self, k: int, probes, rpm: float, values) -> float:
        """Rounding floor of the closed form with k modes: the same model with its modes summed in reverse order."""
        mod = self.model(k).modal
        rev = dataclasses.replace(mod, omega=mod.omega[::-1], shapes=mod.shapes[:, ::-1])
        other = PulseEnergy(rev, self.damping, self.pulse_s, self.impulse,
                            residual_flexibility=self.model(k).residual_flexibility)
        return float(np.max(np.abs(other.rms_batch(probes, rpm, 1.0, validate=False) / values - 1.0)))

    # ------------------------------------------------------------------ the PeriodicEnergy interface
    def rms_batch(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                  *, validate: bool = True) -> np.ndarray:
        """Steady RMS energy (J) of rows (B, N) at ``rpm``, within the tolerance (as :meth:`PeriodicEnergy.rms_batch`).

        Parameters
        ----------
        patterns_deg : array_like, shape (B, N)
            Rows (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        validate : bool, default True
            Check the rows (False: only sort them).
        """
        period = cone_period_s(rpm, cone_to_bit_ratio)
        check_pulse_s(self.pulse_s, period)
        p = validate_rows(patterns_deg, 0.0) if validate else np.sort(np.atleast_2d(np.asarray(patterns_deg, float)), axis=1)
        m = self._modes_for(period, p.shape[1])
        return self.model(m).rms_batch(p, rpm, cone_to_bit_ratio, validate=False)

    def rms_and_gradient(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        """RMS energy (B,) J and its exact gradient (B, N) J per degree of the reduced model.

        Parameters
        ----------
        patterns_deg : array_like, shape (B, N)
            Rows (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        p = np.atleast_2d(np.asarray(patterns_deg, dtype=float))
        m = self._modes_for(cone_period_s(rpm, cone_to_bit_ratio), p.shape[1])
        return self.model(m).rms_and_gradient(p, rpm, cone_to_bit_ratio)

    def rms(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady RMS energy (J) of one row at ``rpm``.

        Parameters
        ----------
        angles_deg : array_like
            One row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        a = validate_row(angles_deg, 0.0)
        return float(self.rms_batch(a[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def mean(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady mean energy (J) of one row at ``rpm``.

        Parameters
        ----------
        angles_deg : array_like
            One row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        a = validate_row(angles_deg, 0.0)
        m = self._modes_for(cone_period_s(rpm, cone_to_bit_ratio), a.size)
        return self.model(m).mean(a, rpm, cone_to_bit_ratio)
