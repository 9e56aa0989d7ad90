"""The thesis's two cone bearings and a design search beyond its trial and error (section 8.5).

:func:`thesis_bearings` builds Table 8-4's back and front bearings; :func:`thesis_loads`
the loads of eqs. (9-8)..(9-11) from Table 8-1 with bitlab's load model.

Design search. Variables per bearing: mean diameter, cone angle, roller angle (cup =
cone + roller angle), roller length, small-end roller diameter; the roller count is the
largest that leaves room for a cage between neighbouring rollers: a clearance of at least
the cage web at both roller ends (:func:`bitlab.bearings.cages.max_rollers_with_web`). The
default web is the wall of the thicker of chapter 9's two cages, the moulded glass-fibre one
of Table 9-3 (0.1 in; the stamped steel cage's sheet is 0.0209 in): a cage bar cannot be
thinner than the wall it is made of, and the thesis's own back bearing, designed for these
cages, leaves 0.115 in between its 14 rollers. Assumed cone-cavity limit (the insert holes bound the cavity, section
8.5, and the thesis's designs were found against it): each bearing's envelope radius d'_max
may not exceed that of the thesis's design, and the two roller lengths together may not
exceed the thesis's (the sum of Table 8-4's, 1.8 inch). Constraints: static safety factor >= ``min_safety`` for both,
back life >= the 200-hour requirement. Objective: the front bearing's L10 life (ISO 281).
Solved with :func:`scipy.optimize.differential_evolution` and the constraints as a
``NonlinearConstraint`` (feasibility rules, no penalty).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from . import cone_loads
from .cages import DEFAULT_CAGE, cage_wall_thickness_m, max_rollers_with_web
from .rating import ISO, RatingAssumptions, TaperedRollerBearing
from ..checks import check_nonnegative, check_positive, check_seed
from ..data import bearing_load_equations, bit_specification, load_table
from ..defaults import BEARING_BIT_RPM, REQUIRED_LIFE_H
from ..records import Record, flat_fields, plot_axes
from ..units import ftlbf_to_nm, inch_to_m, lbf_to_n

__all__ = ["BOUNDS_BACK", "BOUNDS_FRONT", "DEFAULT_CAGE", "DesignResult", "REQUIRED_HOURS", "THESIS_BIT_RPM",
           "cage_wall_thickness_m", "design_search", "thesis_bearings", "thesis_loads", "thesis_torque_geometry",
           "thesis_total_roller_length_in"]

REQUIRED_HOURS = REQUIRED_LIFE_H      #: section 8.2 (from :mod:`bitlab.defaults`)
THESIS_BIT_RPM = BEARING_BIT_RPM      #: Table 8-5 (from :mod:`bitlab.defaults`)


def thesis_bearings(assumptions: RatingAssumptions = ISO) -> dict:
    """Table 8-4's bearings as :class:`TaperedRollerBearing` (SI), keyed "back" and "front".

    Parameters
    ----------
    assumptions : RatingAssumptions, optional
        The reading of the ISO 281 / ISO 76 formulas the bearings are rated under (default: bitlab's).
    """
    df = load_table("8-4")
    out = {}
    for r in df.itertuples():
        out[r.bearing] = TaperedRollerBearing(inch_to_m(r.mean_diameter_in), float(r.cone_angle_deg),
                                              float(r.cup_angle_deg), inch_to_m(r.roller_length_in),
                                              inch_to_m(r.roller_min_diameter_in), int(r.rollers), 1, assumptions,
                                              r.bearing)
    return out


def thesis_total_roller_length_in() -> float:
    """The sum of Table 8-4's two roller lengths l_t, inch: the design search's limit on the roller lengths."""
    return round(float(load_table("8-4")["roller_length_in"].sum()), 9)   # to the transcription's precision


def thesis_loads(wob_lbf: float | None = None, torque_ftlbf: float | None = None, geometry=None) -> dict:
    """Radial and axial loads (N) on the back and front bearings (eqs. 9-8..9-11).

    ``wob_lbf`` and ``torque_ftlbf`` default to the maxima of Table 8-1 (53,125 lbf, 15,300 ft-lbf);
    ``geometry`` is a :class:`bitlab.bearings.cone_loads.TorqueGeometry`, by default the one fitted to
    the thesis's 7725 / 4575 lbf of eqs. (9-6), (9-7) at the maximum torque.

    Parameters
    ----------
    wob_lbf : float, optional
        Total weight on the bit, shared by its three cones (lbf); default Table 8-1's maximum.
    torque_ftlbf : float, optional
        Rotary torque (ft lbf); default Table 8-1's maximum.
    geometry : TorqueGeometry, optional
        Contact-point geometry of eqs. (9-4)..(9-7); default the one fitted to eqs. (9-6), (9-7).
    """
    wob_lbf = bit_specification("total_wob_per_bit") if wob_lbf is None else wob_lbf
    torque_ftlbf = bit_specification("rotary_torque") if torque_ftlbf is None else torque_ftlbf
    wob = cone_loads.wob_split(lbf_to_n(wob_lbf))
    geometry = thesis_torque_geometry() if geometry is None else geometry
    t = cone_loads.torque_split(ftlbf_to_nm(torque_ftlbf), geometry.r_m, geometry.x_m)
    return {"back": cone_loads.combine(wob, t.back_n), "front": cone_loads.combine(wob, t.front_n)}


def thesis_torque_geometry():
    """The cone geometry fitted to the thesis's torque split (eqs. 9-6, 9-7; figure 8-3 is missing).

    The point-force positions that give the printed 7725 lbf (front) and 4575 lbf (back) at Table 8-1's
    maximum torque (15,300 ft-lbf) on the 10 5/8 inch bit, all read from ``data/thesis/``.

    Returns
    -------
    TorqueGeometry
        :class:`bitlab.bearings.cone_loads.TorqueGeometry`, SI (m).
    """
    eq = bearing_load_equations()["value_lbf"]
    return cone_loads.fit_torque_geometry(ftlbf_to_nm(bit_specification("rotary_torque")),
                                          lbf_to_n(eq["9-6"]), lbf_to_n(eq["9-7"]),
                                          inch_to_m(bit_specification("bit_diameter") / 2))


def _make(x, assumptions):
    dm, ai, ar, l, dmin = x
    return TaperedRollerBearing(inch_to_m(dm), ai, ai + ar, inch_to_m(l), inch_to_m(dmin), 1, 1, assumptions)


def _with_max_rollers(b: TaperedRollerBearing, web_m: float) -> TaperedRollerBearing:
    z = max_rollers_with_web(b, web_m)
    if z < 2:
        raise ValueError("no room for two rollers and the cage")
    return b.with_rollers(z)


@dataclass(frozen=True)
class DesignResult(Record):
    """Result of :func:`design_search`: both bearings, their lives (h at Table 8-5's speed) and S0.

    A :class:`bitlab.records.Record` (the bearings as nested dicts, SI): one table row per bearing, a plot of
    their lives and safety factors, a JSON file.

    Parameters
    ----------
    back : TaperedRollerBearing
        The back bearing.
    front : TaperedRollerBearing
        The front bearing.
    front_life_h : float
        Life of the front bearing, h at Table 8-5's speed.
    back_life_h : float
        Life of the back bearing, h at Table 8-5's speed.
    front_s0 : float
        Static safety factor of the front bearing (-).
    back_s0 : float
        Static safety factor of the back bearing (-).
    min_safety : float
        The required static safety factor of the search (-).
    cage_web_m : float, default 0
        Room left for the cage web, m.
    seed : int, default 0
        Seed of the design search.
    """

    back: TaperedRollerBearing
    front: TaperedRollerBearing
    front_life_h: float
    back_life_h: float
    front_s0: float
    back_s0: float
    min_safety: float
    cage_web_m: float = 0.0
    seed: int = 0

    def to_pandas(self):
        """One row per bearing (``front``, ``back``): ``life_h``, ``s0`` and the bearing's fields (SI).

        Returns
        -------
        pandas.DataFrame
            Indexed by bearing.
        """
        import pandas as pd
        rows = {name: {"life_h": life, "s0": s0, **flat_fields(b.to_dict())}
                for name, b, life, s0 in (("front", self.front, self.front_life_h, self.front_s0),
                                          ("back", self.back, self.back_life_h, self.back_s0))}
        return pd.DataFrame.from_dict(rows, orient="index").rename_axis("bearing")

    def plot(self, ax=None):
        """Both bearings' lives (h, log scale) against the required life, their S0 written on the bars.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        ax = plot_axes(ax)
        lives = [self.front_life_h, self.back_life_h]
        bars = ax.bar(["front", "back"], lives, color=["C0", "C1"])
        for bar, s0 in zip(bars, (self.front_s0, self.back_s0)):
            ax.annotate(f"S0 = {s0:.2f}", (bar.get_x() + bar.get_width() / 2, bar.get_height()), ha="center",
                        va="bottom", fontsize=8)
        ax.axhline(REQUIRED_LIFE_H, ls="--", color="k", lw=0.8, label=f"required life {REQUIRED_LIFE_H:g} h")
        ax.set(yscale="log", ylabel="L10 life (h)", title=f"design for S0 >= {self.min_safety:g}")
        ax.legend(loc="upper right")
        return ax


# bounds in inch and degrees: mean diameter, cone angle, roller angle, roller length, small roller diameter
BOUNDS_FRONT = [(1.0, 2.5), (10.0, 30.0), (0.5, 6.0), (0.3, 1.5), (0.2, 0.8)]
BOUNDS_BACK = [(2.0, 3.5), (10.0, 30.0), (0.5, 6.0), (0.3, 1.5), (0.2, 0.8)]


def _tick(bar):
    """Advance ``bar`` by one; returns None so differential evolution never reads it as "stop"."""
    bar.update(1)


def _evolve(objective, constraints, seed, maxiter, popsize, s_min):
    """Differential evolution over both bearings' variables, the constraints by feasibility rules."""
    from ..progress import progress
    nlc = scipy.optimize.NonlinearConstraint(constraints, 0.0, np.inf)
    with progress(total=maxiter, desc=f"design search, S0 >= {s_min:g}", unit="gen") as bar:
        return scipy.optimize.differential_evolution(objective, BOUNDS_FRONT + BOUNDS_BACK, constraints=(nlc,),
                                                     seed=seed, maxiter=maxiter, popsize=popsize, tol=1e-8,
                                                     polish=False, callback=lambda *a, **k: _tick(bar))


def design_search(min_safety: float = 1.0, seed: int = 0, maxiter: int = 150, popsize: int = 20,
                  assumptions: RatingAssumptions = ISO, loads=None, total_length_in: float | None = None,
                  cage_web_m: float | None = None) -> DesignResult:
    """Maximise the front bearing's life under the cavity limit and room for a cage (module docstring).

    ``cage_web_m``: least clearance between neighbouring rollers (m), default the wall of Table 9-3's
    moulded cage (0.1 in = 2.54 mm); 0 packs the rollers touching. ``total_length_in``: the two roller
    lengths' largest sum, inch; default :func:`thesis_total_roller_length_in` (Table 8-4).

    Parameters
    ----------
    min_safety : float, default 1
        Least static safety factor S_0 = C_0 / P_0 of both bearings, > 0.
    seed : int, default 0
        Seed of the differential evolution.
    maxiter, popsize : int, default 150, 20
        Generations and population-size multiplier of :func:`scipy.optimize.differential_evolution`.
    assumptions : RatingAssumptions, default ISO
        How the bearings are rated (:mod:`bitlab.bearings.rating`).
    loads : dict, optional
        ``{"front": BearingLoads, "back": BearingLoads}`` in N; default :func:`thesis_loads`.
    total_length_in : float, optional
        Largest sum of the two roller lengths (inch), > 0; default Table 8-4's sum.
    cage_web_m : float, optional
        Least clearance between neighbouring rollers (m), >= 0; default Table 9-3's moulded-cage wall.
    """
    s_min = check_positive("min_safety", min_safety)
    seed = check_seed("seed", seed)
    web = cage_wall_thickness_m() if cage_web_m is None else check_nonnegative("cage_web_m", cage_web_m)
    total_length_in = thesis_total_roller_length_in() if total_length_in is None else \
        check_positive("total_length_in", total_length_in)
    loads = loads or thesis_loads()
    ref = thesis_bearings(assumptions)
    env_lim = {k: ref[k].envelope_radius_max_m for k in ref}
    lf, lb = loads["front"], loads["back"]

    cache = {}

    def build(x):
        key = np.asarray(x, dtype=float).tobytes()
        if key not in cache:
            if len(cache) > 64:
                cache.clear()
            try:
                cache[key] = (_with_max_rollers(_make(x[:5], assumptions), web),
                              _with_max_rollers(_make(x[5:], assumptions), web))
            except ValueError:
                cache[key] = None
        return cache[key]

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

    res = _evolve(objective, constraints, seed, maxiter, popsize, s_min)
    if build(res.x) is None or not res.success and np.any(constraints(res.x) < 0):
        raise ValueError(f"min_safety = {s_min:g}: the search found no design that meets it within the envelope")
    f, b = build(res.x)
    return DesignResult(b, f, f.life_hours(lf.radial_n, lf.axial_n, THESIS_BIT_RPM),
                        b.life_hours(lb.radial_n, lb.axial_n, THESIS_BIT_RPM),
                        f.static_safety_factor(lf.radial_n, lf.axial_n),
                        b.static_safety_factor(lb.radial_n, lb.axial_n), s_min, web, seed)
