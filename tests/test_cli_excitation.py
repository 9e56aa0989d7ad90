"""The excitation through the user's doors: ``bitlab optimise --part/--pulse-s arc/--pulse-shape``,
:func:`bitlab.runs.parameters.optimisation_parameters`, notebook 05a (papermill) and the sweeps."""
import json
import time

import papermill
import pytest

import bitlab
from bitlab import paths
from bitlab.runs import cli, single_run, sweep
from bitlab.runs.parameters import optimisation_parameters, optimisation_result_name, run_pulse_s
from bitlab.vibration.contact import contact_duration_s

NB_05A = paths.NOTEBOOKS / "05a-one-optimisation.ipynb"
QUICK = ["--method", "polish", "--budget", "quick"]


def energy(thesis, angles, rpm, **excitation):
    return bitlab.energy_rms(thesis, "axial", angles, rpm, **excitation)


# ---------------------------------------------------------------------- bitlab optimise
def test_cli_vibration_part_with_arc_pulses_is_the_direct_energy(thesis, capsys):
    assert cli.main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "150", "--part", "vibration",
                     "--pulse-s", "arc", *QUICK, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["part"] == "vibration" and out["pulse_s"] == "arc" and "pulse_shape" not in out   # default dropped
    angles = out["angles_deg"]
    e = energy(thesis, angles, 150.0, pulse_s="arc", part="vibration")
    e0 = energy(thesis, bitlab.even_row(4), 150.0, pulse_s="arc", part="vibration")
    assert out["energy_j"] == pytest.approx(e, rel=1e-9)
    assert out["even_energy_j"] == pytest.approx(e0, rel=1e-9)
    assert out["reduction_pct"] == pytest.approx(100.0 * (1.0 - e / e0), rel=1e-9)
    # the even row's total energy is another number (1.4 % more, the static deflection): the part is passed on
    assert energy(thesis, bitlab.even_row(4), 150.0, pulse_s="arc") / e0 == pytest.approx(1.01373, rel=1e-4)
    # the cross-speed table uses the same excitation, with the arc's duration at each speed
    for rpm in (60.0, 90.0):
        change = 100.0 * (energy(thesis, angles, rpm, pulse_s="arc", part="vibration")
                          / energy(thesis, bitlab.even_row(4), rpm, pulse_s="arc", part="vibration") - 1.0)
        assert out["cross_speed_change_pct"][f"{rpm:g}"] == pytest.approx(change, rel=1e-6)


def test_cli_loading_pulse_shape_is_the_direct_energy(thesis, capsys):
    assert cli.main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "150", "--pulse-s", "0.004",
                     "--pulse-shape", "loading", *QUICK, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pulse_shape"] == "loading" and out["pulse_s"] == 0.004 and "part" not in out
    loading = energy(thesis, bitlab.even_row(4), 150.0, pulse_s=0.004, pulse_shape="loading")
    assert out["even_energy_j"] == pytest.approx(loading, rel=1e-9)
    assert out["energy_j"] == pytest.approx(energy(thesis, out["angles_deg"], 150.0, pulse_s=0.004,
                                                   pulse_shape="loading"), rel=1e-9)
    assert abs(loading / energy(thesis, bitlab.even_row(4), 150.0, pulse_s=0.004) - 1.0) > 1e-6   # not a half sine


def test_cli_says_which_part_and_pulse_it_used(capsys):
    assert cli.main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "60", "150", "--part", "vibration",
                     "--pulse-s", "arc", *QUICK]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1] == "energy: vibration energy about the static deflection under the mean force (J)"
    assert lines[2] == ("pulses: half-sine contact pulses over the contact arc: "
                        f"{contact_duration_s(60.0) * 1e3:.1f} ms at 60 rpm, {contact_duration_s(150.0) * 1e3:.1f} ms "
                        "at 150 rpm") == "pulses: half-sine contact pulses over the contact arc: 27.4 ms at 60 rpm, " \
                                         "11.0 ms at 150 rpm"
    assert cli.main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "150", "--pulse-s", "0.004",
                     "--pulse-shape", "loading", *QUICK]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1] == "energy: total energy, KE + PE including the static deflection (J, the thesis's objective)"
    assert lines[2] == "pulses: loading contact pulses of 4 ms"
    assert cli.main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "150", *QUICK]) == 0
    assert capsys.readouterr().out.splitlines()[2] == "pulses: point impulses (the thesis's)"


