"""Impulse responses and vibratory energy (thesis section 3.6).

Two independent paths for a multi-degree-of-freedom model:

* modal superposition, eqs. (3-12)..(3-22): decoupled SDOF responses of the
  mass-normalised modal coordinates;
* state space, eqs. (3-23)..(3-30): ``xdot = A x + B u`` in physical coordinates
  with the physical damping matrix, propagated with the matrix exponential.

The impulse is ``impulse`` (N s, or N m s for torsion) at one DOF (default: the bit).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .damping import as_damping
from ..defaults import DEFAULT_DAMPING_RATIO
from ..checks import check_positive, check_real

__all__ = ["impulse_response_modal", "impulse_response_state_space", "ImpulseResponse",
           "sdof_impulse_response", "sdof_impulse_velocity", "state_space", "StateSpace"]


def sdof_impulse_response(t, mass_kg: float, stiffness_npm: float, damping_ratio: float, impulse: float = 1.0):
    """Displacement of an SDOF oscillator after an impulse at t = 0, eq. (3-10) (m).

    x(t) = f exp(-zeta omega_n t) sin(omega_d t) / (m omega_d) for t >= 0, 0 before.

    Parameters
    ----------
    t : array_like
        Times (s); the response is 0 before t = 0.
    mass_kg : float
        Mass m (kg), > 0.
    stiffness_npm : float
        Stiffness k (N/m), > 0.
    damping_ratio : float
        Damping ratio zeta, in [0, 1).
    impulse : float, default 1
        Impulse f (N s).
    """
    m = check_positive("mass_kg", mass_kg)
    k = check_positive("stiffness_npm", stiffness_npm)
    z = check_real("damping_ratio", damping_ratio, lo=0.0, hi=1.0, hi_open=True)
    f = check_real("impulse", impulse)
    t = np.asarray(t, dtype=float)
    wn = np.sqrt(k / m)
    wd = wn * np.sqrt(1.0 - z * z)
    tt = np.maximum(t, 0.0)                     # no overflow for t < 0, where the response is 0
    x = f * np.exp(-z * wn * tt) * np.sin(wd * tt) / (m * wd)
    return np.where(t >= 0.0, x, 0.0)


def sdof_impulse_velocity(t, mass_kg: float, stiffness_npm: float, damping_ratio: float, impulse: float = 1.0):
    """Velocity of the SDOF impulse response, the time derivative of eq. (3-10) (m/s).

    Parameters
    ----------
    t : array_like
        Times (s); the velocity is 0 before t = 0.
    mass_kg : float
        Mass m (kg); not checked.
    stiffness_npm : float
        Stiffness k (N/m); not checked.
    damping_ratio : float
        Damping ratio zeta, in [0, 1); not checked.
    impulse : float, default 1
        Impulse f (N s).
    """
    m, k, z, f = float(mass_kg), float(stiffness_npm), float(damping_ratio), float(impulse)
    t = np.asarray(t, dtype=float)
    wn = np.sqrt(k / m)
    wd = wn * np.sqrt(1.0 - z * z)
    tt = np.maximum(t, 0.0)
    v = f / m * np.exp(-z * wn * tt) * (np.cos(wd * tt) - z * wn / wd * np.sin(wd * tt))
    return np.where(t >= 0.0, v, 0.0)


@dataclass(frozen=True)
class ImpulseResponse:
    """Response on the time vector ``t`` (s): displacements ``x`` and velocities ``v``
    (shape (len(t), n_dof), SI) and the kinetic, potential and total energies (J).

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    x : numpy.ndarray
        Displacements, shape (len(t), n_dof).
    v : numpy.ndarray
        Velocities, shape (len(t), n_dof).
    kinetic : numpy.ndarray
        Kinetic energy at each time, J.
    potential : numpy.ndarray
        Potential energy at each time, J.
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray

    @property
    def total(self) -> np.ndarray:
        """Total energy E_T = KE + PE, eq. (3-22) (J)."""
        return self.kinetic + self.potential


def _load_vector(model, dof, impulse):
    if dof is None and model.bit_dof is None:
        raise ValueError(f"dof = None (the bit) is constrained in this {model.mode} model (a stabiliser or support at "
                             "the bit fixes it, so the bit's impulses cannot load it); allowed: dof = a free DOF index, "
                             "or a drillstring without a support at the bit")
    d = model.bit_dof if dof is None else int(dof)
    if not 0 <= d < model.K.shape[0]:
        raise ValueError(f"dof = {dof!r} is outside the allowed range [0, {model.K.shape[0] - 1}]")
    f = np.zeros(model.K.shape[0])
    f[d] = check_real("impulse", impulse)
    return f


def _time_vector(t):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("t must be a non-empty 1-D array of finite times >= 0 (s)")
    return t


