"""Standard-level bearing formulas (thesis chapters 7-8; ISO 281, ISO 76), SI in (m, N), newtons out.

:func:`fc_factor` (ISO 281 Table 9), :func:`dynamic_rating_n` (eq. 8-6), :func:`static_rating_n` (eq. 8-8),
:func:`equivalent_dynamic_load_n` (eq. 8-9, Table 7-1), :func:`equivalent_static_load_n` (Table 7-2),
:func:`life_mrev` (Table 8-2, eq. 8-5), :func:`life_ratio` (eq. 8-5), :func:`stribeck_radial_roller_load_n`
(eq. 8-3) and :func:`axial_roller_load_n` (eq. 8-4). :class:`bitlab.bearings.rating.TaperedRollerBearing`
rates a bearing of the thesis's design parameters through them.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import paths
from ..data import read_csv
from ..defaults import LIFE_EXPONENT_ROLLER
from ..checks import check_int, check_nonnegative, check_positive, check_real

__all__ = ["axial_roller_load_n", "B_M_TAPERED", "check_contact_angle_deg", "check_exponent", "dynamic_rating_n",
           "equivalent_dynamic_load_n", "equivalent_static_load_n", "fc_factor", "fc_gamma_range", "fc_table",
           "ISO76_STRESS_PA", "LIFE_EXPONENT_ROLLER", "life_mrev", "life_ratio", "M_TO_MM", "static_rating_n",
           "stribeck_radial_roller_load_n"]

B_M_TAPERED = 1.1            #: ISO 281 rating factor for tapered roller bearings
ISO76_STRESS_PA = 4000e6     #: contact stress that ISO 76's static rating corresponds to
M_TO_MM = 1000.0


@lru_cache(maxsize=1)
def fc_table():
    """ISO 281's f_c table for radial roller bearings (``data/reference``): (gamma, f_c) arrays."""
    df = read_csv(paths.DATA / "reference" / "iso281_fc_radial_roller.csv")
    return df["gamma"].to_numpy(), df["f_c"].to_numpy()


@lru_cache(maxsize=1)
def fc_gamma_range() -> tuple[float, float]:
    """The gamma range [lo, hi] of ISO 281's f_c table (:func:`fc_table`), as floats: what :func:`fc_factor` accepts."""
    g = fc_table()[0]
    return float(g[0]), float(g[-1])


def fc_factor(gamma: float) -> float:
    """ISO 281 Table 9 factor f_c (N, mm) for radial roller bearings, linearly interpolated.

    ``gamma`` = D_we cos(alpha) / D_pw (eq. 8-7) must lie in the table's range [0.01, 0.30].

    Parameters
    ----------
    gamma : float
        D_we cos(alpha) / D_pw (eq. 8-7), dimensionless, in [0.01, 0.30].
    """
    g, fc = fc_table()
    lo, hi = fc_gamma_range()
    x = check_real("gamma", gamma, lo=lo, hi=hi)
    return float(np.interp(x, g, fc))


def check_contact_angle_deg(name: str, deg: float) -> float:
    """A contact or raceway angle (degrees) checked to lie in the open interval (0, 90).

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    deg : float
        The angle (degrees).

    Returns
    -------
    float
        ``deg`` as a float; a ``ValueError`` naming ``name`` if it is outside (0, 90).
    """
    return check_real(name, deg, lo=0.0, hi=90.0, lo_open=True, hi_open=True)


def _rating_inputs(rows, length_m, contact_angle_deg, rollers, diameter_m, pitch_diameter_m):
    """Checked ISO inputs in the standard's units: i, L_we (mm), alpha (rad), Z, D_we (mm), gamma."""
    i = check_int("rows", rows, lo=1)
    L = check_positive("length_m", length_m) * M_TO_MM
    a = np.deg2rad(check_contact_angle_deg("contact_angle_deg", contact_angle_deg))
    z = check_int("rollers", rollers, lo=1)
    D = check_positive("diameter_m", diameter_m) * M_TO_MM
    dpw = check_positive("pitch_diameter_m", pitch_diameter_m) * M_TO_MM
    return i, L, a, z, D, D * np.cos(a) / dpw


