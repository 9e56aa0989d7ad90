"""The figures of notebook 11 (chapter 11's studies), each returning a matplotlib Figure (floor 4).

Figure 11.1 energy against bit speed; 11.2 reductions under manufacturing errors; 11.3 mesh convergence on
both excitation models (the thesis's point impulse and the finite contact pulse); 11.4 the damping study on
both models. The notebook saves them with :func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..plotting import describe_figure, panel_letters
from ..vibration.contact import DEFAULT_PULSE_S

__all__ = ["speed_map_figure", "tolerance_figure", "INSERT_COLORS", "mesh_models_figure", "MODEL_STYLES",
           "damping_models_figure"]


def speed_map_figure(study):
    """Figure 11.1: RMS energy (J, log) of each row of ``study`` (:class:`bitlab.thesis.chapter11.SpeedBandStudy`)
    against bit speed (rpm); the even row black; dotted: the even row's resonances (1st and 2nd harmonic of
    N x cone speed meeting a natural frequency); grey: the band.

    Parameters
    ----------
    study : bitlab.thesis.chapter11.SpeedBandStudy
        The speed map to draw.
    """
    fig, ax = plt.subplots(figsize=(9, 4))
    for col in study.energy:
        even = col == "even"
        ax.semilogy(study.energy.index, study.energy[col], lw=1.6 if even else 1.0, color="k" if even else None,
                    label=col)
    for r, _k, h in study.resonances:
        ax.axvline(r, color="tab:blue" if h == 1 else "tab:cyan", ls=":", lw=0.8)
    ax.axvspan(*study.band, color="0.9", zorder=0)
    ax.set_xlabel(r"bit speed $n_{\mathrm{bit}}$ (rpm)")
    ax.set_ylabel(r"RMS of total energy $E_{\mathrm{rms}}$ (J)")
    ax.set_title(f"{study.motion}, {study.n_inserts} inserts (dotted: even-row resonances, 1st and 2nd harmonic; "
                 "grey: band)", fontsize=9)
    ax.legend(fontsize=7)
    return fig


def tolerance_figure(under: dict, motion: str, n_inserts: int, rpm: float, tolerance_deg: float):
    """Figure 11.2: histograms (30 bins) of each design's reductions (%) under random angle errors.

    Parameters
    ----------
    under : dict
        {design: reductions (%)}, from :func:`bitlab.thesis.chapter11.tolerance_study`.
    motion : str
        Motion (title).
    n_inserts : int
        Inserts (title).
    rpm : float
        Bit speed, rpm (title).
    tolerance_deg : float
        Half-width of the errors, degrees (axis label).
    """
    fig, ax = plt.subplots(figsize=(6, 3.2))
    for name, values in under.items():
        ax.hist(values, bins=30, alpha=0.6, label=name)
    ax.set_xlabel(f"reduction under $\\pm${tolerance_deg:g}° angle errors (%)")
    ax.set_ylabel("error draws (–)")
    ax.set_title(f"{motion}, {n_inserts} inserts, {rpm:g} rpm", fontsize=9)
    ax.legend(fontsize=7)
    return fig


#: Colours of :func:`mesh_models_figure`: one per number of inserts, the same in both panels.
INSERT_COLORS = {20: "tab:red", 6: "tab:blue"}
#: Marker and line per excitation model in :func:`mesh_models_figure` (point impulse dashed squares, pulse solid
#: circles, the re-optimised point-impulse row dotted triangles).
MODEL_STYLES = {"point": dict(marker="s", ls="--"), "pulse": dict(marker="o", ls="-"),
                "re-optimised": dict(marker="^", ls=":")}


def _plot_distinct(ax, x, y, drawn: list, label: str, **style):
    """Plot (x, y); a series equal to one already drawn gets open, larger markers and says so in its label."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    same = [name for xd, yd, name in drawn if xd.shape == x.shape and np.allclose(xd, x)
            and np.allclose(yd, y, rtol=1e-3, atol=0.05)]
    if same:
        style.update(mfc="none", ms=8, mew=1.2)
        label += f" (coincides with: {same[0]})"
    ax.plot(x, y, lw=1.2, ms=style.pop("ms", 4.5), label=label, **style)
    drawn.append((x, y, label))


