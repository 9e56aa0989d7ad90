"""The run record of an optimisation: its one writer and its one reader.

A run writes one JSON file, ``{"parameters", "result", "cross_speed_change_pct", "thesis_case", "run",
"provenance"}``: the parameters as :func:`bitlab.runs.parameters.optimisation_parameters` returns them, the
:class:`bitlab.RowOptimum` as its ``to_dict``, the change of the optimum's energy against the even row at other
speeds (%, keyed by rpm), the chapter-6 case the parameters are (or null), where and how the run happened
(:func:`bitlab.provenance.run_info`, or null) and :func:`bitlab.provenance.stamp`. Numbers are written at the
precision they have (:func:`bitlab.records.at_stored_precision`; a cross-speed change to 1e-4 pp). The file is
named by :func:`bitlab.runs.parameters.optimisation_result_name` (every non-default parameter), so two runs
never share a file.

Notebooks 05 and 05a and the explorer's *Save* write it with :func:`write_optimisation_record`; a sweep reads
its run folders' result files with :func:`result_fields`.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from .. import provenance
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG
from ..patterns.search import RowOptimum
from ..records import STORED_DECIMALS, Record, at_stored_precision
from ..thesis import chapter6 as c6
from .parameters import SLUG_KEYS, optimisation_result_name

__all__ = ["OptimisationRecord", "optimisation_record", "read_optimisation_record", "result_fields", "thesis_case",
           "write_optimisation_record"]

_THESIS_SETTINGS = {"min_gap_deg": DEFAULT_MIN_GAP_DEG, "cone_to_bit_ratio": DEFAULT_CONE_TO_BIT_RATIO,
                    "damping_ratio": DEFAULT_DAMPING_RATIO}


def thesis_case(params: dict):
    """The :class:`bitlab.thesis.chapter6.Case` with these motion, inserts and speeds under the thesis's settings
    (9 degree gap, ratio 2, 1 % damping), or None.

    Parameters
    ----------
    params : dict
        The run's parameters: ``motion``, ``n_inserts`` and ``rpm`` are matched against the chapter-6 cases.
    """
    if any(abs(float(params[k]) - v) > 1e-12 for k, v in _THESIS_SETTINGS.items()):
        return None
    speeds = tuple(float(r) for r in params["rpm"])
    for case in c6.cases():
        if case.motion == params["motion"] and case.n_inserts == params["n_inserts"] and case.rpms == speeds:
            return case
    return None


@dataclass(frozen=True)
class OptimisationRecord(Record):
    """What one optimisation run produced (a :class:`bitlab.records.Record`).

    Attributes
    ----------
    parameters : dict
        The run's parameters (``motion``, ``n_inserts``, ``rpm`` list in rpm, ``method``, ``seed``,
        ``min_gap_deg``, ``cone_to_bit_ratio``, ``damping_ratio``, ``budget``, ...).
    result : RowOptimum
        The optimum.
    cross_speed_change_pct : dict
        {rpm as text, e.g. "60": % change of the optimum's RMS energy against the even row}.
    thesis_case : dict or None
        ``table``, ``label`` and ``claimed_reduction_pct`` (%) of the chapter-6 case the run is, if it is one.
    run : dict or None
        :func:`bitlab.provenance.run_info` of a timed run (start, duration in s, host, Python, BLAS).
    provenance : dict
        :func:`bitlab.provenance.stamp` of the run.
    """

    parameters: dict
    result: RowOptimum
    cross_speed_change_pct: dict
    thesis_case: dict = None
    run: dict = None
    provenance: dict = field(default_factory=dict)

    @property
    def file_name(self) -> str:
        """The record's file name: every parameter that differs from its default is in it
        (:func:`bitlab.runs.parameters.optimisation_result_name`), so two runs never share a file."""
        return optimisation_result_name(self.parameters)

    def to_pandas(self):
        """The change of the optimum's RMS energy against the even row at each speed: ``rpm`` and
        ``change_pct`` (%); the result's scalars in ``attrs``.

        Returns
        -------
        pandas.DataFrame
            One row per speed.
        """
        import pandas as pd
        frame = pd.DataFrame({"rpm": [float(k) for k in self.cross_speed_change_pct],
                              "change_pct": [float(v) for v in self.cross_speed_change_pct.values()]})
        frame.attrs.update(self.result.to_pandas().attrs)
        return frame

    def plot(self, ax=None):
        """The optimum row (:meth:`bitlab.patterns.search.RowOptimum.plot`).

        Parameters
        ----------
        ax : matplotlib.projections.polar.PolarAxes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        return self.result.plot(ax)

    def to_dict(self) -> dict:
        """JSON-ready dict, numbers at the precision they have (:func:`bitlab.records.at_stored_precision`)."""
        out = super().to_dict()
        out["result"] = at_stored_precision(out["result"])
        digits = STORED_DECIMALS["reduction_pct"]
        out["cross_speed_change_pct"] = {k: round(float(v), digits) + 0.0
                                         for k, v in out["cross_speed_change_pct"].items()}
        if out["run"] is not None:
            out["run"] = at_stored_precision(out["run"])
        return out


def optimisation_record(params: dict, optimum: RowOptimum, cross: dict, start: float | None = None
                        ) -> OptimisationRecord:
    """The record of one run, stamped with the current provenance.

    Parameters
    ----------
    params : dict
        The run's checked parameters (:func:`bitlab.runs.parameters.optimisation_parameters`).
    optimum : RowOptimum
        The result of :func:`bitlab.optimise_row`.
    cross : dict
        {rpm: % change}, e.g. :func:`bitlab.runs.single_run.cross_speed_change`.
    start : float, optional
        :func:`time.time` at the start of the run (s since the epoch): the record then holds
        :func:`bitlab.provenance.run_info`; None: ``run`` is null.

    Returns
    -------
    OptimisationRecord
        Parameters, result, cross-speed change, thesis case, run and provenance, ready for JSON.
    """
    missing = [k for k in SLUG_KEYS if k not in params]
    if missing:
        raise ValueError(f"params lacks {missing}; allowed: the dict of optimisation_parameters()")
    if not isinstance(optimum, RowOptimum):
        raise TypeError(f"optimum = {type(optimum).__name__}; allowed: a RowOptimum")
    case = thesis_case(params)
    case_fields = ({"table": case.table, "label": case.label, "claimed_reduction_pct": c6.thesis_reduction(case)}
                   if case else None)
    return OptimisationRecord(dict(params), optimum, {f"{float(k):g}": float(v) for k, v in cross.items()},
                              case_fields, None if start is None else provenance.run_info(start), provenance.stamp())


def write_optimisation_record(out_dir, params: dict, optimum: RowOptimum, cross: dict,
                              start: float | None = None) -> Path:
    """Build the run's record and write it atomically to ``out_dir`` / its :attr:`~OptimisationRecord.file_name`.

    Parameters
    ----------
    out_dir : str or Path
        Folder of the result (created if missing), non-empty.
    params, optimum, cross, start
        As for :func:`optimisation_record`.

    Returns
    -------
    Path
        The written file.
    """
    if not str(out_dir).strip():        # Path("") is ".", which would put the file where the kernel runs
        raise ValueError("out_dir = '' is empty; allowed: a folder path for the result file")
    record = optimisation_record(params, optimum, cross, start)
    return record.save(Path(out_dir) / record.file_name)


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
    return OptimisationRecord.load(path)


def result_fields(path) -> dict:
    """The flat result fields of a run's JSON file: the ``result`` of an optimisation record, else the file's
    ``result`` (a sweep's ``result.json``), else the file.

    Parameters
    ----------
    path : str or Path
        A result file of a notebook run or a sweep task.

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
