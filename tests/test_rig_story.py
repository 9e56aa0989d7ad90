"""Chapter 10's tables, figures and virtual-rig records (bitlab.rig.report, .figures, .virtual): numbers."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from bitlab import data                                       # noqa: E402
from bitlab.bearings.cone_loads import wob_split, combine     # noqa: E402
from bitlab.rig import figures, plan as rig, records as rs, report, virtual  # noqa: E402
from bitlab.rig.spectra import order_spectrum, welch_psd  # noqa: E402
from bitlab.units import lbf_to_n, n_to_lbf                   # noqa: E402
from bitlab.vibration.excitation import even_row              # noqa: E402


def test_press_equivalence_defaults_are_table_8_1_maxima():
    wob = data.bit_specification("total_wob_per_cone", "high")
    torque = data.bit_specification("rotary_torque", "high")
    assert (wob, torque) == (17700.0, 15300.0)
    assert rig.WOB_PER_CONE_RANGE_LBF == (7100.0, 17700.0) and rig.TORQUE_RANGE_FTLBF == (7500.0, 15300.0)
    d, e = rig.press_equivalence(), rig.press_equivalence(wob, wob, torque)
    assert d.matching_factors == e.matching_factors and d.press_force_n == pytest.approx(lbf_to_n(17700.0))
    with pytest.raises(ValueError, match=r"torque_ftlbf = 15400.*\[7500, 15300\]"):
        rig.press_equivalence(torque_ftlbf=15400.0)


def test_press_table_and_summary_numbers():
    eq = rig.press_equivalence(17700.0, 17700.0, 15300.0)
    t = report.press_table(eq)
    assert list(t.columns) == ["front", "back"]
    # the press's loads are the weight's share alone (eqs. 9-1..9-3), the same on both bearings
    press = combine(wob_split(lbf_to_n(3 * 17700.0)), 0.0)
    assert t.loc["press radial (lbf)", "front"] == round(n_to_lbf(press.radial_n)) == 7337
    assert t.loc["press axial (lbf)", "back"] == 4949
    assert t.loc["field radial (lbf)"].tolist() == [10654, 8646]
    assert t.loc["press factor matching the field"].tolist() == [1.452, 1.178]
    assert t.loc["rig life / field life", "front"] == round(1.452 ** (10 / 3), 2) == 3.47
    assert t.loc["P press / P field", "front"] == round(1 / eq.matching_factors["front"], 3)
    s = report.press_summary(eq, 17700.0)
    assert "front bearing 3.47 x and the back 1.73 x" in s and "1.452 x the weight per cone = 25,702 lbf" in s


def test_plan_table_values():
    eq = rig.press_equivalence()
    plan = rig.test_plan(4, 0.9, 1.5, seal_pressure_psi=500.0)
    t = report.plan_table(plan, eq)["value"]
    hours = 200.0 * (np.log(0.1) / (4 * np.log(0.9))) ** (1 / 1.5)       # success run, closed form
    assert t["hours per cone"] == round(hours) == 620
    assert t["cone-hours in all"] == round(4 * hours)
    assert t["cone speed (rpm)"] == 220.0 and t["drum pressure (psi)"] == 500
    assert t["press force (lbf)"] == round(17700 * eq.matching_factors["front"]) == 25702
    assert t["hours per cone if pressed with the bare weight per cone"] == round(hours * eq.life_ratios["front"])
    assert t["check: confidence demonstrated"] == 0.9
    assert t["cone revolutions per cone (millions)"] == round(hours * 60 * 220 / 1e6, 2)


def test_parts_subsystems_and_parameter_checks():
    assert report.parts_table().loc["Thrust bearing", "specification"] == "SKF 89412 TN"
    assert "pressing unit" in report.subsystems_table().index
    report.check_parameters(0.9, 2.0)
    with pytest.raises(ValueError, match=r"confidence = 1.5.*\[0, 1\]"):
        report.check_parameters(1.5, 2.0)
    with pytest.raises(ValueError, match="noise_rms = -1"):
        report.check_parameters(0.9, -1.0)


def test_duration_figure_plots_the_closed_form():
    plan = rig.test_plan(4, 0.9, 1.5)
    fig = figures.test_duration_figure(plan, 17700.0, 15300.0)
    a, b = fig.axes[:2]
    x, y = a.lines[0].get_data()                     # beta = 1.1
    assert np.allclose(y, 200.0 * (np.log(0.1) / (x * np.log(0.9))) ** (1 / 1.1), rtol=1e-12)
    k, t = b.lines[0].get_data()
    assert k[0] == 1.0 and k[-1] == 2.0 and np.allclose(t, plan.hours_per_cone / k ** (10 / 3), rtol=1e-12)
    assert "(h)" in a.get_ylabel() and "(–)" in a.get_xlabel() and "25,702 lbf" in b.get_xlabel()
    assert a.get_yscale() == "log" and a.lines[3].get_ydata()[0] == 200.0     # dotted target line
    matplotlib.pyplot.close(fig)


def test_records_written_read_and_compared(tmp_path):
    structure = rig.rig_structure()
    assert virtual.rig_summary(structure, 220.0, 20).startswith(
        "virtual rig: first axial modes [496.7, 2279.8, 4402.9] Hz; cone at 220 rpm, 20 inserts -> 73.3 Hz")
    rows = {"even": even_row(6), "optimised": np.array([0.0, 40.0, 110.0, 170.0, 250.0, 300.0])}
    files = virtual.write_rig_records(rows, 220.0, tmp_path, noise_rms=0.5, seed=3, duration_s=0.5, fs=2000.0)
    recs = {k: rs.read_record(p) for k, p in files.items()}
    t, x = rs.virtual_record(rows["optimised"], 220.0, duration_s=0.5, fs=2000.0, noise_rms=0.5, seed=4)
    # the second row's noise uses seed + 1; the file holds 7 significant digits of the peak (RECORD_SIGNAL_DIGITS)
    assert np.abs(recs["optimised"].x - x).max() <= 0.5 * rs.signal_resolution(x) * (1 + 1e-9)
    assert virtual.records_summary(files, recs).splitlines()[0] == \
        "rig_even_6_inserts.csv: 1000 samples at 2000 Hz, synthetic = True"
    r_ev, r_op = rs.rms(recs["even"]), rs.rms(recs["optimised"])
    assert f"({100 * (1 - r_op / r_ev):.0f} % lower" in virtual.rms_summary(recs["even"], recs["optimised"], 0.5)
    logged = virtual.logger_copy(recs["even"])
    assert logged.meta["unit_as_recorded"] == "g" and logged.unit == "m/s^2"
    assert np.allclose(logged.x, recs["even"].x, atol=9.80665 * 5e-7)              # 6 decimals of g
    assert "unit m/s^2 (recorded in g)" in virtual.logger_summary(logged, recs["even"])
    lines = virtual.refusals_summary(files["even"]).splitlines()
    assert len(lines) == 6 and lines[0].startswith("no units          : broken.csv: metadata 'units'")
    amps = report.order_amplitudes(recs["even"], recs["optimised"], 6, harmonics=3, max_order=40)
    o, a = order_spectrum(recs["even"], max_order=40)
    assert amps.index.tolist() == [6, 12, 18]
    assert amps["even row (m/s^2)"].tolist() == [float(a[np.argmin(np.abs(o - k))]) for k in (6, 12, 18)]
    fig = figures.virtual_rig_figure(recs["even"], recs["optimised"], structure.natural_frequencies("axial"), 6,
                                     max_order=40)
    f, p = welch_psd(recs["even"], 1.0)
    assert np.allclose(fig.axes[2].lines[0].get_ydata(), p) and "Hz" in fig.axes[2].get_xlabel()
    matplotlib.pyplot.close(fig)


def test_field_conditions_fill_the_thesis_values_from_data():
    assert report.field_conditions() == (data.operating_point()["bearing_bit_rpm"],
                                         data.bit_specification("total_wob_per_cone", "high"),
                                         data.bit_specification("rotary_torque", "high")) == (110.0, 17700.0, 15300.0)
    assert report.field_conditions(90, None, 8000) == (90.0, 17700.0, 8000.0)
