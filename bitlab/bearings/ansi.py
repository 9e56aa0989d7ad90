"""The ANSI form of the dynamic rating (eq. 8-6, lbf and inch) and the raceway factors of eqs. 8-10, 8-11.

ISO 281 (:func:`bitlab.bearings.formulas.dynamic_rating_n`) writes the rating in newtons and millimetres with a
factor f_c; ANSI/ABMA Standard 11-1990, the form the thesis prints as eq. (8-6), writes the same expression
in pounds-force and inches with f_cm. The two factors differ by the unit change alone,
f_cm = 25.4^(50/27) / 4.44822 f_c = 89.817 f_c, so without ISO's b_m the two ratings agree
(notebook 07; ``tests/test_bearings.py``).
"""
from __future__ import annotations

import numpy as np

from ..checks import check_choice, check_int, check_positive, check_real
from ..units import m_to_inch
from .formulas import fc_factor

__all__ = ["FCM_PER_FC", "ansi_dynamic_capacity_lbf", "ansi_dynamic_rating_lbf", "raceway_gamma"]

#: f_cm (lbf, inch) per f_c (N, mm): 25.4^(50/27) / 4.44822, as rounded with the ANSI tables.
FCM_PER_FC = 89.817


def ansi_dynamic_rating_lbf(rows: int, length_in: float, contact_angle_deg: float, rollers: int,
                            diameter_in: float, gamma: float) -> float:
    """Basic dynamic load rating in the ANSI form, eq. (8-6): C = f_cm (i l cos alpha)^(7/9) Z^(3/4) D^(29/27).

    Parameters
    ----------
    rows : int
        Number of rows i, >= 1.
    length_in : float
        Effective roller length l, inch.
    contact_angle_deg : float
        Contact angle alpha, degrees, in (0, 90).
    rollers : int
        Rollers per row Z, >= 1.
    diameter_in : float
        Roller diameter D, inch.
    gamma : float
        D cos(alpha) / d_m (eq. 8-7), which selects f_cm = 89.817 f_c(gamma).

    Returns
    -------
    float
        The rating C, lbf.
    """
    i = check_int("rows", rows, lo=1)
    length = check_positive("length_in", length_in)
    a = np.deg2rad(check_real("contact_angle_deg", contact_angle_deg, lo=0.0, hi=90.0, lo_open=True, hi_open=True))
    z = check_int("rollers", rollers, lo=1)
    d = check_positive("diameter_in", diameter_in)
    fcm = FCM_PER_FC * fc_factor(gamma)
    return float(fcm * (i * length * np.cos(a)) ** (7 / 9) * z ** 0.75 * d ** (29 / 27))


def ansi_dynamic_capacity_lbf(bearing) -> float:
    """Eq. (8-6) for a :class:`~bitlab.bearings.rating.TaperedRollerBearing` (its contact angle, roller
    diameter and gamma under its :class:`~bitlab.bearings.rating.RatingAssumptions`), lbf.

    Parameters
    ----------
    bearing : TaperedRollerBearing
        The bearing; ISO's b_m is not part of the ANSI form.

    Returns
    -------
    float
        The ANSI rating, lbf; equal to ``n_to_lbf(bearing.dynamic_capacity_n())`` when b_m = 1.
    """
    return ansi_dynamic_rating_lbf(bearing.rows, m_to_inch(bearing.roller_length_m), bearing.contact_angle_deg,
                                   bearing.rollers, m_to_inch(bearing.rating_diameter_m), bearing.gamma)


def raceway_gamma(bearing, raceway: str) -> float:
    """gamma of one raceway: eq. (8-10) gamma_i = D_m cos(alpha_i) / d_m (the cone, ``"inner"``) or
    eq. (8-11) gamma_o = D_m cos(alpha_o) / d_m (the cup, ``"outer"``).

    Parameters
    ----------
    bearing : TaperedRollerBearing
        The bearing (D_m its mean roller diameter, d_m its mean diameter).
    raceway : str
        ``"inner"`` (cone half-angle alpha_i) or ``"outer"`` (cup half-angle alpha_o).

    Returns
    -------
    float
        The dimensionless gamma.
    """
    check_choice("raceway", raceway, ("inner", "outer"))
    angle = bearing.cone_angle_deg if raceway == "inner" else bearing.cup_angle_deg
    return float(bearing.d_mean_roller_m * np.cos(np.deg2rad(angle)) / bearing.mean_diameter_m)
