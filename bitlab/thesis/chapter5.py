"""Thesis chapter 5 reproduced as tables (notebook 05): the cone speed, resonances, the build-up, contact pulses.

* :func:`cone_speed_readings`: the two readings of eq. 4-1's d/D against chapter 11's 100 Hz and
  Table 8-5's hours;
* :func:`resonance_table`: the insert-passing frequency of even rows against the nearest natural frequency;
* :func:`even_row_build_ups` and :func:`settling_table`: the build-up from rest (Figs. 5-4 to 5-9);
* :func:`pulse_sensitivity_table` and :func:`pulse_mesh_table`: the finite contact pulse beside the thesis's
  point impulse, from :mod:`bitlab.thesis.convergence`.

The speeds are the thesis's (:data:`bitlab.thesis.chapter6.SINGLE_SPEEDS`), the chapter-11 example and
Table 8-5 are read from ``data/thesis/``.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import data
from ..defaults import BEARING_BIT_RPM, DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO
from ..vibration import excitation as ex
from ..vibration.contact import DEFAULT_PULSE_S
from ..vibration.energy import energy_model
from .chapter6 import SINGLE_SPEEDS
from .convergence import energy_mesh_convergence, pulse_sensitivity

__all__ = ["MOTIONS_SHOWN", "PULSE_DURATIONS_S", "ROW_SIZES", "cone_speed_readings", "even_row_build_ups",
           "pulse_mesh_convergence",
           "pulse_mesh_table", "pulse_sensitivity_table", "resonance_table", "settling_table"]

#: The motions in the order notebook 05 shows them.
MOTIONS_SHOWN = ("lateral", "torsional", "axial")
#: The row sizes of chapter 6's 24 cases.
ROW_SIZES = (6, 20)
#: Contact durations of notebook 05's pulse study (s): the point impulse, 1 ms, 3 ms and the default.
PULSE_DURATIONS_S = (0.0, 1e-3, 3e-3, DEFAULT_PULSE_S)


def _speed(r):
    """A speed as the notebook prints it: 60, not 60.0."""
    return int(r) if float(r).is_integer() else float(r)


def cone_speed_readings() -> pd.DataFrame:
    """The cone period (s), chapter 11's insert-passing frequency (Hz) and Table 8-5's hours under both
    readings of eq. 4-1: cone-to-bit ratio 2 (bitlab) and the literal d/D = 2 (ratio 1/2).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``reading``; only ratio 2 gives chapter 11's 100 Hz and (within the rounding of
        "35 million") Table 8-5's 2625 h.
    """
    text = data.text_values()
    n, rpm = int(text["resonance_example_inserts"]), text["resonance_example_rpm"]
    life_mrev = float(data.load_table("8-5").set_index("bearing").loc["back", "life_mrev"])
    rows = []
    for ratio, label in ((DEFAULT_CONE_TO_BIT_RATIO, "cone 2x bit (bitlab)"),
                         (1.0 / DEFAULT_CONE_TO_BIT_RATIO, "literal d/D = 2")):
        rows.append({"reading": label, "cone_to_bit_ratio": ratio,
                     f"T at {rpm:g} rpm (s)": ex.cone_period_s(rpm, ratio),
                     f"{n} inserts at {rpm:g} rpm (Hz)": ex.insert_passing_frequency_hz(n, rpm, ratio),
                     f"hours for {life_mrev:g}e6 cone rev at {BEARING_BIT_RPM:g} rpm":
                         round(life_mrev * 1e6 * ex.cone_period_s(BEARING_BIT_RPM, ratio) / 3600, 0)})
    return pd.DataFrame(rows).set_index("reading")


def resonance_table(drillstring, inserts=ROW_SIZES, rpms=SINGLE_SPEEDS, motions=MOTIONS_SHOWN) -> pd.DataFrame:
    """The insert-passing frequency of each even row and speed against the nearest natural frequency.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    inserts : tuple of int
        Row sizes.
    rpms : tuple of float
        Bit speeds (rpm).
    motions : tuple of str
        Motions.

    Returns
    -------
    pandas.DataFrame
        Indexed by (motion, inserts, rpm): excitation (Hz, eq. 4-1), nearest mode number, its frequency (Hz)
        and the detuning 100 (f_exc / f_k - 1) (%).
    """
    rows = []
    for motion in motions:
        fn = drillstring.natural_frequencies(motion)
        for n in inserts:
            for r in rpms:
                fexc = float(ex.insert_passing_frequency_hz(n, r))
                k = int(np.argmin(np.abs(fn - fexc)))
                rows.append({"motion": motion, "inserts": n, "rpm": _speed(r), "excitation (Hz)": fexc,
                             "nearest mode": k + 1, "its frequency (Hz)": round(float(fn[k]), 2),
                             "detuning (%)": round(100 * (fexc / fn[k] - 1), 1)})
    return pd.DataFrame(rows).set_index(["motion", "inserts", "rpm"])


def even_row_build_ups(drillstring, inserts=ROW_SIZES, rpms=SINGLE_SPEEDS, seconds: float = 90.0,
                       damping_ratio: float = DEFAULT_DAMPING_RATIO, motions=MOTIONS_SHOWN) -> dict:
    """The build-up from rest of the even rows (Figs. 5-4 to 5-9), closed form.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    inserts : tuple of int
        Row sizes.
    rpms : tuple of float
        Bit speeds (rpm).
    seconds : float
        Simulated time from rest (s); each speed runs int(seconds / T) cone revolutions.
    damping_ratio : float
        Modal damping ratio.
    motions : tuple of str
        Motions.

    Returns
    -------
    dict
        (motion, n_inserts) -> {rpm: :class:`bitlab.vibration.curves.BuildUp`}, the input of
        :func:`bitlab.vibration.figures.build_up_grid`.
    """
    out = {}
    for motion in motions:
        e = energy_model(drillstring, motion, damping_ratio)
        for n in inserts:
            out[(motion, n)] = {_speed(r): e.build_up(ex.even_row(n), r, revolutions=int(seconds / ex.cone_period_s(r)))
                                for r in rpms}
    return out


def settling_table(build_ups: dict, rel_tol: float = 0.01) -> pd.DataFrame:
    """Steady RMS energy (J) and the revolutions and seconds to come within ``rel_tol`` of it.

    Parameters
    ----------
    build_ups : dict
        :func:`even_row_build_ups`.
    rel_tol : float
        Relative band (default 1 %).

    Returns
    -------
    pandas.DataFrame
        Indexed by (motion, inserts, rpm).
    """
    pct = f"{100 * rel_tol:g} %"
    rows = []
    for (motion, n), by_rpm in build_ups.items():
        for r, b in by_rpm.items():
            revs = b.revolutions_to_within(rel_tol)
            rows.append({"motion": motion, "inserts": n, "rpm": r, "steady RMS (J)": b.steady_rms,
                         f"revolutions to within {pct}": revs, f"seconds to within {pct}": revs * b.period_s})
    return pd.DataFrame(rows).set_index(["motion", "inserts", "rpm"])


def pulse_sensitivity_table(drillstring, params: dict, durations_s=PULSE_DURATIONS_S) -> pd.DataFrame:
    """The even row's energy and the optimum's reduction for each contact duration (section 4.5's impulse
    widened to a half-sine pulse), from :func:`bitlab.thesis.convergence.pulse_sensitivity`.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    params : dict
        The run's parameters (:func:`bitlab.runs.parameters.optimisation_parameters`): motion, n_inserts,
        rpm, seed and damping_ratio are used.
    durations_s : tuple of float
        Pulse durations (s); 0 is the point impulse.

    Returns
    -------
    pandas.DataFrame
        Columns ``pulse (ms)``, ``even energy (J)`` (4 significant digits, text), ``optimum's reduction (%)``.
    """
    sens = pulse_sensitivity(drillstring, params["motion"], params["n_inserts"], params["rpm"], list(durations_s),
                             seed=params["seed"], damping_ratio=params["damping_ratio"])
    return pd.DataFrame({"pulse (ms)": (1e3 * sens["pulse_s"]).round(2),
                         "even energy (J)": sens["even_energy_j"].map(lambda v: f"{v:.4g}"),
                         "optimum's reduction (%)": sens["reduction_pct"].round(1) + 0.0})


def pulse_mesh_table(conv: dict) -> pd.DataFrame:
    """Mesh convergence of the even row's energy (J, text) and the optimum's reduction (%) under the pulse,
    beside the point impulse's energy, per motion.

    Parameters
    ----------
    conv : dict
        Motion -> :func:`bitlab.thesis.convergence.energy_mesh_convergence` table.

    Returns
    -------
    pandas.DataFrame
        Indexed by (motion, elements): modes, modes kept by the reduced model, and the three results.
    """
    def one(t):
        return t.set_index("elements").assign(
            **{"even, pulse (J)": t["even_pulse_j"].map(lambda v: f"{v:.4g}").to_numpy(),
               "even, point impulse (J)": t["even_point_j"].map(lambda v: f"{v:.4g}").to_numpy(),
               "optimum, pulse (%)": t["reduction_pulse_pct"].round(1).to_numpy() + 0.0})[
            ["modes", "modes_kept", "even, pulse (J)", "optimum, pulse (%)", "even, point impulse (J)"]]
    return pd.concat({m: one(t) for m, t in conv.items()})


def pulse_mesh_convergence(elements=(16, 32, 64, 128, 256, 512), n_inserts: int = 6, rpm: float = 150.0,
                           motions=("lateral", "axial", "torsional"), tolerance: float = 1e-4) -> dict:
    """:func:`bitlab.thesis.convergence.energy_mesh_convergence` of each motion (notebook 05's refinement study).

    Parameters
    ----------
    elements : tuple of int
        Element counts (multiples of 16).
    n_inserts : int
        Inserts of the row (6: the default pulses do not overlap at 150 rpm).
    rpm : float
        Bit speed (rpm).
    motions : tuple of str
        Motions.
    tolerance : float
        Relative RMS error of the reduced model.
    """
    return {m: energy_mesh_convergence(m, elements, n_inserts=n_inserts, rpm=rpm, tolerance=tolerance) for m in motions}
