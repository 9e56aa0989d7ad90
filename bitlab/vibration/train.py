"""The event train of one resolved excitation on a modal basis: :class:`EventTrain`, the engine's working part.

For rows of insert angles it builds the events (strikes, and the starts and ends of pulse pieces, sorted in
time), their phasor jumps and the slot amplitudes of the active pieces on every segment; it evaluates the
periodic steady state (:mod:`bitlab.vibration.phasors`), the segment integrals
(:mod:`bitlab.vibration.segments`) and the adjoint gradient with respect to every insert's strike time.
With many distinct pulse frequencies (per-insert durations) the segments are grouped by their active slots,
so a segment pays only for the pieces that act on it. :class:`bitlab.vibration.steady.SteadyEnergy` is the
public face; the method is derived in its module docstring.
"""
from __future__ import annotations

import numpy as np

from .phasors import adjoint_tau, periodic_phasors
from .segments import SegmentForms
from .strikes import Strikes

__all__ = ["EventTrain", "SEGMENTS_PER_BLOCK", "MAX_SHARED_SLOTS"]

#: segments per block of the quadratic forms (small products stay in cache)
SEGMENTS_PER_BLOCK = {"point": 4096, "pulse": 320}
#: distinct pulse frequencies up to which one quadratic form serves every segment
MAX_SHARED_SLOTS = 2


