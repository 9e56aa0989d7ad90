"""Independent time-domain references for the closed-form energy of :mod:`bitlab.vibration.energy`.

Nothing here uses the modal phasors: the state space of eq. (3-27) is built in
physical coordinates with the physical damping matrix, impulses are state jumps
``x -> x + B f`` and the free motion between impulses is the exact matrix
exponential. Two references:

* :func:`steady_rms_state_space` -- the periodic steady state found directly as
  the fixed point of the one-revolution map (a linear solve with the monodromy
  matrix), and int E^2 by composite Gauss-Legendre quadrature on each interval;
* :func:`rms_lsim` -- ``scipy.signal.lsim`` time stepping from rest with each
  impulse as a one-sample rectangular pulse of the same area, run for a number of
  revolutions; its error falls as dt^2 on the thesis model (tests measure the
  order); it is the slow baseline the benchmark compares against.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.signal

from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s, validate_row
from .response import state_space
from ..defaults import DEFAULT_DAMPING_RATIO
from ..checks import check_int, check_positive

__all__ = ["lsim_steady_state_cost", "method_comparison", "rms_lsim", "segment_energy_sums", "steady_rms_state_space",
           "steady_state_initial"]


def _intervals(angles_deg, rpm, ratio):
    a = validate_row(angles_deg, 0.0)
    period = cone_period_s(rpm, ratio)
    t = (a - a[0]) / 360.0 * period
    tau = np.diff(np.append(t, period))
    return period, tau


def _steady_state_before_first(ss, props):
    """Fixed point of the one-revolution affine map x -> E_{N-1}(...E_0(x + B)... + B)."""
    n2 = ss.A.shape[0]
    b = ss.B[:, 0]
    P = np.eye(n2)
    c = np.zeros(n2)
    for Ek in props:
        c = Ek @ (c + b)
        P = Ek @ P
    return np.linalg.solve(np.eye(n2) - P, c)


def steady_state_initial(modal, angles_deg, rpm: float, damping=DEFAULT_DAMPING_RATIO,
                         cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> np.ndarray:
    """Exact steady-state [x; xdot] just before the first impulse (physical coordinates).

    Parameters
    ----------
    modal : ModalModel
        Model of one motion.
    angles_deg : array_like
        Insert angles of the row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    ss = state_space(modal, damping)
    _, tau = _intervals(angles_deg, rpm, cone_to_bit_ratio)
    return _steady_state_before_first(ss, [scipy.linalg.expm(ss.A * tk) for tk in tau])


def steady_rms_state_space(modal, angles_deg, rpm: float, damping=DEFAULT_DAMPING_RATIO,
                           cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                           panels_per_oscillation: float = 2.0, nodes: int = 10):
    """Steady-state RMS and mean of E (J) by exact discretisation and quadrature.

    Each inter-impulse interval is split into equal panels, at least
    ``panels_per_oscillation`` per period of the fastest energy oscillation
    (2 omega_max), each integrated with ``nodes``-point Gauss-Legendre.
    Returns ``(rms, mean)``.

    Parameters
    ----------
    modal : ModalModel
        Model of one motion.
    angles_deg : array_like
        Insert angles of the row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    panels_per_oscillation : float, default 2
        Panels per period of the fastest energy oscillation, > 0.
    nodes : int, default 10
        Gauss-Legendre nodes per panel, 2..64.
    """
    check_positive("panels_per_oscillation", panels_per_oscillation)
    check_int("nodes", nodes, lo=2, hi=64)
    ss = state_space(modal, damping)
    period, tau = _intervals(angles_deg, rpm, cone_to_bit_ratio)
    b = ss.B[:, 0]
    props = [scipy.linalg.expm(ss.A * tk) for tk in tau]
    x_before0 = _steady_state_before_first(ss, props)
    gx, gw = np.polynomial.legendre.leggauss(nodes)
    w_max = modal.omega.max()
    x = x_before0
    i1 = i2 = 0.0
    for tk, Ek in zip(tau, props):
        x = x + b
        i1, i2 = segment_energy_sums(ss.A, x, tk, w_max, panels_per_oscillation, (gx, gw), ss.energies, (i1, i2))
        x = Ek @ x
    return float(np.sqrt(i2 / period)), float(i1 / period)


