"""Figures of the bearing half: ISO 281's f_c table and the equivalent loads (chapter 7, notebook 07), and the
searched designs' lives against the required static safety factor (section 8.5, notebook 08).

Each function draws one figure and returns the :class:`matplotlib.figure.Figure`; the notebook saves it with
:func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

from ..checks import check_int, check_positive, check_real
from ..defaults import BEARING_BIT_RPM, REQUIRED_LIFE_H
from ..plotting import describe_figure
from .design_tables import thesis_front_life_h, thesis_min_safety_factor
from .formulas import equivalent_dynamic_load_n, equivalent_static_load_n, fc_factor, fc_table

__all__ = ["equivalent_load_curves", "equivalent_loads_figure", "fc_table_figure", "life_vs_safety",
           "life_vs_safety_alt_text"]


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


def life_vs_safety(trade, thesis_life_h: float | None = None, thesis_min_s0: float | None = None,
                   required_h: float = REQUIRED_LIFE_H):
    """Front and back L10 lives of the searched designs against the required static safety factor (section 8.5).

    The thesis's design is feasible for every requirement up to its smaller achieved S0
    (``thesis_min_s0``), so it is drawn as a segment over that range of the required-S0 axis, not as a
    point at its achieved value.

    Parameters
    ----------
    trade : pandas.DataFrame
        As returned by :func:`bitlab.bearings.tradeoff.safety_tradeoff`: indexed by the required S0, with
        "front life (h)", "back life (h)" and optionally "best known front life (h)".
    thesis_life_h : float, optional
        Life of the thesis's front bearing, h; default :func:`~bitlab.bearings.design_tables.thesis_front_life_h`.
    thesis_min_s0 : float, optional
        Smaller static safety factor of the thesis's two bearings; default
        :func:`~bitlab.bearings.design_tables.thesis_min_safety_factor`.
    required_h : float
        The life requirement, h (section 8.2, :data:`bitlab.defaults.REQUIRED_LIFE_H`).

    Returns
    -------
    matplotlib.figure.Figure
        Log-scale lives (h) against the required S0: front (first line), best known front (if given), back,
        the thesis's segment, its end mark and the requirement.
    """
    thesis_life_h = thesis_front_life_h() if thesis_life_h is None else thesis_life_h
    thesis_min_s0 = thesis_min_safety_factor() if thesis_min_s0 is None else thesis_min_s0
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    x = trade.index.to_numpy(dtype=float)
    ax.plot(x, trade["front life (h)"], "o-", color="tab:red", label="front bearing, searched design")
    if "best known front life (h)" in trade:
        ax.plot(x, trade["best known front life (h)"], "-", color="tab:red", alpha=0.3, lw=4,
                label="front, best known at that $S_0$")
    ax.plot(x, trade["back life (h)"], "s--", color="tab:blue", label=f"back bearing (constraint $\\geq$ {required_h:g} h)")
    lo = min(x.min(), 1.0)
    ax.plot([lo, thesis_min_s0], [thesis_life_h] * 2, color="black", lw=2.2,
            label=f"thesis front bearing, {thesis_life_h:.0f} h\n(feasible for required $S_0 \\leq$ {thesis_min_s0:.2f})")
    ax.plot([thesis_min_s0], [thesis_life_h], "k|", ms=12, mew=2)
    ax.axhline(required_h, color="tab:red", ls=":", lw=1, label=f"{required_h:g} h requirement")
    ax.set_yscale("log")
    ax.set_xlabel(r"required static safety factor $S_{0,\min}$ (both bearings) (–)")
    ax.set_ylabel(f"$L_{{10}}$ life at {BEARING_BIT_RPM:g} rpm (h)")
    ax.legend(fontsize=7, loc="center", bbox_to_anchor=(0.55, 0.6))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.FuncFormatter(
        lambda v, _: f"{v:g}" if f"{v:g}"[0] in "2345" else ""))
    fig.tight_layout()
    return describe_figure(fig, life_vs_safety_alt_text(trade, thesis_life_h, thesis_min_s0, required_h))


def life_vs_safety_alt_text(trade, thesis_life_h: float, thesis_min_s0: float,
                            required_h: float = REQUIRED_LIFE_H) -> str:
    """Alt text of :func:`life_vs_safety`, generated from the trade-off it draws.

    Parameters
    ----------
    trade : pandas.DataFrame
        As for :func:`life_vs_safety` (lives in h, indexed by the required S0).
    thesis_life_h : float
        Life of the thesis's front bearing, h.
    thesis_min_s0 : float
        Smaller static safety factor of the thesis's bearings.
    required_h : float
        The life requirement, h.
    """
    drawn = trade[["front life (h)", "back life (h)"]].dropna()        # a requirement no design met is not drawn
    if drawn.empty:
        return (f"Log-scale plot of L10 life in hours against the required static safety factor: no searched design; "
                f"a black segment at the thesis's front-bearing life of {thesis_life_h:.0f} hours up to {thesis_min_s0:.2f}.")
    x = drawn.index.to_numpy(dtype=float)
    front, back = drawn["front life (h)"].to_numpy(dtype=float), drawn["back life (h)"].to_numpy(dtype=float)
    return (f"Log-scale plot of L10 life in hours at {BEARING_BIT_RPM:g} rpm against the required static safety "
            f"factor from {x.min():g} to {x.max():g}: the searched front bearing's life falls from "
            f"{front[0]:.0f} hours at {x[0]:g} to {front[-1]:.0f} hours at {x[-1]:g}; the back bearing's lies "
            f"between {back.min():.0f} and {back.max():.0f} hours, above the dotted {required_h:g}-hour "
            f"requirement; a black segment at the thesis's front-bearing life of {thesis_life_h:.0f} hours runs from "
            f"{min(x.min(), 1.0):g} to {thesis_min_s0:.2f}.")
