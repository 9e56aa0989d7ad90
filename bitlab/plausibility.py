"""What the inputs of any drill bit look like: plausible ranges, and the unit slip a value outside them suggests.

A value outside these ranges is refused with a ``ValueError`` that names the argument, the range, where
the range comes from and, if the value would fit in another unit, that unit (a diameter in millimetres
given as metres, E in GPa given as Pa, an angle in radians given as degrees). The ranges are wide on
purpose: they catch slips of a factor of 25 or more, not unusual designs.
"""
from __future__ import annotations

from .checks import check_plausible

__all__ = ["MAX_RPM", "MAX_CONE_TO_BIT_RATIO", "BIT_BEARING_LENGTH_RANGE_M", "BEARING_ANGLE_RANGE_DEG",
           "CONTACT_MODULUS_RANGE_PA", "YOUNGS_MODULUS_RANGE_PA", "SHEAR_MODULUS_RANGE_PA", "DENSITY_RANGE_KGM3",
           "OUTER_DIAMETER_RANGE_M", "check_bearing_length_m", "check_bearing_angle_deg", "check_modulus_pa",
           "check_tube_material", "check_tube_diameter_m"]

#: Largest accepted speed (rev/min). Roller-cone bits turn at 40-250 rpm on a rotary table or top drive
#: (the thesis: 60-150 rpm; blasthole bits 60-120 rpm) and at most a few hundred rpm on a downhole motor,
#: where their bearings and seals set the limit; 1000 rpm is well above any of them and also bounds the
#: rig's cone speed (220 rpm in notebook 10). Far above it the cone period falls below the impact duration
#: that the unit-impulse model of section 4.5 neglects, and from about 1e16 rpm the period underflows the
#: closed form of :mod:`bitlab.vibration.energy` (NaN).
MAX_RPM = 1000.0
#: Largest accepted cone-to-bit speed ratio D/d: a cone's gauge row is more than a tenth of the bit's
#: diameter in every roller-cone bit (typically D/d = 1.3-3).
MAX_CONE_TO_BIT_RATIO = 10.0
#: Bearing lengths in a drill bit (m): no bearing of a roller-cone bit is larger than the largest bit
#: (IADC sizes run from 3 7/8 to 26 in = 0.66 m), and no load-carrying roller is below 0.5 mm.
BIT_BEARING_LENGTH_RANGE_M = (0.5e-3, 0.66)
#: Cone and cup half-angles (degrees): tapered roller bearings have contact angles of about 10-30 degrees
#: (ISO 355 angle series 2-7), steep-angle designs up to about 60; below 2 degrees is most likely radians.
BEARING_ANGLE_RANGE_DEG = (2.0, 60.0)
#: Young's moduli of contact and tubular materials (Pa): composites and glass-fibre cages (~20-50 GPa) to
#: tungsten carbide (~650 GPa), with margin.
CONTACT_MODULUS_RANGE_PA = (1e9, 1e12)
YOUNGS_MODULUS_RANGE_PA = CONTACT_MODULUS_RANGE_PA
#: Shear moduli (Pa): the Young's moduli over 2 (1 + nu), nu 0.2-0.35.
SHEAR_MODULUS_RANGE_PA = (0.4e9, 4.2e11)
#: Densities (kg/m^3): composites (~1500) to tungsten carbide (~15,600), with margin.
DENSITY_RANGE_KGM3 = (500.0, 20000.0)
#: Tube outer diameters (m): from 1 in coiled tubing to 20 in casing drilled with (0.51 m), with margin;
#: drill pipe is 2 3/8-6 5/8 in, drill collars 3 1/8-11 in.
OUTER_DIAMETER_RANGE_M = (0.01, 1.0)

_LENGTH_SLIPS = (("millimetres", 1e-3), ("inches", 0.0254))
_PA_SLIPS = (("GPa", 1e9), ("MPa", 1e6), ("psi", 6894.757293168361))
_MATERIALS = "drillstring materials, composites to tungsten carbide"


def check_bearing_length_m(name: str, value) -> float:
    """A bearing length or diameter (m) in :data:`BIT_BEARING_LENGTH_RANGE_M`.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The length, m.
    """
    return check_plausible(name, value, *BIT_BEARING_LENGTH_RANGE_M, "m",
                           "bearings of roller-cone bits, 3 7/8 to 26 in", _LENGTH_SLIPS)


def check_bearing_angle_deg(name: str, value) -> float:
    """A cone or cup half-angle (degrees) in :data:`BEARING_ANGLE_RANGE_DEG`.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The half-angle, degrees.
    """
    return check_plausible(name, value, *BEARING_ANGLE_RANGE_DEG, "degrees", "tapered roller bearings: ISO 355 "
                           "contact angles about 10-30 degrees, steep designs to 60", (("radians", 57.29577951308232),))


def check_modulus_pa(name: str, value) -> float:
    """A Young's modulus (Pa) in :data:`CONTACT_MODULUS_RANGE_PA`.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The modulus, Pa.
    """
    return check_plausible(name, value, *CONTACT_MODULUS_RANGE_PA, "Pa", "contact materials, glass-fibre cages to "
                           "tungsten carbide", _PA_SLIPS)


def check_tube_material(youngs_modulus_pa, shear_modulus_pa, density_kgm3) -> None:
    """The three constants of a drillstring material, each in its plausible range.

    Parameters
    ----------
    youngs_modulus_pa : float
        Young's modulus, Pa.
    shear_modulus_pa : float
        Shear modulus, Pa.
    density_kgm3 : float
        Density, kg/m^3.
    """
    check_plausible("youngs_modulus_pa", youngs_modulus_pa, *YOUNGS_MODULUS_RANGE_PA, "Pa", _MATERIALS, _PA_SLIPS)
    check_plausible("shear_modulus_pa", shear_modulus_pa, *SHEAR_MODULUS_RANGE_PA, "Pa", _MATERIALS, _PA_SLIPS)
    check_plausible("density_kgm3", density_kgm3, *DENSITY_RANGE_KGM3, "kg/m^3", _MATERIALS, (("g/cm^3", 1000.0),))


def check_tube_diameter_m(name: str, value) -> float:
    """A tube's outer diameter (m) in :data:`OUTER_DIAMETER_RANGE_M`.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The outer diameter, m.
    """
    return check_plausible(name, value, *OUTER_DIAMETER_RANGE_M, "m",
                           "drillstring tubulars, 1 in coiled tubing to 20 in casing", _LENGTH_SLIPS)
