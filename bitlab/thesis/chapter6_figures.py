"""The figures of notebooks 06, 06a and 06b (thesis chapter 6): build-ups, optimum rows, the cross-speed heat
map, optimiser comparison, converged model.

Every function returns a :class:`matplotlib.figure.Figure`; the notebooks save it with
:func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.colors
import matplotlib.lines
import matplotlib.patches
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..fe.models import thesis_drillstring
from ..plotting import describe_figure, fmt_pct, panel_letters, polar_row
from ..vibration.energy import energy_model
from ..vibration.excitation import cone_period_s, even_row
from ..vibration.figures import energy_vs_time
from . import chapter6 as c6
from .chapter6_tables import CROSS_SPEED_SOURCES

__all__ = ["CONVERGED_CLIP_PCT", "CONVERGED_COLORS", "CROSS_SPEED_CLIP_PCT", "CROSS_SPEED_TITLES", "METHOD_COLORS",
           "METHOD_NAMES", "METHOD_STYLES", "converged_alt_text", "converged_figure", "cross_speed_alt_text",
           "cross_speed_counts", "cross_speed_figure", "method_comparison_alt_text", "optimum_rows_alt_text",
           "ZERO_BAR_PCT", "energy_vs_time_figure", "method_comparison_figure",
           "optimum_rows_figure"]

#: colours of the optimisers in :func:`method_comparison_figure`
METHOD_COLORS = {"ga": "tab:blue", "de": "tab:orange", "msl": "tab:green", "polish": "tab:olive",
                 "best": "tab:purple", "vnd": "tab:red"}
#: the optimisers in words (:func:`bitlab.optimise_row`'s ``method``; "msl" is the stored name of "polish")
METHOD_NAMES = {"ga": "GA (the thesis's search)", "de": "differential evolution",
                "msl": "multi-start SLSQP", "polish": "multi-start SLSQP",
                "best": "GA, then DE, then SLSQP (default)", "vnd": "variable-neighbourhood descent"}
#: line styles: "best" (which begins as the GA) wide and pale underneath, the GA dashed with markers on top
METHOD_STYLES = {"best": dict(lw=3.2, alpha=0.55, zorder=2), "ga": dict(lw=1.2, ls="--", marker="o", ms=2.5, zorder=5),
                 "de": dict(lw=1.3, ls="-.", zorder=3), "msl": dict(lw=1.3, ls=":", zorder=3),
                 "polish": dict(lw=1.3, ls=":", zorder=3), "vnd": dict(lw=1.5, zorder=4)}


def energy_vs_time_figure(motion: str, optima: dict, drillstring=None):
    """Build-up from rest of the even row, the thesis's row and bitlab's optimum for the six single-speed
    cases of ``motion`` (the equivalents of thesis Figs. 6-1 to 6-6; :func:`bitlab.vibration.figures.energy_vs_time`).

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
    """One polar panel per case: bitlab's optimum row (red) against the even row (grey), titled in words with the
    motion, inserts and speeds and the reduction (:func:`bitlab.thesis.chapter6.evaluate_pattern`, %) with the
    tables' sign (a reduction is positive, "+62.7 %").

    Parameters
    ----------
    optima : dict
        {Case: RowOptimum or angles (degrees)}.
    """
    fig, axes = plt.subplots(3, 8, figsize=(17, 7.0), subplot_kw={"projection": "polar"})
    reductions = {}
    for ax, (c, opt) in zip(axes.ravel(), optima.items()):
        a = c6.optimum_angles(opt)
        polar_row(ax, even_row(c.n_inserts), color="0.7", radius=0.8)
        polar_row(ax, a, color="tab:red")
        reductions[c.label] = c6.evaluate_pattern(c, a)
        ax.set_title(f"{c.label}\nreduction {fmt_pct(reductions[c.label], 1, sign=True)} %", fontsize=7)
        ax.set_xticks([])
    for ax in axes.ravel()[len(optima):]:
        ax.set_visible(False)
    fig.suptitle("bitlab's optimum rows (red, outer circle) against the even row (grey, inner circle); "
                 "reduction of the RMS energy against the even row", fontsize=10)
    fig.tight_layout(h_pad=2.5)
    return describe_figure(fig, optimum_rows_alt_text(reductions), values=[len(reductions)])


