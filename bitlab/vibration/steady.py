"""The one steady-state energy engine: :class:`SteadyEnergy` (modal model, damping, :class:`Excitation`).

This is the thesis's objective (sections 5.3 and 5.5), extended: the RMS over one cone revolution of the
energy E(t) = KE + PE (eqs. 3-20..3-22) of the steady-state response to the periodic load a cone row
delivers at the bit (section 4.5). Whatever the excitation (point impulses, half-sine or loading pulses,
one impulse and duration for all inserts or one per insert, total or vibration part), the method is the same
and exact up to rounding, without time stepping:

1. **Events.** Every strike (a point impulse) and every start and end of a pulse piece
   (:mod:`bitlab.vibration.pulse_shape`) is an event. At an event the homogeneous phasor of each mode jumps
   so that displacement and velocity stay continuous: by phi I / (2 j omega_d) for an impulse I, and by the
   negative of the particular solution that a piece switching on brings in (the positive of the one a piece
   switching off takes out). For ``part="vibration"`` a constant force -F (F the mean force) acts at all
   times, so the response is the motion about the static deflection.
2. **Periodic steady state** of the phasors: :mod:`bitlab.vibration.phasors` (the recursion and its adjoint).
3. **Energy between events**: :class:`bitlab.vibration.segments.SegmentForms`, closed-form integrals of E and
   E^2 over each segment, the force of the active pieces grouped by frequency into slots. For
   ``part="vibration"``, on segments whose coefficients cancel (the motion a small difference of terms of the
   static deflection's size), the slow terms' square is a Gauss-Legendre sum of their pointwise values.
4. **Gradient** with respect to every insert angle: the adjoint of 2 and the derivatives of 3 (about two
   evaluations' cost whatever the number of inserts).

The events and their evaluation are :class:`bitlab.vibration.train.EventTrain`. Strategies inside the engine: the exact evaluation over every mode, and for large models under a pulse
the reduced evaluation (the lowest modes plus a static correction, with a checked tolerance:
:mod:`bitlab.vibration.reduced`). The tests compare every excitation against an independent Fourier-series
evaluation (:mod:`bitlab.vibration.fourier_reference`) and a state-space time integration.
"""
from __future__ import annotations

import copy
import warnings

import numpy as np

from ..checks import check_instance, check_int
from ..defaults import DEFAULT_DAMPING_RATIO
from .curves import BuildUp, EnergyCurve
from .damping import as_damping
from .excitation import (DEFAULT_CONE_TO_BIT_RATIO, check_cone_to_bit_ratio, check_rpm, validate_row,
                         validate_rows)
from .reduced import SMALL_MODEL_MODES, check_tolerance, choose_mode_count
from .strikes import POINT_IMPULSE, Excitation, Strikes
from .train import EventTrain

__all__ = ["SteadyEnergy", "rms_from_square_integral"]


def rms_from_square_integral(square_integral, period_s: float) -> np.ndarray:
    """The RMS energy (J) from the integral of E(t)^2 over one period: sqrt(integral / T).

    E(t)^2 >= 0, so a negative integral can only be the closed form's rounding, where cancellation has eaten
    its digits (the energy engine integrates such segments by quadrature, so none is known to remain). It is
    not clipped in silence: a ``RuntimeWarning`` names how many rows and how far below zero, and those rows
    get 0 J (never a NaN).

    Parameters
    ----------
    square_integral : array_like
        Integral of E^2 over one period per row, J^2 s.
    period_s : float
        The period T, s.

    Returns
    -------
    numpy.ndarray
        RMS energy per row, J.

    Examples
    --------
    >>> float(rms_from_square_integral(4.0, 1.0)[()])
    2.0
    """
    square = np.asarray(square_integral, dtype=float)
    below = square < 0.0
    if below.any():
        warnings.warn(f"the mean square of the energy came out negative in {int(below.sum())} of {below.size} "
                      f"row(s), down to {square.min() / period_s:.3g} J^2: the closed form's rounding; their RMS "
                      "is reported as 0 J", RuntimeWarning, stacklevel=3)
    return np.sqrt(np.where(below, 0.0, square) / period_s)


