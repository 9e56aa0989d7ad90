"""The default global search: canonical rows, the relocation neighbourhood, seed agreement and the
best-known table (issue 10)."""
import numpy as np
import pytest

import bitlab
from bitlab import chapter6 as c6
from bitlab import search_tables as st
from bitlab.excitation import cyclic_gaps_deg
from bitlab.optimise import RowObjective
from bitlab.search_global import canonical_row, global_search, relocation_moves, same_row


def test_canonical_row_is_the_same_for_every_rotation(rng):
    row = np.sort(rng.uniform(0, 360, 7))
    ref = canonical_row(row)
    assert ref[0] == 0.0 and np.all(np.diff(ref) > 0)
    # it starts after the largest gap
    assert cyclic_gaps_deg(ref)[-1] == pytest.approx(cyclic_gaps_deg(row).max(), abs=1e-9)
    for shift in (13.0, 101.5, 359.0):
        turned = np.mod(row + shift, 360.0)
        assert np.allclose(canonical_row(turned), ref, atol=1e-9)
        assert same_row(turned, row)
    # the even row ties at every insert; its canonical form is the even row
    assert np.allclose(canonical_row(bitlab.even_row(6) + 7.0), bitlab.even_row(6))


def test_same_row_tells_a_mirror_from_a_rotation():
    row = np.array([0.0, 20.0, 70.0, 200.0])
    assert same_row(row, np.mod(row + 33.0, 360.0))
    assert not same_row(row, np.mod(-row, 360.0))


def test_relocation_moves_are_every_feasible_single_insert_move():
    row = np.array([0.0, 30.0, 100.0, 190.0, 250.0])
    moves = relocation_moves(row, 9.0, 1.0)
    assert np.all(cyclic_gaps_deg(moves) >= 9.0 - 1e-9) and np.all(moves[:, 0] == 0.0)
    # brute force: insert j moved to integer degree p, every gap >= 9
    count = 0
    for j in range(row.size):
        rest = np.delete(row, j)
        for p in range(360):
            d = np.abs((p - rest + 180.0) % 360.0 - 180.0).min()
            count += d >= 9.0
    assert moves.shape == (count, row.size)


def test_global_search_returns_a_canonical_feasible_row_with_its_energy(thesis):
    obj = RowObjective(thesis, "torsional", 6, [150.0])
    row, value, track = global_search(obj, 0, "quick")
    assert np.allclose(canonical_row(row), row)
    assert np.all(cyclic_gaps_deg(row) >= 9.0 - 1e-7)
    assert value == pytest.approx(bitlab.energy_rms(thesis, "torsional", row, 150.0), rel=1e-12)
    # the history is monotone and ends at (or below, by round-off of the rotation) the returned value
    best = np.array([h[1] for h in track.history])
    assert np.all(np.diff(best) <= 0) and best[-1] <= value * (1 + 1e-12)


# a representative case whose seeds agree with the default budget (about 20 s for three seeds); the table for
# all 24 cases is results/seed_agreement.csv (benchmarks/search_tables.py), summarised in notebook 06
_FAST_CASES = [("6-2", "lateral", 6, "60")]


@pytest.mark.parametrize("key", _FAST_CASES)
def test_seeds_agree_and_reach_the_best_known_row(key):
    case = next(c for c in c6.cases() if st.case_key(c) == key)
    runs = st.seed_runs([case], seeds=(0, 1, 2), budget="normal")
    best = st.read_table(st.best_known_path())
    summary = st.agreement_summary(runs, best)
    row = summary.iloc[0]
    assert row["spread (pp)"] <= st.TOLERANCE_PP
    assert row["worst shortfall (pp)"] <= st.TOLERANCE_PP
    # the best-known row's stored reduction is its exact value under the case's objective
    stored = best.set_index(["table", "mode", "inserts", "speeds"]).loc[key]
    assert c6.evaluate_pattern(case, np.array(stored["angles_deg"].split(), dtype=float)) == \
        pytest.approx(stored["reduction_pct"], abs=1e-9)


def test_best_known_table_has_every_case_and_provenance():
    import json

    best = st.read_table(st.best_known_path())
    assert [tuple(r) for r in best[["table", "mode", "inserts", "speeds"]].itertuples(index=False)] == \
        [st.case_key(c) for c in c6.cases()]
    prov = json.loads(st.best_known_path().with_suffix(".provenance.json").read_text())
    assert {"command", "bitlab_version", "git_revision", "date_utc"} <= set(prov)
    # every row is feasible (9-degree gaps) and starts at 0
    for a in best["angles_deg"]:
        row = np.array(a.split(), dtype=float)
        assert row[0] == 0.0 and np.all(cyclic_gaps_deg(row) >= 9.0 - 1e-6)


def test_bad_budget_and_seed(thesis):
    obj = RowObjective(thesis, "axial", 6, [60.0])
    with pytest.raises(ValueError, match="budget"):
        global_search(obj, 0, "huge")
    with pytest.raises(ValueError, match="seed"):
        global_search(obj, -1)
    with pytest.raises(ValueError, match="budget"):
        bitlab.optimise_row(thesis, "axial", 6, 60.0, method="ga", budget="long")
