"""Notebooks 05 and 05a: bitlab.thesis.chapter5, vibration.figures (thesis_resonance_map, row_comparison_figure) and
the run steps of runs.single_run assert numbers."""
import json
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from bitlab import data  # noqa: E402
from bitlab.runs import records, single_run  # noqa: E402
from bitlab.runs.parameters import optimisation_parameters, optimisation_result_name  # noqa: E402
from bitlab.thesis import chapter5, chapter6, compare  # noqa: E402
from bitlab.vibration import figures  # noqa: E402
from bitlab.vibration.energy import energy_model, energy_rms  # noqa: E402
from bitlab.vibration.excitation import cyclic_gaps_deg, even_row, insert_passing_frequency_hz  # noqa: E402
from bitlab.vibration.figures import row_comparison_figure  # noqa: E402


def test_cone_speed_readings_reproduce_chapter_11_and_table_8_5():
    table = chapter5.cone_speed_readings()
    bitlab_row = table.loc["cone 2x bit (bitlab)"]
    assert bitlab_row["20 inserts at 150 rpm (Hz)"] == data.text_values()["resonance_example_excitation_hz"] == 100.0
    assert bitlab_row["T at 150 rpm (s)"] == pytest.approx(0.2)
    hours = table["hours for 35e6 cone rev at 110 rpm"]
    assert hours["cone 2x bit (bitlab)"] == round(35e6 * 60 / (2 * 110) / 3600) == 2652
    assert hours["literal d/D = 2"] == pytest.approx(4 * 2652, abs=2)


def test_resonance_table_finds_the_nearest_mode(thesis):
    table = chapter5.resonance_table(thesis)
    assert len(table) == 3 * 2 * 3
    row = table.loc[("axial", 20, 150)]
    assert row["excitation (Hz)"] == 100.0 and row["nearest mode"] == 2
    f2 = thesis.natural_frequencies("axial")[1]
    assert row["detuning (%)"] == round(100 * (100.0 / f2 - 1), 1)
    assert list(table.index.get_level_values("rpm")[:3]) == [60, 90, 150]


def test_build_ups_and_settling_table(thesis):
    build = chapter5.even_row_build_ups(thesis, inserts=(6,), rpms=(150.0,), motions=("axial",))
    b = build[("axial", 6)][150]
    assert b.steady_rms == pytest.approx(energy_rms(thesis, "axial", even_row(6), 150.0), rel=1e-10)
    assert len(b.rms) == int(90 / 0.2)
    table = chapter5.settling_table(build)
    assert table.loc[("axial", 6, 150), "revolutions to within 1 %"] == b.revolutions_to_within(0.01) == 5
    assert table.loc[("axial", 6, 150), "seconds to within 1 %"] == pytest.approx(5 * 0.2)


def test_pulse_tables_format_the_convergence_results(thesis):
    p = optimisation_parameters(motion="axial", n_inserts=6, rpm=150.0, budget="quick")
    sens = chapter5.pulse_sensitivity_table(thesis, p, durations_s=(0.0,))
    assert sens.loc[0, "pulse (ms)"] == 0.0
    assert float(sens.loc[0, "even energy (J)"]) == pytest.approx(energy_rms(thesis, "axial", even_row(6), 150.0), rel=1e-3)
    conv = chapter5.pulse_mesh_convergence(elements=(16,), motions=("axial",))
    table = chapter5.pulse_mesh_table(conv)
    assert table.loc[("axial", 16), "modes"] == 16
    assert table.loc[("axial", 16), "even, pulse (J)"] == "0.0001556"


def test_time_domain_table_agrees(thesis):
    table = compare.time_domain_table(thesis, cases=(("axial", (0, 14, 86, 169, 274, 299.0), 150.0),))
    assert table.loc["axial, 6 inserts, 150 rpm", "rel. diff"] == "< 1e-10"
    assert float(table.iloc[0]["closed form (J)"]) == pytest.approx(0.00173494845, rel=1e-9)


