"""Hertz line contact of a roller on a raceway (thesis eqs. 8-1, 8-2; Harris 2001).

:func:`hertz_line_contact` gives the contact half-width and the peak pressure of two cylinders pressed
together along a line; :meth:`bitlab.bearings.rating.TaperedRollerBearing.contact_stress` applies it to the
most loaded roller. The names are re-exported by :mod:`bitlab.bearings.rating`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_nonnegative, check_positive
from ..data import estimates
from ..plausibility import check_modulus_pa, check_poisson_ratio

__all__ = ["LineContact", "STEEL_E_PA", "STEEL_NU", "hertz_line_contact"]

_STEEL = estimates("bearing_steel")
STEEL_E_PA = _STEEL["youngs_modulus"]   #: Young's modulus of bearing steel, Pa (``data/estimates/bearing_steel.csv``)
STEEL_NU = _STEEL["poissons_ratio"]     #: Poisson's ratio of bearing steel (an assumption, same file)


@dataclass(frozen=True)
class LineContact:
    """Hertz line contact: half-width ``b_m`` (m), peak pressure ``sigma_max_pa`` (eq. 8-2), equivalent radius
    (m), load (N) and contact length (m).

    Parameters
    ----------
    b_m : float
        Half-width of the contact, m.
    sigma_max_pa : float
        Peak contact pressure, Pa (eq. 8-2).
    equivalent_radius_m : float
        Equivalent radius of the two bodies, m.
    load_n : float
        Contact load, N.
    length_m : float
        Contact length, m.
    """

    b_m: float
    sigma_max_pa: float
    equivalent_radius_m: float
    load_n: float
    length_m: float


def hertz_line_contact(load_n: float, length_m: float, radius_1_m: float, radius_2_m: float = float("inf"),
                       e1_pa: float = STEEL_E_PA, nu1: float = STEEL_NU, e2_pa: float = STEEL_E_PA,
                       nu2: float = STEEL_NU) -> LineContact:
    """Line contact of two cylinders (radius_2 = inf: a flat; negative: concave), eq. (8-2).

    b = sqrt(4 Q R / (pi l E*)), 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, 1/R = 1/R1 + 1/R2,
    sigma_max = 2 Q / (pi b l).

    Parameters
    ----------
    load_n : float
        Contact load Q (N), >= 0.
    length_m : float
        Contact (roller) length l (m), > 0.
    radius_1_m : float
        Radius R1 of the first cylinder (m), > 0.
    radius_2_m : float, default inf
        Radius R2 of the second body (m): inf for a flat, negative for a concave raceway, never 0.
    e1_pa : float, default bearing steel
        Young's modulus E1 of the first body (Pa).
    nu1 : float, default bearing steel
        Poisson's ratio of the first body (dimensionless), in (-1, 0.5]
        (:func:`bitlab.plausibility.check_poisson_ratio`).
    e2_pa : float, default bearing steel
        Young's modulus E2 of the second body (Pa).
    nu2 : float, default bearing steel
        Poisson's ratio of the second body (dimensionless), in (-1, 0.5].
    """
    q = check_nonnegative("load_n", load_n)
    l = check_positive("length_m", length_m)
    r1 = check_positive("radius_1_m", radius_1_m)
    r2 = float(radius_2_m)
    if r2 == 0 or np.isnan(r2):
        raise ValueError(f"radius_2_m = {radius_2_m!r}; allowed: non-zero (inf for a flat, negative for concave)")
    inv_r = 1.0 / r1 + (0.0 if np.isinf(r2) else 1.0 / r2)
    if inv_r <= 0:
        raise ValueError("radius_1_m and radius_2_m give a non-convex contact (1/R <= 0)")
    R = 1.0 / inv_r
    n1 = check_poisson_ratio("nu1", nu1)
    n2 = check_poisson_ratio("nu2", nu2)
    e_star = 1.0 / ((1 - n1**2) / check_modulus_pa("e1_pa", e1_pa) + (1 - n2**2) / check_modulus_pa("e2_pa", e2_pa))
    b = np.sqrt(4.0 * q * R / (np.pi * l * e_star))
    sigma = 2.0 * q / (np.pi * b * l) if q > 0 else 0.0
    return LineContact(float(b), float(sigma), float(R), q, l)
