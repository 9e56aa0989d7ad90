"""Tables of the constrained bearing design search (section 8.5, beyond the thesis; notebook 08).

:func:`cage_webs` names the cage webs the search is run with (Table 9-3), :func:`design_table` sets the
searched designs beside Table 8-4's, :func:`search_summary` and :func:`seed_spread_table` report the lives and
their spread over seeds. Lives are ISO 281 L10 hours at :data:`bitlab.defaults.BEARING_BIT_RPM`.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..defaults import BEARING_BIT_RPM
from ..units import m_to_inch
from .cages import cage_wall_thickness_m, roller_clearance_m
from .design import thesis_bearings, thesis_loads

__all__ = ["cage_webs", "describe_bearing", "design_table", "search_summary", "seed_spread_summary",
           "seed_spread_table", "thesis_front_life_h", "thesis_min_safety_factor"]


def cage_webs() -> dict:
    """The cage webs of notebook 08's searches, m: Table 9-3's moulded and stamped cages' walls, and none.

    Returns
    -------
    dict
        {"moulded cage (Table 9-3)": m, "stamped steel cage (Table 9-3)": m, "no cage (rollers touching)": 0.0}.
    """
    return {"moulded cage (Table 9-3)": cage_wall_thickness_m("Molding"),
            "stamped steel cage (Table 9-3)": cage_wall_thickness_m("Metal stamping"),
            "no cage (rollers touching)": 0.0}


def describe_bearing(b) -> dict:
    """A bearing's design parameters (Table 8-4's, inch and degrees) and appendix A's geometry.

    Parameters
    ----------
    b : TaperedRollerBearing
        The bearing.

    Returns
    -------
    dict
        The values d_m, cone and cup angles, l_t, D_min, D_max (appendix A), Z, appendix A's largest Z and
        2 pi R_max / D_max, the clearance between neighbouring rollers and the envelope radius d'_max (in).
    """
    return {"d_m (in)": round(m_to_inch(b.mean_diameter_m), 3), "cone (deg)": round(b.cone_angle_deg, 2),
            "cup (deg)": round(b.cup_angle_deg, 2), "l_t (in)": round(m_to_inch(b.roller_length_m), 3),
            "D_min (in)": round(m_to_inch(b.roller_min_diameter_m), 3),
            "D_max (in)": round(m_to_inch(b.d_max_roller_m), 3), "Z": b.rollers, "appendix A max Z": b.max_rollers,
            "2 pi R_max / D_max": round(2 * np.pi * b.r_max_m / b.d_max_roller_m, 2),
            "clearance between rollers (in)": round(m_to_inch(roller_clearance_m(b)), 3),
            "d'_max (in)": round(m_to_inch(b.envelope_radius_max_m), 3)}


def design_table(searches: dict, loads: dict | None = None) -> pd.DataFrame:
    """Table 8-4's design and each searched design, bearing by bearing, with life and static safety factor.

    Parameters
    ----------
    searches : dict
        {cage name: :class:`~bitlab.bearings.design.DesignResult`}, e.g. one search per :func:`cage_webs` entry.
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.

    Returns
    -------
    pandas.DataFrame
        Indexed by ("design", "bearing"): the columns of :func:`describe_bearing`, "life (h)" (ISO 281 L10
        at 110 rpm, whole hours) and "S0" (ISO 76, 2 decimals).
    """
    loads = thesis_loads() if loads is None else loads
    ref = thesis_bearings()
    designs = [("thesis (Table 8-4)", ref["front"], ref["back"])]
    designs += [(f"search, S0 >= {r.min_safety:g}, {name}, web {m_to_inch(r.cage_web_m):.4g} in", r.front, r.back)
                for name, r in searches.items()]
    rows = []
    for label, front, back in designs:
        for k, b in (("front", front), ("back", back)):
            row = describe_bearing(b)
            row.update({"design": label, "bearing": k,
                        "life (h)": round(b.life_hours(loads[k].radial_n, loads[k].axial_n, BEARING_BIT_RPM)),
                        "S0": round(b.static_safety_factor(loads[k].radial_n, loads[k].axial_n), 2)})
            rows.append(row)
    return pd.DataFrame(rows).set_index(["design", "bearing"])


def thesis_front_life_h(loads: dict | None = None) -> float:
    """ISO 281 L10 life (h at 110 rpm) of Table 8-4's front bearing under ``loads`` (N; default the thesis's).

    Parameters
    ----------
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.
    """
    lf = (thesis_loads() if loads is None else loads)["front"]
    return thesis_bearings()["front"].life_hours(lf.radial_n, lf.axial_n, BEARING_BIT_RPM)


def thesis_min_safety_factor(loads: dict | None = None) -> float:
    """The smaller ISO 76 static safety factor S0 = C0 / P0 of Table 8-4's two bearings under ``loads``.

    Parameters
    ----------
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.
    """
    loads = thesis_loads() if loads is None else loads
    bs = thesis_bearings()
    return min(bs[k].static_safety_factor(loads[k].radial_n, loads[k].axial_n) for k in ("front", "back"))


def search_summary(searches: dict, loads: dict | None = None) -> str:
    """One line per search: roller counts and lives, the front life also as a multiple of the thesis's.

    Parameters
    ----------
    searches : dict
        {name: DesignResult}.
    loads : dict, optional
        Bearing loads (N), default :func:`bitlab.bearings.design.thesis_loads`.
    """
    f_thesis = thesis_front_life_h(loads)
    return "\n".join(f"{name:32s}: front {r.front.rollers:2d} rollers, {r.front_life_h:6.0f} h "
                     f"({r.front_life_h / f_thesis:4.1f} x the thesis's {f_thesis:.0f} h); "
                     f"back {r.back.rollers:2d} rollers, {r.back_life_h:5.0f} h" for name, r in searches.items())


def seed_spread_table(runs) -> pd.DataFrame:
    """Lives (whole hours), roller counts and static safety factors of seeded design searches.

    Parameters
    ----------
    runs : sequence of DesignResult
        One per seed.

    Returns
    -------
    pandas.DataFrame
        Indexed by "seed": "front life (h)", "back life (h)", "front Z", "back Z", "front S0", "back S0".
    """
    return pd.DataFrame([{"seed": r.seed, "front life (h)": round(r.front_life_h), "back life (h)": round(r.back_life_h),
                          "front Z": r.front.rollers, "back Z": r.back.rollers, "front S0": round(r.front_s0, 2),
                          "back S0": round(r.back_s0, 2)} for r in runs]).set_index("seed")


def seed_spread_summary(spread: pd.DataFrame) -> str:
    """One sentence: the range of the front and back lives in :func:`seed_spread_table` and the front spread,
    100 (max - min) / max, in % of the best.

    Parameters
    ----------
    spread : pandas.DataFrame
        The table of :func:`seed_spread_table`: front and back lives (h) per seed of the design search.
    """
    fl, bl = spread["front life (h)"], spread["back life (h)"]
    return (f"front life over {len(spread)} seeds: {fl.min()}-{fl.max()} h "
            f"(spread {100 * (fl.max() - fl.min()) / fl.max():.1f} % of the best); back life {bl.min()}-{bl.max()} h")
