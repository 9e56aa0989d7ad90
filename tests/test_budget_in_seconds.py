"""A search budget in seconds, where a reader chooses one: notebook 05a's parameter cell and the explorer.

:func:`bitlab.optimise_row` takes ``budget`` as a name or as seconds of an anytime search; notebook 05a's
``budget`` comment says so, and the row explorer's budget dropdown offers times ("30 s" is ``budget=30.0``)
whose progress bar follows the clock.
"""
import json

import pytest

import bitlab
from bitlab import paths
from bitlab.explore import RowExplorer
from bitlab.explore import search as search_mod
from bitlab.runs.parameters import optimisation_parameters

NB_05A = paths.NOTEBOOKS / "05a-one-optimisation.ipynb"


def _parameter_lines():
    nb = json.loads(NB_05A.read_text())
    cell = next(c for c in nb["cells"] if "parameters" in c.get("metadata", {}).get("tags", []))
    return {line.split(":", 1)[0]: line for line in "".join(cell["source"]).splitlines() if ":" in line}


def test_notebook_05a_budget_comment_names_every_accepted_budget():
    line = _parameter_lines()["budget"]
    comment = line.split("#", 1)[1]
    for name in ('"normal"', '"quick"', '"long"', "seconds", "a number"):
        assert name in comment, f"{name} missing from {comment!r}"
    assert optimisation_parameters(budget=30)["budget"] == 30.0            # what the comment promises
    assert optimisation_parameters(method="vnd", budget="long")["budget"] == "long"
    assert optimisation_parameters(method="best", budget="long")["budget"] == "long"
    with pytest.raises(ValueError, match="'long' is for method='best' or 'vnd'"):
        optimisation_parameters(method="de", budget="long")
    assert '"vnd"' in _parameter_lines()["method"]


def test_budget_dropdown_offers_seconds_mapped_to_the_numeric_budget(thesis):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even")
    labels = dict(search_mod.BUDGET_OPTIONS)
    assert labels["quick"] == "quick" and labels["normal"] == "normal" and labels["30 s"] == 30.0
    assert tuple(ex.search.budget.options) == search_mod.BUDGET_OPTIONS
    ex.search.budget.label = "30 s"
    assert ex.search.budget.value == 30.0


def test_a_seconds_budget_reaches_optimise_row_and_the_record(thesis, monkeypatch, tmp_path):
    seen = []
    real = search_mod.optimise_row

    def spy(*args, budget, **kw):           # record the budget, then run a cheap search in its place
        seen.append(budget)
        return real(*args, budget="quick", **kw)

    monkeypatch.setattr(search_mod, "optimise_row", spy)
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even", results_dir=str(tmp_path))
    ex.search.method.value, ex.search.budget.label = "polish", "30 s"
    ex.optimise(wait=True)
    assert seen == [30.0]
    opt, params = ex.optimum
    assert params["budget"] == 30.0 and ex.search.progress.value == 1.0
    assert opt.energy_j == bitlab.optimise_row(thesis, "torsional", 6, 60.0, method="polish", budget="quick").energy_j
    assert json.loads(ex.save().read_text())["parameters"]["budget"] == 30.0


def test_a_refused_seconds_budget_is_shown_not_run(thesis):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even")
    ex.search.budget.options = (("quick", "quick"), ("0 s", 0.0))
    ex.search.budget.value = 0.0
    assert ex.search.start() is None
    assert "budget = 0.0 s is not a finite time &gt; 0" in ex.search.status.value


def test_progress_follows_the_clock_for_seconds_and_the_count_for_names():
    assert search_mod.progress_fraction(10, 15.0, 30.0, None) == 0.5
    assert search_mod.progress_fraction(10, 45.0, 30.0, None) == 0.99      # a last restart may run over
    assert search_mod.progress_fraction(500, 99.0, "quick", 1000) == 0.5
    assert search_mod.progress_fraction(5000, 1.0, "quick", 1000) == 0.99
    assert search_mod.progress_fraction(5000, 1.0, "quick", None) == 0.0   # vnd: no usual count


def test_the_long_budget_is_offered_and_refused_by_name_for_the_other_methods(thesis):
    ex = RowExplorer(thesis, motion="torsional", n_inserts=6, rpm=60.0, row="even")
    assert dict(search_mod.BUDGET_OPTIONS)["long"] == "long"
    ex.search.method.value, ex.search.budget.label = "de", "long"
    assert ex.search.start() is None                       # refused before any work
    import html
    assert "budget = 'long' is not a budget ('long' is for method='best' or 'vnd')" in html.unescape(ex.search.status.value)


def test_the_long_progress_expectation_covers_the_stored_long_searches():
    """The bar's expectation for budget="long" is not below any stored long search of the 24 chapter-6 cases
    (seeds 0-2), and not far above the largest (the bar would crawl)."""
    from bitlab.thesis.search_evidence import read_result
    runs = read_result("seed_agreement.csv")
    runs = runs[runs["budget"] == "long"]
    assert len(runs) == 72
    for n, grp in runs.groupby("inserts"):
        for method in ("best", "vnd"):
            expected = search_mod.expected_evaluations(method, "long", int(n))
            assert grp["evaluations"].max() <= expected <= 1.25 * grp["evaluations"].max()
