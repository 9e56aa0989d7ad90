"""The tables and figures of notebooks 07-09 (bitlab.bearings.chapter7, figures, design_tables, parts, seals;
bitlab.thesis.chapter8, chapter9) against closed forms, independent computations and data/thesis/."""
import ast

import matplotlib
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bitlab.bearings import chapter7, design_tables, figures, parts, seals  # noqa: E402
from bitlab.bearings import rating as br  # noqa: E402
from bitlab.bearings import contact as bc, formulas as bf  # noqa: E402
from bitlab.bearings.design import DesignResult, thesis_bearings, thesis_loads  # noqa: E402
from bitlab.bearings.formulas import fc_factor, fc_table  # noqa: E402
from bitlab.data import bearing_load_equations, bit_specification, load_table  # noqa: E402
from bitlab.defaults import BEARING_BIT_RPM, DEFAULT_CONE_TO_BIT_RATIO, REQUIRED_LIFE_H  # noqa: E402
from bitlab.thesis import chapter8, chapter9  # noqa: E402
from bitlab.units import inch_to_m, m_to_inch, n_to_lbf  # noqa: E402

EQS = bearing_load_equations()["value_lbf"]
T85 = load_table("8-5").set_index("bearing")


@pytest.fixture(scope="module")
def bs():
    return thesis_bearings()


@pytest.fixture(scope="module")
def loads():
    return thesis_loads()


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ---- notebook 07
def test_fc_figure_plots_the_iso_table_and_the_bearings(bs):
    fig = figures.fc_table_figure(bs)
    ax = fig.axes[0]
    g, fc = fc_table()
    lines = ax.get_lines()
    assert np.array_equal(lines[0].get_xdata(), g) and np.array_equal(lines[0].get_ydata(), fc)
    for line, b in zip(lines[1:], bs.values()):
        assert line.get_xdata()[0] == pytest.approx(b.gamma)
        assert line.get_ydata()[0] == pytest.approx(fc_factor(b.gamma))
    assert "(–)" in ax.get_xlabel() and "N and mm" in ax.get_ylabel()


def test_equivalent_load_curves_are_tables_7_1_and_7_2():
    ratio, p, p0 = figures.equivalent_load_curves(25.0)
    a = np.deg2rad(25.0)
    e = 1.5 * np.tan(a)
    assert np.allclose(p, np.where(ratio <= e, 1.0, 0.4 + 0.4 / np.tan(a) * ratio))
    assert np.allclose(p0, np.maximum(1.0, 0.5 + 0.22 / np.tan(a) * ratio))
    fig = figures.equivalent_loads_figure(25.0)
    ax = fig.axes[0]
    dyn, stat, limit = ax.get_lines()
    assert np.allclose(dyn.get_ydata(), p) and np.allclose(stat.get_ydata(), p0)
    assert limit.get_xdata()[0] == pytest.approx(e)
    assert "(–)" in ax.get_xlabel() and "(–)" in ax.get_ylabel()


def test_equivalent_load_curves_refuse_a_bad_angle():
    with pytest.raises(ValueError, match="contact_angle_deg"):
        figures.equivalent_load_curves(90.0)


def test_hertz_table_matches_the_closed_form():
    t = chapter7.hertz_check_table(loads_n=(1e3, 4e4), length_m=0.015, radius_m=0.0075)
    assert (t["sigma_max (MPa)"] == t["sqrt(Q E*/(pi l R)) (MPa)"]).all()
    e_star = bc.STEEL_E_PA / (2 * (1 - bc.STEEL_NU ** 2))
    b = np.sqrt(4 * 4e4 * 0.0075 / (np.pi * 0.015 * e_star))
    assert t.loc[4e4, "b (mm)"] == pytest.approx(b * 1e3, abs=1e-4)
    assert t.loc[4e4, "sigma_max (MPa)"] / t.loc[1e3, "sigma_max (MPa)"] == pytest.approx(np.sqrt(40), rel=1e-3)


def test_static_rating_table_meets_the_iso_76_definition(bs):
    t = chapter7.static_rating_check_table(bs)
    for k, b in bs.items():
        # eq. 8-8 computed here in N and mm
        D, L = b.d_mean_roller_m * 1e3, b.roller_length_m * 1e3
        a = np.deg2rad(b.cup_angle_deg)
        c0 = 44 * (1 - D * np.cos(a) / (b.mean_diameter_m * 1e3)) * b.rollers * L * D * np.cos(a)
        assert t.loc[k, "C0 (N)"] == round(c0)
        assert t.loc[k, "Q_max at P0 = C0 (N)"] == round(5 * c0 / (b.rollers * np.cos(a)))
        assert t.loc[k, "Hertz, inner race (MPa)"] == pytest.approx(4000, rel=0.005)
        assert t.loc[k, "Hertz, outer race (MPa)"] < t.loc[k, "Hertz, inner race (MPa)"]
    assert (t["ISO 76 definition (MPa)"] == 4000).all()


