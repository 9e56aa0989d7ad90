"""The run record of an optimisation (notebook 05), written and read in one place.

A run writes one JSON file: ``{"parameters": ..., "result": ..., "cross_speed_change_pct": ...,
"provenance": ...}``, the parameters as :func:`bitlab.runs.parameters.optimisation_parameters` returns them,
the :class:`bitlab.RowOptimum` as its ``to_dict``, the change of the optimum's energy against the even row at
other speeds (%, keyed by rpm) and :func:`bitlab.provenance.stamp`. Notebook 05 writes it with
:func:`write_optimisation_record`; :mod:`bitlab.runs.sweep` reads result files with :func:`result_fields`.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from .. import provenance
from ..patterns.search import RowOptimum
from ..records import Record
from .parameters import optimisation_result_name

__all__ = ["OptimisationRecord", "SLUG_KEYS", "optimisation_record", "read_optimisation_record", "result_fields",
           "write_optimisation_record"]

#: The parameters that name a run's result file.
SLUG_KEYS = ("mode", "n_inserts", "rpm", "method", "seed")


@dataclass(frozen=True)
class OptimisationRecord(Record):
    """What one optimisation run produced (a :class:`bitlab.records.Record`).

    Attributes
    ----------
    parameters : dict
        The run's parameters (``mode``, ``n_inserts``, ``rpm`` list in rpm, ``method``, ``seed``,
        ``min_gap_deg``, ``cone_to_bit_ratio``, ``damping_ratio``, ``budget``).
    result : RowOptimum
        The optimum.
    cross_speed_change_pct : dict
        {rpm as text, e.g. "60": % change of the optimum's RMS energy against the even row}.
    provenance : dict
        :func:`bitlab.provenance.stamp` of the run.
    """

    parameters: dict
    result: RowOptimum
    cross_speed_change_pct: dict
    provenance: dict

    @property
    def file_name(self) -> str:
        """The record's file name: every parameter that differs from its default is in it
        (:func:`bitlab.runs.parameters.optimisation_result_name`), so two runs never share a file."""
        return optimisation_result_name(self.parameters)


def optimisation_record(params: dict, optimum: RowOptimum, cross: dict) -> OptimisationRecord:
    """The record of one run, stamped with the current provenance.

    Parameters
    ----------
    params : dict
        The run's checked parameters (:func:`bitlab.runs.parameters.optimisation_parameters`).
    optimum : RowOptimum
        The result of :func:`bitlab.optimise_row`.
    cross : dict
        {rpm: % change}, e.g. ``optimum.cross_speed(drillstring, speeds)``.

    Returns
    -------
    OptimisationRecord
        Parameters, result, cross-speed change and provenance, ready for JSON.
    """
    missing = [k for k in SLUG_KEYS if k not in params]
    if missing:
        raise ValueError(f"params lacks {missing}; allowed: the dict of optimisation_parameters()")
    if not isinstance(optimum, RowOptimum):
        raise TypeError(f"optimum = {type(optimum).__name__}; allowed: a RowOptimum")
    return OptimisationRecord(dict(params), optimum, {f"{float(k):g}": float(v) for k, v in cross.items()},
                              provenance.stamp())


def write_optimisation_record(out_dir, params: dict, optimum: RowOptimum, cross: dict) -> Path:
    """Build the run's record and write it atomically to ``out_dir`` / its :attr:`~OptimisationRecord.file_name`.

    Parameters
    ----------
    out_dir : str or Path
        Folder of the result (created if missing).
    params, optimum, cross
        As for :func:`optimisation_record`.

    Returns
    -------
    Path
        The written file.
    """
    record = optimisation_record(params, optimum, cross)
    return provenance.write_json_atomic(Path(out_dir) / record.file_name, record.to_dict())


def read_optimisation_record(path) -> OptimisationRecord:
    """Read a record written by :func:`write_optimisation_record`.

    Parameters
    ----------
    path : str or Path
        The JSON file.

    Returns
    -------
    OptimisationRecord
        ``ValueError`` naming the file if it is not such a record.
    """
    raw = json.loads(Path(path).read_text())
    if not isinstance(raw, dict) or "result" not in raw or "parameters" not in raw:
        raise ValueError(f"path = {str(path)!r} is not an optimisation record (needs 'parameters' and 'result')")
    return OptimisationRecord.from_dict(raw)


def result_fields(path) -> dict:
    """The flat result fields of a run's JSON file: the ``result`` of an optimisation record, else the file.

    Parameters
    ----------
    path : str or Path
        A result file of a notebook run.

    Returns
    -------
    dict
        Field name -> JSON value.
    """
    raw = json.loads(Path(path).read_text())
    if not isinstance(raw, dict):
        return {"value": raw}
    if "result" in raw and "parameters" in raw:
        return read_optimisation_record(path).result.to_dict()
    return raw.get("result", raw)
