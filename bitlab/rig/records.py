"""Vibration records of the rig: reading and checking them (the spectra that compare rows, ``welch_psd`` and
``order_spectrum``, are in :mod:`bitlab.rig.spectra`).

A record is a CSV with a header of ``# key: value`` metadata lines (``units`` for each column,
``cone_rpm``, ``source``) followed by a ``time,<signal>`` header row and the samples. The file
check refuses, with a ``ValueError`` naming the row or field: a missing units entry, non-numeric,
NaN, infinite or implausibly large samples, time that does not increase, or non-uniform sampling
(relative to the sampling interval, allowing for the stamps' printing resolution). Acceleration
recorded in g (or mm/s^2, ft/s^2) is converted to m/s^2.

:func:`virtual_record` produces records from bitlab's impulse-train model (a cone row striking
the drum base of :func:`bitlab.rig.plan.rig_structure`) plus seeded Gaussian sensor noise; such files
carry ``source: SYNTHETIC`` in their metadata and are never mistaken for measurements.
"""
from __future__ import annotations

import io
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..vibration.damping import as_damping
from ..vibration.excitation import cone_period_s, validate_row
from ..provenance import write_if_changed
from ..checks import BadTypeError, check_positive, check_real, check_seed
from ..records import Record, plot_axes

__all__ = ["ACCELERATION_UNITS", "MAX_ACCELERATION_MS2", "MAX_SAMPLE_MAGNITUDE", "MIN_SAMPLES", "RigRecord",
           "RECORD_SIGNAL_DIGITS", "UNIFORM_REL_TOL", "acceleration_factor", "broken_copies",
           "read_record", "refusals", "rms", "signal_resolution", "virtual_record", "write_record"]

#: Relative tolerance on the sampling interval: every step between stamps must equal the mean step within
#: this fraction (plus the stamps' own printing resolution, see :func:`read_record`). A data-acquisition
#: clock is uniform to a few ppm; a dropped or repeated sample changes one step by 100 %.
UNIFORM_REL_TOL = 1e-3
#: Signal units read as acceleration, and the factor to m/s^2 (the standard gravity for g, exact).
ACCELERATION_UNITS = {"m/s^2": 1.0, "m/s2": 1.0, "m/s**2": 1.0, "mm/s^2": 1e-3, "g": 9.80665, "g0": 9.80665,
                      "ft/s^2": 0.3048, "in/s^2": 0.0254}
#: Largest plausible acceleration (m/s^2): shock accelerometers reach about 1e5 g = 1e6 m/s^2.
MAX_ACCELERATION_MS2 = 1e7
#: Largest magnitude accepted for a signal in any other unit: beyond it squares and PSD sums overflow.
MAX_SAMPLE_MAGNITUDE = 1e100
#: Fewest samples a record may have (the sampling check needs them; :func:`virtual_record` refuses shorter).
MIN_SAMPLES = 16
_STAMP = re.compile(r"^\s*[+-]?(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?\s*$")


