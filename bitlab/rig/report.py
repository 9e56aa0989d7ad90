"""The tables of notebook 10 (chapter 10, the test rig): parts, subsystems, press loads, test plan, orders.

Each function returns a pandas object built from :mod:`bitlab.rig.plan` and :mod:`bitlab.rig.records`, so the
notebook only shows it. Forces in lbf and pressures in psi beside SI, as the thesis prints them.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import data, paths
from ..checks import check_int, check_real
from ..defaults import BEARING_BIT_RPM, REQUIRED_LIFE_H
from ..units import n_to_lbf
from .plan import TORQUE_RANGE_FTLBF, WOB_PER_CONE_RANGE_LBF, PressEquivalence, TestPlan, demonstrated_confidence
from .records import RigRecord
from .spectra import order_spectrum

__all__ = ["check_parameters", "field_conditions", "parts_table", "subsystems_table", "press_summary", "press_table", "plan_table",
           "order_amplitudes"]

_BEARINGS = ("front", "back")


def check_parameters(confidence: float, noise_rms: float) -> None:
    """Refuse notebook 10's study parameters outside their ranges before any long work.

    Parameters
    ----------
    confidence : float
        Demonstration confidence of the zero-failure test, in [0, 1].
    noise_rms : float
        Sensor noise of the virtual accelerometer, m/s^2, in [0, 1000].

    Raises
    ------
    ValueError
        Naming the parameter, its value and the allowed range.
    """
    check_real("confidence", confidence, lo=0.0, hi=1.0)
    check_real("noise_rms", noise_rms, lo=0.0, hi=1e3)


def field_conditions(bit_rpm=None, wob_per_cone_lbf=None, torque_ftlbf=None) -> tuple:
    """The field conditions the rig reproduces, each ``None`` replaced by the thesis's value read from
    ``data/thesis/``: the bit speed of Table 8-5's hours (110 rpm), Table 8-1's upper weight on bit per cone
    (17,700 lbf) and upper rotary torque (15,300 ft-lbf).

    Parameters
    ----------
    bit_rpm : float, optional
        Field bit speed, rpm.
    wob_per_cone_lbf : float, optional
        Field weight on bit per cone, lbf.
    torque_ftlbf : float, optional
        Field rotary torque, ft-lbf.

    Returns
    -------
    (float, float, float)
        (bit rpm, weight per cone lbf, torque ft-lbf); given values are returned as floats, unchecked
        (:func:`bitlab.rig.plan.test_plan` checks them).
    """
    pick = lambda v, default: float(default if v is None else v)  # noqa: E731
    return (pick(bit_rpm, BEARING_BIT_RPM), pick(wob_per_cone_lbf, WOB_PER_CONE_RANGE_LBF[1]),
            pick(torque_ftlbf, TORQUE_RANGE_FTLBF[1]))


def parts_table() -> pd.DataFrame:
    """Table 10-1, the rig's standard parts, indexed by part (``data/thesis/table_10-1_standard_parts.csv``)."""
    return data.load_table("10-1").set_index("part")


def subsystems_table() -> pd.DataFrame:
    """The rig's subsystems of sections 10.2 to 10.6 (``data/thesis/chapter10_subsystems.csv``), by subsystem."""
    return data.read_csv(paths.THESIS_DATA / "chapter10_subsystems.csv").set_index("subsystem")


def press_summary(eq: PressEquivalence, wob_per_cone_lbf: float) -> str:
    """One sentence: the rig's life ratios when pressed with the field's weight per cone, and the press force
    (lbf) that gives the governing bearing its field load (1.452 x 17,700 = 25,702 lbf at Table 8-1's maxima).

    Parameters
    ----------
    eq : PressEquivalence
        From :func:`bitlab.rig.plan.press_equivalence` with the press force equal to ``wob_per_cone_lbf``.
    wob_per_cone_lbf : float
        The field's weight on bit per cone, lbf.
    """
    wob = check_real("wob_per_cone_lbf", wob_per_cone_lbf, lo=0.0, lo_open=True)
    gov = eq.governing_bearing
    m = eq.matching_factors[gov]
    return (f"pressed with the field's {wob:,.0f} lbf per cone, the rig gives the front bearing "
            f"{eq.life_ratios['front']:.2f} x and the back {eq.life_ratios['back']:.2f} x its field life; "
            f"the {gov} bearing governs: the press must apply {m:.3f} x the weight per cone = {wob * m:,.0f} lbf")


