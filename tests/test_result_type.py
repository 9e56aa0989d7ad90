"""bitlab's one result type (bitlab.records.Record): every result has to_pandas(), plot() and save / load.

Each table and figure is checked against a number computed another way: a sampled curve against the closed-form
mean and RMS, a build-up against its steady state, a row's gaps against its constraint and its reduction against
the energy, a run record's cross-speed table against the energy at each speed, a test plan's curve against the
success-run formula, a loaded bearing design's lives against the saved bearings'.
"""
import json

import matplotlib

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import bitlab  # noqa: E402
from bitlab.bearings.design import DesignResult, thesis_bearings  # noqa: E402
from bitlab.records import Record  # noqa: E402
from bitlab.rig import plan as rig_plan, records as rig_records  # noqa: E402
from bitlab.runs import records as run_records  # noqa: E402
from bitlab.vibration.curves import BuildUp, EnergyCurve  # noqa: E402
from bitlab.vibration.excitation import even_row  # noqa: E402
from bitlab.vibration.steady import SteadyEnergy  # noqa: E402
from bitlab.vibration.strikes import Excitation  # noqa: E402

ROW = np.array([0.0, 25.0, 61.0, 95.0, 140.0, 171.0, 200.0, 248.0, 280.0, 322.0])


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def pulse_engine():
    """The thesis's lateral model under 5 ms half-sine pulses (E(t) is smooth: sampling converges fast)."""
    return SteadyEnergy(bitlab.thesis_drillstring().modal("lateral"), 0.01, Excitation(pulse_s=0.005))


def test_energy_curve_table_and_plot_agree_with_the_closed_form(pulse_engine, tmp_path):
    curve = pulse_engine.steady_curve(ROW, 120.0, samples=8000)
    table = curve.to_pandas()
    assert list(table.columns) == ["t_s", "energy_j"] and len(table) == 8000
    # the samples' mean and RMS against the closed-form integrals of the engine (an independent method)
    assert table["energy_j"].mean() == pytest.approx(pulse_engine.mean(ROW, 120.0), rel=1e-5)
    assert np.sqrt(np.mean(table["energy_j"] ** 2)) == pytest.approx(pulse_engine.rms(ROW, 120.0), rel=1e-5)
    ax = curve.plot()
    line, rms_line = ax.get_lines()[:2]
    assert np.array_equal(line.get_xdata(), 1e3 * curve.t) and np.array_equal(line.get_ydata(), curve.energy)
    assert rms_line.get_ydata()[0] == pytest.approx(pulse_engine.rms(ROW, 120.0), rel=1e-5)
    assert "(ms)" in ax.get_xlabel() and "(J)" in ax.get_ylabel()
    back = EnergyCurve.load(curve.save(tmp_path / "curve.json"))
    assert np.array_equal(back.t, curve.t) and np.array_equal(back.energy, curve.energy)     # JSON keeps every bit
    assert back.period_s == curve.period_s == 0.25


def test_build_up_table_reaches_the_steady_state(pulse_engine, tmp_path):
    build = pulse_engine.build_up(ROW, 120.0, revolutions=1200)
    table = build.to_pandas()
    assert table["revolution"].tolist() == list(range(1, 1201))
    assert table["t_end_s"].iloc[-1] == pytest.approx(1200 * 0.25, rel=1e-12)
    # from rest to the exact periodic steady state: the first mode decays as exp(-0.090 t / s) (1 % of 9.03 rad/s),
    # so after 300 s the per-revolution RMS is its steady-state limit to 1e-9
    assert table["rms_to_steady"].iloc[-1] == pytest.approx(1.0, abs=1e-9)
    assert abs(table["rms_to_steady"].iloc[0] - 1.0) > 0.01                 # the first revolution is not steady
    ax = build.plot()
    assert [ln.get_label() for ln in ax.get_lines()] == ["RMS per revolution", "mean per revolution", "steady-state RMS"]
    assert f"after {build.revolutions_to_within(0.01)} revolutions" in ax.get_title()
    back = BuildUp.load(build.save(tmp_path / "build.json"))
    assert np.array_equal(back.rms, build.rms) and back.steady_rms == build.steady_rms


