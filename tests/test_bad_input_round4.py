"""Bad input, round four: a failed redo keeps the earlier good record; the explorer's sliders; damping's range."""
import json
import sys
import warnings
from pathlib import Path

import ipywidgets as w
import nbformat
import pandas as pd
import pytest

import bitlab
from bitlab.explore import RowExplorer
from bitlab.explore.common import parse_slider_text
from bitlab.runs import cli, store
from bitlab.runs import sweep as sw
from bitlab.runs.engine import RedoFailedWarning

TESTS = Path(__file__).resolve().parent
linux_only = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the sweeps' workers fork")


def flaky(params):
    """Tiny task: ``x**2``, or an error while the file ``params['fail_if']`` exists (the redo's pass)."""
    if Path(params["fail_if"]).exists():
        raise ValueError(f"x = {params['x']}: told to fail")
    return {"square": params["x"] ** 2}


def stored(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*")
            if p.is_file() and p.name != store.LOCK_FILE}


# ---------------------------------------------------------------------- a failed redo keeps the good record
@linux_only
def test_a_failed_redo_of_a_task_keeps_the_earlier_record_and_row(tmp_path):
    out, marker = tmp_path / "o", tmp_path / "fail-now"
    grid = {"x": [1, 2]}
    first = sw.sweep(flaky, grid, out=out, fixed={"fail_if": str(marker)})
    assert list(first["square"]) == [1, 4]
    before, row_before = stored(out / "flaky"), pd.read_csv(out / "flaky" / "sweep.csv")
    marker.touch()                                           # every redo now fails
    with pytest.warns(RedoFailedWarning) as caught:
        again = sw.sweep(flaky, grid, out=out, rerun="all", fixed={"fail_if": str(marker)})
    assert [str(w.message) for w in caught] == [
        f"sweep 'flaky': the redo of run {run} failed (ValueError: x = {x}: told to fail); its earlier record is kept"
        for run, x in zip(first["run"], grid["x"])]
    assert list(again["action"]) == ["kept", "kept"] and list(again["status"]) == ["ok", "ok"]
    assert list(again["square"]) == [1, 4]
    kept_note = r"the redo failed \(ValueError: x = \d: told to fail\); the earlier record is kept"
    assert again["note"].str.contains(kept_note).all()
    assert [r for r, _ in again.attrs["redo_failed"]] == list(again["run"])
    after = stored(out / "flaky")
    table = pd.read_csv(out / "flaky" / "sweep.csv")
    for name in ("sweep.csv", "sweep.parquet"):
        before.pop(name, None), after.pop(name, None)
    assert after == before                                   # every record and result byte for byte
    cols = ["run", "x", "square", "status"]
    assert table[cols].equals(row_before[cols])              # the table's rows are the good runs'
    assert not (out / "flaky" / store.STAGING_DIR).exists()
    marker.unlink()                                          # a redo that succeeds replaces the record
    with warnings.catch_warnings():
        warnings.simplefilter("error", RedoFailedWarning)
        third = sw.sweep(flaky, grid, out=out, rerun="all", fixed={"fail_if": str(marker)})
    assert list(third["action"]) == ["ran", "ran"] and third.attrs["redo_failed"] == []


@linux_only
def test_a_failed_redo_replaces_a_failed_record(tmp_path):
    """Only a good record is kept: an earlier failure is replaced by the new one (the policy 'failed')."""
    out, marker = tmp_path / "o", tmp_path / "fail-now"
    marker.touch()
    first = sw.sweep(flaky, {"x": [3]}, out=out, fixed={"fail_if": str(marker)})
    assert list(first["status"]) == ["failed"]
    with warnings.catch_warnings():
        warnings.simplefilter("error", RedoFailedWarning)
        again = sw.sweep(flaky, {"x": [3]}, out=out, rerun="failed", fixed={"fail_if": str(marker)})
    assert list(again["action"]) == ["ran"] and list(again["status"]) == ["failed"]
    assert "told to fail" in again["error"].iloc[0]


def failing_notebook(path: Path) -> None:
    """A notebook writing ``result.json`` (``twice``) unless the file named by its parameter ``fail_if`` exists."""
    params = nbformat.v4.new_code_cell("x = 1\nfail_if = ''\nresult_dir = ''", metadata={"tags": ["parameters"]})
    body = nbformat.v4.new_code_cell(
        "import json, pathlib\n"
        "if pathlib.Path(fail_if).exists():\n"
        "    raise RuntimeError(f'x = {x}: told to fail')\n"
        "(pathlib.Path(result_dir) / 'result.json').write_text(json.dumps({'result': {'twice': 2 * x}}))")
    nb = nbformat.v4.new_notebook(cells=[params, body])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, str(path))