class SteadyEnergy:
    """Steady-state energy of one drillstring motion under a cone row's excitation (module docstring).

    Parameters
    ----------
    modal : :class:`bitlab.fe.modal.ModalModel`
        The modes of the motion (every mode is used unless the reduced evaluation applies).
    damping : float or damping model, default 0.01
        Modal damping ratio in [1e-6, 0.999] or a model of :mod:`bitlab.vibration.damping`.
    excitation : Excitation, default the thesis's unit point impulses
        What the inserts deliver (:class:`bitlab.vibration.strikes.Excitation`).
    tolerance : float or None, default None
        Relative RMS error allowed to the reduced evaluation of large models under a pulse, in (0, 0.1);
        None: exact. Point impulses and models of up to 48 modes are always exact.
    dof : int, optional
        The loaded DOF (default: the bit).
    """

    def __init__(self, modal, damping=DEFAULT_DAMPING_RATIO, excitation: Excitation = POINT_IMPULSE,
                 tolerance=None, dof: int | None = None):
        self.modal = modal
        self.damping = as_damping(damping)
        self.excitation = check_instance("excitation", excitation, Excitation, "a bitlab.Excitation")
        self.tolerance = None if tolerance is None else check_tolerance(tolerance)
        if dof is None and modal.bit_dof is None:
            raise ValueError(f"dof = None (the bit) is constrained in this {modal.mode} model (a stabiliser or support at "
                             "the bit fixes it, so the bit's impulses cannot load it); allowed: dof = a free DOF index, "
                             "or a drillstring without a support at the bit")
        self.dof = modal.bit_dof if dof is None else check_int("dof", dof, lo=0, hi=modal.K.shape[0] - 1)
        w = self.omega = modal.omega
        zeta = self.zeta = self.damping.ratios(w)
        self.sigma = zeta * w
        self.omega_d = w * np.sqrt(1.0 - zeta**2)
        self.lam = -self.sigma + 1j * self.omega_d
        self.phi = modal.shapes[self.dof]
        self.n = len(w)
        e = np.zeros(modal.K.shape[0])
        e[self.dof] = 1.0
        #: (K^-1) at the loaded DOF (m/N): the static flexibility of the full model
        self.flexibility = float(np.linalg.solve(modal.K, e)[self.dof])
        self._trains = {}
        self._choice = {}
        self._speeds = {}
        self._forced_modes = None
        self.checks = {}    # (period, N, strikes) -> the reduced evaluation's log of (m, reference m, difference)
        self.noise = {}     # (period, N, strikes) -> rounding floor measured when it was needed

    # ------------------------------------------------------------------ strategies
    def _train(self, strikes: Strikes, m: int | None = None) -> EventTrain:
        m = self.n if m is None else m
        key = (strikes.durations_s, strikes.shape, strikes.part, m)
        if key not in self._trains:
            if len(self._trains) > 64:
                self._trains.clear()
            self._trains[key] = EventTrain(self, strikes, m)
        return self._trains[key]

    def modes_kept(self, rpm: float, n_inserts: int, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> int:
        """The mode count the evaluation uses at ``rpm`` for rows of ``n_inserts`` (all modes when exact).

        Parameters
        ----------
        rpm : float
            Bit speed (rpm = rev/min).
        n_inserts : int
            Inserts per row, >= 1.
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        n = check_int("n_inserts", n_inserts, lo=1)
        return self._modes(self.excitation.at_speed(rpm, n, cone_to_bit_ratio), n)

    def with_modes(self, m: int) -> "SteadyEnergy":
        """The same engine evaluated on the lowest ``m`` modes with the static correction of the others.

        Parameters
        ----------
        m : int
            Modes kept, in [1, n_modes].
        """
        new = copy.copy(self)
        new._forced_modes = check_int("m", m, lo=1, hi=self.n)
        new._trains, new._choice, new._speeds = {}, {}, {}
        return new

    def _modes(self, strikes: Strikes, n_inserts: int) -> int:
        if self._forced_modes is not None:
            return self._forced_modes
        if self.tolerance is None or not any(strikes.durations_s) or self.n <= SMALL_MODEL_MODES:
            return self.n
        key = (round(strikes.period_s, 15), n_inserts, strikes)
        if key not in self._choice:
            self._choice[key] = choose_mode_count(self, strikes, n_inserts, key)
        return self._choice[key]

    def probe_rms(self, strikes: Strikes, m: int, rows: np.ndarray, reverse: bool = False) -> np.ndarray:
        """RMS (J) of sorted ``rows`` on the lowest ``m`` modes (``reverse``: modes summed in reverse order).

        Parameters
        ----------
        strikes : Strikes
            The resolved excitation.
        m : int
            Modes kept.
        rows : numpy.ndarray, shape (B, N)
            Sorted rows (degrees).
        reverse : bool, default False
            Sum the modes in reverse order (a measure of the rounding floor).
        """
        tr = self._train(strikes, m)
        if reverse:
            tr = EventTrain(_Reversed(self, m), strikes, m)
        imp, dix = self._per_insert(strikes, tr, rows.shape, None)
        return rms_from_square_integral(tr.energy_integral(rows, imp, dix, strikes.period_s), strikes.period_s)

    # ------------------------------------------------------------------ rows and per-insert values
    def _rows(self, patterns_deg, validate: bool):
        raw = np.atleast_2d(np.asarray(patterns_deg, dtype=float))
        order = np.argsort(raw, axis=1, kind="stable")
        p = validate_rows(patterns_deg, 0.0) if validate else np.take_along_axis(raw, order, axis=1)
        return p, order

    @staticmethod
    def _per_insert(strikes: Strikes, tr: EventTrain, shape, order):
        B, N = shape
        imp = np.broadcast_to(np.asarray(strikes.impulses, dtype=float), (B, N))
        dix = np.broadcast_to(np.array([tr.dur_index[d] for d in strikes.durations_s]), (B, N))
        if order is not None and not strikes.uniform:
            imp = np.take_along_axis(imp, order, axis=1)
            dix = np.take_along_axis(dix, order, axis=1)
        return imp, dix

    def _strikes(self, rpm, n_inserts, cone_to_bit_ratio) -> Strikes:
        """The excitation at ``rpm`` for rows of ``n_inserts`` (cached per speed, count and ratio)."""
        key = (check_rpm(rpm), n_inserts, check_cone_to_bit_ratio(cone_to_bit_ratio))
        if key not in self._speeds:
            if len(self._speeds) > 256:
                self._speeds.clear()
            self._speeds[key] = self.excitation.at_speed(rpm, n_inserts, cone_to_bit_ratio)
        return self._speeds[key]

    def _setup(self, patterns_deg, rpm, cone_to_bit_ratio, validate, with_order=False):
        p, order = self._rows(patterns_deg, validate)
        strikes = self._strikes(rpm, p.shape[1], cone_to_bit_ratio)
        tr = self._train(strikes, self._modes(strikes, p.shape[1]))
        imp, dix = self._per_insert(strikes, tr, p.shape, order)
        return (p, strikes, tr, imp, dix, order) if with_order else (p, strikes, tr, imp, dix)

    @staticmethod
    def _by_blocks(method, tr, p, imp, dix, period):
        """``method(rows, impulses, durations, period)`` of the train over blocks of rows, the results joined
        along the rows (one array, or a tuple of arrays)."""
        rows = max(1, tr.block // (p.shape[1] * (1 if tr.point else 2 * tr.pieces_per_pulse)))
        parts = [method(p[i:i + rows], imp[i:i + rows], dix[i:i + rows], period) for i in range(0, p.shape[0], rows)]
        if isinstance(parts[0], tuple):
            return tuple(np.concatenate(x) for x in zip(*parts))
        return np.concatenate(parts)

    # ------------------------------------------------------------------ public evaluation
    def rms_batch(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                  *, validate: bool = True) -> np.ndarray:
        """Steady-state RMS of the energy (J) for each row of ``patterns_deg`` (shape (B, N)).

        Parameters
        ----------
        patterns_deg : array_like, shape (B, N)
            Rows of insert angles (degrees); per-insert values follow each row's order.
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        validate : bool, default True
            Check the rows (False: only sort them).
        """
        p, strikes, tr, imp, dix = self._setup(patterns_deg, rpm, cone_to_bit_ratio, validate)
        out = self._by_blocks(tr.energy_integral, tr, p, imp, dix, strikes.period_s)
        return rms_from_square_integral(out, strikes.period_s)

    def mean_batch(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                   *, validate: bool = True) -> np.ndarray:
        """Steady-state mean energy over a revolution (J), per row.

        Parameters
        ----------
        patterns_deg : array_like, shape (B, N)
            Rows of insert angles (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        validate : bool, default True
            Check the rows (False: only sort them).
        """
        p, strikes, tr, imp, dix = self._setup(patterns_deg, rpm, cone_to_bit_ratio, validate)
        return self._by_blocks(tr.mean_energy, tr, p, imp, dix, strikes.period_s)

    def rms(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady-state RMS of the energy for one row (J).

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        a = np.asarray(angles_deg, dtype=float)
        validate_row(a, 0.0)
        return float(self.rms_batch(a[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def mean(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady-state mean energy for one row (J).

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        a = np.asarray(angles_deg, dtype=float)
        validate_row(a, 0.0)
        return float(self.mean_batch(a[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def rms_and_gradient(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        """Steady RMS (B,) and its exact gradient with respect to every angle (B, N), J per degree.

        The rows are not checked (the optimisers' rows are valid); the gradient follows each row's order.

        Parameters
        ----------
        patterns_deg : array_like, shape (B, N)
            Rows of insert angles (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        p, strikes, tr, imp, dix, order = self._setup(patterns_deg, rpm, cone_to_bit_ratio, False, with_order=True)
        T = strikes.period_s
        J, dJ = self._by_blocks(tr.integral_and_gradient, tr, p, imp, dix, T)
        rms = rms_from_square_integral(J, T)
        grad = np.empty_like(dJ)
        np.put_along_axis(grad, order, dJ * (T / 360.0) / (2.0 * T * np.where(rms > 0, rms, 1.0))[:, None], axis=1)
        return rms, grad

    def static_energy(self, rpm: float, n_inserts: int, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Strain energy of the static deflection under the mean force, 1/2 F^2 (K^-1)_bb (J).

        F = sum of the impulses / T is the mean force of the row at ``rpm``; ``part="vibration"`` counts the
        energy of the motion about this deflection.

        Parameters
        ----------
        rpm : float
            Bit speed (rpm = rev/min).
        n_inserts : int
            Inserts in the row.
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        s = self.excitation.at_speed(rpm, n_inserts, cone_to_bit_ratio)
        return 0.5 * s.mean_force_n**2 * self.flexibility

    # ------------------------------------------------------------------ time histories
    def _one(self, angles_deg, rpm, cone_to_bit_ratio):
        a = np.asarray(angles_deg, dtype=float)
        validate_row(a, 0.0)
        p, strikes, tr, imp, dix = self._setup(a[None, :], rpm, cone_to_bit_ratio, True)
        ev, z, _, _ = tr.steady(p, imp, dix, strikes.period_s)
        t0 = p[0, 0] / 360.0 * strikes.period_s
        times = t0 + np.concatenate([[0.0], np.cumsum(ev["tau"][0])[:-1]])
        return strikes, tr, ev, z[0], times

    def steady_state(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> dict:
        """The periodic steady state of one row: event times (s), phasors just after each event and their jumps.

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.

        Returns
        -------
        dict
            ``times_s`` (M,), ``phasors`` (M, m) and ``jumps`` (M, m) (complex), ``lam`` (m,) the modal exponents.
        """
        strikes, tr, ev, z, times = self._one(angles_deg, rpm, cone_to_bit_ratio)
        jumps = np.broadcast_to(ev["jumps"], (1,) + z.shape)[0]
        return {"times_s": times, "phasors": z, "jumps": np.array(jumps), "lam": tr.lam}

    def steady_curve(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                     samples: int = 2000) -> EnergyCurve:
        """E(t) over one steady-state revolution, from the first event, sampled exactly.

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        samples : int, default 2000
            Samples over the revolution, >= 2.
        """
        check_int("samples", samples, lo=2)
        strikes, tr, ev, z, times = self._one(angles_deg, rpm, cone_to_bit_ratio)
        T = strikes.period_s
        t = np.linspace(0.0, T, samples, endpoint=False)
        rel = times - times[0]
        k = np.searchsorted(rel, t, side="right") - 1
        e = tr.energy_at(z[k], ev["S"][0][k], t - rel[k])
        return EnergyCurve(t, e, T)

    def build_up(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                 revolutions: int = 200) -> BuildUp:
        """Per-revolution RMS and mean of E from rest (the curves of figures 5-4..5-9).

        The row starts striking at its first event with the string at rest; pulses that in the steady state
        carry over from the previous revolution are absent in the first. Revolution r spans [r T, (r+1) T)
        from the first event. From the second revolution on the forcing equals the steady state's, so the
        difference of the phasors decays freely and every revolution is closed-form.

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        revolutions : int, default 200
            Cone revolutions from rest.
        """
        r_count = check_int("revolutions", revolutions, lo=1, hi=100000)
        strikes, tr, ev, z_ss, times = self._one(angles_deg, rpm, cone_to_bit_ratio)
        T = strikes.period_s
        tau, S, jumps = ev["tau"][0], ev["S"][0].copy(), np.broadcast_to(ev["jumps"], (1,) + ev["S"].shape[1:2]
                                                                          + (tr.m,))[0].copy()
        S0 = S.copy()
        if not tr.point:          # first revolution: no piece that started before the first event
            P = ev["P"]
            pos = np.empty(2 * P, dtype=int)
            pos[ev["perm"][0]] = np.arange(2 * P)
            carried = pos[P:] > pos[:P]                       # start after end: carried over
            mask = np.arange(2 * P)[:, None] < pos[None, :P]  # segments before the piece's end
            onehot = (ev["slot"][0][:, None] == np.arange(tr.C)[None, :]).astype(float)
            S0 -= (np.where(mask & carried[None, :], ev["phase"][0], 0.0)) @ onehot
            jumps[pos[:P][carried]] = 0.0
        w = np.exp(tr.lam * tau[:, None])
        z0 = np.empty_like(z_ss)
        prev = np.zeros(tr.m, dtype=complex)
        for k in range(len(tau)):
            z0[k] = prev + jumps[k]
            prev = z0[k] * w[k]
        delta = prev - (z_ss[0] - np.broadcast_to(ev["jumps"], (1,) + z_ss.shape)[0, 0])
        rel = times - times[0]
        r = np.arange(1, r_count)[:, None, None]
        z = np.concatenate([z0[None], z_ss[None] + delta * np.exp(tr.lam * ((r - 1) * T + rel[None, :, None]))])
        Sr = np.concatenate([S0[None], np.broadcast_to(S[None], (r_count - 1,) + S.shape)])
        R, M = z.shape[:2]
        val, *_ = tr.square_integrals(z.reshape(-1, tr.m), Sr.reshape(R * M, tr.C), np.tile(tau, R))
        i1 = tr.integrals(z.reshape(-1, tr.m), Sr.reshape(R * M, tr.C), np.tile(tau, R))
        rms = rms_from_square_integral(val.reshape(R, M).sum(axis=1), T)
        mean = i1.reshape(R, M).sum(axis=1) / T
        steady = float(self.rms_batch(np.asarray(angles_deg, float)[None, :], rpm, cone_to_bit_ratio)[0])
        return BuildUp((np.arange(r_count) + 1) * T, rms, mean, steady, T)


class _Reversed:
    """The engine's modal data with the lowest ``m`` modes in reverse order (a rounding-floor probe)."""

    def __init__(self, engine: SteadyEnergy, m: int):
        idx = np.arange(m)[::-1]
        self.omega, self.sigma, self.omega_d, self.phi = (x[:m][::-1] for x in (engine.omega, engine.sigma,
                                                                                  engine.omega_d, engine.phi))
        self.n = engine.n
        self.flexibility = engine.flexibility
        del idx
