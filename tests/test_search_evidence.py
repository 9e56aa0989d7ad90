"""Stored chapter-6 search evidence (issue 10): seed agreement, best-known rows, method comparison, GA settings."""
import json

import numpy as np
import pandas as pd
import pytest

import bitlab
from bitlab import data
from bitlab.records import STORED_DECIMALS
from bitlab.thesis import chapter6 as c6
from bitlab.thesis.chapter6_checks import time_stepped_reduction
from bitlab.thesis import chapter6_tables as t6
from bitlab.thesis import method_comparison as mc
from bitlab.thesis import search_evidence as se
from bitlab.vibration.excitation import even_row


def test_case_motion_and_label():
    c = c6.cases()[0]
    assert (c.motion, c.n_inserts, c.pattern) == ("lateral", 6, "60")
    assert c.label == "lateral, 6 inserts, 60 rpm"


def test_chapter6_tables_are_read_through_bitlab_data():
    assert data.table_path("6-2-to-6-11_patterns").name == "table_6-2-to-6-11_patterns.csv"
    assert data.table_path("5-1").name == "table_5-1_ga_settings.csv"
    df = data.load_table("6-2-to-6-11_reductions", dtype={"pattern": str, "table": str})
    case = next(c for c in c6.cases() if c.table == "6-9" and c.pattern == "150")
    assert c6.thesis_reduction(case) == float(df[(df.table == "6-9") & (df["mode"] == "axial")
                                                 & (df.pattern == "150")]["claimed_reduction_pct"].iloc[0]) == 84.0


def test_row_text_round_trip():
    a = np.array([0.0, 23.307006018, 120.298754286])
    assert np.array_equal(se.parse_row(se.format_row(a)), a)


def test_stored_best_known_rows_are_the_best_of_every_stored_seed():
    runs = se.read_result("seed_agreement.csv")
    best = se.read_result("best_known_rows.csv")
    assert len(best) == 24 and set(runs["method"]) == {"best", "vnd"}
    merged = runs.merge(best[se.KEY + ["reduction_pct"]], on=se.KEY, suffixes=("", "_best"))
    assert len(merged) == len(runs)
    assert (merged["reduction_pct_best"] >= merged["reduction_pct"] - 1e-9).all()
    # the stored value is the row's live evaluation on the thesis model, at the precision it is stored with
    rows = se.best_known_rows(best)
    case = c6.cases()[14]
    assert c6.evaluate_pattern(case, rows[case]) == pytest.approx(
        float(best.loc[14, "reduction_pct"]), abs=0.5 * 10.0 ** -STORED_DECIMALS["reduction_pct"] + 1e-9)
    prov = se.read_provenance("best_known_rows.csv")
    assert "benchmarks/chapter6_search.py best-known" in prov["command"]


def _runs():
    rows = []
    for seed, red in enumerate((40.0, 40.3, 40.4)):
        rows.append({"table": "6-2", "motion": "lateral", "inserts": 6, "speeds": "60", "method": "best",
                     "seed": seed, "reduction_pct": red, "seconds": 2.0 + seed})
    return pd.DataFrame(rows)


def test_agreement_verdicts_are_computed_and_flip_when_a_value_moves():
    best = pd.DataFrame([{"table": "6-2", "motion": "lateral", "inserts": 6, "speeds": "60", "reduction_pct": 40.45}])
    s = se.agreement_summary(_runs(), best)
    row = s.iloc[0]
    assert row["spread (pp)"] == pytest.approx(0.4) and row["worst shortfall (pp)"] == pytest.approx(0.45)
    assert row["seeds agree within 0.5 pp"] and row["within 0.5 pp of best known"]
    assert row["median time (s)"] == 3.0
    moved = _runs()
    moved.loc[0, "reduction_pct"] = 39.8           # spread 0.6 pp, shortfall 0.65 pp
    s2 = se.agreement_summary(moved, best).iloc[0]
    assert not s2["seeds agree within 0.5 pp"] and not s2["within 0.5 pp of best known"]
    assert not se.agreement_summary(_runs(), best, tolerance_pp=0.3).iloc[0]["seeds agree within 0.3 pp"]
    side = t6.agreement_table(pd.concat([se.agreement_summary(moved, best),
                                         se.agreement_summary(_runs().assign(method="vnd"), best)]))
    assert side[("best", "spread (pp)")].iloc[0] == 0.6 and not side[("best", "both within tolerance")].iloc[0]
    assert bool(side[("vnd", "both within tolerance")].iloc[0]) and side[("", "best known (%)")].iloc[0] == 40.45
    counts = t6.agreement_counts(se.agreement_summary(moved, best))
    assert counts.loc["best", "both"] == 0 and counts.loc["best", "worst spread (pp)"] == pytest.approx(0.6)
    with pytest.raises(ValueError, match="tolerance_pp"):
        se.agreement_summary(_runs(), best, tolerance_pp=-1.0)


