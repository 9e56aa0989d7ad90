"""The relocation search (``method="vnd"``): canonical rows, the relocation neighbourhood, its energy and
history, and an agreement of seeds on one representative case (issue 10)."""
import numpy as np
import pytest

import bitlab
from bitlab.patterns.objective import RowObjective
from bitlab.patterns.relocation import GlobalBudget, canonical_row, global_search, relocation_moves, same_row
from bitlab.vibration.excitation import cyclic_gaps_deg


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


def test_seeds_agree_on_a_representative_case(thesis):
    """Lateral, 6 inserts, 60 rpm (Table 6-2): three seeds of the relocation search agree within 0.5 pp, and
    the result is at least as good as the default search's."""
    runs = [bitlab.optimise_row(thesis, "lateral", 6, 60.0, method="vnd", seed=s) for s in (0, 1, 2)]
    red = np.array([r.reduction_pct for r in runs])
    assert red.max() - red.min() <= 0.5
    default = bitlab.optimise_row(thesis, "lateral", 6, 60.0)
    assert red.min() >= default.reduction_pct - 0.5
    for r in runs:   # every reported reduction is the exact value of the reported row
        e = bitlab.energy_rms(thesis, "lateral", r.angles_deg, 60.0)
        assert r.reduction_pct == pytest.approx(100 * (1 - e / r.even_energy_j), rel=1e-9)


def test_bad_budget_and_seed(thesis):
    obj = RowObjective(thesis, "axial", 6, [60.0])
    with pytest.raises(ValueError, match="budget"):
        global_search(obj, 0, "huge")
    with pytest.raises(ValueError, match="seed"):
        global_search(obj, -1)
    with pytest.raises(ValueError, match="budget"):
        bitlab.optimise_row(thesis, "axial", 6, 60.0, method="ga", budget="long")


def test_two_processes_give_the_serial_descents_and_kicks_to_the_last_bit(thesis):
    """global_search(workers=2): the descents and kicks in two processes give the serial search's row, objective,
    evaluations, history and finals exactly; in this case a kick that starts a round of two finds a lower row,
    so the kick after it is discarded and run again from that row (the rewound generator's path is taken)."""
    budget = GlobalBudget(screen=64, chains=2, step_deg=6.0, polish_per_sweep=1, max_sweeps=3, maxiter=30, kicks=6)
    runs = []
    for workers in (1, 2):
        obj = RowObjective(thesis, "torsional", 6, [110.0])
        row, value, track = global_search(obj, 3, budget, workers=workers)
        runs.append((row, value, obj.evaluations, track.history, track.finals))
    (row, value, evaluations, history, finals), parallel = runs
    assert np.array_equal(row, parallel[0]) and value == parallel[1]
    assert evaluations == parallel[2] and history == parallel[3] and finals == parallel[4]
    first_kick = len(finals) - budget.kicks
    lower = [k - first_kick for k in range(first_kick, len(finals)) if finals[k] < min(finals[:k])]
    assert any(j % 2 == 0 and j < budget.kicks - 1 for j in lower)
    with pytest.raises(ValueError, match=r"workers = 0"):
        global_search(obj, 0, "quick", workers=0)
