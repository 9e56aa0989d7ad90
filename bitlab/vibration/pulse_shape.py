"""The half-sine contact pulse itself: its validation, force history and spectrum, and the real form of the
quadratic forms that :mod:`bitlab.vibration.pulse` integrates E^2 with.

One insert's pulse of duration d and area I (N s) is f(t) = (pi / (2 d)) I sin(pi t / d) on [0, d].
"""
from __future__ import annotations

import numpy as np

__all__ = ["check_pulse_s", "pulse_force", "half_sine_spectrum", "real_quadratic_form", "pulse_events"]


def check_pulse_s(pulse_s, period_s: float | None = None) -> float:
    """Validate a contact-pulse duration (s): a finite real >= 0, at most one cone revolution ``period_s``.

    Parameters
    ----------
    pulse_s : float
        Contact-pulse duration (s), >= 0 (0 = the thesis's point impulse).
    period_s : float, optional
        Cone revolution period (s), the upper limit.
    """
    if isinstance(pulse_s, bool) or not isinstance(pulse_s, (int, float, np.integer, np.floating)):
        raise ValueError(f"pulse_s = {pulse_s!r} is not a real number; allowed: a duration in seconds >= 0 "
                         "(0 = the thesis's point impulse)")
    d = float(pulse_s)
    if not np.isfinite(d) or d < 0.0:
        raise ValueError(f"pulse_s = {pulse_s!r} s is outside the allowed range [0, one cone revolution]")
    if period_s is not None and d > period_s:
        raise ValueError(f"pulse_s = {pulse_s!r} s is longer than one cone revolution ({period_s:g} s at this "
                         f"speed); allowed: [0, {period_s:g}] s")
    return d


def pulse_force(t, pulse_s: float, impulse: float = 1.0):
    """Force of one half-sine pulse starting at t = 0 (N): (pi / 2d) I sin(pi t / d) on [0, d], 0 elsewhere.

    Parameters
    ----------
    t : array_like
        Times from the pulse start (s).
    pulse_s : float
        Pulse duration d (s), > 0.
    impulse : float, default 1
        Pulse area I (N s).
    """
    d = check_pulse_s(pulse_s)
    if d == 0.0:
        raise ValueError("pulse_s = 0 is a point impulse, which has no force history; allowed: pulse_s > 0")
    t = np.asarray(t, dtype=float)
    inside = (t >= 0.0) & (t <= d)
    return np.where(inside, np.pi / (2 * d) * impulse * np.sin(np.pi * np.clip(t, 0.0, d) / d), 0.0)


def half_sine_spectrum(omega, pulse_s: float) -> np.ndarray:
    """|F(omega)| of the unit-area half-sine pulse at ``omega`` (rad/s): 1 at omega = 0.

    |F| = |Omega^2 cos(omega d / 2) / (Omega^2 - omega^2)|, Omega = pi / d (pi / 4 at omega = Omega); above
    Omega it falls as (Omega / omega)^2: the modes far above Omega are barely excited.

    Parameters
    ----------
    omega : array_like
        Angular frequencies (rad/s).
    pulse_s : float
        Pulse duration d (s), >= 0 (0: a flat spectrum of 1).
    """
    d = check_pulse_s(pulse_s)
    w = np.asarray(omega, dtype=float)
    if d == 0.0:
        return np.ones_like(w)
    big = np.pi / d
    den = big**2 - w**2
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.abs(big**2 * np.cos(w * d / 2) / den)
    return np.where(np.abs(den) < 1e-12 * big**2, np.pi / 4, val)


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
    H1 = Hc[:, :Mc]          # already halved
    H2 = Hc[:, Mc:2 * Mc]
    H3 = Hc[:, 2 * Mc:]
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


def pulse_events(angles_sorted: np.ndarray, period: float, d: float):
    """Pulse starts and ends of sorted rows (B, N) of pulses of duration ``d`` (s) over a cone period (s).

    Returns the sorted event times from the first start (B, 2N), the segment lengths, the permutation from
    [ends, starts] to sorted order, the active mask (B, 2N, N: pulse k acts on segment j), the age of each
    pulse at each event (s) and the start times.

    Parameters
    ----------
    angles_sorted : numpy.ndarray, shape (B, N)
        Sorted insert angles of B rows (degrees).
    period : float
        Cone revolution period (s).
    d : float
        Pulse duration (s), at most ``period``.
    """
    B, N = angles_sorted.shape
    t = angles_sorted / 360.0 * period
    start = t - t[:, :1]                                               # (B, N), start[:, 0] = 0
    wrap = start >= period - d
    end = np.where(wrap, start - (period - d), start + d)             # exact tie when d == period
    ev = np.concatenate([end, start], axis=1)                          # ends first: ties put ends before starts
    kind = np.concatenate([np.zeros((B, N)), np.ones((B, N))], axis=1)
    perm = np.lexsort((kind, ev), axis=1)
    times = np.take_along_axis(ev, perm, axis=1)
    tau = np.diff(np.concatenate([times, times[:, :1] + period], axis=1), axis=1)
    pos = np.empty_like(perm)
    np.put_along_axis(pos, perm, np.broadcast_to(np.arange(2 * N), perm.shape), axis=1)
    f_pos, s_pos = pos[:, :N], pos[:, N:]                             # positions of each pulse's end and start
    j = np.arange(2 * N)[None, :, None]
    s3, f3 = s_pos[:, None, :], f_pos[:, None, :]
    active = np.where(s3 < f3, (j >= s3) & (j < f3), (j >= s3) | (j < f3))   # (B, 2N, N)
    delta = times[:, :, None] - start[:, None, :]
    delta = np.where(j < s3, delta + period, delta)
    return times, tau, perm, active, delta, start