@pytest.mark.parametrize("extra, words", [
    (["--part", "static"], ["argument --part: invalid choice: 'static'", "'total', 'vibration'"]),
    (["--pulse-shape", "square"], ["argument --pulse-shape: invalid choice: 'square'", "'half-sine', 'loading'"]),
    (["--pulse-s", "arc2"], ["--pulse-s = 'arc2' is neither a duration nor \"arc\"", "a duration in seconds >= 0"]),
    (["--pulse-s", "-1"], ["--pulse-s = -1.0 s is outside the allowed range [0, one cone revolution]"]),
    (["--pulse-s", "0.3"], ["--pulse-s = 0.3 s is longer than one cone revolution (0.2 s", "[0, 0.2] s"]),
    # 0.4 s fits at 60 rpm (0.5 s) but not at the cross speed 90 rpm (1/3 s): refused before the search
    (["--pulse-s", "0.4", "--rpm", "60"], ["at the cross speed 90 rpm (--cross): --pulse-s = 0.4 s",
                                            "[0, 0.333333] s"]),
    (["--pulse-s", "arc", "--cone-ratio", "20"], ["--cone-ratio = 20.0 is outside the allowed range (0, 10]"]),
])
def test_cli_refuses_bad_excitation_naming_the_flag(extra, words, capsys):
    t0 = time.perf_counter()
    with pytest.raises(SystemExit) as exc:
        cli.main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "150", *extra])
    assert exc.value.code == 2 and time.perf_counter() - t0 < 10
    err = capsys.readouterr().err
    for w in words:
        assert w in err
    assert "Traceback" not in err and "pulse_s" not in err and "pulse_shape" not in err and "part =" not in err


def test_cli_help_gives_the_units_and_choices():
    text = cli.build_parser()._subparsers._group_actions[0].choices["optimise"].format_help()
    flat = " ".join(text.split())
    assert "--part {total,vibration}" in flat and "--pulse-shape {half-sine,loading}" in flat
    assert "--pulse-s SECONDS|arc" in flat
    assert "energy minimised (J)" in flat and "contact duration of each insert's pulse (s, >= 0" in flat
    assert "arc = the contact arc's duration at each speed (about 11 ms at 150 rpm)" in flat
    assert cli.OPTIMISE_FLAGS["part"] == "--part" and cli.OPTIMISE_FLAGS["pulse_shape"] == "--pulse-shape"
    assert cli.in_flags("part = 'x' and pulse_shape = 'y' and pulse_s = 1") == \
        "--part = 'x' and --pulse-shape = 'y' and --pulse-s = 1"


# ---------------------------------------------------------------------- optimisation_parameters
def test_parameters_take_arc_part_and_pulse_shape():
    p = optimisation_parameters(pulse_s="arc", rpm=[60, 150])
    assert p["rpm"] == [60.0, 150.0] and p["pulse_s"] == "arc"
    assert p["part"] == "total" and p["pulse_shape"] == "half-sine"
    assert run_pulse_s(p, 60.0) == contact_duration_s(60.0) == pytest.approx(0.0274361, rel=1e-5)
    assert run_pulse_s(p, 150.0) == pytest.approx(0.0109744, rel=1e-5)
    assert run_pulse_s(optimisation_parameters(pulse_s=0.004), 150.0) == 0.004
    q = optimisation_parameters(part="vibration", pulse_shape="loading", pulse_s=0.004)
    assert (q["part"], q["pulse_shape"], q["pulse_s"]) == ("vibration", "loading", 0.004)
    # the defaults keep the old file names; other values name themselves
    assert optimisation_result_name(optimisation_parameters()) == "motion=axial_n_inserts=20_rpm=150_method=best_seed=0.json"
    assert optimisation_result_name(optimisation_parameters(pulse_s="arc", part="vibration")) == \
        "motion=axial_n_inserts=20_rpm=150_method=best_seed=0_pulse_s=arc_part=vibration.json"


@pytest.mark.parametrize("kwargs, match", [
    (dict(part="x"), r"^part = 'x' is not one of \['total', 'vibration'\]$"),
    (dict(part=None), r"^part = None is not one of"),
    (dict(pulse_shape="square"), r"^pulse_shape = 'square' is not one of \['half-sine', 'loading'\]$"),
    (dict(pulse_s="arc2"), r"^pulse_s = 'arc2' is neither a duration nor \"arc\"; allowed: a duration in seconds >= 0"),
    (dict(pulse_s="ARC"), r"^pulse_s = 'ARC' is neither"),
    (dict(pulse_s=[0.004] * 20), r"^pulse_s = \[0.004, .* is neither a duration nor \"arc\""),
    (dict(pulse_s=-1.0), r"^pulse_s = -1.0 s is outside the allowed range \[0, one cone revolution\]"),
    (dict(pulse_s=0.3, rpm=[60, 150]), r"^pulse_s = 0.3 s is longer than one cone revolution \(0.2 s"),
    (dict(pulse_s="arc", cone_to_bit_ratio=11.0), r"^cone_to_bit_ratio = 11.0 is outside the allowed range \(0, 10\]"),
])
def test_parameters_refuse_bad_excitation_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        optimisation_parameters(**kwargs)


