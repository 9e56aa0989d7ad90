"""Vibration records of the rig: reading and checking them, and the spectra that compare rows.

A record is a CSV with a header of ``# key: value`` metadata lines (``units`` for each column,
``cone_rpm``, ``source``) followed by a ``time,<signal>`` header row and the samples. The file
check refuses, with a ``ValueError`` naming the row or field: a missing units entry, non-numeric
or NaN samples, time that does not increase, or non-uniform sampling.

:func:`virtual_record` produces records from bitlab's impulse-train model (a cone row striking
the drum base of :func:`bitlab.rig.rig_structure`) plus seeded Gaussian sensor noise; such files
carry ``source: SYNTHETIC`` in their metadata and are never mistaken for measurements.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import scipy.signal

from ..vibration.damping import as_damping
from ..vibration.excitation import cone_period_s, validate_row
from ..provenance import write_text_atomic
from ..checks import check_int, check_positive, check_real

__all__ = ["broken_copies", "order_spectrum", "read_record", "Record", "refusals", "rms", "UNIFORM_TOL",
           "virtual_record", "welch_psd", "write_record"]

UNIFORM_TOL = 1e-6


@dataclass
class Record:
    """A checked record: time (s), signal (SI unit in ``unit``), metadata dict."""

    t: np.ndarray
    x: np.ndarray
    name: str
    unit: str
    meta: dict

    @property
    def fs(self) -> float:
        """Sampling rate, Hz (from the mean time step)."""
        return 1.0 / (self.t[1] - self.t[0])

    @property
    def synthetic(self) -> bool:
        """True if the metadata ``source`` says SYNTHETIC (a virtual record, not a measurement)."""
        return str(self.meta.get("source", "")).upper().startswith("SYNTHETIC")


def read_record(path) -> Record:
    """Read and check a rig record (module docstring)."""
    path = Path(path)
    if not path.exists():
        raise ValueError(f"path = {str(path)!r} does not exist")
    meta, lines = {}, path.read_text().splitlines()
    body_start = 0
    for i, line in enumerate(lines):
        if line.startswith("#"):
            if ":" in line:
                k, v = line[1:].split(":", 1)
                meta[k.strip()] = v.strip()
            body_start = i + 1
        else:
            break
    try:
        df = pd.read_csv(path, skiprows=body_start)
    except Exception as exc:
        raise ValueError(f"{path.name}: cannot parse the samples ({exc})") from None
    if df.shape[1] != 2 or df.columns[0].strip() != "time":
        raise ValueError(f"{path.name}: expected two columns 'time,<signal>', got {list(df.columns)}")
    name = df.columns[1].strip()
    units = dict(u.split("=") for u in meta.get("units", "").replace(" ", "").split(",") if "=" in u)
    if "time" not in units or name not in units:
        raise ValueError(f"{path.name}: metadata 'units' must give time and {name} (e.g. '# units: time=s, {name}=m/s^2')")
    if units["time"] != "s":
        raise ValueError(f"{path.name}: units time={units['time']!r}; allowed: s")
    vals = df.apply(pd.to_numeric, errors="coerce")
    bad = vals.isna().any(axis=1).to_numpy()
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{path.name}: data row {row + 1} has a missing or non-numeric value ({df.iloc[row].tolist()})")
    t = vals["time"].to_numpy(float)
    x = vals[name].to_numpy(float)
    if t.size < 16:
        raise ValueError(f"{path.name}: {t.size} samples; allowed: at least 16")
    dt = np.diff(t)
    if np.any(dt <= 0):
        row = int(np.flatnonzero(dt <= 0)[0]) + 2
        raise ValueError(f"{path.name}: time does not increase at data row {row} ({float(t[row - 2]):g} s -> "
                         f"{float(t[row - 1]):g} s)")
    if np.abs(dt / dt.mean() - 1).max() > UNIFORM_TOL:
        row = int(np.argmax(np.abs(dt / dt.mean() - 1))) + 2
        raise ValueError(f"{path.name}: sampling is not uniform (step at data row {row} is {dt[row - 2]:.6g} s, "
                         f"mean {dt.mean():.6g} s; allowed relative deviation {UNIFORM_TOL:g})")
    return Record(t, x, name, units[name], meta)


def write_record(path, t, x, name: str, unit: str, meta: dict) -> Path:
    """Write a record in the format :func:`read_record` checks (atomically)."""
    head = {"units": f"time=s, {name}={unit}", **meta}
    lines = [f"# {k}: {v}" for k, v in head.items()] + [f"time,{name}"]
    lines += [f"{ti:.9g},{xi:.9g}" for ti, xi in zip(t, x)]
    return write_text_atomic(path, "\n".join(lines) + "\n")


def broken_copies(path) -> dict:
    """Four copies of a good record, each broken one way the file check must refuse.

    Parameters
    ----------
    path : str or Path
        A record that :func:`read_record` accepts (at least 102 samples).

    Returns
    -------
    dict
        {"no units", "a NaN", "time going back", "a dropped sample": list of the file's lines}: the
        ``units`` metadata line removed; a NaN sample at data row 50; data rows 11 and 12 swapped;
        data row 100 removed.
    """
    src = Path(path).read_text().splitlines()
    head = [line for line in src if line.startswith("#")]
    body = [line for line in src if not line.startswith("#")]
    if len(body) < 103:
        raise ValueError(f"path = {str(path)!r} has {len(body) - 1} samples; allowed: at least 102")
    return {"no units": [line for line in head if "units" not in line] + body,
            "a NaN": head + body[:50] + ["0.0099,nan"] + body[51:],
            "time going back": head + body[:10] + [body[12], body[11]] + body[13:],
            "a dropped sample": head + body[:100] + body[101:]}


def refusals(path, folder) -> dict:
    """What :func:`read_record` says about each of :func:`broken_copies` of ``path``.

    Parameters
    ----------
    path : str or Path
        A good record.
    folder : str or Path
        An existing folder (e.g. a temporary one) for the broken file, ``broken.csv``, rewritten per case.

    Returns
    -------
    dict
        {case: the ``ValueError`` message}, or "accepted (unexpected)" if a broken copy was read.
    """
    out = {}
    target = Path(folder) / "broken.csv"
    for name, lines in broken_copies(path).items():
        target.write_text("\n".join(lines) + "\n")
        try:
            read_record(target)
            out[name] = "accepted (unexpected)"
        except ValueError as err:
            out[name] = str(err)
    return out


def rms(record: Record) -> float:
    """RMS of the signal about its mean."""
    return float(np.sqrt(np.mean((record.x - record.x.mean()) ** 2)))


def welch_psd(record: Record, segment_s: float = 1.0):
    """Welch power spectral density (unit^2/Hz) with Hann segments of ``segment_s`` seconds, 50 % overlap."""
    n = min(len(record.x), int(round(check_positive("segment_s", segment_s) * record.fs)))
    f, p = scipy.signal.welch(record.x, fs=record.fs, nperseg=n, detrend="constant")
    return f, p


def order_spectrum(record: Record, cone_rpm: float | None = None, max_order: int = 60):
    """Amplitude spectrum against orders of cone rotation (order 1 = once per cone revolution).

    Order tracking at the record's constant cone speed: the signal is resampled (linear
    interpolation) at a whole number of samples per revolution over a whole number of
    revolutions, so every integer order falls on an FFT bin. Returns (orders, single-sided peak
    amplitude).
    """
    rpm = float(cone_rpm if cone_rpm is not None else record.meta.get("cone_rpm", "nan"))
    check_positive("cone_rpm", rpm)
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


def virtual_record(angles_deg, cone_rpm: float, duration_s: float = 8.0, fs: float = 5000.0,
                   noise_rms: float = 0.0, seed: int = 0, string=None, damping=0.02, impulse_ns: float = 1.0,
                   settle_s: float = 2.0):
    """Base acceleration (m/s^2) of the virtual rig under a cone row turning at ``cone_rpm``.

    Exact modal superposition of the impulse responses (bit-end acceleration of every mode),
    sampled at ``fs`` after ``settle_s`` seconds of running, plus Gaussian noise of RMS
    ``noise_rms`` from ``numpy.random.default_rng(seed)``. Returns (t, acceleration).
    """
    from .plan import rig_structure

    a = validate_row(angles_deg, 0.0)
    rpm = check_positive("cone_rpm", cone_rpm)
    check_positive("duration_s", duration_s)
    check_positive("fs", fs)
    check_real("noise_rms", noise_rms, lo=0.0)
    string = string or rig_structure()
    modal = string.modal("axial")
    zeta = as_damping(damping).ratios(modal.omega)
    w = modal.omega
    wd = w * np.sqrt(1 - zeta**2)
    phi_b = modal.shapes[modal.bit_dof]
    T = cone_period_s(rpm, 1.0)          # cone_rpm is the cone's own speed
    t = np.arange(int(round(duration_s * fs))) / fs
    t_abs = t + settle_s
    acc = np.zeros_like(t)
    n_rev = int(np.ceil((t_abs[-1]) / T)) + 1
    memory = 10.0 / (zeta * w).min()     # impulses older than this have decayed by e^-10
    times = (np.arange(n_rev)[:, None] * T + a[None, :] / 360.0 * T).ravel()
    for tk in times[(times <= t_abs[-1]) & (times >= t_abs[0] - memory)]:
        s = t_abs - tk
        m = s >= 0
        if not m.any():
            continue
        ss = s[m][:, None]
        # qdd of an impulse response: Q/wd e^{-zw s}[(z^2 w^2 - wd^2) sin(wd s) - 2 z w wd cos(wd s)]
        e = np.exp(-zeta * w * ss)
        qdd = phi_b * impulse_ns / wd * e * ((zeta**2 * w**2 - wd**2) * np.sin(wd * ss) - 2 * zeta * w * wd * np.cos(wd * ss))
        acc[m] += qdd @ phi_b
    rng = np.random.default_rng(seed)
    if noise_rms > 0:
        acc = acc + rng.normal(0.0, noise_rms, size=t.size)
    return t, acc
