"""The JSON record of one row optimisation, in the one schema of :mod:`bitlab.runs.records` that notebook 05,
notebook 05a and every sweep write: ``{"parameters", "result", "cross_speed_change_pct", "provenance"}``, in a
file named by :func:`bitlab.runs.parameters.optimisation_result_name` (every non-default parameter), written
atomically.
"""
from __future__ import annotations

import inspect
from pathlib import Path

from .. import provenance
from ..runs import records as run_records
from ..runs.parameters import optimisation_parameters, optimisation_result_name

__all__ = ["CROSS_SPEEDS", "optimisation_record", "record_file_name", "write_record"]

#: Speeds (rpm) of the cross-speed changes notebook 05 records, besides the optimised ones.
CROSS_SPEEDS = (60.0, 75.0, 90.0, 120.0, 150.0)


def optimisation_record(string, params: dict, opt) -> dict:
    """The record of ``opt`` (a :class:`bitlab.RowOptimum`) found with ``params`` on ``string``, as a dict.

    ``params`` are notebook 05's parameters (mode, n_inserts, rpm, method, seed, min_gap_deg,
    cone_to_bit_ratio, damping_ratio, budget), checked by :func:`bitlab.runs.parameters.optimisation_parameters`;
    any further key (e.g. ``pulse_s``) is kept as given.

    Parameters
    ----------
    string : Drillstring
        The drillstring the optimum was found on (for its cross-speed changes).
    params : dict
        Notebook 05's parameters (rpm in rev/min, angles in degrees, SI otherwise).
    opt : RowOptimum
        The optimisation result.
    """
    known = set(inspect.signature(optimisation_parameters).parameters)
    extra = {k: v for k, v in params.items() if k not in known}
    p = dict(optimisation_parameters(**{k: v for k, v in params.items() if k not in extra}), **extra)
    speeds = sorted(set(CROSS_SPEEDS) | set(p["rpm"]))
    return run_records.optimisation_record(p, opt, opt.cross_speed(string, speeds)).to_dict()


def record_file_name(params: dict) -> str:
    """:func:`bitlab.runs.parameters.optimisation_result_name` of ``params`` (every non-default parameter).

    Parameters
    ----------
    params : dict
        The optimisation's parameters, as in the record's ``"parameters"``.
    """
    return optimisation_result_name(params)


def write_record(record: dict, folder) -> Path:
    """Write ``record`` atomically into ``folder`` (created) under :func:`record_file_name`; returns the path.

    Parameters
    ----------
    record : dict
        A record from :func:`optimisation_record`.
    folder : str or path
        Output folder (created if missing), non-empty.
    """
    if not str(folder).strip():
        raise ValueError("folder = '' is empty; allowed: a folder path for the result file")
    return provenance.write_json_atomic(Path(folder) / record_file_name(record["parameters"]), record)
