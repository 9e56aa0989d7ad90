"""Element matrices of chapter 3: symmetry, rigid-body modes, exact entries."""
import numpy as np
import pytest

from bitlab.fe import elements as el


def test_beam_stiffness_entries_eq_3_1():
    l, ei, p = 2.0, 3.0, -5.0
    k = el.beam_stiffness(l, ei, p)
    assert k[0, 0] == pytest.approx(12 * ei / l**3 + 6 * p / (5 * l))
    assert k[0, 1] == pytest.approx(6 * ei / l**2 + p / 10)
    assert k[1, 1] == pytest.approx(4 * ei / l + 2 * p * l / 15)
    assert k[1, 3] == pytest.approx(2 * ei / l - p * l / 30)
    assert k[2, 3] == pytest.approx(-6 * ei / l**2 - p / 10)


def test_beam_mass_entries_eq_3_2():
    l, m, ri = 2.0, 7.0, 0.3
    M = el.beam_mass(l, m, ri)
    assert M[0, 0] == pytest.approx(13 * m / 35 + 6 * ri / (5 * l))
    assert M[0, 1] == pytest.approx(11 * m * l / 210 + ri / 10)
    assert M[0, 2] == pytest.approx(9 * m / 70 - 6 * ri / (5 * l))
    assert M[0, 3] == pytest.approx(-13 * m * l / 420 + ri / 10)
    assert M[1, 3] == pytest.approx(-m * l**2 / 140 - ri * l / 30)
    assert M[3, 3] == pytest.approx(m * l**2 / 105 + 2 * ri * l / 15)


@pytest.mark.parametrize("mat", [
    el.beam_stiffness(2.4, 1e7, -1e4), el.beam_mass(2.4, 600.0, 0.5),
    el.rod_stiffness(2.4, 5e9), el.rod_mass(2.4, 200.0)])
def test_symmetric(mat):
    assert np.allclose(mat, mat.T, rtol=0, atol=1e-12 * np.abs(mat).max())


def test_free_beam_rigid_body_modes():
    """A free element has exactly two zero-energy modes: translation and rotation."""
    l = 2.4
    k = el.beam_elastic_stiffness(l, 1e7)
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    rotation = np.array([-l / 2, 1.0, l / 2, 1.0])
    assert np.abs(k @ translation).max() < 1e-6
    assert np.abs(k @ rotation).max() < 1e-6
    w = np.linalg.eigvalsh(k)
    assert np.sum(np.abs(w) < 1e-6 * w.max()) == 2


def test_geometric_stiffness_is_zero_for_rigid_translation():
    kg = el.beam_geometric_stiffness(2.4, 1e4)
    assert np.abs(kg @ np.array([1.0, 0, 1.0, 0])).max() < 1e-9


def test_rod_rigid_body_mode_and_mass_total():
    k = el.rod_stiffness(2.0, 10.0)
    assert np.abs(k @ np.ones(2)).max() == 0.0
    m = el.rod_mass(2.0, 3.0)
    assert m.sum() == pytest.approx(6.0)  # total mass mu * l


def test_translational_mass_sums_to_element_mass():
    m = el.beam_translational_mass(2.4, 100.0)
    t = np.array([1.0, 0, 1.0, 0])
    assert t @ m @ t == pytest.approx(100.0)


def test_added_mass_eq_3_3():
    assert el.added_mass_total(100.0, 10.0, 20.0, 1.5) == pytest.approx(140.0)


def test_polar_moment_eq_3_5():
    assert el.tube_polar_moment(0.2, 0.1) == pytest.approx(np.pi / 2 * (0.1**4 - 0.05**4))


@pytest.mark.parametrize("call, name", [
    (lambda: el.beam_stiffness(0.0, 1.0), "length_m"),
    (lambda: el.beam_stiffness(-1.0, 1.0), "length_m"),
    (lambda: el.beam_stiffness(1.0, float("nan")), "ei_nm2"),
    (lambda: el.rod_mass(1.0, -2.0), "inertia_per_length"),
])
def test_bad_input_names_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()
