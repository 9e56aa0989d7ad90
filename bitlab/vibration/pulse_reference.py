"""An independent time-domain reference for :class:`bitlab.vibration.steady.SteadyEnergy` under half-sine contact pulses.

Nothing here uses modal phasors or closed-form integrals. The state space of eq. (3-27)
is built in physical coordinates with the physical damping matrix; the force of the
active pulses, c sum_k sin(Omega (t - t_k)), is generated exactly by a forcing
oscillator appended to the state (y' = j Omega y, force = c Im y), so the motion over a
segment between pulse starts and ends is one matrix exponential of the augmented
system. Which pulses are active on a segment is decided from the geometry at the
segment's midpoint, and the oscillator is started from the explicit sum over them. The
periodic steady state is the fixed point of the one-revolution map (a linear solve),
and int E^2 is composite Gauss-Legendre quadrature on panels of each segment.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s, validate_row
from .pulse_shape import check_pulse_s
from .response import state_space
from .time_domain import segment_energy_sums
from ..defaults import DEFAULT_DAMPING_RATIO
from ..checks import check_int, check_positive

__all__ = ["steady_rms_pulse_state_space"]


def _augmented(ss, big: float, c: float) -> np.ndarray:
    """State matrix of [x; xdot; Re y; Im y]: the string driven by the forcing oscillator y' = j Omega y."""
    n2 = ss.A.shape[0]
    Aa = np.zeros((n2 + 2, n2 + 2))
    Aa[:n2, :n2] = ss.A
    Aa[:n2, n2 + 1] = ss.B[:, 0] * c            # force = c Im(y)
    Aa[n2, n2 + 1] = -big                        # d/dt (Re y) = -Omega Im y
    Aa[n2 + 1, n2] = big                         # d/dt (Im y) = Omega Re y
    return Aa


def steady_rms_pulse_state_space(modal, angles_deg, rpm: float, pulse_s: float, damping=DEFAULT_DAMPING_RATIO,
                                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                                 panels_per_oscillation: float = 2.0, nodes: int = 12, impulse: float = 1.0):
    """Steady-state RMS and mean of E (J) under half-sine pulses, by state space and quadrature.

    Returns ``(rms, mean)``.

    Parameters
    ----------
    modal : ModalModel
        Modal model of one motion (its M, K and bit DOF are used).
    angles_deg : array_like
        Insert angles of the row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    pulse_s : float
        Half-sine pulse duration d (s), > 0 and at most one cone revolution.
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model (section 5.5).
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    panels_per_oscillation : float, default 2
        Quadrature panels per period of the fastest energy oscillation, > 0.
    nodes : int, default 12
        Gauss-Legendre nodes per panel, 2..64.
    impulse : float, default 1
        Area I of each pulse (N s, or N m s in torsion).
    """
    check_positive("panels_per_oscillation", panels_per_oscillation)
    check_int("nodes", nodes, lo=2, hi=64)
    a = validate_row(angles_deg, 0.0)
    period = cone_period_s(rpm, cone_to_bit_ratio)
    d = check_pulse_s(pulse_s, period)
    if d == 0.0:
        raise ValueError("pulse_s = 0: use bitlab.vibration.time_domain.steady_rms_state_space; allowed here: > 0")
    ss = state_space(modal, damping)
    n2 = ss.A.shape[0]
    big = np.pi / d
    Aa = _augmented(ss, big, np.pi / (2 * d) * impulse)
    starts = (a - a[0]) / 360.0 * period
    events = np.sort(np.concatenate([starts, (starts + d) % period]))
    seg_t = events
    seg_len = np.diff(np.append(events, events[0] + period))
    keep = seg_len > 0
    seg_t, seg_len = seg_t[keep], seg_len[keep]
    # oscillator value at each segment start from the pulses active at its midpoint
    y0 = []
    for t0, L in zip(seg_t, seg_len):
        mid = t0 + 0.5 * L
        age = (mid - starts) % period
        act = age < d
        y0.append(np.sum(np.exp(1j * big * (age[act] - 0.5 * L))))
    y0 = np.array(y0)
    maps = [scipy.linalg.expm(Aa * L) for L in seg_len]
    # one-revolution affine map x -> P x + q
    P = np.eye(n2)
    q = np.zeros(n2)
    for Ek, y in zip(maps, y0):
        yv = np.array([y.real, y.imag])
        q = Ek[:n2, :n2] @ q + Ek[:n2, n2:] @ yv
        P = Ek[:n2, :n2] @ P
    x = np.linalg.solve(np.eye(n2) - P, q)
    gx, gw = np.polynomial.legendre.leggauss(nodes)
    w_max = max(modal.omega.max(), big)
    i1 = i2 = 0.0
    energies = lambda states: ss.energies(states[:, :n2])               # noqa: E731 (the string's part)
    for L, Ek, y in zip(seg_len, maps, y0):
        X = np.concatenate([x, [y.real, y.imag]])
        i1, i2 = segment_energy_sums(Aa, X, L, w_max, panels_per_oscillation, (gx, gw), energies, (i1, i2))
        x = (Ek @ X)[:n2]
    return float(np.sqrt(i2 / period)), float(i1 / period)
