"""One parameterised optimisation run (notebook ``05a-one-optimisation``): its case, name and record.

* :func:`case_table` is the table the notebook opens with: each parameter, this run's value, the
  default, and for one of the 24 cases the thesis's claim;
* the result file is named by :func:`bitlab.runs.parameters.optimisation_result_name` after every parameter
  that differs from the default, so two runs never overwrite each other;
* :func:`check_result_dir` refuses, in the notebook's first cell, a ``result_dir`` the result could not be
  written to (a file, a folder that cannot be written), before the optimisation;
* :func:`optimise`, :func:`optimum_text`, :func:`optimum_table`, :func:`cross_speed_change`,
  :func:`cross_speed_table`, :func:`run_figure` and :func:`run_table`: the run's steps as notebooks 05 and
  05a show them; :func:`bitlab.runs.records.write_optimisation_record` writes the run's record (with its
  thesis case, :func:`bitlab.runs.records.thesis_case`).
"""
from __future__ import annotations

import os
import tempfile

import numpy as np
import pandas as pd

from ..patterns.search import optimise_row
from ..thesis import chapter6 as c6
from ..vibration.energy import energy_model
from ..vibration.excitation import cyclic_gaps_deg, even_row
from ..vibration.figures import row_comparison_figure
from ..checks import BadTypeError, type_phrase
from .parameters import optimisation_parameters, optimisation_result_name
from .records import thesis_case, write_optimisation_record
from .store import check_out_dir

__all__ = ["CROSS_SPEEDS", "DEFAULTS", "case_table", "check_result_dir", "cross_speed_change", "cross_speed_table", "optimise",
           "optimum_table", "optimum_text", "run_figure", "run_table", "save_run"]

#: Speeds (rpm) at which a run's optimum is compared with the even row: the thesis's 60, 75, 90 and
#: 150 rpm (Tables 6-2..6-11) and 120 rpm between them; a run's own speeds are added.
CROSS_SPEEDS = (60.0, 75.0, 90.0, 120.0, 150.0)

#: The defaults of :func:`bitlab.runs.parameters.optimisation_parameters`, normalised (rpm as a list).
DEFAULTS = optimisation_parameters()

def _fmt(v):
    if isinstance(v, (list, tuple)):
        return ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v)
    return f"{v:g}" if isinstance(v, float) else str(v)


def case_table(params: dict) -> pd.DataFrame:
    """Parameter, this run's value, the default, and whether it differs; then the thesis's case, if any.

    Parameters
    ----------
    params : dict
        The run's parameters (notebook 05a's ``parameters`` cell, as papermill set them).
    """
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


def optimise(drillstring, params: dict, **kwargs):
    """:func:`bitlab.optimise_row` with a run's parameters.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    params : dict
        :func:`bitlab.runs.parameters.optimisation_parameters` (motion, n_inserts, rpm, method, seed,
        min_gap_deg, damping_ratio, cone_to_bit_ratio, budget, pulse_s, part, pulse_shape).
    **kwargs
        Passed on (e.g. ``progress=True``).

    Returns
    -------
    bitlab.RowOptimum
        The optimum row and its energies.
    """
    return optimise_row(drillstring, params["motion"], params["n_inserts"], params["rpm"], method=params["method"],
                        seed=params["seed"], min_gap_deg=params["min_gap_deg"], damping_ratio=params["damping_ratio"],
                        cone_to_bit_ratio=params["cone_to_bit_ratio"], budget=params["budget"],
                        pulse_s=params.get("pulse_s", 0.0), part=params.get("part", "total"),
                        pulse_shape=params.get("pulse_shape", "half-sine"), **kwargs)


