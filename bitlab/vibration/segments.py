"""The energy between two events in closed form, for any set of forcing frequencies: :class:`SegmentForms`.

On a segment between events, modal coordinate i (mass-normalised, eq. 3-18) is

    q_i(s) = 2 Re( x_i e^{lambda_i s} + sum_c pi_ic S_c e^{j Omega_c s} ),

a homogeneous phasor x_i and one particular term per *slot* c: the force of the active pulse pieces of
angular frequency Omega_c is Re(S_c e^{j Omega_c s}) (Omega_c = 0: a constant force, which is how the mean
force is removed for ``part="vibration"``), and pi_ic = phi_i / (2 (omega_i^2 - Omega_c^2 + 2 j sigma_i Omega_c)).
With u_r = alpha_r e^{kappa_r s} the terms of one mode, q = 2 Re sum u_r, q' = 2 Re sum kappa_r u_r, and
2 Re a 2 Re b = 2 Re(ab) + 2 Re(a conj b), the energy E = sum_i (q_i'^2 + omega_i^2 q_i^2) / 2 is

    E(s) = Re sum_m g_m e^{nu_m s} + sum_l r_l e^{rho_l s}

with the complex exponents and coefficients (summed over the modes where they do not depend on i)

    2 lambda_i               a_i x_i^2,                     a = lambda^2 + omega^2
    lambda_i + j Omega_c     2 A_ic x_i S_c,                A = pi (omega^2 + j Omega lambda)
    lambda_i - j Omega_c     2 B_ic x_i conj(S_c),          B = conj(pi) (omega^2 - j Omega lambda)
    j (Omega_c + Omega_c')   m_cc' C_cc' S_c S_c',  c <= c', C = sum_i pi_c pi_c' (omega^2 - Omega_c Omega_c'), m = 1 or 2
    j (Omega_c - Omega_c')   2 D_cc' S_c conj(S_c'), c < c', D = sum_i pi_c conj(pi_c') (omega^2 + Omega_c Omega_c')

and the real ones -2 sigma_i with b_i |x_i|^2 (b = 2 omega^2) and 0 with sum_c D_cc |S_c|^2.
Modes left out of a truncated basis respond quasi-statically to the force f = Re sum_c S_c e^{j Omega_c s};
their energy G_r f^2 / 2 (G_r the residual flexibility at the bit) adds G_r / 4 to every C and D.

Over a segment of length tau, with u = e^{nu tau} and v = e^{rho tau},

    int_0^tau E^2 = Psi(g u, r v) - Psi(g, r) + tau Psi_0(g, r),
    Psi(g, r) = Re(g^T H1 g) / 2 + g^T H2 conj(g) / 2 + 2 Re(g^T H3 r) + r^T H4 r,

H1 = 1 / (nu + nu'), H2 = 1 / (nu + conj nu'), H3 = 1 / (nu + rho'), H4 = 1 / (rho + rho'), each pair of exponents
whose sum is zero taken out and integrated directly (Psi_0). Segments of a known length L (a piece that no
other piece overlaps) use the form with expm1((nu + nu') L) / (nu + nu'), which has no cancellation.
Psi is the real quadratic form x^T Q x, x = [Re g, Im g, r] (:func:`real_quadratic_form`); its gradient gives
the Wirtinger derivatives of the integral with respect to x_i and S_c for the adjoint.

**What a segment pays for.** Terms of equal exponent are one term: a constant slot (Omega = 0, the mean force of
``part="vibration"``) makes lambda_i + j0 and lambda_i - j0 one exponent, and j Omega_c + j0 and j Omega_c - j0
another, so the form has 4m + 3 exponents instead of 5m + 4 for one pulse frequency and the constant. A segment
whose slots are not all active (a gap between pulses, where only the constant force acts) has zero coefficients on
every term of an inactive slot, so its integral is the form restricted to the other terms
(:meth:`SegmentForms.active_columns`): about (5m)^2 products instead of (9m)^2. Without the gradient, and under
pulses, Psi(g u, r v) - Psi(g, r) is evaluated as (x1 - x0)^T Q (x1 + x0), one product with Q instead of two
(point impulses keep the two, so the thesis model's values are unchanged to the last bit).

**Slow terms by quadrature** (``slow_by_quadrature``, the vibration part). About the static deflection, the
motion is the small difference of terms of the static deflection's size: the homogeneous phasors of the low
modes cancel the constant slot's particular term, and the slots cancel each other where the pulses overlap
into a nearly constant force. So the coefficients g, r are of the size of the static energy while E is not,
and the quadratic form squares their cancellation (about 1e-16 (static / vibration)^2 relative: +26 % for the
even row of 20 lateral inserts under 40 ms pulses at 130 rpm, whose vibration energy is 5e-7 of the static).
E itself, linear in g and r, stays accurate. On each segment whose coefficients exceed :data:`CANCELLATION`
times the energy at its ends (:meth:`SegmentForms.cancelling`; elsewhere nothing changes) the terms with |nu| tau <= :data:`SLOW_PHASE`
(the slow ones, where the cancelling terms are) are split off, E = E_s + E_f:
int E_s^2 is a :data:`QUADRATURE_NODES`-point Gauss-Legendre sum of E_s evaluated pointwise (exact to
rounding for exponents of that phase), and 2 int E_s E_f + int E_f^2 the quadratic forms restricted to the
pairs that are not both slow, written as x_f^T Q (x + x_s) so that no large slow-slow product is formed.
"""
from __future__ import annotations

