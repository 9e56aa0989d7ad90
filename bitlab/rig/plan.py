"""The experimental rig of chapter 10 as software: parts, a test-plan calculator and a virtual rig.

Test plan. One cone is pressed on the drum base by the hydraulic cylinder while the motor
turns it in pressurised water. To reproduce the field loads of chapter 8 the press force is
the weight on bit per cone (Table 8-1: 7,100-17,700 lbf), the cone speed is the field bit
speed times the cone-to-bit ratio (2, chapter 5), and the drum pressure is the seal's test
pressure. A zero-failure (success-run, "Weibayes") test of n cones, each run for t hours,
demonstrates an L10 life of L at confidence C when the Weibull slope is beta:

    t = L (ln(1 - C) / (n ln 0.9))^(1/beta).

Running at a press force k times the field load shortens it by k^(10/3) (the life relation
L ~ P^(-10/3), eq. 8-5), if the failure mode stays the same.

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

from ..fe.drillstring import Drillstring, RigidBody, Segment, STEEL
from ..units import INCH_M, lbf_to_n, n_to_lbf, pa_to_psi, psi_to_pa
from ..checks import check_int, check_positive, check_real
from ..records import Record

__all__ = ["demonstrated_confidence", "LIFE_EXPONENT", "rig_structure", "success_run_hours", "test_plan",
           "TestPlan", "WEIBULL_SLOPE_BEARINGS"]

WEIBULL_SLOPE_BEARINGS = 1.5
LIFE_EXPONENT = 10.0 / 3.0


def success_run_hours(target_l10_h: float, n_units: int, confidence: float,
                      weibull_slope: float = WEIBULL_SLOPE_BEARINGS) -> float:
    """Test time per unit (h) for a zero-failure test of ``n_units`` to demonstrate L10 >= ``target_l10_h``."""
    L = check_positive("target_l10_h", target_l10_h)
    n = check_int("n_units", n_units, lo=1)
    c = check_real("confidence", confidence, lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    b = check_positive("weibull_slope", weibull_slope)
    return float(L * (np.log(1.0 - c) / (n * np.log(0.9))) ** (1.0 / b))


def demonstrated_confidence(test_hours: float, target_l10_h: float, n_units: int,
                            weibull_slope: float = WEIBULL_SLOPE_BEARINGS) -> float:
    """Confidence that L10 >= target after ``n_units`` ran ``test_hours`` each without a failure."""
    t = check_positive("test_hours", test_hours)
    L = check_positive("target_l10_h", target_l10_h)
    n = check_int("n_units", n_units, lo=1)
    b = check_positive("weibull_slope", weibull_slope)
    return float(1.0 - np.exp(n * (t / L) ** b * np.log(0.9)))


@dataclass(frozen=True)
class TestPlan(Record):
    """The zero-failure bearing test of section 10.1 (a :class:`bitlab.records.Record`).

    Attributes
    ----------
    press_force_n : float
        Press force on the cone, N (Table 8-1's weight on the cone times ``load_factor``).
    cone_rpm : float
        Cone speed, rpm.
    drum_pressure_pa : float
        Pressure of the liquid above the cone, Pa.
    hours_per_cone : float
        Test hours of each cone without failure, h.
    n_cones, confidence, weibull_slope, load_factor : int, float, float, float
        Cones tested, demonstration confidence, Weibull slope of bearing life, press force / field force.
    """

    press_force_n: float
    cone_rpm: float
    drum_pressure_pa: float
    hours_per_cone: float
    n_cones: int
    confidence: float
    weibull_slope: float
    load_factor: float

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


def test_plan(n_cones: int = 4, confidence: float = 0.9, weibull_slope: float = WEIBULL_SLOPE_BEARINGS,
              target_l10_h: float = 200.0, bit_rpm: float = 110.0, cone_to_bit_ratio: float = 2.0,
              wob_per_cone_lbf: float = 17700.0, seal_pressure_psi: float = 500.0,
              load_factor: float = 1.0) -> TestPlan:
    """What the rig must apply, and for how long, to demonstrate the bearing's L10 life.

    ``wob_per_cone_lbf`` must lie in Table 8-1's range 7,100-17,700 lbf (a ``ValueError`` otherwise);
    ``load_factor`` >= 1 accelerates the test (press force x k, time / k^(10/3)).
    """
    wob = check_real("wob_per_cone_lbf", wob_per_cone_lbf, lo=7100.0, hi=17700.0)
    k = check_real("load_factor", load_factor, lo=1.0, hi=3.0)
    rpm = check_positive("bit_rpm", bit_rpm) * check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
    p = check_real("seal_pressure_psi", seal_pressure_psi, lo=0.0, hi=20000.0)
    hours = success_run_hours(target_l10_h, n_cones, confidence, weibull_slope) / k**LIFE_EXPONENT
    return TestPlan(lbf_to_n(wob) * k, rpm, psi_to_pa(p), hours, n_cones, confidence, weibull_slope, k)


def rig_structure(column_length_m: float = 1.2, lumped_mass_kg: float = 25.0, n_elements: int = 12) -> Drillstring:
    """Axial FE model of the rig's pressing column (module docstring): 3 1/2 inch schedule-40 pipe, clamped at
    the cylinder head, the cone assembly as a lumped mass where the inserts strike."""
    L = check_positive("column_length_m", column_length_m)
    m = check_positive("lumped_mass_kg", lumped_mass_kg)
    n = check_int("n_elements", n_elements, lo=2)
    od = 4.0 * INCH_M
    idd = od - 2 * 0.226 * INCH_M
    seg = Segment(L, od, idd, n, STEEL, 0.0, "3 1/2 inch pipe")
    return Drillstring((seg,), (), "clamped", (RigidBody(L, mass_kg=m, polar_inertia_kgm2=0.05, name="cone"),),
                       name="virtual rig column")
