"""Bearing ratings, loads and seals of chapters 7-9 against the thesis, ISO and closed forms."""
import numpy as np
import pytest

from bitlab.bearings import rating as br
from bitlab.bearings import contact as bc, formulas as bf
from bitlab.bearings import cone_loads as cl
from bitlab.bearings import seals
from bitlab.bearings.design import design_search, thesis_bearings, thesis_loads
from bitlab.data import load_table
from bitlab.units import ftlbf_to_nm, inch_to_m, lbf_to_n, m_to_inch, n_to_lbf, psi_to_pa


@pytest.fixture(scope="module")
def loads():
    return thesis_loads()


def test_wob_split_eqs_9_1_to_9_3():
    w = cl.wob_split(lbf_to_n(53125))
    assert n_to_lbf(w.per_bearing_n) == pytest.approx(8850, abs=5)
    assert n_to_lbf(w.radial_n) == pytest.approx(7340, abs=5)
    assert n_to_lbf(w.axial_n) == pytest.approx(4950, abs=5)


def test_fitted_torque_geometry_reproduces_eqs_9_6_9_7_and_combination(loads):
    g = cl.fit_torque_geometry(ftlbf_to_nm(15300), lbf_to_n(7725), lbf_to_n(4575), inch_to_m(10.625 / 2))
    t = cl.torque_split(ftlbf_to_nm(15300), g.r_m, g.x_m)
    assert n_to_lbf(t.front_n) == pytest.approx(7725, rel=1e-9)
    assert n_to_lbf(t.back_n) == pytest.approx(4575, rel=1e-9)
    # eq. 9-4: equal torque at every point; eq. 9-5: the points balance the cone's share of the bit torque
    assert np.allclose(t.point_forces_n * g.r_m, t.cone_torque_nm)
    assert np.sum(t.point_forces_n * g.x_m) == pytest.approx(ftlbf_to_nm(15300) / 3)
    assert 0 < g.x1_m < g.x4_m == pytest.approx(inch_to_m(10.625 / 2))
    assert n_to_lbf(loads["back"].radial_n) == pytest.approx(8650, abs=5)
    assert n_to_lbf(loads["front"].radial_n) == pytest.approx(10655, abs=5)
    assert n_to_lbf(loads["front"].axial_n) == pytest.approx(4950, abs=5)


def test_no_geometry_for_impossible_forces():
    with pytest.raises(ValueError, match="front_n"):
        cl.fit_torque_geometry(ftlbf_to_nm(15300), lbf_to_n(100), lbf_to_n(4575), inch_to_m(5.3))
    with pytest.raises(ValueError, match="no contact line"):
        cl.fit_torque_geometry(ftlbf_to_nm(100), lbf_to_n(7725), lbf_to_n(4575), inch_to_m(5.3))


def test_table_9_2_roller_diameters_from_appendix_a():
    b = thesis_bearings()
    ref = load_table("9-2").set_index("bearing")["max_diameter_in"]
    for k in ("back", "front"):
        assert round(m_to_inch(b[k].d_max_roller_m), 2) == ref[k]
        assert b[k].roller_angle_deg == pytest.approx(2.0)


def test_table_8_5_under_the_thesis_reading(loads):
    """(i l)^(7/9) without cos(alpha), b_m = 1.1, mean roller diameter, cup angle: Table 8-5 to its rounding."""
    ref = load_table("8-5").set_index("bearing")
    b = thesis_bearings(br.THESIS_READING)
    for k in ("back", "front"):
        f = loads[k]
        assert round(b[k].life_mrev(f.radial_n, f.axial_n)) == ref.loc[k, "life_mrev"]
        assert b[k].life_hours(f.radial_n, f.axial_n, 110.0) == pytest.approx(ref.loc[k, "life_hours_at_110_rpm"], rel=0.045)
        assert round(b[k].static_safety_factor(f.radial_n, f.axial_n), 1) == ref.loc[k, "static_safety_factor"]


def test_iso_reading_fails_the_front_bearing(loads):
    b = thesis_bearings()
    f = loads["front"]
    assert b["front"].life_hours(f.radial_n, f.axial_n, 110.0) < 200.0
    assert b["back"].life_hours(loads["back"].radial_n, loads["back"].axial_n, 110.0) > 200.0


