"""An independent Fourier-series reference for :class:`bitlab.vibration.steady.SteadyEnergy` under pulses.

Nothing here uses phasor recursions, events or closed-form segment integrals. The steady response to a
T-periodic force at the bit is the harmonic sum

    f(t) = sum_h F_h e^{j h w0 t},  F_h = (1/T) sum_k I_k P_k(h w0) e^{-j h w0 t_k},   w0 = 2 pi / T,
    q_i(t) = sum_h phi_i F_h e^{j h w0 t} / (omega_i^2 - (h w0)^2 + 2 j zeta_i omega_i h w0),

with P_k the Fourier transform of insert k's unit-impulse pulse (:meth:`bitlab.vibration.pulse_shape.PulseShape.spectrum`).
``part="vibration"`` drops h = 0 (the static deflection under the mean force). The series keeps the
``harmonics`` H terms h = 0, ..., H - 1; the modal coordinates and velocities are synthesised on M = 4H equally
spaced instants (inverse real FFT), and mean(E^2) over those instants is exact for the truncated series (E has
harmonics up to 2H - 2, E^2 up to 4H - 4 < M, so none aliases onto the mean). The truncation error falls
as the pulse spectrum does (as H^-2 and faster beyond the pulse's corner frequency); the tests double H to
show it. Point impulses (a flat spectrum) converge too slowly for a reference: they are checked against the
time-stepped state space instead.
"""
from __future__ import annotations

import numpy as np

from ..checks import check_int
from ..defaults import DEFAULT_DAMPING_RATIO
from .damping import as_damping
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, validate_row
from .strikes import Excitation

__all__ = ["steady_rms_fourier"]


def steady_rms_fourier(modal, angles_deg, rpm: float, excitation: Excitation, damping=DEFAULT_DAMPING_RATIO,
                       cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, harmonics: int | None = None) -> float:
    """Steady RMS energy (J) of one row under pulses from the truncated Fourier series (module docstring).

    Parameters
    ----------
    modal : :class:`bitlab.fe.modal.ModalModel`
        Every mode is used.
    angles_deg : array_like, shape (N,)
        Insert angles (degrees); per-insert values of ``excitation`` follow this order.
    rpm : float
        Bit speed (rpm = rev/min).
    excitation : Excitation
        With pulses (every duration > 0).
    damping : float or damping model, default 0.01
        Modal damping.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    harmonics : int, optional
        Terms kept, H (harmonics h = 0, ..., H - 1), >= 8; default max(4096, 200 Omega_max / w0) rounded up to
        a power of two.
    """
    a = np.asarray(angles_deg, dtype=float)
    validate_row(a, 0.0)
    s = excitation.at_speed(rpm, a.size, cone_to_bit_ratio)
    if not all(s.durations_s):
        raise ValueError("the Fourier reference needs pulses (every duration > 0); point impulses converge too slowly")
    T = s.period_s
    w0 = 2.0 * np.pi / T
    big = max(om for d in set(s.durations_s) for _, _, om, _ in s.shape.pieces(d))
    H = check_int("harmonics", harmonics, lo=8) if harmonics is not None else \
        int(2 ** np.ceil(np.log2(max(4096.0, 200.0 * big / w0))))
    h = np.arange(H)
    wh = h * w0
    t = a / 360.0 * T
    F = np.zeros(H, dtype=complex)
    for tk, Ik, dk in zip(t, s.impulses, s.durations_s):
        F += Ik * s.shape.spectrum(wh, dk) * np.exp(-1j * wh * tk)
    F /= T
    if s.part == "vibration":
        F[0] = 0.0
    w = modal.omega
    zeta = as_damping(damping).ratios(w)
    phi = modal.shapes[modal.bit_dof]
    Q = phi[:, None] * F[None, :] / (w[:, None]**2 - wh[None, :]**2 + 2j * zeta[:, None] * w[:, None] * wh[None, :])
    M = 4 * H                 # > 4 (H - 1): the mean of E^2 is exact (module docstring)
    q = M * np.fft.irfft(Q, n=M, axis=1)
    qd = M * np.fft.irfft(Q * (1j * wh)[None, :], n=M, axis=1)
    e = 0.5 * (qd**2 + (w**2)[:, None] * q**2).sum(axis=0)
    return float(np.sqrt(np.mean(e**2)))
