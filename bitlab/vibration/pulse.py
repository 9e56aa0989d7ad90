"""Exact periodic vibratory energy under a train of finite half-sine contact pulses.

The thesis loads the bit with a unit *point* impulse per insert (section 4.5). A point
impulse on a continuum carries infinite energy: the energy it puts into the string is
proportional to the sum of the squared bit mode shapes, which grows without bound as the
mesh is refined. A real insert is in contact with the rock for a finite time ``d`` =
``pulse_s``; here each insert delivers the half-sine force

    f(t) = c sin(Omega t),  0 <= t <= d,   Omega = pi / d,   c = (pi / (2 d)) I,

whose area is the thesis's impulse I (default 1 N s). Pulses of neighbouring inserts may
overlap; the response superposes. ``pulse_s = 0`` is the point impulse, computed by
:class:`bitlab.vibration.energy.PeriodicEnergy` unchanged.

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
end) is a phasor jump J, exactly the impulse train of :mod:`bitlab.vibration.energy` with 2N events
per revolution, so the periodic homogeneous phasor just after event 0 is again a
geometric series, z_0 = J sum_j e^{lambda D_j} / (1 - e^{lambda T}), D_j the delay of event j,
and z_{j+1} = z_j e^{lambda tau_j} + J. The particular parts of all active pulses add to
2 Re(pi_i Y(t)), Y = sum_{active k} e^{j Omega (t - t_k)}; on a segment between events
Y(s) = S e^{j Omega s}, with S from the active set.

Energy. With x_i = z_i e^{lambda_i s}, y = S e^{j Omega s} and q_i = 2 Re x_i + 2 Re(pi_i y),
E = sum_i (q_i'^2 + omega_i^2 q_i^2) / 2 is (using |lambda| = omega and
2 Re a 2 Re b = 2 Re(ab) + 2 Re(a conj b))

    E(s) = Re sum_i a_i x_i^2 + sum_i 2 omega_i^2 |x_i|^2                  (as for impulses)
         + 2 Re(y sum_i A_i x_i) + 2 Re(conj(y) sum_i B_i x_i)             (cross terms)
         + Re(C y^2) + D |y|^2                                             (particular)

with a = lambda^2 + omega^2, A = pi (omega^2 + j Omega lambda), B = conj(pi)(omega^2 - j Omega
lambda), C = sum pi^2 (omega^2 - Omega^2), D = sum |pi|^2 (omega^2 + Omega^2). That is
E(s) = Re sum_m g_m e^{nu_m s} + sum_l r_l e^{rho_l s} with 3n + 1 complex exponents
nu = {2 lambda, lambda + j Omega, lambda - j Omega, 2 j Omega} and n + 1 real ones
rho = {-2 sigma, 0}. Over a segment of length tau, with u = e^{nu tau}, v = e^{rho tau},

    int_0^tau E^2 = Psi(g u, r v) - Psi(g, r) + tau (|g_P|^2 / 2 + r_0^2),
    Psi(g, r) = Re(g^T H1 g) / 2 + g^T H2 conj(g) / 2 + 2 Re(g^T H3 r) + r^T H4 r,

H1 = 1/(nu + nu'), H2 = 1/(nu + conj nu'), H3 = 1/(nu + rho'), H4 = 1/(rho + rho'), the two
pairs with a zero exponent sum (2 j Omega with its conjugate; 0 with 0) taken out of H2,
H4 and integrated directly (the tau term). RMS = sqrt(sum int E^2 / T): exact up to
rounding. The tests check it against an independent physical-coordinate state-space
solution with the pulse as an exact forcing oscillator and Gauss-Legendre quadrature.

Gradient (adjoint). d/dtau of a segment integral is E(tau)^2; the Wirtinger derivatives of
Psi give dJ/dz_j and dJ/dS_j; dJ/dz_j runs backwards through the phasor recursion and
its periodic start as in :mod:`bitlab.vibration.energy`; S_j = sum_k e^{j Omega (e_j - t_k)} gives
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
from .pulse_shape import check_pulse_s, half_sine_spectrum, pulse_events, pulse_force, real_quadratic_form

__all__ = ["PulseEnergy", "check_pulse_s", "pulse_force", "half_sine_spectrum"]   # the last three re-exported


class PulseEnergy:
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

    def _build_forms(self, n: int) -> None:
        """The real quadratic forms Q (all exponents) and Q_free (homogeneous exponents only) of Psi."""
        nu, rho = self.nu, self.rho
        self.Mc, self.Mr = len(nu), len(rho)
        Mc = self.Mc
        self.Hc = np.empty((Mc, 2 * Mc + self.Mr), dtype=complex)                    # [H1/2, H2/2, H3]
        with np.errstate(divide="ignore", invalid="ignore"):
            self.Hc[:, :Mc] = 0.5 / (nu[:, None] + nu[None, :])
            self.Hc[:, Mc:2 * Mc] = 0.5 / (nu[:, None] + np.conj(nu)[None, :])
            self.Hc[:, 2 * Mc:] = 1.0 / (nu[:, None] + rho[None, :])
            h4 = 1.0 / (rho[:, None] + rho[None, :])
        self.Hc[-1, 2 * Mc - 1] = 0.0   # 2 j Omega + conj(2 j Omega) = 0: integrated directly
        h4[-1, -1] = 0.0                # 0 + 0
        # the homogeneous-only block (free segments, S = 0): exponents 2 lambda and -2 sigma
        hc_free = np.concatenate([self.Hc[:n, :n], self.Hc[:n, Mc:Mc + n], self.Hc[:n, 2 * Mc:2 * Mc + n]], axis=1)
        self.Q_free = real_quadratic_form(hc_free, h4[:n, :n].copy())
        self.Q = real_quadratic_form(self.Hc, h4)
        del self.Hc
        self._hd = None

    def _d_blocks(self):
        """Segments of exactly one pulse length d (every pulse segment when pulses do not overlap): the
        integral is one quadratic form with H_d = expm1((mu + mu') d) / (mu + mu') (no cancellation)."""
        if self._hd is None:
            nu, rho, d = self.nu, self.rho, self.pulse_s

            def hd(s):
                with np.errstate(divide="ignore", invalid="ignore"):
                    out = np.expm1(s * d) / s
                return np.where(s == 0, 0.0, out)
            hd3 = hd(nu[:, None] + rho[None, :])
            Hc_d = np.concatenate([0.5 * hd(nu[:, None] + nu[None, :]), 0.5 * hd(nu[:, None] + np.conj(nu)[None, :]),
                                   hd3], axis=1)
            self._hd = real_quadratic_form(Hc_d, hd(rho[:, None] + rho[None, :]).real)
        return self._hd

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

    def _coefficients(self, z, S):
        """g (K, Mc) complex and r (K, Mr) real coefficients of E(s) for phasors z (K, n) and S (K,)."""
        Sc = S[:, None]
        g = np.concatenate([self.a * z * z, 2.0 * self.A * z * Sc, 2.0 * self.B * z * np.conj(Sc),
                            (self.C * S * S)[:, None]], axis=1)
        r = np.concatenate([self.b * (z.real**2 + z.imag**2), (self.D * (S.real**2 + S.imag**2))[:, None]], axis=1)
        return g, r

    @staticmethod
    def _psi(g, r, Q, grad: bool):
        """Psi(g, r) = x^T Q x, x = [Re g, Im g, r]; with ``grad`` the Wirtinger dPsi/dg and dPsi/dr."""
        Mc = g.shape[1]
        X = np.concatenate([g.real, g.imag, r], axis=1)
        Y = X @ Q
        val = np.einsum("ij,ij->i", X, Y)
        if not grad:
            return val, None, None
        return val, Y[:, :Mc] - 1j * Y[:, Mc:2 * Mc], 2.0 * Y[:, 2 * Mc:]

    def _segment_integrals(self, z, S, tau, grad: bool, w=None):
        """int E^2 per segment (K,); with ``grad`` also dF/dz, dF/dS, E(tau)^2. ``w`` = exp(lambda tau) (K, n)."""
        n = self.n
        K = z.shape[0]
        g, r = self._coefficients(z, S)
        if w is None:
            w = np.exp(np.outer(tau, self.lam))
        p = np.exp(1j * self.big_omega * tau)[:, None]
        u = np.concatenate([w * w, w * p, w * np.conj(p), p * p], axis=1)
        v = np.concatenate([w.real**2 + w.imag**2, np.ones((K, 1))], axis=1)
        busy = S != 0.0
        one_d = busy & (np.abs(tau - self.pulse_s) <= 1e-12 * self.pulse_s)
        free = ~busy
        busy = busy & ~one_d
        val = np.empty(K)
        gam = np.zeros((K, self.Mc), dtype=complex) if grad else None
        R = np.zeros((K, self.Mr)) if grad else None
        if one_d.any():
            vals, gm, Rm = self._psi(g[one_d], r[one_d], self._d_blocks(), grad)
            val[one_d] = vals
            if grad:
                gam[one_d] = gm
                R[one_d] = Rm
        # free segments: only the homogeneous block
        for mask, Q, cols_c, cols_r in ((free, self.Q_free, slice(0, n), slice(0, n)),
                                        (busy, self.Q, slice(None), slice(None))):
            if not mask.any():
                continue
            every = bool(mask.all()) and cols_c == slice(None)
            if every:
                gs, rs, us, vs = g, r, u, v
            else:
                gs, rs = g[mask][:, cols_c], r[mask][:, cols_r]
                us, vs = u[mask][:, cols_c], v[mask][:, cols_r]
            pk = np.concatenate([gs * us, gs])
            qk = np.concatenate([rs * vs, rs])
            vals, gm, Rm = self._psi(pk, qk, Q, grad)
            k = gs.shape[0]
            if every:
                val[:] = vals[:k] - vals[k:]
                if grad:
                    gam[:] = gm[:k] * us - gm[k:]
                    R[:] = Rm[:k] * vs - Rm[k:]
                continue
            val[mask] = vals[:k] - vals[k:]
            if grad:
                gam[np.ix_(mask, np.arange(self.Mc)[cols_c])] = gm[:k] * us - gm[k:]
                R[np.ix_(mask, np.arange(self.Mr)[cols_r])] = Rm[:k] * vs - Rm[k:]
        # zero-exponent pairs: 2 j Omega with its conjugate, and the constant with itself
        gP, r0 = g[:, -1], r[:, -1]
        val += tau * (0.5 * (gP.real**2 + gP.imag**2) + r0 * r0)
        if not grad:
            return val, None, None, None
        gam[:, -1] += 0.5 * tau * np.conj(gP)
        R[:, -1] += 2.0 * tau * r0
        e_end = (g * u).real.sum(axis=1) + (r * v).sum(axis=1)
        gz, gS = self._chain(z, S, gam, R)
        return val, gz, gS, e_end**2

    def _chain(self, z, S, gam, R):
        """dF/dz (K, n) and dF/dS (K,) from the derivatives with respect to the coefficients g and r."""
        n = self.n
        G1, G2, G3, G4 = gam[:, :n], gam[:, n:2 * n], gam[:, 2 * n:3 * n], gam[:, 3 * n]
        R5, R6 = R[:, :n], R[:, n]
        Sc = S[:, None]
        gz = 2.0 * self.a * z * G1 + 2.0 * self.A * Sc * G2 + 2.0 * self.B * np.conj(Sc) * G3 + R5 * self.b * np.conj(z)
        gS = (2.0 * self.A * z * G2).sum(axis=1) + np.conj((2.0 * self.B * z * G3).sum(axis=1)) \
            + 2.0 * self.C * S * G4 + R6 * self.D * np.conj(S)
        return gz, gS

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
        """Steady-state RMS of total energy (J) for each row of ``patterns_deg`` (shape (B, N))."""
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
        """Steady-state mean total energy over a revolution (J), per row."""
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
        """Steady-state RMS of total energy for one row (J)."""
        return float(self.rms_batch(validate_row(angles_deg, 0.0)[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def mean(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """Steady-state mean total energy for one row (J)."""
        return float(self.mean_batch(validate_row(angles_deg, 0.0)[None, :], rpm, cone_to_bit_ratio, validate=False)[0])

    def rms_and_gradient(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        """Steady RMS (B,) and its exact gradient with respect to every angle (B, N), J per degree.

        Rows must be sorted ascending (the optimisers' rows are).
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