def optimum_rows_alt_text(reductions: dict) -> str:
    """Alt text of :func:`optimum_rows_figure`, generated from its reductions.

    Parameters
    ----------
    reductions : dict
        {case label: reduction (%)}, in the order drawn.
    """
    v = np.array(list(reductions.values()), dtype=float)
    lo, hi = min(reductions, key=reductions.get), max(reductions, key=reductions.get)
    return (f"A grid of {len(reductions)} small polar plots, one per case: the even row's inserts as grey dots "
            "evenly spaced on an inner circle, bitlab's optimum as red dots irregularly spaced on an outer circle. "
            f"Reductions against the even row from {fmt_pct(v.min(), 1, sign=True)} % ({lo}) to "
            f"{fmt_pct(v.max(), 1, sign=True)} % ({hi}): "
            + "; ".join(f"{k} {fmt_pct(x, 1, sign=True)} %" for k, x in reductions.items()) + ".")


def method_comparison_figure(table: pd.DataFrame, reference: dict | None = None):
    """Best reduction against objective evaluations, one panel per case of ``table``
    (:func:`bitlab.thesis.method_comparison.comparison_runs` columns): median over seeds (line) and the
    min-max band; ``reference`` {case label: best-known reduction (%)} draws a dashed line.

    The methods are named in words (:data:`METHOD_NAMES`) and drawn in :data:`METHOD_STYLES`: "best" (which
    starts as the GA) wide and pale underneath, the GA dashed with markers on top, so neither hides the
    other; the y-axis runs from below every run's first value to above the best known.

    Parameters
    ----------
    table : pandas.DataFrame
        Runs of :func:`bitlab.thesis.method_comparison.comparison_runs` (evaluations, best reduction in %).
    reference : dict or None
        {case label: best-known reduction (%)} drawn as a dashed line.
    """
    labels = list(dict.fromkeys(table["case"]))
    fig, axes = plt.subplots(1, len(labels), figsize=(5.2 * len(labels), 3.8), squeeze=False)
    finals = {}
    for ax, label in zip(axes[0], labels):
        sub = table[table["case"] == label]
        for method in dict.fromkeys(sub["method"]):
            m = sub[sub["method"] == method].pivot_table(index="evaluations", columns="seed",
                                                          values="best_reduction_pct", dropna=False)
            style = dict(METHOD_STYLES.get(method, {}))
            color = style.pop("color", METHOD_COLORS.get(method))
            ax.fill_between(m.index, m.min(axis=1), m.max(axis=1), color=color, alpha=0.12, lw=0,
                            zorder=style.get("zorder", 3) - 1)
            med = m.median(axis=1)
            ax.semilogx(m.index, med, color=color, label=METHOD_NAMES.get(method, method), **style)
            if med.notna().any():
                finals[(label, method)] = float(med.dropna().iloc[-1])
        top = float(np.nanmax(sub["best_reduction_pct"]))
        if reference and label in reference:
            ax.axhline(reference[label], color="k", ls="--", lw=0.8, label="best known row")
            top = max(top, reference[label])
        low = float(np.nanmin(sub["best_reduction_pct"]))
        pad = 0.04 * (top - low) + 0.5
        ax.set_ylim(low - pad, top + pad)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("objective evaluations (–)")
        ax.set_ylabel("best reduction so far (%)")
    handles, names = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, names, fontsize=7, loc="lower center", ncol=3, frameon=False)
    panel_letters(axes[0])
    fig.tight_layout(rect=(0, 0.13, 1, 1))
    return describe_figure(fig, method_comparison_alt_text(table, finals, reference))