def test_iso76_rating_corresponds_to_4000_mpa():
    """Independent check: Stribeck's roller load at P = C_0 and Hertz give ~4000 MPa on the inner race."""
    for b in thesis_bearings().values():
        q = b.max_roller_load_n(b.static_capacity_n())
        assert b.contact_stress(q, "inner").sigma_max_pa == pytest.approx(bf.ISO76_STRESS_PA, rel=0.01)


def test_hertz_line_contact_closed_forms():
    c = bc.hertz_line_contact(1000.0, 0.01, 0.01, 0.01)
    e_star = 1 / (2 * (1 - 0.3**2) / 207e9)
    assert c.equivalent_radius_m == pytest.approx(0.005)
    # sigma_max = sqrt(Q E* / (pi l R)) for a line contact
    assert c.sigma_max_pa == pytest.approx(np.sqrt(1000 * e_star / (np.pi * 0.01 * 0.005)), rel=1e-12)
    # doubling the load: b and sigma grow as sqrt(2)
    c2 = bc.hertz_line_contact(2000.0, 0.01, 0.01, 0.01)
    assert c2.b_m / c.b_m == pytest.approx(np.sqrt(2))
    # a roller in a concave ring has a larger equivalent radius than on a flat
    assert bc.hertz_line_contact(1000.0, 0.01, 0.01, -0.05).equivalent_radius_m > 0.01


def test_fc_interpolation_and_range():
    assert bf.fc_factor(0.10) == pytest.approx(84.2)
    assert bf.fc_factor(0.105) == pytest.approx(0.5 * (84.2 + 85.4))
    for bad in (0.005, 0.31, float("nan")):
        with pytest.raises(ValueError, match="gamma"):
            bf.fc_factor(bad)


def test_equivalent_loads_tables_7_1_7_2():
    a = 25.0
    e = 1.5 * np.tan(np.deg2rad(a))
    assert bf.equivalent_dynamic_load_n(1000.0, 0.9 * e * 1000.0, a) == 1000.0
    p = bf.equivalent_dynamic_load_n(1000.0, 2 * e * 1000.0, a)
    assert p == pytest.approx(0.4 * 1000 + 0.4 / np.tan(np.deg2rad(a)) * 2 * e * 1000)
    assert bf.equivalent_static_load_n(1000.0, 0.0, a) == 1000.0
    assert bf.equivalent_static_load_n(100.0, 1000.0, a) == pytest.approx(50 + 0.22 / np.tan(np.deg2rad(a)) * 1000)


def test_life_relation_eq_8_5():
    assert bf.life_mrev(2000.0, 1000.0) == pytest.approx(2 ** (10 / 3))
    assert bf.life_ratio(1000.0, 2000.0) == pytest.approx(2 ** (10 / 3))
    assert bf.stribeck_radial_roller_load_n(1000.0, 10, 0.0 + 1e-9) == pytest.approx(500.0)
    assert bf.axial_roller_load_n(1000.0, 10, 30.0) == pytest.approx(200.0)


def test_ansi_fcm_conversion_matches_iso_without_bm():
    """ANSI f_cm (lbf, inch) = 89.817 f_c (N, mm): the same capacity in other units (eq. 8-6)."""
    from bitlab.bearings import ansi
    # the factor is the unit change of f_c (L D)^... : 25.4^(7/9 + 29/27) mm per inch^..., over 4.44822 N per lbf
    assert ansi.FCM_PER_FC == pytest.approx((inch_to_m(1.0) * 1e3) ** (50 / 27) / lbf_to_n(1.0), rel=1e-5)
    b = thesis_bearings(br.RatingAssumptions(b_m=1.0))["back"]
    assert ansi.ansi_dynamic_capacity_lbf(b) == pytest.approx(n_to_lbf(b.dynamic_capacity_n()), rel=1e-5)
    assert ansi.ansi_dynamic_capacity_lbf(b) == pytest.approx(21153.315, abs=1e-3)
    # closed form of eq. 8-6 for one row at a vanishing contact angle
    g = 0.1
    c = ansi.ansi_dynamic_rating_lbf(1, 2.0, 1e-9, 16, 0.5, g)
    assert c == pytest.approx(89.817 * bf.fc_factor(g) * 2.0 ** (7 / 9) * 16 ** 0.75 * 0.5 ** (29 / 27), rel=1e-12)
    with pytest.raises(ValueError, match="length_in"):
        ansi.ansi_dynamic_rating_lbf(1, -1.0, 25.0, 16, 0.5, g)


