"""One parameterised optimisation run (notebook ``05a-one-optimisation``): its case, name and record.

* :func:`thesis_case` finds the chapter-6 case a parameter set is, if it is one of the 24;
* :func:`case_table` is the table the notebook opens with: each parameter, this run's value, the
  default, and for one of the 24 cases the thesis's claim;
* :func:`result_name` names the result file after every parameter that differs from the default, so
  two runs never overwrite each other;
* :func:`result_record` is the JSON record: parameters, result, cross-speed changes, provenance and
  the run's start time, duration, host, Python and BLAS settings.
"""
from __future__ import annotations

import pandas as pd

from ..provenance import run_info, stamp
from ..thesis import chapter6 as c6
from .parameters import optimisation_parameters, optimisation_result_name

__all__ = ["DEFAULTS", "thesis_case", "case_table", "result_name", "result_record"]

#: The defaults of :func:`bitlab.parameters.optimisation_parameters`, normalised (rpm as a list).
DEFAULTS = optimisation_parameters()

_THESIS_SETTINGS = {"min_gap_deg": 9.0, "cone_to_bit_ratio": 2.0, "damping_ratio": 0.01}


def thesis_case(params: dict):
    """The :class:`bitlab.chapter6.Case` with these mode, inserts and speeds under the thesis's settings
    (9 degree gap, ratio 2, 1 % damping), or None."""
    if any(abs(float(params[k]) - v) > 1e-12 for k, v in _THESIS_SETTINGS.items()):
        return None
    speeds = tuple(float(r) for r in params["rpm"])
    for case in c6.cases():
        if case.motion == params["mode"] and case.n_inserts == params["n_inserts"] and case.rpms == speeds:
            return case
    return None


def _fmt(v):
    if isinstance(v, (list, tuple)):
        return ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v)
    return f"{v:g}" if isinstance(v, float) else str(v)


def case_table(params: dict) -> pd.DataFrame:
    """Parameter, this run's value, the default, and whether it differs; then the thesis's case, if any."""
    rows = [{"parameter": k, "this run": _fmt(v), "default": _fmt(DEFAULTS[k]),
             "differs from default": "yes" if v != DEFAULTS[k] else ""} for k, v in params.items()]
    case = thesis_case(params)
    rows.append({"parameter": "thesis case", "this run": f"Table {case.table}: {case.label}" if case else
                 "not one of the thesis's 24 cases", "default": "Table 6-9: axial, 20 inserts, 150 rpm",
                 "differs from default": ""})
    if case:
        rows.append({"parameter": "thesis's claimed reduction (%)", "this run": f"{c6.thesis_reduction(case):.1f}",
                     "default": "", "differs from default": ""})
    return pd.DataFrame(rows).set_index("parameter")


def result_name(params: dict) -> str:
    """The run's file name: :func:`bitlab.runs.parameters.optimisation_result_name` (mode, inserts, speeds,
    method and seed, then every other parameter that differs from its default), the same as notebook 05's
    and a sweep's, so two runs never share a file."""
    return optimisation_result_name(params)


def result_record(params: dict, optimum, cross: dict, start: float) -> dict:
    """The run's JSON record (``start``: :func:`time.time` at the start of the run)."""
    case = thesis_case(params)
    return {"parameters": params, "result": optimum.to_dict(),
            "cross_speed_change_pct": {f"{k:g}": v for k, v in cross.items()},
            "thesis_case": ({"table": case.table, "label": case.label,
                             "claimed_reduction_pct": c6.thesis_reduction(case)} if case else None),
            "run": run_info(start), "provenance": stamp()}
