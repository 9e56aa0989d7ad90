"""Chapter 9 against the thesis: Table 9-2's rollers from appendix A and the roller-count inconsistency
between Tables 8-4 and 9-2, checked with Table 8-5's static safety factors (notebook 09).

Thesis numbers are read from ``data/thesis/`` (Tables 8-4, 8-5, 9-2) and the bit speed from
:mod:`bitlab.defaults`.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import data
from ..bearings.design import thesis_bearings, thesis_loads
from ..bearings.rating import TaperedRollerBearing
from ..defaults import BEARING_BIT_RPM
from ..units import m_to_inch

__all__ = ["roller_count_table", "roller_table"]

_SIDES = ("back", "front")


def roller_table() -> pd.DataFrame:
    """Table 9-2's rollers beside appendix A's geometry of Table 8-4's bearings.

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing": D_max as printed and as appendix A's 2 l_t tan(alpha_R / 2) + D_min (in), the
        roller angle alpha_R = alpha_o - alpha_i (deg) both ways, the length (in), R_max and R_min (in),
        2 pi R_max / D_max, the rollers that fit (its floor), Table 8-4's and Table 9-2's roller counts.
    """
    t92 = data.load_table("9-2").set_index("bearing")
    bs = thesis_bearings()
    rows = []
    for k in _SIDES:
        b = bs[k]
        rows.append({"bearing": k, "D_max thesis (in)": t92.loc[k, "max_diameter_in"],
                     "D_max bitlab (in)": round(m_to_inch(b.d_max_roller_m), 4),
                     "roller angle thesis (deg)": t92.loc[k, "roller_angle_deg"],
                     "roller angle bitlab (deg)": b.roller_angle_deg, "length (in)": t92.loc[k, "length_in"],
                     "R_max (in)": round(m_to_inch(b.r_max_m), 4), "R_min (in)": round(m_to_inch(b.r_min_m), 4),
                     "2 pi R_max / D_max": round(2 * np.pi * b.r_max_m / b.d_max_roller_m, 3),
                     "rollers that fit": b.max_rollers, "Table 8-4 rollers": b.rollers,
                     "Table 9-2 rollers per arm": int(t92.loc[k, "rollers_per_arm"])})
    return pd.DataFrame(rows).set_index("bearing")


def roller_count_table(loads: dict | None = None) -> pd.DataFrame:
    """Static safety factors (ISO 76, eq. 8-8) with Table 8-4's and Table 9-2's roller counts against Table 8-5.

    Parameters
    ----------
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing": S0 with each count (2 decimals), Table 8-5's S0, and the ISO 281 L10 life
        (whole hours at :data:`bitlab.defaults.BEARING_BIT_RPM`, nullable integer) with Table 9-2's count.
    """
    loads = thesis_loads() if loads is None else loads
    per_arm = data.load_table("9-2").set_index("bearing")["rollers_per_arm"]
    s0_printed = data.load_table("8-5").set_index("bearing")["static_safety_factor"]
    bs = thesis_bearings()
    rows = []
    for k in _SIDES:
        b, f = bs[k], loads[k]
        alt = TaperedRollerBearing(b.mean_diameter_m, b.cone_angle_deg, b.cup_angle_deg, b.roller_length_m,
                                   b.roller_min_diameter_m, int(per_arm[k]))
        rows.append({"bearing": k, "S0 with Table 8-4 count": round(b.static_safety_factor(f.radial_n, f.axial_n), 2),
                     "S0 with Table 9-2 count": round(alt.static_safety_factor(f.radial_n, f.axial_n), 2),
                     "Table 8-5 S0": s0_printed[k],
                     "life (h) with Table 9-2 count": round(alt.life_hours(f.radial_n, f.axial_n, BEARING_BIT_RPM))})
    return pd.DataFrame(rows).set_index("bearing").astype({"life (h) with Table 9-2 count": "Int64"})