@dataclass
class RigRecord(Record):
    """A checked vibration record of the rig: time (s), signal (SI unit in ``unit``), metadata dict.

    A :class:`bitlab.records.Record` whose file is the rig's CSV (:func:`write_record`, :func:`read_record`):
    ``save`` / ``load`` write and check it, ``to_pandas()`` gives the samples, ``plot()`` draws them.

    Acceleration recorded in another unit (``g``, ``mm/s^2``, ...) is converted to m/s^2 on
    reading; ``meta["unit_as_recorded"]`` keeps the file's unit.

    Parameters
    ----------
    t : numpy.ndarray
        Time, s.
    x : numpy.ndarray
        Signal, in ``unit``.
    name : str
        Name of the signal.
    unit : str
        SI unit of ``x``.
    meta : dict
        Metadata of the file (``unit_as_recorded`` among them).
    """

    t: np.ndarray
    x: np.ndarray
    name: str
    unit: str
    meta: dict

    @property
    def fs(self) -> float:
        """Sampling rate (Hz) from the mean interval over the whole record."""
        return (len(self.t) - 1) / (self.t[-1] - self.t[0])

    @property
    def synthetic(self) -> bool:
        """True if the metadata ``source`` says SYNTHETIC (a virtual record, not a measurement)."""
        return str(self.meta.get("source", "")).upper().startswith("SYNTHETIC")

    def save(self, path) -> Path:
        """Write the record as the rig's CSV (:func:`write_record`, in its SI unit; ``units`` written from it).

        Parameters
        ----------
        path : str or pathlib.Path
            The CSV file.

        Returns
        -------
        pathlib.Path
            The file.
        """
        meta = {k: v for k, v in self.meta.items() if k not in ("units", "unit_as_recorded")}   # written from unit
        return write_record(path, self.t, self.x, self.name, self.unit, meta)

    @classmethod
    def load(cls, path) -> "RigRecord":
        """Read and check a rig CSV (:func:`read_record`).

        Parameters
        ----------
        path : str or pathlib.Path
            The CSV file.

        Returns
        -------
        RigRecord
            The checked record; a ``ValueError`` naming the file and the row or field otherwise.
        """
        return read_record(path)

    def to_pandas(self):
        """The samples: ``t_s`` (s) and the signal, its column named with its unit; the metadata in ``attrs``.

        Returns
        -------
        pandas.DataFrame
            One row per sample.
        """
        frame = pd.DataFrame({"t_s": np.asarray(self.t, float), f"{self.name} ({self.unit})": np.asarray(self.x, float)})
        frame.attrs.update(self.meta)
        return frame

    def plot(self, ax=None):
        """The signal against time, marked SYNTHETIC when the record is not a measurement.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        ax = plot_axes(ax)
        ax.plot(self.t, self.x, lw=0.5)
        ax.set(xlabel="time (s)", ylabel=f"{self.name} ({self.unit})",
               title=("SYNTHETIC record" if self.synthetic else "record") + f", {self.fs:g} Hz")
        return ax


def _stamp_resolution(stamps) -> float:
    """The printing resolution of decimal time stamps (s): the finest 10^(exponent - decimals) over all stamps.

    The finest, because a writer may drop trailing zeros ("0.5" beside "0.500023"): the stamp with
    the most digits shows the precision the logger keeps.
    """
    finest = np.inf
    for text in stamps:
        m = _STAMP.match(str(text))
        if m is None:
            continue
        decimals = len(m.group(2) or "")
        exponent = int(m.group(3) or 0)
        finest = min(finest, 10.0 ** (exponent - decimals))
    return 0.0 if not np.isfinite(finest) else finest


def _parse_units(text: str, fname: str) -> dict:
    units = {}
    for entry in text.split(","):
        entry = entry.strip()
        if not entry:
            continue
        if entry.count("=") != 1:
            raise ValueError(f"{fname}: units entry {entry!r} must be 'column=unit' with one '='; allowed: "
                             "e.g. '# units: time=s, acceleration=m/s^2'")
        k, v = (part.strip() for part in entry.split("="))
        if not k or not v:
            raise ValueError(f"{fname}: units entry {entry!r} has an empty column or unit; allowed: 'column=unit'")
        v = v.replace(" ", "")
        if k in units and units[k] != v:
            raise ValueError(f"{fname}: units gives column {k!r} twice, as {units[k]!r} and as {v!r}; allowed: one "
                             f"unit per column (e.g. '# units: time=s, {k}={units[k]}')")
        units[k] = v
    return units


def acceleration_factor(unit: str):
    """The factor from ``unit`` to m/s^2 (:data:`ACCELERATION_UNITS`, matched case-insensitively: ``G`` is g), or
    None for a unit that is not an acceleration.

    Parameters
    ----------
    unit : str
        The unit as recorded.
    """
    factor = ACCELERATION_UNITS.get(unit)
    if factor is None:
        factor = _ACCELERATION_UNITS_LOWER.get(unit.lower())
    return factor


_ACCELERATION_UNITS_LOWER = {k.lower(): v for k, v in ACCELERATION_UNITS.items()}


def _split_header(lines):
    """(metadata dict, index of the first sample line) of a record's lines."""
    meta, body_start = {}, 0
    for i, line in enumerate(lines):
        if line.lstrip().startswith("#"):
            body = line.lstrip()[1:]
            if ":" in body:
                k, v = body.split(":", 1)
                k = k.strip()
                if k in meta and meta[k] != v.strip():
                    raise ValueError(f"metadata line {i + 1} gives {k!r} a second time ({meta[k]!r}, then "
                                     f"{v.strip()!r}); allowed: each metadata key once")
                meta[k] = v.strip()
        elif line.strip():
            break
        body_start = i + 1
    return meta, body_start


