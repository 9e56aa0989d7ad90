"""The experimental rig of chapter 10 as software: parts, a test-plan calculator and a virtual rig.

Test plan. One cone is pressed on the drum base by the hydraulic cylinder while the motor
turns it in pressurised water. The cone speed is the field bit speed times the cone-to-bit
ratio (2, chapter 5), and the drum pressure is the seal's test pressure.

Press force. The press reproduces the weight on bit (eqs. 9-1..9-3), but not the rotary
torque's forces on the bearings (eqs. 9-6, 9-7), which add to the field's radial loads
(eqs. 9-8, 9-10). Pressed with the field's weight per cone alone (17,700 lbf), each bearing
carries 7,337 lbf radially against 10,656 lbf (front) and 8,649 lbf (back) in the field, so
the rig would give the front bearing 3.47 times and the back 1.73 times its field life and
the test would prove too little. :func:`press_equivalence` compares the two per bearing with
ISO 281's equivalent load P (eq. 8-9); the press force that reproduces the field's P on the
governing bearing (the one with the largest ratio, the front) is the field weight per cone
times the *matching factor* P_field / P_press (1.45 at Table 8-1's maximum WOB and torque).
:func:`test_plan` presses with that force times ``load_factor``.

Duration. A zero-failure (success-run, "Weibayes") test of n cones, each run for t hours,
demonstrates an L10 life of L at confidence C when the Weibull slope is beta:

    t = L (ln(1 - C) / (n ln 0.9))^(1/beta).

Running at ``load_factor`` k times the field-matching press force shortens it by k^(10/3)
(the life relation L ~ P^(-10/3), eq. 8-5), if the failure mode stays the same; k < 1
(e.g. the bare weight on bit) lengthens it accordingly.

Weibull slope. beta = 1.5 by default: the dispersion of rolling-bearing fatigue lives that
ISO 281's life-modification factor a1 (reliability) is built on; 1.1-1.5 is the range usually
quoted for rolling bearings. It is a parameter.

Virtual rig. :func:`rig_structure` models the rig's pressing column as an axial FE model:
the 3 1/2 inch steel pipe of Table 10-1 (schedule 40: 4.0 in outside, 0.226 in wall), 1.2 m
long (assumed), clamped at the cylinder head, with the cone, hooking arm and shafts as a lumped
mass at the bottom. The cone's inserts strike the drum base once per cone revolution each,
so the same impulse-train model as the drillstring drives it (:mod:`bitlab.rig.records`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bearings import cone_loads
from ..bearings.design import thesis_bearings, thesis_loads
from ..bearings.formulas import equivalent_dynamic_load_n
from .. import data
from ..defaults import BEARING_BIT_RPM, DEFAULT_CONE_TO_BIT_RATIO, LIFE_EXPONENT_ROLLER, REQUIRED_LIFE_H
from ..fe.drillstring import Drillstring, RigidBody, Segment, STEEL
from ..units import INCH_M, lbf_to_n, n_to_lbf, pa_to_psi, psi_to_pa
from ..checks import check_int, check_positive, check_real
from ..records import Record, plot_axes

__all__ = ["WEIBULL_SLOPE_BEARINGS", "LIFE_EXPONENT", "WOB_PER_CONE_RANGE_LBF", "TORQUE_RANGE_FTLBF", "success_run_hours", "demonstrated_confidence",
           "PressEquivalence", "press_equivalence", "TestPlan", "test_plan", "rig_structure"]

WEIBULL_SLOPE_BEARINGS = 1.5
LIFE_EXPONENT = float(LIFE_EXPONENT_ROLLER)  #: roller-bearing life exponent (Table 8-2, from data)
#: Table 8-1's weight on bit per cone, (low, high), lbf: 7,100 and 17,700 (``data/thesis/table_8-1_*.csv``).
WOB_PER_CONE_RANGE_LBF = (data.bit_specification("total_wob_per_cone", "low"),
                          data.bit_specification("total_wob_per_cone", "high"))
#: Table 8-1's rotary torque, (low, high), ft-lbf: 7,500 and 15,300.
TORQUE_RANGE_FTLBF = (data.bit_specification("rotary_torque", "low"), data.bit_specification("rotary_torque", "high"))
_WOB_LO, _WOB_HI = WOB_PER_CONE_RANGE_LBF
_TORQUE_LO, _TORQUE_HI = TORQUE_RANGE_FTLBF


def success_run_hours(target_l10_h: float, n_units: int, confidence: float,
                      weibull_slope: float = WEIBULL_SLOPE_BEARINGS) -> float:
    """Test time per unit (h) for a zero-failure test of ``n_units`` to demonstrate L10 >= ``target_l10_h``.

    Parameters
    ----------
    target_l10_h : float
        L10 life to demonstrate (h), > 0.
    n_units : int
        Units tested without a failure, >= 1.
    confidence : float
        Confidence level, in (0, 1).
    weibull_slope : float, default 1.5
        Weibull slope b of the bearings' lives, > 0.
    """
    L = check_positive("target_l10_h", target_l10_h)
    n = check_int("n_units", n_units, lo=1)
    c = check_real("confidence", confidence, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    b = check_positive("weibull_slope", weibull_slope)
    return float(L * (np.log(1.0 - c) / (n * np.log(0.9))) ** (1.0 / b))


def demonstrated_confidence(test_hours: float, target_l10_h: float, n_units: int,
                            weibull_slope: float = WEIBULL_SLOPE_BEARINGS) -> float:
    """Confidence that L10 >= target after ``n_units`` ran ``test_hours`` each without a failure.

    Parameters
    ----------
    test_hours : float
        Test time per unit (h), > 0.
    target_l10_h : float
        L10 life to demonstrate (h), > 0.
    n_units : int
        Units tested without a failure, >= 1.
    weibull_slope : float, default 1.5
        Weibull slope b, > 0.
    """
    t = check_positive("test_hours", test_hours)
    L = check_positive("target_l10_h", target_l10_h)
    n = check_int("n_units", n_units, lo=1)
    b = check_positive("weibull_slope", weibull_slope)
    return float(1.0 - np.exp(n * (t / L) ** b * np.log(0.9)))


@dataclass(frozen=True)
class PressEquivalence(Record):
    """Bearing loads of the rig's press against the field's (N), per bearing ("front", "back").

    ``press`` and ``field`` map each bearing to its :class:`bitlab.bearings.cone_loads.BearingLoads`;
    ``press_p_n`` and ``field_p_n`` to ISO 281's equivalent dynamic load P (eq. 8-9) at the bearing's
    contact angle.

    Parameters
    ----------
    press_force_n : float
        Press force on the cone, N.
    press : dict
        {bearing: :class:`bitlab.bearings.cone_loads.BearingLoads`} under the press.
    field : dict
        {bearing: :class:`bitlab.bearings.cone_loads.BearingLoads`} in the field.
    press_p_n : dict
        {bearing: ISO 281's equivalent dynamic load P (eq. 8-9), N} under the press.
    field_p_n : dict
        {bearing: P, N} in the field.
    """

    press_force_n: float
    press: dict
    field: dict
    press_p_n: dict
    field_p_n: dict

    @classmethod
    def from_dict(cls, data: dict) -> "PressEquivalence":
        """Rebuild from :meth:`to_dict`'s dict, the loads as :class:`bitlab.bearings.cone_loads.BearingLoads`.

        Parameters
        ----------
        data : dict
            Keys as :meth:`to_dict` writes them.

        Returns
        -------
        PressEquivalence
        """
        out = super().from_dict(data)
        for name in ("press", "field"):
            if not isinstance(getattr(out, name), dict):
                raise ValueError(f"data['{name}'] = {getattr(out, name)!r} is not a dict; allowed: {{bearing: loads}}")
            loads = {k: v if isinstance(v, cone_loads.BearingLoads) else cone_loads.BearingLoads.from_dict(v)
                     for k, v in getattr(out, name).items()}
            object.__setattr__(out, name, loads)
        return out

    @property
    def matching_factors(self) -> dict:
        """Press force multiplier that gives each bearing its field P (P is linear in the press force)."""
        return {k: self.field_p_n[k] / self.press_p_n[k] for k in self.field_p_n}

    @property
    def life_ratios(self) -> dict:
        """Life in the rig / life in the field, (P_field / P_press)^(10/3), per bearing."""
        return {k: v**LIFE_EXPONENT for k, v in self.matching_factors.items()}

    @property
    def governing_bearing(self) -> str:
        """The bearing the press under-loads most (the largest matching factor)."""
        f = self.matching_factors
        return max(f, key=f.get)


def press_equivalence(press_force_lbf: float = _WOB_HI, wob_per_cone_lbf: float = _WOB_HI,
                      torque_ftlbf: float = _TORQUE_HI) -> PressEquivalence:
    """The rig's press loads (the press force per cone shared by its two bearings, eqs. 9-1..9-3) against the
    field's at ``wob_per_cone_lbf`` and rotary torque ``torque_ftlbf`` (eqs. 9-8..9-11, bitlab's cone geometry),
    for Table 8-4's bearings. Ranges: Table 8-1 (WOB 7,100-17,700 lbf per cone, torque 7,500-15,300 ft-lbf);
    the press force in (0, 60,000] lbf. The defaults are Table 8-1's maxima, read from ``data/thesis/``
    (:data:`WOB_PER_CONE_RANGE_LBF`, :data:`TORQUE_RANGE_FTLBF`).

    Parameters
    ----------
    press_force_lbf : float
        Force of the rig's press on the cone, lbf.
    wob_per_cone_lbf : float
        The field's weight on bit per cone, lbf.
    torque_ftlbf : float
        The field's rotary torque, ft-lbf.

    Examples
    --------
    >>> eq = press_equivalence()
    >>> round(eq.matching_factors["front"], 3), eq.governing_bearing
    (1.452, 'front')
    """
    press = check_real("press_force_lbf", press_force_lbf, lo=0.0, hi=60000.0, lo_open=True)
    wob = check_real("wob_per_cone_lbf", wob_per_cone_lbf, lo=_WOB_LO, hi=_WOB_HI)
    torque = check_real("torque_ftlbf", torque_ftlbf, lo=_TORQUE_LO, hi=_TORQUE_HI)
    field = thesis_loads(3.0 * wob, torque)
    split = cone_loads.wob_split(lbf_to_n(3.0 * press))
    on_press = cone_loads.combine(split, 0.0)
    angles = {k: b.contact_angle_deg for k, b in thesis_bearings().items()}
    press_loads = {k: on_press for k in field}
    p_press = {k: equivalent_dynamic_load_n(on_press.radial_n, on_press.axial_n, angles[k]) for k in field}
    p_field = {k: equivalent_dynamic_load_n(field[k].radial_n, field[k].axial_n, angles[k]) for k in field}
    return PressEquivalence(lbf_to_n(press), press_loads, field, p_press, p_field)


@dataclass(frozen=True)
class TestPlan(Record):
    """What the rig applies and for how long (section 10.1; a :class:`bitlab.records.Record`).

    ``press_force_n`` = ``matching_factor`` x ``load_factor`` x the field weight per cone;
    ``hours_per_cone`` demonstrates the target L10 of the governing bearing; ``life_ratios`` = life in the
    rig / life in the field per bearing at that press force.

    Attributes
    ----------
    press_force_n : float
        Press force on the cone, N.
    cone_rpm : float
        Cone speed, rpm.
    drum_pressure_pa : float
        Pressure of the liquid above the cone, Pa.
    hours_per_cone : float
        Test hours of each cone without failure, h.
    n_cones, confidence, weibull_slope, load_factor : int, float, float, float
        Cones tested, demonstration confidence, Weibull slope of bearing life, extra press factor.
    matching_factor : float
        Press force / field weight per cone that gives the governing bearing its field load.
    governing_bearing : str
        "front" or "back".
    life_ratios : dict
        Life in the rig / life in the field, per bearing.
    """

    press_force_n: float
    cone_rpm: float
    drum_pressure_pa: float
    hours_per_cone: float
    n_cones: int
    confidence: float
    weibull_slope: float
    load_factor: float
    matching_factor: float = 1.0
    governing_bearing: str = "front"
    life_ratios: dict = None

    @property
    def press_force_lbf(self) -> float:
        """Press force, lbf."""
        return n_to_lbf(self.press_force_n)

    @property
    def drum_pressure_psi(self) -> float:
        """Drum pressure, psi."""
        return pa_to_psi(self.drum_pressure_pa)

    @property
    def cone_hours(self) -> float:
        """Test hours of all cones together, h."""
        return self.hours_per_cone * self.n_cones

    @property
    def cone_revolutions(self) -> float:
        """Cone revolutions of each cone during its test."""
        return self.hours_per_cone * 60.0 * self.cone_rpm

    def plot(self, ax=None):
        """Test hours per cone against the number of cones tested for the same demonstration (a zero-failure
        test: hours scale as cones^(-1 / Weibull slope), :func:`success_run_hours`), this plan marked.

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
        cones = np.arange(1, max(2 * self.n_cones, 8) + 1)
        ax.plot(cones, self.hours_per_cone * (self.n_cones / cones) ** (1.0 / self.weibull_slope), "o-", ms=3,
                label=f"confidence {self.confidence:g}, Weibull slope {self.weibull_slope:g}")
        ax.plot([self.n_cones], [self.hours_per_cone], "s", color="C3", label=f"this plan: {self.n_cones} cones")
        ax.set(xlabel="cones tested without a failure", ylabel="test hours per cone (h)",
               title=f"press force {self.press_force_n / 1e3:.1f} kN at {self.cone_rpm:g} rpm")
        ax.legend(loc="upper right")
        return ax