def test_thesis_resonance_map_stars_chapter_11s_example(thesis):
    fig = figures.thesis_resonance_map(thesis)
    axial = fig.axes[2]
    star = [ln for ln in axial.lines if ln.get_marker() == "*"][0]
    assert star.get_xdata()[0] == 150.0 and star.get_ydata()[0] == 100.0
    assert any("100 Hz vs 100.8 Hz" in t.get_text() for t in axial.texts)
    assert axial.lines[0].get_ydata()[0] == pytest.approx(thesis.natural_frequencies("axial")[0])
    n6 = [ln for ln in axial.lines if ln.get_label() == "$N = 6$"][0]
    np.testing.assert_allclose(n6.get_ydata(), insert_passing_frequency_hz(6, n6.get_xdata()))
    assert axial.get_ylim()[1] == figures.RESONANCE_TOPS_HZ["axial"] and "(rpm)" in axial.get_xlabel()
    plt.close(fig)


@pytest.fixture(scope="module")
def quick_run(thesis):
    p = optimisation_parameters(motion="axial", n_inserts=20, rpm=150.0, budget="quick", method="polish")
    return p, single_run.optimise(thesis, p)


def test_run_steps_of_notebook_05a(thesis, quick_run, tmp_path):
    p, opt = quick_run
    assert opt.energy_j == pytest.approx(energy_rms(thesis, "axial", opt.angles_deg, 150.0), rel=1e-9)
    text = single_run.optimum_text(p, opt).splitlines()
    assert text[0] == "axial, 20 inserts at [150.0] rpm, method 'polish', seed 0:"
    assert f"{opt.reduction_pct:.1f} %" in text[1]
    table = single_run.optimum_table(p, opt)
    assert table.loc["even row", "smallest gap (deg)"] == 18.0
    assert table.loc["bitlab optimum", "smallest gap (deg)"] == pytest.approx(cyclic_gaps_deg(opt.angles_deg).min())
    case = records.thesis_case(p)
    assert table.loc[f"thesis claim (Table {case.table})", "reduction (%)"] == chapter6.thesis_reduction(case) == 84.0
    cross = single_run.cross_speed_change(thesis, p, opt)
    assert list(cross) == list(single_run.CROSS_SPEEDS) and cross[150.0] == pytest.approx(-opt.reduction_pct)
    ct = single_run.cross_speed_table(p, cross)
    assert ct.loc[60.0, "thesis, published (%)"] == 43.0
    path = records.write_optimisation_record(tmp_path, p, opt, cross, start=time.time() - 2.0)
    written = json.loads(path.read_text())
    assert path.name == optimisation_result_name(p)
    assert written["result"]["energy_j"] == pytest.approx(opt.energy_j, rel=5e-7)     # 7 significant digits
    assert written["thesis_case"] == {"table": case.table, "label": case.label, "claimed_reduction_pct": 84.0}
    assert 2.0 <= written["run"]["duration_s"] < 60.0 and written["run"]["duration_s"] == round(written["run"]["duration_s"], 2)
    assert records.result_fields(path)["evaluations"] == opt.evaluations == written["result"]["evaluations"]
    shown = single_run.run_table(p)
    assert shown.loc["result file name", "value"] == optimisation_result_name(p)
    # nothing that changes from one machine to another is shown (it is in the record)
    assert written["run"]["python"] not in shown.to_string() and "evaluations" not in table.columns
    with pytest.raises(ValueError, match="out_dir = '' is empty"):
        records.write_optimisation_record("", p, opt, cross)


def test_run_figure_plots_the_build_up_of_both_rows(thesis, quick_run):
    p, opt = quick_run
    fig = single_run.run_figure(thesis, p, opt)
    ax, polar = fig.axes
    model = energy_model(thesis, "axial", 0.01)
    steady = model.rms(opt.angles_deg, 150.0)
    assert ax.lines[1].get_label() == f"bitlab optimum: {steady:.3g} J"
    assert ax.lines[1].get_ydata()[-1] == pytest.approx(steady, rel=1e-3)
    assert "(s)" in ax.get_xlabel() and "(J)" in ax.get_ylabel()
    np.testing.assert_allclose(polar.lines[3].get_xdata(), np.deg2rad(opt.angles_deg))
    plt.close(fig)
    fig = row_comparison_figure(model, {"even": even_row(6)}, 150.0, point_impulse=False)
    assert fig.axes[0].texts[0].get_text() == "build-up from rest: point impulses only"
    plt.close(fig)
