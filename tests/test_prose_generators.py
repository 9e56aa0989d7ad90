"""The generated paragraphs of notebooks 04, 06 and 11: every number they state against the table the notebook
shows beside them, and against a second computation from the stored runs where one exists."""
import re

import numpy as np
import pandas as pd
import pytest

from bitlab import data
from bitlab.thesis import chapter6_prose as p6
from bitlab.thesis import chapter11_prose as p11
from bitlab.thesis import chapter6_tables as t6
from bitlab.thesis import compare, findings
from bitlab.thesis import converged as cv
from bitlab.thesis import method_comparison as mc
from bitlab.thesis import search_evidence as se


def _num(pattern, text):
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in {text!r}"
    return [float(g) for g in m.groups()]


@pytest.fixture(scope="module")
def stored():
    runs, best = se.read_result("seed_agreement.csv"), se.read_result("best_known_rows.csv")
    return runs, best, se.agreement_summary(runs, best)


def test_chevallier_reading_lengths_from_table_4_1():
    text = findings.chevallier_reading_markdown()
    pipe, collar = data.chevallier_properties("drill_pipes"), data.chevallier_properties("drill_collars")
    n = pipe["number_of_elements"] + collar["number_of_elements"]
    assert n == 80 and _num(r"that is ([\d.]+) m", text) == [n * 2.4] == [192.0]
    assert _num(r"= ([\d.]+) m, the", text) == [pytest.approx(38.4 / 80)]
    assert _num(r"pipe elements \(([\d.]+) m\)", text) == [pytest.approx(16 * 0.48)]
    assert _num(r"buckles", text + "buckles") is not None and "not even a stable structure" in text
    worst = compare.chevallier_table()["relative (%)"].abs().max()
    assert _num(r"within ([\d.]+) % of every", text) == [round(worst, 1)]
    rms = compare.chevallier_rms_differences(compare.chevallier_table())
    assert _num(r"differences ([\d.]+) and ([\d.]+) Hz", text) == [round(rms["bitlab_reading_hz"], 3),
                                                                  round(rms["new_model_hz"], 3)]


def test_seed_study_numbers_against_the_agreement_table_and_the_runs(stored):
    runs, best, agreement = stored
    text = p6.seed_study_markdown(agreement, best)
    counts = t6.agreement_counts(agreement)
    low, high = _num(r"its spread is ([\d.]+)-([\d.]+) points", text)
    default = runs[(runs["method"] == "best") & (runs["budget"] == "normal")]
    direct = default.groupby(se.KEY)["reduction_pct"].agg(lambda r: r.max() - r.min())
    assert (low, high) == (round(direct.min(), 2), round(direct.max(), 2))          # a second path: the raw runs
    assert high == round(counts.loc["best", "worst spread (pp)"], 2)
    assert _num(r"up to ([\d.]+) points short", text) == [round(counts.loc["best", "worst shortfall (pp)"], 1)]
    assert _num(r"(\d+) of 24 cases meet both", text) == [counts.loc["vnd", "both"]]
    assert _num(r"and (\d+) of the 24 best-known rows are vnd's", text) == [(best["method"] == "vnd").sum()]
    assert _num(r"a median ([\d.]+) s a run here\)", text) == [round(counts.loc["best", "median time per run (s)"], 2)]
    assert "in none of the 24 cases" in text
    # the long search: its counts against the table and the raw runs
    long = counts.loc[p6.LONG_SEARCH]
    seeds, met = _num(r"meets both tests over its (\d+) seeds in (\d+) of the 24 cases",
                      text.replace(" in none of the 24 cases", " in 0 of the 24 cases"))
    assert (seeds, met) == (long["seeds (min)"], long["both"])
    runs_long = runs[runs["budget"] == "long"]
    assert set(runs_long["seed"]) == set(range(int(seeds))) and len(runs_long) == 24 * seeds
    assert _num(r"(\d+) of the 24 best-known rows are its", text) == [((best["method"] == "best")
                                                                       & (best["budget"] == "long")).sum()]
    opening = "The long search meets the target" if met == 24 else "No search meets the target"
    assert text.startswith(opening)


