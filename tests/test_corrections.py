"""The five corrections of issue 14 to the bearing and rig chapters, checked against closed forms and the thesis."""
from __future__ import annotations

import numpy as np
import pytest

from bitlab.bearings import rating as br
from bitlab.bearings.cages import cage_wall_thickness_m, max_rollers_with_web, roller_clearance_m
from bitlab.bearings.design import design_search, thesis_bearings, thesis_loads
from bitlab.data import bearing_load_equations, load_table
from bitlab.rig import plan as rig
from bitlab.units import inch_to_m, lbf_to_n, n_to_lbf

EXP = 10.0 / 3.0


def test_press_leaves_out_the_torque_forces():
    """The press carries the WOB's share only: 17,700 / 2 sin(56 deg) = 7337 lbf radial per bearing, against the
    thesis's field loads of eqs. 9-8 and 9-10; life ratios (P_field / P_press)^(10/3)."""
    eqs = bearing_load_equations()["value_lbf"]
    eq = rig.press_equivalence(17700.0, 17700.0, 15300.0)
    press_radial = 17700.0 / 2 * np.sin(np.deg2rad(56.0))
    assert n_to_lbf(eq.press["front"].radial_n) == pytest.approx(press_radial, rel=1e-9)
    assert press_radial == pytest.approx(7337.0, abs=0.5)
    assert n_to_lbf(eq.field["front"].radial_n) == pytest.approx(eqs["9-10"], rel=1e-3)
    assert n_to_lbf(eq.field["back"].radial_n) == pytest.approx(eqs["9-8"], rel=1e-3)
    # equivalent load = radial load for press and field (F_a / F_r <= e = 1.5 tan 25 deg)
    for k in ("front", "back"):
        assert eq.press_p_n[k] == pytest.approx(eq.press[k].radial_n, rel=1e-12)
        assert eq.field_p_n[k] == pytest.approx(eq.field[k].radial_n, rel=1e-12)
    # against the thesis's printed loads
    assert eq.life_ratios["front"] == pytest.approx((eqs["9-10"] / press_radial) ** EXP, rel=3e-3)
    assert eq.life_ratios["back"] == pytest.approx((eqs["9-8"] / press_radial) ** EXP, rel=3e-3)
    assert round(eq.life_ratios["front"], 2) == 3.47 and round(eq.life_ratios["back"], 2) == 1.73
    assert eq.governing_bearing == "front" and round(eq.matching_factors["front"], 2) == 1.45


def test_test_plan_presses_with_the_field_matching_force():
    plan = rig.test_plan()
    eq = rig.press_equivalence()
    k = eq.matching_factors["front"]
    assert plan.press_force_lbf == pytest.approx(17700.0 * k, rel=1e-12)
    # at that force the front bearing sees exactly its field equivalent load
    matched = rig.press_equivalence(plan.press_force_lbf, 17700.0, 15300.0)
    assert matched.press_p_n["front"] == pytest.approx(matched.field_p_n["front"], rel=1e-12)
    assert plan.life_ratios["front"] == pytest.approx(1.0, rel=1e-12)
    assert plan.life_ratios["back"] == pytest.approx((eq.field_p_n["back"] / matched.press_p_n["back"]) ** EXP, rel=1e-12)
    demo = rig.success_run_hours(200.0, 4, 0.9, 1.5)
    assert plan.hours_per_cone == pytest.approx(demo, rel=1e-12)
    # pressing with the bare weight per cone would need the front bearing's life ratio times as long
    bare = rig.test_plan(load_factor=1.0 / k)
    assert bare.press_force_lbf == pytest.approx(17700.0, rel=1e-12)
    assert bare.hours_per_cone == pytest.approx(demo * eq.life_ratios["front"], rel=1e-12)
    with pytest.raises(ValueError, match=r"torque_ftlbf = 20000.0 is outside the allowed range \[7500, 15300\]"):
        rig.test_plan(torque_ftlbf=20000.0)