def segment_energy_sums(a_matrix, x, length: float, w_max: float, panels_per_oscillation: float, gauss, energies,
                        sums) -> tuple:
    """``sums`` (int E dt, int E^2 dt so far) plus E and E^2 integrated over one segment of the motion x' = A x.

    The segment is split into equal panels, at least ``panels_per_oscillation`` per period of the fastest energy
    oscillation (2 ``w_max``), each integrated with the Gauss-Legendre rule ``gauss``; the state at a node is the
    exact matrix exponential of the segment's start state.

    Parameters
    ----------
    a_matrix : numpy.ndarray, shape (n, n)
        State matrix A of the motion on the segment.
    x : numpy.ndarray, shape (n,)
        State at the segment's start.
    length : float
        Segment duration (s), > 0.
    w_max : float
        Fastest angular frequency of the motion (rad/s).
    panels_per_oscillation : float
        Panels per period of the fastest energy oscillation, > 0.
    gauss : tuple of numpy.ndarray
        Gauss-Legendre nodes and weights on [-1, 1].
    energies : callable
        ``energies(states)`` with states as rows: (kinetic, potential) energy of each (J).
    sums : tuple of float
        int E dt (J s) and int E^2 dt (J^2 s) accumulated so far.
    """
    gx, gw = gauss
    i1, i2 = sums
    panels = max(1, int(np.ceil(panels_per_oscillation * length * 2 * w_max / (2 * np.pi))))
    h = length / panels
    step = scipy.linalg.expm(a_matrix * h)
    node_maps = [scipy.linalg.expm(a_matrix * (0.5 * h * (g + 1.0))) for g in gx]
    for _ in range(panels):
        ke, pe = energies(np.array([Mj @ x for Mj in node_maps]))
        e = ke + pe
        i1 += 0.5 * h * np.dot(gw, e)
        i2 += 0.5 * h * np.dot(gw, e * e)
        x = step @ x
    return i1, i2


def rms_lsim(modal, angles_deg, rpm: float, damping=DEFAULT_DAMPING_RATIO, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
             dt: float = 1e-4, revolutions: int = 100, x0=None):
    """RMS of E over the last of ``revolutions`` revolutions simulated from rest with ``scipy.signal.lsim``.

    The time step ``dt`` is adjusted down so a revolution holds a whole number of
    steps; each impulse is a one-step pulse of height 1/dt on the nearest sample.
    ``x0`` is the initial state (default: rest). Returns ``(rms, per_revolution_rms)``.

    Parameters
    ----------
    modal : ModalModel
        Model of one motion.
    angles_deg : array_like
        Insert angles of the row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    dt : float, default 1e-4
        Largest time step (s), > 0.
    revolutions : int, default 100
        Cone revolutions simulated, >= 1.
    x0 : numpy.ndarray, optional
        Initial state [x; xdot] (SI); default rest.
    """
    check_positive("dt", dt)
    r_count = check_int("revolutions", revolutions, lo=1)
    ss = state_space(modal, damping)
    period, _ = _intervals(angles_deg, rpm, cone_to_bit_ratio)
    a = validate_row(angles_deg, 0.0)
    steps = int(np.ceil(period / dt))
    h = period / steps
    u_rev = np.zeros(steps)
    idx = np.round((a - a[0]) / 360.0 * steps).astype(int) % steps
    np.add.at(u_rev, idx, 1.0 / h)
    u = np.tile(u_rev, r_count)
    t = np.arange(u.size) * h
    sys = scipy.signal.StateSpace(ss.A, ss.B, np.eye(ss.A.shape[0]), np.zeros((ss.A.shape[0], 1)))
    _, _, xs = scipy.signal.lsim(sys, u, t, X0=x0, interp=False)
    ke, pe = ss.energies(xs)
    e = (ke + pe).reshape(r_count, steps)
    per_rev = np.sqrt((e**2).mean(axis=1))
    return float(per_rev[-1]), per_rev