def test_single_run_passes_part_and_pulse_shape(thesis):
    p = optimisation_parameters(n_inserts=4, method="polish", budget="quick", pulse_s=0.004, part="vibration",
                                pulse_shape="loading")
    opt = single_run.optimise(thesis, p)
    assert (opt.part, opt.pulse_shape, opt.pulse_s) == ("vibration", "loading", 0.004)
    assert opt.even_energy_j == pytest.approx(energy(thesis, bitlab.even_row(4), 150.0, pulse_s=0.004,
                                                     part="vibration", pulse_shape="loading"), rel=1e-9)
    assert opt.energy_j == pytest.approx(energy(thesis, opt.angles_deg, 150.0, pulse_s=0.004, part="vibration",
                                                pulse_shape="loading"), rel=1e-9)


# ---------------------------------------------------------------------- notebook 05a and the sweeps
def test_notebook_05a_declares_the_excitation_with_types():
    declared = papermill.inspect_notebook(str(NB_05A))
    assert {k: (declared[k]["inferred_type_name"], declared[k]["default"]) for k in ("pulse_s", "part", "pulse_shape")} \
        == {"pulse_s": ("float", "0.0"), "part": ("str", '"total"'), "pulse_shape": ("str", '"half-sine"')}


def test_papermill_05a_vibration_part_with_arc_pulses(thesis, tmp_path):
    params = dict(n_inserts=4, method="polish", budget="quick", part="vibration", pulse_s="arc",
                  result_dir=str(tmp_path))
    papermill.execute_notebook(str(NB_05A), str(tmp_path / "out.ipynb"), parameters=params, cwd=str(paths.NOTEBOOKS),
                               kernel_name="python3", progress_bar=False)
    files = [f.name for f in tmp_path.glob("*.json")]
    assert files == ["motion=axial_n_inserts=4_rpm=150_method=polish_seed=0_budget=quick_pulse_s=arc_part=vibration.json"]
    rec = json.loads((tmp_path / files[0]).read_text())
    assert rec["parameters"]["part"] == "vibration" and rec["parameters"]["pulse_s"] == "arc"
    assert rec["parameters"]["pulse_shape"] == "half-sine"
    res = rec["result"]
    assert res["part"] == "vibration" and res["pulse_s"] == "arc"
    e = energy(thesis, res["angles_deg"], 150.0, pulse_s="arc", part="vibration")
    e0 = energy(thesis, bitlab.even_row(4), 150.0, pulse_s="arc", part="vibration")
    # stored at the precision they have: energies to 7 significant digits, the reduction to 1e-4 pp
    assert res["energy_j"] == pytest.approx(e, rel=5e-7) and res["energy_j"] == float(f"{e:.7g}")
    assert res["even_energy_j"] == pytest.approx(e0, rel=5e-7)
    assert res["reduction_pct"] == pytest.approx(100.0 * (1.0 - e / e0), abs=5e-5)


def test_sweep_of_05a_validates_the_excitation_before_any_kernel():
    sweep.validate_runs(NB_05A, [{"part": "vibration", "pulse_s": "arc", "pulse_shape": "loading", "rpm": 60.0}])
    for run, match in (({"part": "static"}, r"part = 'static' is not one of"),
                       ({"pulse_s": "arc2"}, r"pulse_s = 'arc2' is neither"),
                       ({"pulse_shape": "square"}, r"pulse_shape = 'square'"),
                       ({"pulse_s": 0.3, "rpm": 150.0}, r"pulse_s = 0.3 s is longer than one cone revolution")):
        with pytest.raises(ValueError, match=match):
            sweep.validate_runs(NB_05A, [run])


def test_pure_python_sweep_passes_part_and_arc(thesis):
    t = sweep.sweep("optimise", {"motion": ["torsional"], "n_inserts": [3], "rpm": [150.0], "method": ["polish"],
                                 "budget": ["quick"], "pulse_s": ["arc"], "part": ["total", "vibration"]})
    assert list(t["status"]) == ["ok", "ok"]
    for part, e0 in zip(t["part"], t["even_energy_j"]):
        assert e0 == pytest.approx(bitlab.energy_rms(thesis, "torsional", bitlab.even_row(3), 150.0, pulse_s="arc",
                                                     part=part), rel=1e-9)
    assert t["even_energy_j"].iloc[0] > t["even_energy_j"].iloc[1]        # the static part is left out
