"""Figures of impulse responses (thesis section 3.6; notebook 03).

The MDOF energies after an impulse are drawn by :func:`bitlab.vibration.plots.impulse_energy`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt

__all__ = ["sdof_figure"]


def sdof_figure(check):
    """Impulse response of an SDOF system by eq. 3-10 (line) and by modal superposition (circles).

    Parameters
    ----------
    check : bitlab.vibration.impulse_checks.SDOFCheck
        The check to draw.

    Returns
    -------
    matplotlib.figure.Figure
        Time in ms against displacement in nm per N s; every 25th modal sample is marked
        (cf. thesis Fig. 3-2).
    """
    fig, ax = plt.subplots(figsize=(6, 2.8))
    ax.plot(check.t_s * 1e3, check.x_sdof * 1e9, label="eq. 3-10")
    ax.plot(check.t_s[::25] * 1e3, check.x_modal[::25] * 1e9, "o", ms=3, label="bitlab modal")
    ax.set_xlabel(r"time $t$ (ms)")
    ax.set_ylabel(r"displacement $x$ (nm per N s)")
    ax.legend()
    ax.set_title(rf"SDOF impulse response, $\zeta$ = {100 * check.damping_ratio:g} %")
    return fig