def method_comparison(drillstring, motion: str, angles_deg, rpm: float, damping=DEFAULT_DAMPING_RATIO,
                      cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, lsim_dt: float = 2.5e-5,
                      lsim_revolutions: int = 30) -> dict:
    """Steady RMS from the closed form and the state-space reference; revolution ``lsim_revolutions``
    from rest by the closed-form build-up and by lsim. Relative differences included.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    angles_deg : array_like
        Insert angles of the row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    lsim_dt : float, default 2.5e-5
        lsim time step (s).
    lsim_revolutions : int, default 30
        Cone revolutions simulated from rest.
    """
    from .steady import SteadyEnergy

    modal = drillstring.modal(motion)
    e = SteadyEnergy(modal, damping)
    closed = e.rms(angles_deg, rpm, cone_to_bit_ratio)
    ss, _ = steady_rms_state_space(modal, angles_deg, rpm, damping, cone_to_bit_ratio)
    b = e.build_up(angles_deg, rpm, cone_to_bit_ratio, revolutions=lsim_revolutions)
    _, per_rev = rms_lsim(modal, angles_deg, rpm, damping, cone_to_bit_ratio, dt=lsim_dt,
                          revolutions=lsim_revolutions)
    return {"steady closed form (J)": closed, "steady state-space quadrature (J)": ss,
            "steady rel. diff": ss / closed - 1,
            f"rev {lsim_revolutions} closed form (J)": float(b.rms[-1]),
            f"rev {lsim_revolutions} lsim dt={lsim_dt:g} s (J)": float(per_rev[-1]),
            "lsim rel. diff": float(per_rev[-1] / b.rms[-1] - 1)}


def lsim_steady_state_cost(drillstring, motion: str, angles_deg, rpm: float, damping=DEFAULT_DAMPING_RATIO, rel_tol: float = 1e-3,
                           cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
    """Wall time (s) of one lsim evaluation of the steady RMS to ``rel_tol``: the number of revolutions
    the transient needs (from the closed-form build-up) to fall below rel_tol / 2, at the largest time
    step (halving from 0.2 ms) whose discretisation error alone, measured from the exact steady state,
    is below rel_tol / 2. Returns ``(seconds, dt, revolutions, rel_error)``.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    angles_deg : array_like
        Insert angles of the row (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model.
    rel_tol : float, default 1e-3
        Relative accuracy aimed at.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    import time

    from .steady import SteadyEnergy

    modal = drillstring.modal(motion)
    e = SteadyEnergy(modal, damping)
    exact = e.rms(angles_deg, rpm, cone_to_bit_ratio)
    build = e.build_up(angles_deg, rpm, cone_to_bit_ratio, revolutions=5000)
    revs = max(build.revolutions_to_within(rel_tol / 2), 2)
    # discretisation error alone: start lsim on the exact steady state and run two revolutions
    x0 = steady_state_initial(modal, angles_deg, rpm, damping, cone_to_bit_ratio)
    dt = 2e-4
    while dt > 1e-7:
        r, _ = rms_lsim(modal, angles_deg, rpm, damping, cone_to_bit_ratio, dt, 2, x0=x0)
        if abs(r / exact - 1) < rel_tol / 2:
            break
        dt /= 2
    t0 = time.perf_counter()
    r, _ = rms_lsim(modal, angles_deg, rpm, damping, cone_to_bit_ratio, dt, revs)
    return time.perf_counter() - t0, dt, revs, abs(r / exact - 1)
