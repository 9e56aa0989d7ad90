"""The claims of chapters 8-9 (loads, Table 8-5, the 200-hour requirement, Table 9-2) as data.

Each is a :class:`~bitlab.thesis.verdicts.Claim`; bitlab's side reads ``evidence.bearings`` (Table 8-4's
bearings under ISO 281 and under the thesis's reading) and ``evidence.loads`` (eqs. 9-8..9-11), see
:class:`bitlab.thesis.claims.Evidence`.
"""
from __future__ import annotations

import numpy as np

from .. import data
from ..defaults import BEARING_BIT_RPM, REQUIRED_LIFE_H
from ..units import m_to_inch, n_to_lbf
from .verdicts import NOT, PARTLY, REPRODUCED, Claim, first_that_holds, within

__all__ = ["BEARING_CLAIMS"]

_SIDES = ("back", "front")
_LOAD_EQUATIONS = (("back", "radial_n", "9-8"), ("back", "axial_n", "9-9"), ("front", "radial_n", "9-10"),
                   ("front", "axial_n", "9-11"))


def _loads_published():
    eqs = data.bearing_load_equations()
    return {"lbf": np.array([float(eqs.loc[e, "value_lbf"]) for _, _, e in _LOAD_EQUATIONS])}


def _loads_bitlab(ev):
    th = _loads_published()["lbf"]
    b = np.array([n_to_lbf(getattr(ev.loads[k], q)) for k, q, _ in _LOAD_EQUATIONS])
    return {"b_lbf": b, "rel": float(np.max(np.abs(100 * (b / th - 1))))}


def _table85():
    t = data.load_table("8-5").set_index("bearing")
    return {"mrev": t["life_mrev"].to_numpy(float), "s0": t["static_safety_factor"].to_numpy(float),
            "hours": t["life_hours_at_110_rpm"].to_numpy(float), "required": REQUIRED_LIFE_H}


def _ratings_bitlab(ev):
    out = {}
    for reading in ("iso", "thesis"):
        bs = ev.bearings[reading]
        out[f"{reading}_mrev"] = np.array([bs[k].life_mrev(ev.loads[k].radial_n, ev.loads[k].axial_n) for k in _SIDES])
        out[f"{reading}_h"] = np.array([bs[k].life_hours(ev.loads[k].radial_n, ev.loads[k].axial_n, BEARING_BIT_RPM)
                                        for k in _SIDES])
    iso = ev.bearings["iso"]
    out["b_s0"] = np.array([iso[k].static_safety_factor(ev.loads[k].radial_n, ev.loads[k].axial_n) for k in _SIDES])
    th = _table85()
    out["iso_rel"] = 100 * (out["iso_mrev"] / th["mrev"] - 1)
    out["thesis_rel"] = 100 * (out["thesis_mrev"] / th["mrev"] - 1)
    out["short"] = 100 * (1 - out["iso_h"][1] / th["required"])
    return out


def _rollers_published():
    t = data.load_table("9-2").set_index("bearing")
    return {"dmax": np.array([float(t.loc[k, "max_diameter_in"]) for k in _SIDES])}


def _rollers_bitlab(ev):
    b = np.array([m_to_inch(ev.bearings["iso"][k].d_max_roller_m) for k in _SIDES])
    return {"b_dmax": b, "d_dmax": float(np.max(np.abs(b - _rollers_published()["dmax"])))}


BEARING_CLAIMS = (
    Claim("Eqs. 9-1 ... 9-11: bearing loads", _loads_published, _loads_bitlab, 0.5, "%",
          "reproduced if every load is within the tolerance of the printed value, else partly",
          lambda th, bl, tol: first_that_holds(within(bl["rel"], tol), True),
          ("{lbf[0]:.0f} / {lbf[1]:.0f} lbf back, {lbf[2]:.0f} / {lbf[3]:.0f} lbf front",
           "{b_lbf[0]:.0f} / {b_lbf[1]:.0f} lbf back, {b_lbf[2]:.0f} / {b_lbf[3]:.0f} lbf front"),
          {REPRODUCED: "within {rel:.2f} %; the torque split needs a cone geometry the thesis does not print; bitlab "
                       "documents one that fits",
           PARTLY: "a load differs by {rel:.1f} % from the printed value"}),
    Claim("Table 8-5: lives 35 and 3 million revolutions", _table85, _ratings_bitlab, 5.0, "%",
          "reproduced if ISO 281 gives both lives within the tolerance; partly if only the thesis's reading of the "
          "rating (no cos(alpha) in the length term) does",
          lambda th, bl, tol: first_that_holds(within(bl["iso_rel"], tol), within(bl["thesis_rel"], tol)),
          ("{mrev[0]:.0f}, {mrev[1]:.0f}", "ISO 281: {iso_mrev[0]:.1f}, {iso_mrev[1]:.2f}; without cos(alpha) in the "
                                           "length term: {thesis_mrev[0]:.1f}, {thesis_mrev[1]:.2f}"),
          {REPRODUCED: "ISO 281 as printed",
           PARTLY: "reproduced only if the rating omits ISO 281's cos(alpha) in (i l cos alpha)^(7/9) (ISO 281 is "
                   "{iso_rel[0]:.0f} % and {iso_rel[1]:.0f} % off)",
           NOT: "neither ISO 281 nor the thesis's reading gives the printed lives"}),
    Claim("Table 8-5: static safety factors 2.8 and 1.2", _table85, _ratings_bitlab, 0.05, "",
          "reproduced if ISO 76 gives both within half the printed digit, else not",
          lambda th, bl, tol: first_that_holds(within(bl["b_s0"] - th["s0"], tol)),
          ("{s0[0]:.1f}, {s0[1]:.1f}", "{b_s0[0]:.2f}, {b_s0[1]:.2f}"),
          {REPRODUCED: "ISO 76 as printed",
           NOT: "ISO 76 gives {b_s0[0]:.2f} and {b_s0[1]:.2f}"}),
    Claim("Section 8.2: the bearings last the required 200 hours", _table85, _ratings_bitlab, 0.0, "h",
          "reproduced if both bearings reach the requirement under ISO 281 (at 110 rpm), else not",
          lambda th, bl, tol: first_that_holds(bool(np.all(bl["iso_h"] >= th["required"] - tol))),
          ("{hours[1]:.0f} h front", "{iso_h[1]:.0f} h front (ISO 281)"),
          {REPRODUCED: "both bearings reach {required:.0f} h under ISO 281",
           NOT: "the front bearing falls {short:.0f} % short under the standard (only the thesis's reading gives "
                "{thesis_h[1]:.0f} h); a searched design in the same envelope meets it (notebook 08)"}),
    Claim("Table 9-2: roller diameters 0.62 and 0.44 inch", _rollers_published, _rollers_bitlab, 0.005, "in",
          "reproduced if appendix A's geometry gives both within half the printed digit, else partly",
          lambda th, bl, tol: first_that_holds(within(bl["d_dmax"], tol), True),
          ("{dmax[0]:.2f}, {dmax[1]:.2f}", "{b_dmax[0]:.2f}, {b_dmax[1]:.2f}"),
          {REPRODUCED: "appendix A", PARTLY: "appendix A gives {b_dmax[0]:.3f}, {b_dmax[1]:.3f} in"}),
)
