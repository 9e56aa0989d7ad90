"""Spectra of a rig record: the Welch PSD and the order spectrum that compare rows (thesis chapter 10).

Both take a :class:`bitlab.rig.records.RigRecord` (time in s, the signal in its SI unit; not imported here, since
:mod:`bitlab.rig.records` imports this module); they are re-exported by
:mod:`bitlab.rig.records`.
"""
from __future__ import annotations

import numpy as np
import scipy.signal

from ..checks import check_int, check_positive

__all__ = ["order_spectrum", "welch_psd"]


def welch_psd(record, segment_s: float = 1.0):
    """Welch power spectral density (unit^2/Hz) with Hann segments of ``segment_s`` seconds, 50 % overlap.

    Parameters
    ----------
    record : RigRecord
        The record.
    segment_s : float, default 1
        Hann segment length (s), > 0 (at most the record).
    """
    n = min(len(record.x), int(round(check_positive("segment_s", segment_s) * record.fs)))
    f, p = scipy.signal.welch(record.x, fs=record.fs, nperseg=n, detrend="constant")
    return f, p


def order_spectrum(record, cone_rpm: float | None = None, max_order: int = 60):
    """Amplitude spectrum against orders of cone rotation (order 1 = once per cone revolution).

    Order tracking at the record's constant cone speed: the signal is resampled (linear
    interpolation) at a whole number of samples per revolution over a whole number of
    revolutions, so every integer order falls on an FFT bin. Returns (orders, single-sided peak
    amplitude).

    Parameters
    ----------
    record : RigRecord
        The record (t in s).
    cone_rpm : float, optional
        Cone speed (rpm = rev/min), > 0; default the record's ``cone_rpm`` metadata.
    max_order : int, default 60
        Highest order kept, >= 1.
    """
    if cone_rpm is None:
        if "cone_rpm" not in record.meta:
            raise ValueError("cone_rpm = None and the record has no cone_rpm metadata; allowed: a speed in rev/min "
                             "> 0, given or in the record's '# cone_rpm: ...' line")
        try:
            rpm = float(record.meta["cone_rpm"])
        except (TypeError, ValueError):
            raise ValueError(f"the record's cone_rpm metadata = {record.meta['cone_rpm']!r} is not a number; "
                             "allowed: a speed in rev/min > 0 (or pass cone_rpm=)") from None
        check_positive("cone_rpm (the record's metadata)", rpm)
    else:
        rpm = check_positive("cone_rpm", cone_rpm)
    mo = check_int("max_order", max_order, lo=1)
    f_rev = rpm / 60.0
    n_rev = int(np.floor((record.t[-1] - record.t[0]) * f_rev))
    if n_rev < 1:
        raise ValueError("the record is shorter than one cone revolution")
    per_rev = int(2 ** np.ceil(np.log2(4 * mo)))
    n = n_rev * per_rev
    t_angle = record.t[0] + np.arange(n) / (per_rev * f_rev)
    x = np.interp(t_angle, record.t, record.x)
    x = x - x.mean()
    spec = np.abs(np.fft.rfft(x)) * 2 / n
    orders = np.arange(spec.size) / n_rev
    keep = orders <= mo
    return orders[keep], spec[keep]
