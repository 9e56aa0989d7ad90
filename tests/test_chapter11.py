"""Notebook 11's tables and figures (bitlab.thesis.chapter11, chapter11_figures)."""

import matplotlib
import numpy as np
import pandas as pd
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt                              # noqa: E402

import bitlab                                                # noqa: E402
from bitlab.thesis import chapter11 as ch11                  # noqa: E402
from bitlab.thesis import chapter11_figures as figs          # noqa: E402
from bitlab.thesis import studies as st                      # noqa: E402
from bitlab.vibration.excitation import even_row             # noqa: E402


def test_check_parameters_refuses_with_the_name():
    ch11.check_parameters([("axial", 20, 150.0)], (60.0, 90.0), (30.0, 200.0), (0.01, 0.65))
    with pytest.raises(ValueError, match="motion = 'vertical'"):
        ch11.check_parameters([("vertical", 20, 150.0)], (60.0, 90.0), (30.0, 200.0), (0.01,))
    with pytest.raises(ValueError, match="rpm_min = 200.0, rpm_max = 30.0"):
        ch11.check_parameters([("axial", 20, 150.0)], (60.0, 90.0), (200.0, 30.0), (0.01,))
    with pytest.raises(ValueError, match=r"damping_ratios = 1.0.*\[1e-06, 0.999\]"):
        ch11.check_parameters([("axial", 20, 150.0)], (60.0, 90.0), (30.0, 200.0), (0.01, 1.0))
    with pytest.raises(ValueError, match="n_inserts"):
        ch11.check_parameters([("axial", 1, 150.0)], (60.0, 90.0), (30.0, 200.0), (0.01,))


def _study():
    rpm = np.linspace(30.0, 200.0, 18)
    energy = pd.DataFrame({"even": 1.0 + rpm / 100, "row": 0.5 + 0.0 * rpm}, index=pd.Index(rpm, name="rpm"))
    return ch11.SpeedBandStudy("axial", 20, (60.0, 90.0), {}, energy, [(100.0, 2, 1), (150.0, 3, 2)])


def test_band_summary_closed_form():
    s = _study()
    t = s.summary
    rpm = s.energy.index.to_numpy()
    inside = (rpm >= 60) & (rpm <= 90)
    assert t.loc["row", "mean energy in the band / even"] == round(0.5 / np.mean(1 + rpm[inside] / 100), 3)
    assert t.loc["row", "worst speed in the band / even there"] == round(0.5 / (1 + rpm[inside].min() / 100), 3)
    assert t.loc["even"].tolist() == [1.0, 1.0, 1.0]
    assert "30-200 rpm mean / even" in t.columns


def test_speed_map_figure_plots_the_energies():
    s = _study()
    fig = figs.speed_map_figure(s)
    ax = fig.axes[0]
    lines = [ln for ln in ax.lines if ln.get_label() in s.energy.columns]
    for ln in lines:
        assert np.array_equal(ln.get_ydata(), s.energy[ln.get_label()].to_numpy())
    assert [ln.get_xdata()[0] for ln in ax.lines if ln.get_linestyle() == ":"] == [100.0, 150.0]
    assert ax.get_yscale() == "log" and "(rpm)" in ax.get_xlabel() and "(J)" in ax.get_ylabel()
    plt.close(fig)


def test_tolerance_figure_histograms_the_reductions():
    rng = np.random.default_rng(1)
    under = {"nominal optimum": rng.normal(40, 3, 50), "robust optimum": rng.normal(44, 2, 50)}
    fig = figs.tolerance_figure(under, "torsional", 20, 90.0, 0.5)
    ax = fig.axes[0]
    heights = [p.get_height() for p in ax.patches[:30]]
    assert heights == np.histogram(under["nominal optimum"], bins=30)[0].tolist()
    assert "(%)" in ax.get_xlabel() and "0.5°" in ax.get_xlabel() and "(–)" in ax.get_ylabel()
    plt.close(fig)


def test_whole_bit_and_multi_mode_tables(thesis):
    wb = ch11.whole_bit_table(thesis, "axial", 150.0, even_row(20), seed=0, phase_samples=4, rows=(20, 8))
    direct = st.whole_bit_energy(thesis, "axial", [even_row(20), even_row(8)], 150.0, phase_samples=4, seed=0)
    assert wb.loc["even rows"].tolist()[:3] == list(direct)
    assert wb["reduction of the mean (%)"].tolist() == [0.0, 0.0]           # the same gauge row: no change
    row = np.array([0, 57, 121, 185, 248, 306.0])
    t = ch11.multi_mode_table(thesis, {"even": even_row(6), "row": row}, 6, 90.0)
    for m in ("lateral", "torsional", "axial"):
        e, e0 = (bitlab.energy_rms(thesis, m, r, 90.0) for r in (row, even_row(6)))
        assert t.loc["row", f"{m} reduction (%)"] == round(100 * (1 - e / e0), 1)
        assert t.loc["even", f"{m} reduction (%)"] == 0.0


