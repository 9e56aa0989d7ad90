"""The design explorers (issue 13), driven from Python: every shown number is bitlab's own call."""
import json
import re

import numpy as np
import pytest

import bitlab
from bitlab.vibration.contact import contact_duration_s
from bitlab.runs import records as run_records
from bitlab import paths
from bitlab.bearings.design import REQUIRED_HOURS, thesis_bearings, thesis_loads
from bitlab.bearings.rating import RatingAssumptions, TaperedRollerBearing
from bitlab.thesis import chapter6
from bitlab.vibration.energy import energy_model
from bitlab.vibration.excitation import validate_row
from bitlab.explore import BearingCalculator, RowExplorer, TYPED, stored_optimum
from bitlab.explore import rows as rows_mod
from bitlab.explore import search as search_mod
from bitlab.explore.common import nice_ceil, parse_angles
from bitlab.units import inch_to_m, lbf_to_n


def shown(html_text: str, key: str) -> float:
    """The full-precision value behind a shown number (``data-value`` of its span)."""
    m = re.search(rf'class="bitlab-{key}" data-value="([^"]+)">([^<]*)<', html_text)
    assert m, f"{key} not shown in {html_text[:200]}"
    return float(m.group(1)), m.group(2)


@pytest.fixture(scope="module")
def explorer(thesis):
    return RowExplorer(thesis)


def test_initial_numbers_are_energy_rms_of_the_thesis_row(thesis, explorer):
    case = next(c for c in chapter6.cases() if (c.motion, c.n_inserts, c.pattern) == ("axial", 20, "150"))
    a = chapter6.thesis_pattern(case)
    e = bitlab.energy_rms(thesis, "axial", a, 150.0, 0.01)
    e0 = bitlab.energy_rms(thesis, "axial", bitlab.even_row(20), 150.0, 0.01)
    val, text = shown(explorer.summary.value, "energy")
    assert val == e and text == f"{e:.6g}"
    assert shown(explorer.summary.value, "even-energy")[0] == e0
    red, red_text = shown(explorer.summary.value, "reduction")
    assert red == pytest.approx(100 * (1 - e / e0), rel=1e-12) and red_text == f"{red:.2f}"
    assert all(p.image.value[:8] == b"\x89PNG\r\n\x1a\n" for p in explorer.panels.values())


def test_speed_slider_and_typed_row(thesis):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even")
    ex.fields["rpm"].value = 87.5
    ex.fields["damping_ratio"].value = 0.02
    ex.fields["angles_deg"].value = "0, 50, 101, 132, 148, 268"     # typing switches the row to "typed"
    assert ex.fields["row"].value == "typed"
    a = np.array([0, 50, 101, 132, 148, 268.0])
    e = bitlab.energy_rms(thesis, "torsional", a, 87.5, 0.02)
    e0 = bitlab.energy_rms(thesis, "torsional", bitlab.even_row(6), 87.5, 0.02)
    assert shown(ex.summary.value, "energy")[0] == e
    assert shown(ex.summary.value, "reduction")[0] == pytest.approx(100 * (1 - e / e0), rel=1e-12)
    # the speed curve is energy_rms_batch over the range, the build-up converges to the shown steady value
    speeds, e_row, e_even = ex.speed_curve(ex.shown["inputs"])
    k = 17
    assert e_row[k] == pytest.approx(bitlab.energy_rms(thesis, "torsional", a, speeds[k], 0.02), rel=1e-12)
    assert e_even[k] == pytest.approx(bitlab.energy_rms(thesis, "torsional", bitlab.even_row(6), speeds[k], 0.02),
                                      rel=1e-12)
    line = ex.panels["build"].artists[1]
    b = energy_model(thesis, "torsional", 0.02).build_up(a, 87.5, revolutions=len(line.get_ydata()))
    assert np.allclose(line.get_ydata(), b.rms, rtol=1e-12) and b.steady_rms == pytest.approx(e, rel=1e-12)
    # typing a different count of angles sets the insert count to match
    ex.fields["angles_deg"].value = "0 40 95 180 250"
    assert ex.fields["n_inserts"].value == 5
    assert shown(ex.summary.value, "energy")[0] == bitlab.energy_rms(thesis, "torsional", [0, 40, 95, 180, 250],
                                                                     87.5, 0.02)


