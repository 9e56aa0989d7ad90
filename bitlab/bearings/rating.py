"""Tapered roller bearing ratings (thesis chapters 7-8, appendix A; ISO 281, ISO 76).

Two levels:

* standard-level functions taking the ISO inputs directly, SI in (m, N), newtons out, defined in
  :mod:`bitlab.bearings.formulas`: :func:`fc_factor`, :func:`dynamic_rating_n` (eq. 8-6),
  :func:`static_rating_n` (eq. 8-8), :func:`equivalent_dynamic_load_n` (eq. 8-9, Table 7-1),
  :func:`equivalent_static_load_n` (Table 7-2), :func:`life_mrev` (Table 8-2, eq. 8-5),
  :func:`stribeck_radial_roller_load_n` (eq. 8-3), :func:`axial_roller_load_n` (eq. 8-4), and
  :func:`hertz_line_contact` (eqs. 8-1, 8-2, from :mod:`bitlab.bearings.contact`);
* :class:`TaperedRollerBearing`, built from the thesis's design parameters (Table 8-3) with the
  appendix-A geometry, giving capacities, life and static safety factor.

Contact angle. For a tapered roller bearing ISO takes the nominal contact angle of the
outer raceway, here the cup half-angle alpha_o; the roller diameter D_we is the mean roller
diameter D_m = (D_max + D_min) / 2 of Table 7-3. :class:`RatingAssumptions` lets a reader
switch each choice (and the thesis's own reading, see notebook 08).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..defaults import DEFAULT_CONE_TO_BIT_RATIO
from ..checks import check_choice, check_instance, check_int, check_positive
from ..plausibility import check_bearing_angle_deg, check_bearing_length_m
from ..records import Record
from .contact import LineContact, hertz_line_contact
from .formulas import (B_M_TAPERED, axial_roller_load_n, check_contact_angle_deg, dynamic_rating_n,
                       equivalent_dynamic_load_n, equivalent_static_load_n, fc_factor, fc_gamma_range, life_mrev,
                       static_rating_n, stribeck_radial_roller_load_n)

__all__ = ["ISO", "RatingAssumptions", "TaperedRollerBearing", "THESIS_READING"]


class _computed_once:
    """A property computed on first use and kept in the instance (functools.cached_property without its lock)."""

    def __init__(self, method):
        self.method, self.name, self.__doc__ = method, method.__name__, method.__doc__

    def __get__(self, instance, owner=None):
        if instance is None:
            return self
        value = instance.__dict__[self.name] = self.method(instance)
        return value


@dataclass(frozen=True)
class RatingAssumptions(Record):
    """The choices a rating needs that the thesis does not state.

    ``b_m``: ISO 281 rating factor (1.1 for tapered; 1.0 = ANSI f_cm without it);
    ``cos_alpha_in_length``: (i L cos alpha)^(7/9) as ISO and Table 8-2 print it (True), or (i L)^(7/9) (False: Table 8-5);
    ``roller_diameter``: "mean" (D_m, Table 7-3) or "max" (D_max);
    ``contact_angle``: "cup" (alpha_o, ISO's outer raceway) or "cone" (alpha_i).

    Parameters
    ----------
    b_m : float, default 1.1
        ISO 281 rating factor (1.1 for tapered; 1.0 = ANSI f_cm without it).
    cos_alpha_in_length : bool, default True
        (i L cos alpha)^(7/9) as ISO and Table 8-2 print it (True), or (i L)^(7/9) (False: Table 8-5).
    roller_diameter : {"mean", "max"}, default "mean"
        The roller diameter of the formulas: D_m (Table 7-3) or D_max.
    contact_angle : {"cup", "cone"}, default "cup"
        The contact angle: alpha_o (ISO's outer raceway) or alpha_i.
    """

    b_m: float = B_M_TAPERED
    cos_alpha_in_length: bool = True
    roller_diameter: str = "mean"
    contact_angle: str = "cup"

    def __post_init__(self):
        check_positive("b_m", self.b_m)
        check_choice("roller_diameter", self.roller_diameter, ("mean", "max", "min"))
        check_choice("contact_angle", self.contact_angle, ("cup", "cone", "mean"))


ISO = RatingAssumptions()
#: Reproduces Table 8-5's lives: the length term without the cos(alpha) that Table 8-2 prints.
THESIS_READING = RatingAssumptions(cos_alpha_in_length=False)


@dataclass(frozen=True)
class TaperedRollerBearing(Record):
    """A tapered roller bearing from the thesis's design parameters (Table 8-3), SI.

    Parameters
    ----------
    mean_diameter_m : float
        Bearing mean diameter d_m (m)
    cone_angle_deg : float
        Half-angle of the cone (inner raceway), alpha_i, in (0, 90)
    cup_angle_deg : float
        Half-angle of the cup (outer raceway), alpha_o, in (alpha_i, 90)
    roller_length_m : float
        Roller length l_t (m)
    roller_min_diameter_m : float
        Small-end roller diameter D_min (m)
    rollers : int
        Number of rollers Z per row, at most :attr:`max_rollers` (appendix A)
    rows : int, default 1
        Number of rows i
    assumptions : RatingAssumptions, optional
        :class:`RatingAssumptions` (default ISO 281 / ISO 76)
    name : str, default ""
        Label, e.g. ``"front"``.

    Notes
    -----
    The appendix-A geometry (R_max, D_max, gamma, ...) is computed once per bearing, on first use, and kept.
    """

    mean_diameter_m: float
    cone_angle_deg: float
    cup_angle_deg: float
    roller_length_m: float
    roller_min_diameter_m: float
    rollers: int
    rows: int = 1
    assumptions: RatingAssumptions = field(default=ISO)
    name: str = ""

    def __post_init__(self):
        check_instance("assumptions", self.assumptions, RatingAssumptions,
                       "bitlab.bearings.rating.ISO, THESIS_READING or a RatingAssumptions(...)")
        check_positive("mean_diameter_m", self.mean_diameter_m)
        check_contact_angle_deg("cone_angle_deg", self.cone_angle_deg)
        check_contact_angle_deg("cup_angle_deg", self.cup_angle_deg)
        check_bearing_angle_deg("cone_angle_deg", self.cone_angle_deg)
        check_bearing_angle_deg("cup_angle_deg", self.cup_angle_deg)
        for n in ("mean_diameter_m", "roller_length_m", "roller_min_diameter_m"):
            check_bearing_length_m(n, getattr(self, n))
        if self.cup_angle_deg <= self.cone_angle_deg:
            raise ValueError(f"cup_angle_deg = {self.cup_angle_deg!r} must exceed cone_angle_deg = "
                             f"{self.cone_angle_deg!r}; allowed: ({self.cone_angle_deg!r}, 90)")
        check_int("rollers", self.rollers, lo=1)
        check_int("rows", self.rows, lo=1)
        if self.r_min_m <= 0:
            raise ValueError(f"roller_length_m = {self.roller_length_m!r} is too long for mean_diameter_m = "
                             f"{self.mean_diameter_m!r} (R_min <= 0)")
        zmax = self.max_rollers
        if self.rollers > zmax:
            raise ValueError(f"rollers = {self.rollers} do not fit: allowed at most {zmax} "
                             f"(Z = 2 pi R_max / D_max = {2 * np.pi * self.r_max_m / self.d_max_roller_m:.2f}, appendix A)")
        g = self.gamma
        lo, hi = fc_gamma_range()
        if not lo <= g <= hi:
            raise ValueError(f"gamma = {g:.4f} is outside the ISO 281 table range [{lo:g}, {hi:g}] "
                             "(change the roller diameter or the mean diameter)")

    # ---- appendix A geometry
    @_computed_once
    def half_sum_rad(self) -> float:
        """(alpha_o + alpha_i) / 2, radians (appendix A)."""
        return math.radians(0.5 * (self.cup_angle_deg + self.cone_angle_deg))

    @_computed_once
    def roller_angle_deg(self) -> float:
        """alpha_R = alpha_o - alpha_i."""
        return self.cup_angle_deg - self.cone_angle_deg

    @_computed_once
    def apex_distance_m(self) -> float:
        """w_1 of tan((alpha_o + alpha_i)/2) = 0.5 d_m / w_1: distance from the bearing plane to the common apex."""
        return 0.5 * self.mean_diameter_m / math.tan(self.half_sum_rad)

    @_computed_once
    def d_max_roller_m(self) -> float:
        """D_max = 2 l_t tan(alpha_R / 2) + D_min."""
        return 2 * self.roller_length_m * math.tan(math.radians(self.roller_angle_deg / 2)) + self.roller_min_diameter_m

    @_computed_once
    def d_mean_roller_m(self) -> float:
        """D_m = (D_max + D_min) / 2 (Table 7-3)."""
        return 0.5 * (self.d_max_roller_m + self.roller_min_diameter_m)

    @_computed_once
    def r_max_m(self) -> float:
        """R_max = (0.5 d_m + l_t sin(alpha_R/2)) / cos((alpha_o + alpha_i)/2)."""
        return (0.5 * self.mean_diameter_m + self.roller_length_m * math.sin(math.radians(self.roller_angle_deg / 2))) \
            / math.cos(self.half_sum_rad)

    @_computed_once
    def r_min_m(self) -> float:
        """R_min = (0.5 d_m - l_t sin(alpha_R/2)) / cos((alpha_o + alpha_i)/2)."""
        return (0.5 * self.mean_diameter_m - self.roller_length_m * math.sin(math.radians(self.roller_angle_deg / 2))) \
            / math.cos(self.half_sum_rad)

    @_computed_once
    def outer_r_max_m(self) -> float:
        """R'_max = R_max + D_max / 2."""
        return self.r_max_m + self.d_max_roller_m / 2

    @_computed_once
    def outer_r_min_m(self) -> float:
        """R'_min = R_min + D_min / 2."""
        return self.r_min_m + self.roller_min_diameter_m / 2

    @_computed_once
    def envelope_radius_max_m(self) -> float:
        """d'_max = R'_max cos((alpha_o + alpha_i)/2): the bearing's largest radius, what the cone cavity must hold."""
        return self.outer_r_max_m * math.cos(self.half_sum_rad)

    @_computed_once
    def envelope_radius_min_m(self) -> float:
        """d'_min = R'_min cos((alpha_o + alpha_i)/2)."""
        return self.outer_r_min_m * math.cos(self.half_sum_rad)

    @_computed_once
    def max_rollers(self) -> int:
        """Largest roller count that fits, floor(2 pi R_max / D_max) (appendix A)."""
        return int(math.floor(2 * math.pi * self.r_max_m / self.d_max_roller_m + 1e-9))

    # ---- rating inputs under the assumptions
    @_computed_once
    def contact_angle_deg(self) -> float:
        """The rating's contact angle, degrees: the cup's alpha_o (ISO), the cone's or their mean, per ``assumptions``."""
        c = self.assumptions.contact_angle
        return {"cup": self.cup_angle_deg, "cone": self.cone_angle_deg,
                "mean": 0.5 * (self.cup_angle_deg + self.cone_angle_deg)}[c]

    @_computed_once
    def rating_diameter_m(self) -> float:
        """The rating's roller diameter D_we, m: D_m (Table 7-3), D_max or D_min, per ``assumptions``."""
        r = self.assumptions.roller_diameter
        return {"mean": self.d_mean_roller_m, "max": self.d_max_roller_m, "min": self.roller_min_diameter_m}[r]

    @_computed_once
    def gamma(self) -> float:
        """gamma = D cos(alpha) / d_m (eqs. 8-7, 8-11 with the cup angle)."""
        return self.rating_diameter_m * math.cos(math.radians(self.contact_angle_deg)) / self.mean_diameter_m

    def with_rollers(self, rollers: int) -> "TaperedRollerBearing":
        """The same geometry with another roller count Z, 1 <= Z <= :attr:`max_rollers`.

        Only the count is checked: the geometry, already validated, and its derived quantities (which do not
        depend on Z) are carried over, so a design search that sets the count of every candidate it builds
        validates each geometry once.

        Parameters
        ----------
        rollers : int
            Roller count Z per row, in [1, :attr:`max_rollers`].
        """
        z = check_int("rollers", rollers, lo=1)
        if z > self.max_rollers:
            raise ValueError(f"rollers = {rollers!r} do not fit: allowed at most {self.max_rollers} (appendix A)")
        copy = object.__new__(type(self))
        copy.__dict__.update(self.__dict__)     # the fields and the cached geometry, none of which depends on Z
        object.__setattr__(copy, "rollers", z)
        return copy

    def with_assumptions(self, assumptions: RatingAssumptions) -> "TaperedRollerBearing":
        """The same bearing rated under other :class:`RatingAssumptions`.

        Parameters
        ----------
        assumptions : RatingAssumptions
            The reading of the rating formulas to rate the same geometry under.
        """
        return TaperedRollerBearing(self.mean_diameter_m, self.cone_angle_deg, self.cup_angle_deg,
                                    self.roller_length_m, self.roller_min_diameter_m, self.rollers, self.rows,
                                    assumptions, self.name)

    # ---- ratings
    def dynamic_capacity_n(self) -> float:
        """Basic dynamic load rating C, N (eq. 8-6, ISO 281 with b_m; :func:`dynamic_rating_n`)."""
        a = self.assumptions
        return dynamic_rating_n(self.rows, self.roller_length_m, self.contact_angle_deg, self.rollers,
                                self.rating_diameter_m, self.mean_diameter_m, a.b_m, a.cos_alpha_in_length)

    def static_capacity_n(self) -> float:
        """Basic static load rating C_0, N (eq. 8-8, ISO 76; :func:`static_rating_n`)."""
        return static_rating_n(self.rows, self.roller_length_m, self.contact_angle_deg, self.rollers,
                               self.rating_diameter_m, self.mean_diameter_m)

    def equivalent_dynamic_load_n(self, radial_n: float, axial_n: float) -> float:
        """Dynamic equivalent load P, N, of radial and axial loads in N (eq. 8-9, Table 7-1).

        Parameters
        ----------
        radial_n, axial_n : float
            Radial and axial loads on the bearing (N), >= 0.
        """
        return equivalent_dynamic_load_n(radial_n, axial_n, self.contact_angle_deg)

    def equivalent_static_load_n(self, radial_n: float, axial_n: float) -> float:
        """Static equivalent load P_0, N, of radial and axial loads in N (Table 7-2).

        Parameters
        ----------
        radial_n, axial_n : float
            Radial and axial loads on the bearing (N), >= 0.
        """
        return equivalent_static_load_n(radial_n, axial_n, self.contact_angle_deg)

    def life_mrev(self, radial_n: float, axial_n: float) -> float:
        """L10 life (million revolutions of the cone) under the given loads (N), eq. 8-5 with eq. 8-9.

        Parameters
        ----------
        radial_n, axial_n : float
            Radial and axial loads on the bearing (N), >= 0.

        Examples
        --------
        >>> from bitlab.bearings.design import thesis_bearings, thesis_loads
        >>> back, f = thesis_bearings()["back"], thesis_loads()["back"]
        >>> round(back.life_mrev(f.radial_n, f.axial_n), 1)   # Table 8-5 prints 35 (notebook 08)
        27.1
        """
        return life_mrev(self.dynamic_capacity_n(), self.equivalent_dynamic_load_n(radial_n, axial_n))

    def life_hours(self, radial_n: float, axial_n: float, bit_rpm: float,
                   cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
        """L10 life in hours at a bit speed; the cone turns ``cone_to_bit_ratio`` times per bit revolution.

        Parameters
        ----------
        radial_n, axial_n : float
            Radial and axial loads on the bearing (N), >= 0.
        bit_rpm : float
            Bit speed (rpm = rev/min), > 0.
        cone_to_bit_ratio : float, default 2
            Cone revolutions per bit revolution, > 0.
        """
        rpm = check_positive("bit_rpm", bit_rpm) * check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
        return self.life_mrev(radial_n, axial_n) * 1e6 / (60.0 * rpm)

    def static_safety_factor(self, radial_n: float, axial_n: float) -> float:
        """S_0 = C_0 / P_0.

        Parameters
        ----------
        radial_n, axial_n : float
            Radial and axial loads on the bearing (N), >= 0.
        """
        p0 = self.equivalent_static_load_n(radial_n, axial_n)
        return float("inf") if p0 == 0 else self.static_capacity_n() / p0

    def max_roller_load_n(self, radial_n: float) -> float:
        """Stribeck's largest roller load, eq. (8-3).

        Parameters
        ----------
        radial_n : float
            Radial load on the bearing, N (> 0).
        """
        return stribeck_radial_roller_load_n(radial_n, self.rollers, self.contact_angle_deg)

    def contact_stress(self, roller_load_n: float, raceway: str = "inner") -> LineContact:
        """Hertz contact of the most loaded roller on the inner or outer raceway.

        Equivalent radius: R = D (1 - gamma) / 2 on the inner and D (1 + gamma) / 2 on the outer raceway.

        Parameters
        ----------
        roller_load_n : float
            Load on the most loaded roller Q (N), >= 0 (e.g. :meth:`max_roller_load_n`).
        raceway : {"inner", "outer"}, default "inner"
            Raceway the roller presses on.
        """
        check_choice("raceway", raceway, ("inner", "outer"))
        D = self.rating_diameter_m
        g = self.gamma
        r_eq = D * (1 - g) / 2 if raceway == "inner" else D * (1 + g) / 2
        return hertz_line_contact(roller_load_n, self.roller_length_m, r_eq)
