"""bitlab's defaults and the thesis's operating point, in one place (floor 0).

Thesis numbers are read from ``data/thesis/`` (``operating_point.csv`` and Table 8-1) through
:mod:`bitlab.data`; the rest are bitlab's own decisions, each documented where it is made.

* :data:`MOTIONS`: the three motions of the drillstring model (sections 4.4, 6.2).
* :data:`DEFAULT_CONE_TO_BIT_RATIO`: cone revolutions per bit revolution, 2 (README "Cone speed";
  notebook 05): it reproduces chapter 11's 100 Hz and Table 8-5's 2625 h.
* :data:`DEFAULT_MIN_GAP_DEG`: the 9-degree minimum gap between inserts (section 5.4).
* :data:`DEFAULT_DAMPING_RATIO`: 1 % modal damping (section 5.5).
* :data:`REQUIRED_LIFE_H`: the 200-hour bearing requirement (section 8.2).
* :data:`BEARING_BIT_RPM`: the 110 rpm of Table 8-5's hours.
* :data:`LIFE_EXPONENT_ROLLER`: the exponent 10/3 of the roller-bearing life relation (Table 8-2, eq. 8-5).
* :func:`operating_loads`: the maximum weight on bit and torque of Table 8-1, SI.
"""
from __future__ import annotations

from dataclasses import dataclass

from . import data
from .units import ftlbf_to_nm, inch_to_m, lbf_to_n

__all__ = ["BEARING_BIT_RPM", "DEFAULT_CONE_TO_BIT_RATIO", "DEFAULT_DAMPING_RATIO", "DEFAULT_MIN_GAP_DEG",
           "LIFE_EXPONENT_ROLLER", "MOTIONS", "OperatingLoads", "REQUIRED_LIFE_H", "operating_loads"]

#: The drillstring motions of the FE model.
MOTIONS = ("lateral", "axial", "torsional")
#: Cone revolutions per bit revolution (bitlab's reading of eq. 4-1; README, notebook 05).
DEFAULT_CONE_TO_BIT_RATIO = 2.0

_STATED = data.operating_point()
#: Minimum cyclic gap between neighbouring inserts, degrees (section 5.4).
DEFAULT_MIN_GAP_DEG = _STATED["min_gap_deg"]
#: Modal damping ratio of every mode (section 5.5).
DEFAULT_DAMPING_RATIO = _STATED["damping_ratio"]
#: Required L10 life of each cone bearing, hours (section 8.2).
REQUIRED_LIFE_H = _STATED["required_life_h"]
#: Bit speed of Table 8-5's hours, rpm.
BEARING_BIT_RPM = _STATED["bearing_bit_rpm"]
#: Exponent of the life relation L = (C / Q)^(10/3) of roller bearings (Table 8-2, eq. 8-5; ISO 281).
LIFE_EXPONENT_ROLLER = _STATED["life_exponent_roller"]


@dataclass(frozen=True)
class OperatingLoads:
    """The loads of the bearing design point (Table 8-1's maxima), SI.

    Attributes
    ----------
    wob_n : float
        Total weight on bit, N.
    torque_nm : float
        Rotary torque, N m.
    bit_diameter_m : float
        Bit diameter, m.
    """

    wob_n: float
    torque_nm: float
    bit_diameter_m: float


def operating_loads(bound: str = "high") -> OperatingLoads:
    """Table 8-1's weight on bit and torque (``bound`` "high": the maxima used in section 8.3), SI.

    Parameters
    ----------
    bound : {"high", "low"}, default "high"
        Which end of Table 8-1's ranges: the maxima (section 8.3) or the minima.
    """
    return OperatingLoads(lbf_to_n(data.bit_specification("total_wob_per_bit", bound)),
                          ftlbf_to_nm(data.bit_specification("rotary_torque", bound)),
                          inch_to_m(data.bit_specification("bit_diameter", bound)))