def test_bad_values_show_bitlabs_message_beside_the_widget(thesis):
    ex = RowExplorer(thesis, motion="lateral", n_inserts=6, rpm=90.0, row="even")
    ex.fields["damping_ratio"].value = 1.5
    with pytest.raises(ValueError) as err:
        bitlab.energy_rms(thesis, "lateral", bitlab.even_row(6), 90.0, 1.5)
    assert ex.fields["damping_ratio"].message == str(err.value)
    assert ex.shown == {} and "bitlab-invalid" in ex.summary.value
    ex.fields["damping_ratio"].value = 0.01
    assert ex.fields["damping_ratio"].message == "" and ex.shown["energy_j"] > 0
    ex.fields["angles_deg"].value = "0, 5, 120, 240"               # 5 deg gap under the 9 deg rule
    with pytest.raises(ValueError) as err:
        validate_row([0, 5, 120, 240], 9.0)
    assert ex.fields["angles_deg"].message == str(err.value)
    ex.fields["angles_deg"].value = "0, ten, 120"
    assert "'ten' is not a number" in ex.fields["angles_deg"].message
    ex.fields["row"].value = "thesis"
    ex.fields["n_inserts"].value = 12
    assert "6 and 20 inserts only" in ex.fields["row"].message
    ex.fields["n_inserts"].value = 41                               # 41 * 9 > 360
    assert ex.fields["n_inserts"].message.startswith("n_inserts * min_gap_deg = 41 * 9")
    ex.fields["n_inserts"].value = 6
    assert not any(f.message for f in ex.fields.values()) and ex.shown["energy_j"] > 0


def test_bitlab_optimum_row_is_the_stored_chapter6_optimum(thesis):
    ex = RowExplorer(thesis, motion="lateral", n_inserts=6, rpm=60.0, row="bitlab optimum", case="60 rpm")
    rec = next(r for r in json.loads((paths.RESULTS / "chapter6_optima.json").read_text())
               if (r["motion"], r["n_inserts"], r["rpm"]) == ("lateral", 6, [60.0]))
    assert np.array_equal(stored_optimum("lateral", 6, "60"), rec["angles_deg"])
    assert shown(ex.summary.value, "reduction")[0] == pytest.approx(rec["reduction_pct"], rel=1e-9)


def test_optimise_in_background_then_save_the_sweep_record(thesis, tmp_path):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even", results_dir=str(tmp_path))
    ex.search.method.value, ex.search.budget.value, ex.search.seed.value = "polish", "quick", 3
    ex.optimise(wait=True)
    direct = bitlab.optimise_row(thesis, "torsional", 6, 60.0, method="polish", seed=3, budget="quick")
    opt, params = ex.optimum
    assert np.array_equal(opt.angles_deg, direct.angles_deg) and opt.energy_j == direct.energy_j
    assert ex.fields["row"].value == "bitlab optimum" and ex.search.progress.value == 1.0
    assert shown(ex.summary.value, "energy")[0] == bitlab.energy_rms(thesis, "torsional", opt.angles_deg, 60.0)
    path = ex.save()
    assert path.parent == tmp_path
    assert path.name == "motion=torsional_n_inserts=6_rpm=60_method=polish_seed=3_budget=quick.json"
    rec = json.loads(path.read_text())
    back = run_records.read_optimisation_record(path)          # the one run-record schema of sweeps and notebook 05
    assert back.result.reduction_pct == round(direct.reduction_pct, 4) and back.parameters["budget"] == "quick"
    assert rec["result"]["angles_deg"] == [float(x) for x in direct.angles_deg]
    assert rec["cross_speed_change_pct"]["60"] == round(-direct.reduction_pct, 4)        # 1e-4 pp, as stored
    assert back.thesis_case["table"] == "6-5" and back.run is None and back.to_dict() == rec   # Table 6-5's case


def test_cancel_stops_the_search(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=20, rpm=150.0, row="even")
    ex.search.budget.value = "normal"
    ex.search._cancel.set()            # as if Cancel were pressed before the first evaluation returns
    thread = ex.search.start()
    ex.cancel()
    thread.join(60)
    assert not thread.is_alive() and ex.optimum is None
    assert ex.search.status.value.startswith("cancelled after") and ex.search.progress.bar_style == "warning"


def test_optimise_row_callback_sees_every_evaluation_and_can_stop(thesis):
    seen = []
    r = bitlab.optimise_row(thesis, "torsional", 6, 60.0, method="polish", budget="quick",
                            callback=lambda n, best: seen.append((n, best)))
    assert seen == r.history
    with pytest.raises(KeyError):
        bitlab.optimise_row(thesis, "torsional", 6, 60.0, method="ga", callback=lambda n, b: {}[n])
    with pytest.raises(TypeError, match="callback = 3"):
        bitlab.optimise_row(thesis, "torsional", 6, 60.0, callback=3)