import numpy as np

__all__ = ["CANCELLATION", "QUADRATURE_NODES", "SLOW_PHASE", "SegmentForms", "quadrature_nodes", "real_quadratic_form"]

#: Coefficients above this many times the energy at a segment's ends: the slow terms go to quadrature there
#: (1e-16 x CANCELLATION^2 x 1 / (2 sigma tau) stays below 1e-9 for 1 % damping and segments over 1 ms).
CANCELLATION = 100.0
#: A term e^{nu s} of E is *slow* on a segment of length tau when |nu| tau <= SLOW_PHASE (rad).
SLOW_PHASE = 2.0 * np.pi
#: Gauss-Legendre nodes per segment for the slow terms: exact to rounding for E_s^2, whose exponents reach a
#: phase of 2 SLOW_PHASE (error about (4 pi)^32 (16!)^4 / (33 (32!)^3) = 5e-20 relative).
QUADRATURE_NODES = 16
_GL_X, _GL_W = np.polynomial.legendre.leggauss(QUADRATURE_NODES)
#: Segments per block of the quadrature (its node arrays stay a few MB).
_QUADRATURE_BLOCK = 64


def quadrature_nodes(beta: float) -> int:
    """Gauss-Legendre nodes that integrate exp(z x) over [-1, 1], |z| <= beta, to about 1e-14: beta / 2 + 2 sqrt(beta)
    + 12 (measured for z = j beta: 13, 25, 45, 75, 130 and 238 nodes reach 1e-14 at beta = 5, 20, 50, 100, 200 and
    400; a real z, a decay, needs fewer).

    Parameters
    ----------
    beta : float
        The largest phase, rad (>= 0).

    Examples
    --------
    >>> quadrature_nodes(100.0)
    82
    """
    return int(np.ceil(0.5 * beta + 2.0 * np.sqrt(beta) + 12.0))


def real_quadratic_form(Hc: np.ndarray, H4: np.ndarray) -> np.ndarray:
    """The real symmetric matrix Q with Psi(g, r) = x^T Q x, x = [Re g, Im g, r], from Hc = [H1/2, H2/2, H3].

    With H1 = P + jQ1, H2 = S + jA, H3 = U + jV and g = a + jb:
    Psi = a^T (P + S) a / 2 + b^T (S - P) b / 2 + a^T (A - Q1) b + 2 a^T U r - 2 b^T V r + r^T H4 r.

    Parameters
    ----------
    Hc : numpy.ndarray, shape (Mc, 2 Mc + Mr)
        Complex blocks [H1 / 2, H2 / 2, H3] (already halved).
    H4 : numpy.ndarray, shape (Mr, Mr)
        Real block of the r-r coupling.
    """
    Mr = H4.shape[0]
    Mc = (Hc.shape[1] - Mr) // 2
    H1, H2, H3 = Hc[:, :Mc], Hc[:, Mc:2 * Mc], Hc[:, 2 * Mc:]
    Q = np.empty((2 * Mc + Mr, 2 * Mc + Mr))
    Q[:Mc, :Mc] = H1.real + H2.real
    Q[Mc:2 * Mc, Mc:2 * Mc] = H2.real - H1.real
    Q[:Mc, Mc:2 * Mc] = H2.imag - H1.imag
    Q[Mc:2 * Mc, :Mc] = Q[:Mc, Mc:2 * Mc].T
    Q[:Mc, 2 * Mc:] = H3.real
    Q[2 * Mc:, :Mc] = H3.real.T
    Q[Mc:2 * Mc, 2 * Mc:] = -H3.imag
    Q[2 * Mc:, Mc:2 * Mc] = -H3.imag.T
    Q[2 * Mc:, 2 * Mc:] = H4
    return Q


def _forms(nu, rho, kernel):
    """Q of Psi with H = kernel(exponent sums) (the zero-sum pairs given kernel(0))."""
    Hc = np.concatenate([0.5 * kernel(nu[:, None] + nu[None, :]), 0.5 * kernel(nu[:, None] + np.conj(nu)[None, :]),
                         kernel(nu[:, None] + rho[None, :].astype(complex))], axis=1)
    return real_quadratic_form(Hc, kernel((rho[:, None] + rho[None, :]).astype(complex)).real)


class _FewEntriesForm:
    """A quadratic form with few nonzero entries (the zero-sum pairs'), kept as its nonzero rows and columns.

    Parameters
    ----------
    dense : numpy.ndarray, shape (M, M)
        The form.
    """

    def __init__(self, dense: np.ndarray):
        self.rows, self.cols = np.flatnonzero(dense.any(axis=1)), np.flatnonzero(dense.any(axis=0))
        self.block = dense[np.ix_(self.rows, self.cols)]
        self.size = dense.shape[1]
        self.nnz = int(np.count_nonzero(self.block))

    def right_multiply(self, X: np.ndarray) -> np.ndarray:
        """X Q for X (K, M)."""
        Y = np.zeros((X.shape[0], self.size))
        Y[:, self.cols] = X[:, self.rows] @ self.block
        return Y