def method_comparison_alt_text(table: pd.DataFrame, finals: dict, reference: dict | None = None) -> str:
    """Alt text of :func:`method_comparison_figure`, generated from the runs it draws.

    Parameters
    ----------
    table : pandas.DataFrame
        The runs (reductions in %).
    finals : dict
        {(case label, method): the median's last value (%)}.
    reference : dict or None
        {case label: best-known reduction (%)}.
    """
    labels = list(dict.fromkeys(table["case"]))
    ev = table["evaluations"]
    parts = []
    for label in labels:
        ends = sorted(((v, m) for (c, m), v in finals.items() if c == label), reverse=True)
        text = f"{label}: final medians " + ", ".join(f"{METHOD_NAMES.get(m, m)} {v:.1f} %" for v, m in ends)
        if reference and label in reference:
            text += f" (best known row {reference[label]:.1f} %)"
        parts.append(text)
    return (f"{len(labels)} panels of the best reduction in per cent found so far against objective evaluations "
            f"from {ev.min():.0f} to {ev.max():.0f} on a logarithmic axis, median of the seeds as a line and "
            "their range as a band, per method. " + "; ".join(parts) + ".")


#: Lower end of :func:`converged_figure`'s reduction axis (%): bars below it are drawn to it and labelled with
#: their value, so one -235 % bar does not squash the other 100 bars.
CONVERGED_CLIP_PCT = -60.0
#: A bar of :func:`converged_figure` shorter than this (%, rounds to 0 %) is marked on the zero line and labelled "0".
ZERO_BAR_PCT = 0.5
#: Colours of :func:`converged_figure`: one hue per model (blue: the thesis model, orange: the converged model),
#: light for the thesis's row and dark for bitlab's optimum; grey for the thesis's claim.
CONVERGED_COLORS = {"claim": "0.6", ("thesis row", "thesis model"): "#9ecae1",
                    ("bitlab optimum", "thesis model"): "#2171b5", ("thesis row", "converged model"): "#fdae6b",
                    ("bitlab optimum", "converged model"): "#d94801"}


def _converged_colour(col: str, k: int):
    if col.startswith("claim"):
        return CONVERGED_COLORS["claim"]
    return next((c for key, c in CONVERGED_COLORS.items() if isinstance(key, tuple) and all(w in col for w in key)),
                f"C{k}")


