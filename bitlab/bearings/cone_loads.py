"""Loads on the cone bearings from weight on bit and rotary torque (thesis section 8.3).

Weight on bit (eqs. 9-1..9-3 as printed): the WOB is shared by three cones and two
bearings per cone, and each share is projected on the cone axis, which is tilted
``cone_orientation_deg`` (Table 8-1's cone orientation, read from ``data/thesis/``) from the horizontal:
radial = F sin(theta), axial = F cos(theta).

Rotary torque (eqs. 9-4..9-7): the torque along the cone axis is constant, so the
rock forces at the points i of the cone's contact line satisfy F_i r_i = T_c with r_i
the distance from the cone axis; the bit torque they balance is T = sum_i F_i X_i with
X_i the distance from the bit axis. The mean forces of points (1, 2) and (3, 4) load the
front and back bearings. The cone geometry (r_i, X_i) is not printed (figure 8-3 is
missing), so it is an explicit input here; :func:`fit_torque_geometry` finds one that
reproduces the thesis's 7725 and 4575 lbf.

Combination (eqs. 9-8..9-11): the torque force is perpendicular to the WOB's radial
component, so each bearing's radial load is their vector sum; the axial load is the
WOB's axial component.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..checks import check_int, check_positive, check_real
from ..data import bit_specification
from ..records import Record
from ..units import inch_to_m

__all__ = ["BearingLoads", "combine", "fit_torque_geometry", "torque_split", "TorqueGeometry", "TorqueSplit",
           "wob_split", "WobSplit"]


@dataclass(frozen=True)
class WobSplit:
    """One bearing's share of the weight on bit, eqs. (9-1)..(9-3) (:func:`wob_split`).

    Parameters
    ----------
    per_bearing_n : float
        The share, N.
    radial_n : float
        Its component across the cone axis, N.
    axial_n : float
        Its component along the cone axis, N.
    """

    per_bearing_n: float
    radial_n: float
    axial_n: float


def wob_split(total_wob_n: float, cones: int = 3, bearings_per_cone: int = 2,
              cone_orientation_deg: float | None = None) -> WobSplit:
    """Eqs. (9-1)..(9-3): the share of the WOB on one bearing and its radial and axial components (N).

    Parameters
    ----------
    total_wob_n : float
        Weight on bit, N.
    cones : int
        Cones sharing it (a tricone bit: 3).
    bearings_per_cone : int
        Bearings per cone sharing each cone's part.
    cone_orientation_deg : float, optional
        Tilt of the cone axis from the horizontal, degrees in [0, 90]; default Table 8-1's
        ``cone_orientation_to_horizon``.
    """
    w = check_positive("total_wob_n", total_wob_n)
    c = check_int("cones", cones, lo=1)
    b = check_int("bearings_per_cone", bearings_per_cone, lo=1)
    if cone_orientation_deg is None:
        cone_orientation_deg = bit_specification("cone_orientation_to_horizon")
    th = np.deg2rad(check_real("cone_orientation_deg", cone_orientation_deg, lo=0.0, hi=90.0))
    f = w / (c * b)
    return WobSplit(f, f * np.sin(th), f * np.cos(th))


@dataclass(frozen=True)
class TorqueSplit:
    """The rotary torque shared over one cone's contact points, eqs. (9-4)..(9-7) (:func:`torque_split`).

    Parameters
    ----------
    cone_torque_nm : float
        One cone's share of the torque, N m.
    point_forces_n : numpy.ndarray
        Force at each of the four contact points, N.
    front_n : float
        Force on the front bearing, N: the mean of points 1 and 2 (near the cone's apex: small r).
    back_n : float
        Force on the back bearing, N: the mean of points 3 and 4.
    """

    cone_torque_nm: float
    point_forces_n: np.ndarray
    front_n: float      # mean of points 1 and 2 (near the cone's apex: small r)
    back_n: float       # mean of points 3 and 4


def torque_split(bit_torque_nm: float, r_m, x_m, cones: int = 3) -> TorqueSplit:
    """Eqs. (9-4)..(9-7) for four contact points with distances ``r_m`` from the cone axis and ``x_m``
    from the bit axis (m). ``cones`` share the bit torque (the thesis's safety assumption that the
    whole rotary torque reaches the bit).

    Parameters
    ----------
    bit_torque_nm : float
        Rotary torque at the bit T (N m), > 0.
    r_m : array_like, shape (4,)
        Distances r_i of the four contact points from the cone axis (m), > 0.
    x_m : array_like, shape (4,)
        Distances X_i of the same points from the bit axis (m), > 0.
    cones : int, default 3
        Number of cones sharing the bit torque, >= 1.
    """
    T = check_positive("bit_torque_nm", bit_torque_nm) / check_int("cones", cones, lo=1)
    r = np.asarray(r_m, dtype=float)
    x = np.asarray(x_m, dtype=float)
    if r.shape != (4,) or x.shape != (4,):
        raise ValueError(f"r_m and x_m must each hold 4 distances; got shapes {r.shape} and {x.shape}")
    if np.any(~np.isfinite(r)) or np.any(r <= 0):
        raise ValueError(f"r_m = {r.tolist()} must be finite and > 0 (m)")
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError(f"x_m = {x.tolist()} must be finite and > 0 (m)")
    tc = T / np.sum(x / r)
    f = tc / r
    return TorqueSplit(float(tc), f, float(0.5 * (f[0] + f[1])), float(0.5 * (f[2] + f[3])))


@dataclass(frozen=True)
class TorqueGeometry:
    """Four contact points equally spaced along the cone from ``x1_m`` to the gauge ``x4_m`` (distances from
    the bit axis) with cone radii in the ratio 1 : 1 + d : 1 + 2d : 1 + 3d (``r1_m`` the smallest).

    Parameters
    ----------
    x1_m : float
        Distance of the innermost contact point from the bit axis, m.
    x4_m : float
        Distance of the gauge contact point from the bit axis, m.
    r1_m : float
        Cone radius at the innermost contact point (the smallest), m.
    d : float
        Step of the radius ratio between neighbouring points (-).
    """

    x1_m: float
    x4_m: float
    r1_m: float
    d: float

    @property
    def x_m(self) -> np.ndarray:
        """Distances of the four contact points from the bit axis, m (equally spaced from ``x1_m`` to ``x4_m``)."""
        return self.x1_m + (self.x4_m - self.x1_m) * np.arange(4) / 3.0

    @property
    def r_m(self) -> np.ndarray:
        """Cone radii at the four contact points, m: ``r1_m`` (1, 1 + d, 1 + 2d, 1 + 3d)."""
        return self.r1_m * (1.0 + self.d * np.arange(4))


def fit_torque_geometry(bit_torque_nm: float, front_n: float, back_n: float, gauge_radius_m: float,
                        r1_m: float = inch_to_m(1.0), cones: int = 3) -> TorqueGeometry:
    """A :class:`TorqueGeometry` whose :func:`torque_split` gives the ``front_n`` and ``back_n`` forces.

    The radii ratio fixes front/back (the scale of r cancels, so ``r1_m`` defaults to 1 inch); the spread
    of X along the bit radius fixes their size. Raises ``ValueError`` if no point inside the bit radius can do it.

    Parameters
    ----------
    bit_torque_nm : float
        Rotary torque at the bit T (N m), > 0.
    front_n, back_n : float
        Target torque forces on the front and back bearings (N), > 0, ``front_n > back_n``
        (the thesis's 7725 and 4575 lbf, eqs. 9-6, 9-7).
    gauge_radius_m : float
        Bit (gauge) radius, the distance x_4 of the outermost contact point from the bit axis (m), > 0.
    r1_m : float, default 1 inch
        Smallest contact-point distance from the cone axis (m); it cancels from the forces.
    cones : int, default 3
        Number of cones sharing the bit torque, >= 1.
    """
    ratio = check_positive("front_n", front_n) / check_positive("back_n", back_n)
    R = check_positive("gauge_radius_m", gauge_radius_m)
    if ratio <= 1.0:
        raise ValueError(f"front_n / back_n = {ratio:.4g}; allowed: > 1 (the front points are nearer the cone axis)")
    f = lambda d: (1 + 1 / (1 + d)) / (1 / (1 + 2 * d) + 1 / (1 + 3 * d)) - ratio
    hi = 1e6
    if f(hi) < 0:
        raise ValueError(f"front_n / back_n = {ratio:.4g} is above what four points can give ({f(hi) + ratio:.4g})")
    d = scipy.optimize.brentq(f, 1e-12, hi, xtol=1e-14)

    def g(x1):
        geo = TorqueGeometry(x1, R, r1_m, d)
        return torque_split(bit_torque_nm, geo.r_m, geo.x_m, cones).front_n - front_n

    lo_x = 1e-6 * R
    if g(lo_x) < 0 or g(R) > 0:
        raise ValueError(f"no contact line inside the bit radius {R:g} m gives front_n = {front_n:g} N with "
                         f"bit_torque_nm = {bit_torque_nm:g} shared by {cones} cones")
    x1 = scipy.optimize.brentq(g, lo_x, R, xtol=1e-14)
    return TorqueGeometry(float(x1), R, r1_m, float(d))


@dataclass(frozen=True)
class BearingLoads(Record):
    """Radial and axial load on one bearing, eqs. (9-8)..(9-11) (:func:`combine`; a :class:`bitlab.records.Record`).

    Parameters
    ----------
    radial_n : float
        Radial load, N.
    axial_n : float
        Axial load, N.
    """

    radial_n: float
    axial_n: float


def combine(wob: WobSplit, torque_force_n: float) -> BearingLoads:
    """Eqs. (9-8)..(9-11): radial = sqrt(WOB radial^2 + torque force^2), axial = WOB axial (N).

    Parameters
    ----------
    wob : WobSplit
        Weight-on-bit share of one bearing, eqs. (9-1)..(9-3) (radial and axial components in N).
    torque_force_n : float
        Rotary-torque force on the bearing, eq. (9-6) or (9-7) (N), >= 0.
    """
    t = check_real("torque_force_n", torque_force_n, lo=0.0)
    return BearingLoads(float(np.hypot(wob.radial_n, t)), wob.axial_n)
