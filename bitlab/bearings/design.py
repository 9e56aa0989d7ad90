"""The thesis's two cone bearings and a design search beyond its trial and error (section 8.5).

:func:`thesis_bearings` builds Table 8-4's back and front bearings; :func:`thesis_loads`
the loads of eqs. (9-8)..(9-11) from Table 8-1 with bitlab's load model.

Design search. Variables per bearing: mean diameter, cone angle, roller angle (cup =
cone + roller angle), roller length, small-end roller diameter; the roller count is the
largest that fits. Assumed cone-cavity limit (the insert holes bound the cavity, section
8.5, and the thesis's designs were found against it): each bearing's envelope radius d'_max
may not exceed that of the thesis's design, and the two roller lengths together may not
exceed the thesis's 1.8 inch. Constraints: static safety factor >= ``min_safety`` for both,
back life >= the 200-hour requirement. Objective: the front bearing's L10 life (ISO 281).
Solved with :func:`scipy.optimize.differential_evolution` and the constraints as a
``NonlinearConstraint`` (feasibility rules, no penalty).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from . import cone_loads
from .rating import ISO, RatingAssumptions, TaperedRollerBearing
from ..checks import check_positive
from ..data import bearing_load_equations, bit_specification, load_table
from ..defaults import BEARING_BIT_RPM, REQUIRED_LIFE_H
from ..units import ftlbf_to_nm, inch_to_m, lbf_to_n

__all__ = ["BOUNDS_BACK", "BOUNDS_FRONT", "DesignResult", "REQUIRED_HOURS", "THESIS_BIT_RPM", "design_search",
           "thesis_bearings", "thesis_loads"]

REQUIRED_HOURS = REQUIRED_LIFE_H      #: section 8.2 (from :mod:`bitlab.defaults`)
THESIS_BIT_RPM = BEARING_BIT_RPM      #: Table 8-5 (from :mod:`bitlab.defaults`)


def thesis_bearings(assumptions: RatingAssumptions = ISO) -> dict:
    """Table 8-4's bearings as :class:`TaperedRollerBearing` (SI), keyed "back" and "front"."""
    df = load_table("8-4")
    out = {}
    for r in df.itertuples():
        out[r.bearing] = TaperedRollerBearing(inch_to_m(r.mean_diameter_in), float(r.cone_angle_deg),
                                              float(r.cup_angle_deg), inch_to_m(r.roller_length_in),
                                              inch_to_m(r.roller_min_diameter_in), int(r.rollers), 1, assumptions,
                                              r.bearing)
    return out


def thesis_loads(wob_lbf: float | None = None, torque_ftlbf: float | None = None, geometry=None) -> dict:
    """Radial and axial loads (N) on the back and front bearings (eqs. 9-8..9-11).

    ``wob_lbf`` and ``torque_ftlbf`` default to the maxima of Table 8-1 (53,125 lbf, 15,300 ft-lbf);
    ``geometry`` is a :class:`bitlab.bearings.cone_loads.TorqueGeometry`, by default the one fitted to
    the thesis's 7725 / 4575 lbf of eqs. (9-6), (9-7) at the maximum torque.
    """
    wob_lbf = bit_specification("total_wob_per_bit") if wob_lbf is None else wob_lbf
    torque_ftlbf = bit_specification("rotary_torque") if torque_ftlbf is None else torque_ftlbf
    wob = cone_loads.wob_split(lbf_to_n(wob_lbf))
    if geometry is None:
        eq = bearing_load_equations()["value_lbf"]
        geometry = cone_loads.fit_torque_geometry(ftlbf_to_nm(bit_specification("rotary_torque")),
                                                  lbf_to_n(eq["9-6"]), lbf_to_n(eq["9-7"]),
                                                  inch_to_m(bit_specification("bit_diameter") / 2))
    t = cone_loads.torque_split(ftlbf_to_nm(torque_ftlbf), geometry.r_m, geometry.x_m)
    return {"back": cone_loads.combine(wob, t.back_n), "front": cone_loads.combine(wob, t.front_n)}


