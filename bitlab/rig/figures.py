"""The figures of notebook 10: the test's duration (Figure 10.1) and the virtual rig's spectra (Figure 10.2).

Each function returns a matplotlib Figure; the notebook saves it with :func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..defaults import REQUIRED_LIFE_H
from ..plotting import panel_letters
from .plan import TestPlan, success_run_hours, test_plan
from .plots import rig_spectra
from .records import Record
from .spectra import order_spectrum, welch_psd

__all__ = ["duration_curves", "test_duration_figure", "virtual_rig_figure"]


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


def virtual_rig_figure(even: Record, optimised: Record, modes_hz, n_inserts: int, max_order: int = 160,
                       segment_s: float = 1.0, window_s: float = 0.1):
    """Figure 10.2 from two SYNTHETIC records: traces, Welch PSDs (``segment_s`` segments) and order spectra (up to
    ``max_order``) of the even and the optimised row (:func:`bitlab.rig.plots.rig_spectra`; watermarked).

    Parameters
    ----------
    even, optimised : Record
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
