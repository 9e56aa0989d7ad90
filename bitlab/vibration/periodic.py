"""The closed-form steady-state energy of a drillstring under a cone row's impulse train: :class:`PeriodicEnergy`.

This is the thesis's objective (sections 5.3 and 5.5): the RMS, over one cone
revolution, of the total energy E(t) = KE + PE (eqs. 3-20..3-22) in the
steady-state response to a row of unit impulses at the bit (section 4.5).

Method (no time stepping). With mass-normalised modes and modal damping the
energy is a sum of modal energies, E = sum_i (qdot_i^2 + omega_i^2 q_i^2) / 2.
Write each modal coordinate as q_i = 2 Re z_i with the phasor z_i(t) = z_i(0)
exp(lambda_i t), lambda_i = -zeta_i omega_i + j omega_di. An impulse f at the bit
changes the modal velocity by phi_i,bit f and the phasor by
dz_i = phi_i,bit f / (2 j omega_di). The steady state just after the first impulse is
the sum of the geometric series over all past revolutions,
z_i = dz_i sum_j exp(lambda_i D_j) / (1 - exp(lambda_i T)), with D_j the delay of
impulse j, every delay in [0, T). Between impulses

    E(s) = sum_i Re(a_i z_i^2 e^{2 lambda_i s}) + 2 omega_i^2 |z_i|^2 e^{-2 zeta_i omega_i s},

a_i = lambda_i^2 + omega_i^2: a sum of 3n exponentials c_m exp(mu_m s). Hence both
integrals over an interval of length tau are closed-form,

    int E   = sum_m c_m (e^{mu_m tau} - 1) / mu_m,
    int E^2 = sum_{m,m'} c_m c_m' (e^{(mu_m + mu_m') tau} - 1) / (mu_m + mu_m'),

and, since e^{(mu_m + mu_m') tau} = e^{mu_m tau} e^{mu_m' tau}, the double sum is two
quadratic forms with one fixed matrix H = 1 / (mu_m + mu_m'): (c u)^T H (c u) - c^T H c.
RMS = sqrt(sum int E^2 / T), exact up to rounding (tests check it to 1e-9 against
an independent state-space solution with composite Gauss-Legendre quadrature).
"""
from __future__ import annotations

import numpy as np

from ..defaults import DEFAULT_DAMPING_RATIO
from .damping import as_damping
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s, validate_row, validate_rows
from ..checks import check_int, check_real
from .curves import BuildUp, EnergyCurve

__all__ = ["PeriodicEnergy"]