def dynamic_rating_n(rows: int, length_m: float, contact_angle_deg: float, rollers: int, diameter_m: float,
                     pitch_diameter_m: float, b_m: float = B_M_TAPERED, cos_alpha_in_length: bool = True) -> float:
    """Basic dynamic radial load rating, eq. (8-6) / ISO 281 (N).

    C_r = b_m f_c (i L_we cos alpha)^(7/9) Z^(3/4) D_we^(29/27), lengths in mm. With
    ``cos_alpha_in_length=False`` the cos(alpha) inside the length term is left out: Table 8-2
    prints it, but only its omission reproduces the lives of Table 8-5 (notebook 08).

    Parameters
    ----------
    rows : int
        Rows i, >= 1.
    length_m : float
        Roller effective length L_we (m), > 0; used in mm.
    contact_angle_deg : float
        Contact angle alpha (degrees), in (0, 90).
    rollers : int
        Rollers per row Z, >= 1.
    diameter_m : float
        Roller diameter D_we (m), > 0; used in mm.
    pitch_diameter_m : float
        Pitch diameter D_pw (m), > 0; gamma = D_we cos(alpha) / D_pw (eq. 8-7).
    b_m : float, default 1.1
        ISO 281 rating factor, > 0.
    cos_alpha_in_length : bool, default True
        Keep cos(alpha) in the length term (Table 8-2); False reproduces Table 8-5.
    """
    i, L, a, z, D, gamma = _rating_inputs(rows, length_m, contact_angle_deg, rollers, diameter_m, pitch_diameter_m)
    bm = check_positive("b_m", b_m)
    length_term = i * L * (np.cos(a) if cos_alpha_in_length else 1.0)
    return float(bm * fc_factor(gamma) * length_term ** (7.0 / 9.0) * z**0.75 * D ** (29.0 / 27.0))


def static_rating_n(rows: int, length_m: float, contact_angle_deg: float, rollers: int, diameter_m: float,
                    pitch_diameter_m: float) -> float:
    """Basic static radial load rating, eq. (8-8) / ISO 76 (N): 44 (1 - gamma) i Z L_we D_we cos alpha.

    Parameters
    ----------
    rows : int
        Rows i, >= 1.
    length_m : float
        Roller length L_we (m), > 0; used in mm.
    contact_angle_deg : float
        Contact angle alpha (degrees), in (0, 90); gamma = D_we cos(alpha) / D_pw must lie in (0, 1).
    rollers : int
        Rollers per row Z, >= 1.
    diameter_m, pitch_diameter_m : float
        Roller diameter D_we and pitch diameter D_pw (m), > 0; used in mm.
    """
    i, L, a, z, D, gamma = _rating_inputs(rows, length_m, contact_angle_deg, rollers, diameter_m, pitch_diameter_m)
    if not 0.0 < gamma < 1.0:
        raise ValueError(f"gamma = D cos(alpha) / d_m = {gamma:.4g} is outside (0, 1)")
    return float(44.0 * (1.0 - gamma) * i * z * L * D * np.cos(a))


def _loads(radial_n, axial_n):
    return check_nonnegative("radial_n", radial_n), check_nonnegative("axial_n", axial_n)


def equivalent_dynamic_load_n(radial_n: float, axial_n: float, contact_angle_deg: float) -> float:
    """Dynamic equivalent load of a single-row tapered bearing, eq. (8-9) with Table 7-1 (N).

    e = 1.5 tan(alpha); F_a/F_r <= e: P = F_r; otherwise P = 0.4 F_r + 0.4 cot(alpha) F_a.

    Parameters
    ----------
    radial_n, axial_n : float
        Radial load F_r and axial load F_a (N), >= 0.
    contact_angle_deg : float
        Contact angle alpha (degrees), in (0, 90).
    """
    fr, fa = _loads(radial_n, axial_n)
    a = np.deg2rad(check_contact_angle_deg("contact_angle_deg", contact_angle_deg))
    e = 1.5 * np.tan(a)
    if fr > 0 and fa / fr <= e:
        return fr
    if fr == 0 and fa == 0:
        return 0.0
    return float(0.4 * fr + 0.4 / np.tan(a) * fa)


