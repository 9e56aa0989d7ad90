"""The checks of chapter 7's bearing formulas as tables (notebook 07).

Each function returns a DataFrame (or, for the printed lines, a string) built from :mod:`.rating`,
:mod:`.contact` and :mod:`.ansi`: Hertz line contact against its closed form (eqs. 8-1, 8-2), ISO 76's
static rating against its 4000 MPa definition (eqs. 8-3, 8-8), the ANSI and ISO forms of the dynamic
rating (eq. 8-6), the raceway factors gamma (eqs. 8-10, 8-11) and the load ratios of the thesis's
bearings against Table 7-1's e (eqs. 9-8..9-11).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..data import bearing_load_equations
from ..units import m_to_inch, n_to_lbf
from .ansi import ansi_dynamic_capacity_lbf, raceway_gamma
from .contact import STEEL_E_PA, STEEL_NU, hertz_line_contact
from .design import thesis_bearings
from .formulas import B_M_TAPERED, ISO76_STRESS_PA, life_ratio
from .rating import RatingAssumptions

__all__ = ["hertz_check_table", "load_ratio_summary", "raceway_gamma_table", "rating_forms_summary",
           "static_rating_check_table", "thesis_load_ratios"]


def hertz_check_table(loads_n=(1e3, 1e4, 4e4), length_m: float = 0.015, radius_m: float = 0.0075) -> pd.DataFrame:
    """Hertz line contact of a steel roller on a flat steel raceway against the closed form (eq. 8-2).

    Parameters
    ----------
    loads_n : sequence of float
        Roller loads Q, N.
    length_m : float
        Contact length l, m.
    radius_m : float
        Roller radius R, m (the raceway is flat, so R is the equivalent radius).

    Returns
    -------
    pandas.DataFrame
        Indexed by "Q (N)": the half-width "b (mm)", "sigma_max (MPa)" of
        :func:`~bitlab.bearings.contact.hertz_line_contact` and the closed form
        "sqrt(Q E*/(pi l R)) (MPa)" with 1/E* = 2 (1 - nu^2) / E.
    """
    e_star = 1 / (2 * (1 - STEEL_NU**2) / STEEL_E_PA)
    rows = []
    for q in loads_n:
        c = hertz_line_contact(q, length_m, radius_m)
        rows.append({"Q (N)": q, "b (mm)": round(c.b_m * 1e3, 4), "sigma_max (MPa)": round(c.sigma_max_pa / 1e6, 1),
                     "sqrt(Q E*/(pi l R)) (MPa)": round(np.sqrt(q * e_star / (np.pi * length_m * radius_m)) / 1e6, 1)})
    return pd.DataFrame(rows).set_index("Q (N)")


def static_rating_check_table(bearings: dict) -> pd.DataFrame:
    """ISO 76's static rating checked against its definition: 4000 MPa at the most loaded contact at P_0 = C_0.

    Parameters
    ----------
    bearings : dict
        {name: :class:`~bitlab.bearings.rating.TaperedRollerBearing`}.

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing": C_0 (eq. 8-8) in N and lbf, Stribeck's Q_max at a radial load C_0 (eq. 8-3, N),
        the Hertz peak stress on the inner and outer raceway (MPa) and ISO 76's 4000 MPa.
    """
    rows = []
    for name, b in bearings.items():
        c0 = b.static_capacity_n()
        q = b.max_roller_load_n(c0)
        rows.append({"bearing": name, "C0 (N)": round(c0), "C0 (lbf)": round(n_to_lbf(c0)),
                     "Q_max at P0 = C0 (N)": round(q),
                     "Hertz, inner race (MPa)": round(b.contact_stress(q, "inner").sigma_max_pa / 1e6),
                     "Hertz, outer race (MPa)": round(b.contact_stress(q, "outer").sigma_max_pa / 1e6),
                     "ISO 76 definition (MPa)": round(ISO76_STRESS_PA / 1e6)})
    return pd.DataFrame(rows).set_index("bearing")


def rating_forms_summary() -> str:
    """Three lines: the life ratio of eq. (8-5) at half the load, and Table 8-4's back bearing's dynamic
    rating in ISO 281's form (N, mm) and ANSI's (eq. 8-6, lbf, inch) with b_m = 1, then with ISO's b_m, in lbf.

    Returns
    -------
    str
        The lines, newline-separated, as notebook 07 prints them.
    """
    back_1 = thesis_bearings(RatingAssumptions(b_m=1.0))["back"]
    return "\n".join([
        f"life ratio for half the load: {life_ratio(1.0, 2.0):.3f}",
        f"back bearing, b_m = 1: ISO (N, mm) {n_to_lbf(back_1.dynamic_capacity_n()):.1f} lbf, "
        f"ANSI (lbf, inch) {ansi_dynamic_capacity_lbf(back_1):.1f} lbf",
        f"with ISO's b_m = {B_M_TAPERED:g} for tapered roller bearings: "
        f"{n_to_lbf(thesis_bearings()['back'].dynamic_capacity_n()):.1f} lbf"])


def thesis_load_ratios() -> pd.DataFrame:
    """F_a / F_r of the thesis's printed bearing loads (eqs. 9-8..9-11) against Table 7-1's e = 1.5 tan(alpha).

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing" (back, front): "F_a (lbf)", "F_r (lbf)" as printed, "F_a/F_r" (dimensionless),
        "e" at the bearing's contact angle (Table 8-4's cup angle) and "below e".
    """
    eqs = bearing_load_equations()["value_lbf"]
    bs = thesis_bearings()
    rows = []
    for name, radial, axial in (("back", "9-8", "9-9"), ("front", "9-10", "9-11")):
        e = 1.5 * np.tan(np.deg2rad(bs[name].contact_angle_deg))
        ratio = float(eqs[axial]) / float(eqs[radial])
        rows.append({"bearing": name, "F_a (lbf)": float(eqs[axial]), "F_r (lbf)": float(eqs[radial]),
                     "F_a/F_r": ratio, "e": float(e), "below e": bool(ratio <= e)})
    return pd.DataFrame(rows).set_index("bearing")


def load_ratio_summary() -> str:
    """One line: the load ratios of :func:`thesis_load_ratios` (rounded to 3 decimals) and what they imply for P.

    Returns
    -------
    str
        E.g. "F_a/F_r of the thesis's bearings: back 4950/8650 = 0.572 , front ... -> both below e, so P = F_r".
    """
    t = thesis_load_ratios()
    parts = [f"{k} {r['F_a (lbf)']:g}/{r['F_r (lbf)']:g} = {round(r['F_a/F_r'], 3)}" for k, r in t.iterrows()]
    verdict = "both below e, so P = F_r" if t["below e"].all() else "not both below e"
    return f"F_a/F_r of the thesis's bearings: {' , '.join(parts)} -> {verdict}"


def raceway_gamma_table(bearings: dict) -> pd.DataFrame:
    """gamma on the cone (eq. 8-10) and on the cup (eq. 8-11) with the mean roller and bearing diameters.

    Parameters
    ----------
    bearings : dict
        {name: :class:`~bitlab.bearings.rating.TaperedRollerBearing`}.

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing": "D_m (in)" (mean roller diameter, Table 7-3), "d_m (in)" (bearing mean diameter)
        and the two dimensionless gammas of :func:`~bitlab.bearings.ansi.raceway_gamma`.
    """
    rows = [{"bearing": name, "D_m (in)": round(m_to_inch(b.d_mean_roller_m), 4),
             "d_m (in)": round(m_to_inch(b.mean_diameter_m), 3),
             "gamma_i (cone, eq. 8-10)": round(raceway_gamma(b, "inner"), 4),
             "gamma_o (cup, eq. 8-11)": round(raceway_gamma(b, "outer"), 4)} for name, b in bearings.items()]
    return pd.DataFrame(rows).set_index("bearing")
