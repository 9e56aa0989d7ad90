"""The FE drillstring against the thesis tables, closed forms and bad input."""
import numpy as np
import pytest

import bitlab
from bitlab.fe import analytic as an
from bitlab import data as thesis_data
from bitlab.fe.drillstring import STEEL, Drillstring, RigidBody, Segment

OD, ID = 0.203, 0.071
A = np.pi / 4 * (OD**2 - ID**2)
I = np.pi / 64 * (OD**4 - ID**4)


def test_table_6_1_lateral_to_0_01_hz(thesis):
    ref = thesis_data.natural_frequencies("lateral").to_numpy()
    f = thesis.natural_frequencies("lateral")[:9]
    assert np.abs(f - ref).max() <= 0.005 + 1e-9  # published to 2 decimals: agree when rounded
    assert np.array_equal(np.round(f, 2), ref)


@pytest.mark.parametrize("mode", ["torsional", "axial"])
def test_tables_6_4_6_7_to_0_1_hz(thesis, mode):
    ref = thesis_data.natural_frequencies(mode).to_numpy()
    f = thesis.natural_frequencies(mode)[:5]
    assert np.array_equal(np.round(f, 1), ref)


def test_mode_counts(thesis):
    assert len(thesis.natural_frequencies("lateral")) == 30   # 34 DOFs - clamped 2 - stabilisers 2
    assert len(thesis.natural_frequencies("axial")) == 16
    assert len(thesis.natural_frequencies("torsional")) == 16


@pytest.mark.parametrize("mode, modulus", [("axial", 207e9), ("torsional", 79.3e9)])
def test_rod_converges_to_fixed_free_closed_form_at_order_2(mode, modulus):
    exact = an.rod_fixed_free_frequencies_hz(38.4, modulus, 7833.0, 3)
    ns = [16, 32, 64, 128]
    errs = [bitlab.thesis_drillstring(n).natural_frequencies(mode)[2] / exact[2] - 1 for n in ns]
    assert all(e > 0 for e in errs)                         # consistent mass: upper bounds
    assert an.observed_order([38.4 / n for n in ns], errs) == pytest.approx(2.0, abs=0.05)
    f128 = bitlab.thesis_drillstring(128).natural_frequencies(mode)[:3]
    assert np.allclose(f128, exact, rtol=2e-4)


def test_one_element_estimates_eqs_6_2_6_4():
    assert an.one_element_rod_estimate_hz(1.0, 79.3e9, 7833) == pytest.approx(877, abs=0.5)
    assert an.one_element_rod_estimate_hz(1.0, 207e9, 7833) == pytest.approx(1417, abs=0.5)
    assert an.one_element_rod_estimate_hz(38.4, 79.3e9, 7833) == pytest.approx(22.8, abs=0.05)
    assert an.one_element_rod_estimate_hz(38.4, 207e9, 7833) == pytest.approx(36.9, abs=0.05)
    # a single element of the whole string overestimates the exact c/4L by 2 sqrt(3)/pi
    assert an.one_element_rod_estimate_hz(1, 207e9, 7833) / an.rod_fixed_free_frequencies_hz(1, 207e9, 7833, 1)[0] \
        == pytest.approx(2 * np.sqrt(3) / np.pi)


@pytest.mark.parametrize("p", [0.0, -1e5, 1e5])
def test_pinned_beam_with_axial_load_converges_at_order_4(p):
    exact = an.pinned_beam_frequencies_hz(38.4, 207e9 * I, 7833 * A, p, np.sqrt(I / A), 3)
    ns = [4, 8, 16, 32]
    errs = []
    for n in ns:
        s = Drillstring((Segment(38.4, OD, ID, n, STEEL, p),), (38.4,), top="pinned")
        errs.append(s.natural_frequencies("lateral")[2] / exact[2] - 1)
    assert an.observed_order([38.4 / n for n in ns], errs) == pytest.approx(4.0, abs=0.15)
    assert abs(errs[-1]) < 1e-5


def test_cantilever_closed_form():
    # a slender tube (diameters / 10) so that rotary inertia, which the closed form omits, is ~1e-6
    od, idd = OD / 10, ID / 10
    a, i = np.pi / 4 * (od**2 - idd**2), np.pi / 64 * (od**4 - idd**4)
    s = Drillstring((Segment(38.4, od, idd, 64, STEEL, 0.0),))
    exact = an.cantilever_frequencies_hz(38.4, 207e9 * i, 7833 * a, 4)
    assert np.allclose(s.natural_frequencies("lateral")[:4], exact, rtol=1e-5)


def test_axial_load_compression_lowers_tension_raises():
    def f(p):
        seg = Segment(38.4, OD, ID, 16, STEEL, p)
        return Drillstring((seg,), (16.8, 31.2)).natural_frequencies("lateral")
    assert np.all(f(-1e4) < f(0.0))
    assert np.all(f(1e4) > f(0.0))
    # axial load does not touch the axial and torsional modes
    s1 = Drillstring((Segment(38.4, OD, ID, 16, STEEL, -1e4),))
    s2 = Drillstring((Segment(38.4, OD, ID, 16, STEEL, 1e4),))
    assert np.array_equal(s1.natural_frequencies("axial"), s2.natural_frequencies("axial"))


