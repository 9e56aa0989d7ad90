"""The search that says how good it is: every result's search record, the budget in seconds (anytime), and the
independent restarts in two processes with the serial run's result to the last bit."""
import json
import math
import time

import numpy as np
import pytest

import bitlab
from bitlab import RowOptimum
from bitlab.patterns.restarts import check_budget, restart_seed
from bitlab.runs import cli
from bitlab.runs.parameters import optimisation_parameters

CASE = ("axial", 6, 150.0)          # a quick case: budget="quick" with "best" takes about 0.3 s of CPU


def optimise(thesis, **kw):
    return bitlab.optimise_row(thesis, *CASE, **kw)


def same_search(a: RowOptimum, b: RowOptimum) -> bool:
    """Row, objective, evaluations, history and every restart's final objective identical, bit for bit."""
    return (np.array_equal(a.angles_deg, b.angles_deg) and a.energy_j == b.energy_j and a.evaluations == b.evaluations
            and a.history == b.history and a.restart_energies_j == b.restart_energies_j and a.restarts == b.restarts)


@pytest.mark.parametrize("method, restarts", [("best", 6), ("polish", 5), ("de", 1)])
def test_record_spread_has_the_returned_row_as_its_best(thesis, method, restarts):
    r = optimise(thesis, method=method, budget="quick", seed=2)
    assert r.budget == "quick" and r.restarts == restarts == len(r.restart_energies_j)
    # the best restart is the row returned; the others are no better
    assert min(r.restart_energies_j) == pytest.approx(r.energy_j, rel=1e-12)
    assert r.restart_best_pct == r.reduction_pct
    finals = [100.0 * (1.0 - e / r.even_energy_j) for e in r.restart_energies_j]
    assert r.restart_worst_pct == pytest.approx(min(finals), abs=1e-12)
    assert r.restart_median_pct == pytest.approx(float(np.median(finals)), abs=1e-9)
    assert r.restart_worst_pct <= r.restart_median_pct <= r.restart_best_pct
    assert 0.0 < r.wall_time_s < 60.0 and r.evaluations > 0


def test_vnd_record_counts_its_descents(thesis):
    r = bitlab.optimise_row(thesis, "axial", 4, 150.0, method="vnd", budget="quick")
    # quick-small: 4 chains, the mirror's descent and 2 kicks
    assert r.restarts == 7 and r.restart_best_pct == r.reduction_pct
    assert min(r.restart_energies_j) == pytest.approx(r.energy_j, rel=1e-9)


def test_record_round_trips_and_old_records_still_load(thesis):
    r = optimise(thesis, budget="quick")
    d = json.loads(json.dumps(r.to_dict()))
    assert {k: d[k] for k in ("budget", "restarts")} == {"budget": "quick", "restarts": 6}
    assert d["restart_best_pct"] == r.reduction_pct and d["wall_time_s"] == r.wall_time_s
    back = RowOptimum.from_dict(d)
    assert back.to_dict() == d and back.wall_time_s == r.wall_time_s and back.budget == "quick"
    assert RowOptimum.from_dict(json.loads(json.dumps(optimise(thesis, budget=0.01).to_dict()))).budget == 0.01
    # a stored record from before the search record: the fields are None and stay out of its dict
    old = {k: v for k, v in d.items() if k not in bitlab.patterns.search.SEARCH_RECORD}
    o = RowOptimum.from_dict(old)
    assert o.restarts is None and o.wall_time_s is None and o.budget is None and o.to_dict() == old
    assert o.search_lines() == [f"search: {r.evaluations} evaluations"]
    # two runs of one seed differ in their seconds only
    again = optimise(thesis, budget="quick").to_dict()
    assert again.pop("wall_time_s") > 0.0 and again == {k: v for k, v in d.items() if k != "wall_time_s"}


def test_one_restart_of_a_time_budget_is_the_quick_search(thesis):
    quick = optimise(thesis, budget="quick", seed=4)
    tiny = optimise(thesis, budget=1e-3, seed=4)                     # no time: exactly one complete restart
    assert tiny.restarts == 1 and tiny.budget == 1e-3
    assert np.array_equal(tiny.angles_deg, quick.angles_deg) and tiny.energy_j == quick.energy_j
    assert tiny.evaluations == quick.evaluations and tiny.history == quick.history


def test_two_seconds_return_in_time_and_no_worse_than_quick(thesis):
    t = time.perf_counter()
    quick = optimise(thesis, budget="quick", seed=1)
    one = time.perf_counter() - t                                     # one restart's time on this machine now
    t = time.perf_counter()
    r = optimise(thesis, budget=2.0, seed=1)
    wall = time.perf_counter() - t
    assert wall <= 2.0 + 2.0 * one + 0.3, (wall, one)                 # the budget plus one restart (timing noise)
    # it stopped because one more restart of the mean time would not have fitted
    assert r.wall_time_s * (r.restarts + 1) / r.restarts > 2.0 and r.restarts >= 1
    # guaranteed: restart 0 is the quick search of the same seed, so the result is never worse
    assert r.energy_j <= quick.energy_j and r.reduction_pct >= quick.reduction_pct
    assert r.restart_energies_j[0] == quick.energy_j and r.restart_best_pct == r.reduction_pct
    # every restart is the quick search of its fixed seed: the anytime result is their best, ties to the first
    qs = [optimise(thesis, budget="quick", seed=restart_seed(1, k)) for k in range(r.restarts)]
    assert r.restart_energies_j == tuple(q.energy_j for q in qs)
    first_best = min(range(len(qs)), key=lambda k: (qs[k].energy_j, k))
    assert np.array_equal(r.angles_deg, qs[first_best].angles_deg)
    assert r.evaluations == sum(q.evaluations for q in qs)


