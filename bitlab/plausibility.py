"""What the inputs of any drill bit look like: plausible ranges, and the unit slip a value outside them suggests.

A value outside these ranges is refused with a ``ValueError`` that names the argument, the range, where
the range comes from and, if the value would fit in another unit, that unit (a diameter in millimetres
given as metres, E in GPa given as Pa, an angle in radians given as degrees). The ranges are wide on
purpose: they catch slips of a factor of 25 or more, not unusual designs.
"""
from __future__ import annotations

import warnings

from .checks import check_plausible, check_real, scalar

__all__ = ["MAX_RPM", "SEGMENT_LENGTH_RANGE_M", "MAX_AXIAL_STRESS_PA", "MUD_DENSITY_MAX_KGM3", "MUD_DENSITY_WARN_BELOW_KGM3",
           "POISSON_RANGE", "check_segment_length_m", "check_axial_force_n", "check_mud_density_kgm3",
           "check_poisson_ratio", "check_moduli_consistent", "warn_if_radians", "MAX_CONE_TO_BIT_RATIO", "BIT_BEARING_LENGTH_RANGE_M", "BEARING_ANGLE_RANGE_DEG",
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

#: Segment lengths (m): a short sub or one element of a fine mesh (a few cm) to the longest wells drilled
#: (about 15 km measured depth), with margin; a length in millimetres is refused with that slip named.
SEGMENT_LENGTH_RANGE_M = (1e-3, 2e4)
#: Largest plausible axial stress |P| / A of a drillstring tube (Pa): the strongest drill-pipe grades
#: (API 5DP Z140: 965 MPa minimum yield) and collar steels (4145H: about 760 MPa) yield below 1 GPa; a
#: force that stresses the tube to more than twice that is a slip (1e12 N on a drill collar is 1e5 x yield).
MAX_AXIAL_STRESS_PA = 2e9
#: Heaviest drilling fluids (kg/m^3): barite and hematite muds reach about 2600 kg/m^3 (22 ppg); refused above.
MUD_DENSITY_MAX_KGM3 = 3500.0
#: Below this (but above 0) a mud density is most likely a specific gravity or g/cm^3 (1.2), or ppg (10):
#: warned (air and foam, a few to a few hundred kg/m^3, give negligible added mass either way).
MUD_DENSITY_WARN_BELOW_KGM3 = 50.0
#: Poisson's ratio of an isotropic elastic material: (-1, 0.5] (stable strain energy; 0.5 incompressible).
POISSON_RANGE = (-1.0, 0.5)

def _fmt(value) -> str:
    """``repr`` of the value as given (a NumPy scalar or 0-d array as its Python scalar)."""
    v = scalar(value)
    return repr(v.item() if hasattr(v, "item") else v)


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


def check_segment_length_m(name: str, value) -> float:
    """A drillstring segment length (m) in :data:`SEGMENT_LENGTH_RANGE_M` (a length in millimetres named as the slip).

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The length, m.
    """
    return check_plausible(name, value, *SEGMENT_LENGTH_RANGE_M, "m",
                           "drillstring segments, a short sub to the longest wells drilled, about 15 km",
                           (("millimetres", 1e-3),))


def check_axial_force_n(name: str, value, area_m2: float) -> float:
    """An axial force (N) whose stress on a tube of ``area_m2`` is at most :data:`MAX_AXIAL_STRESS_PA`.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The force, N (tension positive).
    area_m2 : float
        The tube's cross-section area, m^2.
    """
    p = check_real(name, value)
    limit = MAX_AXIAL_STRESS_PA * area_m2
    if abs(p) > limit:
        kind = "tension" if p > 0 else "compression"
        raise ValueError(f"{name} = {_fmt(value)} N ({kind}) stresses the tube (area {area_m2:.4g} m^2) to "
                         f"{abs(p) / area_m2:.3g} Pa, {abs(p) / limit * 2:.3g} x the yield of the strongest drillstring "
                         f"steels (about 1 GPa); outside the plausible range [{-limit:.4g}, {limit:.4g}] N "
                         f"(|P| / A <= {MAX_AXIAL_STRESS_PA:g} Pa); is it in N, tension positive?")
    return p


def check_mud_density_kgm3(name: str, value) -> float:
    """A drilling-fluid density (kg/m^3): 0 (no fluid), else at most :data:`MUD_DENSITY_MAX_KGM3` (refused
    above, with the likely slip); a warning below :data:`MUD_DENSITY_WARN_BELOW_KGM3` (a specific gravity or ppg).

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The density, kg/m^3.
    """
    v = check_real(name, value, lo=0.0)
    if v > MUD_DENSITY_MAX_KGM3:
        check_plausible(name, v, 0.0, MUD_DENSITY_MAX_KGM3, "kg/m^3", "drilling fluids, air to 22 ppg hematite muds "
                        "of about 2600 kg/m^3", (("g/m^3", 1e-3),))
    if 0.0 < v < MUD_DENSITY_WARN_BELOW_KGM3:
        hints = [f"{v:g} {label} = {v * f:.4g} kg/m^3" for label, f in
                 (("specific gravity or g/cm^3", 1000.0), ("ppg (lb/gal)", 119.8264273167)) if v * f <= MUD_DENSITY_MAX_KGM3]
        warnings.warn(f"{name} = {_fmt(value)} kg/m^3 is below {MUD_DENSITY_WARN_BELOW_KGM3:g} kg/m^3 (water: 1000, "
                      f"muds to about 2600): a unit slip? did you mean {' or '.join(hints)}? (air or foam: ignore this)",
                      UserWarning, stacklevel=3)
    return v


def check_poisson_ratio(name: str, value) -> float:
    """A Poisson's ratio in (-1, 0.5] (:data:`POISSON_RANGE`): an isotropic material's strain energy is positive
    only for -1 < nu <= 0.5 (0.5: incompressible); at nu = +-1 the contact modulus E / (1 - nu^2) is infinite.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The ratio (dimensionless).
    """
    lo, hi = POISSON_RANGE
    try:
        return check_real(name, value, lo=lo, hi=hi, lo_open=True)
    except ValueError as err:
        raise type(err)(f"{err} (Poisson's ratio: an isotropic material's strain energy is positive only there; "
                        "steel 0.3, carbide 0.22)") from None


def check_moduli_consistent(youngs_modulus_pa: float, shear_modulus_pa: float) -> float:
    """The Poisson's ratio E / (2 G) - 1 the two moduli of an isotropic material imply, refused outside (-1, 0.5].

    Parameters
    ----------
    youngs_modulus_pa, shear_modulus_pa : float
        Young's and shear moduli, Pa (each already in its plausible range).
    """
    e, g = float(youngs_modulus_pa), float(shear_modulus_pa)
    nu = e / (2.0 * g) - 1.0
    lo, hi = POISSON_RANGE
    if not lo < nu <= hi:
        raise ValueError(f"youngs_modulus_pa = {e:g} Pa and shear_modulus_pa = {g:g} Pa imply a Poisson's ratio "
                         f"youngs_modulus_pa / (2 shear_modulus_pa) - 1 = {nu:.4g}, outside the allowed range "
                         f"({lo:g}, {hi:g}] of an isotropic material; allowed: shear_modulus_pa >= youngs_modulus_pa / 3 = "
                         f"{e / (2 * (1 + hi)):.4g} Pa for this Young's modulus (steel: E = 207e9 Pa, G = 79.3e9 Pa, "
                         f"nu = 0.305)")
    return nu


def warn_if_radians(name: str, angles_deg) -> bool:
    """Warn (``UserWarning``) if a row of two or more angles in degrees all lie below 2 pi: likely radians.

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    angles_deg : numpy.ndarray
        The angles, degrees (already checked finite, in [0, 360)).

    Returns
    -------
    bool
        True if it warned.
    """
    if angles_deg.size < 2 or angles_deg.max() >= 2.0 * 3.141592653589793:
        return False
    warnings.warn(f"{name}: every angle is below 2 pi = 6.283 (the largest is {float(angles_deg.max()):.4g}): "
                  f"angles_deg are in degrees, in [0, 360), and these look like radians (the row spans only "
                  f"{float(angles_deg.max() - angles_deg.min()):.4g} of 360 degrees); did you mean "
                  f"numpy.degrees({name})?", UserWarning, stacklevel=4)
    return True