def _record_path(path) -> Path:
    """``path`` as a Path to an existing file; a clear TypeError or ValueError otherwise."""
    if isinstance(path, (bytes, bytearray)):
        raise BadTypeError(f"path = {path[:40]!r}{'...' if len(path) > 40 else ''} is bytes; allowed: a str or "
                           "os.PathLike naming a record file (os.fsdecode() a bytes path; write file contents to a "
                           "file first)")
    if not isinstance(path, (str, os.PathLike)):
        raise BadTypeError(f"path = {path!r} is not a path (a {type(path).__name__}); allowed: a str or os.PathLike "
                           "naming a record file")
    path = Path(path)
    if not path.exists():
        raise ValueError(f"path = {str(path)!r} does not exist")
    if path.is_dir():
        raise ValueError(f"path = {str(path)!r} is a directory; allowed: a record file (a CSV written by "
                         "write_record or the rig's logger)")
    return path


def _read_table(path: Path):
    """(metadata, samples as text DataFrame with stripped column names) of a record file."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path.name}: not UTF-8 text ({exc}); allowed: a UTF-8 CSV record") from None
    lines = text.splitlines()
    if text and not text.endswith(("\n", "\r")):
        warnings.warn(f"{path.name}: the last line {lines[-1][:60]!r} has no final newline: the file may be "
                      "truncated (cut while written or copied), so its last sample may be partial; write_record "
                      "and complete logger files end every line with a newline", UserWarning, stacklevel=3)
    try:
        meta, body_start = _split_header(lines)
    except ValueError as exc:
        raise ValueError(f"{path.name}: {exc}") from None
    try:
        df = pd.read_csv(io.StringIO("\n".join(lines[body_start:])), dtype=str, skipinitialspace=True,
                         keep_default_na=False)
    except Exception as exc:
        raise ValueError(f"{path.name}: cannot parse the samples ({exc})") from None
    df.columns = [str(c).strip() for c in df.columns]
    if df.shape[1] != 2 or df.columns[0] != "time":
        raise ValueError(f"{path.name}: expected two columns 'time,<signal>', got {list(df.columns)}")
    return meta, df


def _check_magnitudes(fname, t, x, name, unit, factor):
    limit = MAX_ACCELERATION_MS2 / factor if factor else MAX_SAMPLE_MAGNITUDE
    for label, v, lim in (("time", t, 1e9), (name, x, limit)):
        off = ~np.isfinite(v) | (np.abs(v) > lim)
        if off.any():
            row = int(np.flatnonzero(off)[0])
            if not np.isfinite(v[row]):
                why = "not finite"
            elif label == name and factor:
                why = "above any accelerometer's range (shock accelerometers reach about 1e5 g = 1e6 m/s^2)"
            else:
                why = "beyond the range the RMS and spectra can square without overflow"
            raise ValueError(f"{fname}: data row {row + 1}: {label} = {float(v[row])!r} is {why}; allowed: "
                             f"|{label}| <= {lim:g} {'s' if label == 'time' else unit}")


def _check_uniform(fname, t, stamps):
    if t.size < MIN_SAMPLES:
        raise ValueError(f"{fname}: {t.size} samples; allowed: at least {MIN_SAMPLES}")
    dt = np.diff(t)
    if np.any(dt <= 0):
        row = int(np.flatnonzero(dt <= 0)[0]) + 2
        raise ValueError(f"{fname}: time does not increase at data row {row} ({float(t[row - 2]):g} s -> "
                         f"{float(t[row - 1]):g} s)")
    step = (t[-1] - t[0]) / (t.size - 1)
    resolution = _stamp_resolution(stamps)
    allowed = UNIFORM_REL_TOL * step + resolution + 8 * np.finfo(float).eps * np.abs(t).max()
    dev = np.abs(dt - step)
    if dev.max() > allowed:
        row = int(np.argmax(dev)) + 2
        raise ValueError(f"{fname}: sampling is not uniform (step at data row {row} is {dt[row - 2]:.6g} s, "
                         f"mean {step:.6g} s; allowed deviation {allowed:.3g} s = {UNIFORM_REL_TOL:g} of the step "
                         f"plus the stamps' resolution {resolution:.3g} s)")


def read_record(path) -> RigRecord:
    """Read and check a rig record (module docstring).

    Accepted: a UTF-8 byte-order mark, spaces around header names, metadata keys and units,
    and time stamps of any printing precision: the sampling is uniform if every step equals
    the mean step within :data:`UNIFORM_REL_TOL` of it plus the stamps' resolution (a logger
    that prints 6 decimals has stamps good to 1e-6 s). Refused (``ValueError`` naming the file
    and the row or field): a missing units entry, non-numeric, NaN or infinite samples,
    implausible magnitudes (acceleration above :data:`MAX_ACCELERATION_MS2`), time that does
    not increase, non-uniform sampling.

    Parameters
    ----------
    path : str or pathlib.Path
        The record's CSV file.
    """
    path = _record_path(path)
    meta, df = _read_table(path)
    name = df.columns[1]
    units = _parse_units(meta.get("units", ""), path.name)
    if "time" not in units or name not in units:
        raise ValueError(f"{path.name}: metadata 'units' must give time and {name} (e.g. '# units: time=s, {name}=m/s^2')")
    if units["time"] != "s":
        raise ValueError(f"{path.name}: units time={units['time']!r}; allowed: s")
    vals = df.apply(lambda c: pd.to_numeric(c.str.strip(), errors="coerce"))
    bad = vals.isna().any(axis=1).to_numpy()
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{path.name}: data row {row + 1} has a missing or non-numeric value ({df.iloc[row].tolist()})")
    t = vals["time"].to_numpy(float)
    x = vals[name].to_numpy(float)
    unit = units[name]
    factor = acceleration_factor(unit)
    if factor is None and name.lower().startswith("acc"):
        raise ValueError(f"{path.name}: units {name}={unit!r} is not an acceleration unit bitlab knows; allowed: "
                         f"{sorted(ACCELERATION_UNITS)} (any case: G is g)")
    if "cone_rpm" in meta:
        try:
            check_positive("cone_rpm", float(meta["cone_rpm"]))
        except ValueError as exc:
            raise ValueError(f"{path.name}: metadata cone_rpm = {meta['cone_rpm']!r} is not a speed in rev/min "
                             f"({exc}); allowed: a finite number > 0, e.g. '# cone_rpm: 220'") from None
    _check_magnitudes(path.name, t, x, name, unit, factor)
    _check_uniform(path.name, t, df["time"].to_numpy())
    meta = dict(meta)
    if factor is not None:          # acceleration: in m/s^2, the file's unit kept if it was another
        if factor != 1.0:
            meta["unit_as_recorded"] = unit
            x = x * factor
        unit = "m/s^2"
    return RigRecord(t, x, name, unit, meta)


#: Significant digits of a written record's signal, counted on its largest |sample|: every sample is written at
#: the one absolute resolution :func:`signal_resolution` (1e-4 m/s^2 for the virtual rig's records, whose peak
#: is about 170 m/s^2). That is as fine as a 24-bit data logger resolves its range (2^-23 = 1.2e-7) and 20000
#: times finer than the virtual rig's 2 m/s^2 sensor noise, while the model's round-off (about 2e-11 m/s^2 from
#: one BLAS kernel to another, and from run to run in numpy's vectorised sin/exp) sits six orders below it.
RECORD_SIGNAL_DIGITS = 7


def signal_resolution(x, digits: int = RECORD_SIGNAL_DIGITS) -> float:
    """The absolute resolution at which :func:`write_record` writes the samples ``x``: ``digits`` significant
    digits of the largest |sample|, 10^(floor(log10 max|x|) - digits + 1) (1 for an all-zero signal's
    exponent 0).

    Parameters
    ----------
    x : array_like
        The samples.
    digits : int
        Significant digits of the largest |sample|.
    """
    peak = float(np.max(np.abs(np.asarray(x, dtype=float)), initial=0.0))
    exponent = int(np.floor(np.log10(peak))) if peak > 0 else 0
    return 10.0 ** (exponent - int(digits) + 1)


def _decimals(values) -> set:
    return {len(v.rsplit(".", 1)[1]) if "." in v else 0 for v in values}


def _same_record(old: str, new: str, resolution: float) -> bool:
    """The same metadata, header and time stamps, samples written with the same decimals, and every sample
    within one unit of the last written digit."""
    a, b = old.splitlines(), new.splitlines()
    if len(a) != len(b):
        return False
    k = next((i for i, line in enumerate(b) if line.startswith("time,")), len(b)) + 1
    if a[:k] != b[:k]:
        return False
    ta, xa = zip(*(line.split(",", 1) for line in a[k:])) if len(a) > k else ((), ())
    tb, xb = zip(*(line.split(",", 1) for line in b[k:])) if len(b) > k else ((), ())
    if ta != tb or _decimals(xa) != _decimals(xb):
        return False
    d = np.abs(np.array(xa, dtype=float) - np.array(xb, dtype=float))
    return bool(d.size == 0 or d.max() <= 1.000001 * resolution)


def write_record(path, t, x, name: str, unit: str, meta: dict) -> Path:
    """Write a record in the format :func:`read_record` checks (atomically, and only when it changed).

    Time stamps are written with 17 significant digits, so they read back bit for bit and the
    sampling check holds at any rate. The signal is written at the precision it has:
    :data:`RECORD_SIGNAL_DIGITS` (7) significant digits of its largest |sample|, every sample at that one
    absolute resolution (:func:`signal_resolution`; 1e-4 m/s^2 for the virtual rig), signed zeros as 0.
    An existing file is left untouched when it has the same metadata and time stamps, its samples are
    written with the same decimals and every one is within one unit of that last digit (a sample at a
    rounding boundary that round-off tipped), so a re-run leaves ``git status`` clean unless the record
    changed. Non-finite samples are refused, and so is metadata :func:`read_record` would refuse or read
    differently: a key that is empty, not a string, ``units`` (written from ``name`` and ``unit``), or contains
    ':' or a line break; a value with a line break or with leading or trailing spaces; a ``cone_rpm`` that is
    not a speed > 0.

    Parameters
    ----------
    path : str or path
        Output file.
    t, x : array_like
        Time stamps (s) and samples, finite, 1-D of equal length.
    name, unit : str
        Signal column name and its unit (non-empty, no ',', '=' or newline).
    meta : dict
        Further ``# key: value`` metadata (e.g. ``cone_rpm``, ``source``).
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.ndim != 1 or x.shape != t.shape:
        raise ValueError(f"t and x must be 1-D of the same length; got shapes {t.shape} and {x.shape}")
    for label, v in (("t", t), ("x", x)):
        if not np.all(np.isfinite(v)):
            k = int(np.flatnonzero(~np.isfinite(v))[0])
            raise ValueError(f"{label}[{k}] = {float(v[k])!r} is not finite; allowed: finite samples")
    if not isinstance(name, str) or not name.strip() or any(c in name for c in ",=\n"):
        raise ValueError(f"name = {name!r}; allowed: a non-empty column name without ',', '=' or newlines")
    if not isinstance(unit, str) or not unit.strip() or any(c in unit for c in ",=\n"):
        raise ValueError(f"unit = {unit!r}; allowed: a non-empty unit without ',', '=' or newlines")
    if not isinstance(meta, dict):
        raise BadTypeError(f"meta = {meta!r} is not a dict (a {type(meta).__name__}); allowed: a dict of "
                           "metadata, e.g. {{'cone_rpm': 220, 'source': 'rig'}}")
    for k, v in meta.items():
        if not isinstance(k, str) or not k.strip() or k != k.strip() or any(c in k for c in ":\n\r"):
            raise ValueError(f"meta key {k!r}; allowed: a non-empty string without ':', line breaks or "
                             "surrounding spaces")
        if k == "units":
            raise ValueError(f"meta key 'units' = {v!r}; allowed: any key but 'units', which write_record writes "
                             f"from name and unit ('time=s, {name}={unit}')")
        text = str(v)
        if any(c in text for c in "\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029") or text != text.strip():
            raise ValueError(f"meta[{k!r}] = {text!r} has a line break or surrounding spaces, which read_record "
                             "would read differently; allowed: a one-line value without surrounding spaces")
        if k == "cone_rpm":
            try:
                check_positive("meta['cone_rpm']", float(text))
            except ValueError as exc:
                raise ValueError(f"meta['cone_rpm'] = {v!r} is not a speed in rev/min ({exc}); allowed: a finite "
                                 "number > 0") from None
    head = {"units": f"time=s, {name}={unit}", **meta}
    lines = [f"# {k}: {v}" for k, v in head.items()] + [f"time,{name}"]
    q = signal_resolution(x)
    decimals = max(0, -int(round(np.log10(q))))
    xr = np.round(x / q) * q + 0.0          # + 0.0: no "-0.0000" that round-off could flip with "0.0000"
    lines += [f"{ti:.17g},{xi:.{decimals}f}" for ti, xi in zip(t, xr)]
    path = Path(path)
    write_if_changed(path, "\n".join(lines) + "\n", same=lambda old, new: _same_record(old, new, q))
    return path