def test_stored_seed_agreement_counts():
    s = se.agreement_summary(se.read_result("seed_agreement.csv"), se.read_result("best_known_rows.csv"))
    counts = t6.agreement_counts(s)
    assert list(counts["cases"]) == [24, 24, 24, 12]
    assert list(counts.index) == ["best", "vnd", "best (long)", "best (auto)"]    # auto: the 12 six-insert cases
    for m in ("best", "vnd", "best (long)", "best (auto)"):
        sub = s.xs(m, level="method")
        assert counts.loc[m, "both"] == int((sub["spread (pp)"] <= 0.5).mul(sub["worst shortfall (pp)"] <= 0.5).sum())
        assert counts.loc[m, "worst spread (pp)"] == pytest.approx(sub["spread (pp)"].max())


def test_best_known_keeps_the_best_row_evaluated_live():
    case = c6.cases()[12]       # axial, 6 inserts, 60 rpm
    good = c6.thesis_pattern(case)
    rows = pd.DataFrame([dict(zip(se.KEY, se.case_key(case))) | {"method": m, "budget": "normal", "seed": 0,
                                                                   "angles_deg": se.format_row(a)}
                         for m, a in (("even", even_row(6)), ("thesis", good))])
    b = se.best_known(rows)
    assert len(b) == 1 and b.loc[0, "method"] == "thesis"
    assert b.loc[0, "reduction_pct"] == pytest.approx(c6.evaluate_pattern(case, good), rel=1e-12)


def test_write_and_read_result(tmp_path):
    t = pd.DataFrame({"table": ["6-2"], "speeds": ["60"], "x": [1.5]})
    p = se.write_result(t, tmp_path / "t.csv", "python x.py", note="n")
    back = se.read_result(p)
    assert back.loc[0, "speeds"] == "60" and back.loc[0, "x"] == 1.5
    prov = json.loads((tmp_path / "t.provenance.json").read_text())
    assert prov["command"] == "python x.py" and prov["note"] == "n" and "OPENBLAS_NUM_THREADS" in prov["environment"]


def test_one_run_matches_optimise_row(thesis):
    case = c6.cases()[14]
    r = se.one_run(case, "polish", 1, "quick")
    direct = bitlab.optimise_row(thesis, "axial", 6, [150.0], method="polish", seed=1, budget="quick")
    assert r["reduction_pct"] == pytest.approx(direct.reduction_pct, rel=1e-12)
    assert np.allclose(se.parse_row(r["angles_deg"]), direct.angles_deg, atol=1e-9)
    assert r["elements"] == 16 and r["evaluations"] == direct.evaluations and r["seconds"] > 0


def test_two_processes_give_the_serial_chapter6_runs_to_the_last_bit():
    """optimise_cases and seed_runs in bitlab.pool's processes: the serial rows, objectives and histories."""
    cases = [c for c in c6.cases() if c.n_inserts == 6][:2]
    serial, parallel = (c6.optimise_cases(cases, budget="quick", workers=w) for w in (1, 2))
    assert list(parallel) == cases
    for c in cases:
        a, b = serial[c], parallel[c]
        assert np.array_equal(a.angles_deg, b.angles_deg) and a.energy_j == b.energy_j
        assert a.evaluations == b.evaluations > 0 and a.history == b.history
    runs = [se.seed_runs(cases, [0], budget="quick", workers=w).drop(columns="seconds") for w in (1, 2)]
    pd.testing.assert_frame_equal(runs[0], runs[1])
    assert list(runs[1]["reduction_pct"]) == [serial[c].reduction_pct for c in cases]


def test_best_known_check_polishes_a_row_that_is_not_optimal():
    case = c6.cases()[14]
    pat = c6.thesis_pattern(case)
    stored = pd.DataFrame([dict(zip(se.KEY, se.case_key(case))) | {"reduction_pct": 1.0}])
    t = t6.best_known_check({case: pat}, stored, polish_iterations=30)
    row = t.loc[case.label]
    assert row["re-evaluated (%)"] == pytest.approx(c6.evaluate_pattern(case, pat), rel=1e-12)
    assert row["polish gain (pp)"] > 1.0 and not row["polished"]