def optimum_text(params: dict, optimum) -> str:
    """The run in four lines: case, reduction against the even row (%, energies in J), angles (deg, 0.1),
    smallest gap (deg) against the limit.

    Parameters
    ----------
    params : dict
        The run's parameters.
    optimum : bitlab.RowOptimum
        The optimisation result.
    """
    return "\n".join([
        f"{params['motion']}, {params['n_inserts']} inserts at {params['rpm']} rpm, method {params['method']!r}, "
        f"seed {params['seed']}:",
        f"  reduction against the even row: {optimum.reduction_pct:.1f} %  "
        f"({optimum.even_energy_j:.4g} J -> {optimum.energy_j:.4g} J)",
        f"  angles (deg): {np.round(optimum.angles_deg, 1).tolist()}",
        f"  smallest gap: {cyclic_gaps_deg(optimum.angles_deg).min():.2f} deg (limit {params['min_gap_deg']:g})"])


def optimum_table(params: dict, optimum) -> pd.DataFrame:
    """bitlab's optimum beside the even row and, for one of the thesis's 24 cases, the thesis's claim and
    its published row evaluated by bitlab (Tables 6-2..6-11).

    Parameters
    ----------
    params : dict
        The run's parameters.
    optimum : bitlab.RowOptimum
        The optimisation result.

    Returns
    -------
    pandas.DataFrame
        Rows: bitlab optimum, even row[, thesis claim (Table x), thesis row (bitlab model)]; columns
        reduction (%), RMS energy (J), smallest gap (deg). The search's evaluation count is in the result
        record, not here: it follows the search's path, which round-off changes from one BLAS kernel to
        another (7613 against 7615 for the default case), while the optimum does not.
    """
    rows = {"bitlab optimum": {"reduction (%)": optimum.reduction_pct, "RMS energy (J)": optimum.energy_j,
                               "smallest gap (deg)": float(cyclic_gaps_deg(optimum.angles_deg).min())},
            "even row": {"reduction (%)": 0.0, "RMS energy (J)": optimum.even_energy_j,
                         "smallest gap (deg)": 360.0 / params["n_inserts"]}}
    case = thesis_case(params)
    if case:
        rows[f"thesis claim (Table {case.table})"] = {"reduction (%)": c6.thesis_reduction(case)}
        th = c6.thesis_pattern(case)
        rows["thesis row (bitlab model)"] = {"reduction (%)": c6.evaluate_pattern(case, th),
                                             "smallest gap (deg)": float(cyclic_gaps_deg(th).min())}
    return pd.DataFrame(rows).T


def cross_speed_change(drillstring, params: dict, optimum) -> dict:
    """{rpm: change (%) of the optimum's RMS energy against the even row} at :data:`CROSS_SPEEDS` and the
    run's own speeds (:meth:`bitlab.RowOptimum.cross_speed`; negative is better).

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    params : dict
        The run's parameters.
    optimum : bitlab.RowOptimum
        The optimisation result.
    """
    return optimum.cross_speed(drillstring, sorted(set(CROSS_SPEEDS) | set(params["rpm"])))


def cross_speed_table(params: dict, cross: dict) -> pd.DataFrame:
    """The cross-speed changes (%) by speed (rpm), beside the thesis's published changes for one of its cases.

    Parameters
    ----------
    params : dict
        The run's parameters.
    cross : dict
        :func:`cross_speed_change`.
    """
    speeds = list(cross)
    table = pd.DataFrame({"bitlab optimum (%)": cross}, index=pd.Index(speeds, name="applied at (rpm)"))
    case = thesis_case(params)
    if case:
        pub = c6.thesis_cross_speed(case)
        table["thesis, published (%)"] = [pub.get(s) for s in speeds]
    return table