def test_plan(n_cones: int = 4, confidence: float = 0.9, weibull_slope: float = WEIBULL_SLOPE_BEARINGS,
              target_l10_h: float = REQUIRED_LIFE_H, bit_rpm: float = BEARING_BIT_RPM,
              cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, wob_per_cone_lbf: float = _WOB_HI,
              seal_pressure_psi: float = 500.0, load_factor: float = 1.0, torque_ftlbf: float = _TORQUE_HI) -> TestPlan:
    """What the rig must apply, and for how long, to demonstrate the bearings' L10 life (module docstring).

    ``wob_per_cone_lbf`` and ``torque_ftlbf`` are the field's (Table 8-1 ranges 7,100-17,700 lbf and
    7,500-15,300 ft-lbf; a ``ValueError`` otherwise). The press force is the one that gives the governing
    bearing its field equivalent load (the weight per cone times :attr:`PressEquivalence.matching_factors`),
    times ``load_factor`` in [0.5, 3]: k > 1 accelerates the test (time / k^(10/3)), k < 1 slows it.

    Parameters
    ----------
    n_cones : int, default 4
        Cones tested without a failure.
    confidence : float, default 0.9
        Confidence of the demonstration, in (0, 1).
    weibull_slope : float, default 1.5
        Weibull slope b, > 0.
    target_l10_h : float, default 200
        L10 life to demonstrate (h) (section 8.2's requirement).
    bit_rpm : float, default 110
        Field bit speed (rpm = rev/min), > 0 (Table 8-5).
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution (chapter 5).
    wob_per_cone_lbf : float, default 17,700
        Field weight on bit per cone (lbf), Table 8-1 range 7,100-17,700.
    seal_pressure_psi : float, default 500
        Drum (seal test) pressure (psi), 0..20,000.
    load_factor : float, default 1
        Press-force factor k, in [0.5, 3] (test time / k^(10/3)).
    torque_ftlbf : float, default 15,300
        Field rotary torque (ft lbf), Table 8-1 range 7,500-15,300.
    """
    wob = check_real("wob_per_cone_lbf", wob_per_cone_lbf, lo=_WOB_LO, hi=_WOB_HI)
    k = check_real("load_factor", load_factor, lo=0.5, hi=3.0)
    rpm = check_positive("bit_rpm", bit_rpm) * check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
    p = check_real("seal_pressure_psi", seal_pressure_psi, lo=0.0, hi=20000.0)
    n_cones = check_int("n_cones", n_cones, lo=1)      # named as the caller wrote it, not as n_units
    demo = success_run_hours(target_l10_h, n_cones, confidence, weibull_slope)
    eq = press_equivalence(wob, wob, torque_ftlbf)
    gov = eq.governing_bearing
    m = eq.matching_factors[gov]
    planned = press_equivalence(wob * m * k, wob, torque_ftlbf)
    hours = demo / k**LIFE_EXPONENT
    return TestPlan(lbf_to_n(wob * m * k), rpm, psi_to_pa(p), hours, n_cones, confidence, weibull_slope, k, m, gov,
                    planned.life_ratios)


def rig_structure(column_length_m: float = 1.2, lumped_mass_kg: float = 25.0, n_elements: int = 12) -> Drillstring:
    """Axial FE model of the rig's pressing column (module docstring): 3 1/2 inch schedule-40 pipe, clamped at
    the cylinder head, the cone assembly as a lumped mass where the inserts strike.

    Parameters
    ----------
    column_length_m : float, default 1.2
        Length of the pressing column (m), > 0.
    lumped_mass_kg : float, default 25
        Mass of the cone assembly at the struck end (kg), > 0.
    n_elements : int, default 12
        Finite elements along the column, >= 2.
    """
    L = check_positive("column_length_m", column_length_m)
    m = check_positive("lumped_mass_kg", lumped_mass_kg)
    n = check_int("n_elements", n_elements, lo=2)
    od = 4.0 * INCH_M
    idd = od - 2 * 0.226 * INCH_M
    seg = Segment(L, od, idd, n, STEEL, 0.0, "3 1/2 inch pipe")
    return Drillstring((seg,), (), "clamped", (RigidBody(L, mass_kg=m, polar_inertia_kgm2=0.05, name="cone"),),
                       name="virtual rig column")
