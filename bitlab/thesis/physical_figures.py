"""The figure of the physical model's verdict map (notebook 11), returning a matplotlib Figure (floor 4)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..defaults import MOTIONS
from ..plotting import fmt_pct, panel_letters
from ..vibration.contact import ASSUMED_PENETRATION_M, REFERENCE_RPM, contact_duration_s
from .physical_study import PAYOFF_PCT

__all__ = ["duration_map_figure", "duration_map_alt_text"]

_SCATTER_COLOURS = {0.0: "#1b4f72", 5.0: "#2e86c1", 10.0: "#85c1e9"}   # one hue, darker = less scatter
_INSERT_STYLES = {6: ("-", "o"), 20: ("--", "s")}


def duration_map_figure(table, rpm: float = REFERENCE_RPM):
    """Reduction (%) of the physical model's optimum against the contact duration (ms), one panel per motion.

    Lines: insert counts (solid 6, dashed 20); colours: scatter level (darker = less); grey below
    :data:`bitlab.thesis.physical_study.PAYOFF_PCT` (does not pay off); dotted: the model's default duration.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`bitlab.thesis.physical_study.duration_map`'s table.
    rpm : float, default 110
        The speed of the map (rpm, the title).
    """
    motions = [m for m in MOTIONS if m in set(table["motion"])]
    fig, axes = plt.subplots(1, len(motions), figsize=(4.0 * len(motions), 3.6), sharey=True, squeeze=False)
    lo = min(0.0, float(table["reduction (%)"].min()) - 5.0)
    for ax, motion in zip(axes[0], motions):
        sub = table[table["motion"] == motion]
        for (n, lvl), grp in sub.groupby(["inserts", "scatter (%)"]):
            ls, mk = _INSERT_STYLES.get(int(n), ("-.", "^"))
            g = grp.sort_values("duration (ms)")
            ax.plot(g["duration (ms)"], g["reduction (%)"], ls=ls, marker=mk, ms=4, lw=1.3,
                    color=_SCATTER_COLOURS.get(float(lvl), "0.4"), label=f"{int(n)} inserts, scatter {lvl:g} %")
        ax.axhspan(lo, PAYOFF_PCT, color="0.9", zorder=0)
        ax.axvline(1e3 * contact_duration_s(rpm, ASSUMED_PENETRATION_M), color="0.3", ls=":", lw=0.9)
        ax.set_xscale("log")
        ticks = np.round(np.sort(sub["duration (ms)"].unique()), 1)
        ax.set_xticks(ticks)
        ax.set_xticklabels([f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.set_xlabel("contact duration $d$ (ms)")
        ax.set_title(motion, fontsize=10)
        ax.set_ylim(lo, 100.0)
    axes[0, 0].set_ylabel("reduction against the even row (%)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="lower center", ncol=len(labels), frameon=False)
    panel_letters(axes[0])
    fig.suptitle(f"Uneven spacing on the physical model at {rpm:g} rpm across the plausible contact durations "
                 f"(grey: below {PAYOFF_PCT:g} %, does not pay off)", fontsize=9)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig


def duration_map_alt_text(table, verdicts) -> str:
    """Alt text of :func:`duration_map_figure` generated from the data it shows.

    Parameters
    ----------
    table : pandas.DataFrame
        The duration map.
    verdicts : pandas.DataFrame
        :func:`bitlab.thesis.physical_study.payoff_verdicts` of it.
    """
    d = table["duration (ms)"]
    parts = [f"{r.motion} {r.inserts} inserts: {r.verdict} (worst {fmt_pct(r._3)} %, best {fmt_pct(r._4)} %)"
             for r in verdicts.itertuples()]
    return (f"Reduction of the optimum against the even row versus contact duration from {d.min():.1f} to "
            f"{d.max():.1f} ms, per motion, for 0, 5 and 10 % scatter: " + "; ".join(parts) + ".")
