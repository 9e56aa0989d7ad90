"""Exact periodic vibratory energy under a train of finite half-sine contact pulses.

The thesis loads the bit with a unit *point* impulse per insert (section 4.5). A point
impulse on a continuum carries infinite energy: the energy it puts into the string is
proportional to the sum of the squared bit mode shapes, which grows without bound as the
mesh is refined. A real insert is in contact with the rock for a finite time ``d`` =
``pulse_s``; here each insert delivers the half-sine force

    f(t) = c sin(Omega t),  0 <= t <= d,   Omega = pi / d,   c = (pi / (2 d)) I,

whose area is the thesis's impulse I (default 1 N s). Pulses of neighbouring inserts may
overlap; the response superposes. ``pulse_s = 0`` is the point impulse, computed by
:class:`bitlab.vibration.periodic.PeriodicEnergy` unchanged.

Derivation (closed form, no time stepping)
-----------------------------------------
Mass-normalised modal coordinate i (eq. 3-18): q'' + 2 sigma q' + omega^2 q = phi f(t),
phi = bit mode shape, lambda = -sigma + j omega_d. The impulse response is
h(t) = 2 Re(e^{lambda t}) / (2 j omega_d), so one pulse starting at t = 0 gives

    q(u) = 2 Re( dz e^{lambda u} int_0^u f(s) e^{-lambda s} ds ),   dz = phi / (2 j omega_d).

For the half sine, int_0^u sin(Omega s) e^{-lambda s} ds = (Omega - e^{-lambda u}(lambda sin
Omega u + Omega cos Omega u)) / (lambda^2 + Omega^2). Hence, with
kappa = (c / I) Omega / (lambda^2 + Omega^2):

* at the pulse start the *homogeneous* phasor jumps by J = dz I kappa (it then decays as
  e^{lambda u}); a *particular* part 2 Re(pi_i e^{j Omega u}),
  pi_i = -[K (Omega - j lambda) / 2 + conj(K (Omega + j lambda)) / 2], K = dz c / (lambda^2 + Omega^2),
  is active while the pulse lasts;
* at the pulse end (u = d, e^{j Omega d} = -1) the particular part leaves and the
  homogeneous phasor jumps by the same J again (continuity of q and q').

So a pulse is two "impulses" of amplitude J (start and end) plus a particular term. As
d -> 0, kappa -> 1/2: two half impulses, the thesis's unit impulse. Every event (start or
end) is a phasor jump J, exactly the impulse train of :mod:`bitlab.vibration.periodic` with 2N events
per revolution, so the periodic homogeneous phasor just after event 0 is again a
geometric series, z_0 = J sum_j e^{lambda D_j} / (1 - e^{lambda T}), D_j the delay of event j,
and z_{j+1} = z_j e^{lambda tau_j} + J. The particular parts of all active pulses add to
2 Re(pi_i Y(t)), Y = sum_{active k} e^{j Omega (t - t_k)}; on a segment between events
Y(s) = S e^{j Omega s}, with S from the active set.

Energy. Between events E(s) is a sum of exponentials whose squares integrate in closed form over each
segment: :class:`bitlab.vibration.pulse_integrals.PulseSegmentIntegrals` (the coefficients g, r and the
quadratic form Psi, derived in its module docstring). RMS = sqrt(sum int E^2 / T): exact up to
rounding. The tests check it against an independent physical-coordinate state-space
solution with the pulse as an exact forcing oscillator and Gauss-Legendre quadrature.

Gradient (adjoint). d/dtau of a segment integral is E(tau)^2; the Wirtinger derivatives of
Psi give dJ/dz_j and dJ/dS_j; dJ/dz_j runs backwards through the phasor recursion and
its periodic start as in :mod:`bitlab.vibration.periodic`; S_j = sum_k e^{j Omega (e_j - t_k)} gives
the event-time and pulse-start terms; every event of pulse k moves with its angle.

Rounding. When Omega is close to a lightly damped omega_i, the homogeneous and particular parts cancel
(each ~1 / (2 zeta) times their sum): about 1e-7..1e-6 relative error for low-energy rows (the even
20-insert row, 15 ms pulse on the first axial mode); about 1e-12 otherwise (the tests).

Static correction (for :mod:`bitlab.vibration.reduced`): modes left out of a truncated model
respond quasi-statically to a pulse, q_i ~ phi_i f / omega_i^2, with energy
f^2 G_r / 2, G_r = sum_omitted phi_i^2 / omega_i^2 the residual flexibility at the bit. Since
f = c Im Y, f^2 = c^2 (|Y|^2 - Re Y^2) / 2: the correction only adds G_r c^2 / 4 to D and
subtracts it from C (``residual_flexibility``).
"""
from __future__ import annotations