@linux_only
def test_cli_rerun_all_whose_redo_fails_keeps_the_good_record(tmp_path, capsys):
    nb, out, marker = tmp_path / "probe.ipynb", tmp_path / "o", tmp_path / "fail-now"
    failing_notebook(nb)
    argv = ["sweep", str(nb), "--grid", "x=1,2", "-p", f"fail_if={marker}", "--out", str(out), "--no-progress"]
    assert cli.main(argv) == 0
    runs = out / "probe"
    before, table_before = stored(runs), pd.read_csv(runs / "sweep.csv")
    assert list(table_before["result.twice"]) == [2, 4]
    capsys.readouterr()
    marker.write_text("x=2 only")       # the notebook raises for every run: make x=1's redo succeed instead
    cell = nbformat.read(str(nb), as_version=4)
    cell.cells[1].source = cell.cells[1].source.replace("if pathlib.Path(fail_if).exists():",
                                                        "if pathlib.Path(fail_if).exists() and x == 2:")
    nbformat.write(cell, str(nb))
    rc = cli.main(argv + ["--rerun", "all"])
    captured = capsys.readouterr()
    assert rc == 1
    assert "sweep of probe.ipynb: 1 ran, 0 already done, 1 failed" in captured.out
    x2 = table_before["run"].iloc[1]
    assert (f"kept: {x2}: the redo failed (RuntimeError: x = 2: told to fail in cell 3); "
            "the earlier record is kept") in captured.err
    table = pd.read_csv(runs / "sweep.csv")
    assert list(table["status"]) == ["ok", "ok"] and list(table["action"]) == ["ran", "kept"]
    assert list(table["result.twice"]) == [2, 4]
    for col in ("run", "status", "seconds", "bitlab_version", "result.twice"):
        assert table[col].iloc[1] == table_before[col].iloc[1]          # x=2's row is the good run's
    after = stored(runs)
    for name in [n for n in before if n.startswith(x2)]:
        assert after[name] == before[name]                              # x=2's record, notebook, result
    rec, problem = store.verified_record(runs / x2, {"x": 2, "fail_if": str(marker)})
    assert problem is None and rec["status"] == "ok"
    x1 = table_before["run"].iloc[0]
    assert after[f"{x1}/provenance.json"] != before[f"{x1}/provenance.json"]   # x=1 was redone
    assert not (runs / store.STAGING_DIR).exists()


# ---------------------------------------------------------------------- the explorer's sliders


def typed(field, text: str) -> None:
    """Type ``text`` into a slider's number box as the browser does: a state update of the Text model."""
    field.readout.set_state({"value": text})


def counted(ex) -> list:
    calls = []
    real = ex.update
    ex.update = lambda *a: (calls.append(1), real(*a))
    return calls


def test_sliders_have_no_typed_readout_but_a_box_that_refuses_what_is_beyond_them(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=6, rpm=150.0, row="even")
    rpm, span = ex.fields["rpm"], ex.fields["speed_range"]
    assert rpm.widget.readout is False and span.widget.readout is False       # nothing the browser clamps
    assert rpm.readout.value == "150" and span.readout.value == "30, 250"
    calls = counted(ex)
    typed(rpm, "500")                       # what the browser's readout would have turned into 300
    assert rpm.message == ("rpm = 500 is outside the slider's range; allowed: 10 to 300 (type a number within it, "
                           "or move the slider)")
    assert rpm.widget.value == 150.0 and ex.shown == {} and len(calls) == 1
    typed(rpm, "87.3")                      # within the range: taken as typed, the slider follows
    assert rpm.message == "" and rpm.widget.value == 87.3 and len(calls) == 2
    assert ex.shown["energy_j"] == bitlab.energy_rms(thesis, "axial", bitlab.even_row(6), 87.3)
    rpm.widget.value = 120.5                # a drag: the box follows, one redraw
    assert rpm.readout.value == "120.5" and len(calls) == 3 and ex.inputs()["rpm"] == 120.5
    typed(span, "30, 500")
    assert span.message.startswith("speed_range = '30, 500': 500 is outside the slider's range; allowed: 5 to 400")
    assert span.widget.value == (30.0, 250.0) and ex.shown == {}
    typed(span, "250, 40")
    assert span.message == "speed_range = (250, 40) is empty; allowed: low < high (rpm)"
    assert span.widget.value == (30.0, 250.0)
    typed(span, "40; 200")
    assert span.message == "" and span.widget.value == (40.0, 200.0) and ex.shown["inputs"]["speed_range"] == (40, 200)
    typed(rpm, "fast")
    assert rpm.message.startswith("rpm = 'fast' is not a number")