def test_contact_pulse_reaches_the_energy(thesis):
    """With the contact pulse selected, the shown energy is bitlab.energy_rms under that pulse."""
    ex = RowExplorer(thesis, motion="axial", n_inserts=6, rpm=90.0, row="even")
    point = shown(ex.summary.value, "energy")[0]
    ex.fields["excitation"].value = "contact pulse"
    ex.fields["pulse_ms"].value = 4.0
    e = bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 90.0, pulse_s=0.004)
    assert shown(ex.summary.value, "energy")[0] == pytest.approx(e, rel=1e-9)
    assert e < point          # a 4 ms pulse carries less energy into the string than a point impulse


def test_helpers():
    assert parse_angles("0, 18;40.5  90") == [0.0, 18.0, 40.5, 90.0]
    with pytest.raises(ValueError, match="is empty"):
        parse_angles("  ")
    assert [nice_ceil(x) for x in (0.7, 1.0, 1.3, 2.6, 7.0, 9e-3)] == [0.8, 1.0, 1.5, 3.0, 8.0, pytest.approx(0.01)]


def _bearing_expected(b, fr, fa, rpm=110.0):
    q = b.max_roller_load_n(fr)
    return {"C_n": b.dynamic_capacity_n(), "C0_n": b.static_capacity_n(), "L10_rev": b.life_mrev(fr, fa) * 1e6,
            "L10_h": b.life_hours(fr, fa, rpm), "S0": b.static_safety_factor(fr, fa),
            "sigma_inner_pa": b.contact_stress(q, "inner").sigma_max_pa}


def test_bearing_calculator_shows_the_bearing_calls():
    calc = BearingCalculator("front")
    ld = thesis_loads()["front"]
    exp = _bearing_expected(thesis_bearings()["front"], ld.radial_n, ld.axial_n)
    for key, value in exp.items():
        assert shown(calc.table.value, f"design-{key}")[0] == value
        assert shown(calc.table.value, f"thesis-{key}")[0] == value
    assert calc.shown["design"]["meets_life"] == (exp["L10_h"] >= REQUIRED_HOURS)
    # the thesis's published Table 8-5 stands beside: 3 million revolutions, 225 h, S0 1.2
    assert "<td style='text-align:right;padding:0 10px'>3e+06</td>" in calc.table.value
    assert ">225<" in calc.table.value and ">1.2<" in calc.table.value
    # a 2 mm longer roller, a 130 rpm bit, the thesis's rating reading, new WOB and torque
    calc.fields["roller_length_in"].value = 1.2 + 2 / 25.4
    calc.fields["bit_rpm"].value = 130.0
    calc.fields["cos_alpha_in_length"].value = False
    calc.fields["wob_lbf"].value = 40000.0
    calc.fields["torque_ftlbf"].value = 12000.0
    ld = thesis_loads(40000.0, 12000.0)["front"]
    b = TaperedRollerBearing(inch_to_m(1.5), 23.0, 25.0, inch_to_m(1.2 + 2 / 25.4), inch_to_m(0.4), 6, 1,
                             RatingAssumptions(cos_alpha_in_length=False))
    for key, value in _bearing_expected(b, ld.radial_n, ld.axial_n, 130.0).items():
        assert shown(calc.table.value, f"design-{key}")[0] == pytest.approx(value, rel=1e-12)
    calc.fields["loads"].value = TYPED
    calc.fields["radial_lbf"].value, calc.fields["axial_lbf"].value = 9000.0, 3000.0
    exp = _bearing_expected(b, lbf_to_n(9000.0), lbf_to_n(3000.0), 130.0)
    assert shown(calc.table.value, "design-S0")[0] == pytest.approx(exp["S0"], rel=1e-12)
    assert calc.shown["design"]["meets_s0"] == (exp["S0"] >= 1.0)


def test_bearing_calculator_bad_values():
    calc = BearingCalculator("back")
    calc.fields["rollers"].value = 40
    with pytest.raises(ValueError) as err:
        thesis_bearings()["back"].__class__(inch_to_m(3.0), 23.0, 25.0, inch_to_m(0.6), inch_to_m(0.6), 40)
    assert calc.fields["rollers"].message == str(err.value) and calc.shown == {}
    calc.fields["rollers"].value = 14
    calc.fields["cup_angle_deg"].value = 20.0
    assert calc.fields["cup_angle_deg"].message.startswith("cup_angle_deg = 20.0 must exceed cone_angle_deg")
    calc.fields["cup_angle_deg"].value = 25.0
    calc.fields["wob_lbf"].value = -5.0
    assert calc.fields["wob_lbf"].message == "wob_lbf = -5.0 is outside the allowed range (0, inf]"
    calc.fields["wob_lbf"].value = 53125.0
    assert calc.shown["design"]["S0"] == pytest.approx(2.80, abs=0.01)     # Table 8-5's back bearing again