def test_rating_forms_summary_numbers():
    lines = chapter7.rating_forms_summary().splitlines()
    assert lines[0].endswith(f"{2 ** (10 / 3):.3f}")
    iso, ansi = [float(s.split()[0]) for s in lines[1].split(") ")[1:]]
    assert iso == ansi
    assert float(lines[2].split(": ")[1].split()[0]) == pytest.approx(iso * bf.B_M_TAPERED, abs=0.1)


def test_thesis_load_ratios_read_the_printed_loads():
    t = chapter7.thesis_load_ratios()
    assert t.loc["back", "F_a/F_r"] == pytest.approx(EQS["9-9"] / EQS["9-8"])
    assert t.loc["front", "F_a/F_r"] == pytest.approx(EQS["9-11"] / EQS["9-10"])
    assert t["e"].to_numpy() == pytest.approx(1.5 * np.tan(np.deg2rad(load_table("8-4")["cup_angle_deg"])))
    assert t["below e"].all()
    s = chapter7.load_ratio_summary()
    assert f"back {EQS['9-9']}/{EQS['9-8']} = {round(EQS['9-9'] / EQS['9-8'], 3)}" in s and s.endswith("P = F_r")


def test_raceway_gamma_table_is_eqs_8_10_and_8_11(bs):
    t = chapter7.raceway_gamma_table(bs)
    for k, b in bs.items():
        assert t.loc[k, "gamma_o (cup, eq. 8-11)"] == round(b.gamma, 4)       # ISO: the cup angle
        g_i = b.d_mean_roller_m * np.cos(np.deg2rad(b.cone_angle_deg)) / b.mean_diameter_m
        assert t.loc[k, "gamma_i (cone, eq. 8-10)"] == round(g_i, 4)
        assert t.loc[k, "d_m (in)"] == load_table("8-4").set_index("bearing").loc[k, "mean_diameter_in"]


# ---- notebook 08
def test_load_tables_reproduce_eqs_9_1_to_9_11():
    w = chapter8.wob_table()
    assert (w["thesis (lbf)"].to_numpy() == EQS[["9-1", "9-2", "9-3"]].to_numpy()).all()
    assert np.allclose(w["bitlab (lbf)"], w["thesis (lbf)"], rtol=1e-3)
    theta = bit_specification("cone_orientation_to_horizon")
    assert w["bitlab (lbf)"].iloc[1] == pytest.approx(w["bitlab (lbf)"].iloc[0] * np.sin(np.deg2rad(theta)), abs=0.1)
    t = chapter8.torque_table()
    assert np.allclose(t["bitlab (lbf)"], EQS[["9-6", "9-7"]].to_numpy(), atol=0.05)
    b = chapter8.bearing_loads_table()
    assert (b["difference (%)"].abs() < 0.05).all()
    assert b["bitlab (kN)"].to_numpy() == pytest.approx(b["bitlab (lbf)"].to_numpy() * 4.448222e-3, abs=0.01)


def test_torque_geometry_summary_balances_the_torque():
    s = chapter8.torque_geometry_summary()
    forces = np.array(ast.literal_eval(s.split("point forces (lbf): ")[1]))
    assert 0.5 * (forces[0] + forces[1]) == pytest.approx(EQS["9-6"], abs=1)
    assert 0.5 * (forces[2] + forces[3]) == pytest.approx(EQS["9-7"], abs=1)


def test_readings_table_holds_table_8_5_and_the_independent_life(loads):
    t = chapter8.readings_table()
    hours = f"life (h, {BEARING_BIT_RPM:g} rpm)"
    th = t.loc["thesis, Table 8-5"]
    assert (th["life (Mrev)"] == T85["life_mrev"]).all() and (th[hours] == T85["life_hours_at_110_rpm"]).all()
    assert th["C (lbf)"].isna().all()
    back = thesis_bearings()["back"]
    p = back.equivalent_dynamic_load_n(loads["back"].radial_n, loads["back"].axial_n)
    mrev = (back.dynamic_capacity_n() / p) ** (10 / 3)
    iso = t.loc["ISO 281 / ISO 76 (bitlab default)"]
    assert iso.loc["back", "life (Mrev)"] == round(mrev, 2)
    assert iso.loc["back", hours] == round(mrev * 1e6 / (60 * DEFAULT_CONE_TO_BIT_RATIO * BEARING_BIT_RPM))
    nocos = t.loc["(i l)^(7/9) without cos(alpha)"]
    assert nocos.loc["back", "life (Mrev)"] == pytest.approx(T85.loc["back", "life_mrev"], rel=0.01)
    assert str(t[hours].dtype) == "Int64"