def test_optimiser_comparison_medians_against_the_final_values(stored):
    comparison = se.read_result("optimiser_comparison.csv")
    final = mc.final_values(comparison)
    text = p6.optimiser_comparison_markdown(final, stored[2])
    for case in dict.fromkeys(final.index.get_level_values("case")):
        seeds = comparison.groupby(["case", "method", "seed"])["final_reduction_pct"].first().loc[case]
        for method, name in p6.METHOD_NAMES.items():
            median = np.median(seeds.loc[method])                                 # a second path: the raw runs
            assert median == pytest.approx(final.loc[(case, method), "median (%)"])
            assert re.search(rf"{median:.1f} % for {name}|{name} median {median:.1f} %", text), (case, method)
    assert text.startswith("On both cases vnd ends highest")
    long = stored[2].loc[p6.LONG_SEARCH]
    met = int((long["seeds agree within 0.5 pp"] & long["within 0.5 pp of best known"]).sum())
    assert _num(r"its seeds meet both tests in (\d+) of the 24 cases", text.replace("in none of", "in 0 of")) == [met]
    if met < 24:
        assert _num(r"they still spread by up to ([\d.]+) points", text) == [round(long["spread (pp)"].max(), 1)]
    # without the long search the paragraph says what the search would take
    old = p6.optimiser_comparison_markdown(final, stored[2].drop(index=p6.LONG_SEARCH, level="method"))
    assert _num(r"by up to ([\d.]+) points on the 24 cases", old) == [round(stored[2].loc["vnd", "spread (pp)"].max(), 2)]


def test_time_step_text_quotes_the_time_step_table():
    idx = ["torsional, 20 inserts, 90 rpm", "axial, 6 inserts, 150 rpm", "axial, 6 inserts, 90 rpm",
           "axial, 20 inserts, 150 rpm", "lateral, 6 inserts, 150 rpm"]
    steps = pd.DataFrame({"claim (%)": [44.0, 23.0, 4.0, 84.0, 13.0], "exact (%)": [27.2, 0.3, -22.0, 83.1, 17.1],
                          "dt = 0.95 ms (%)": [49.3, -19.1, 15.6, 90.6, 6.4], "dt = 1 ms (%)": [48.4, 22.0, -1.2, 91.1, 2.7],
                          "dt = 1.05 ms (%)": [39.3, 6.4, -26.1, 92.6, 9.0]}, index=idx)
    text = p6.time_step_markdown(steps)
    assert "torsional 20 inserts at 90 rpm 48.4 % (claimed 44 %, exact 27.2 %)" in text
    assert "reads 49.3, 48.4, 39.3 %, within 5.3 points of its claim" in text   # max |dt - 44| = 49.3 - 44
    assert "-19.1, +22.0, +6.4 % (axial 6 inserts at 150 rpm)" in text
    assert "axial 20 inserts at 150 rpm (exact 83.1 %, claimed 84 %, 1 ms step 91.1 %)" in text
    with pytest.raises(ValueError, match="steps: expected the 5 default cases"):
        p6.time_step_markdown(steps.iloc[:3])


def test_time_step_text_on_the_live_table():
    steps = t6.time_step_table()
    text = p6.time_step_markdown(steps)
    r = steps.loc["torsional, 20 inserts, 90 rpm"]
    assert f"at 90 rpm {r['dt = 1 ms (%)']:.1f} % (claimed 44 %, exact {r['exact (%)']:.1f} %)" in text


