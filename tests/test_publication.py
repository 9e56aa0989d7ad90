"""The compendium as a publication (issue 12): tables, figures, clean re-runs, the book, one-run records."""
import json
import math
import re

import numpy as np
import pandas as pd
import pytest


from bitlab import paths, plotting, provenance, tables
from bitlab.runs import book, execution, links, records, single_run
from bitlab.runs.parameters import optimisation_parameters, optimisation_result_name


# ----------------------------------------------------------------------------------------- tables
def test_precision_rules():
    assert tables.format_value(88.5161, "percent") == "88.5"
    assert tables.format_value(-0.00001, "percent") == "0.0"          # no "-0.0"
    assert tables.format_value(0.002441120046, "sig") == "0.00244"    # energies: 3 significant figures
    assert tables.format_value(16.0, "count") == "16"                 # counts: integers, not "16.0000"
    assert tables.format_value(float("nan")) == tables.MISSING
    assert tables.format_value(None) == tables.MISSING
    assert tables.format_value(1.5e-8, "sig") == "1.50e-08"


def test_columns_choose_their_precision_and_text_is_not_truncated():
    long = "a reason that is much longer than ninety characters " * 4
    df = pd.DataFrame({"claim": ["x", "y"], "reduction (%)": [88.5161, -0.00001], "energy (J)": [0.00244112, 0.0213],
                       "rollers": [16, 5], "reason": [long, "short"]})
    t = tables.show(df, index=False)
    assert list(t.text["reduction (%)"]) == ["88.5", "0.0"]
    assert list(t.text["energy (J)"]) == ["0.00244", "0.0213"]
    assert list(t.text["rollers"]) == ["16", "5"]
    assert long.strip() in t.to_html() and long.strip() in repr(t)


def test_table_output_is_deterministic_and_has_no_memory_address():
    df = pd.DataFrame({"a (%)": [1.23, 4.56]})
    one, two = tables.show(df, caption="c"), tables.show(df.copy(), caption="c")
    assert one.to_html() == two.to_html()
    assert " at 0x" not in repr(one)
    assert "text-align: left" in one.to_html()
    with pytest.raises(TypeError, match="df = list"):
        tables.show([1, 2])


# ---------------------------------------------------------------------------------------- figures
def test_save_figure_is_deterministic_svg_and_300_dpi_png(tmp_path, monkeypatch):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    monkeypatch.setenv(paths.OUTPUT_ENV, str(tmp_path))
    digests = []
    for _ in range(2):
        fig, ax = plt.subplots(figsize=(2, 2))
        ax.plot([0, 1], [0, 1])
        ax.set_xlabel(r"$\gamma = D\cos\alpha/d_m$")
        png = plotting.save_figure(fig, "probe", alt="a rising line")
        plt.close(fig)
        digests.append((png.read_bytes(), png.with_suffix(".svg").read_bytes()))
    assert digests[0] == digests[1]
    dpi = Image.open(png).info["dpi"]
    assert abs(dpi[0] - 300) < 1
    svg = png.with_suffix(".svg").read_text()
    assert "a rising line" in svg and "<dc:date>" not in svg
    with pytest.raises(ValueError, match="name = 'a/b'"):
        plotting.save_figure(None, "a/b")


def test_time_grid_resolves_the_highest_mode():
    from bitlab.vibration.figures import resolved_time_grid
    t = resolved_time_grid(1200.0, 0.05)
    assert t[0] == 0 and t[-1] >= 0.05 - 1e-12
    assert np.isclose(t[1] - t[0], 1 / (20 * 1200.0))
    with pytest.raises(ValueError, match="f_max_hz"):
        resolved_time_grid(0.0, 1.0)


# ---------------------------------------------------------------------------------- clean re-runs
def _executed_notebook(root):
    return {"metadata": {"papermill": {"start_time": "2026-12-14T04:00:00", "end_time": "2026-12-14T04:01:00",
                                       "duration": 60.1, "exception": None, "input_path": f"{root}/notebooks/x.ipynb",
                                       "output_path": f"{root}/notebooks/x.ipynb", "parameters": {"rpm": 90}}},
            "cells": [{"cell_type": "code", "metadata": {"papermill": {"duration": 1.2, "status": "completed"},
                                                          "execution": {"iopub.execute_input": "2026-12-14"},
                                                          "tags": ["parameters"]},
                       "outputs": [{"output_type": "stream", "name": "stderr",
                                    "text": [f"{root}/.venv/lib/x.py:1: UserWarning: w\n"]},
                                   {"output_type": "execute_result", "metadata": {},
                                    "data": {"text/plain": f"'{root}/results/a.json'"}}]}]}


def test_strip_volatile_removes_times_and_absolute_paths(tmp_path):
    nb = execution.strip_volatile(_executed_notebook(tmp_path), root=tmp_path)
    pm = nb["metadata"]["papermill"]
    assert set(pm) == {"input_path", "output_path", "parameters"}
    assert pm["input_path"] == "notebooks/x.ipynb" and pm["parameters"] == {"rpm": 90}
    cell = nb["cells"][0]
    assert cell["metadata"] == {"tags": ["parameters"]}
    text = json.dumps(nb)
    assert str(tmp_path) not in text
    assert cell["outputs"][0]["text"] == ".venv/lib/x.py:1: UserWarning: w\n"
    again = execution.strip_volatile(json.loads(text), root=tmp_path)
    assert json.dumps(again) == text                                      # idempotent