def test_ga_settings_table_beside_table_5_1():
    t = mc.ga_settings_table()
    t51 = data.load_table("5-1").set_index("specification")["description"]
    assert t.loc["Population size", "Table 5-1 (thesis)"] == t51["Population size"] == "20"
    assert t.loc["Mutation function", "Table 5-1 (thesis)"] == "Gaussian"
    assert t.loc["Evaluations (inferred)", "bitlab GA port"] == "at most 20 + 18 x 100 = 1,820"
    assert t.loc["Generations", "Table 5-1 (thesis)"] == "not printed (MATLAB default)"


def test_comparison_runs_and_final_values():
    case = c6.cases()[14]
    t = mc.comparison_runs([case], methods=("polish",), seeds=(0, 1), budget="quick", points=8)
    fin = mc.final_values(t).loc[(case.label, "polish")]
    direct = [bitlab.optimise_row(bitlab.thesis_drillstring(), "axial", 6, [150.0], method="polish", seed=s,
                                  budget="quick").reduction_pct for s in (0, 1)]
    assert fin["min (%)"] == pytest.approx(min(direct)) and fin["max (%)"] == pytest.approx(max(direct))
    assert fin["spread (pp)"] == pytest.approx(max(direct) - min(direct))
    # the curve never falls and ends at the run's result
    for _, g in t.groupby("seed"):
        v = g["best_reduction_pct"].dropna().to_numpy()
        assert np.all(np.diff(v) >= -1e-12)
    with pytest.raises(ValueError, match="points"):
        mc.comparison_runs([case], points=1)


def test_stored_comparison_is_relabelled():
    t = se.read_result("optimiser_comparison.csv")
    assert set(t["method"]) == {"ga", "de", "msl", "best", "vnd"}
    fin = mc.final_values(t)
    # the relabelled default ("mixed" on the search branch) and vnd ("best" there), torsional 20 @ 90 rpm
    assert round(fin.loc[("torsional, 20 inserts, 90 rpm", "vnd"), "median (%)"], 1) == 57.9
    assert round(fin.loc[("torsional, 20 inserts, 90 rpm", "best"), "median (%)"], 1) == 51.6
    assert "relabelled" in se.read_provenance("optimiser_comparison.csv")["note"].lower()


def test_baseline_cone_ratio_and_original_column():
    b = t6.baseline_table()
    assert len(b) == 12 and int(b["even closer"].sum()) == 8
    r = t6.cone_ratio_summary()
    assert r.loc[2.0, "published rows beating the even row"] == 19 and r.loc[0.5, "published rows beating the even row"] == 7
    f = t6.original_column_facts()
    assert f["positions where it differs from the even 18-degree row"] == [8, 9, 11, 12, 16, 17, 18, 19]
    dec = t6.decimal_columns()
    assert list(dec) == ["lateral, 20 inserts, 150 rpm", "torsional, 6 inserts, 60/75/90 rpm"]
    assert np.allclose(dec["torsional, 6 inserts, 60/75/90 rpm"][[1, 3, 4, 5]], [60.02, 180.08, 239.65, 299.59])


def test_time_step_table_one_case():
    t = t6.time_step_table([("axial", 6, "150")], (1e-3,))
    case = next(c for c in c6.cases() if (c.motion, c.n_inserts, c.pattern) == ("axial", 6, "150"))
    assert t.iloc[0]["dt = 1 ms (%)"] == pytest.approx(time_stepped_reduction(case, c6.thesis_pattern(case), 1e-3))
    assert round(t.iloc[0]["dt = 1 ms (%)"], 1) == 22.0 and t.iloc[0]["claim (%)"] == 23.0


def test_optima_records_match_energy_rms(thesis):
    case = c6.cases()[0]
    a = c6.thesis_pattern(case)
    rec = t6.optima_records({case: a})[0]
    # stored at the precision they have (t6.RECORD_SIGNIFICANT_DIGITS digits, t6.RECORD_DECIMALS_PP decimals)
    assert rec["energy_j"] == pytest.approx(bitlab.energy_rms(thesis, "lateral", a, 60.0),
                                            rel=0.5 * 10.0 ** (1 - t6.RECORD_SIGNIFICANT_DIGITS))
    assert rec["reduction_pct"] == pytest.approx(c6.evaluate_pattern(case, a), abs=0.5 * 10.0 ** -t6.RECORD_DECIMALS_PP)
    assert (rec["motion"], rec["rpm"], rec["table"]) == ("lateral", [60.0], "6-2")