def test_tolerance_study_small_case(thesis):
    tol, under = ch11.tolerance_study(thesis, "axial", 6, 150.0, 0.5, 2, seed=0, test_draws=5)
    assert list(tol.index) == ["nominal optimum", "robust optimum"] and under["nominal optimum"].shape == (5,)
    nominal = bitlab.optimise_row(thesis, "axial", 6, 150.0, seed=0)
    assert tol.loc["nominal optimum", "as designed (%)"] == round(nominal.reduction_pct, 1)
    assert tol.loc["nominal optimum", "median (%)"] == round(float(np.median(under["nominal optimum"])), 1)


def test_mesh_models_table_and_figure():
    table, conv = ch11.mesh_models_table("axial", 4, 150.0, (16, 32), other_inserts=6)
    assert list(table.index) == [16, 32] and set(conv) == {4, 6}
    assert table.loc[16, "2nd mode (Hz)"] == round(bitlab.thesis_drillstring(16).natural_frequencies("axial")[1], 3)
    e = bitlab.energy_rms(bitlab.thesis_drillstring(32), "axial", even_row(6), 150.0)
    assert table.loc[32, "6 inserts: even, point (J)"] == f"{e:.4g}"
    point = pd.DataFrame({"16-element optimum, reduction (%)": [50.0, 40.0], "re-optimised, reduction (%)": [50.0, 45.0]},
                         index=pd.Index([16, 32], name="elements"))
    fig = figs.mesh_models_figure(point, conv, "axial", 150.0)
    a, b = fig.axes
    t4 = conv[4]
    assert np.allclose(a.lines[0].get_ydata(), t4["even_point_j"] / t4["even_point_j"].iloc[0])
    assert np.allclose(a.lines[1].get_ydata(), t4["even_pulse_j"] / t4["even_pulse_j"].iloc[0])
    assert np.allclose(b.lines[2].get_ydata(), t4["reduction_pulse_pct"])
    assert a.get_xscale() == "log" and "(–)" in a.get_xlabel() and "(%)" in b.get_ylabel()
    plt.close(fig)


def test_damping_models_table_and_figure():
    z = pd.Index([0.01, 0.1], name="damping ratio")
    t = pd.DataFrame({"16 el., point: 1 % optimum (%)": [88.46, 13.71], "256 el., pulse: even (J)": [1e-5, 2e-6],
                      "256 el., pulse: re-optimised (%)": [-0.04, 0.0]}, index=z)
    both = {"20 inserts": t, "6 inserts": t * 0.5}
    table = ch11.damping_models_table(both)
    assert table[("20 inserts", "16 el., point: 1 % optimum (%)")].tolist() == [88.5, 13.7]
    assert table[("20 inserts", "256 el., pulse: re-optimised (%)")].tolist() == [0.0, 0.0]   # no "-0.0"
    assert not [c for c in table.columns if "even" in c[1]]
    point = pd.DataFrame({"re-optimised, reduction (%)": [88.5, 21.0]}, index=z)
    fig = figs.damping_models_figure(point, both, "axial", 150.0)
    a = fig.axes[0]
    assert np.allclose(a.lines[0].get_xdata(), [1.0, 10.0]) and np.allclose(a.lines[0].get_ydata(), [88.46, 13.71])
    assert np.allclose(a.lines[2].get_ydata(), [88.5, 21.0])
    assert a.get_xscale() == "log" and "(%)" in a.get_xlabel() and "(%)" in a.get_ylabel()
    plt.close(fig)


def test_speed_map_by_keyword_is_the_energy_at_each_speed(thesis):
    rows = {"even": even_row(6)}
    new = st.speed_map(drillstring=thesis, motion="axial", rows=rows, rpm=[90.0])
    assert new.iloc[0, 0] == bitlab.energy_rms(thesis, "axial", even_row(6), 90.0)


def test_mesh_study_table_shows_the_stable_precision():
    """Neighbouring local optima (76.45-76.50 %, 22.16-22.34 deg, measured across BLAS settings) show alike."""
    import pandas as pd
    from bitlab.thesis.chapter11 import mesh_study_table
    for red, ang in ((76.5005, 22.341), (76.4545, 22.343), (76.4827, 22.161)):
        raw = pd.DataFrame({"modes": [128], "even energy (J)": [0.0346], "16-element optimum, reduction (%)": [74.45],
                            "re-optimised, reduction (%)": [red], "max angle change vs 16 elements (deg)": [ang]},
                           index=pd.Index([128], name="elements"))
        t = mesh_study_table(raw)
        assert t.loc[128, "re-optimised, at least (%)"] == 76
        assert not any(c.startswith("max angle change") for c in t)      # which optimum, not the mesh
        assert t.loc[128, "16-element optimum, reduction (%)"] == 74.45       # evaluated columns kept exactly
        assert "re-optimised, reduction (%)" not in t