def test_raceway_gammas_eqs_8_10_8_11():
    """gamma_i = D_m cos(alpha_i) / d_m, gamma_o = D_m cos(alpha_o) / d_m; Table 8-4's back bearing: 0.1873, 0.1844."""
    from bitlab.bearings.ansi import raceway_gamma
    b = thesis_bearings()["back"]
    assert raceway_gamma(b, "inner") == pytest.approx(b.d_mean_roller_m * np.cos(np.deg2rad(23.0)) / inch_to_m(3.0), rel=1e-12)
    assert round(raceway_gamma(b, "inner"), 4) == 0.1873 and round(raceway_gamma(b, "outer"), 4) == 0.1844
    # with the cup angle and the mean roller diameter, gamma_o is the rating's gamma (ISO's contact angle)
    assert raceway_gamma(b, "outer") == pytest.approx(b.gamma, rel=1e-12)
    with pytest.raises(ValueError, match="raceway"):
        raceway_gamma(b, "middle")


def test_nearly_cylindrical_rollers_work():
    b = br.TaperedRollerBearing(inch_to_m(3.0), 23.0, 23.01, inch_to_m(0.6), inch_to_m(0.6), 14)
    assert b.d_max_roller_m == pytest.approx(b.roller_min_diameter_m, rel=1e-3)
    assert b.dynamic_capacity_n() > 0 and b.static_capacity_n() > 0


@pytest.mark.parametrize("kwargs, match", [
    (dict(cone_angle_deg=0.0), "cone_angle_deg"),
    (dict(cone_angle_deg=95.0), "cone_angle_deg"),
    (dict(cup_angle_deg=23.0), "cup_angle_deg = 23.0 must exceed"),
    (dict(cup_angle_deg=20.0), "must exceed"),
    (dict(rollers=17), "rollers = 17 do not fit: allowed at most 16"),
    (dict(roller_min_diameter_m=inch_to_m(1.0), rollers=8), "gamma = .* outside the ISO 281 table"),
    (dict(mean_diameter_m=-1.0), "mean_diameter_m"),
])
def test_bad_bearing_input(kwargs, match):
    args = dict(mean_diameter_m=inch_to_m(3.0), cone_angle_deg=23.0, cup_angle_deg=25.0,
                roller_length_m=inch_to_m(0.6), roller_min_diameter_m=inch_to_m(0.6), rollers=14)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        br.TaperedRollerBearing(**args)


def test_negative_loads_refused():
    b = thesis_bearings()["back"]
    with pytest.raises(ValueError, match="radial_n"):
        b.life_mrev(-1.0, 0.0)
    with pytest.raises(ValueError, match="axial_n"):
        b.static_safety_factor(1.0, -5.0)


def test_seal_selection():
    blast = seals.select_seal_psi_f(300.0, 150.0)
    assert blast.seal == "O-ring" and [e for e, _ in blast.elastomers] == ["EPM", "AEM", "ECO", "NBR"]
    oil = seals.select_seal_psi_f(15000.0, 350.0)
    assert oil.seal == "S-seal" and [e for e, _ in oil.elastomers] == ["V1238-95"]
    hot_low = seals.select_seal_psi_f(1000.0, 390.0)
    assert hot_low.seal == "O-ring" and hot_low.elastomers[0][0] == "EPM"
    with pytest.raises(ValueError, match=r"pressure_pa = .*25,000 psi.*<= 20,000 psi"):
        seals.select_seal(psi_to_pa(25000.0), 100.0)
    with pytest.raises(ValueError, match=r"temperature_c = .*450 F.*<= 400 F"):
        seals.select_seal_psi_f(3000.0, 450.0)
    with pytest.raises(ValueError, match="pressure_psi"):
        seals.select_seal_psi_f(-1.0, 100.0)


def test_design_search_beats_the_thesis_and_keeps_its_constraints(loads):
    r = design_search(1.0, seed=0, maxiter=60, popsize=10)
    ref = thesis_bearings()
    assert r.front_s0 >= 1.0 and r.back_s0 >= 1.0
    assert r.back_life_h >= 200.0
    assert r.front.envelope_radius_max_m <= ref["front"].envelope_radius_max_m * (1 + 1e-9)
    assert r.back.envelope_radius_max_m <= ref["back"].envelope_radius_max_m * (1 + 1e-9)
    assert m_to_inch(r.front.roller_length_m + r.back.roller_length_m) <= 1.8 + 1e-9
    f = loads["front"]
    assert r.front_life_h > 2 * ref["front"].life_hours(f.radial_n, f.axial_n, 110.0)