@pytest.fixture(scope="module")
def optimum():
    return bitlab.optimise_row(bitlab.thesis_drillstring(), "axial", 6, 90.0, method="de", seed=0, budget="quick")


def test_row_optimum_table_holds_the_constraint_and_its_plot_the_row(optimum, tmp_path):
    table = optimum.to_pandas()
    assert table["insert"].tolist() == [1, 2, 3, 4, 5, 6]
    assert table["gap_deg"].sum() == pytest.approx(360.0, abs=1e-9)
    assert table["gap_deg"].min() >= optimum.min_gap_deg - 1e-9          # section 5.4: at least 9 degrees apart
    assert table.attrs["reduction_pct"] == optimum.reduction_pct
    # the reduction the table carries is the one the energy gives the row against the even row
    model = bitlab.energy_model(bitlab.thesis_drillstring(), "axial", 0.01)
    even = model.rms(even_row(6), 90.0)
    assert table.attrs["reduction_pct"] == pytest.approx(100 * (1 - model.rms(table["angle_deg"], 90.0) / even), abs=1e-9)
    ax = optimum.plot()
    assert ax.name == "polar"
    assert np.allclose(ax.get_lines()[1].get_xdata(), np.deg2rad(optimum.angles_deg))
    assert f"{optimum.reduction_pct:.1f} %" in ax.get_title()
    back = type(optimum).load(optimum.save(tmp_path / "optimum.json"))
    assert back.to_dict() == optimum.to_dict()


def test_the_run_record_table_is_the_cross_speed_change(optimum, tmp_path):
    params = {"motion": "axial", "n_inserts": 6, "rpm": [90.0], "method": "de", "seed": 0, "min_gap_deg": 9.0,
              "cone_to_bit_ratio": 2.0, "damping_ratio": 0.01, "budget": "quick"}
    cross = optimum.cross_speed(bitlab.thesis_drillstring(), [60.0, 90.0])        # computed from the row again
    path = run_records.write_optimisation_record(tmp_path, params, optimum, cross)
    record = run_records.OptimisationRecord.load(path)
    assert record.to_dict() == json.loads(path.read_text())
    table = record.to_pandas().set_index("rpm")["change_pct"]
    # at the speed it was optimised for, the change against the even row is minus the reduction (stored to 1e-4 pp)
    assert table[90.0] == pytest.approx(-optimum.reduction_pct, abs=1e-4)
    model = bitlab.energy_model(bitlab.thesis_drillstring(), "axial", 0.01)
    assert table[60.0] == pytest.approx(100 * (model.rms(optimum.angles_deg, 60.0) / model.rms(even_row(6), 60.0) - 1),
                                        abs=1e-4)
    assert record.plot().name == "polar"


def test_a_damping_model_survives_save_and_load_twice(tmp_path):
    from bitlab.vibration.damping import ConstantDamping
    opt = bitlab.optimise_row(bitlab.thesis_drillstring(), "axial", 6, 90.0, method="de", seed=0, budget="quick",
                              damping_ratio=ConstantDamping(0.02))
    once = type(opt).load(opt.save(tmp_path / "a.json"))
    twice = type(opt).load(once.save(tmp_path / "b.json"))
    assert once.to_dict() == twice.to_dict() and twice.damping_ratio == repr(ConstantDamping(0.02))


def test_bearing_design_table_plot_and_file(tmp_path):
    bs = thesis_bearings()
    design = DesignResult(bs["back"], bs["front"], 2051.0, 181.0, 2.8, 1.23, 1.0)
    back = DesignResult.load(design.save(tmp_path / "design.json"))
    # the nested bearings come back whole: their ISO 281 life from the geometry is the same
    assert back.front.life_mrev(38_470.0, 22_020.0) == bs["front"].life_mrev(38_470.0, 22_020.0)
    assert back.back.static_safety_factor(38_470.0, 22_020.0) == bs["back"].static_safety_factor(38_470.0, 22_020.0)
    table = design.to_pandas()
    assert table.index.tolist() == ["front", "back"] and table.loc["front", "life_h"] == 2051.0
    assert table.loc["back", "s0"] == 1.23
    assert table.loc["front", "mean_diameter_m"] == bs["front"].mean_diameter_m
    ax = design.plot()
    assert [b.get_height() for b in ax.patches] == [2051.0, 181.0] and ax.get_yscale() == "log"
    assert [t.get_text() for t in ax.texts] == ["S0 = 2.80", "S0 = 1.23"]


