"""Figures of the bearing formulas of chapter 7: ISO 281's f_c table and the equivalent loads (notebook 07).

Each function draws one figure and returns the :class:`matplotlib.figure.Figure`; the notebook saves it with
:func:`bitlab.plotting.save_figure`. The life / safety-factor figure of chapter 8 is in :mod:`.plots`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..checks import check_int, check_positive, check_real
from .rating import equivalent_dynamic_load_n, equivalent_static_load_n, fc_factor, fc_table

__all__ = ["equivalent_loads_figure", "equivalent_load_curves", "fc_table_figure"]


def fc_table_figure(bearings: dict):
    """ISO 281's f_c (its Table 9) against gamma, with the given bearings marked (cf. thesis eqs. 8-6, 8-7).

    Parameters
    ----------
    bearings : dict
        {name: :class:`~bitlab.bearings.rating.TaperedRollerBearing`}, e.g. Table 8-4's
        (:func:`bitlab.bearings.design.thesis_bearings`); each is drawn at its gamma = D cos(alpha) / d_m
        (eq. 8-7, dimensionless) and f_c(gamma).

    Returns
    -------
    matplotlib.figure.Figure
        One axes: the table as a line (first line) and one marker per bearing.
    """
    g, fc = fc_table()
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(g, fc, "o-", ms=3, label="ISO 281 Table 9")
    for name, b in bearings.items():
        ax.plot(b.gamma, fc_factor(b.gamma), "s", ms=8, label=f"{name} bearing: $\\gamma$ = {b.gamma:.3f}")
    ax.set_xlabel(r"$\gamma = D\cos\alpha\,/\,d_m$ (–)")
    ax.set_ylabel(r"$f_c$ (ISO 281, N and mm units)")
    ax.legend(fontsize=7)
    return fig


def equivalent_load_curves(contact_angle_deg: float, max_ratio: float = 2.0, points: int = 201):
    """Dynamic and static equivalent loads relative to the radial load, against F_a / F_r (Tables 7-1, 7-2).

    Parameters
    ----------
    contact_angle_deg : float
        Contact angle alpha, degrees, in (0, 90).
    max_ratio : float
        Largest load ratio F_a / F_r (dimensionless), > 0.
    points : int
        Number of ratios from 0 to ``max_ratio``, >= 2.

    Returns
    -------
    tuple of numpy.ndarray
        (ratio, P / F_r, P_0 / F_r), all dimensionless: eq. (8-9) with Table 7-1 and Table 7-2 at F_r = 1.
    """
    angle = check_real("contact_angle_deg", contact_angle_deg, lo=0.0, hi=90.0, lo_open=True, hi_open=True)
    ratio = np.linspace(0, check_positive("max_ratio", max_ratio), check_int("points", points, lo=2))
    p = np.array([equivalent_dynamic_load_n(1.0, r, angle) for r in ratio])
    p0 = np.array([equivalent_static_load_n(1.0, r, angle) for r in ratio])
    return ratio, p, p0


def equivalent_loads_figure(contact_angle_deg: float, max_ratio: float = 2.0):
    """The curves of :func:`equivalent_load_curves` with the limit e = 1.5 tan(alpha) of Table 7-1 (dotted).

    Parameters
    ----------
    contact_angle_deg : float
        Contact angle alpha, degrees (the thesis's cup angle, Table 8-4, for notebook 07).
    max_ratio : float
        Largest load ratio F_a / F_r on the axis (dimensionless).

    Returns
    -------
    matplotlib.figure.Figure
        One axes: dynamic P / F_r (first line), static P_0 / F_r (second) and the vertical line at e.
    """
    ratio, p, p0 = equivalent_load_curves(contact_angle_deg, max_ratio)
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(ratio, p, label=r"dynamic $P/F_r$ (Table 7-1)")
    ax.plot(ratio, p0, label=r"static $P_0/F_r$ (Table 7-2)")
    ax.axvline(1.5 * np.tan(np.deg2rad(contact_angle_deg)), color="0.5", ls=":",
               label=f"$e = 1.5\\tan {contact_angle_deg:g}°$")
    ax.set_xlabel(r"load ratio $F_a/F_r$ (–)")
    ax.set_ylabel(r"equivalent load / $F_r$ (–)")
    ax.legend(fontsize=7)
    return fig
