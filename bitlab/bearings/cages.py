"""Room for chapter 9's cages between the rollers of a tapered roller bearing (section 9.8, Table 9-3).

A cage holds the rollers apart with a bar (web) between neighbours, so a caged bearing needs a
clearance of at least the web between adjacent rollers at both roller ends. Appendix A counts the
rollers that fit as 2 pi R_max / D_max: the arc, which lets them overlap slightly (13 rollers touch
at 2 pi R / D = 13 pi / (13 sin(pi / 13)) = 13.13, not 13). Here the clearance is the chord between
roller centres, 2 R sin(pi / Z), minus the roller diameter, at the large end (R_max, D_max) and the
small end (R_min, D_min) of appendix A.

The default web is the wall of the thicker of Table 9-3's two cages, the moulded glass-fibre one
(0.1 in; the stamped steel cage's sheet is 0.0209 in): a cage bar is no thinner than the wall it is
made of, and the thesis's own back bearing, designed for these cages, leaves 0.115 in between its
14 rollers.
"""
from __future__ import annotations

import math

import numpy as np

from ..checks import check_choice, check_int, check_nonnegative
from ..data import load_table
from ..units import inch_to_m

__all__ = ["DEFAULT_CAGE", "cage_wall_thickness_m", "roller_clearance_m", "max_rollers_with_web"]

#: Table 9-3's moulded glass-fibre cage: the thicker wall, so a bearing with room for it takes either cage.
DEFAULT_CAGE = "Molding"


def cage_wall_thickness_m(method: str = DEFAULT_CAGE) -> float:
    """Wall thickness (m) of one of Table 9-3's cages: ``"Molding"`` (glass fibre) or ``"Metal stamping"`` (steel).

    Parameters
    ----------
    method : {"Molding", "Metal stamping"}, default "Molding"
        How the cage is made: glass-fibre moulding or steel stamping (Table 9-3).
    """
    df = load_table("9-3").set_index("method")
    check_choice("method", method, list(df.index))
    return inch_to_m(float(df.loc[method, "wall_thickness_in"]))


def _clearances(bearing, z: np.ndarray) -> np.ndarray:
    s = np.sin(np.pi / z)
    return np.minimum(2 * bearing.r_max_m * s - bearing.d_max_roller_m,
                      2 * bearing.r_min_m * s - bearing.roller_min_diameter_m)


def roller_clearance_m(bearing, rollers: int | None = None) -> float:
    """Smallest clearance (m) between neighbouring rollers of a :class:`~bitlab.bearings.rating.TaperedRollerBearing`
    with ``rollers`` of them (default: its own count): 2 R sin(pi / Z) - D at the tighter roller end.

    Parameters
    ----------
    bearing : TaperedRollerBearing
        The bearing (appendix-A geometry: R_max, D_max, R_min, D_min).
    rollers : int, optional
        Roller count Z, >= 2; default the bearing's own count.
    """
    z = bearing.rollers if rollers is None else check_int("rollers", rollers, lo=2)
    return float(_clearances(bearing, np.array([z]))[0])


def max_rollers_with_web(bearing, web_m: float) -> int:
    """Largest roller count, at most appendix A's :attr:`max_rollers`, that leaves at least ``web_m`` (m) between
    neighbouring rollers at both ends (room for a cage web of that width); 0 if not even two rollers fit.

    Parameters
    ----------
    bearing : TaperedRollerBearing
        The bearing (appendix-A geometry).
    web_m : float
        Least clearance between neighbouring rollers, the cage web width (m), >= 0.
    """
    w = check_nonnegative("web_m", web_m)
    r_max, r_min = bearing.r_max_m, bearing.r_min_m
    d_max, d_min = bearing.d_max_roller_m, bearing.roller_min_diameter_m
    for z in range(max(bearing.max_rollers, 2), 1, -1):     # from the most that fit down: the first that leaves w
        s = math.sin(math.pi / z)                           # scalar math: a design search calls this per candidate
        if min(2 * r_max * s - d_max, 2 * r_min * s - d_min) >= w:
            return z
    return 0
