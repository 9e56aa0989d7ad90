"""The figure of one optimisation run (notebooks 05 and 05a): build-up from rest and the rows on the cone.

Not saved by the notebooks (a parameterised run would overwrite the compendium's figures).
"""
from __future__ import annotations

import matplotlib.pyplot as plt

from ..plotting import panel_letters, polar_row
from .excitation import DEFAULT_CONE_TO_BIT_RATIO
from .plots import plot_build_up

__all__ = ["row_comparison_figure"]


def row_comparison_figure(energy_model, rows: dict, rpm: float, seconds: float = 5.0,
                          cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, title: str = "",
                          point_impulse: bool = True):
    """(a) RMS of the total energy per cone revolution from rest for each row; (b) the rows around the cone.

    Parameters
    ----------
    energy_model : bitlab.vibration.steady.SteadyEnergy
        The closed-form model of one motion (:func:`bitlab.vibration.energy.energy_model`).
    rows : dict
        Label -> insert angles (deg); the first row is drawn grey inside the others on the polar axis.
    rpm : float
        Bit speed (rpm) of the build-up.
    seconds : float
        Time from rest (s).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution.
    title : str
        Title of panel (a).
    point_impulse : bool
        False for a contact-pulse model: the build-up from rest is computed for point impulses only, so
        panel (a) says so instead.

    Returns
    -------
    matplotlib.figure.Figure
        Panel (a): time (s) against E_rms (J), legends with the steady values (cf. thesis Figs. 5-4 to 5-9,
        6-1 to 6-6); panel (b): polar axis of the insert angles.
    """
    fig = plt.figure(figsize=(10, 3.6))
    ax1 = fig.add_subplot(1, 2, 1)
    if point_impulse:
        plot_build_up(ax1, energy_model, rows, rpm, seconds=seconds, cone_to_bit_ratio=cone_to_bit_ratio)
    else:
        ax1.text(0.5, 0.5, "build-up from rest: point impulses only", ha="center", transform=ax1.transAxes)
    ax1.set_title(title)
    ax2 = fig.add_subplot(1, 2, 2, projection="polar")
    for i, (label, angles) in enumerate(rows.items()):
        if i == 0:
            polar_row(ax2, angles, label, color="0.6", radius=0.8)
        else:
            polar_row(ax2, angles, label, color="tab:red" if i == 1 else f"C{i}")
    ax2.legend(fontsize=7, loc="lower right")
    panel_letters([ax1, ax2])
    return fig
