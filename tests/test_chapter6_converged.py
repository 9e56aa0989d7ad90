"""Chapter 6 on the converged model, and the figures of notebook 06."""
import matplotlib
import numpy as np
import pandas as pd
import pytest

import bitlab
from bitlab.thesis import chapter6 as c6
from bitlab.thesis import chapter6_figures as f6
from bitlab.thesis import converged as cv
from bitlab.thesis import search_evidence as se
from bitlab.vibration.excitation import even_row

matplotlib.use("Agg")


def _case(motion, n, pattern):
    return next(c for c in c6.cases() if (c.motion, c.n_inserts, c.pattern) == (motion, n, pattern))


def _runs():
    rows = []
    for motion, t_th, t_cv in (("axial", 1.0, 4.0), ("lateral", 2.0, 5.0)):
        c = _case(motion, 6, "150")
        for seed, red in enumerate((10.0, 12.0)):
            for model, sec in (("thesis", t_th), ("converged", t_cv)):
                rows.append(dict(zip(se.KEY, se.case_key(c))) | {
                    "seed": seed, "model": model, "seconds": sec, "reduction_pct": red + (model == "converged"),
                    "angles_deg": se.format_row(even_row(6) + np.r_[0, seed, 0, 0, 0, 0])})
    return pd.DataFrame(rows)


def test_time_ratio_and_converged_optima():
    t = cv.time_ratio(_runs())
    assert t.loc["axial", "ratio (-)"] == pytest.approx(4.0) and t.loc["lateral", "ratio (-)"] == pytest.approx(2.5)
    assert t.loc["all", "ratio (-)"] == pytest.approx(18.0 / 6.0)
    opt = cv.converged_optima(_runs())
    assert np.allclose(opt[_case("axial", 6, "150")], even_row(6) + np.r_[0, 1, 0, 0, 0, 0])   # seed 1: 13 %
    spread = cv.converged_spread(_runs())
    assert spread.loc[se.case_key(_case("axial", 6, "150")), "spread (pp)"] == pytest.approx(2.0)


def test_five_way_table_evaluates_every_row_live():
    case = _case("axial", 6, "150")
    pat = c6.thesis_pattern(case)
    t = cv.five_way_table({case: pat}, {case: even_row(6)}, elements=32)
    row = t.loc[se.case_key(case)]
    assert row["claim (%)"] == 23.0 and row["thesis row, thesis model (%)"] == pytest.approx(c6.evaluate_pattern(case, pat))
    assert row["bitlab optimum, thesis model (%)"] == row["thesis row, thesis model (%)"]
    assert row["bitlab optimum, converged model (%)"] == pytest.approx(0.0, abs=1e-9)
    s = bitlab.thesis_drillstring(32)
    e = bitlab.energy_rms(s, "axial", pat, 150.0, pulse_s=bitlab.DEFAULT_PULSE_S, tolerance=1e-6)
    e0 = bitlab.energy_rms(s, "axial", even_row(6), 150.0, pulse_s=bitlab.DEFAULT_PULSE_S, tolerance=1e-6)
    assert row["thesis row, converged model (%)"] == pytest.approx(100 * (1 - e / e0), rel=1e-6)
    # the passing frequency of 6 inserts at 150 rpm with the cone at twice the bit speed: 30 Hz
    p = cv.passing_table(t, elements=32).loc[se.case_key(case)]
    assert p["passing frequency (Hz)"] == pytest.approx(30.0)
    d = bitlab.DEFAULT_PULSE_S
    big = np.pi / d
    w = 2 * np.pi * 30.0
    assert p["pulse weight at it (-)"] == pytest.approx(abs(big**2 * np.cos(w * d / 2) / (big**2 - w**2)), rel=1e-12)
    f = bitlab.thesis_drillstring(32).modal("axial").omega / (2 * np.pi)
    assert p["nearest mode (Hz)"] == pytest.approx(f[np.argmin(abs(f - 30.0))])


def test_motion_verdicts():
    idx = pd.MultiIndex.from_tuples([("6-2", "lateral", 6, "60"), ("6-2", "lateral", 6, "90"),
                                     ("6-8", "axial", 6, "60"), ("6-8", "axial", 6, "90")], names=se.KEY)
    t = pd.DataFrame({"bitlab optimum, thesis model (%)": [50.0, 40.0, 30.0, 20.0],
                      "bitlab optimum, converged model (%)": [10.0, 2.0, 1.0, 0.0]}, index=idx)
    v = cv.motion_verdicts(t)
    assert v.loc["lateral", "median, converged model (%)"] == 6.0 and v.loc["lateral", "cases at or above the threshold"] == 1
    assert bool(v.loc["lateral", "pays off"]) and not bool(v.loc["axial", "pays off"])
    assert "thesis rows worse than even, converged model" not in v
    t["thesis row, converged model (%)"] = [-1.0, 2.0, -3.0, -0.5]
    assert list(cv.motion_verdicts(t)["thesis rows worse than even, converged model"]) == [1, 2]
    assert v.loc["axial", "median, thesis model (%)"] == 25.0


def test_method_comparison_figure_plots_the_median_over_seeds():
    rows = [{"case": "a", "method": "ga", "seed": s, "evaluations": e, "best_reduction_pct": v}
            for s, vals in ((0, (1.0, 3.0)), (1, (2.0, 5.0)), (2, (4.0, 6.0))) for e, v in zip((10, 100), vals)]
    fig = f6.method_comparison_figure(pd.DataFrame(rows), reference={"a": 7.0})
    ax = fig.axes[0]
    line = ax.get_lines()[0]
    assert np.array_equal(line.get_xdata(), [10, 100]) and np.array_equal(line.get_ydata(), [2.0, 5.0])
    assert ax.get_lines()[1].get_ydata()[0] == 7.0
    assert "(%)" in ax.get_ylabel() and "(–)" in ax.get_xlabel()


def test_optimum_rows_and_converged_figures():
    cases = c6.cases()
    rows = {c: c6.thesis_pattern(c) for c in cases}
    fig = f6.optimum_rows_figure(rows)
    assert len(fig.axes) == 24
    red = c6.evaluate_pattern(cases[17], rows[cases[17]])
    assert red > 0 and fig.axes[17].get_title() == f"axial, 20 inserts, 150 rpm\nreduction +{red:.1f} %"
    idx = pd.MultiIndex.from_tuples([("6-2", "lateral", 6, "60"), ("6-8", "axial", 6, "60")], names=se.KEY)
    t = pd.DataFrame({"claim": [58.0, 10.0], "x": [1.0, -2.0]}, index=idx)
    fig = f6.converged_figure(t)
    heights = [p.get_height() for p in fig.axes[1].patches]
    assert heights == [10.0, -2.0] and fig.axes[0].get_ylabel() == "reduction (%)"


def test_energy_vs_time_figure_panels():
    rows = {c: c6.thesis_pattern(c) for c in c6.cases()}
    fig = f6.energy_vs_time_figure("torsional", rows)
    assert [a.get_title() for a in fig.axes] == [f"torsional, {n} inserts, {r} rpm" for n in (6, 20)
                                                 for r in (60, 90, 150)]
    # the thesis row and the "optimum" are the same row here: their curves coincide
    ax = fig.axes[0]
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
    assert np.allclose(lines[1].get_ydata(), lines[2].get_ydata())
