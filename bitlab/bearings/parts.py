"""The parts of chapter 9 as tables: the rollers' working contact stresses and Table 9-3's cages (notebook 09).

The seal tables are in :mod:`.seals`; the comparisons with Tables 9-2 and 8-5 in :mod:`bitlab.thesis.chapter9`.
"""
from __future__ import annotations

import pandas as pd

from ..data import load_table
from ..units import inch_to_m, n_to_lbf
from .design import thesis_bearings, thesis_loads
from .formulas import ISO76_STRESS_PA

__all__ = ["cage_table", "contact_stress_table"]


def contact_stress_table(bearings: dict | None = None, loads: dict | None = None) -> pd.DataFrame:
    """The most loaded roller (Stribeck, eq. 8-3) and its Hertz contact (eq. 8-2) on both raceways.

    Parameters
    ----------
    bearings : dict, optional
        {name: TaperedRollerBearing}, default Table 8-4's (:func:`bitlab.bearings.design.thesis_bearings`).
    loads : dict, optional
        {name: BearingLoads} (N), default :func:`bitlab.bearings.design.thesis_loads`.

    Returns
    -------
    pandas.DataFrame
        Indexed by "bearing": "Q_max (N)", "Q_max (lbf)", the contact half-width on the inner raceway (mm), the
        peak stresses on the inner and outer raceways (MPa; loads and stresses as nullable integers) and the
        inner stress as a fraction of ISO 76's 4000 MPa.
    """
    bearings = thesis_bearings() if bearings is None else bearings
    loads = thesis_loads() if loads is None else loads
    limit = f"fraction of {ISO76_STRESS_PA / 1e6:.0f} MPa"
    rows = []
    for k, b in bearings.items():
        q = b.max_roller_load_n(loads[k].radial_n)
        ci, co = b.contact_stress(q, "inner"), b.contact_stress(q, "outer")
        rows.append({"bearing": k, "Q_max (N)": round(q), "Q_max (lbf)": round(n_to_lbf(q)),
                     "contact half-width (mm)": round(ci.b_m * 1e3, 3),
                     "inner sigma_max (MPa)": round(ci.sigma_max_pa / 1e6),
                     "outer sigma_max (MPa)": round(co.sigma_max_pa / 1e6),
                     limit: round(ci.sigma_max_pa / ISO76_STRESS_PA, 2)})
    counts = ["Q_max (N)", "Q_max (lbf)", "inner sigma_max (MPa)", "outer sigma_max (MPa)"]
    return pd.DataFrame(rows).set_index("bearing").astype({c: "Int64" for c in counts})


def cage_table() -> pd.DataFrame:
    """Table 9-3 (the cages' fabrication methods) as transcribed, with the wall thickness also in mm
    (``"wall thickness (mm)"``, through :func:`bitlab.units.inch_to_m`)."""
    cages = load_table("9-3")
    cages["wall thickness (mm)"] = inch_to_m(cages["wall_thickness_in"]) * 1e3
    return cages
