"""Chapter 11 studies: composite objectives, gradients, tolerance, whole bit, verdicts."""
import numpy as np
import pytest

import bitlab
from bitlab.vibration.energy import energy_model
from bitlab.patterns.composite import CompositeObjective, Term
from bitlab.thesis import studies as st
from bitlab.vibration.excitation import even_row


def test_composite_objective_gradient_and_normalisation(thesis):
    delta = st.angle_errors(6, 0.5, 4, seed=2)
    obj = CompositeObjective(thesis, 6, [Term("axial", 60.0, 0.5), Term("lateral", 90.0, 0.5)], delta)
    x = np.array([[0, 57, 121, 185, 248, 306.0]])
    v, g = obj.value_and_gradient(x)
    h = 1e-4
    fd = np.zeros(6)
    for j in range(6):
        up, dn = x.copy(), x.copy()
        up[0, j] += h
        dn[0, j] -= h
        fd[j] = (obj(up, count=False)[0] - obj(dn, count=False)[0]) / (2 * h)
    assert np.allclose(g[0], fd, rtol=1e-5, atol=1e-7 * np.abs(fd).max())
    plain = CompositeObjective(thesis, 6, [Term("axial", 60.0, 0.3), Term("lateral", 90.0, 0.7)])
    assert plain(even_row(6)[None, :], count=False)[0] == pytest.approx(1.0)


def test_robust_optimum_is_feasible_and_reports_the_mean(thesis):
    r = st.robust_optimum(thesis, "axial", 6, 150.0, 0.5, 4, seed=1, random_starts=1)
    delta = st.angle_errors(6, 0.5, 4, seed=1)
    m = bitlab.energy_rms
    mean = np.mean([m(thesis, "axial", np.sort(r.angles_deg + d), 150.0) for d in delta])
    assert r.objective == pytest.approx(mean / m(thesis, "axial", even_row(6), 150.0), rel=1e-9)
    assert np.diff(np.r_[r.angles_deg, 360.0]).min() >= 9.0 - 1e-7


def test_band_objective_is_the_mean_over_its_speeds(thesis):
    obj = st.band_objective(thesis, "torsional", 6, 60.0, 90.0, 4)
    row = np.array([0, 50, 101, 132, 148, 268.0])
    direct = np.mean([bitlab.energy_rms(thesis, "torsional", row, r) / bitlab.energy_rms(thesis, "torsional", even_row(6), r)
                      for r in np.linspace(60, 90, 4)])
    assert obj(row[None, :], count=False)[0] == pytest.approx(direct, rel=1e-12)
    with pytest.raises(ValueError, match="rpm_hi"):
        st.band_objective(thesis, "torsional", 6, 90.0, 60.0)


def test_whole_bit_superposition(thesis):
    ang = st.whole_bit_angles([even_row(4)], (0.0, 45.0))
    assert np.allclose(ang, np.sort(np.r_[even_row(4), even_row(4) + 45.0]))
    # two cones in phase = one row of doubled impulses: energy x 4
    e1 = bitlab.energy_rms(thesis, "axial", even_row(6), 90.0)
    # coincident impulses are refused by energy_rms (one row has distinct inserts); the model takes them unchecked
    both = st.whole_bit_angles([even_row(6)], (0.0, 0.0))[None, :]
    e2 = energy_model(thesis, "axial").rms_batch(both, 90.0, validate=False)[0]
    assert e2 == pytest.approx(4 * e1, rel=1e-9)


def test_damping_study_shrinks_the_benefit(thesis):
    opt = bitlab.optimise_row(thesis, "axial", 6, 150.0, budget="quick")
    d = st.damping_study(thesis, "axial", 6, 150.0, opt.angles_deg, (0.01, 0.3), reoptimise=False)
    r = d["1 % optimum, reduction (%)"]
    assert r.iloc[0] == pytest.approx(opt.reduction_pct, rel=1e-9)
    assert abs(r.iloc[1]) < r.iloc[0]


def test_claims_table_verdicts():
    import pandas as pd
    from bitlab import paths
    from bitlab.thesis import claims as conclusions
    from bitlab.thesis.verdicts import NOT, PARTLY, REPRODUCED
    t = pd.read_csv(paths.RESULTS / "chapter6_reductions.csv", dtype={"table": str, "speeds": str})
    c = conclusions.claims_table(t)
    assert set(c["verdict"]) <= {REPRODUCED, PARTLY, NOT}
    row = c[c["claim"].str.startswith("Section 8.2")].iloc[0]
    assert row["verdict"] == NOT
    assert c[c["claim"].str.startswith("Table 6-1: lateral")].iloc[0]["verdict"] == REPRODUCED
