"""Figures of the bearing design: life against the required static safety factor (section 8.5, notebook 08)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import matplotlib.ticker

from ..defaults import BEARING_BIT_RPM, REQUIRED_LIFE_H
from ..plotting import describe_figure
from .design_tables import thesis_front_life_h, thesis_min_safety_factor

__all__ = ["life_vs_safety", "life_vs_safety_alt_text"]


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
