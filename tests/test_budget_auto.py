"""The default budget ``"auto"``: the normal budget, except on rows of at most 8 inserts, where the default
method runs the screened descent with symmetric starts (:mod:`bitlab.patterns.relocation`)."""
import numpy as np
import pandas as pd
import pytest

import bitlab
from bitlab.patterns import relocation
from bitlab.patterns.objective import RowObjective
from bitlab.patterns.restarts import check_budget
from bitlab.patterns.search import AUTO_SMALL_EVALUATIONS, estimated_evaluations
from bitlab.runs.cli import build_parser
from bitlab.runs.parameters import optimisation_parameters
from bitlab.thesis import chapter6_prose as p6
from bitlab.thesis import physical_study as ps
from bitlab.thesis.search_evidence import KEY, agreement_summary

#: lateral 6 inserts at 75 rpm on the thesis model: the best row known, from the long search (seeds 0-2 all end
#: on it: 74.56 %); the normal budget's seeds 0-2 give 70.5-71.7 %
LATERAL_6_AT_75_BEST_PCT = 74.56


def test_auto_is_the_default_everywhere_a_search_starts():
    import inspect
    assert inspect.signature(bitlab.optimise_row).parameters["budget"].default == "auto"
    assert optimisation_parameters()["budget"] == "auto"
    assert build_parser().parse_args(["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "60"]).budget == "auto"
    assert check_budget("auto", "de") == "auto"


def test_auto_spends_the_normal_budget_above_eight_inserts(thesis):
    assert estimated_evaluations(9, "best", "auto") == estimated_evaluations(9, "best", "normal")
    assert estimated_evaluations(8, "de", "auto") == estimated_evaluations(8, "de", "normal")
    auto = bitlab.optimise_row(thesis, "axial", 9, 150.0, seed=1, announce_cost=False)
    normal = bitlab.optimise_row(thesis, "axial", 9, 150.0, seed=1, budget="normal", announce_cost=False)
    np.testing.assert_array_equal(auto.angles_deg, normal.angles_deg)
    assert auto.energy_j == normal.energy_j and auto.evaluations == normal.evaluations
    assert auto.budget == "auto"


def test_auto_on_a_small_row_is_the_descent_with_symmetric_starts(thesis):
    small = relocation.BUDGETS["auto-small"]
    assert small.symmetric > 0 and small.symmetric_chains > 0
    auto = bitlab.optimise_row(thesis, "torsional", 4, 110.0, seed=2, announce_cost=False)
    obj = RowObjective(thesis, "torsional", 4, 110.0)
    row, value, _ = relocation.global_search(obj, 2, small)
    np.testing.assert_array_equal(auto.angles_deg, row)
    assert auto.energy_j == value
    # the cost estimate before a search bounds what the descent spent
    assert 0 < auto.evaluations <= estimated_evaluations(4, "best", "auto") == AUTO_SMALL_EVALUATIONS


def test_auto_reaches_the_best_known_row_where_the_normal_budget_does_not(thesis):
    auto = bitlab.optimise_row(thesis, "lateral", 6, 75.0, seed=0, announce_cost=False)
    normal = bitlab.optimise_row(thesis, "lateral", 6, 75.0, seed=0, budget="normal", announce_cost=False)
    assert auto.reduction_pct == pytest.approx(LATERAL_6_AT_75_BEST_PCT, abs=0.5)
    assert normal.reduction_pct < LATERAL_6_AT_75_BEST_PCT - 2.0
    assert auto.wall_time_s < 30.0 * 4            # the target is 30 s on this machine; a slow runner gets slack


def _runs(budget, inserts, reductions, method="best"):
    return pd.DataFrame([{"table": "6-2" if inserts == 6 else "6-3", "motion": "lateral", "inserts": inserts,
                          "speeds": "60", "method": method, "budget": budget, "seed": s, "reduction_pct": r,
                          "seconds": 1.0, "angles_deg": "0 120 240"} for s, r in enumerate(reductions)])


def test_the_default_search_of_a_run_table():
    runs = pd.concat([_runs("normal", 6, [10.0, 11.0]), _runs("auto", 6, [12.0, 12.1]),
                      _runs("normal", 20, [30.0, 30.2]), _runs("long", 20, [31.0]), _runs("normal", 20, [1.0], "vnd")],
                     ignore_index=True)
    picked = ps.default_search_runs(runs)
    assert picked["reduction_pct"].tolist() == [12.0, 12.1, 30.0, 30.2]      # thesis case order: 6-2, then 6-3
    best = runs.loc[runs.groupby(KEY)["reduction_pct"].idxmax()]
    agreement = ps.physical_seed_agreement(picked, best)
    assert agreement["spread (pp)"].round(6).tolist() == [0.1, 0.2]
    assert agreement["worst shortfall (pp)"].round(6).tolist() == [0.1, 1.0]
    assert agreement["same verdict for every seed"].tolist() == [True, True]


def test_the_seed_study_says_what_the_default_search_of_small_rows_gains():
    runs = pd.concat([_runs("normal", 6, [10.0, 11.0]), _runs("auto", 6, [12.0, 12.1]), _runs("normal", 20, [30.0]),
                      _runs("normal", 6, [12.1], "vnd"), _runs("normal", 20, [30.0], "vnd")], ignore_index=True)
    best = runs.loc[runs.groupby(KEY)["reduction_pct"].idxmax()]
    text = p6.seed_study_markdown(agreement_summary(runs, best), best)
    assert "default search is `budget=\"auto\"`" in text
    assert "meets both tests in 1 of the 1 cases of 6 inserts" in text
    assert "Its worst seed lies 2.0 to 2.0 points above the normal budget's worst seed" in text


def test_a_callback_sees_the_descent_and_can_stop_it(thesis):
    seen = []

    class Stop(Exception):
        pass

    def callback(evaluations, best):
        seen.append((evaluations, best))
        if evaluations > 40000:
            raise Stop

    with pytest.raises(Stop):
        bitlab.optimise_row(thesis, "axial", 6, 150.0, callback=callback, announce_cost=False)
    counts, bests = zip(*seen)
    assert counts[0] == relocation.BUDGETS["auto-small"].screen                # the Sobol screen: the first batch
    assert len(seen) > 10 and list(counts) == sorted(counts)                 # then the symmetric screen, the descents
    assert all(b1 <= b0 for b0, b1 in zip(bests, bests[1:]))                 # the best so far never rises
    assert counts[-1] > 40000


def test_the_explorer_expects_the_budget_that_runs():
    from bitlab.explore import search as panel
    assert panel.effective_budget("best", "auto", 20) == "normal"
    assert panel.effective_budget("best", "auto", 6) == panel.effective_budget("vnd", "auto", 8) == "auto-small"
    assert panel.effective_budget("de", "auto", 6) == "normal" and panel.effective_budget("best", 30.0, 6) == 30.0
    assert panel.expected_evaluations("best", "auto", 20) == panel.expected_evaluations("best", "normal", 20)
    # the descent's expectation covers what it spent on the 12 six-insert cases (results/seed_agreement_auto.csv)
    stored = pd.read_csv(bitlab.paths.RESULTS / "seed_agreement_auto.csv")
    assert stored["evaluations"].max() <= panel.expected_evaluations("best", "auto", 6) <= AUTO_SMALL_EVALUATIONS