def broken_copies(path) -> dict:
    """Six copies of a good record, each broken one way the file check must refuse.

    Parameters
    ----------
    path : str or Path
        A record that :func:`read_record` accepts (at least 102 samples).

    Returns
    -------
    dict
        {"no units", "a NaN", "time going back", "a dropped sample", "an infinite sample",
        "an absurd sample": list of the file's lines}: the ``units`` metadata line removed; a NaN sample
        at data row 50; data rows 11 and 12 swapped; data row 100 removed; an inf and a 1e308 sample at
        data row 50.
    """
    src = Path(path).read_text().splitlines()
    head = [line for line in src if line.startswith("#")]
    body = [line for line in src if not line.startswith("#")]
    if len(body) < 103:
        raise ValueError(f"path = {str(path)!r} has {len(body) - 1} samples; allowed: at least 102")
    return {"no units": [line for line in head if "units" not in line] + body,
            "a NaN": head + body[:50] + ["0.0099,nan"] + body[51:],
            "time going back": head + body[:10] + [body[12], body[11]] + body[13:],
            "a dropped sample": head + body[:100] + body[101:],
            "an infinite sample": head + body[:50] + [body[50].split(",")[0] + ",inf"] + body[51:],
            "an absurd sample": head + body[:50] + [body[50].split(",")[0] + ",1e308"] + body[51:]}


