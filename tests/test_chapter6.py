"""Chapter-6 helpers: the reduction of any row, the cross-speed tables."""
import numpy as np
import pytest

import bitlab
from bitlab.patterns.search import RowOptimum
from bitlab.thesis import chapter6 as c6
from bitlab.vibration.excitation import even_row


def test_reduction_of_is_the_mean_energy_ratio(thesis):
    row = np.array([0, 50, 101, 132, 148, 268.0])
    e = np.mean([bitlab.energy_rms(thesis, "torsional", row, r) for r in (60.0, 75.0, 90.0)])
    e0 = np.mean([bitlab.energy_rms(thesis, "torsional", even_row(6), r) for r in (60.0, 75.0, 90.0)])
    assert c6.reduction_of("torsional", 6, [60.0, 75.0, 90.0], row, thesis) == pytest.approx(100 * (1 - e / e0), rel=1e-12)
    # the same as the case's objective, and the thesis's 84 % example gives 83.1 % in bitlab's model
    case = next(c for c in c6.cases() if c.table == "6-9" and c.pattern == "150")
    pat = c6.thesis_pattern(case)
    assert c6.reduction_of("axial", 20, 150.0, pat) == pytest.approx(c6.evaluate_pattern(case, pat), rel=1e-12)
    assert round(c6.reduction_of("axial", 20, 150.0, pat), 1) == 83.1
    assert c6.reduction_of("axial", 20, 150.0, even_row(20)) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="angles"):
        c6.reduction_of("axial", 20, 150.0, row)


def _as_optimum(case, angles):
    return RowOptimum(motion=case.motion, n_inserts=case.n_inserts, rpms=case.rpms, method="given", seed=0, min_gap_deg=9.0,
                      cone_to_bit_ratio=2.0, damping_ratio=0.01, angles_deg=np.asarray(angles, float), energy_j=0.0,
                      even_energy_j=0.0, reduction_pct=0.0, evaluations=0)


def test_cross_table_of_table_6_2(thesis):
    cases = [c for c in c6.cases() if c.table == "6-2"]
    optima = {c: _as_optimum(c, c6.thesis_pattern(c)) for c in cases}
    t = c6.cross_table("6-2", (60.0, 90.0, 150.0), optima, thesis)
    assert list(t.columns.get_level_values(0).unique()) == [f"optimised for {s} rpm" for s in ("60", "90", "150")]
    # the published rows: "-" at the row's own speed, +10 % for the 90 rpm row at 60 rpm (Table 6-2)
    pub = "thesis, published"
    assert np.isnan(t.loc["60 rpm", ("optimised for 60 rpm", pub)]) and t.loc["60 rpm", ("optimised for 90 rpm", pub)] == 10.0
    # bitlab's change of the 60 rpm row at 90 rpm: 100 (E / E_even - 1)
    row = c6.thesis_pattern(cases[0])
    ref = 100 * (bitlab.energy_rms(thesis, "lateral", row, 90.0) / bitlab.energy_rms(thesis, "lateral", even_row(6), 90.0) - 1)
    assert t.loc["90 rpm", ("optimised for 60 rpm", "thesis row (bitlab model)")] == pytest.approx(ref, rel=1e-12)
    assert round(ref, 1) == -9.7
    # given the published rows as "optima", the two bitlab columns agree
    assert np.array_equal(t.xs("bitlab optimum", axis=1, level=1), t.xs("thesis row (bitlab model)", axis=1, level=1))
    with pytest.raises(ValueError, match="table_id"):
        c6.cross_table("6-4", (60.0,), optima, thesis)
