"""Figures of the finite-element drillstring models (thesis chapter 4; notebook 04).

Each function returns one Figure; the notebook saves it with :func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt

from ..plotting import draw_drillstring, panel_letters, plot_mode_shapes

__all__ = ["drillstring_models_figure", "mode_shapes_figure"]


def drillstring_models_figure(chevallier, new):
    """Chevallier's BHA (Table 4-1) and the thesis's new model (section 4.4) side by side, to scale in depth.

    Parameters
    ----------
    chevallier, new : bitlab.Drillstring
        Drawn in panels (a) and (b) by :func:`bitlab.plotting.draw_drillstring` (depth in m, tube widths x10).

    Returns
    -------
    matplotlib.figure.Figure
        Cf. thesis Figs. 4-1, 4-2.
    """
    fig, axes = plt.subplots(1, 2, figsize=(8, 5), sharey=True)
    draw_drillstring(axes[0], chevallier, "Chevallier's BHA as bitlab reads Table 4-1\n(light: drill pipe, dark: drill collar)")
    draw_drillstring(axes[1], new, "the thesis's new model (section 4.4)")
    panel_letters(axes, x=0.02)
    return fig


def mode_shapes_figure(drillstring, n_modes: int = 4, motions=("lateral", "torsional", "axial")):
    """The first mode shapes of each motion against depth (m), each scaled to unit maximum.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    n_modes : int
        Modes per panel (frequencies in Hz in the legends).
    motions : tuple of str
        One panel per motion; the lateral panel marks the stabiliser depths (dotted).

    Returns
    -------
    matplotlib.figure.Figure
        Cf. thesis Tables 6-1, 6-4, 6-7.
    """
    fig, axes = plt.subplots(1, len(motions), figsize=(11, 4), sharey=True)
    for ax, motion in zip(axes, motions):
        plot_mode_shapes(ax, drillstring.modal(motion), n_modes)
        ax.set_title(f"{motion} modes, new model")
        if motion == "lateral":
            for d in drillstring.stabiliser_depths_m:
                ax.axhline(d, color="tab:blue", lw=0.8, ls=":")
    panel_letters(axes)
    return fig
