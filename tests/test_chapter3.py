"""Notebook 03's checks (bitlab.fe.element_checks, vibration.impulse_checks, figures, thesis.compare) assert numbers."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from bitlab.fe import analytic, element_checks as checks, elements as el  # noqa: E402
from bitlab.fe.drillstring import STEEL  # noqa: E402
from bitlab.fe.models import LENGTH_M, WOB_COMPRESSION_N  # noqa: E402
from bitlab.thesis import compare  # noqa: E402
from bitlab.vibration import figures, impulse_checks  # noqa: E402


@pytest.fixture(scope="module")
def seg(thesis):
    return thesis.segments[0]


def test_lateral_element_matrices_are_eqs_3_1_and_3_2(seg):
    k, m = checks.lateral_element_matrices(seg)
    ei = STEEL.youngs_modulus_pa * seg.second_moment_m4
    le = seg.element_length_m
    np.testing.assert_allclose(k, el.beam_elastic_stiffness(le, ei) + el.beam_geometric_stiffness(le, seg.axial_force_n))
    assert k[0, 0] == pytest.approx(12 * ei / le ** 3 - 6 / 5 * 1e4 / le, rel=1e-12)   # compression lowers k11
    assert m[0, 0] == pytest.approx(198.670, rel=1e-5)
    text = checks.lateral_element_text(seg)
    assert text.startswith("K (eq. 3-1), N/m, N, N m:") and " 1.47495e+07" in text and "kg m^2" in text


def test_rigid_body_checks(seg):
    rb = checks.rigid_body_checks(seg)
    assert rb["symmetric_k"] and rb["symmetric_m"] and rb["zero_eigenvalues"] == 2
    assert rb["translation"] < 1e-12 and rb["rotation"] < 1e-12
    assert rb["rigid_mass_kg"] == pytest.approx(100.0, rel=1e-12)


def test_rod_element_text_has_the_closed_forms(seg):
    text = checks.rod_element_text(seg).splitlines()
    k_axial = STEEL.youngs_modulus_pa * seg.area_m2 / seg.element_length_m
    assert f"k11 = {k_axial:.6e}" in text[1] and text[1].endswith("rigid mode has zero force: True")
    assert text[0].startswith("torsional (N m/rad, kg m^2): k11 = 5.426228e+06")


def test_pinned_beam_table_agrees_with_the_closed_form(seg):
    table = checks.pinned_beam_table(seg, forces_n=(-1e4, 0.0))
    a, i = seg.area_m2, seg.second_moment_m4
    exact = analytic.pinned_beam_frequencies_hz(LENGTH_M, STEEL.youngs_modulus_pa * i, STEEL.density_kgm3 * a, 0.0,
                                                np.sqrt(i / a), 3)
    assert table.loc[0.0, "exact f1 (Hz)"] == round(exact[0], 5) == 0.29442
    assert table.loc[0.0, "FE f1 (Hz)"] == pytest.approx(exact[0], abs=1e-5)
    assert float(table.loc[-1e4, "max rel. diff"]) < 1e-5


def test_axial_load_table_brackets_the_thesis_model(thesis, seg):
    table = checks.axial_load_table(seg)
    assert -WOB_COMPRESSION_N == 1e4
    np.testing.assert_allclose(table["compression 10 kN (Hz)"], thesis.natural_frequencies("lateral")[:5].round(4))
    assert table.loc[1, "no load (Hz)"] == 1.4605 and table.loc[1, "tension 10 kN (Hz)"] == 1.4837


def test_sdof_check_and_its_figure(seg):
    sdof = impulse_checks.sdof_check(seg)
    assert sdof.rel_error < 1e-12
    assert sdof.frequency_hz == pytest.approx(np.sqrt(sdof.stiffness_npm / sdof.mass_kg) / (2 * np.pi), rel=1e-12)
    assert sdof.mass_kg == pytest.approx(178.005, rel=1e-5)
    fig = figures.sdof_figure(sdof)
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), sdof.x_sdof * 1e9)
    np.testing.assert_allclose(ax.lines[1].get_xdata(), sdof.t_s[::25] * 1e3)
    assert "(ms)" in ax.get_xlabel() and "(nm per N s)" in ax.get_ylabel() and "5 %" in ax.get_title()
    plt.close(fig)


def test_resolved_impulse_energies_sample_20_points_per_period(thesis):
    responses, f_max = impulse_checks.resolved_impulse_energies(thesis)
    for motion, r in responses.items():
        assert f_max[motion] == pytest.approx(thesis.natural_frequencies(motion).max())
        assert r.t[1] - r.t[0] == pytest.approx(1 / (20 * f_max[motion]), rel=1e-12)
    assert responses["lateral"].t[-1] >= 0.5 and responses["axial"].t[-1] >= 0.05
    # right after the impulse all energy is kinetic
    assert responses["axial"].potential[0] == 0.0


def test_compare_tables_of_notebook_03(thesis):
    conv = {m: compare.frequency_convergence(m) for m in ("axial", "torsional")}
    orders = compare.convergence_orders(conv)
    np.testing.assert_allclose(orders["axial"], 2.0, atol=0.01)
    table = compare.impulse_method_table(thesis)
    assert list(table.index) == ["lateral", "torsional", "axial"] and table["agree to 1e-9"].all()
    assert table.loc["axial", "modes kept"] == 16 and table.loc["axial", "E(0+) (J)"] == "3.243448e-03"
    fig = figures.frequency_convergence_figure({**conv, "lateral": conv["axial"]})
    h = LENGTH_M / conv["axial"].index.to_numpy()
    np.testing.assert_allclose(fig.axes[0].lines[0].get_xdata(), h)
    plt.close(fig)


def test_rod_checks_read_steel_not_literals():
    table = compare.rod_checks()
    c = np.sqrt(STEEL.youngs_modulus_pa / STEEL.density_kgm3)
    assert table.loc["axial", "exact c/4L (Hz)"] == round(c / (4 * LENGTH_M), 3) == 33.468
    assert table.loc["torsional", "one-element estimate (Hz)"] == 22.84
    stiffer = compare.rod_checks(length_m=LENGTH_M / 2)
    assert stiffer.loc["axial", "exact c/4L (Hz)"] == pytest.approx(2 * 33.468, abs=2e-3)
