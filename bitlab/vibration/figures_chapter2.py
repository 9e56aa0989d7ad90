"""Figures of thesis chapter 2 (notebook 02): damping models, input shaping, variable pitch.

Each function takes what :mod:`bitlab.vibration.chapter2` computes and returns one Figure; the notebook
saves it with :func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt

from ..plotting import panel_letters

__all__ = ["damping_ratio_figure", "input_shaping_figure", "two_insert_figure"]


def damping_ratio_figure(modal, models: dict):
    """Modal damping ratio (%) against natural frequency (Hz) under each damping model (eqs. 2-1, 2-2).

    Parameters
    ----------
    modal : bitlab.fe.modal.ModalModel
        The modes (here the lateral modes of the thesis model).
    models : dict
        Label -> damping model (:func:`bitlab.vibration.chapter2.damping_models`), one line each.

    Returns
    -------
    matplotlib.figure.Figure
        Log-log axes; line ``i`` holds (f_k in Hz, 100 zeta_k in %).
    """
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name, d in models.items():
        ax.plot(modal.frequencies_hz, 100 * d.ratios(modal.omega), "o-", ms=3, label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"natural frequency $f_k$ (Hz), lateral modes of the thesis model")
    ax.set_ylabel(r"damping ratio $\zeta_k$ (%)")
    ax.legend(fontsize=7)
    ax.set_title(r"modal damping ratio $\zeta_k$ against $f_k$")
    return fig


def input_shaping_figure(demo):
    """(a) One mode's response to one impulse and to the ZV pair; (b) residual vibration against f/f1.

    Parameters
    ----------
    demo : bitlab.vibration.chapter2.ZVDemo
        The demonstration to draw.

    Returns
    -------
    matplotlib.figure.Figure
        Panel (a): time (ms) against x / max x of the single impulse (-); panel (b): f/f1 (-) against the
        residual vibration ratio (-). Cf. thesis Figs. 2-10, 2-11.
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 3))
    peak = demo.single.max()
    axes[0].plot(demo.t_s * 1e3, demo.single / peak, label="one unit impulse")
    axes[0].plot(demo.t_s * 1e3, demo.shaped / peak, label="ZV-shaped pair")
    axes[0].set_xlabel(r"time $t$ (ms)")
    axes[0].set_ylabel(r"modal displacement $x/x_{\max}$ (–)")
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"first axial mode, $f_1$ = {demo.frequency_hz:.2f} Hz, $\\zeta$ = {100 * demo.damping_ratio:g} %")
    axes[1].plot(demo.frequency_ratio, demo.sensitivity)
    axes[1].set_xlabel(r"mode frequency / design frequency $f/f_1$ (–)")
    axes[1].set_ylabel("residual vibration ratio (–)")
    axes[1].set_title("the shaper cancels its own mode, and odd multiples")
    panel_letters(axes)
    fig.tight_layout()
    return fig


def two_insert_figure(sweep):
    """E_rms(theta2) / E_rms(180 deg) of each motion for a two-insert row (cf. thesis Figs. 2-13, 5-1).

    Parameters
    ----------
    sweep : bitlab.vibration.chapter2.TwoInsertSweep
        The sweep to draw.

    Returns
    -------
    matplotlib.figure.Figure
        One line per motion: (theta2 in deg, relative energy, -); a dotted line at 180 deg.
    """
    fig, ax = plt.subplots(figsize=(6.5, 3.5))
    for motion in sweep.energy_j:
        ax.plot(sweep.theta2_deg, sweep.relative(motion), label=motion)
    ax.axvline(180, color="0.5", ls=":")
    ax.set_xlabel(r"angle of the second insert $\theta_2$ (deg)")
    ax.set_ylabel(r"$E_{\mathrm{rms}}(\theta_2)\,/\,E_{\mathrm{rms}}(180°)$ (–)")
    ax.legend(fontsize=7)
    ax.set_title(f"two inserts at {sweep.rpm:g} rpm")
    return fig
