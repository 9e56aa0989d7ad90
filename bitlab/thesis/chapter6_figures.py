"""The figures of notebook 06 (thesis chapter 6): build-ups, optimum rows, optimiser comparison, converged model.

Every function returns a :class:`matplotlib.figure.Figure`; notebook 06 saves it with
:func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..fe.models import thesis_drillstring
from ..plotting import panel_letters, polar_row
from ..vibration.energy import energy_model
from ..vibration.excitation import cone_period_s, even_row
from ..vibration.plots import energy_vs_time
from . import chapter6 as c6

__all__ = ["METHOD_COLORS", "converged_figure", "energy_vs_time_figure", "method_comparison_figure",
           "optimum_rows_figure"]

#: colours of the optimisers in :func:`method_comparison_figure`
METHOD_COLORS = {"ga": "tab:blue", "de": "tab:orange", "msl": "tab:green", "polish": "tab:olive",
                 "best": "tab:purple", "vnd": "tab:red"}


def energy_vs_time_figure(motion: str, optima: dict, drillstring=None):
    """Build-up from rest of the even row, the thesis's row and bitlab's optimum for the six single-speed
    cases of ``motion`` (the equivalents of thesis Figs. 6-1 to 6-6; :func:`bitlab.vibration.plots.energy_vs_time`).

    Parameters
    ----------
    motion : str
        "lateral", "torsional" or "axial".
    optima : dict
        {Case: RowOptimum or angles (degrees)} of bitlab's optima.
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).
    """
    m = energy_model(drillstring or thesis_drillstring(), motion, 0.01)
    panels = []
    for c in (c for c in c6.cases() if c.motion == motion and c.pattern != "60-75-90"):
        rpm = c.rpms[0]
        revs = int((60.0 if motion == "lateral" else 20.0) / cone_period_s(rpm))
        builds = {label: m.build_up(a, rpm, revolutions=revs) for label, a in
                  (("even row", even_row(c.n_inserts)), ("thesis row (bitlab model)", c6.thesis_pattern(c)),
                   ("bitlab optimum", c6.optimum_angles(optima[c])))}
        panels.append((f"{motion}, {c.n_inserts} inserts, {rpm:g} rpm", builds))
    return energy_vs_time(panels)


def optimum_rows_figure(optima: dict):
    """One polar panel per case: bitlab's optimum row (red) against the even row (grey), titled with the
    motion, inserts, speeds and the reduction (:func:`bitlab.thesis.chapter6.evaluate_pattern`, %)."""
    fig, axes = plt.subplots(3, 8, figsize=(16, 6.5), subplot_kw={"projection": "polar"})
    for ax, (c, opt) in zip(axes.ravel(), optima.items()):
        a = c6.optimum_angles(opt)
        polar_row(ax, even_row(c.n_inserts), color="0.7", radius=0.8)
        polar_row(ax, a, color="tab:red")
        ax.set_title(f"{c.motion[:3]} {c.n_inserts} {c.pattern}\n-{c6.evaluate_pattern(c, a):.0f} %", fontsize=7)
        ax.set_xticks([])
    fig.suptitle("bitlab's optimum rows (red) against the even row (grey)", fontsize=10)
    return fig


def method_comparison_figure(table: pd.DataFrame, reference: dict | None = None):
    """Best reduction against objective evaluations, one panel per case of ``table``
    (:func:`bitlab.thesis.method_comparison.comparison_runs` columns): median over seeds (line) and the
    min-max band; ``reference`` {case label: best-known reduction (%)} draws a dashed line.

    Parameters
    ----------
    table : pandas.DataFrame
        Runs of :func:`bitlab.thesis.method_comparison.comparison_runs` (evaluations, best reduction in %).
    reference : dict or None
        {case label: best-known reduction (%)} drawn as a dashed line.
    """
    labels = list(dict.fromkeys(table["case"]))
    fig, axes = plt.subplots(1, len(labels), figsize=(5.2 * len(labels), 3.8), squeeze=False)
    for ax, label in zip(axes[0], labels):
        sub = table[table["case"] == label]
        for method in dict.fromkeys(sub["method"]):
            m = sub[sub["method"] == method].pivot_table(index="evaluations", columns="seed",
                                                          values="best_reduction_pct", dropna=False)
            color = METHOD_COLORS.get(method)
            ax.fill_between(m.index, m.min(axis=1), m.max(axis=1), color=color, alpha=0.15, lw=0)
            ax.semilogx(m.index, m.median(axis=1), color=color, lw=1.3, label=method)
        if reference and label in reference:
            ax.axhline(reference[label], color="k", ls="--", lw=0.8, label="best known")
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("objective evaluations (–)")
        ax.set_ylabel("best reduction so far (%)")
        ax.set_ylim(bottom=max(0.0, float(np.nanpercentile(sub["best_reduction_pct"], 5))))
        ax.legend(fontsize=7, loc="lower right")
    panel_letters(axes[0])
    fig.tight_layout()
    return fig


def converged_figure(table: pd.DataFrame):
    """Per motion, per case: the thesis's claim, its row and bitlab's optimum on the thesis model and on the
    converged model (:func:`bitlab.thesis.converged.five_way_table`), as grouped bars of reduction (%)."""
    motions = list(dict.fromkeys(table.index.get_level_values("motion")))
    fig, axes = plt.subplots(len(motions), 1, figsize=(11, 2.6 * len(motions)), squeeze=False)
    cols = list(table.columns)
    width = 0.8 / len(cols)
    for ax, motion in zip(axes[:, 0], motions):
        sub = table.xs(motion, level="motion")
        x = np.arange(len(sub))
        for k, col in enumerate(cols):
            ax.bar(x + (k - (len(cols) - 1) / 2) * width, sub[col].to_numpy(), width, label=col)
        ax.set_xticks(x, [f"{n} @ {s}" for n, s in zip(sub.index.get_level_values("inserts"),
                                                       sub.index.get_level_values("speeds"))], fontsize=8)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_title(motion, fontsize=9)
        ax.set_ylabel("reduction (%)")
    axes[-1, 0].set_xlabel("inserts @ bit speed (rpm)")
    axes[0, 0].legend(fontsize=7, ncol=len(cols), loc="upper left", bbox_to_anchor=(0.0, 1.35))
    panel_letters(axes[:, 0])
    fig.tight_layout()
    return fig