import numpy as np

from .damping import as_damping
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s, validate_row, validate_rows
from ..defaults import DEFAULT_DAMPING_RATIO
from ..checks import check_int, check_real
from .pulse_integrals import PulseSegmentIntegrals
from .pulse_shape import check_pulse_s, half_sine_spectrum, pulse_events, pulse_force

__all__ = ["PulseEnergy", "check_pulse_s", "pulse_force", "half_sine_spectrum"]   # the last three re-exported


class PulseEnergy(PulseSegmentIntegrals):
    """Closed-form steady-state energy of one vibration mode under a train of half-sine pulses.

    Parameters
    ----------
    modal : :class:`bitlab.fe.modal.ModalModel` (every mode it holds is used)
    damping : modal damping ratio (float) or a :class:`bitlab.vibration.damping.DampingModel`
    pulse_s : contact duration d of every pulse (s), > 0
    impulse : area of each pulse (N s, or N m s for torsion), default 1
    dof : loaded DOF (default: the bit)
    residual_flexibility : G_r (m/N) of modes left out of ``modal`` for the static correction (default 0)
    """

    def __init__(self, modal, damping=DEFAULT_DAMPING_RATIO, pulse_s: float = 1e-3, impulse: float = 1.0, dof: int | None = None,
                 residual_flexibility: float = 0.0):
        self.modal = modal
        self.damping = as_damping(damping)
        d = check_pulse_s(pulse_s)
        if d == 0.0:
            raise ValueError("pulse_s = 0 is the point impulse; use bitlab.vibration.energy.PeriodicEnergy; allowed here: > 0")
        self.pulse_s = d
        self.impulse = check_real("impulse", impulse)
        self.residual_flexibility = check_real("residual_flexibility", residual_flexibility, lo=0.0)
        w = modal.omega
        zeta = self.damping.ratios(w)
        self.omega = w
        self.sigma = zeta * w
        self.omega_d = w * np.sqrt(1.0 - zeta**2)
        lam = -self.sigma + 1j * self.omega_d
        self.lam = lam
        if dof is None and modal.bit_dof is None:
            raise ValueError("dof = None: the bit DOF is constrained in this model; allowed: a free DOF index")
        dd = modal.bit_dof if dof is None else check_int("dof", dof, lo=0, hi=modal.K.shape[0] - 1)
        phi = modal.shapes[dd]
        n = len(w)
        self.n = n
        big = np.pi / d
        self.big_omega = big
        c = np.pi / (2 * d) * self.impulse
        self.force_amplitude = c
        dz = phi * self.impulse / (2j * self.omega_d)
        den = lam**2 + big**2
        self.jump = dz * (np.pi / (2 * d)) * big / den                       # J = dz I kappa
        K = dz * (np.pi / (2 * d)) / den
        pi_ = -(K * (big - 1j * lam) / 2 + np.conj(K * (big + 1j * lam)) / 2)
        self.pi = pi_
        self.a = lam**2 + w**2
        self.b = 2.0 * w**2
        self.A = pi_ * (w**2 + 1j * big * lam)
        self.B = np.conj(pi_) * (w**2 - 1j * big * lam)
        gr = self.residual_flexibility
        self.C = complex(np.sum(pi_**2 * (w**2 - big**2))) - gr * c**2 / 4.0
        self.D = float(np.sum(np.abs(pi_) ** 2 * (w**2 + big**2))) + gr * c**2 / 4.0
        jb = 1j * big
        self.nu = np.concatenate([2 * lam, lam + jb, lam - jb, [2 * jb]])          # (Mc,)
        self.rho = np.concatenate([-2 * self.sigma, [0.0]])                         # (Mr,)
        nu, rho = self.nu, self.rho
        self._build_forms(n)
        self.inv_nu = 1.0 / nu
        with np.errstate(divide="ignore"):
            self.inv_rho = np.where(rho != 0.0, 1.0 / np.where(rho != 0.0, rho, 1.0), 0.0)

    # ------------------------------------------------------------------ events and states
    def _states(self, tau: np.ndarray, period: float):
        """Homogeneous phasors just after each event (B, M, n) and decay factors over each segment."""
        lam = self.lam
        geo = self.jump / (1.0 - np.exp(lam * period))
        w = np.exp(lam * tau[:, :, None])
        back = np.cumprod(w[:, ::-1], axis=1)[:, ::-1]
        z = np.empty(tau.shape + (self.n,), dtype=complex)
        z[:, 0] = geo * (1.0 + back[:, 1:].sum(axis=1))
        for k in range(1, tau.shape[1]):
            z[:, k] = z[:, k - 1] * w[:, k - 1] + self.jump
        return z, w, back

    # ------------------------------------------------------------------ public evaluation
    def _prepare(self, patterns_deg, rpm, cone_to_bit_ratio, validate):
        period = cone_period_s(rpm, cone_to_bit_ratio)
        check_pulse_s(self.pulse_s, period)
        if validate:
            p = validate_rows(patterns_deg, 0.0)
        else:
            p = np.sort(np.atleast_2d(np.asarray(patterns_deg, dtype=float)), axis=1)
        return p, period

    def _forward(self, p, period, grad=False):
        times, tau, perm, active, delta, start = pulse_events(p, period, self.pulse_s)
        B, M = tau.shape
        phase = np.exp(1j * self.big_omega * delta)
        S = np.where(active, phase, 0.0).sum(axis=2)                       # (B, M)
        z, w, back = self._states(tau, period)
        out = self._segment_integrals(z.reshape(-1, self.n), S.ravel(), tau.ravel(), grad, w.reshape(-1, self.n))
        return (times, tau, perm, active, phase, S, z, w, back), out

    #: segment rows per quadratic-form product: small products stay in cache (measured on this machine:
    #: about 40 GFlop/s for up to ~100 rows, 5-10 GFlop/s for 1000 rows)
    PSI_ROWS = 320

    def _chunk(self, n_inserts: int) -> int:
        return max(1, self.PSI_ROWS // (4 * n_inserts))

    def rms_batch(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                  *, validate: bool = True) -> np.ndarray:
        """Steady-state RMS of total energy (J) for each row of ``patterns_deg`` (shape (B, N)).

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
        p, period = self._prepare(patterns_deg, rpm, cone_to_bit_ratio, validate)
        out = np.empty(p.shape[0])
        step = self._chunk(p.shape[1])
        for i in range(0, p.shape[0], step):
            q = p[i:i + step]
            (_, tau, *_), (val, *_) = self._forward(q, period)
            J = val.reshape(tau.shape).sum(axis=1)
            out[i:i + q.shape[0]] = np.sqrt(np.maximum(J, 0.0) / period)
        return out

    def mean_batch(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                   *, validate: bool = True) -> np.ndarray:
        """Steady-state mean total energy over a revolution (J), per row.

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
        p, period = self._prepare(patterns_deg, rpm, cone_to_bit_ratio, validate)
        times, tau, perm, active, delta, start = pulse_events(p, period, self.pulse_s)
        S = np.where(active, np.exp(1j * self.big_omega * delta), 0.0).sum(axis=2)
        z, _, _ = self._states(tau, period)
        g, r = self._coefficients(z.reshape(-1, self.n), S.ravel())
        t = tau.ravel()[:, None]
        i1 = (g * np.expm1(t * self.nu) * self.inv_nu).real.sum(axis=1) \
            + (r * np.where(self.rho != 0.0, np.expm1(t * self.rho) * self.inv_rho, t)).sum(axis=1)
        return i1.reshape(tau.shape).sum(axis=1) / period

    def rms(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady-state RMS of total energy for one row (J).

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        return float(self.rms_batch(validate_row(angles_deg, 0.0)[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def mean(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady-state mean total energy for one row (J).

        Parameters
        ----------
        angles_deg : array_like, shape (N,)
            Insert angles of one row (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        return float(self.mean_batch(validate_row(angles_deg, 0.0)[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def rms_and_gradient(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        """Steady RMS (B,) and its exact gradient with respect to every angle (B, N), J per degree.

        Rows must be sorted ascending (the optimisers' rows are).

        Parameters
        ----------
        patterns_deg : array_like, shape (B, N)
            Rows of insert angles (degrees).
        rpm : float
            Bit speed (rpm = rev/min).
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution.
        """
        p = np.atleast_2d(np.asarray(patterns_deg, dtype=float))
        period = cone_period_s(rpm, cone_to_bit_ratio)
        check_pulse_s(self.pulse_s, period)
        step = self._chunk(p.shape[1])
        if p.shape[0] > step:
            parts = [self._rms_and_gradient(p[i:i + step], period) for i in range(0, p.shape[0], step)]
            return np.concatenate([a for a, _ in parts]), np.concatenate([b for _, b in parts])
        return self._rms_and_gradient(p, period)

    def _rms_and_gradient(self, p, period):
        B, N = p.shape
        n = self.n
        lam = self.lam
        (times, tau, perm, active, phase, S, z, w, back), (val, gz, gS, e2) = self._forward(p, period, grad=True)
        M = tau.shape[1]
        J = val.reshape(B, M).sum(axis=1)
        direct = gz.reshape(B, M, n)
        gS = gS.reshape(B, M)
        dJ_dtau = e2.reshape(B, M).copy()
        gbar = np.empty_like(direct)
        gbar[:, M - 1] = direct[:, M - 1]
        for k in range(M - 2, -1, -1):
            gbar[:, k] = direct[:, k] + gbar[:, k + 1] * w[:, k]
        dJ_dtau[:, :M - 1] += 2.0 * (gbar[:, 1:] * z[:, :M - 1] * lam * w[:, :M - 1]).real.sum(axis=2)
        Ssum = 1.0 + back[:, 1:].sum(axis=1)
        WT = back[:, 0]
        Dn = 1.0 - WT
        cumB = np.concatenate([np.zeros((B, 1, n)), np.cumsum(back[:, 1:], axis=1)], axis=1)
        dz0 = (self.jump / Dn)[:, None, :] * lam * (cumB + (Ssum * WT / Dn)[:, None, :])
        dJ_dtau += 2.0 * (gbar[:, :1] * dz0).real.sum(axis=2)
        dJ_de = np.roll(dJ_dtau, 1, axis=1) - dJ_dtau                       # (B, M) per sorted event
        jO = 1j * self.big_omega
        dJ_de += 2.0 * (gS * jO * S).real
        dJ_da = -2.0 * (jO * (gS[:, :, None] * np.where(active, phase, 0.0)).sum(axis=1)).real   # (B, N)
        per_event = np.empty_like(dJ_de)
        np.put_along_axis(per_event, perm, dJ_de, axis=1)                  # original order: ends, then starts
        dJ_dt = dJ_da + per_event[:, :N] + per_event[:, N:]
        rms = np.sqrt(np.maximum(J, 0.0) / period)
        grad = dJ_dt * (period / 360.0) / (2.0 * period * np.where(rms > 0, rms, 1.0))[:, None]
        return rms, grad