def test_converged_conclusion_against_the_motion_verdicts():
    runs = se.read_result("chapter6_converged_optima.csv")
    idx = pd.MultiIndex.from_tuples([("6-2", "lateral", 6, "60"), ("6-2", "lateral", 6, "90"),
                                     ("6-8", "axial", 6, "60"), ("6-8", "axial", 6, "90")], names=se.KEY)
    five = pd.DataFrame({"claim (%)": [58.0, 48.0, 30.0, 84.0],
                         "bitlab optimum, thesis model (%)": [50.0, 40.0, 30.0, 20.0],
                         "thesis row, converged model (%)": [-1.0, 7.0, -3.0, -0.5],
                         "bitlab optimum, converged model (%)": [10.0, 2.0, 61.0, 0.0]}, index=idx)
    spread, ratio = cv.converged_spread(runs), cv.time_ratio(runs)
    text = p6.converged_conclusion_markdown(five, cv.motion_verdicts(five), spread, ratio)
    lateral, axial = (line for line in text.splitlines() if line.startswith("* "))
    assert "**Lateral: yes.**" in lateral and "**Axial: yes.**" in axial      # 1 of 2 cases is half: pays off
    assert "in 1 of 2 cases, median 6.0 % (thesis model 45.0 %), up to 10.0 %" in lateral
    assert "in the other 1 they gain at most 2.0 %" in lateral and "worse than the even row in 1, by up to 1.0 %" in lateral
    assert "up to 61.0 % (axial 6 inserts at 60 rpm)" in axial
    assert "worse than the even row in the converged model in 3 of the 4 cases" in text
    assert "headline case (axial 6 inserts at 90 rpm, claimed 84 %) gains 0.0 %" in text
    assert _num(r"took ([\d.]+) times as long", text) == [round(ratio.loc["all", "ratio (-)"], 1)]
    agree = int((spread["spread (pp)"] <= se.TOLERANCE_PP).sum())
    assert f"in {agree} of {len(spread)} cases" in text
    worst = spread["spread (pp)"].idxmax()
    assert f"{spread['spread (pp)'].max():.2f} points for {p6.case_label(worst)}" in text


def test_tolerance_text_quotes_the_tolerance_table():
    cols = ["as designed (%)", "rounded to whole degrees (%)", "+-0.5 deg errors: 5th pct (%)", "median (%)", "95th pct (%)"]
    tol = pd.DataFrame([[48.7, 40.5, 33.9, 39.3, 42.4], [49.7, 45.1, 39.4, 43.8, 47.8]], columns=cols,
                       index=["nominal optimum", "robust optimum"])
    text = p11.tolerance_markdown(tol, 0.5)
    assert "costs 8 points (48.7 % to 40.5 %)" in text and "±0.5° cost a median 9 points" in text   # 48.7-40.5, 48.7-39.3
    assert "loses less under both (45.1 % rounded, median 43.8 % under errors)" in text
    assert "slightly better nominal reduction (49.7 % against 48.7 %)" in text
    with pytest.raises(ValueError, match="tol: expected the rows"):
        p11.tolerance_markdown(tol.iloc[::-1], 0.5)


def _mesh_tables():
    study = pd.DataFrame({"modes": [16, 32, 64, 128], "even energy (J)": [0.0213, 0.0285, 0.0322, 0.0346],
                          "16-element optimum, reduction (%)": [88.5, 82.2, 78.6, 74.5],
                          "re-optimised, at least (%)": [88, 85, 82, 76]},
                         index=pd.Index([16, 32, 64, 128], name="elements"))
    e = pd.Index([16, 32, 64, 128, 256, 512], name="elements")
    both = pd.DataFrame({"2nd mode (Hz)": [100.767, 100.495, 100.427, 100.410, 100.405, 100.404],
                         "20 inserts: even, point (J)": [0.02126, 0.02853, 0.03221, 0.03463, 0.03671, 0.03916],
                         "20 inserts: even, pulse (J)": [3.276e-5] * 6, "20 inserts: pulse optimum (%)": [0.0] * 6,
                         "6 inserts: even, point (J)": [0.00174, 0.002157, 0.003027, 0.004245, 0.005937, 0.008334],
                         "6 inserts: even, pulse (J)": ["0.0001556", "0.0001563"] + ["0.0001565"] * 4,   # printed digits
                         "6 inserts: pulse optimum (%)": [89.8, 89.9, 89.9, 89.9, 89.9, 89.9]}, index=e)
    return study, both