def test_a_speed_beyond_the_slider_given_to_the_explorer_is_refused_not_clamped(thesis):
    ex = RowExplorer(thesis, motion="axial", n_inserts=6, rpm=450.0, row="even", speed_range=(1.0, 250.0))
    assert ex.fields["rpm"].readout.value == "450" and ex.fields["rpm"].message.startswith("rpm = 450 is outside")
    assert ex.fields["speed_range"].message.startswith("speed_range = '1, 250': 1 is outside")
    assert ex.shown == {}
    ex.fields["rpm"].value, ex.fields["speed_range"].value = 150.0, (30.0, 250.0)
    assert ex.shown["inputs"]["rpm"] == 150.0 and ex.fields["rpm"].widget.value == 150.0


@pytest.mark.parametrize("text, words", [("", "rpm = '' is empty"), ("nan", "is not finite"),
                                         ("9.99", "rpm = 9.99 is outside"), ("300.5", "rpm = 300.5 is outside")])
def test_parse_slider_text_refusals(text, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(")):
        parse_slider_text(text, w.FloatSlider(value=150, min=10, max=300, step=0.5), "rpm")
    assert parse_slider_text("300", w.FloatSlider(value=150, min=10, max=300), "rpm") == 300.0
    with pytest.raises(ValueError, match="is not two numbers"):
        parse_slider_text("30", w.FloatRangeSlider(value=(30, 40), min=5, max=400), "speed_range")


# ---------------------------------------------------------------------- damping's range, the long-search warning
def test_damping_range_is_the_one_the_help_and_the_refusal_give(capsys):
    from bitlab.vibration.damping import DAMPING_RATIO_RANGE

    assert DAMPING_RATIO_RANGE == (1e-6, 0.999)
    with pytest.raises(SystemExit):
        cli.main(["optimise", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert ("modal damping ratio, a fraction of critical in [1e-06, 0.999], where the steady energy is accurate"
            in help_text)
    for zeta in ("1e-20", "0.999999999999"):
        with pytest.raises(SystemExit) as exit_info:
            cli.main(["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "150", "--damping", zeta])
        err = capsys.readouterr().err
        assert exit_info.value.code == 2
        assert f"--damping = {zeta} is outside the allowed range [1e-06, 0.999]" in err
        assert "accurate to 1e-9 against the state-space reference only there" in err


class Stop(Exception):
    pass


def stop(evaluations, best):
    raise Stop


@pytest.mark.parametrize("budget, hint", [("quick", "fewer inserts, a larger min_gap_deg (less slack) or a coarser mesh"
                                                    " is faster"),
                                          ("normal", "a coarser mesh or budget='quick' is faster")])
def test_the_long_search_warning_points_at_the_caller_and_suggests_what_helps(thesis, budget, hint, monkeypatch):
    # the warning's text and where it points do not depend on how long the search is: every search is "long" here
    # (the 400-insert search that crosses the real threshold is test_bad_input_round3's)
    from bitlab.patterns import search
    monkeypatch.setattr(search, "LONG_SEARCH_S", 0.0)
    with pytest.warns(UserWarning, match="estimated at up to") as caught:
        with pytest.raises(Stop):
            bitlab.optimise_row(thesis, "axial", 6, 150.0, budget=budget, method="de", callback=stop)
    assert len(caught) == 1 and str(caught[0].message).endswith(hint)
    assert caught[0].filename == __file__                 # the line that called optimise_row, not bitlab's wrapper


@pytest.mark.parametrize("call, words", [
    (lambda: sw.sweep("energy", {"rpm": 150}), "grid['rpm'] = 150 is an int, not a list of values"),
    (lambda: sw.sweep("energy", 5), "grid = 5 is an int; allowed: a dict"),
    (lambda: sw.sweep("energy", {"rpm": [150.0]}, fixed=["x"]), "fixed = ['x'] is a list; allowed: a dict"),
])
def test_type_refusals_name_the_type_with_its_article(call, words):
    with pytest.raises(TypeError) as info:
        call()
    assert words in str(info.value)



def test_a_search_announces_its_cost_unless_told_not_to(thesis, monkeypatch):
    from bitlab.patterns import search
    monkeypatch.setattr(search, "LONG_SEARCH_S", 0.0)       # every search is "long"
    with pytest.warns(UserWarning, match="estimated at up to"):
        loud = bitlab.optimise_row(thesis, "axial", 6, 150.0, budget="quick", method="de")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quiet = bitlab.optimise_row(thesis, "axial", 6, 150.0, budget="quick", method="de", announce_cost=False)
    assert quiet.reduction_pct == loud.reduction_pct        # the estimate's own evaluations change nothing


def test_bitlabs_own_studies_never_announce_a_machine_dependent_cost():
    # a warning that depends on this machine's speed would reach the stored outputs of the notebooks
    import ast
    calls = []
    for path in sorted((Path(bitlab.__file__).parent / "thesis").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "optimise_row":
                quiet = any(k.arg == "announce_cost" and isinstance(k.value, ast.Constant) and k.value.value is False
                            for k in node.keywords)
                calls.append((path.name, node.lineno, quiet))
    assert len(calls) >= 15
    assert [c for c in calls if not c[2]] == []
