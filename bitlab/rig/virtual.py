"""The virtual rig's SYNTHETIC records as notebook 10 writes, checks and compares them.

:func:`write_rig_records` writes one record per row with :func:`bitlab.rig.records.virtual_record`
(labelled ``source: SYNTHETIC``); :func:`logger_copy` rewrites a record as a data logger would (UTF-8
byte-order mark, spaces in the header, 6-decimal time stamps, the signal in g) and reads it back;
the ``*_summary`` functions give the sentences the notebook prints. Accelerations in m/s^2.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from .. import paths
from ..checks import check_int, check_positive, check_real
from ..fe.drillstring import Drillstring
from .records import ACCELERATION_UNITS, RigRecord, read_record, refusals, rms, virtual_record, write_record

__all__ = ["RIG_DAMPING_RATIO", "rig_summary", "write_rig_records", "records_summary", "refusals_summary", "logger_copy",
           "logger_summary", "rms_summary"]

#: Modal damping ratio of the virtual rig's column (assumed, module docstring of :mod:`bitlab.rig.plan`).
RIG_DAMPING_RATIO = 0.02


def rig_summary(structure: Drillstring, cone_rpm: float, n_inserts: int) -> str:
    """The virtual rig's first three axial natural frequencies (Hz, 496.7, 2279.8 and 4402.9 Hz for
    :func:`bitlab.rig.plan.rig_structure`) beside the insert rate N x cone rpm / 60 (Hz).

    Parameters
    ----------
    structure : Drillstring
        The rig's column.
    cone_rpm : float
        Cone speed, rpm.
    n_inserts : int
        Inserts of the row, N.
    """
    rpm = check_positive("cone_rpm", cone_rpm)
    n = check_int("n_inserts", n_inserts, lo=1)
    f = structure.natural_frequencies("axial")
    return (f"virtual rig: first axial modes {np.round(f[:3], 1).tolist()} Hz; cone at {rpm:g} rpm, "
            f"{n} inserts -> {n * rpm / 60:.1f} Hz insert rate")


def write_rig_records(rows: dict, cone_rpm: float, folder=None, noise_rms: float = 0.0, seed: int = 0,
                      drillstring: Drillstring | None = None, duration_s: float = 4.0, fs: float = 5000.0,
                      damping=RIG_DAMPING_RATIO) -> dict:
    """Write one SYNTHETIC record per row, ``rig_<label>_<N>_inserts.csv`` in ``folder``; return {label: path}.

    The k-th row's noise is drawn with seed ``seed + k`` (the even row 0, the optimised row 1 in notebook 10).

    Parameters
    ----------
    rows : dict
        {label: insert angles (deg)}, all rows with the same number of inserts N.
    cone_rpm : float
        Cone speed, rpm (the cone's own speed: ratio 1).
    folder : str or Path, optional
        Existing folder; default the run's output folder ``bitlab.paths.results_dir("synthetic")``, never
        ``data/``.
    noise_rms : float
        Sensor noise, m/s^2 RMS.
    seed : int
        Seed of the first row's noise.
    drillstring : Drillstring, optional
        The structure struck (default the rig's column, :func:`bitlab.rig.plan.rig_structure`).
    duration_s, fs : float
        Record length, s, and sampling rate, Hz.
    damping : float or damping model
        Modal damping of the structure (default 2 %).
    """
    noise = check_real("noise_rms", noise_rms, lo=0.0)
    folder = paths.results_dir("synthetic") if folder is None else folder
    out = {}
    for k, (label, angles) in enumerate(rows.items()):
        n = len(angles)
        t, acc = virtual_record(angles, cone_rpm, duration_s=duration_s, fs=fs, noise_rms=noise, seed=seed + k,
                                drillstring=drillstring, damping=damping)
        meta = {"source": "SYNTHETIC - bitlab virtual rig, not a measurement", "cone_rpm": cone_rpm, "row": label,
                "inserts": n, "noise_rms": noise, "seed": seed}
        out[label] = write_record(Path(folder) / f"rig_{label}_{n}_inserts.csv", t, acc, "acceleration", "m/s^2",
                                  meta)
    return out


def records_summary(files: dict, records: dict) -> str:
    """One line per record: file name, samples, sampling rate (Hz) and whether it is marked SYNTHETIC.

    Parameters
    ----------
    files : dict
        {label: path} from :func:`write_rig_records`.
    records : dict
        {label: RigRecord} read back from those paths.
    """
    return "\n".join(f"{Path(files[k]).name}: {len(r.t)} samples at {r.fs:g} Hz, synthetic = {r.synthetic}"
                     for k, r in records.items())


def refusals_summary(path) -> str:
    """One line per broken copy of the record at ``path`` (:func:`bitlab.rig.records.refusals`): the case and
    the ``ValueError`` message the file check gives.

    Parameters
    ----------
    path : str or pathlib.Path
        A valid rig record, whose broken copies are made and checked.
    """
    return "\n".join(f"{name:18s}: {message}" for name, message in refusals(path).items())


def logger_copy(record: RigRecord, folder=None) -> RigRecord:
    """``record`` written as a data logger would (UTF-8 BOM, spaces around the header names, 6-decimal time
    stamps, acceleration in g = 9.80665 m/s^2 printed to 6 decimals) and read back by
    :func:`bitlab.rig.records.read_record`, which converts it to m/s^2.

    Parameters
    ----------
    record : RigRecord
        An acceleration record in m/s^2.
    folder : str or Path, optional
        Where the copy ``logger.csv`` is written; default a temporary folder, removed afterwards.
    """
    if folder is None:
        with tempfile.TemporaryDirectory() as tmp:
            return logger_copy(record, tmp)
    g = ACCELERATION_UNITS["g"]
    p = Path(folder) / "logger.csv"
    rows = "".join(f"{t:.6f}, {x / g:.6f}\n" for t, x in zip(record.t, record.x))
    p.write_text("\ufeff# units: time = s, acceleration = g\n"
                 "# source: SYNTHETIC - the even record as a logger would write it\n"
                 " time , acceleration \n" + rows, encoding="utf-8")
    return read_record(p)


def logger_summary(logged: RigRecord, original: RigRecord) -> str:
    """The logger copy's samples, rate (Hz), unit (and the unit as recorded) and RMS beside the original's.

    Parameters
    ----------
    logged : RigRecord
        From :func:`logger_copy`.
    original : RigRecord
        The record it copies.
    """
    return (f"logger copy: {len(logged.t)} samples at {logged.fs:.2f} Hz, unit {logged.unit} (recorded in "
            f"{logged.meta['unit_as_recorded']}); RMS {rms(logged):.3f} against {rms(original):.3f} {original.unit}")


def rms_summary(even: RigRecord, optimised: RigRecord, noise_rms: float) -> str:
    """The two records' RMS (about the mean) and the optimised row's reduction 100 (1 - RMS_opt / RMS_even) %.

    Parameters
    ----------
    even, optimised : RigRecord
        The even and the optimised row's records.
    noise_rms : float
        The sensor noise they carry, in their unit (RMS).
    """
    r_ev, r_op = rms(even), rms(optimised)
    return (f"SYNTHETIC records: RMS {even.name} even {r_ev:.2f} {even.unit}, optimised {r_op:.2f} {optimised.unit} "
            f"({100 * (1 - r_op / r_ev):.0f} % lower; sensor noise {noise_rms:g} {even.unit} RMS)")