def test_cos_alpha_summary_is_the_closed_form():
    s = chapter8.cos_alpha_summary(chapter8.readings_table())
    a = np.deg2rad(load_table("8-4")["cup_angle_deg"].iloc[0])
    assert f"raises C by {np.cos(a) ** (-7 / 9):.3f}" in s
    assert f"life by {100 * (np.cos(a) ** (-70 / 27) - 1):.0f} %" in s


def test_static_safety_readings_exclude_only_the_largest_diameter():
    t = chapter8.static_safety_readings()
    ok = t["rounds to Table 8-5"]
    assert int(ok.sum()) == 6 and not ok.loc["max"].any() and ok.loc["mean"].all() and ok.loc["min"].all()
    assert t.loc[("mean", "cup"), "S0 front"].round(1) == T85.loc["front", "static_safety_factor"]
    s = chapter8.static_safety_summary(t)
    assert s.startswith("6 of 9") and f"{t.loc[('max', 'cup'), 'S0 front']:.3f}" in s


def test_hours_check_is_75_hours_per_million_revolutions():
    h = chapter8.hours_check_table()
    assert (h["printed hours per Mrev"] == T85["life_hours_at_110_rpm"] / T85["life_mrev"]).all()
    cone = DEFAULT_CONE_TO_BIT_RATIO * BEARING_BIT_RPM
    assert h[f"Mrev / {cone:g} rev/min (h)"].to_numpy() == pytest.approx(T85["life_mrev"] * 1e6 / (60 * cone), abs=0.05)
    assert "= 222.2 rev/min" in chapter8.hours_check_summary(h)


def test_requirement_table_margins():
    t = chapter8.requirement_table()
    assert (t["requirement (h)"] == REQUIRED_LIFE_H).all()
    assert t["margin (%)"].to_numpy() == pytest.approx(100 * (t["L10 life (h)"].to_numpy(float) / REQUIRED_LIFE_H - 1),
                                                        abs=0.6)
    assert not t.loc[("ISO 281 (bitlab)", "front"), f"meets {REQUIRED_LIFE_H:g} h"]


def test_roller_diameter_table_is_table_9_2():
    t = chapter8.roller_diameter_table()
    assert np.allclose(t["bitlab D_max (in)"], t["Table 9-2 D_max (in)"], atol=0.005)
    assert (t["bitlab D_m used in the ratings (in)"] < t["bitlab D_max (in)"]).all()


def _thesis_as_search(bs, loads, seed=0):
    f, b = bs["front"], bs["back"]
    lf, lb = loads["front"], loads["back"]
    return DesignResult(b, f, f.life_hours(lf.radial_n, lf.axial_n, BEARING_BIT_RPM),
                        b.life_hours(lb.radial_n, lb.axial_n, BEARING_BIT_RPM),
                        f.static_safety_factor(lf.radial_n, lf.axial_n), b.static_safety_factor(lb.radial_n, lb.axial_n),
                        1.0, 0.0, seed)


def test_design_tables_of_a_known_design(bs, loads):
    r = _thesis_as_search(bs, loads)
    t = design_tables.design_table({"same as thesis": r})
    thesis, searched = t.loc["thesis (Table 8-4)"], t.loc["search, S0 >= 1, same as thesis, web 0 in"]
    pd.testing.assert_frame_equal(thesis, searched)
    assert thesis.loc["front", "Z"] == load_table("8-4").set_index("bearing").loc["front", "rollers"]
    assert thesis.loc["front", "life (h)"] == round(r.front_life_h)
    assert thesis.loc["back", "clearance between rollers (in)"] == pytest.approx(0.115, abs=0.001)
    assert "( 1.0 x the thesis's" in design_tables.search_summary({"x": r})
    assert design_tables.thesis_front_life_h() == pytest.approx(r.front_life_h)
    assert design_tables.thesis_min_safety_factor() == pytest.approx(min(r.front_s0, r.back_s0))
    webs = design_tables.cage_webs()
    assert webs["moulded cage (Table 9-3)"] == pytest.approx(inch_to_m(0.1))


def test_seed_spread(bs, loads):
    runs = [_thesis_as_search(bs, loads, s) for s in (0, 1)]
    spread = design_tables.seed_spread_table(runs)
    assert list(spread.index) == [0, 1] and (spread["front life (h)"] == round(runs[0].front_life_h)).all()
    assert "spread 0.0 %" in design_tables.seed_spread_summary(spread)