def test_stabilisers_are_eliminated_not_penalised(thesis):
    asm = thesis.matrices("lateral")
    fixed_nodes = {7, 13}
    assert all(not (node in fixed_nodes and kind == "v") for node, kind in asm.dof_labels)
    assert (7, "theta") in asm.dof_labels and (13, "theta") in asm.dof_labels
    assert asm.K.shape == (30, 30) and np.abs(asm.K).max() < 1e12


def test_mass_normalised_shapes(thesis):
    for mode in ("lateral", "axial", "torsional"):
        m = thesis.modal(mode)
        assert np.allclose(m.shapes.T @ m.M @ m.shapes, np.eye(m.n_modes), atol=1e-10)
        assert np.allclose(m.shapes.T @ m.K @ m.shapes, np.diag(m.omega**2), rtol=1e-9, atol=1e-6)


def test_rigid_body_lowers_frequencies_exactly_for_sdof():
    # one axial element with a tip mass: k = EA/l, m = rho A l/3 + M_tip (consistent mass, tip node)
    s = Drillstring((Segment(2.0, OD, ID, 1),), rigid_bodies=(RigidBody(2.0, mass_kg=500.0),))
    k = 207e9 * A / 2.0
    m = 7833 * A * 2.0 / 3 + 500.0
    assert s.natural_frequencies("axial")[0] == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=1e-12)


def test_chevallier_bha_resolution():
    c = bitlab.chevallier_bha()
    assert c.length_m == pytest.approx(38.4)
    assert c.n_elements == 80
    ref = thesis_data.load_table("6-1")["chevallier_hz"].to_numpy()
    f = c.natural_frequencies("lateral")[:9]
    # bitlab's reading of Table 4-1 is within 8 % of Chevallier's published column, mode by mode,
    # and closer overall than the 16-element new model is
    assert np.all(np.abs(f / ref - 1) < 0.08)
    new = bitlab.thesis_drillstring().natural_frequencies("lateral")[:9]
    assert np.sqrt(np.mean((f - ref) ** 2)) < np.sqrt(np.mean((new - ref) ** 2))
    # the literal reading (80 elements of 2.4 m = 192 m) buckles under the 10 kN compression
    with pytest.raises(ValueError, match="non-positive eigenvalue"):
        bitlab.chevallier_bha(2.4).natural_frequencies("lateral")


@pytest.mark.parametrize("kwargs, name", [
    (dict(length_m=0.0, outer_diameter_m=0.2, inner_diameter_m=0.1), "length_m"),
    (dict(length_m=-1.0, outer_diameter_m=0.2, inner_diameter_m=0.1), "length_m"),
    (dict(length_m=1.0, outer_diameter_m=0.2, inner_diameter_m=0.2), "inner_diameter_m"),
    (dict(length_m=1.0, outer_diameter_m=0.2, inner_diameter_m=0.1, n_elements=0), "n_elements"),
    (dict(length_m=1.0, outer_diameter_m=0.2, inner_diameter_m=0.1, n_elements=2.5), "n_elements"),
])
def test_bad_segment(kwargs, name):
    with pytest.raises(ValueError, match=name):
        Segment(**kwargs)


def test_bad_supports_and_mode():
    seg = Segment(38.4, OD, ID, 16)
    with pytest.raises(ValueError, match=r"stabiliser_depths_m = 17.0 m is not at a node"):
        Drillstring((seg,), (17.0,))
    with pytest.raises(ValueError, match=r"stabiliser_depths_m.*outside the allowed range"):
        Drillstring((seg,), (40.0,))
    with pytest.raises(ValueError, match=r"rigid_bodies.depth_m = 1.0 m is not at a node"):
        Drillstring((seg,), rigid_bodies=(RigidBody(1.0, 10.0),))
    with pytest.raises(ValueError, match="motion = 'bending'"):
        bitlab.thesis_drillstring().natural_frequencies("bending")
    with pytest.raises(ValueError, match="top"):
        Drillstring((seg,), top="welded")
    with pytest.raises(ValueError, match="n_elements"):
        bitlab.thesis_drillstring(20)


def test_refined_mesh_lowers_the_axial_frequencies_slightly(thesis):
    fine = thesis.refined(2)
    assert fine.n_elements == 32
    coarse_hz, fine_hz = thesis.natural_frequencies("axial")[:3], fine.natural_frequencies("axial")[:3]
    # consistent-mass elements bound the frequencies from above: refining lowers them, by < 1 % for the first three
    assert np.all(fine_hz < coarse_hz) and np.all(fine_hz / coarse_hz - 1 > -0.01)
    assert np.array_equal(thesis.refined(1).natural_frequencies("axial"), thesis.natural_frequencies("axial"))


def test_keywords_are_drillstring_and_motion(thesis):
    row = bitlab.even_row(6)
    e = bitlab.energy_rms(thesis, "axial", row, 90.0)
    assert bitlab.energy_rms(drillstring=thesis, motion="axial", angles_deg=row, rpm=90.0) == e
    assert np.array_equal(thesis.natural_frequencies(motion="axial"), thesis.modal(motion="axial").frequencies_hz)
    with pytest.raises(TypeError, match="unexpected keyword argument 'mode'"):
        thesis.natural_frequencies(mode="axial")
