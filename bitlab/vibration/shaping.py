"""Input shaping (section 2.2.6): impulse sequences that cancel a mode's residual vibration.

The zero-vibration (ZV) shaper (Singer and Seering, 1990) replaces one impulse by two,
A1 = 1 / (1 + K) at t = 0 and A2 = K / (1 + K) at half the damped period, with
K = exp(-zeta pi / sqrt(1 - zeta^2)). The residual vibration of an SDOF mode after a
sequence of impulses A_j at t_j, relative to a single unit impulse, is

    V = exp(-zeta omega t_N) sqrt((sum A_j e^{zeta omega t_j} cos omega_d t_j)^2
                                  + (sum A_j e^{zeta omega t_j} sin omega_d t_j)^2).
"""
from __future__ import annotations

import numpy as np

from ..checks import check_positive, check_real

__all__ = ["residual_vibration", "zv_shaper"]


def zv_shaper(frequency_hz: float, damping_ratio: float):
    """Times (s) and amplitudes of the ZV shaper for a mode (amplitudes sum to 1).

    Parameters
    ----------
    frequency_hz : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio zeta, in [0, 1).
    """
    f = check_positive("frequency_hz", frequency_hz)
    z = check_real("damping_ratio", damping_ratio, lo=0.0, hi=1.0, hi_open=True)
    k = np.exp(-z * np.pi / np.sqrt(1 - z * z))
    wd = 2 * np.pi * f * np.sqrt(1 - z * z)
    return np.array([0.0, np.pi / wd]), np.array([1.0, k]) / (1.0 + k)


def residual_vibration(times_s, amplitudes, frequency_hz, damping_ratio: float):
    """Residual vibration amplitude ratio V of an impulse sequence for a mode (1 = one unit impulse).

    ``frequency_hz`` may be an array (a sensitivity curve).

    Parameters
    ----------
    times_s : array_like
        Impulse times t_j (s).
    amplitudes : array_like
        Impulse amplitudes A_j (relative to a unit impulse).
    frequency_hz : float or array_like
        Natural frequency of the mode (Hz); an array gives a sensitivity curve.
    damping_ratio : float
        Damping ratio zeta, in [0, 1).
    """
    t = np.asarray(times_s, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    z = check_real("damping_ratio", damping_ratio, lo=0.0, hi=1.0, hi_open=True)
    w = 2 * np.pi * np.atleast_1d(np.asarray(frequency_hz, dtype=float))[:, None]
    wd = w * np.sqrt(1 - z * z)
    g = a * np.exp(z * w * t)
    v = np.exp(-z * w[:, 0] * t.max()) * np.hypot((g * np.cos(wd * t)).sum(1), (g * np.sin(wd * t)).sum(1))
    return v if np.ndim(frequency_hz) else float(v[0])
