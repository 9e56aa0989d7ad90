"""The figures of notebook 10: the test's duration (Figure 10.1) and the virtual rig's records and spectra
(Figure 10.2; SYNTHETIC records of the virtual rig carry a watermark on every panel).

Each function returns a matplotlib Figure; the notebook saves it with :func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..defaults import REQUIRED_LIFE_H
from ..plotting import panel_letters, synthetic_mark
from .plan import TestPlan, success_run_hours, test_plan
from .records import RigRecord
from .spectra import order_spectrum, welch_psd

__all__ = ["duration_curves", "rig_spectra", "test_duration_figure", "virtual_rig_figure"]


def duration_curves(plan: TestPlan, wob_per_cone_lbf: float, torque_ftlbf: float, slopes=(1.1, 1.5, 2.0),
                    max_cones: int = 12, load_factors=None, target_l10_h: float = REQUIRED_LIFE_H) -> dict:
    """The data of Figure 10.1: zero-failure test hours per cone (h) against cones tested (1 ... ``max_cones``)
    for each Weibull slope, t = L (ln(1 - C) / (n ln 0.9))^(1/beta); and against the press factor k (default
    1 to 2 in 21 steps) for the plan's cones, confidence and slope, t / k^(10/3).

    Parameters
    ----------
    plan : TestPlan
        Gives the cones, confidence and Weibull slope.
    wob_per_cone_lbf, torque_ftlbf : float
        The field's weight per cone (lbf) and rotary torque (ft-lbf) of the accelerated plans.
    slopes : sequence of float
        Weibull slopes beta of panel (a).
    max_cones : int
        Largest number of cones of panel (a).
    load_factors : array_like, optional
        Press factors k of panel (b).
    target_l10_h : float
        Demonstrated L10 life, h (200 h, section 8.2).

    Returns
    -------
    dict
        ``cones``, ``by_slope`` {beta: hours}, ``load_factors``, ``accelerated_h``.
    """
    ns = np.arange(1, int(max_cones) + 1)
    k = np.linspace(1.0, 2.0, 21) if load_factors is None else np.asarray(load_factors, dtype=float)
    by_slope = {b: np.array([success_run_hours(target_l10_h, int(n), plan.confidence, b) for n in ns]) for b in slopes}
    acc = np.array([test_plan(plan.n_cones, plan.confidence, plan.weibull_slope, target_l10_h, load_factor=float(x),
                              wob_per_cone_lbf=wob_per_cone_lbf, torque_ftlbf=torque_ftlbf).hours_per_cone for x in k])
    return {"cones": ns, "by_slope": by_slope, "load_factors": k, "accelerated_h": acc}


def test_duration_figure(plan: TestPlan, wob_per_cone_lbf: float, torque_ftlbf: float,
                         target_l10_h: float = REQUIRED_LIFE_H):
    """Figure 10.1: (a) test time per cone (h) against cones tested, for beta = 1.1, 1.5, 2.0 (dotted: the
    target life); (b) against the press force relative to the field-matching force (log scales).

    Parameters
    ----------
    plan : TestPlan
        The test plan (its cones, confidence, slope and press force label the panels).
    wob_per_cone_lbf, torque_ftlbf : float
        The field's weight per cone (lbf) and rotary torque (ft-lbf).
    target_l10_h : float
        Demonstrated L10 life, h.
    """
    d = duration_curves(plan, wob_per_cone_lbf, torque_ftlbf, target_l10_h=target_l10_h)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
    for beta, hours in d["by_slope"].items():
        axes[0].plot(d["cones"], hours, "o-", ms=3, label=f"$\\beta$ = {beta}")
    axes[0].axhline(target_l10_h, color="0.6", ls=":")
    axes[0].set_yscale("log")
    axes[0].set_xlabel(r"cones tested without failure $n$ (–)")
    axes[0].set_ylabel(r"test time per cone $t$ (h)")
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"demonstrating $L_{{10}} \\geq$ {target_l10_h:g} h at {plan.confidence:.0%} confidence",
                      fontsize=9)
    axes[1].plot(d["load_factors"], d["accelerated_h"])
    axes[1].set_xlabel(f"press force / field-matching force ({plan.press_force_lbf:,.0f} lbf) $k$ (–)")
    axes[1].set_ylabel(r"test time per cone $t$ (h)")
    axes[1].set_yscale("log")
    axes[1].set_title(f"accelerated test, {plan.n_cones} cones", fontsize=9)
    panel_letters(axes)
    return fig


def virtual_rig_figure(even: RigRecord, optimised: RigRecord, modes_hz, n_inserts: int, max_order: int = 160,
                       segment_s: float = 1.0, window_s: float = 0.1):
    """Figure 10.2 from two SYNTHETIC records: traces, Welch PSDs (``segment_s`` segments) and order spectra (up to
    ``max_order``) of the even and the optimised row (:func:`rig_spectra`; watermarked).

    Parameters
    ----------
    even, optimised : RigRecord
        The two records (acceleration, m/s^2).
    modes_hz : array_like
        The rig's natural frequencies, Hz (those below the Nyquist frequency fs/2 are marked).
    n_inserts : int
        Inserts of the row (order ticks at its multiples).
    max_order, segment_s, window_s : int, float, float
        Highest order, Welch segment (s), length of the traces shown (s).
    """
    recs = {"even": even, "optimised": optimised}
    return rig_spectra({k: (r.t, r.x) for k, r in recs.items()},
                       {k: welch_psd(r, segment_s) for k, r in recs.items()},
                       {k: order_spectrum(r, max_order=max_order) for k, r in recs.items()},
                       modes_hz, even.fs / 2, n_inserts, window_s=window_s, unit=even.unit.replace("^2", "$^2$"))


def rig_spectra(records: dict, psd: dict, orders: dict, modes_hz, nyquist_hz: float, n_inserts: int,
                window_s: float = 0.1, unit: str = r"m/s$^2$"):
    """The virtual rig's records: (a), (b) time traces one per row; (c) Welch PSD; (d) order spectrum.

    Every panel carries the SYNTHETIC watermark. ``records``: label -> (t, x); ``psd``: label -> (f, p);
    ``orders``: label -> (order, amplitude); ``modes_hz``: the rig's natural frequencies (all below the
    Nyquist frequency are marked and numbered).

    Parameters
    ----------
    records : dict
        Label -> (t in s, x in ``unit``), one per row.
    psd : dict
        Label -> (f in Hz, PSD in ``unit``^2/Hz).
    orders : dict
        Label -> (order of cone rotation, amplitude in ``unit``).
    modes_hz : array_like
        The rig's natural frequencies (Hz); those below ``nyquist_hz`` are marked.
    nyquist_hz : float
        Nyquist frequency of the records (Hz), the PSD axis limit.
    n_inserts : int
        Inserts per row (order ticks at its multiples).
    window_s : float, default 0.1
        Length of the time traces shown (s).
    unit : str, default "m/s$^2$"
        Signal unit for the axis labels.
    """
    colours = {label: c for label, c in zip(records, ("0.25", "tab:red"))}
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.2))
    (a, b), (c, d) = axes
    lim = max(np.abs(x[t - t[0] <= window_s]).max() for t, x in records.values()) * 1.05
    for ax, (label, (t, x)) in zip((a, b), records.items()):
        keep = t - t[0] <= window_s
        ax.plot((t[keep] - t[0]) * 1e3, x[keep], color=colours[label], lw=0.7)
        ax.set_ylim(-lim, lim)
        ax.set_title(f"{label} row: first {window_s * 1e3:.0f} ms of the record")
        ax.set_xlabel(r"time $t$ (ms)")
        ax.set_ylabel(f"acceleration ({unit})")
    for label, (f, p) in psd.items():
        c.semilogy(f, p, color=colours[label], lw=0.8, label=f"{label} row")
    modes = [m for m in np.asarray(modes_hz, dtype=float) if m < nyquist_hz]
    for k, f0 in enumerate(modes, 1):
        c.axvline(f0, color="tab:blue", ls=":", lw=0.9)
        c.text(f0, 1.0, f" $f_{k}$", transform=c.get_xaxis_transform(), va="top", fontsize=7, color="tab:blue")
    c.set_xlim(0, nyquist_hz)
    c.set_xlabel(r"frequency $f$ (Hz)")
    c.set_ylabel(f"PSD (({unit})$^2$/Hz)")
    c.set_title(f"Welch PSD; dotted: rig modes below Nyquist ({nyquist_hz:.0f} Hz)")
    c.legend(fontsize=7, loc="lower left")
    for i, (label, (o, amp)) in enumerate(orders.items()):   # stems, side by side (a LineCollection: fast)
        d.vlines(o + (i - 0.5) * 0.4, 0, amp, colors=colours[label], lw=1.0, label=f"{label} row")
    d.set_ylim(0, None)
    d.set_xlabel("order of cone rotation (–)")
    d.set_ylabel(f"amplitude ({unit})")
    d.set_title(f"order spectrum; insert orders at multiples of {n_inserts}")
    d.set_xticks(np.arange(0, max(o.max() for o, _ in orders.values()) + 1, n_inserts))
    d.legend(fontsize=7, loc="upper left")
    for ax in axes.ravel():
        synthetic_mark(ax)
    panel_letters(axes)
    fig.tight_layout()
    return fig