def test_cross_speed_summary(thesis):
    case = next(c for c in c6.cases() if c.table == "6-2" and c.pattern == "90")
    pat = c6.thesis_pattern(case)
    row = t6.cross_speed_summary({case: pat}).loc[case.label]
    ref = 100 * (bitlab.energy_rms(thesis, "lateral", pat, 150.0)
                 / bitlab.energy_rms(thesis, "lateral", even_row(6), 150.0) - 1)
    assert row["at (rpm)"] == 150.0 and row["worst change at the table's speeds (%)"] == pytest.approx(ref, rel=1e-12)
    assert round(ref, 1) == 70.7 and not row["lower at every speed"]


def test_printed_column_table():
    t = t6.printed_column_table()
    assert t.loc["printed 'Original' column: the same column in Tables 6-3, 6-6, 6-9 and 6-11", "result"] == "True"
    assert t.loc["printed with decimals: torsional, 6 inserts, 60/75/90 rpm", "result"] == "0, 60.02, 120, 180.08, 239.65, 299.59"


def test_stored_verdict_flips_when_a_stored_value_is_perturbed():
    runs, best = se.read_result("seed_agreement.csv"), se.read_result("best_known_rows.csv")
    key = ("vnd", "6-2", "lateral", 6, "150")
    ok = se.agreement_summary(runs, best).loc[key]
    assert ok["seeds agree within 0.5 pp"] and ok["within 0.5 pp of best known"] and ok["seeds"] == 10
    sel = ((runs["method"] == "vnd") & (runs["table"] == "6-2") & (runs["speeds"] == "150")).to_numpy()
    moved = runs.copy()
    moved.loc[np.flatnonzero(sel)[3], "reduction_pct"] -= 0.6
    bad = se.agreement_summary(moved, best).loc[key]
    assert not bad["seeds agree within 0.5 pp"] and not bad["within 0.5 pp of best known"]
    assert bad["spread (pp)"] == pytest.approx(ok["spread (pp)"] + 0.6, abs=1e-6)


def test_rounding_spread_centres_on_the_row_and_moves_with_the_width():
    case = next(c for c in c6.cases() if (c.motion, c.n_inserts, c.pattern) == ("axial", 6, "150"))
    pat = c6.thesis_pattern(case)
    exact = c6.evaluate_pattern(case, pat)
    assert np.allclose(c6.rounding_spread(case, pat, 0.0, samples=3), exact, rtol=0, atol=1e-9)
    spread = c6.rounding_spread(case, pat, 0.5, samples=20, seed=1)
    assert spread.shape == (20,) and spread.std() > 0
    again = c6.rounding_spread(case, pat, 0.5, samples=20, seed=1)
    np.testing.assert_array_equal(spread, again)          # seeded


def test_summary_converged_verdicts_follow_the_stored_runs():
    """The front door's per-motion verdicts agree with the stored converged runs read directly."""
    from bitlab.thesis import summary
    v = summary.converged_verdicts()
    runs = se.read_result("chapter6_converged_optima.csv")
    conv = runs[runs["model"] == "converged"]
    best = conv.groupby(["motion", "inserts", "speeds"])["reduction_pct"].max()   # best of the seeds, per case
    for motion in ("lateral", "torsional", "axial"):
        stored = best.xs(motion, level="motion")
        assert v.loc[motion, "cases"] == 8
        assert v.loc[motion, "median, converged model (%)"] == pytest.approx(stored.median(), abs=0.05)
        assert v.loc[motion, "pays off"] == bool((stored >= 5.0).sum() >= 4)
    assert list(v["pays off"]) == [False, True, True]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_study_stopped_by_a_failed_run_keeps_the_runs_before_it(tmp_path, workers):
    """run_jobs appends each finished row to the checkpoint in the runs' order, serially and in processes: when
    the third run fails, its exception reaches the caller and the two rows before it are on disk."""
    jobs = [[("run", 0)], [("run", 1)], 5, [("run", 3)]]     # dict(5) raises TypeError
    checkpoint = tmp_path / "part.csv"
    with pytest.raises(TypeError):
        se.run_jobs(dict, jobs, workers=workers, checkpoint=checkpoint)
    assert pd.read_csv(checkpoint)["run"].tolist() == [0, 1]
    assert se.run_jobs(dict, jobs[:2], workers=workers) == [{"run": 0}, {"run": 1}]