def _converged_bars(ax, x, values, width, colour, lo):
    """One column's bars: clipped at ``lo`` (value printed), near-zero ones marked on the zero line."""
    shown = np.maximum(values, lo)
    bars = ax.bar(x, shown, width, color=colour, edgecolor="0.25", linewidth=0.3)
    for xi, v, bar in zip(x, values, bars):
        if v < lo:
            bar.set_hatch("////")
            ax.text(xi, lo + 2.0, f"{v:.0f} %", rotation=90, ha="center", va="bottom", fontsize=7,
                    bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none"))
        elif abs(v) < ZERO_BAR_PCT:
            ax.plot([xi], [0.0], "o", ms=3.5, mfc=colour, mec="0.1", mew=0.6, zorder=4)
            ax.text(xi, 2.0, "0", ha="center", va="bottom", fontsize=5.5)


def converged_figure(table: pd.DataFrame):
    """Per motion, per case: the thesis's claim, its row and bitlab's optimum on the thesis model and on the
    converged model (:func:`bitlab.thesis.converged.five_way_table`), as grouped bars of reduction (%).

    Colours :data:`CONVERGED_COLORS` (one hue per model, legend once); a bar that rounds to 0 % (below
    :data:`ZERO_BAR_PCT`) is a marker on the zero line labelled "0"; the axis is clipped at
    :data:`CONVERGED_CLIP_PCT` (a hatched bar reaching it carries its value). The alt text is generated from
    the table (:func:`converged_alt_text`).

    Parameters
    ----------
    table : pandas.DataFrame
        Index with levels "motion", "inserts", "speeds"; columns reductions (%).
    """
    motions = list(dict.fromkeys(table.index.get_level_values("motion")))
    fig, axes = plt.subplots(len(motions), 1, figsize=(11, 2.6 * len(motions)), squeeze=False, sharey=True)
    cols = list(table.columns)
    width = 0.8 / len(cols)
    values = table.to_numpy(dtype=float)
    lo = CONVERGED_CLIP_PCT if np.nanmin(values) < CONVERGED_CLIP_PCT else min(float(np.nanmin(values)), 0.0) - 8.0
    hi = max(float(np.nanmax(values)), 0.0) + 8.0
    for ax, motion in zip(axes[:, 0], motions):
        sub = table.xs(motion, level="motion")
        x = np.arange(len(sub))
        for k, col in enumerate(cols):
            _converged_bars(ax, x + (k - (len(cols) - 1) / 2) * width, sub[col].to_numpy(dtype=float), width,
                            _converged_colour(col, k), lo)
        ax.set_xticks(x, [f"{n} @ {s}" for n, s in zip(sub.index.get_level_values("inserts"),
                                                       sub.index.get_level_values("speeds"))], fontsize=8)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylim(lo, hi)
        ax.set_title(motion, fontsize=9)
        ax.set_ylabel("reduction (%)")
    axes[-1, 0].set_xlabel("inserts @ bit speed (rpm)")
    handles = [matplotlib.patches.Patch(fc=_converged_colour(c, k), ec="0.25", lw=0.3, label=c)
               for k, c in enumerate(cols)]
    handles.insert(1, matplotlib.lines.Line2D([], [], ls="none", marker="o", ms=3.5, mfc="white", mec="0.1",
                                              label=f"on the zero line: 0 % (|reduction| < {ZERO_BAR_PCT:g} %)"))
    if np.nanmin(values) < lo:
        handles.append(matplotlib.patches.Patch(fc="white", ec="0.25", hatch="////",
                                                label=f"hatched: below {lo:.0f} %, value printed"))
    fig.legend(handles=handles, fontsize=7, ncol=4, loc="upper center", frameon=False)
    panel_letters(axes[:, 0])
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return describe_figure(fig, converged_alt_text(table, lo), values=[len(table), lo, ZERO_BAR_PCT])


def converged_alt_text(table: pd.DataFrame, clip_pct: float = CONVERGED_CLIP_PCT) -> str:
    """Alt text of :func:`converged_figure`, generated from ``table`` (reductions in %).

    Parameters
    ----------
    table : pandas.DataFrame
        As for :func:`converged_figure`.
    clip_pct : float
        The axis' lower end (%).
    """
    motions = list(dict.fromkeys(table.index.get_level_values("motion")))
    values = table.to_numpy(dtype=float)
    parts = [f"{len(motions)} bar charts of reduction against the even row in per cent, one per motion "
             f"({', '.join(motions)}), {len(table.columns)} bars per case for {len(table)} cases"]
    for col in table.columns:
        v = table[col].to_numpy(dtype=float)
        zero = int(np.sum(np.abs(v) < ZERO_BAR_PCT))
        parts.append(f"{col.replace(' (%)', '')}: from {fmt_pct(np.nanmin(v))} to {fmt_pct(np.nanmax(v))} %, "
                     f"median {fmt_pct(np.nanmedian(v))} %" + (f", 0 % in {zero} case{'s' if zero > 1 else ''} (marked on the zero line)"
                                                               if zero else ""))
    low = values < clip_pct
    if low.any():
        parts.append(f"{int(low.sum())} bars below the axis end at {clip_pct:.0f} % are hatched and carry their "
                     f"values, down to {fmt_pct(np.nanmin(values))} %")
    return "; ".join(parts) + "."


#: Colour limit of :func:`cross_speed_figure` (%): a larger change is drawn in the end colour and printed.
CROSS_SPEED_CLIP_PCT = 100.0
#: Panel titles of :func:`cross_speed_figure`, one per column of :func:`bitlab.thesis.chapter6_tables.cross_speed_data`.
CROSS_SPEED_TITLES = dict(zip(CROSS_SPEED_SOURCES, ("thesis, as published", "thesis row in bitlab's model",
                                                    "bitlab's optimum")))


def _cross_groups(data: pd.DataFrame) -> list:
    """(group title, sub-table) of the single-speed and the multi-speed optima of ``data``."""
    multi = data.index.get_level_values("optimised for").str.contains("/")
    return [(t, data[m]) for t, m in (("single-speed optima", ~multi), ("multi-speed optima", multi)) if m.any()]


def _cross_panel(ax, sub: pd.DataFrame, column: str, norm, cmap):
    """One heat map: a row per optimum, a column per speed applied, every cell printed; design cells framed."""
    speeds = list(dict.fromkeys(sub.index.get_level_values("applied at (rpm)")))
    keys = list(dict.fromkeys(k[:4] for k in sub.index))
    values = sub[column].to_numpy(dtype=float).reshape(len(keys), len(speeds))
    design = sub["design speed"].to_numpy(dtype=bool).reshape(len(keys), len(speeds))
    image = ax.imshow(np.ma.masked_invalid(values), cmap=cmap, norm=norm, aspect="auto", interpolation="nearest")
    for (i, j), v in np.ndenumerate(values):
        dark = np.isfinite(v) and abs(v) > 0.6 * CROSS_SPEED_CLIP_PCT
        ax.text(j, i, "—" if np.isnan(v) else fmt_pct(v), ha="center", va="center", fontsize=7,
                color="white" if dark else "black")
        if design[i, j] and not design.all():
            ax.add_patch(matplotlib.patches.Rectangle((j - 0.42, i - 0.36), 0.84, 0.72, fill=False, ec="k", lw=1.6))
    for i in range(3, len(keys), 3):                    # a line between the thesis's tables (three optima each)
        ax.axhline(i - 0.5, color="k", lw=0.8)
    ax.set_xticks(range(len(speeds)), [f"{s:g}" for s in speeds], fontsize=8)
    ax.set_yticks(range(len(keys)), [f"{t} {m} {n}, for {o}" for t, m, n, o in keys], fontsize=7)
    return image


def cross_speed_figure(data: pd.DataFrame):
    """Each optimum applied at every speed of its table, as heat maps of the change in RMS energy (%).

    The eight cross-speed tables of thesis chapter 6 in one figure: a column of panels per reading of
    :func:`bitlab.thesis.chapter6_tables.cross_speed_data` (published, the thesis's row in bitlab's model,
    bitlab's optimum), a row of panels for the single-speed and for the multi-speed optima; rows of a panel are
    the optima (table, motion, inserts, speed optimised for), columns the speed applied. The thesis's sign
    convention: negative (blue) is less energy than the even row at that speed. The colour is clipped at
    :data:`CROSS_SPEED_CLIP_PCT`; every cell prints its value; a framed cell is the speed the row was optimised for.

    Parameters
    ----------
    data : pandas.DataFrame
        :func:`bitlab.thesis.chapter6_tables.cross_speed_data`.
    """
    groups = _cross_groups(data)
    heights = [len(sub) // len(set(sub.index.get_level_values("applied at (rpm)"))) for _, sub in groups]
    fig, axes = plt.subplots(len(groups), len(CROSS_SPEED_SOURCES), figsize=(11, 1.3 + 0.27 * sum(heights)),
                             squeeze=False, gridspec_kw={"height_ratios": heights})
    norm = matplotlib.colors.Normalize(-CROSS_SPEED_CLIP_PCT, CROSS_SPEED_CLIP_PCT)
    cmap = plt.get_cmap("RdBu_r").with_extremes(bad="0.92")
    for row, (title, sub) in zip(axes, groups):
        for k, (ax, column) in enumerate(zip(row, CROSS_SPEED_SOURCES)):
            image = _cross_panel(ax, sub, column, norm, cmap)
            ax.set_title(f"{CROSS_SPEED_TITLES[column]}\n{title}", fontsize=8)
            if k:
                ax.set_yticklabels([])
    for ax in axes[-1]:
        ax.set_xlabel("applied at (rpm)", fontsize=8)
    fig.tight_layout(rect=(0, 0, 0.9, 1))
    bar = fig.colorbar(image, ax=axes.ravel().tolist(), extend="both", fraction=0.03, pad=0.02)
    bar.set_label("change in RMS energy against the even row (%); negative: less energy", fontsize=8)
    fig.text(0.01, 0.005, "framed: the speed the row was optimised for; —: not printed in the thesis", fontsize=7)
    counts = cross_speed_counts(data)
    return describe_figure(fig, cross_speed_alt_text(data), values=[len(groups) * len(CROSS_SPEED_SOURCES),
                                                                     *counts.values()])


def cross_speed_counts(data: pd.DataFrame) -> dict:
    """What :func:`cross_speed_figure` shows of bitlab's optima, counted from its data.

    Parameters
    ----------
    data : pandas.DataFrame
        :func:`bitlab.thesis.chapter6_tables.cross_speed_data`.

    Returns
    -------
    dict
        "optima", "single-speed", "multi-speed", "speeds" (per optimum), "single-speed worse elsewhere" (optima
        that raise the energy at one of their table's other speeds), "multi-speed lower everywhere".
    """
    bl = data[CROSS_SPEED_SOURCES[2]]
    per = bl.groupby(level=[0, 1, 2, 3], sort=False)
    multi = pd.Series({k: "/" in k[3] for k in per.groups})
    raises = per.apply(lambda s: bool((s > 0).any()))
    return {"optima": int(len(multi)), "single-speed": int((~multi).sum()), "multi-speed": int(multi.sum()),
            "speeds": int(per.size().max()), "single-speed worse elsewhere": int(raises[~multi].sum()),
            "multi-speed lower everywhere": int((~raises[multi]).sum())}


def cross_speed_alt_text(data: pd.DataFrame) -> str:
    """Alt text of :func:`cross_speed_figure`, generated from its data (changes in %).

    Parameters
    ----------
    data : pandas.DataFrame
        :func:`bitlab.thesis.chapter6_tables.cross_speed_data`.
    """
    n = cross_speed_counts(data)
    parts = [f"{len(_cross_groups(data)) * len(CROSS_SPEED_SOURCES)} heat maps of the change in RMS energy against "
             "the even row at the speed applied, in per cent, negative meaning less energy (the thesis's sign): "
             f"{n['optima']} optima ({n['single-speed']} single-speed and {n['multi-speed']} multi-speed) as rows, "
             f"each applied at the {n['speeds']} speeds of its table as columns, blue for less and red for more "
             f"energy, the colour clipped at {CROSS_SPEED_CLIP_PCT:.0f} %"]
    for column in CROSS_SPEED_SOURCES:
        v = data[column].to_numpy(dtype=float)
        parts.append(f"{CROSS_SPEED_TITLES[column]}: from {fmt_pct(np.nanmin(v))} to {fmt_pct(np.nanmax(v))} %")
    parts.append(f"bitlab's single-speed optima raise the energy at another speed of their table in "
                 f"{n['single-speed worse elsewhere']} of {n['single-speed']}, its multi-speed optima lower it at "
                 f"every speed in {n['multi-speed lower everywhere']} of {n['multi-speed']}")
    return "; ".join(parts) + "."
