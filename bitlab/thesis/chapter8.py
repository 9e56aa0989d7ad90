"""Chapter 8 against the thesis: the bearing loads (eqs. 9-1..9-11), Table 8-5 under each reading of the
rating formulas, and the 200-hour requirement (section 8.2), as tables (notebook 08).

Every thesis number is read from ``data/thesis/`` (eqs. 9-x, Tables 8-1, 8-5, 9-2) and the operating point
(110 rpm, 200 h, two cone revolutions per bit revolution) from :mod:`bitlab.defaults`. Functions that take
``loads`` default to :func:`bitlab.bearings.design.thesis_loads` (eqs. 9-8..9-11 with bitlab's load model).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import data
from ..bearings import cone_loads
from ..bearings import formulas as bf
from ..bearings import rating as br
from ..bearings.design import thesis_bearings, thesis_loads, thesis_torque_geometry
from ..defaults import BEARING_BIT_RPM, DEFAULT_CONE_TO_BIT_RATIO, REQUIRED_LIFE_H, operating_loads
from ..units import m_to_inch, n_to_lbf

__all__ = ["READINGS", "bearing_loads_table", "cos_alpha_summary", "hours_check_summary", "hours_check_table",
           "readings_table", "requirement_table", "roller_diameter_table", "static_safety_readings",
           "static_safety_summary", "torque_geometry_summary", "torque_table", "wob_table"]

_SIDES = ("back", "front")
#: The readings of the rating formulas that notebook 08 sets beside Table 8-5 (name -> RatingAssumptions).
READINGS = {
    "ISO 281 / ISO 76 (bitlab default)": br.ISO,
    "no b_m (ANSI f_cm alone)": br.RatingAssumptions(b_m=1.0),
    "D = D_max": br.RatingAssumptions(roller_diameter="max"),
    "contact angle = cone angle": br.RatingAssumptions(contact_angle="cone"),
    "(i l)^(7/9) without cos(alpha)": br.THESIS_READING,
}


def _life_h_column() -> str:
    return f"life (h, {BEARING_BIT_RPM:g} rpm)"


def wob_table() -> pd.DataFrame:
    """Eqs. (9-1)..(9-3): the WOB share per bearing and its radial and axial parts, thesis (lbf) beside bitlab.

    Returns
    -------
    pandas.DataFrame
        Indexed by "equation": "thesis (lbf)", "bitlab (lbf)" (1 decimal) and "bitlab (N)" (whole newtons) of
        :func:`bitlab.bearings.cone_loads.wob_split` at Table 8-1's maximum WOB.
    """
    eqs = data.bearing_load_equations()
    wob = cone_loads.wob_split(operating_loads().wob_n)
    theta = data.bit_specification("cone_orientation_to_horizon")
    values = np.array([wob.per_bearing_n, wob.radial_n, wob.axial_n])
    return pd.DataFrame({"thesis (lbf)": eqs.loc[["9-1", "9-2", "9-3"], "value_lbf"].to_numpy(),
                         "bitlab (lbf)": np.round(n_to_lbf(values), 1), "bitlab (N)": np.round(values, 0)},
                        index=pd.Index(["9-1 share per bearing", f"9-2 radial (F sin {theta:g})",
                                        f"9-3 axial (F cos {theta:g})"], name="equation"))


def torque_geometry_summary(geometry=None) -> str:
    """Two lines: the contact points' X_i (in) and r_i / r_1 of the torque geometry, and the cone torque (N m)
    and point forces (lbf) of eqs. (9-4), (9-5) at Table 8-1's maximum torque.

    Parameters
    ----------
    geometry : TorqueGeometry, optional
        Default :func:`bitlab.bearings.design.thesis_torque_geometry`.
    """
    geo = thesis_torque_geometry() if geometry is None else geometry
    ts = cone_loads.torque_split(operating_loads().torque_nm, geo.r_m, geo.x_m)
    return (f"X_i (in): {np.round(m_to_inch(geo.x_m), 3).tolist()}   r_i / r_1: "
            f"{np.round(geo.r_m / geo.r1_m, 3).tolist()}\n"
            f"cone torque T_c = {ts.cone_torque_nm:.1f} N m per unit r_1 = {m_to_inch(geo.r1_m):g} in scale; "
            f"point forces (lbf): {np.round(n_to_lbf(ts.point_forces_n), 0).tolist()}")


def torque_table(geometry=None) -> pd.DataFrame:
    """Eqs. (9-6), (9-7): the mean torque forces on the front and back bearings, thesis beside bitlab (lbf).

    Parameters
    ----------
    geometry : TorqueGeometry, optional
        Default :func:`bitlab.bearings.design.thesis_torque_geometry`.
    """
    geo = thesis_torque_geometry() if geometry is None else geometry
    ts = cone_loads.torque_split(operating_loads().torque_nm, geo.r_m, geo.x_m)
    return pd.DataFrame({"thesis (lbf)": data.bearing_load_equations().loc[["9-6", "9-7"], "value_lbf"].to_numpy(),
                         "bitlab (lbf)": np.round([n_to_lbf(ts.front_n), n_to_lbf(ts.back_n)], 1)},
                        index=pd.Index(["9-6 front (points 1-2)", "9-7 back (points 3-4)"], name="equation"))


def bearing_loads_table(loads: dict | None = None) -> pd.DataFrame:
    """Eqs. (9-8)..(9-11): radial and axial loads of both bearings, thesis (lbf) beside bitlab (lbf, kN, %).

    Parameters
    ----------
    loads : dict, optional
        {"back", "front": :class:`~bitlab.bearings.cone_loads.BearingLoads`} (N).
    """
    loads = thesis_loads() if loads is None else loads
    th = data.bearing_load_equations().loc[["9-8", "9-9", "9-10", "9-11"], "value_lbf"].to_numpy()
    bl = np.array([loads["back"].radial_n, loads["back"].axial_n, loads["front"].radial_n, loads["front"].axial_n])
    return pd.DataFrame({"thesis (lbf)": th, "bitlab (lbf)": np.round(n_to_lbf(bl), 1),
                         "bitlab (kN)": np.round(bl / 1e3, 2),
                         "difference (%)": np.round(100 * (n_to_lbf(bl) / th - 1), 2)},
                        index=pd.Index(["9-8 back radial", "9-9 back axial", "9-10 front radial", "9-11 front axial"],
                                       name="equation"))


def readings_table(loads: dict | None = None, readings: dict | None = None) -> pd.DataFrame:
    """Table 8-4's bearings under each reading of the rating formulas, with Table 8-5's printed values.

    Parameters
    ----------
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.
    readings : dict, optional
        {name: RatingAssumptions}, default :data:`READINGS`.

    Returns
    -------
    pandas.DataFrame
        Indexed by ("reading", "bearing"): "life (Mrev)" (eq. 8-5), "life (h, 110 rpm)" (whole hours at
        :data:`bitlab.defaults.BEARING_BIT_RPM`), "static safety factor", "C (lbf)" (eq. 8-6), "C0 (lbf)"
        (eq. 8-8); the last rows ("thesis, Table 8-5") as printed, without capacities. Hours and
        capacities are nullable integers.
    """
    loads = thesis_loads() if loads is None else loads
    ref = data.load_table("8-5").set_index("bearing")
    hours = _life_h_column()
    rows = []
    for name, assume in (READINGS if readings is None else readings).items():
        bs = thesis_bearings(assume)
        for k in _SIDES:
            f = loads[k]
            rows.append({"reading": name, "bearing": k, "life (Mrev)": round(bs[k].life_mrev(f.radial_n, f.axial_n), 2),
                         hours: round(bs[k].life_hours(f.radial_n, f.axial_n, BEARING_BIT_RPM)),
                         "static safety factor": round(bs[k].static_safety_factor(f.radial_n, f.axial_n), 2),
                         "C (lbf)": round(n_to_lbf(bs[k].dynamic_capacity_n())),
                         "C0 (lbf)": round(n_to_lbf(bs[k].static_capacity_n()))})
    for k in _SIDES:
        rows.append({"reading": "thesis, Table 8-5", "bearing": k, "life (Mrev)": ref.loc[k, "life_mrev"],
                     hours: ref.loc[k, "life_hours_at_110_rpm"], "static safety factor": ref.loc[k, "static_safety_factor"]})
    out = pd.DataFrame(rows).set_index(["reading", "bearing"])
    return out.astype({hours: "Int64", "C (lbf)": "Int64", "C0 (lbf)": "Int64"})


def roller_diameter_table() -> pd.DataFrame:
    """Table 9-2's large-end roller diameters beside appendix A's D_max = 2 l_t tan(alpha_R / 2) + D_min and the
    mean diameter D_m (Table 7-3) the ratings use, inch, indexed by "bearing"."""
    t92 = data.load_table("9-2").set_index("bearing")
    bs = thesis_bearings()
    return pd.DataFrame({"Table 9-2 D_max (in)": t92["max_diameter_in"],
                         "bitlab D_max (in)": [round(m_to_inch(bs[k].d_max_roller_m), 4) for k in t92.index],
                         "bitlab D_m used in the ratings (in)": [round(m_to_inch(bs[k].d_mean_roller_m), 4)
                                                                 for k in t92.index]})


def static_safety_readings(loads: dict | None = None) -> pd.DataFrame:
    """ISO 76's static safety factors S0 = C0 / P0 (eq. 8-8, Table 7-2) for every roller diameter and contact
    angle reading, and whether both round to Table 8-5's one-decimal values.

    Parameters
    ----------
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.

    Returns
    -------
    pandas.DataFrame
        Indexed by ("roller diameter D", "contact angle"): "S0 back", "S0 front" (3 decimals) and
        "rounds to Table 8-5" (bool).
    """
    loads = thesis_loads() if loads is None else loads
    ref = data.load_table("8-5").set_index("bearing")["static_safety_factor"]
    rows = []
    for d in ("mean", "max", "min"):
        for a in ("cup", "cone", "mean"):
            bs = thesis_bearings(br.RatingAssumptions(roller_diameter=d, contact_angle=a))
            s0 = {k: bs[k].static_safety_factor(loads[k].radial_n, loads[k].axial_n) for k in _SIDES}
            rows.append({"roller diameter D": d, "contact angle": a, "S0 back": round(s0["back"], 3),
                         "S0 front": round(s0["front"], 3),
                         "rounds to Table 8-5": all(round(s0[k], 1) == ref[k] for k in s0)})
    return pd.DataFrame(rows).set_index(["roller diameter D", "contact angle"])


def static_safety_summary(s0_table: pd.DataFrame) -> str:
    """One sentence on :func:`static_safety_readings`: how many readings round to Table 8-5, which diameters
    and angles they use, and which diameter is excluded (with the front S0 of its cup reading).

    Parameters
    ----------
    s0_table : pandas.DataFrame
        The table of :func:`static_safety_readings`.
    """
    ref = data.load_table("8-5").set_index("bearing")["static_safety_factor"]
    ok = s0_table["rounds to Table 8-5"]
    diam_ok = sorted({d for (d, a), v in ok.items() if v})
    diam_out = sorted(d for d, any_ok in ok.groupby(level=0).any().items() if not any_ok)
    angle_ok = sorted({a for (d, a), v in ok.items() if v})
    s_out = s0_table.loc[(diam_out[0], "cup"), "S0 front"] if diam_out else float("nan")
    return (f"{int(ok.sum())} of {len(ok)} readings round to Table 8-5's {ref['back']} and {ref['front']}: "
            f"roller diameter {diam_ok} with contact angle {angle_ok}; only D = {diam_out} is excluded "
            f"(front S0 {s_out:.3f} rounds to {round(s_out, 1)}).")


def cos_alpha_summary(readings: pd.DataFrame) -> str:
    """Two lines: the lives (Mrev) of Table 8-2's formula, of the length term without cos(alpha) and of
    Table 8-5, and what leaving out cos(alpha) does to C ((cos alpha)^(-7/9)) and to the life
    ((cos alpha)^(-7/9 x 10/3), eq. 8-5).

    Parameters
    ----------
    readings : pandas.DataFrame
        As returned by :func:`readings_table` (with the ISO and the without-cos(alpha) readings).
    """
    ref = data.load_table("8-5").set_index("bearing")
    iso = readings.loc["ISO 281 / ISO 76 (bitlab default)"]
    nocos = readings.loc["(i l)^(7/9) without cos(alpha)"]
    alpha = np.deg2rad(thesis_bearings()["back"].contact_angle_deg)
    return (f"Table 8-2's formula (ISO 281): {iso.loc['back', 'life (Mrev)']:.1f} and "
            f"{iso.loc['front', 'life (Mrev)']:.2f} million revolutions; without cos(alpha): "
            f"{nocos.loc['back', 'life (Mrev)']:.1f} and {nocos.loc['front', 'life (Mrev)']:.2f}; "
            f"Table 8-5: {ref.loc['back', 'life_mrev']:g} and {ref.loc['front', 'life_mrev']:g}.\n"
            f"Leaving out cos({np.rad2deg(alpha):g} deg) raises C by {1 / np.cos(alpha) ** (7 / 9):.3f} and the life by "
            f"{100 * (np.cos(alpha) ** (-7 / 9 * bf.LIFE_EXPONENT_ROLLER) - 1):.0f} %.")


def _cone_rpm() -> float:
    return DEFAULT_CONE_TO_BIT_RATIO * BEARING_BIT_RPM


def hours_check_table() -> pd.DataFrame:
    """Table 8-5's hours against its revolutions at two cone revolutions per bit revolution (rev/min = 2 x 110).

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing": Table 8-5's "life (Mrev)" and "hours", the revolutions divided by the cone
        speed (h, 1 decimal) and the printed hours per million revolutions.
    """
    ref = data.load_table("8-5").set_index("bearing")
    return pd.DataFrame({"life (Mrev), Table 8-5": ref["life_mrev"], "hours, Table 8-5": ref["life_hours_at_110_rpm"],
                         f"Mrev / {_cone_rpm():g} rev/min (h)": (ref["life_mrev"] * 1e6 / (60 * _cone_rpm())).round(1),
                         "printed hours per Mrev": ref["life_hours_at_110_rpm"] / ref["life_mrev"]})


def hours_check_summary(hours_check: pd.DataFrame) -> str:
    """One sentence on :func:`hours_check_table`: the printed hours per Mrev, the cone speed they imply
    (1e6 / (60 x h per Mrev), rev/min) and the hours the printed revolutions give at the bitlab cone speed.

    Parameters
    ----------
    hours_check : pandas.DataFrame
        The table of :func:`hours_check_table`.
    """
    cone = _cone_rpm()
    per_mrev = hours_check["printed hours per Mrev"].unique()
    hours = hours_check[f"Mrev / {cone:g} rev/min (h)"].round().astype(int).tolist()
    return (f"The printed hours are {per_mrev.tolist()} h per million revolutions for both bearings, i.e. a cone at "
            f"1e6 / (60 x {per_mrev[0]:g}) = {1e6 / (60 * per_mrev[0]):.1f} rev/min, not {cone:g}; at {cone:g} rev/min "
            f"the printed revolutions give {hours} h.")


def requirement_table(loads: dict | None = None) -> pd.DataFrame:
    """Section 8.2's 200-hour requirement for both bearings under ISO 281 and under Table 8-5's evaluation.

    Parameters
    ----------
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.

    Returns
    -------
    pandas.DataFrame
        Indexed by ("rating", "bearing"): "L10 life (h)" at 110 rpm, "requirement (h)", "margin (%)" and
        "meets 200 h" (the requirement read from :data:`bitlab.defaults.REQUIRED_LIFE_H`).
    """
    loads = thesis_loads() if loads is None else loads
    rows = []
    for name, assume in (("ISO 281 (bitlab)", br.ISO), ("Table 8-5's evaluation (no cos alpha)", br.THESIS_READING)):
        bs = thesis_bearings(assume)
        for k in _SIDES:
            h = bs[k].life_hours(loads[k].radial_n, loads[k].axial_n, BEARING_BIT_RPM)
            rows.append({"rating": name, "bearing": k, "L10 life (h)": round(h), "requirement (h)": REQUIRED_LIFE_H,
                         "margin (%)": round(100 * (h / REQUIRED_LIFE_H - 1), 1),
                         f"meets {REQUIRED_LIFE_H:g} h": bool(h >= REQUIRED_LIFE_H)})
    return pd.DataFrame(rows).set_index(["rating", "bearing"]).astype({"L10 life (h)": "Int64",
                                                                       "requirement (h)": "Int64"})
