"""Notebook 02's computations and figures (bitlab.vibration.chapter2, figures) assert numbers."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from bitlab.vibration import chapter2, figures  # noqa: E402
from bitlab.vibration.energy import energy_rms  # noqa: E402
from bitlab.vibration.excitation import even_row  # noqa: E402


@pytest.fixture(scope="module")
def lateral(thesis):
    return thesis.modal("lateral")


def test_damping_models_give_one_percent_where_fitted(lateral):
    models = chapter2.damping_models(lateral.frequencies_hz)
    assert list(models) == ["constant 1 %", "Rayleigh, 1 % at lateral modes 1 and 9", "power law a = 0.01, b = 0.5"]
    ray = models["Rayleigh, 1 % at lateral modes 1 and 9"].ratios(lateral.omega)
    assert ray[0] == pytest.approx(0.01, rel=1e-12) and ray[8] == pytest.approx(0.01, rel=1e-12)
    law = models["power law a = 0.01, b = 0.5"].ratios(lateral.omega)
    np.testing.assert_allclose(law, 0.01 * lateral.frequencies_hz ** 0.5, rtol=1e-12)


def test_damping_energy_table_equals_energy_rms(thesis, lateral):
    models = chapter2.damping_models(lateral.frequencies_hz)
    table = chapter2.damping_energy_table(thesis, models)
    assert list(table.columns) == ["lateral 60 rpm (J)", "lateral 150 rpm (J)", "axial 60 rpm (J)", "axial 150 rpm (J)"]
    assert table.loc["constant 1 %", "lateral 150 rpm (J)"] == pytest.approx(
        energy_rms(thesis, "lateral", even_row(20), 150.0, 0.01), rel=1e-12)
    assert table.loc["constant 1 %", "axial 60 rpm (J)"] == pytest.approx(0.00215, rel=5e-3)


def test_zv_demo_cancels_its_mode(thesis):
    f1 = float(thesis.modal("axial").frequencies_hz[0])
    demo = chapter2.zv_demo(f1)
    np.testing.assert_allclose(demo.amplitudes, [0.5079, 0.4921], atol=1e-4)
    assert demo.times_s[1] == pytest.approx(0.5 / (f1 * np.sqrt(1 - 0.01 ** 2)), rel=1e-12)
    assert demo.residual < 1e-12
    late = demo.t_s > demo.times_s[1]
    assert np.abs(demo.shaped[late]).max() < 1e-10 * np.abs(demo.single).max()
    fig = figures.input_shaping_figure(demo)
    a, b = fig.axes
    np.testing.assert_allclose(a.lines[1].get_ydata(), demo.shaped / demo.single.max())
    np.testing.assert_allclose(b.lines[0].get_xdata(), demo.frequency_ratio)
    assert "(ms)" in a.get_xlabel() and "(–)" in b.get_ylabel()
    plt.close(fig)


def test_two_insert_sweep_matches_notebook_numbers(thesis):
    sweep = chapter2.two_insert_sweep(thesis)
    assert sweep.theta2_deg[0] == 9.0 and sweep.theta2_deg[-1] == pytest.approx(351.0)
    summary = sweep.summary()
    assert summary.loc["lateral", "best theta2 (deg, mirror 360 - theta2)"] == 35.0
    assert summary.loc["lateral", "reduction vs 180 deg (%)"] == 29.8
    assert summary.loc["axial", "reduction vs 180 deg (%)"] == 13.3
    e180 = energy_rms(thesis, "axial", [0.0, 180.0], 90.0)
    assert sweep.even_j["axial"] == pytest.approx(e180, rel=1e-12)
    fig = figures.two_insert_figure(sweep)
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.lines[2].get_ydata(), sweep.energy_j["axial"] / e180, rtol=1e-12)
    assert "(deg)" in ax.get_xlabel()
    plt.close(fig)


def test_damping_ratio_figure_plots_percent(lateral):
    models = chapter2.damping_models(lateral.frequencies_hz)
    fig = figures.damping_ratio_figure(lateral, models)
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), np.full(lateral.n_modes, 1.0))
    np.testing.assert_allclose(ax.lines[0].get_xdata(), lateral.frequencies_hz)
    assert "(Hz)" in ax.get_xlabel() and "(%)" in ax.get_ylabel()
    plt.close(fig)


def test_bad_input_is_refused(thesis):
    with pytest.raises(ValueError, match="motions"):
        chapter2.two_insert_sweep(thesis, motions=("bending",))
    with pytest.raises(ValueError, match="fit_modes"):
        chapter2.damping_models([1.0, 2.0], fit_modes=(1, 9))