def test_two_processes_give_the_serial_result_to_the_last_bit(thesis):
    serial = optimise(thesis, budget="quick", seed=3)                # the default method: its 6 polish starts
    assert same_search(serial, optimise(thesis, budget="quick", seed=3, workers=2))
    par = optimise(thesis, budget=0.5, seed=3, workers=2)            # two restarts at once, at least
    assert par.restarts >= 2
    qs = [optimise(thesis, budget="quick", seed=restart_seed(3, k)) for k in range(par.restarts)]
    k = min(range(len(qs)), key=lambda i: (qs[i].energy_j, i))
    assert np.array_equal(par.angles_deg, qs[k].angles_deg) and par.energy_j == qs[k].energy_j
    assert par.restart_energies_j == tuple(q.energy_j for q in qs) and par.evaluations == sum(q.evaluations for q in qs)


def test_restart_seeds_are_fixed():
    assert restart_seed(7, 0) == 7
    assert restart_seed(7, 1) == restart_seed(7, 1) != restart_seed(7, 2) != restart_seed(8, 2)
    assert all(0 <= restart_seed(s, k) < 2 ** 32 for s in (0, 2 ** 32 - 1) for k in range(1, 4))


@pytest.mark.parametrize("budget, error", [(0.0, ValueError), (-1.0, ValueError), (math.nan, ValueError),
                                           (math.inf, ValueError), ("longer", ValueError), ("fast", ValueError),
                                           (None, TypeError), (True, TypeError), ([1.0], TypeError)])
def test_bad_budget_is_refused_by_name_before_any_work(thesis, budget, error):
    t = time.perf_counter()
    with pytest.raises(error, match="budget"):
        optimise(thesis, budget=budget)
    assert time.perf_counter() - t < 0.5
    with pytest.raises(error, match="budget"):
        optimisation_parameters(budget=budget)


def test_good_budgets():
    assert check_budget(20) == 20.0 and isinstance(check_budget(20), float)
    assert check_budget("long", "vnd") == "long" == check_budget("long", "best") and check_budget(np.float64(0.5)) == 0.5
    for method in ("ga", "de", "polish"):
        with pytest.raises(ValueError, match="'long' is for method='best' or 'vnd'"):
            check_budget("long", method)
    assert optimisation_parameters(budget=20)["budget"] == 20.0
    with pytest.raises(ValueError, match="workers"):
        bitlab.optimise_row(bitlab.thesis_drillstring(), *CASE, workers=0)


def test_cli_prints_the_search_record(capsys):
    argv = ["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "150", "--cross", "60", "--method", "polish"]
    assert cli.main(argv + ["--budget", "quick"]) == 0
    out = capsys.readouterr().out.splitlines()
    r = optimise(bitlab.thesis_drillstring(), budget="quick", method="polish")
    search = next(line for line in out if line.startswith("search: "))
    assert search.startswith(f"search: budget quick, {r.evaluations} evaluations, ") and search.endswith(" s")
    assert (f"restarts: 5, final reductions {r.restart_worst_pct:.1f}-{r.reduction_pct:.1f} % "
            f"(median {r.restart_median_pct:.1f} %)") in out
    assert cli.main(argv + ["--budget", "0.3", "--workers", "2"]) == 0
    out = capsys.readouterr().out
    assert "search: budget 0.3 s, " in out and "restarts: " in out
    with pytest.raises(SystemExit):
        cli.main(argv + ["--budget", "0"])
    assert "--budget = 0.0 s is not a finite time > 0" in capsys.readouterr().err


def test_callback_sees_the_running_best_of_a_time_budget(thesis):
    seen = []
    r = optimise(thesis, budget=1e-3, workers=2, callback=lambda e, b: seen.append((e, b)))
    # with a callback the restarts run in this process: one restart for no time, as serial
    assert r.restarts == 1 and seen and seen == r.history
    evals, bests = zip(*seen)
    assert list(evals) == sorted(evals) and evals[-1] == r.evaluations
    assert all(b1 <= b0 for b0, b1 in zip(bests, bests[1:])) and bests[-1] == r.energy_j


def test_every_stored_optimum_still_loads_without_a_search_record():
    from bitlab import paths
    stored = json.loads((paths.RESULTS / "chapter6_optima.json").read_text())
    assert len(stored) == 24
    for rec in stored:
        d = {k: v for k, v in rec.items() if k != "table"}             # the file's own extra key
        o = RowOptimum.from_dict(d)
        assert o.restarts is None and o.budget is None and o.wall_time_s is None
        assert o.to_dict() == d                                        # the stored schema, unchanged