def test_roller_clearance_is_the_chord_minus_the_diameter():
    b = thesis_bearings()["back"]
    s = np.sin(np.pi / 14)
    expect = min(2 * b.r_max_m * s - b.d_max_roller_m, 2 * b.r_min_m * s - b.roller_min_diameter_m)
    assert roller_clearance_m(b) == pytest.approx(expect, rel=1e-12)
    assert roller_clearance_m(b) >= cage_wall_thickness_m()      # the thesis's back bearing has room for the cage
    for web in (0.0, cage_wall_thickness_m("Metal stamping"), cage_wall_thickness_m(), inch_to_m(0.3)):
        z = max_rollers_with_web(b, web)
        brute = max([n for n in range(2, 40) if roller_clearance_m(b, n) >= web], default=0)
        assert z == min(brute, max(b.max_rollers, 2)) if brute else z == 0


def test_appendix_a_arc_count_lets_rollers_overlap():
    # Z rollers on radius R touch (chord) when 2 pi R / D = Z pi / (Z sin(pi / Z)) > Z
    z = 13
    assert z * (np.pi / z) / np.sin(np.pi / z) == pytest.approx(13.13, abs=0.005)


def test_cage_web_is_table_9_3():
    t = load_table("9-3").set_index("method")["wall_thickness_in"]
    assert cage_wall_thickness_m() == inch_to_m(t["Molding"]) == inch_to_m(0.1)
    assert cage_wall_thickness_m("Metal stamping") == inch_to_m(t["Metal stamping"])


def test_design_search_leaves_room_for_the_cage():
    web = cage_wall_thickness_m()
    r = design_search(1.0, seed=0, maxiter=15, popsize=8)
    loads = thesis_loads()
    for b, k in ((r.front, "front"), (r.back, "back")):
        assert roller_clearance_m(b) >= web - 1e-12
        assert b.rollers == max_rollers_with_web(b, web)
        assert b.static_safety_factor(loads[k].radial_n, loads[k].axial_n) >= 1.0
    assert r.back_life_h >= 200.0 and r.cage_web_m == web and r.seed == 0


def test_static_safety_factors_do_not_single_out_mean_diameter_and_cup_angle():
    ref = load_table("8-5").set_index("bearing")["static_safety_factor"]
    loads = thesis_loads()
    match = {}
    for d in ("mean", "max", "min"):
        for a in ("cup", "cone", "mean"):
            bs = thesis_bearings(br.RatingAssumptions(roller_diameter=d, contact_angle=a))
            match[d, a] = all(round(bs[k].static_safety_factor(loads[k].radial_n, loads[k].axial_n), 1) == ref[k]
                              for k in ("back", "front"))
    assert {k for k, v in match.items() if not v} == {("max", "cup"), ("max", "cone"), ("max", "mean")}


def test_table_8_5_hours_are_75_hours_per_million_revolutions():
    ref = load_table("8-5").set_index("bearing")
    assert (ref["life_hours_at_110_rpm"] / ref["life_mrev"]).tolist() == [75.0, 75.0]
    assert np.round(ref["life_mrev"] * 1e6 / (60 * 220.0)).tolist() == [2652.0, 227.0]


def test_table_8_5_lives_need_the_cos_alpha_that_table_8_2_prints_left_out():
    ref = load_table("8-5").set_index("bearing")["life_mrev"]
    loads = thesis_loads()
    for assume, reproduces in ((br.ISO, False), (br.THESIS_READING, True)):
        bs = thesis_bearings(assume)
        lives = {k: bs[k].life_mrev(loads[k].radial_n, loads[k].axial_n) for k in ("back", "front")}
        ok = round(lives["back"]) == ref["back"] and round(lives["front"]) == ref["front"]
        assert ok == reproduces
    # the two differ by cos(alpha)^(7/9 * 10/3) exactly
    a = np.deg2rad(thesis_bearings()["front"].contact_angle_deg)
    iso = thesis_bearings(br.ISO)["front"].dynamic_capacity_n()
    nocos = thesis_bearings(br.THESIS_READING)["front"].dynamic_capacity_n()
    assert nocos / iso == pytest.approx(np.cos(a) ** (-7 / 9), rel=1e-12)