def test_test_plan_plot_follows_the_success_run_formula():
    plan = rig_plan.test_plan(4, 0.9)
    ax = plan.plot()
    cones, hours = ax.get_lines()[0].get_data()
    # the zero-failure test's hours scale linearly with the life to demonstrate: recover it from the plan
    target = plan.hours_per_cone / rig_plan.success_run_hours(1.0, plan.n_cones, plan.confidence, plan.weibull_slope)
    expected = [rig_plan.success_run_hours(target, int(n), plan.confidence, plan.weibull_slope) for n in cones]
    assert np.allclose(hours, expected, rtol=1e-12)
    assert target == pytest.approx(bitlab.defaults.REQUIRED_LIFE_H, rel=1e-12)
    table = plan.to_pandas()
    assert len(table) == 1 and table.loc[0, "press_force_n"] == plan.press_force_n
    assert table.loc[0, "life_ratios.front"] == plan.life_ratios["front"]


def test_rig_record_saves_as_the_rigs_csv(tmp_path):
    t, x = rig_records.virtual_record(even_row(6), 220.0, duration_s=0.2, fs=2000.0, noise_rms=0.5, seed=4)
    path = rig_records.write_record(tmp_path / "a.csv", t, x, "acceleration", "m/s^2", {"source": "SYNTHETIC test"})
    record = rig_records.RigRecord.load(path)
    assert isinstance(record, Record) and record.synthetic
    again = rig_records.RigRecord.load(record.save(tmp_path / "b.csv"))
    assert np.array_equal(again.t, record.t) and np.array_equal(again.x, record.x)        # written at its precision
    table = record.to_pandas()
    assert list(table.columns) == ["t_s", "acceleration (m/s^2)"] and table.attrs["source"] == "SYNTHETIC test"
    assert np.abs(table["acceleration (m/s^2)"] - x).max() <= 0.5 * rig_records.signal_resolution(x) * (1 + 1e-9)
    ax = record.plot()
    assert ax.get_title() == "SYNTHETIC record, 2000 Hz" and ax.get_ylabel() == "acceleration (m/s^2)"


def test_bad_files_and_paths_are_named(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="path = .*bad.json' is not a readable JSON file .*EnergyCurve"):
        EnergyCurve.load(bad)
    bad.write_text("[1, 2]")
    with pytest.raises(ValueError, match="holds a JSON list, not a record of type EnergyCurve"):
        EnergyCurve.load(bad)
    bad.write_text(json.dumps({"t": [0.0], "energy": [1.0]}))
    with pytest.raises(ValueError, match=r"not a record of type EnergyCurve: data lacks the keys \['period_s'\]"):
        EnergyCurve.load(bad)
    with pytest.raises(ValueError, match="not a readable JSON file"):
        EnergyCurve.load(tmp_path / "missing.json")
    curve = EnergyCurve(np.array([0.0, 0.5]), np.array([1.0, 2.0]), 1.0)
    with pytest.raises(TypeError, match="path = 3 is not a file path"):
        curve.save(3)
    with pytest.raises(ValueError, match="path = '' is empty"):
        curve.save("")
    press = rig_plan.press_equivalence()
    with pytest.raises(TypeError, match="a record of type PressEquivalence has no plot"):
        press.plot()
    again = rig_plan.PressEquivalence.load(press.save(tmp_path / "press.json"))     # nested loads come back as loads
    assert again.matching_factors == press.matching_factors
    bad.write_text(json.dumps({**json.loads((tmp_path / "press.json").read_text()), "press": 3}))
    with pytest.raises(ValueError, match="bad.json' is not a record of type PressEquivalence"):
        rig_plan.PressEquivalence.load(bad)                                          # a value of the wrong kind
