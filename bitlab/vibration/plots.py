"""Figures of the vibration half that need its physics (the cone period of eq. 4-1)."""
from __future__ import annotations

from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s

__all__ = ["plot_build_up"]


def plot_build_up(ax, energy_model, rows: dict, rpm: float, seconds: float = 60.0, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
    """Per-revolution RMS of total energy from rest for each named row (dict name -> angles)."""
    revs = max(2, int(seconds / cone_period_s(rpm, cone_to_bit_ratio)))
    for name, angles in rows.items():
        b = energy_model.build_up(angles, rpm, cone_to_bit_ratio, revolutions=revs)
        ax.plot(b.t_end, b.rms, label=f"{name}: {b.steady_rms:.3g} J")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("RMS of total energy (J)")
    ax.legend(fontsize=7)
    return ax