def press_table(eq: PressEquivalence) -> pd.DataFrame:
    """Per bearing (columns "front", "back"): the press's and the field's radial and axial loads (lbf, rounded),
    P_press / P_field (ISO 281's equivalent load, eq. 8-9), the life ratio (P_field / P_press)^(10/3) and the
    press factor matching the field (front 1.452 and back 1.178 at Table 8-1's maxima).

    Parameters
    ----------
    eq : PressEquivalence
        The press force and the field loads to compare (:func:`bitlab.rig.plan.press_equivalence`).
    """
    rows = {}
    for k in _BEARINGS:
        rows[k] = {"press radial (lbf)": round(n_to_lbf(eq.press[k].radial_n)),
                   "press axial (lbf)": round(n_to_lbf(eq.press[k].axial_n)),
                   "field radial (lbf)": round(n_to_lbf(eq.field[k].radial_n)),
                   "field axial (lbf)": round(n_to_lbf(eq.field[k].axial_n)),
                   "P press / P field": round(1 / eq.matching_factors[k], 3),
                   "rig life / field life": round(eq.life_ratios[k], 2),
                   "press factor matching the field": round(eq.matching_factors[k], 3)}
    return pd.DataFrame(rows)


def plan_table(plan: TestPlan, eq: PressEquivalence, target_l10_h: float = REQUIRED_LIFE_H) -> pd.DataFrame:
    """The test plan as one ``value`` column: press force (kN, lbf), matching factor, cone speed (rpm), drum
    pressure (MPa, psi), hours per cone, cone-hours, cone revolutions (millions), the back bearing's life ratio,
    the hours needed if pressed with the bare weight per cone (hours x the governing bearing's life ratio of
    ``eq``), and the confidence the plan demonstrates for ``target_l10_h`` (h; the plan's own confidence).

    Parameters
    ----------
    plan : TestPlan
        From :func:`bitlab.rig.plan.test_plan`.
    eq : PressEquivalence
        The press pressed with the bare weight per cone (:func:`bitlab.rig.plan.press_equivalence`).
    target_l10_h : float
        The L10 life the test demonstrates, h (default the 200 h of section 8.2).
    """
    bare = plan.hours_per_cone * eq.life_ratios[plan.governing_bearing]
    shown = demonstrated_confidence(plan.hours_per_cone, target_l10_h, plan.n_cones, plan.weibull_slope)
    values = {"press force (kN)": round(plan.press_force_n / 1e3, 1), "press force (lbf)": round(plan.press_force_lbf),
              "press factor matching the field": round(plan.matching_factor, 3),
              "cone speed (rpm)": plan.cone_rpm, "drum pressure (MPa)": round(plan.drum_pressure_pa / 1e6, 2),
              "drum pressure (psi)": round(plan.drum_pressure_psi), "hours per cone": round(plan.hours_per_cone),
              "cone-hours in all": round(plan.cone_hours),
              "cone revolutions per cone (millions)": round(plan.cone_revolutions / 1e6, 2),
              "back bearing: rig life / field life": round(plan.life_ratios["back"], 2),
              "hours per cone if pressed with the bare weight per cone": round(bare),
              "check: confidence demonstrated": round(shown, 4)}
    return pd.Series(values, name="value", dtype=object).to_frame()


def order_amplitudes(even: RigRecord, optimised: RigRecord, n_inserts: int, harmonics: int = 7,
                     max_order: int = 160) -> pd.DataFrame:
    """Order-spectrum amplitudes (the records' unit, m/s^2) of two records at the insert order N and its
    harmonics 2N ... ``harmonics`` N, each read at the spectrum bin nearest the order
    (:func:`bitlab.rig.records.order_spectrum` up to ``max_order``).

    Parameters
    ----------
    even, optimised : RigRecord
        The even row's and the optimised row's records (SYNTHETIC records of the virtual rig in notebook 10).
    n_inserts : int
        Inserts of the row, N.
    harmonics : int
        Highest multiple of N shown.
    max_order : int
        Highest order of the spectra.
    """
    n = check_int("n_inserts", n_inserts, lo=1)
    orders = [n * k for k in range(1, check_int("harmonics", harmonics, lo=1) + 1)]
    cols = {}
    for label, rec in (("even row", even), ("optimised row", optimised)):
        o, a = order_spectrum(rec, max_order=max_order)
        cols[f"{label} ({rec.unit})"] = [float(a[np.argmin(np.abs(o - k))]) for k in orders]
    return pd.DataFrame(cols, index=pd.Index(orders, name="order (SYNTHETIC)"))