class EventTrain:
    """The arrays of one resolved excitation on the lowest ``m`` modes of an engine (module docstring).

    Parameters
    ----------
    engine : SteadyEnergy or a view of it
        Supplies ``omega``, ``sigma``, ``omega_d``, ``phi`` (per mode), ``n`` and ``flexibility``.
    strikes : Strikes
        The excitation resolved at one speed.
    m : int
        Modes kept (the lowest).
    """

    def __init__(self, engine, strikes: Strikes, m: int):
        self.strikes = strikes
        self.m = m
        w, sig, wd, phi = engine.omega[:m], engine.sigma[:m], engine.omega_d[:m], engine.phi[:m]
        self.lam = -sig + 1j * wd
        self.sigma, self.omega_d = sig, wd
        self.dz = phi / (2j * wd)
        self.point = not any(strikes.durations_s)
        self.vibration = strikes.part == "vibration"
        durs = sorted(set(strikes.durations_s))
        self.dur_index = {d: i for i, d in enumerate(durs)}
        slots, lengths = [], []
        if not self.point:
            table = [strikes.shape.pieces(d) for d in durs]
            self.pieces_per_pulse = len(table[0])
            self.offset = np.array([[p[0] for p in t] for t in table])
            self.length = np.array([[p[1] for p in t] for t in table])
            self.big = np.array([[p[2] for p in t] for t in table])
            self.amp = np.array([[p[3] for p in t] for t in table], dtype=complex)
            slots = sorted(set(self.big.ravel().tolist()))
            self.slot = np.searchsorted(slots, self.big)
            lengths = self.length.ravel().tolist()
        if self.vibration:
            slots = slots + [0.0]
        self.C = len(slots)
        gr = max(engine.flexibility - float(np.sum(phi**2 / w**2)), 0.0) if m < engine.n else 0.0
        self._modal = (w, sig, wd, phi, gr)
        self.slot_omegas = np.asarray(slots, dtype=float)
        # many distinct frequencies (per-insert durations): each segment pays only for its active slots
        self.grouped = self.C - int(self.vibration) > MAX_SHARED_SLOTS
        if self.grouped:
            self.slot_lengths = [sorted({float(L) for L, b in zip(self.length.ravel(), self.big.ravel()) if b == om})
                                 for om in slots]
            self._sub = {}
            self.forms = SegmentForms(w, sig, wd, phi, slots, gr, (), self.vibration)   # coefficients, pi of every slot
        else:
            self.forms = SegmentForms(w, sig, wd, phi, slots, gr, lengths, self.vibration)
        self.block = SEGMENTS_PER_BLOCK["point" if self.point else "pulse"]

    # ------------------------------------------------------------------ segment integrals by active slots
    def _sub_forms(self, cols: tuple) -> SegmentForms:
        if cols not in self._sub:
            w, sig, wd, phi, gr = self._modal
            # no exact-length forms here: with per-insert durations they would cost one matrix per length
            self._sub[cols] = SegmentForms(w, sig, wd, phi, self.slot_omegas[list(cols)], gr, (), self.vibration)
        return self._sub[cols]

    def _by_slots(self, S):
        """Groups of segments (indices, active slot columns) that share their active slots."""
        active = S != 0.0
        keys, inv = np.unique(np.packbits(active, axis=1), axis=0, return_inverse=True)
        inv = inv.ravel()
        for g in range(keys.shape[0]):
            idx = np.flatnonzero(inv == g)
            yield idx, tuple(np.flatnonzero(active[idx[0]]).tolist())

    def square_integrals(self, x, S, tau, grad=False, w=None):
        """:meth:`SegmentForms.square_integrals` over segments of any active slots.

        Parameters
        ----------
        x : numpy.ndarray, complex, shape (K, m)
            Homogeneous phasors at the segment starts.
        S : numpy.ndarray, complex, shape (K, C)
            Slot amplitudes at the segment starts (N).
        tau : numpy.ndarray, shape (K,)
            Segment lengths (s).
        grad : bool, default False
            Also the derivatives.
        w : numpy.ndarray, complex, shape (K, m), optional
            exp(lambda tau) over each segment.
        """
        if not self.grouped:
            return self.forms.square_integrals(x, S, tau, grad, w)
        K = x.shape[0]
        val, e2 = np.zeros(K), np.zeros(K)
        gx, gS = np.zeros((K, self.m), dtype=complex), np.zeros((K, self.C), dtype=complex)
        for idx, cols in self._by_slots(S):
            v, a, b, c = self._sub_forms(cols).square_integrals(x[idx], S[np.ix_(idx, cols)], tau[idx], grad,
                                                                 None if w is None else w[idx])
            val[idx] = v
            if grad:
                gx[idx], e2[idx] = a, c
                gS[np.ix_(idx, cols)] = b
        return (val, gx, gS, e2) if grad else (val, None, None, None)

    def integrals(self, x, S, tau):
        """:meth:`SegmentForms.integrals` over segments of any active slots.

        Parameters
        ----------
        x : numpy.ndarray, complex, shape (K, m)
            Homogeneous phasors at the segment starts.
        S : numpy.ndarray, complex, shape (K, C)
            Slot amplitudes at the segment starts (N).
        tau : numpy.ndarray, shape (K,)
            Segment lengths (s).
        """
        if not self.grouped:
            return self.forms.integrals(x, S, tau)
        out = np.zeros(x.shape[0])
        for idx, cols in self._by_slots(S):
            out[idx] = self._sub_forms(cols).integrals(x[idx], S[np.ix_(idx, cols)], tau[idx])
        return out

    def energy_at(self, x, S, s):
        """:meth:`SegmentForms.energy_at` over segments of any active slots.

        Parameters
        ----------
        x : numpy.ndarray, complex, shape (K, m)
            Homogeneous phasors at the segment starts.
        S : numpy.ndarray, complex, shape (K, C)
            Slot amplitudes at the segment starts (N).
        s : numpy.ndarray, shape (K,)
            Times after the segment starts (s).
        """
        if not self.grouped:
            return self.forms.energy_at(x, S, s)
        out = np.zeros(x.shape[0])
        for idx, cols in self._by_slots(S):
            out[idx] = self._sub_forms(cols).energy_at(x[idx], S[np.ix_(idx, cols)], s[idx])
        return out

    # ------------------------------------------------------------------ events of sorted rows
    def jump_of(self, slot, dS):
        """Homogeneous phasor jumps (..., m) for slot amplitude changes ``dS`` in ``slot``.

        The jump keeps displacement and velocity continuous: dq = -2 Re(pi dS), dq' = -2 Re(j Omega pi dS),
        dx = dq / 2 - j (dq' / 2 + sigma dq / 2) / omega_d.

        Parameters
        ----------
        slot : numpy.ndarray of int
            Slot of each change.
        dS : numpy.ndarray, complex
            The change of the slot amplitude (N).
        """
        u = self.forms.pi[slot] * dS[..., None]
        return -(u.real - 1j * (-self.forms.slot_omegas[slot][..., None] * u.imag + self.sigma * u.real) / self.omega_d)

    def events(self, p, imp, dix, period):
        """Sorted events of rows ``p``: segment lengths ``tau``, ``jumps``, slot amplitudes ``S`` and what the gradient needs.

        Parameters
        ----------
        p : numpy.ndarray, shape (B, N)
            Sorted rows (degrees).
        imp : numpy.ndarray, shape (B, N)
            Impulse of each insert (N s), in the rows' order.
        dix : numpy.ndarray of int, shape (B, N)
            Index of each insert's duration in the train's distinct durations.
        period : float
            Cone period (s).
        """
        B, N = p.shape
        t = p / 360.0 * period
        mean_force = imp.sum(axis=1) / period                                  # (B,)
        if self.point:
            tau = np.diff(np.concatenate([t, t[:, :1] + period], axis=1), axis=1)
            jumps = self.dz[None, None, :] * imp[:, :, None]
            S = np.zeros((B, N, self.C), dtype=complex)
            if self.vibration:
                S[:, :, -1] = -mean_force[:, None]
            return dict(tau=tau, jumps=jumps, S=S)
        off, ln, big, amp = (x[dix] for x in (self.offset, self.length, self.big, self.amp))   # (B, N, Pp)
        slot = self.slot[dix]
        a = amp * imp[:, :, None]
        start = np.mod(t[:, :, None] + off, period).reshape(B, -1)
        lr = ln.reshape(B, -1)
        end = np.where(start >= period - lr, start - (period - lr), start + lr)     # exact when l = T
        big, slot, a, ln = big.reshape(B, -1), slot.reshape(B, -1), a.reshape(B, -1), ln.reshape(B, -1)
        P = start.shape[1]
        a_end = a * np.exp(1j * big * ln)
        ev = np.concatenate([end, start], axis=1)
        kind = np.concatenate([np.zeros((B, P)), np.ones((B, P))], axis=1)
        perm = np.lexsort((kind, ev), axis=1)
        times = np.take_along_axis(ev, perm, axis=1)
        tau = np.diff(np.concatenate([times, times[:, :1] + period], axis=1), axis=1)
        ev_slot = np.take_along_axis(np.concatenate([slot, slot], axis=1), perm, axis=1)
        ev_dS = np.take_along_axis(np.concatenate([-a_end, a], axis=1), perm, axis=1)
        jumps = self.jump_of(ev_slot, ev_dS)
        pos = np.empty_like(perm)
        np.put_along_axis(pos, perm, np.broadcast_to(np.arange(2 * P), perm.shape), axis=1)
        f3, s3 = pos[:, None, :P], pos[:, None, P:]
        j = np.arange(2 * P)[None, :, None]
        active = np.where(s3 < f3, (j >= s3) & (j < f3), (j >= s3) | (j < f3))          # (B, M, P)
        age = np.mod(times[:, :, None] - start[:, None, :], period)
        phase = np.where(active, a[:, None, :] * np.exp(1j * big[:, None, :] * age), 0.0)
        onehot = (slot[:, :, None] == np.arange(self.C)[None, None, :]).astype(float)      # (B, P, C)
        S = np.einsum("bmp,bpc->bmc", phase, onehot)
        if self.vibration:
            S[:, :, -1] = -mean_force[:, None]
        return dict(tau=tau, jumps=jumps, S=S, perm=perm, phase=phase, big=big, slot=slot, P=P)

    # ------------------------------------------------------------------ evaluation
    def steady(self, p, imp, dix, period):
        """Events of rows ``p`` and their periodic steady state: (events, phasors z, decays w, products B).

        Parameters
        ----------
        p : numpy.ndarray, shape (B, N)
            Sorted rows (degrees).
        imp : numpy.ndarray, shape (B, N)
            Impulse of each insert (N s), in the rows' order.
        dix : numpy.ndarray of int, shape (B, N)
            Index of each insert's duration in the train's distinct durations.
        period : float
            Cone period (s).
        """
        ev = self.events(p, imp, dix, period)
        w = np.exp(self.lam * ev["tau"][:, :, None])
        z, back = periodic_phasors(ev["jumps"], w)
        return ev, z, w, back

    def forward(self, p, imp, dix, period, grad=False):
        """Events, phasors and segment integrals of rows ``p`` (with ``grad``, their derivatives).

        Parameters
        ----------
        p, imp, dix, period
            As for :meth:`steady`.
        grad : bool, default False
            Also the derivatives of the segment integrals.
        """
        ev, z, w, back = self.steady(p, imp, dix, period)
        tau, S = ev["tau"], ev["S"]
        B, M = tau.shape
        out = self.square_integrals(z.reshape(-1, self.m), S.reshape(B * M, self.C), tau.ravel(), grad,
                                    w.reshape(-1, self.m))
        return ev, z, w, back, out

    def energy_integral(self, p, imp, dix, period):
        """int_0^T E^2 per row (B,) (J^2 s).

        Parameters
        ----------
        p : numpy.ndarray, shape (B, N)
            Sorted rows (degrees).
        imp : numpy.ndarray, shape (B, N)
            Impulse of each insert (N s), in the rows' order.
        dix : numpy.ndarray of int, shape (B, N)
            Index of each insert's duration in the train's distinct durations.
        period : float
            Cone period (s).
        """
        _, _, _, _, (val, *_) = self.forward(p, imp, dix, period)
        return val.reshape(p.shape[0], -1).sum(axis=1)

    def mean_energy(self, p, imp, dix, period):
        """Mean E over a revolution per row (J).

        Parameters
        ----------
        p : numpy.ndarray, shape (B, N)
            Sorted rows (degrees).
        imp : numpy.ndarray, shape (B, N)
            Impulse of each insert (N s), in the rows' order.
        dix : numpy.ndarray of int, shape (B, N)
            Index of each insert's duration in the train's distinct durations.
        period : float
            Cone period (s).
        """
        ev, z, _, _ = self.steady(p, imp, dix, period)
        tau, S = ev["tau"], ev["S"]
        B, M = tau.shape
        i1 = self.integrals(z.reshape(-1, self.m), S.reshape(B * M, self.C), tau.ravel())
        return i1.reshape(B, M).sum(axis=1) / period

    def integral_and_gradient(self, p, imp, dix, period):
        """int_0^T E^2 (B,) and its derivative with respect to every insert's strike time (B, N), J^2.

        Parameters
        ----------
        p : numpy.ndarray, shape (B, N)
            Sorted rows (degrees).
        imp : numpy.ndarray, shape (B, N)
            Impulse of each insert (N s), in the rows' order.
        dix : numpy.ndarray of int, shape (B, N)
            Index of each insert's duration in the train's distinct durations.
        period : float
            Cone period (s).
        """
        B, N = p.shape
        ev, z, w, back, (val, gx, gS, e2) = self.forward(p, imp, dix, period, grad=True)
        tau, S = ev["tau"], ev["S"]
        M = tau.shape[1]
        J = val.reshape(B, M).sum(axis=1)
        gS = gS.reshape(B, M, self.C)
        d_tau = e2.reshape(B, M) + adjoint_tau(gx.reshape(B, M, self.m), z, w, back, ev["jumps"], self.lam)
        d_ev = np.roll(d_tau, 1, axis=1) - d_tau                              # per sorted event time
        if self.point:
            return J, d_ev
        jO = 1j * self.forms.slot_omegas
        d_ev += 2.0 * (gS * jO[None, None, :] * S).real.sum(axis=2)
        P = ev["P"]
        g_piece = np.take_along_axis(gS, np.broadcast_to(ev["slot"][:, None, :], (B, M, P)), axis=2)
        d_start = -2.0 * (1j * ev["big"] * (g_piece * ev["phase"]).sum(axis=1)).real      # (B, P)
        per_event = np.empty_like(d_ev)
        np.put_along_axis(per_event, ev["perm"], d_ev, axis=1)                # [ends, starts] order
        d_piece = d_start + per_event[:, :P] + per_event[:, P:]
        return J, d_piece.reshape(B, N, -1).sum(axis=2)