def test_stored_notebooks_carry_no_volatile_metadata():
    for nb_path in sorted(paths.NOTEBOOKS.glob("[0-9][0-9]*-*.ipynb")):
        raw = nb_path.read_text()
        assert str(paths.ROOT) not in raw, nb_path.name
        nb = json.loads(raw)
        assert not {"start_time", "end_time", "duration"} & set(nb["metadata"].get("papermill", {})), nb_path.name
        assert all("papermill" not in c.get("metadata", {}) and "execution" not in c.get("metadata", {})
                   for c in nb["cells"]), nb_path.name


def test_runtimes_rewritten_only_when_far_off(tmp_path, monkeypatch):
    monkeypatch.setattr(execution, "RUNTIMES_FILE", tmp_path / "runtimes.json")
    assert execution.update_runtimes({"02-x": 2.9, "06-y": 34.0})
    assert execution.read_runtimes() == {"02-x": 3.0, "06-y": 30.0}
    assert not execution.update_runtimes({"02-x": 3.6, "06-y": 41.0})   # within a factor 1.5: untouched
    assert execution.update_runtimes({"06-y": 80.0})
    assert execution.read_runtimes()["06-y"] == 80.0
    with pytest.raises(ValueError, match="factor = 1"):
        execution.update_runtimes({}, factor=1)


def test_revision_fixed_by_the_caller(monkeypatch):
    monkeypatch.setenv(provenance.REVISION_VARIABLE, "abc123")
    assert provenance.git_revision() == "abc123"
    assert provenance.stamp()["git_revision"] == "abc123"


# ------------------------------------------------------------------------------------------- book
def test_notebook_mentions_become_links():
    numbers = {"06": "06-optimisation-results.ipynb", "05a": "05a-one-optimisation.ipynb"}
    out = links.link_notebook_mentions("see notebook 06 and notebook 05a, not `notebook 06` or [notebook 06](x)",
                                      ".html", numbers)
    assert "[notebook 06](06-optimisation-results.html)" in out
    assert "[notebook 05a](05a-one-optimisation.html)" in out
    assert "`notebook 06`" in out and "[notebook 06](x)" in out


def test_every_figure_is_captioned_with_thesis_reference_and_alt_text():
    index = book.figure_index()
    files = {f["file"] for f in index}
    on_disk = {p.stem for p in paths.FIGURES.glob("*.svg")}
    assert on_disk <= files, f"figures without a caption cell: {sorted(on_disk - files)}"
    for f in index:
        assert f["alt"] and f["thesis"].startswith("thesis"), f
        assert (paths.FIGURES / f"{f['file']}.png").exists(), f
    assert (paths.FIGURES / "README.md").read_text() == book.figures_readme()


def test_book_builds_and_every_internal_link_resolves(tmp_path):
    out = book.build(tmp_path / "site")
    assert book.check_site(out) == []
    pages = {p.name for p in out.glob("*.html")}
    assert {"index.html", "references.html", "nomenclature.html", "figures.html", "00-summary.html"} <= pages
    refs = (out / "references.html").read_text()
    for source in ("ISO 281", "ISO 76", "ANSI/ABMA", "Brakel, 1986", "Chevallier, 2000", "Harris, 2001"):
        assert source in refs
    summary = (out / "00-summary.html").read_text()
    assert 'href="06-optimisation-results.html"' in summary
    # the front door reads as an abstract: no code, the key figures inline, the answer on the index page
    assert "hl-ipython3" not in summary and summary.count("jp-OutputArea-output") >= 8      # no code shown
    from bitlab.runs import front_matter
    for name in front_matter.KEY_FIGURES:
        assert f'src="figures/{name}.svg"' in summary
    chapter = (out / "06-optimisation-results.html").read_text()
    assert "hl-ipython3" in chapter                         # the chapters keep their code
    index = (out / "index.html").read_text()
    lede = book.front_door_lede()
    assert lede.startswith("**In short.**") and "In short." in index and 'href="00-summary.html"' in index


# ---------------------------------------------------------------------------------- one-run record
def test_one_run_names_cases_and_records():
    p = optimisation_parameters(motion="torsional", n_inserts=12, rpm=100)
    assert records.thesis_case(p) is None
    assert optimisation_result_name(p) == "motion=torsional_n_inserts=12_rpm=100_method=best_seed=0.json"
    assert optimisation_result_name(optimisation_parameters(damping_ratio=0.02)).endswith("_damping_ratio=0.02.json")
    q = optimisation_parameters(motion="torsional", n_inserts=12, rpm=100, seed=3)
    assert optimisation_result_name(q) != optimisation_result_name(p)
    case = records.thesis_case(optimisation_parameters(motion="lateral", n_inserts=6, rpm=[60, 75, 90]))
    assert case is not None and case.table == "6-10"
    assert records.thesis_case(optimisation_parameters(motion="lateral", n_inserts=6, rpm=60,
                                                          damping_ratio=0.02)) is None
    info = provenance.run_info(start=0.0)
    assert {"start_time", "duration_s", "host", "python", "blas"} <= set(info)
    assert info["start_time"].startswith("1970-01-01T00:00:00")


def test_multiindex_group_labels_sit_at_the_top_of_their_span_with_a_rule_between_groups():
    import pandas as pd
    from bitlab.tables import show
    df = pd.DataFrame({"reduction (%)": [1.0, 2.0, 3.0, 4.0]},
                      index=pd.MultiIndex.from_tuples([("6-2", 60), ("6-2", 90), ("6-3", 60), ("6-3", 90)],
                                                      names=["table", "rpm"]))
    html = show(df).to_html()
    assert "th.row_heading" in html and "vertical-align: top" in html
    assert "td.row2 {\n  border-top: 1px solid #888" in html      # one new group, at row 2: its cells and label
    assert "th.row_heading.row2 {\n  border-top: 1px solid #888" in html
    assert html.count("border-top") == 2
    assert "border-top" not in show(df.reset_index()).to_html()     # a flat index has no groups
