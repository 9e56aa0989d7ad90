"""Figures of the rig's records (SYNTHETIC records of the virtual rig carry a watermark on every panel)."""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..plotting import panel_letters, synthetic_mark

__all__ = ["rig_spectra"]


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
