"""The segment integrals of :class:`bitlab.vibration.pulse.PulseEnergy`: int E^2 between two events, exactly.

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
H4 and integrated directly (the tau term).
"""
from __future__ import annotations

import numpy as np

from .pulse_shape import real_quadratic_form

__all__ = ["PulseSegmentIntegrals"]


class PulseSegmentIntegrals:
    """The closed-form segment integrals of :class:`bitlab.vibration.pulse.PulseEnergy` (its base class).

    Holds no state of its own: it reads the attributes ``PulseEnergy.__init__`` sets (``n``, ``lam``,
    ``big_omega``, ``pulse_s``, the coefficients ``a``, ``b``, ``A``, ``B``, ``C``, ``D`` and the exponents
    ``nu``, ``rho``) and adds the quadratic forms ``Q``, ``Q_free`` (:meth:`_build_forms`), the energy
    coefficients of a segment, and int E^2 over segments with its Wirtinger gradient (module docstring).
    """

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