class PeriodicEnergy:
    """Closed-form steady-state energy of one drillstring vibration mode.

    Parameters
    ----------
    modal : :class:`bitlab.fe.modal.ModalModel` (every mode is used)
    damping : modal damping ratio (float) or a :class:`bitlab.vibration.damping.DampingModel`
    impulse : magnitude of each impulse (N s, or N m s for torsion), default 1
    dof : loaded DOF (default: the bit)
    """

    def __init__(self, modal, damping=DEFAULT_DAMPING_RATIO, impulse: float = 1.0, dof: int | None = None):
        self.modal = modal
        self.damping = as_damping(damping)
        self.impulse = check_real("impulse", impulse)
        zeta = self.damping.ratios(modal.omega)
        w = modal.omega
        self.zeta = zeta
        self.sigma = zeta * w
        self.omega_d = w * np.sqrt(1.0 - zeta**2)
        self.lam = -self.sigma + 1j * self.omega_d
        if dof is None and modal.bit_dof is None:
            raise ValueError("dof = None: the bit DOF is constrained in this model; allowed: a free DOF index")
        d = modal.bit_dof if dof is None else check_int("dof", dof, lo=0, hi=modal.K.shape[0] - 1)
        self.dz = modal.shapes[d] * self.impulse / (2j * self.omega_d)
        self.a = self.lam**2 + w**2
        self.b = 2.0 * w**2
        self.mu = np.concatenate([2 * self.lam, np.conj(2 * self.lam), (-2 * self.sigma).astype(complex)])
        self.n = len(w)
        # E(s) = sum_i Re(P_i e^{2 lam_i s}) + Q_i e^{-2 sigma_i s} with P = a z^2, Q = b |z|^2. The
        # integral of E^2 from s to infinity is the real quadratic form
        #   Phi(P, Q) = 1/2 Re(P^T H1 P + P^T H2 conj(P)) + 2 Re(P^T H3 Q) + Q^T H4 Q
        # (Re A Re B = Re(AB + A conj B) / 2), with H = -1 / (sum of the two exponents).
        lam2, sig2 = 2 * self.lam, 2 * self.sigma
        h1 = -1.0 / (lam2[:, None] + lam2[None, :])
        h2 = -1.0 / (lam2[:, None] + np.conj(lam2)[None, :])
        h3 = -1.0 / (lam2[:, None] - sig2[None, :])
        self.H_complex = np.concatenate([0.5 * h1, 0.5 * h2, 2.0 * h3], axis=1)   # (n, 3n)
        self.H4 = 1.0 / (sig2[:, None] + sig2[None, :])                            # real (n, n)
        self.inv_2lam = 1.0 / lam2
        self.inv_2sig = 1.0 / sig2

    # ------------------------------------------------------------- core
    def _states(self, angles_sorted: np.ndarray, period: float):
        """Phasors just after each impulse (B, N, n) and the decay factors over each gap."""
        t = angles_sorted / 360.0 * period                                  # (B, N)
        tau = np.diff(np.concatenate([t, t[:, :1] + period], axis=1), axis=1)  # (B, N), last wraps
        lam = self.lam
        geo = self.dz / (1.0 - np.exp(lam * period))
        w = np.exp(lam * tau[:, :, None])                                    # (B, N, n)
        # delay of impulse j >= 1 seen at t_0 is sum_{k >= j} tau_k: a reverse cumulative product of w
        back = np.cumprod(w[:, ::-1], axis=1)[:, ::-1]                        # back[:, j] = prod_{k>=j} w_k
        z = np.empty(t.shape + (self.n,), dtype=complex)
        z[:, 0] = geo * (1.0 + back[:, 1:].sum(axis=1))
        for k in range(1, t.shape[1]):
            z[:, k] = z[:, k - 1] * w[:, k - 1] + self.dz
        return z, w, tau

    def _phi(self, P, Q):
        """int_s^inf E^2 for coefficient rows P (complex, (K, n)) and Q (real, (K, n))."""
        Y = P @ self.H_complex                                             # (K, 3n)
        n = self.n
        val = (Y[:, :n] * P).real.sum(axis=1) + (Y[:, n:2 * n] * np.conj(P)).real.sum(axis=1) \
            + (Y[:, 2 * n:].real * Q).sum(axis=1) + ((Q @ self.H4) * Q).sum(axis=1)
        return val

    def _integrals(self, z, w, need_mean: bool = True):
        """int E and int E^2 over each interval: arrays (B, N) (int E is None unless ``need_mean``)."""
        shape = z.shape[:-1]
        n = self.n
        zz = z.reshape(-1, n)
        ww = w.reshape(-1, n)
        P0 = self.a * zz * zz
        Q0 = self.b * (zz.real**2 + zz.imag**2)
        w2 = ww * ww
        P1 = P0 * w2
        Q1 = Q0 * (ww.real**2 + ww.imag**2)
        K = P0.shape[0]
        phi = self._phi(np.concatenate([P0, P1]), np.concatenate([Q0, Q1]))
        i2 = phi[:K] - phi[K:]
        if not need_mean:
            return None, i2.reshape(shape)
        i1 = ((P1 - P0) * self.inv_2lam).real.sum(axis=1) - ((Q1 - Q0) * self.inv_2sig).sum(axis=1)
        return i1.reshape(shape), i2.reshape(shape)

    def _coefficients(self, z):
        """Complex coefficients c_m of E(s) = sum_m c_m exp(mu_m s) for phasors z (..., n) -> (..., 3n)."""
        h = 0.5 * self.a * z * z
        return np.concatenate([h, np.conj(h), (self.b * (z.real**2 + z.imag**2)).astype(complex)], axis=-1)

    def _phi_grad(self, z):
        """Phi(z) = int_s^inf E^2 for phasors z (K, n) and its Wirtinger gradient dPhi/dz (K, n).

        dPhi = 2 Re(sum_i G_i dz_i). With P = a z^2 and Q = b |z|^2:
        dphi/dP = H1 P / 2 + H2 conj(P) / 2 + H3 Q and dphi/dQ = 2 Re(H3^T P) + 2 H4 Q.
        """
        n = self.n
        P = self.a * z * z
        Q = self.b * (z.real**2 + z.imag**2)
        Y = P @ self.H_complex
        QH4 = Q @ self.H4
        val = (Y[:, :n] * P).real.sum(axis=1) + (Y[:, n:2 * n] * np.conj(P)).real.sum(axis=1) \
            + (Y[:, 2 * n:].real * Q).sum(axis=1) + (QH4 * Q).sum(axis=1)
        dP = Y[:, :n] + np.conj(Y[:, n:2 * n]) + Q @ (0.5 * self.H_complex[:, 2 * n:].T)
        dQ = Y[:, 2 * n:].real + 2.0 * QH4
        return val, dP * (2.0 * self.a * z) + dQ * (self.b * np.conj(z))

    def rms_and_gradient(self, patterns_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
        """Steady RMS (B,) and its exact gradient with respect to every angle (B, N), J per degree.

        Rows must be sorted ascending. The gradient is the adjoint of the phasor
        recursion (backward pass through z_k = z_{k-1} w_{k-1} + dz and the periodic
        start z_0 = dz S / D), so it costs about two evaluations whatever N is.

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
        B, N = p.shape
        n = self.n
        lam = self.lam
        z, w, tau = self._states(p, period)
        zw = z * w
        v0, g0 = self._phi_grad(z.reshape(-1, n))
        v1, g1 = self._phi_grad(zw.reshape(-1, n))
        J = (v0 - v1).reshape(B, N).sum(axis=1)
        g0 = g0.reshape(B, N, n)
        g1 = g1.reshape(B, N, n)
        direct = g0 - g1 * w                                   # dJ/dz_k through the interval integrals
        dJ_dtau = -2.0 * (g1 * z * lam * w).real.sum(axis=2)    # dJ/dtau_k through the end coefficients
        gbar = np.empty_like(direct)
        gbar[:, N - 1] = direct[:, N - 1]
        for k in range(N - 2, -1, -1):
            gbar[:, k] = direct[:, k] + gbar[:, k + 1] * w[:, k]
        # recursion z_k = z_{k-1} w_{k-1} + dz
        dJ_dtau[:, :N - 1] += 2.0 * (gbar[:, 1:] * z[:, :N - 1] * lam * w[:, :N - 1]).real.sum(axis=2)
        # periodic start z_0 = dz S / D, S = 1 + sum_{j>=1} B_j, B_j = prod_{k>=j} w_k, D = 1 - prod_k w_k
        back = np.cumprod(w[:, ::-1], axis=1)[:, ::-1]
        S = 1.0 + back[:, 1:].sum(axis=1)
        WT = back[:, 0]
        D = 1.0 - WT
        cumB = np.concatenate([np.zeros((B, 1, n)), np.cumsum(back[:, 1:], axis=1)], axis=1)  # sum_{j=1}^{m} B_j
        dz0 = (self.dz / D)[:, None, :] * lam * (cumB + (S * WT / D)[:, None, :])
        dJ_dtau += 2.0 * (gbar[:, :1] * dz0).real.sum(axis=2)
        rms = np.sqrt(np.maximum(J, 0.0) / period)
        # tau_k = t_{k+1} - t_k (tau_{N-1} = T + t_0 - t_{N-1}); t = theta T / 360
        dJ_dt = np.roll(dJ_dtau, 1, axis=1) - dJ_dtau
        grad = dJ_dt * (period / 360.0) / (2.0 * period * np.where(rms > 0, rms, 1.0))[:, None]
        return rms, grad

    def _prepare(self, patterns_deg, rpm, cone_to_bit_ratio, validate):
        period = cone_period_s(rpm, cone_to_bit_ratio)
        if validate:
            p = validate_rows(patterns_deg, 0.0)
        else:
            p = np.sort(np.atleast_2d(np.asarray(patterns_deg, dtype=float)), axis=1)
        return p, period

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
        z, w, _ = self._states(p, period)
        _, i2 = self._integrals(z, w, need_mean=False)
        return np.sqrt(np.maximum(i2.sum(axis=1), 0.0) / period)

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
        z, w, _ = self._states(p, period)
        i1, _ = self._integrals(z, w)
        return i1.sum(axis=1) / period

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
        return float(self.rms_batch(np.asarray(angles_deg, dtype=float)[None, :], rpm, cone_to_bit_ratio)[0])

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
        return float(self.mean_batch(np.asarray(angles_deg, dtype=float)[None, :], rpm, cone_to_bit_ratio)[0])

    # ------------------------------------------------------------- curves
    def steady_curve(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                     samples: int = 2000) -> EnergyCurve:
        """E(t) over one steady-state revolution, starting at the first impulse, sampled exactly.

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
        a = validate_row(angles_deg, 0.0)[None, :]
        period = cone_period_s(rpm, cone_to_bit_ratio)
        z, _, _ = self._states(a, period)
        t_imp = (a[0] - a[0, 0]) / 360.0 * period
        t = np.linspace(0.0, period, samples, endpoint=False)
        k = np.searchsorted(t_imp, t, side="right") - 1
        s = t - t_imp[k]
        c = self._coefficients(z[0])[k]                                      # (S, 3n)
        e = (c * np.exp(np.outer(s, self.mu))).sum(axis=1).real
        return EnergyCurve(t, e, period)

    def build_up(self, angles_deg, rpm: float, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                 revolutions: int = 200) -> BuildUp:
        """Per-revolution RMS of E from rest (the curves of figures 5-4..5-9).

        Revolution r spans [r T, (r+1) T) measured from the first impulse. By
        superposition the response from rest is the steady state minus the free decay
        of the steady state's phasor just before the first impulse, so every
        revolution is closed-form too.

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
        a = validate_row(angles_deg, 0.0)[None, :]
        period = cone_period_s(rpm, cone_to_bit_ratio)
        z_ss, w, _ = self._states(a, period)
        z_before0 = z_ss[0, 0] - self.dz                                    # steady phasor just before impulse 0
        t_rel = (a[0] - a[0, 0]) / 360.0 * period                           # (N,)
        r = np.arange(r_count)[:, None, None]
        z = z_ss[0][None] - np.exp(self.lam * (r * period + t_rel[None, :, None])) * z_before0  # (R, N, n)
        ww = np.broadcast_to(w[0][None], z.shape)
        i1, i2 = self._integrals(z, ww)
        rms = np.sqrt(np.maximum(i2.sum(axis=1), 0.0) / period)
        mean = i1.sum(axis=1) / period
        steady = float(self.rms_batch(a, rpm, cone_to_bit_ratio)[0])
        return BuildUp((np.arange(r_count) + 1) * period, rms, mean, steady, period)