def refusals(path, folder=None) -> dict:
    """What :func:`read_record` says about each of :func:`broken_copies` of ``path``.

    Parameters
    ----------
    path : str or Path
        A good record.
    folder : str or Path, optional
        An existing folder for the broken file, ``broken.csv``, rewritten per case; default a temporary folder,
        removed afterwards.

    Returns
    -------
    dict
        {case: the ``ValueError`` message}, or "accepted (unexpected)" if a broken copy was read.
    """
    if folder is None:
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            return refusals(path, tmp)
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


def rms(record: RigRecord) -> float:
    """RMS of the signal about its mean.

    Parameters
    ----------
    record : RigRecord
        A rig record.
    """
    return float(np.sqrt(np.mean((record.x - record.x.mean()) ** 2)))


def virtual_record(angles_deg, cone_rpm: float, duration_s: float = 8.0, fs: float = 5000.0,
                   noise_rms: float = 0.0, seed: int = 0, drillstring=None, damping=0.02, impulse_ns: float = 1.0,
                   settle_s: float = 2.0):
    """Base acceleration (m/s^2) of the virtual rig under a cone row turning at ``cone_rpm``.

    Exact modal superposition of the impulse responses (bit-end acceleration of every mode),
    sampled at ``fs`` after ``settle_s`` seconds of running, plus Gaussian noise of RMS
    ``noise_rms`` from ``numpy.random.default_rng(seed)``. Returns (t, acceleration).
    ``drillstring`` is the structure struck (default :func:`bitlab.rig.plan.rig_structure`).

    Parameters
    ----------
    angles_deg : array_like
        Insert angles of the row (degrees).
    cone_rpm : float
        The cone's own speed (rpm = rev/min), > 0.
    duration_s : float, default 8
        Record length (s), > 0.
    fs : float, default 5000
        Sampling rate (Hz), > 0.
    noise_rms : float, default 0
        RMS of the Gaussian sensor noise (m/s^2), >= 0.
    seed : int, default 0
        Seed of the noise.
    drillstring : Drillstring, optional
        Structure struck; default :func:`bitlab.rig.plan.rig_structure`.
    damping : float or DampingModel, default 0.02
        Modal damping ratio or model.
    impulse_ns : float, default 1
        Impulse of each insert strike (N s).
    settle_s : float, default 2
        Running time before the record starts (s).
    """
    from .plan import rig_structure

    a = validate_row(angles_deg, 0.0)
    rpm = check_positive("cone_rpm", cone_rpm)
    check_positive("duration_s", duration_s)
    check_positive("fs", fs)
    if int(round(duration_s * fs)) < MIN_SAMPLES:
        raise ValueError(f"duration_s = {duration_s!r} s gives {int(round(duration_s * fs))} samples at fs = {fs!r} Hz; "
                         f"allowed: duration_s >= MIN_SAMPLES / fs = {MIN_SAMPLES} / {fs:g} = {MIN_SAMPLES / fs:.4g} s "
                         "(the fewest samples read_record accepts)")
    check_real("noise_rms", noise_rms, lo=0.0)
    check_seed("seed", seed)
    modal = (drillstring or rig_structure()).modal("axial")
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