def equivalent_static_load_n(radial_n: float, axial_n: float, contact_angle_deg: float) -> float:
    """Static equivalent load, Table 7-2 (N): max(F_r, 0.5 F_r + 0.22 cot(alpha) F_a).

    Parameters
    ----------
    radial_n, axial_n : float
        Radial load F_r and axial load F_a (N), >= 0.
    contact_angle_deg : float
        Contact angle alpha (degrees), in (0, 90).
    """
    fr, fa = _loads(radial_n, axial_n)
    a = np.deg2rad(check_contact_angle_deg("contact_angle_deg", contact_angle_deg))
    return float(max(fr, 0.5 * fr + 0.22 / np.tan(a) * fa))


def life_mrev(capacity_n: float, load_n: float, exponent: float = LIFE_EXPONENT_ROLLER) -> float:
    """Basic rating life L10 = (C / P)^(10/3) in millions of revolutions (Table 8-2; eq. 8-5).

    Parameters
    ----------
    capacity_n : float
        Basic dynamic load rating C (N), > 0.
    load_n : float
        Equivalent dynamic load P (N), >= 0 (0 gives an infinite life).
    exponent : float, default 10/3
        Life exponent (roller bearings, Table 8-2), finite > 0.

    Returns
    -------
    float
        (C / P)^n; ``inf`` where it exceeds the largest float (about 1.8e308 million revolutions, as for
        P = 0), 0 where it underflows.
    """
    c = check_positive("capacity_n", capacity_n)
    p = check_nonnegative("load_n", load_n)
    n = check_exponent("exponent", exponent)
    if p == 0:
        return float("inf")
    return _power_ratio(c, p, n)


def check_exponent(name: str, value) -> float:
    """A life exponent: a finite real > 0 (10/3 for roller bearings, 3 for ball bearings; Table 8-2).

    Parameters
    ----------
    name : str
        The argument's name as the caller wrote it.
    value : object
        The exponent given.
    """
    try:
        return check_positive(name, value)
    except ValueError as err:
        raise type(err)(f"{err} (a life exponent: typically 10/3 for roller bearings, 3 for ball bearings)") from None


def _power_ratio(num: float, den: float, n: float) -> float:
    """(num / den)^n for num, den > 0, n > 0: inf beyond the largest float (no OverflowError), 0 below the smallest."""
    try:
        return float((num / den) ** n)
    except OverflowError:
        return float("inf")


def life_ratio(load_1_n: float, load_2_n: float, exponent: float = LIFE_EXPONENT_ROLLER) -> float:
    """Eq. (8-5): L1 / L2 = (Q2 / Q1)^n for two loads on the same bearing.

    Parameters
    ----------
    load_1_n, load_2_n : float
        The two loads Q1, Q2 (N), > 0.
    exponent : float, default 10/3
        Life exponent n, finite > 0.

    Returns
    -------
    float
        (Q2 / Q1)^n (``inf`` beyond the largest float).
    """
    q2 = check_positive("load_2_n", load_2_n)
    q1 = check_positive("load_1_n", load_1_n)
    return _power_ratio(q2, q1, check_exponent("exponent", exponent))


def stribeck_radial_roller_load_n(radial_n: float, rollers: int, contact_angle_deg: float) -> float:
    """Largest roller load under a radial load (Stribeck), eq. (8-3): Q_max = 5 F_r / (Z cos alpha) (N).

    Parameters
    ----------
    radial_n : float
        Radial load F_r (N), >= 0.
    rollers : int
        Roller count Z, >= 1.
    contact_angle_deg : float
        Contact angle alpha (degrees), in (0, 90).
    """
    fr = check_nonnegative("radial_n", radial_n)
    z = check_int("rollers", rollers, lo=1)
    a = np.deg2rad(check_contact_angle_deg("contact_angle_deg", contact_angle_deg))
    return float(5.0 * fr / (z * np.cos(a)))


def axial_roller_load_n(axial_n: float, rollers: int, contact_angle_deg: float) -> float:
    """Roller load under a pure axial load shared evenly, eq. (8-4): Q = F_a / (Z sin alpha) (N).

    Parameters
    ----------
    axial_n : float
        Axial load F_a (N), >= 0.
    rollers : int
        Roller count Z, >= 1.
    contact_angle_deg : float
        Contact angle alpha (degrees), in (0, 90).
    """
    fa = check_nonnegative("axial_n", axial_n)
    z = check_int("rollers", rollers, lo=1)
    a = np.deg2rad(check_contact_angle_deg("contact_angle_deg", contact_angle_deg))
    return float(fa / (z * np.sin(a)))