def _make(x, assumptions):
    dm, ai, ar, l, dmin = x
    return TaperedRollerBearing(inch_to_m(dm), ai, ai + ar, inch_to_m(l), inch_to_m(dmin), 1, 1, assumptions)


def _with_max_rollers(b: TaperedRollerBearing) -> TaperedRollerBearing:
    return TaperedRollerBearing(b.mean_diameter_m, b.cone_angle_deg, b.cup_angle_deg, b.roller_length_m,
                                b.roller_min_diameter_m, b.max_rollers, b.rows, b.assumptions, b.name)


@dataclass(frozen=True)
class DesignResult:
    """Result of :func:`design_search`: both bearings, their lives (h at Table 8-5's speed) and S0."""

    back: TaperedRollerBearing
    front: TaperedRollerBearing
    front_life_h: float
    back_life_h: float
    front_s0: float
    back_s0: float
    min_safety: float


# bounds in inch and degrees: mean diameter, cone angle, roller angle, roller length, small roller diameter
BOUNDS_FRONT = [(1.0, 2.5), (10.0, 30.0), (0.5, 6.0), (0.3, 1.5), (0.2, 0.8)]
BOUNDS_BACK = [(2.0, 3.5), (10.0, 30.0), (0.5, 6.0), (0.3, 1.5), (0.2, 0.8)]


def _tick(bar):
    """Advance ``bar`` by one; returns None so differential evolution never reads it as "stop"."""
    bar.update(1)


def design_search(min_safety: float = 1.0, seed: int = 0, maxiter: int = 150, popsize: int = 20,
                  assumptions: RatingAssumptions = ISO, loads=None, total_length_in: float = 1.8) -> DesignResult:
    """Maximise the front bearing's life under the cavity limit (module docstring)."""
    s_min = check_positive("min_safety", min_safety)
    loads = loads or thesis_loads()
    ref = thesis_bearings(assumptions)
    env_lim = {k: ref[k].envelope_radius_max_m for k in ref}
    lf, lb = loads["front"], loads["back"]

    def build(x):
        try:
            f = _with_max_rollers(_make(x[:5], assumptions))
            b = _with_max_rollers(_make(x[5:], assumptions))
            return f, b
        except ValueError:
            return None

    def objective(x):
        fb = build(x)
        if fb is None:
            return 10.0
        f, _ = fb
        return -np.log10(f.life_hours(lf.radial_n, lf.axial_n, THESIS_BIT_RPM))

    def constraints(x):
        fb = build(x)
        if fb is None:
            return -np.ones(5)
        f, b = fb
        return np.array([f.static_safety_factor(lf.radial_n, lf.axial_n) - s_min,
                         b.static_safety_factor(lb.radial_n, lb.axial_n) - s_min,
                         (total_length_in - x[3] - x[8]) / total_length_in,
                         (env_lim["front"] - f.envelope_radius_max_m) / env_lim["front"],
                         (env_lim["back"] - b.envelope_radius_max_m) / env_lim["back"]]) \
            if b.life_hours(lb.radial_n, lb.axial_n, THESIS_BIT_RPM) >= REQUIRED_HOURS else -np.ones(5)

    nlc = scipy.optimize.NonlinearConstraint(constraints, 0.0, np.inf)
    from ..progress import progress
    with progress(total=maxiter, desc=f"design search, S0 >= {s_min:g}", unit="gen") as bar:
        res = scipy.optimize.differential_evolution(objective, BOUNDS_FRONT + BOUNDS_BACK, constraints=(nlc,),
                                                    seed=seed, maxiter=maxiter, popsize=popsize, tol=1e-8,
                                                    polish=False, callback=lambda *a, **k: _tick(bar))
    f, b = build(res.x)
    return DesignResult(b, f, f.life_hours(lf.radial_n, lf.axial_n, THESIS_BIT_RPM),
                        b.life_hours(lb.radial_n, lb.axial_n, THESIS_BIT_RPM),
                        f.static_safety_factor(lf.radial_n, lf.axial_n),
                        b.static_safety_factor(lb.radial_n, lb.axial_n), s_min)
