"""The periodic phasor recursion of a train of events, and its adjoint: written once, for every excitation.

Between events the homogeneous part of modal coordinate i is q_i = 2 Re(z_i e^{lambda_i s}),
lambda_i = -sigma_i + j omega_di. Event k changes the phasor by a jump J_k (a strike, or the start or end of a
pulse piece, :mod:`bitlab.vibration.steady`), so with w_k = exp(lambda tau_k) over the segment after event k

    z_{k+1} = z_k w_k + J_{k+1},

and the periodic steady state just after event 0 is the geometric series over all past revolutions,

    z_0 = (J_0 + sum_{j >= 1} J_j B_j) / (1 - B_0),   B_j = prod_{k >= j} w_k.

:func:`adjoint_tau` is the backward pass: given the Wirtinger derivatives dJ/dz_k of an objective J
(dJ = 2 Re sum_k G_k dz_k) it returns dJ/dtau_k through the recursion and the periodic start, so a gradient
costs about one more evaluation whatever the number of events (the jumps are constants of the excitation).
"""
from __future__ import annotations

import numpy as np

__all__ = ["periodic_phasors", "adjoint_tau"]


def periodic_phasors(jumps: np.ndarray, w: np.ndarray):
    """Steady-state phasors just after each event (B, M, n) and the products B_j (B, M, n).

    Parameters
    ----------
    jumps : numpy.ndarray, complex, shape (B, M, n) or (M, n)
        Phasor jump of each event (sorted in time), per mode.
    w : numpy.ndarray, complex, shape (B, M, n)
        exp(lambda tau_k) over the segment after each event.
    """
    jumps = np.broadcast_to(jumps, w.shape)
    back = np.cumprod(w[:, ::-1], axis=1)[:, ::-1]
    # the recursion runs over events: event-major copies make each step two in-place ufuncs on contiguous rows
    zt = np.empty((w.shape[1],) + w.shape[:1] + w.shape[2:], dtype=complex)
    zt[0] = (jumps[:, 0] + (jumps[:, 1:] * back[:, 1:]).sum(axis=1)) / (1.0 - back[:, 0])
    _forward_steps(list(zt), list(np.ascontiguousarray(w.transpose(1, 0, 2))),
                   list(np.ascontiguousarray(jumps.transpose(1, 0, 2))))
    return zt.transpose(1, 0, 2), back


def _forward_steps(z, w, jumps):
    """z[k] = z[k - 1] w[k - 1] + jumps[k] in place, k = 1 ... (lists of per-event rows)."""
    for k in range(1, len(z)):
        np.multiply(z[k - 1], w[k - 1], out=z[k])
        np.add(z[k], jumps[k], out=z[k])


def adjoint_tau(direct: np.ndarray, z: np.ndarray, w: np.ndarray, back: np.ndarray, jumps: np.ndarray,
                lam: np.ndarray) -> np.ndarray:
    """dJ/dtau_k (B, M) through the recursion and the periodic start, from the direct dJ/dz_k (B, M, n).

    Parameters
    ----------
    direct : numpy.ndarray, complex, shape (B, M, n)
        Wirtinger derivative of J with respect to each z_k with the recursion held fixed.
    z, w, back : numpy.ndarray, complex, shape (B, M, n)
        The forward pass (:func:`periodic_phasors`).
    jumps : numpy.ndarray, complex, shape (B, M, n) or (M, n)
        The event jumps.
    lam : numpy.ndarray, complex, shape (n,)
        The modal exponents lambda_i (1/s).
    """
    B, M, n = w.shape
    jumps = np.broadcast_to(jumps, w.shape)
    gt = np.ascontiguousarray(direct.transpose(1, 0, 2))          # event-major, as in periodic_phasors
    rows, wr = list(gt), list(np.ascontiguousarray(w.transpose(1, 0, 2)))
    tmp = np.empty_like(rows[0])
    for k in range(M - 2, -1, -1):                                   # gbar_k = direct_k + gbar_{k+1} w_k
        np.multiply(rows[k + 1], wr[k], out=tmp)
        np.add(rows[k], tmp, out=rows[k])
    gbar = gt.transpose(1, 0, 2)
    out = np.zeros((B, M))
    # recursion z_{k+1} = z_k w_k + J_{k+1}: dz_{k+1}/dtau_k = z_k lambda w_k
    out[:, :M - 1] += 2.0 * (gbar[:, 1:] * z[:, :M - 1] * lam * w[:, :M - 1]).real.sum(axis=2)
    # periodic start: dB_j/dtau_k = lambda B_j for k >= j, dB_0/dtau_k = lambda B_0 for every k
    WT = back[:, 0]
    D = 1.0 - WT
    jb = jumps[:, 1:] * back[:, 1:]
    cum = np.concatenate([np.zeros((B, 1, n), dtype=complex), np.cumsum(jb, axis=1)], axis=1)   # sum_{1<=j<=k}
    dz0 = lam * (cum + (z[:, 0] * WT)[:, None, :]) / D[:, None, :]
    out += 2.0 * (gbar[:, :1] * dz0).real.sum(axis=2)
    return out