def run_figure(drillstring, params: dict, optimum, labels=("even row", "bitlab optimum")):
    """:func:`bitlab.vibration.figures.row_comparison_figure` of a run at its first speed: the even row
    and the optimum, 60 s of build-up for lateral motion (first mode 1.4 Hz), 5 s otherwise.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    params : dict
        The run's parameters.
    optimum : bitlab.RowOptimum
        The optimisation result.
    labels : tuple of str
        Legend labels of the even row and the optimum.
    """
    model = energy_model(drillstring, params["motion"], params["damping_ratio"])
    rpm = params["rpm"][0]
    return row_comparison_figure(model, {labels[0]: even_row(params["n_inserts"]), labels[1]: optimum.angles_deg},
                                 rpm, seconds=60.0 if params["motion"] == "lateral" else 5.0,
                                 cone_to_bit_ratio=params["cone_to_bit_ratio"],
                                 title=f"{params['motion']}, {params['n_inserts']} inserts, {rpm:g} rpm",
                                 point_impulse=params.get("pulse_s", 0.0) == 0)


def check_result_dir(result_dir, params: dict) -> str:
    """Refuse, before any work, a ``result_dir`` that the run's record could not be written into.

    Parameters
    ----------
    result_dir : str or Path
        Folder of the result (created by :func:`bitlab.runs.records.write_optimisation_record` if missing);
        empty: nothing will be written.
    params : dict
        The run's checked parameters (the result's file name, :func:`bitlab.runs.parameters.optimisation_result_name`, comes from them).

    Returns
    -------
    str
        The folder, absolute ("" for an empty ``result_dir``).

    Raises
    ------
    ValueError
        When ``result_dir`` is a file, lies under a file, cannot be written (a write is tried, so a read-only
        file system is caught whoever runs it), or the result's file name is taken by a folder.
    """
    if isinstance(result_dir, str) and not result_dir:
        return ""
    if not isinstance(result_dir, (str, os.PathLike)):
        raise BadTypeError(f"result_dir = {result_dir!r} is {type_phrase(result_dir)}; allowed: a folder path "
                           "(str) or '' to write nothing")
    folder = check_out_dir(result_dir, "result_dir")
    probe = folder
    while not probe.exists():
        probe = probe.parent
    try:
        with tempfile.TemporaryFile(dir=probe):
            pass
    except OSError as exc:
        raise ValueError(f"result_dir {folder}: cannot write in {probe} ({exc.strerror}); give a folder you can "
                         "write, or '' to write nothing") from None
    target = folder / optimisation_result_name(params)
    if target.is_dir():
        raise ValueError(f"result_dir {folder}: the result's file name {target.name} is a folder there; "
                         "move it or give another result_dir")
    return str(folder)


def save_run(result_dir, params: dict, optimum, cross: dict, start: float | None = None) -> str:
    """Write the run's record into ``result_dir`` (:func:`bitlab.runs.records.write_optimisation_record`) when one
    is given, and say what happened (a sweep passes one; an interactive run may leave it empty).

    Parameters
    ----------
    result_dir : str or Path
        Folder of the record; empty: nothing is written.
    params : dict
        The run's checked parameters (:func:`bitlab.runs.parameters.optimisation_parameters`).
    optimum : RowOptimum
        The run's result (:func:`optimise`).
    cross : dict
        :func:`cross_speed_change`.
    start : float, optional
        The run's start, seconds since the epoch (``time.time()``), for its duration.

    Returns
    -------
    str
        One line: the file written, or that nothing was.
    """
    if not result_dir:
        return "no result_dir given: nothing written (a sweep passes one)"
    return f"result written to {write_optimisation_record(result_dir, params, optimum, cross, start).name} in result_dir"


def run_table(params: dict) -> pd.DataFrame:
    """Where the run's record goes and what it carries beyond the tables above.

    The Python version, the BLAS settings, the start time, the duration and the host are written to the
    record (:func:`bitlab.runs.records.write_optimisation_record`) but not shown: they change from one machine
    to another, and a notebook's committed output must not.

    Parameters
    ----------
    params : dict
        The run's parameters.
    """
    return pd.Series({"result file name": optimisation_result_name(params),
                      "also in the record": "the search's evaluations; the run's Python version, BLAS settings, "
                                            "host, start time and duration"},
                     name="value").to_frame()
