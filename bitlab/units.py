"""Unit conversions between the thesis's units and SI, in one place.

bitlab computes in SI (m, kg, s, N, Pa, K). The thesis reports bearing data in
inch, lbf, ft-lbf, psi and degrees Fahrenheit; these constants and functions are
the only place those units are converted. Exact definitions (NIST SP 811).
"""
from __future__ import annotations

__all__ = ["celsius_to_fahrenheit", "fahrenheit_to_celsius", "FOOT_M", "FT_LBF_NM", "ftlbf_to_nm", "INCH_M",
           "inch_to_m", "LBF_N", "lbf_to_n", "m_to_inch", "n_to_lbf", "nm_to_ftlbf", "pa_to_psi", "PSI_PA",
           "psi_to_pa"]

INCH_M = 0.0254                     #: 1 inch in metres (exact)
FOOT_M = 0.3048                     #: 1 foot in metres (exact)
LBF_N = 4.4482216152605             #: 1 pound-force in newtons (exact)
FT_LBF_NM = LBF_N * FOOT_M          #: 1 foot pound-force in newton metres
PSI_PA = LBF_N / INCH_M**2          #: 1 psi in pascals


def inch_to_m(x):
    """Inches to metres.

    Parameters
    ----------
    x : float or array_like
        Length, inches.
    """
    return x * INCH_M


def m_to_inch(x):
    """Metres to inches.

    Parameters
    ----------
    x : float or array_like
        Length, m.
    """
    return x / INCH_M


def lbf_to_n(x):
    """Pound-force to newtons.

    Parameters
    ----------
    x : float or array_like
        Force, lbf.
    """
    return x * LBF_N


def n_to_lbf(x):
    """Newtons to pound-force.

    Parameters
    ----------
    x : float or array_like
        Force, N.
    """
    return x / LBF_N


def ftlbf_to_nm(x):
    """Foot pound-force (torque) to newton metres.

    Parameters
    ----------
    x : float or array_like
        Torque, ft lbf.
    """
    return x * FT_LBF_NM


def nm_to_ftlbf(x):
    """Newton metres to foot pound-force.

    Parameters
    ----------
    x : float or array_like
        Torque, N m.
    """
    return x / FT_LBF_NM


def psi_to_pa(x):
    """Pounds per square inch to pascals.

    Parameters
    ----------
    x : float or array_like
        Pressure, psi.
    """
    return x * PSI_PA


def pa_to_psi(x):
    """Pascals to pounds per square inch.

    Parameters
    ----------
    x : float or array_like
        Pressure, Pa.
    """
    return x / PSI_PA


def fahrenheit_to_celsius(x):
    """Degrees Fahrenheit to degrees Celsius.

    Parameters
    ----------
    x : float or array_like
        Temperature, degrees Fahrenheit.
    """
    return (x - 32.0) * 5.0 / 9.0


def celsius_to_fahrenheit(x):
    """Degrees Celsius to degrees Fahrenheit.

    Parameters
    ----------
    x : float or array_like
        Temperature, degrees Celsius.
    """
    return x * 9.0 / 5.0 + 32.0