def test_explorer_motion_keyword_sets_the_mode_field(thesis):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, row="even")
    assert ex.fields["motion"].widget.value == "torsional"


def test_number_boxes_refuse_what_a_browser_box_would_mangle(thesis):
    """A browser's number box turns a pasted "2.5" into 25 or 2 and drops typed text; the explorers take
    numbers as text, so the kernel sees what was typed and refuses it beside the box."""
    ex = RowExplorer(thesis, motion="axial", n_inserts=20, rpm=150.0, row="even")
    ex.fields["n_inserts"].widget.value = "2.5"                    # what the user pasted, unchanged
    assert ex.fields["n_inserts"].message == "n_inserts = '2.5' is not a whole number; allowed: a count such as 6 or 20"
    assert "no result" in ex.summary.value.lower() or ex.shown == {} or "2.5" not in ex.summary.value
    ex.fields["n_inserts"].widget.value = "6"
    assert ex.fields["n_inserts"].message == "" and ex.shown["energy_j"] == bitlab.energy_rms(
        thesis, "axial", bitlab.even_row(6), 150.0)
    ex.fields["damping_ratio"].widget.value = "one percent"
    assert ex.fields["damping_ratio"].message.startswith("damping_ratio = 'one percent' is not a number")
    ex.fields["damping_ratio"].widget.value = "0.02"
    assert ex.shown["energy_j"] == bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 150.0, 0.02)
    calc = BearingCalculator("back")
    calc.fields["rollers"].widget.value = "14.5"
    assert calc.fields["rollers"].message.startswith("rollers = '14.5' is not a whole number") and calc.shown == {}


def test_slider_arrow_steps_stay_on_the_slider_grid(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=6, rpm=150.0, row="even")
    ex.fields["rpm"].widget.value = 150.00000000000003     # what arrow keys leave (steps of 0.5 added in binary)
    assert ex.fields["rpm"].widget.value != 150.0 and ex.inputs()["rpm"] == 150.0
    assert ex.shown["energy_j"] == bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 150.0)


def test_save_with_an_empty_folder_is_refused_not_written_at_the_root(thesis, monkeypatch):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even")
    ex.search.method.value, ex.search.budget.value = "polish", "quick"
    ex.optimise(wait=True)
    before = set(paths.ROOT.iterdir())
    ex.search.folder.value = "  "
    with pytest.raises(ValueError, match=r"^folder = '' is empty"):
        ex.save()
    ex.search._save_clicked()
    assert "folder = &#x27;&#x27; is empty" in ex.search.saved.value and set(paths.ROOT.iterdir()) == before


def test_contact_pulse_box_defaults_to_the_contact_arc(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=6, rpm=90.0, row="even")
    ex.fields["excitation"].value = "contact pulse"
    assert ex.fields["pulse_ms"].value == "arc"
    e = bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 90.0, pulse_s="arc")
    d_ms = contact_duration_s(90.0) * 1e3
    assert shown(ex.summary.value, "energy")[0] == pytest.approx(e, rel=1e-9) and f"{d_ms:.1f} ms (contact arc)" in ex.summary.value
    assert e == pytest.approx(bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 90.0, pulse_s=d_ms / 1e3), rel=1e-9)
    ex.fields["pulse_ms"].value = "four"
    assert ex.fields["pulse_ms"].message.startswith("pulse_ms = 'four' is not a number")


def test_a_gap_the_thesis_row_breaks_is_shown_beside_the_row_not_the_typed_angles(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=20, rpm=150.0, row="thesis")
    ex.fields["min_gap_deg"].value = 15.0
    assert ex.fields["angles_deg"].message == ""
    assert ex.fields["row"].message.startswith("row = 'thesis' (Table 6-9): the gap from")
    assert "below min_gap_deg = 15" in ex.fields["row"].message and ex.shown == {}


@pytest.mark.parametrize("method, budget", [("de", "quick"), ("polish", "normal"), ("best", "quick")])
def test_progress_expectation_covers_a_real_search(thesis, method, budget):
    """The progress bar's expected count is not below what the search takes (it used to sit at 99 % while
    differential evolution ran 2.6x longer than expected)."""
    opt = bitlab.optimise_row(thesis, "torsional", 6, 60.0, method=method, budget=budget, seed=1)
    expected = search_mod.expected_evaluations(method, budget, 6)
    assert 0.5 * expected <= opt.evaluations <= 1.15 * expected