def impulse_response_modal(model, t, damping=DEFAULT_DAMPING_RATIO, dof=None, impulse: float = 1.0) -> ImpulseResponse:
    """MDOF impulse response by modal superposition, eqs. (3-12)..(3-22).

    Each mass-normalised modal coordinate (M' = I, K' = diag(omega^2)) responds as
    eq. (3-19) with Q = X^T F (eq. 3-17); energies from eqs. (3-20)..(3-21).

    Parameters
    ----------
    model : ModalModel
        Modal model (mass-normalised shapes, omega in rad/s).
    t : array_like
        Times after the impulse (s).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model.
    dof : int, optional
        DOF struck; default the bit's.
    impulse : float, default 1
        Impulse f (N s, or N m s in torsion).
    """
    t = _time_vector(t)
    zeta = as_damping(damping).ratios(model.omega)
    Q = model.shapes.T @ _load_vector(model, dof, impulse)
    w = model.omega
    wd = w * np.sqrt(1.0 - zeta**2)
    decay = np.exp(-np.outer(t, zeta * w))
    q = Q / wd * decay * np.sin(np.outer(t, wd))
    qd = Q * decay * (np.cos(np.outer(t, wd)) - (zeta * w / wd) * np.sin(np.outer(t, wd)))
    x = q @ model.shapes.T
    v = qd @ model.shapes.T
    ke = 0.5 * np.sum(qd**2, axis=1)
    pe = 0.5 * np.sum((q * w) ** 2, axis=1)
    return ImpulseResponse(t, x, v, ke, pe)


@dataclass(frozen=True)
class StateSpace:
    """``xdot = A x + B u``, ``y = C x + D u`` of eqs. (3-23)..(3-28) for state [x; xdot].

    Parameters
    ----------
    A : numpy.ndarray
        State matrix.
    B : numpy.ndarray
        Input matrix.
    C : numpy.ndarray
        Output matrix.
    D : numpy.ndarray
        Feedthrough matrix.
    M : numpy.ndarray
        Mass matrix.
    K : numpy.ndarray
        Stiffness matrix.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    M: np.ndarray
    K: np.ndarray

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom (half the state dimension)."""
        return self.M.shape[0]

    def energies(self, states: np.ndarray):
        """Kinetic and potential energy of each state row, eqs. (3-29), (3-30) (J).

        Parameters
        ----------
        states : numpy.ndarray
            State rows [x, v], shape (T, 2n).
        """
        n = self.n_dof
        x, v = states[..., :n], states[..., n:]
        ke = 0.5 * np.einsum("...i,ij,...j->...", v, self.M, v)
        pe = 0.5 * np.einsum("...i,ij,...j->...", x, self.K, x)
        return ke, pe


def state_space(model, damping=DEFAULT_DAMPING_RATIO, dof=None) -> StateSpace:
    """State-space model of eq. (3-27) with input u the force at ``dof`` (default: the bit).

    The damping matrix is built in physical coordinates (:meth:`DampingModel.matrix`),
    and ``M^{-1}`` is applied through a Cholesky solve rather than an explicit inverse.

    Parameters
    ----------
    model : ModalModel
        Model with M, K (SI) and the bit DOF.
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model, turned into a physical damping matrix.
    dof : int, optional
        DOF of the input force; default the bit's.
    """
    M, K = model.M, model.K
    C = as_damping(damping).matrix(model)
    n = M.shape[0]
    cho = scipy.linalg.cho_factor(M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -scipy.linalg.cho_solve(cho, K)
    A[n:, n:] = -scipy.linalg.cho_solve(cho, C)
    B = np.zeros((2 * n, 1))
    B[n:, 0] = scipy.linalg.cho_solve(cho, _load_vector(model, dof, 1.0))
    return StateSpace(A, B, np.eye(2 * n), np.zeros((2 * n, 1)), M, K)


def impulse_response_state_space(model, t, damping=DEFAULT_DAMPING_RATIO, dof=None, impulse: float = 1.0) -> ImpulseResponse:
    """MDOF impulse response in state space, eqs. (3-23)..(3-30).

    An impulse f delta(t) sets the initial state to ``B f`` (velocity jump M^{-1} F);
    the free response is ``expm(A t) B f``, evaluated exactly at every time in ``t``.

    Parameters
    ----------
    model : ModalModel
        Model with M, K (SI) and the bit DOF.
    t : array_like
        Times after the impulse (s).
    damping : float or DampingModel, default 0.01
        Modal damping ratio or model (physical damping matrix).
    dof : int, optional
        DOF struck; default the bit's.
    impulse : float, default 1
        Impulse f (N s, or N m s in torsion).
    """
    t = _time_vector(t)
    ss = state_space(model, damping, dof)
    x0 = ss.B[:, 0] * check_real("impulse", impulse)
    states = np.array([scipy.linalg.expm(ss.A * ti) @ x0 for ti in t])
    n = ss.n_dof
    ke, pe = ss.energies(states)
    return ImpulseResponse(t, states[:, :n], states[:, n:], ke, pe)