def test_mesh_text_quotes_both_mesh_tables():
    study, both = _mesh_tables()
    text = p11.mesh_markdown(study, both)
    assert f"rises by {100 * (0.0346 / 0.0213 - 1):.0f} % from 16 to 128 elements" in text            # 62 %
    assert f"({0.03916 / 0.02126:.2f} times its 16-element value at 512 elements; {0.008334 / 0.00174:.1f} times" in text
    assert "settled at 100.41 Hz to four digits by 128 elements" in text
    assert "88.5 % falls to 74.5 % on 128 elements (at least 76 %" in text and "°" not in text
    assert "on every mesh from 16 elements for 20 inserts and from 64 elements for 6 inserts" in text
    assert "the even row is already the best row found" in text and "by 89.9 %" in text


def test_damping_text_quotes_the_damping_tables():
    ratios = pd.Index([0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.65], name="damping ratio")
    damp = pd.DataFrame({"even energy (J)": np.linspace(0.02, 0.0003, 8),
                         "1 % optimum, reduction (%)": [88.5, 77.5, 42.3, 13.7, 1.6, -1.0, -1.5, -1.5],
                         "re-optimised, reduction (%)": [88.5, 77.8, 47.6, 21.5, 6.2, 1.1, 0.0, 0.0]}, index=ratios)
    cols = pd.MultiIndex.from_product([["20 inserts", "6 inserts"], ["16 el., point: 1 % optimum (%)",
                                       "128 el., point: 1 % optimum (%)", "256 el., pulse: re-optimised (%)"]])
    values = np.column_stack([[88.5, 77.5, 42.3, 13.7, 1.6, -1.0, -1.5, -1.5], [74.5, 51.8, 14.8, 3.3, 0.4, -0.1, -0.2, -0.2],
                              np.zeros(8), [32.6, 20.8, 14.2, 12.0, 7.1, 3.7, 2.4, 1.6],
                              [0.5, 0.4, 0.3, 0.2, 0.1, 0.1, 0.0, 0.0], [89.9, 88.0, 86.0, 81.9, 60.0, 30.0, 15.0, 10.4]])
    text = p11.damping_markdown(damp, pd.DataFrame(values, index=ratios, columns=cols))
    assert "(42 % at 5 %, 14 % at 10 %)" in text and "(47.6 % and 21.5 %)" in text
    assert "same row's 42 % at 5 % damping is 15 % on 128 elements" in text
    assert "6-insert row's 33 % at 1 % is 0.5 %" in text
    assert "nothing to gain at any damping" in text and "(89.9 % at 1 %, 81.9 % at 10 %) and still 10.4 % at 65 %" in text
    with pytest.raises(ValueError, match=r"ratios = \(0.05, 0.3\)"):
        p11.damping_markdown(damp, pd.DataFrame(values, index=ratios, columns=cols), ratios=(0.05, 0.3))


@pytest.mark.parametrize("notebook, call", [
    ("04", "findings.chevallier_reading_markdown()"), ("06", "p6.time_step_markdown(steps)"),
    ("06", "p6.cross_speed_markdown(cross)"), ("06", "summary.chapter6_findings_markdown()"),
    ("06a", "summary.chapter6_verdicts_markdown("), ("06a", "p6.converged_conclusion_markdown("),
    ("06b", "p6.seed_study_markdown(agreement, best_table)"), ("06b", "p6.optimiser_comparison_markdown("), ("11", "p11.tolerance_markdown(tol, tolerance_deg)"),
    ("11", "p11.mesh_markdown(mesh, both_meshes, mesh_case)"), ("11", "p11.damping_markdown(damp, both_d")])
def test_the_notebooks_show_the_generated_paragraphs(notebook, call):
    import json

    from bitlab import paths
    path = next(paths.NOTEBOOKS.glob(f"{notebook}-*.ipynb"))
    sources = ["".join(c["source"]) for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
    assert any(s.startswith("Markdown(") and call in s or f"\nMarkdown({call}" in s for s in sources), (path.name, call)