class SegmentForms:
    """The closed-form segment integrals of E and E^2 for one modal basis and one set of slot frequencies.

    Parameters
    ----------
    omega, sigma, omega_d : numpy.ndarray, shape (n,)
        Natural frequencies, decay rates zeta omega and damped frequencies of the modes (rad/s, 1/s).
    phi : numpy.ndarray, shape (n,)
        Mode shapes at the loaded DOF (mass-normalised).
    slot_omegas : sequence of float
        The forcing frequencies Omega_c (rad/s, >= 0), one per slot; empty for point impulses alone.
    residual_flexibility : float, default 0
        G_r (m/N or rad/(N m)) of the modes left out of the basis (static correction).
    lengths : sequence of float, default ()
        Segment lengths (s) integrated without cancellation (the pieces' lengths).
    slow_by_quadrature : bool, default False
        Integrate the slow terms' square by quadrature (module docstring; the vibration part, whose
        coefficients cancel).
    """

    def __init__(self, omega, sigma, omega_d, phi, slot_omegas=(), residual_flexibility: float = 0.0, lengths=(),
                 slow_by_quadrature: bool = False):
        self.slow_by_quadrature = bool(slow_by_quadrature)
        w = np.asarray(omega, dtype=float)
        self.n = w.size
        lam = self.lam = -np.asarray(sigma, dtype=float) + 1j * np.asarray(omega_d, dtype=float)
        self.sigma = np.asarray(sigma, dtype=float)
        big = self.slot_omegas = np.asarray(slot_omegas, dtype=float)
        C = self.C = big.size
        self.a = lam**2 + w**2
        self.b = 2.0 * w**2
        pi_ = self.pi = np.asarray(phi, dtype=float)[None, :] / (2.0 * (w**2 - big[:, None]**2
                                                                       + 2j * self.sigma * big[:, None]))   # (C, n)
        self.A = pi_ * (w**2 + 1j * big[:, None] * lam)
        self.B = np.conj(pi_) * (w**2 - 1j * big[:, None] * lam)
        gr = float(residual_flexibility) / 4.0
        self.Cm = (pi_ * (w**2)) @ pi_.T - np.outer(big, big) * (pi_ @ pi_.T) + gr
        self.Dm = (pi_ * (w**2)) @ np.conj(pi_).T + np.outer(big, big) * (pi_ @ np.conj(pi_).T) + gr
        self.p4 = [(c, d) for c in range(C) for d in range(c, C)]
        self.p5 = [(c, d) for c in range(C) for d in range(c + 1, C)]
        jb = 1j * big
        self.nu = np.concatenate([2 * lam, (lam[None, :] + jb[:, None]).ravel(), (lam[None, :] - jb[:, None]).ravel(),
                                  np.array([jb[c] + jb[d] for c, d in self.p4], dtype=complex),
                                  np.array([jb[c] - jb[d] for c, d in self.p5], dtype=complex)])
        # each exponential e^{nu_m s} as the product of two factors among [e^{lambda s}, e^{j Omega s}, e^{-j Omega s}]
        n_, slot_idx = w.size, np.arange(C)
        self._left = np.concatenate([np.tile(np.arange(n_), 1 + 2 * C), [n_ + c for c, d in self.p4],
                                     [n_ + c for c, d in self.p5]]).astype(int)
        self._right = np.concatenate([np.arange(n_), np.repeat(n_ + slot_idx, n_), np.repeat(n_ + C + slot_idx, n_),
                                      [n_ + d for c, d in self.p4], [n_ + C + d for c, d in self.p5]]).astype(int)
        self._rates = np.concatenate([lam, 1j * big, -1j * big])       # of [e^{lambda s}, e^{j Omega s}, e^{-j Omega s}]
        self.rho = np.concatenate([-2.0 * self.sigma, [0.0] if C else []])
        # the slots each term needs (bit c: slot c active), for the forms restricted to a segment's active slots
        bits = 1 << np.arange(C)
        need = np.concatenate([np.zeros(n_, dtype=int), np.repeat(bits, n_), np.repeat(bits, n_),
                               [bits[c] | bits[d] for c, d in self.p4], [bits[c] | bits[d] for c, d in self.p5]]).astype(int)
        self._merge(need)
        self._need_r = np.concatenate([np.zeros(n_, dtype=int), [-1] if C else []]).astype(int)   # -1: any slot
        self.Mc, self.Mr = self.nu.size, self.rho.size
        self.lengths = tuple(sorted(set(float(L) for L in lengths)))
        self._forms = None           # the quadratic forms, built on first use (their size grows as C^2 n^2)
        self.inv_nu = np.where(self.nu != 0, 1.0 / np.where(self.nu != 0, self.nu, 1.0), 0.0)

    def _merge(self, need) -> None:
        """Terms of E with the same exponent summed into one (a constant slot's lambda_i + j0 and lambda_i - j0, its
        j Omega_c + j0 and j Omega_c - j0): ``nu``, ``_left`` and ``_right`` per distinct exponent, and what
        :meth:`coefficients` and :meth:`chain` need to map between the terms and the exponents. The exponents
        2 lambda_i stay first and apart (one per mode: the slow terms' test pairs them with -2 sigma_i)."""
        raw = self.nu
        index, first, inverse = {}, [], np.empty(raw.size, dtype=int)
        for k, value in enumerate(raw):
            key = ("mode", k) if k < self.n else (float(value.real), float(value.imag))
            if key not in index:
                index[key] = len(first)
                first.append(k)
            inverse[k] = index[key]
        first = np.asarray(first, dtype=int)
        extra = [(k, int(inverse[k])) for k in range(raw.size) if first[inverse[k]] != k]
        self._sum_levels = []          # (term columns, exponent columns), each exponent at most once a level
        while extra:
            taken, level, rest = set(), [], []
            for k, t in extra:
                (rest if t in taken else level).append((k, t))
                taken.add(t)
            self._sum_levels.append(tuple(np.array(c, dtype=int) for c in zip(*level)))
            extra = rest
        self._first, self._inverse = first, inverse
        self.nu, self._left, self._right = raw[first], self._left[first], self._right[first]
        # a merged exponent is kept wherever one of its terms can be nonzero: the slots all of them need
        self._need_c = np.bitwise_and.reduceat(need[np.argsort(inverse, kind="stable")],
                                               np.searchsorted(np.sort(inverse), np.arange(first.size)))

    def active_columns(self, pattern: int) -> np.ndarray:
        """Indices into x = [Re g, Im g, r] of the terms a segment with the active slots ``pattern`` (bit c: slot
        c) can have; the others are zero there, so the form restricted to these is the same integral.

        Parameters
        ----------
        pattern : int
            Bit mask of the active slots.
        """
        on_c = np.flatnonzero((self._need_c & ~pattern) == 0)
        on_r = np.flatnonzero(np.where(self._need_r < 0, pattern != 0, (self._need_r & ~pattern) == 0))
        return np.concatenate([on_c, self.Mc + on_c, 2 * self.Mc + on_r])

    def _build_forms(self) -> None:
        """The quadratic forms Q, Q0 (zero-sum pairs) and one per known length (restrictions made on first use)."""
        scale = max(float(np.max(np.abs(self.nu))), 1.0)
        zero = lambda s: np.abs(s) <= 1e-13 * scale                                     # noqa: E731

        def inverse(s):
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(zero(s), 0.0, 1.0 / np.where(zero(s), 1.0, s))
        Q = _forms(self.nu, self.rho, inverse)
        Q0 = _FewEntriesForm(_forms(self.nu, self.rho, lambda s: np.where(zero(s), 1.0, 0.0).astype(complex)))

        def exact(L):
            def k(s):
                with np.errstate(divide="ignore", invalid="ignore"):
                    out = np.expm1(s * L) / s
                return np.where(zero(s), L, out)
            return _forms(self.nu, self.rho, k)
        self._forms = {"Q": Q, "Q0": Q0, "has_zero": Q0.nnz > 0, "Q_length": {L: exact(L) for L in self.lengths},
                       "restricted": {}, "nodes": {}}

    @property
    def quadratic(self) -> dict:
        """The quadratic forms: ``Q``, ``Q0``, ``has_zero``, ``Q_length``, their ``restricted`` copies and the
        ``nodes`` of the known lengths integrated by quadrature (built on first use)."""
        if self._forms is None:
            self._build_forms()
        return self._forms

    # ------------------------------------------------------------------ coefficients
    def coefficients(self, x, S):
        """g (K, Mc) complex and r (K, Mr) real coefficients of E(s) for phasors x (K, n) and slots S (K, C).

        Parameters
        ----------
        x : numpy.ndarray, complex, shape (K, n)
            Homogeneous phasors at the segment starts.
        S : numpy.ndarray, complex, shape (K, C)
            Slot amplitudes (N) at the segment starts.
        """
        K = x.shape[0]
        parts = [self.a * x * x]
        rs = [self.b * (x.real**2 + x.imag**2)]
        if self.C:
            parts.append((2.0 * self.A[None] * x[:, None, :] * S[:, :, None]).reshape(K, -1))
            parts.append((2.0 * self.B[None] * x[:, None, :] * np.conj(S)[:, :, None]).reshape(K, -1))
            parts.append(np.stack([(1.0 if c == d else 2.0) * self.Cm[c, d] * S[:, c] * S[:, d] for c, d in self.p4], axis=1))
            if self.p5:
                parts.append(np.stack([2.0 * self.Dm[c, d] * S[:, c] * np.conj(S[:, d]) for c, d in self.p5], axis=1))
            rs.append(((S.real**2 + S.imag**2) @ np.diag(self.Dm).real)[:, None])
        terms = np.concatenate(parts, axis=1)
        if not self._sum_levels:                    # every exponent distinct (no constant slot): the terms as they are
            return terms, np.concatenate(rs, axis=1)
        g = terms[:, self._first]
        for cols, exps in self._sum_levels:
            g[:, exps] += terms[:, cols]
        return g, np.concatenate(rs, axis=1)

    def chain(self, x, S, gam, R):
        """dF/dx (K, n) and dF/dS (K, C) (Wirtinger, dF = 2 Re(.. dx + .. dS)) from dF/dg and dF/dr.

        Parameters
        ----------
        x, S : numpy.ndarray
            As for :meth:`coefficients`.
        gam : numpy.ndarray, complex, shape (K, Mc)
            dF/dg (dF = 2 Re(gam dg)).
        R : numpy.ndarray, shape (K, Mr)
            dF/dr.
        """
        n, C, K = self.n, self.C, x.shape[0]
        if self._sum_levels:
            gam = gam[:, self._inverse]                 # per term: the derivative of its exponent's coefficient
        gx = 2.0 * self.a * x * gam[:, :n] + R[:, :n] * self.b * np.conj(x)
        gS = np.zeros((K, C), dtype=complex)
        if C:
            G2 = gam[:, n:n + C * n].reshape(K, C, n)
            G3 = gam[:, n + C * n:n + 2 * C * n].reshape(K, C, n)
            gx += (2.0 * self.A[None] * S[:, :, None] * G2).sum(axis=1)
            gx += (2.0 * self.B[None] * np.conj(S)[:, :, None] * G3).sum(axis=1)
            gS += (2.0 * self.A[None] * x[:, None, :] * G2).sum(axis=2)
            gS += np.conj((2.0 * self.B[None] * x[:, None, :] * G3).sum(axis=2))
            off = n + 2 * C * n
            for k, (c, d) in enumerate(self.p4):
                G = gam[:, off + k]
                if c == d:
                    gS[:, c] += 2.0 * self.Cm[c, c] * S[:, c] * G
                else:
                    gS[:, c] += 2.0 * self.Cm[c, d] * S[:, d] * G
                    gS[:, d] += 2.0 * self.Cm[c, d] * S[:, c] * G
            off += len(self.p4)
            for k, (c, d) in enumerate(self.p5):
                G = gam[:, off + k]
                gS[:, c] += 2.0 * self.Dm[c, d] * np.conj(S[:, d]) * G
                gS[:, d] += np.conj(2.0 * self.Dm[c, d] * S[:, c] * G)
            gS += R[:, n:n + 1] * np.diag(self.Dm).real[None, :] * np.conj(S)
        return gx, gS

    # ------------------------------------------------------------------ integrals
    @staticmethod
    def _psi(g, r, Q, grad: bool):
        """Psi(g, r) = x^T Q x, x = [Re g, Im g, r]; with ``grad`` the Wirtinger dPsi/dg and dPsi/dr."""
        Mc = g.shape[1]
        X = np.concatenate([g.real, g.imag, r], axis=1)
        Y = Q.right_multiply(X) if isinstance(Q, _FewEntriesForm) else X @ Q
        val = np.einsum("ij,ij->i", X, Y)
        if not grad:
            return val, None, None
        return val, Y[:, :Mc] - 1j * Y[:, Mc:2 * Mc], 2.0 * Y[:, 2 * Mc:]

    @staticmethod
    def _psi_split(g, r, Q, grad: bool, slow):
        """Psi over the pairs of terms that are not both slow (``slow``: (K, 2 Mc + Mr) bool per entry of x),
        evaluated as x_f^T Q (x + x_s) (no slow-slow product formed); with ``grad`` its Wirtinger derivatives
        (gradient 2 (Q x - P_s Q x_s), P_s the slow entries)."""
        Mc = g.shape[1]
        X = np.concatenate([g.real, g.imag, r], axis=1)
        Xs = np.where(slow, X, 0.0)

        def times_q(A):
            return Q.right_multiply(A) if isinstance(Q, _FewEntriesForm) else A @ Q
        Yf = times_q(X - Xs)                       # Q x_f; x_f^T Q (x + x_s) = (x + x_s)^T Q x_f (Q symmetric)
        val = np.einsum("ij,ij->i", X + Xs, Yf)
        if not grad:
            return val, None, None
        Yg = Yf + np.where(slow, 0.0, times_q(Xs))
        return val, Yg[:, :Mc] - 1j * Yg[:, Mc:2 * Mc], 2.0 * Yg[:, 2 * Mc:]

    def _psi_any(self, g, r, Q, grad: bool, slow):
        """:meth:`_psi`, or :meth:`_psi_split` where some entries are slow (``slow``: bool per entry of x)."""
        if slow is None or not slow.any():
            return self._psi(g, r, Q, grad)
        return self._psi_split(g, r, Q, grad, slow)

    def _restricted(self, length_index: int, pattern: int, keep: np.ndarray):
        """The form (``Q``, or the one of known length ``length_index``) restricted to the entries ``keep`` of
        the active slots ``pattern`` (cached)."""
        cache = self.quadratic["restricted"]
        key = (length_index, pattern)
        if key not in cache:
            full = self.quadratic["Q"] if length_index < 0 else list(self.quadratic["Q_length"].values())[length_index]
            cache[key] = full if keep.size == full.shape[0] else np.ascontiguousarray(full[np.ix_(keep, keep)])
        return cache[key]

    def _split(self, g, r, u, v, tau, free):
        """(need, slow_c, slow_r, slow) of the segments whose slow terms go to quadrature, or None (none do)."""
        if not self.slow_by_quadrature or free.all():
            return None
        need = ~free & self.cancelling(g, r, u, v)
        if not need.any():
            return None
        slow_c, slow_r = self.slow_terms(tau)
        slow_c &= need[:, None]
        slow_r &= need[:, None]
        return need, slow_c, slow_r, np.concatenate([slow_c, slow_c, slow_r], axis=1)

    @staticmethod
    def cancelling(g, r, u, v):
        """Segments whose coefficients are more than :data:`CANCELLATION` times the energy at both their ends
        (K,) bool: there the quadratic form would square their cancellation (module docstring).

        E >= 0 is accurate pointwise (linear in g and r); the rounding of the form is about 1e-16 times the
        square of that ratio, times up to 1 / (2 sigma tau) from the difference of its values at the ends.

        Parameters
        ----------
        g, r : numpy.ndarray
            Coefficients (K, Mc) and (K, Mr) (:meth:`coefficients`).
        u, v : numpy.ndarray
            Their exponentials over the segments (:meth:`exponentials`).
        """
        size = np.abs(g).sum(axis=1) + np.abs(r).sum(axis=1)
        ends = np.maximum(np.abs(g.real.sum(axis=1) + r.sum(axis=1)), np.abs((g * u).real.sum(axis=1) + (r * v).sum(axis=1)))
        return size > CANCELLATION * ends

    def slow_terms(self, tau):
        """Which terms of E are slow on each segment: (K, Mc) for g and (K, Mr) for r (module docstring).

        A term is slow where |nu| tau <= :data:`SLOW_PHASE`; a real term -2 sigma_i goes with its mode's
        2 lambda_i (it carries |x_i|^2, large only where x_i is), the constant term is always slow.

        Parameters
        ----------
        tau : numpy.ndarray, shape (K,)
            Segment lengths (s).
        """
        t = np.asarray(tau, dtype=float)[:, None]
        slow_c = np.abs(self.nu)[None, :] * t <= SLOW_PHASE
        slow_r = np.concatenate([slow_c[:, :self.n], np.ones((t.shape[0], self.Mr - self.n), dtype=bool)], axis=1)
        return slow_c, slow_r

    def _slow_quadrature(self, g, r, tau, slow_c, slow_r, grad: bool):
        """int_0^tau E_s^2 per segment by Gauss-Legendre, E_s the slow terms evaluated pointwise; with ``grad``
        its Wirtinger derivatives with respect to g (K, Mc) and r (K, Mr)."""
        K, n, C = g.shape[0], self.n, self.C
        val = np.zeros(K)
        gam = np.zeros((K, self.Mc), dtype=complex) if grad else None
        R = np.zeros((K, self.Mr)) if grad else None
        half_x, half_w = 0.5 * (_GL_X + 1.0), 0.5 * _GL_W
        for start in range(0, K, _QUADRATURE_BLOCK):
            sl = slice(start, min(start + _QUADRATURE_BLOCK, K))
            cols = np.flatnonzero(slow_c[sl].any(axis=0))              # the block's slow terms
            modes = np.flatnonzero(slow_r[sl, :n].any(axis=0))
            factors = np.unique(np.concatenate([self._left[cols], self._right[cols], modes]))
            t = tau[sl, None, None] * half_x[None, :, None]              # (k, nodes, 1)
            basis = np.zeros(t.shape[:2] + (n + 2 * C,), dtype=complex)
            basis[:, :, factors] = np.exp(t * self._rates[factors][None, None, :])
            u = basis[:, :, self._left[cols]] * basis[:, :, self._right[cols]]      # (k, nodes, cols)
            wm = basis[:, :, modes]
            v = (wm.real**2 + wm.imag**2)                                          # e^{-2 sigma s}
            gs = np.where(slow_c[sl][:, cols], g[sl][:, cols], 0.0)
            rs = np.where(slow_r[sl][:, modes], r[sl][:, modes], 0.0)
            Es = np.einsum("km,kjm->kj", gs, u).real + np.einsum("kl,kjl->kj", rs, v)
            if self.Mr > n:                                                       # the constant term
                Es += np.where(slow_r[sl, n], r[sl, n], 0.0)[:, None]
            weights = tau[sl, None] * half_w[None, :]
            val[sl] = np.sum(weights * Es**2, axis=1)
            if grad:
                WE = weights * Es
                gam[sl, cols] = np.where(slow_c[sl][:, cols], np.einsum("kj,kjm->km", WE, u), 0.0)
                R[sl, modes] = np.where(slow_r[sl][:, modes], 2.0 * np.einsum("kj,kjl->kl", WE, v), 0.0)
                if self.Mr > n:
                    R[sl, n] = np.where(slow_r[sl, n], 2.0 * WE.sum(axis=1), 0.0)
        return val, gam, R

    def exponentials(self, tau, w=None):
        """u = exp(nu tau) (K, Mc) and v = exp(rho tau) (K, Mr) for segment lengths ``tau`` (K,).

        Parameters
        ----------
        tau : numpy.ndarray, shape (K,)
            Segment lengths (s).
        w : numpy.ndarray, complex, shape (K, n), optional
            exp(lambda tau) when the caller has it (then u and v are its products, no further exponentials).
        """
        t = np.asarray(tau, dtype=float)
        if w is None:
            return np.exp(t[:, None] * self.nu), np.exp(t[:, None] * self.rho)
        K = t.size
        parts, rs = [w * w], [w.real**2 + w.imag**2]
        if self.C:
            p = np.exp(1j * t[:, None] * self.slot_omegas[None, :])                       # (K, C)
            parts += [(w[:, None, :] * p[:, :, None]).reshape(K, -1), (w[:, None, :] * np.conj(p)[:, :, None]).reshape(K, -1),
                      np.stack([p[:, c] * p[:, d] for c, d in self.p4], axis=1)]
            if self.p5:
                parts.append(np.stack([p[:, c] * np.conj(p[:, d]) for c, d in self.p5], axis=1))
            rs.append(np.ones((K, 1)))
        u = np.concatenate(parts, axis=1)
        return (u[:, self._first] if self._sum_levels else u), np.concatenate(rs, axis=1)

    def _known_length_by_quadrature(self, rows, pattern: int, length_index: int, g, r, grad: bool):
        """int E^2 over segments of one known length by Gauss-Legendre on E evaluated pointwise, where that is
        cheaper than the form (module docstring); None where it is not.

        Returns the restricted g and r columns, the values and (with ``grad``) dF/dg, dF/dr on those columns.
        """
        keep = self.active_columns(pattern)
        kc, kr = keep[keep < self.Mc], keep[keep >= 2 * self.Mc] - 2 * self.Mc
        cache = self.quadratic["nodes"]
        key = (length_index, pattern)
        if key not in cache:
            L = list(self.quadratic["Q_length"])[length_index]
            # |exponent| of E^2 over half the segment: its phase and, for heavily damped modes, its decay
            beta = L * max(float(np.max(np.abs(self.nu[kc]), initial=0.0)), float(np.max(np.abs(self.rho[kr]), initial=0.0)))
            n = quadrature_nodes(beta)
            cache[key] = None
            if n < keep.size:                                  # n (2 Mc + Mr) products against (2 Mc + Mr)^2
                x, w = np.polynomial.legendre.leggauss(n)
                s = 0.5 * L * (x + 1.0)
                cache[key] = (np.exp(self.nu[kc][:, None] * s[None, :]), np.exp(self.rho[kr][:, None] * s[None, :]),
                              0.5 * L * w)
        if cache[key] is None:
            return None
        U, V, weights = cache[key]
        gs, rs = g[np.ix_(rows, kc)], r[np.ix_(rows, kr)]
        E = gs.real @ U.real - gs.imag @ U.imag + rs @ V                 # E at the nodes, (k, n)
        value = (E * E) @ weights
        if not grad:
            return kc, kr, value, None, None
        WE = E * weights
        return kc, kr, value, WE @ U.real.T + 1j * (WE @ U.imag.T), 2.0 * (WE @ V.T)

    def _group_integral(self, rows, pattern: int, length_index: int, g, r, u, v, grad: bool, split):
        """int E^2 (and its derivatives) over the segments ``rows``, which share their active slots ``pattern`` and
        known length (``length_index``, -1: none), on the form restricted to the terms they can have.

        Returns the restricted g and r columns, the values and (with ``grad``) dPsi/dg, dPsi/dr on those columns.
        """
        keep = self.active_columns(pattern)
        Q = self._restricted(length_index, pattern, keep)
        kc, kr = keep[keep < self.Mc], keep[keep >= 2 * self.Mc] - 2 * self.Mc
        gs, rs = g[np.ix_(rows, kc)], r[np.ix_(rows, kr)]
        slow = None if split is None else split[3][np.ix_(rows, keep)]
        if length_index >= 0:                                      # a piece's own length: one form, no difference
            return (kc, kr) + self._psi_any(gs, rs, Q, grad, slow)
        us, vs = u[np.ix_(rows, kc)], v[np.ix_(rows, kr)]
        gu, rv = gs * us, rs * vs
        if not grad and self.C and (slow is None or not slow.any()):
            # Psi(x1) - Psi(x0) = (x1 - x0)^T Q (x1 + x0) for the symmetric Q: one product, not two (under pulses;
            # the point impulses keep the two, so the thesis model's values stay bit for bit)
            d = np.concatenate([gu.real - gs.real, gu.imag - gs.imag, rv - rs], axis=1)
            total = np.concatenate([gu.real + gs.real, gu.imag + gs.imag, rv + rs], axis=1)
            return kc, kr, np.einsum("ij,ij->i", d, total @ Q), None, None
        k = rows.size
        both, gm, Rm = self._psi_any(np.concatenate([gu, gs]), np.concatenate([rv, rs]), Q, grad,
                                     None if slow is None else np.concatenate([slow, slow]))
        if not grad:
            return kc, kr, both[:k] - both[k:], None, None
        return kc, kr, both[:k] - both[k:], gm[:k] * us - gm[k:], Rm[:k] * vs - Rm[k:]

    def square_integrals(self, x, S, tau, grad: bool = False, w=None):
        """int_0^tau E^2 per segment (K,); with ``grad`` also dF/dx (K, n), dF/dS (K, C) and E(tau)^2 (K,).

        Parameters
        ----------
        x : numpy.ndarray, complex, shape (K, n)
            Homogeneous phasors at the segment starts.
        S : numpy.ndarray, complex, shape (K, C)
            Slot amplitudes at the segment starts.
        tau : numpy.ndarray, shape (K,)
            Segment lengths (s).
        grad : bool, default False
            Also return the derivatives.
        w : numpy.ndarray, complex, shape (K, n), optional
            exp(lambda tau), when the caller has it.
        """
        K = x.shape[0]
        g, r = self.coefficients(x, S)
        u, v = self.exponentials(tau, w)
        val = np.zeros(K)
        gam = np.zeros((K, self.Mc), dtype=complex) if grad else None
        R = np.zeros((K, self.Mr)) if grad else None
        active = (S != 0.0) if self.C else np.zeros((K, 0), dtype=bool)
        free = ~active.any(axis=1)
        pattern = active.astype(int) @ (1 << np.arange(self.C))
        qf = self.quadratic
        known = np.full(K, -1)                                  # index of the segment's known length, if any
        for i, L in enumerate(qf["Q_length"]):
            known[~free & (known < 0) & (np.abs(tau - L) <= 1e-12 * L)] = i
        done = known >= 0
        groups = pattern * (len(qf["Q_length"]) + 1) + known + 1      # segments alike in active slots and length
        by_nodes = np.zeros(K, dtype=bool)
        for key in np.unique(groups[done]):
            rows = np.flatnonzero(groups == key)
            pat, li = divmod(int(key), len(qf["Q_length"]) + 1)
            out = self._known_length_by_quadrature(rows, pat, li - 1, g, r, grad)
            if out is not None:
                kc, kr, val[rows], gm, Rm = out
                by_nodes[rows] = True
                if grad:
                    gam[np.ix_(rows, kc)] = gm
                    R[np.ix_(rows, kr)] = Rm
        split = self._split(g, r, u, v, tau, free | by_nodes)
        for key in np.unique(groups[~by_nodes]):
            rows = np.flatnonzero(groups == key)
            pat, li = divmod(int(key), len(qf["Q_length"]) + 1)
            kc, kr, vals, gm, Rm = self._group_integral(rows, pat, li - 1, g, r, u, v, grad, split)
            val[rows] = vals
            if grad:
                gam[np.ix_(rows, kc)] = gm
                R[np.ix_(rows, kr)] = Rm
        rest = ~free & ~done
        if qf["has_zero"] and rest.any():
            vals, gm, Rm = self._psi_any(g[rest], r[rest], qf["Q0"], grad, None if split is None else split[3][rest])
            t = tau[rest]
            val[rest] += t * vals
            if grad:
                gam[rest] += t[:, None] * gm
                R[rest] += t[:, None] * Rm
        if split is not None:
            nf, slow_c, slow_r = split[:3]
            vals, gm, Rm = self._slow_quadrature(g[nf], r[nf], tau[nf], slow_c[nf], slow_r[nf], grad)
            val[nf] += vals
            if grad:
                gam[nf] += gm
                R[nf] += Rm
        if not grad:
            return val, None, None, None
        e_end = (g * u).real.sum(axis=1) + (r * v).sum(axis=1)
        gx, gS = self.chain(x, S, gam, R)
        return val, gx, gS, e_end**2

    def integrals(self, x, S, tau):
        """int_0^tau E per segment (K,) (J s).

        Parameters
        ----------
        x, S, tau : numpy.ndarray
            As for :meth:`square_integrals`.
        """
        g, r = self.coefficients(x, S)
        t = np.asarray(tau, dtype=float)[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            gc = np.where(self.nu != 0, np.expm1(t * self.nu) * self.inv_nu, t)
            gr = np.where(self.rho != 0, np.expm1(t * self.rho) / np.where(self.rho != 0, self.rho, 1.0), t)
        return (g * gc).real.sum(axis=1) + (r * gr).sum(axis=1)

    def energy_at(self, x, S, s):
        """E (J) at times ``s`` (K,) after the segment starts, for segment states x (K, n), S (K, C).

        Parameters
        ----------
        x, S : numpy.ndarray
            As for :meth:`coefficients`.
        s : numpy.ndarray, shape (K,)
            Times after each segment start (s).
        """
        g, r = self.coefficients(x, S)
        u, v = self.exponentials(s)
        return (g * u).real.sum(axis=1) + (r * v).sum(axis=1)