def test_life_vs_safety_plots_the_tradeoff():
    trade = pd.DataFrame({"front life (h)": [1200.0, 1000.0], "back life (h)": [300.0, 250.0],
                          "best known front life (h)": [1200.0, 1000.0]},
                         index=pd.Index([1.0, 2.0], name="required S0"))
    fig = figures.life_vs_safety(trade)
    ax = fig.axes[0]
    front, best, back, thesis, mark, required = ax.get_lines()
    assert np.array_equal(front.get_ydata(), trade["front life (h)"]) and np.array_equal(back.get_xdata(), [1.0, 2.0])
    assert thesis.get_ydata()[0] == pytest.approx(design_tables.thesis_front_life_h())
    assert thesis.get_xdata()[1] == pytest.approx(design_tables.thesis_min_safety_factor())
    assert f"{BEARING_BIT_RPM:g} rpm (h)" in ax.get_ylabel() and "(–)" in ax.get_xlabel()
    assert required.get_ydata()[0] == REQUIRED_LIFE_H and mark.get_xdata()[0] == thesis.get_xdata()[1]


# ---- notebook 09
def test_roller_tables_against_table_9_2_and_8_5():
    t = chapter9.roller_table()
    assert np.allclose(t["D_max bitlab (in)"], t["D_max thesis (in)"], atol=0.005)
    for k, b in thesis_bearings().items():       # appendix A: floor(2 pi R_max / D_max)
        assert t.loc[k, "rollers that fit"] == np.floor(2 * np.pi * b.r_max_m / b.d_max_roller_m)
        assert t.loc[k, "2 pi R_max / D_max"] == round(2 * np.pi * b.r_max_m / b.d_max_roller_m, 3)
    c = chapter9.roller_count_table()
    assert (c["S0 with Table 8-4 count"].round(1) == c["Table 8-5 S0"]).all()
    # C0 is proportional to Z at fixed geometry and loads
    ratio = load_table("9-2").set_index("bearing")["rollers_per_arm"] / load_table("8-4").set_index("bearing")["rollers"]
    assert c["S0 with Table 9-2 count"].to_numpy() == pytest.approx((c["S0 with Table 8-4 count"] * ratio).to_numpy(),
                                                                     abs=0.01)


def test_contact_stress_table(bs, loads):
    t = parts.contact_stress_table()
    for k, b in bs.items():
        q = 5 * loads[k].radial_n / (b.rollers * np.cos(np.deg2rad(b.cup_angle_deg)))
        assert t.loc[k, "Q_max (N)"] == round(q) and t.loc[k, "Q_max (lbf)"] == round(n_to_lbf(q))
        assert t.loc[k, "fraction of 4000 MPa"] == pytest.approx(t.loc[k, "inner sigma_max (MPa)"] / 4000, abs=0.005)


def test_cage_table_in_mm():
    t = parts.cage_table()
    assert t["wall thickness (mm)"].to_numpy() == pytest.approx(t["wall_thickness_in"].to_numpy() * 25.4)


def test_seal_tables():
    cat = seals.seal_table()
    assert cat["max_pressure_mpa"].to_numpy() == pytest.approx(cat["max_pressure_psi"].to_numpy() * 6894.757e-6)
    t = seals.seal_selection_table()
    assert t.loc["ultra-deep", "limit exceeded"] == "pressure" and t.loc["too hot", "limit exceeded"] == "temperature"
    assert t.loc["blasthole, air-cooled", "pressure margin"] == pytest.approx(cat["max_pressure_psi"].min() / 300)
    assert t.loc["oil well, HPHT", "seal"] == "S-seal"
    one = seals.seal_selection_table([("x", 100, 100)])
    assert one.loc["x", "seal"] == "O-ring"


# ---- thesis numbers read from data/thesis/, not retyped
def test_life_exponent_is_table_8_2s_fraction():
    from bitlab.data import operating_point
    from bitlab.defaults import LIFE_EXPONENT_ROLLER
    assert LIFE_EXPONENT_ROLLER == 10 / 3 == operating_point()["life_exponent_roller"] == bf.LIFE_EXPONENT_ROLLER
    assert bf.life_ratio(1.0, 2.0) == pytest.approx(2 ** (10 / 3), rel=1e-15)


def test_cone_load_defaults_come_from_table_8_1_and_8_4():
    from bitlab.bearings import cone_loads
    from bitlab.bearings.design import thesis_total_roller_length_in
    theta = bit_specification("cone_orientation_to_horizon")
    w = cone_loads.wob_split(1.0e5)
    assert w.radial_n == pytest.approx(1.0e5 / 6 * np.sin(np.deg2rad(theta)))
    assert w.axial_n == pytest.approx(1.0e5 / 6 * np.cos(np.deg2rad(theta)))
    assert thesis_total_roller_length_in() == pytest.approx(load_table("8-4")["roller_length_in"].sum())
    from bitlab.bearings.design import thesis_torque_geometry
    assert thesis_torque_geometry().r1_m == pytest.approx(inch_to_m(1.0))


def test_design_search_refuses_a_bad_total_length():
    from bitlab.bearings.design import design_search
    with pytest.raises(ValueError, match="total_length_in"):
        design_search(1.0, total_length_in=-1.0)