def mesh_models_figure(point_study, conv: dict, motion: str, rpm: float, pulse_s: float = DEFAULT_PULSE_S):
    """Figure 11.3, both models against the element count (log 2, ticks at the counts): (a) the even row's RMS
    energy relative to its 16-element value, point impulse (dashed squares) and contact pulse (solid circles),
    per number of inserts (one colour each, :data:`INSERT_COLORS`, in both panels); (b) the optimum's
    reduction (%): under the point impulse the 16-element optimum evaluated on each mesh and a row
    re-optimised there (``point_study``), under the pulse the optimum on each mesh (``conv``). A series that
    coincides with one drawn before it has open markers and says so in the legend.

    Parameters
    ----------
    point_study : pandas.DataFrame
        :func:`bitlab.thesis.studies.mesh_study` (index elements).
    conv : dict
        {inserts: :func:`bitlab.thesis.convergence.energy_mesh_convergence` table indexed by elements}; the first
        key is ``point_study``'s case.
    motion : str
        Motion (title).
    rpm : float
        Bit speed, rpm (title).
    pulse_s : float
        Contact duration of the pulse model, s (legend).
    """
    fig, ax = plt.subplots(1, 2, figsize=(10.5, 3.8))
    drawn = ([], [])
    colour = {n: INSERT_COLORS.get(int(n), f"C{k + 2}") for k, n in enumerate(conv)}
    for n, t in conv.items():
        ne = t.index.to_numpy()
        _plot_distinct(ax[0], ne, t["even_point_j"] / t["even_point_j"].iloc[0], drawn[0],
                       f"{n} inserts, point impulse", color=colour[n], **MODEL_STYLES["point"])
        _plot_distinct(ax[0], ne, t["even_pulse_j"] / t["even_pulse_j"].iloc[0], drawn[0],
                       f"{n} inserts, {pulse_s * 1e3:.1f} ms pulse", color=colour[n], **MODEL_STYLES["pulse"])
    ax[0].set_ylabel("even-row $E_{\\mathrm{rms}}$ / its 16-element value (–)")
    ax[0].set_title(f"the objective ({motion}, {rpm:g} rpm)", fontsize=9)
    n0 = next(iter(conv))
    _plot_distinct(ax[1], point_study.index, point_study["16-element optimum, reduction (%)"], drawn[1],
                   f"{n0} inserts, point: 16-element optimum", color=colour[n0], **MODEL_STYLES["point"])
    _plot_distinct(ax[1], point_study.index, point_study["re-optimised, reduction (%)"], drawn[1],
                   f"{n0} inserts, point: re-optimised", color=colour[n0], **MODEL_STYLES["re-optimised"])
    for n, t in conv.items():
        _plot_distinct(ax[1], t.index, t["reduction_pulse_pct"], drawn[1], f"{n} inserts, pulse: optimum",
                       color=colour[n], **MODEL_STYLES["pulse"])
    ax[1].set_ylabel("reduction against the even row (%)")
    ax[1].set_title("the optimum", fontsize=9)
    ticks = sorted({int(e) for t in conv.values() for e in t.index} | {int(e) for e in point_study.index})
    for a in ax:
        a.set_xscale("log", base=2)
        a.set_xticks(ticks, [str(e) for e in ticks])
        a.minorticks_off()
        a.set_xlabel(r"elements $n_e$ (–)")
        a.legend(fontsize=6)
    panel_letters(ax)
    fig.tight_layout()
    return describe_figure(fig, _mesh_alt_text(drawn, ticks, motion, rpm))


def _mesh_alt_text(drawn, ticks, motion: str, rpm: float) -> str:
    """Alt text of :func:`mesh_models_figure` from the series it drew."""
    def series(items, digits):
        return "; ".join(f"{name}: from {y[0]:.{digits}f} at {x[0]:.0f} to {y[-1]:.{digits}f} at {x[-1]:.0f} elements"
                         for x, y, name in items)
    return (f"Two panels against the number of elements from {ticks[0]} to {ticks[-1]} on a log-2 axis, {motion} "
            f"vibration at {rpm:g} rpm. (a) The even row's RMS energy relative to its 16-element value: "
            f"{series(drawn[0], 2)}. (b) The optimum's reduction against the even row in per cent: "
            f"{series(drawn[1], 1)}.")


def damping_models_figure(point_study, both: dict, motion: str, rpm: float):
    """Figure 11.4, one panel per number of inserts: reduction (%) against the modal damping ratio (%, log) of the
    16-element point-impulse optimum at 1 % on 16 and on the finer point-impulse mesh, of a row re-optimised at
    each ratio on 16 elements (``point_study``, first panel only) and of a row re-optimised under the contact
    pulse on the converged mesh.

    Parameters
    ----------
    point_study : pandas.DataFrame
        :func:`bitlab.thesis.studies.damping_study` of the first case (index damping ratio).
    both : dict
        {label: :func:`bitlab.thesis.convergence.damping_convergence` table}, the first the same case.
    motion : str
        Motion (title).
    rpm : float
        Bit speed, rpm (title).
    """
    fig, axes = plt.subplots(1, len(both), figsize=(5.2 * len(both), 3.4), squeeze=False)
    styles = ("o-", "s--", "v-.", "D-")
    for j, (label, t) in enumerate(both.items()):
        ax = axes[0, j]
        z = 100 * t.index.to_numpy()
        cols = [c for c in t.columns if c.endswith("(%)")]
        for c, style in zip(cols, styles):
            ax.semilogx(z, t[c], style, label=c.replace(" (%)", ""))
        if j == 0:
            ax.semilogx(100 * point_study.index.to_numpy(), point_study["re-optimised, reduction (%)"], "^:",
                        label="16 el., point: re-optimised")
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel(r"modal damping ratio $\zeta$ (%)")
        ax.set_ylabel("reduction against the even row (%)")
        ax.set_title(f"{motion}, {label}, {rpm:g} rpm", fontsize=9)
        ax.legend(fontsize=6)
    panel_letters(axes[0])
    fig.tight_layout()
    return fig
