"""Insert-pattern optimisation: constraints, determinism, gradients, the GA port and bad input."""
import numpy as np
import pytest

import bitlab
from bitlab.vibration.energy import energy_model
from bitlab.vibration.excitation import cyclic_gaps_deg, even_row
from bitlab.patterns.ga import GaOptions, rank_expectation, stochastic_uniform
from bitlab.patterns.local import fd_gradient
from bitlab.patterns.objective import RowObjective
from bitlab.patterns.search import optimise_row


@pytest.mark.parametrize("mode", ["lateral", "axial", "torsional"])
def test_adjoint_gradient_matches_central_differences(thesis, mode):
    m = energy_model(thesis, mode, 0.01)
    rows = np.array([[0, 57, 121, 185, 248, 306.0], [0, 14, 86, 169, 274, 299.0]])
    _, g = m.rms_and_gradient(rows, 90.0)
    fd = np.zeros_like(rows)
    h = 1e-4
    for j in range(rows.shape[1]):
        up, dn = rows.copy(), rows.copy()
        up[:, j] += h
        dn[:, j] -= h
        fd[:, j] = (m.rms_batch(up, 90.0, validate=False) - m.rms_batch(dn, 90.0, validate=False)) / (2 * h)
    assert np.abs(g - fd).max() <= 1e-6 * np.abs(fd).max()
    # rotating the whole row changes nothing: the gradient components sum to zero
    assert np.abs(g.sum(axis=1)).max() <= 1e-9 * np.abs(g).max()


def test_fd_gradient_richardson(thesis):
    """The central-difference helper agrees with its Richardson extrapolation (h, h/2)."""
    obj = RowObjective(thesis, "torsional", 6, 60.0)
    x = np.array([50.0, 101, 132, 148, 268])
    g1 = fd_gradient(obj, x, 1e-3)
    g2 = fd_gradient(obj, x, 5e-4)
    rich = (4 * g2 - g1) / 3
    assert np.abs(g2 - rich).max() <= 1e-6 * np.abs(rich).max()


def test_sorted_uniform_map_is_feasible_and_onto(thesis, rng):
    obj = RowObjective(thesis, "lateral", 20, 90.0)
    rows = obj.angles_from_unit(rng.random((500, 19)))
    assert np.all(cyclic_gaps_deg(rows) >= 9.0 - 1e-9)
    assert np.all(rows[:, 0] == 0.0)
    # the map inverts on sorted input: any feasible row is reached
    back = obj.angles_from_unit(obj.unit_from_angles(rows))
    assert np.allclose(back, rows)
    assert np.allclose(obj.angles_from_unit(obj.unit_from_angles(even_row(20))), even_row(20))


def test_rank_scaling_and_stochastic_uniform_selection():
    e = rank_expectation(np.array([3.0, 1.0, 2.0, 10.0]), 32)
    assert e.sum() == pytest.approx(32)
    assert e[1] == pytest.approx(32 / (1 + 1 / np.sqrt(2) + 1 / np.sqrt(3) + 0.5))     # rank 1
    assert e[0] / e[1] == pytest.approx(1 / np.sqrt(3))
    parents = stochastic_uniform(e, 32, np.random.default_rng(0))
    counts = np.bincount(parents, minlength=4)
    # SUS gives every individual floor or ceil of its expectation
    assert np.all(np.abs(counts - e) < 1.0)


@pytest.mark.parametrize("method", ["ga", "de", "polish", "best"])
def test_methods_are_feasible_deterministic_and_beat_even(thesis, method):
    a = optimise_row(thesis, "axial", 6, 150.0, method=method, seed=3, budget="quick")
    b = optimise_row(thesis, "axial", 6, 150.0, method=method, seed=3, budget="quick")
    assert np.array_equal(a.angles_deg, b.angles_deg) and a.reduction_pct == b.reduction_pct
    assert a.angles_deg[0] == 0.0 and np.all(np.diff(a.angles_deg) > 0)
    assert np.all(cyclic_gaps_deg(a.angles_deg) >= 9.0 - 1e-7)
    assert a.reduction_pct > 0.0
    # the reported reduction is the energy of the reported row
    e = bitlab.energy_rms(thesis, "axial", a.angles_deg, 150.0)
    assert a.energy_j == pytest.approx(e, rel=1e-12)
    assert a.reduction_pct == pytest.approx(100 * (1 - e / bitlab.energy_rms(thesis, "axial", even_row(6), 150.0)))


def test_best_reaches_the_thesis_pattern_and_claim_for_lateral_6_at_60(thesis):
    """Table 6-2: the thesis claims 58 %; its pattern gives 56.2 % in bitlab's model."""
    r = optimise_row(thesis, "lateral", 6, 60.0)
    thesis_row = np.array([0, 57, 121, 185, 248, 306.0])
    e_thesis = bitlab.energy_rms(thesis, "lateral", thesis_row, 60.0)
    assert r.energy_j <= e_thesis
    assert r.reduction_pct >= 58.0


def test_multi_speed_objective_is_the_mean(thesis):
    r = optimise_row(thesis, "torsional", 6, [60.0, 90.0], method="polish", budget="quick")
    m = energy_model(thesis, "torsional", 0.01)
    mean = np.mean([m.rms(r.angles_deg, s) for s in (60.0, 90.0)])
    assert r.energy_j == pytest.approx(mean, rel=1e-12)
    cross = r.cross_speed(thesis, [60.0, 90.0])
    assert set(cross) == {60.0, 90.0}


def test_tight_gap_leaves_only_the_even_row(thesis):
    r = optimise_row(thesis, "axial", 40, 60.0)
    assert np.allclose(r.angles_deg, even_row(40)) and r.reduction_pct == pytest.approx(0.0)


def test_ga_options_follow_matlab_defaults():
    o = GaOptions()
    assert (o.population_size, o.elite_count, o.crossover_fraction, o.generations, o.stall_generations) == \
        (20, 2, 0.8, 100, 50)
    assert round(o.crossover_fraction * (o.population_size - o.elite_count)) == 14


@pytest.mark.parametrize("kwargs, match", [
    (dict(n_inserts=41), "n_inserts \\* min_gap_deg"),
    (dict(n_inserts=1), "n_inserts"),
    (dict(rpm=0.0), "rpm"),
    (dict(rpm=[60.0, float("nan")]), "rpm"),
    (dict(rpm=[]), "rpm"),
    (dict(method="simplex"), "method"),
    (dict(motion="whirl"), "motion"),
    (dict(seed=-1), "seed"),
    (dict(min_gap_deg=-1.0), "min_gap_deg"),
])
def test_bad_input(thesis, kwargs, match):
    args = dict(drillstring=thesis, motion="lateral", n_inserts=6, rpm=60.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        optimise_row(**args)


def test_objectives_take_drillstring_and_motion_only(thesis):
    row = np.array([0.0, 50.0, 101.0, 132.0, 148.0, 300.0])
    assert energy_model(drillstring=thesis, motion="axial", damping=0.01) is energy_model(thesis, "axial", 0.01)
    by_name = RowObjective(drillstring=thesis, motion="torsional", n_inserts=6, rpms=60.0)
    by_position = RowObjective(thesis, "torsional", 6, 60.0)
    assert by_name.motion == "torsional" and not hasattr(by_name, "mode")
    assert by_name(row[None, :], count=False)[0] == by_position(row[None, :], count=False)[0]
    with pytest.raises(TypeError, match="unexpected keyword argument 'mode'"):
        RowObjective(thesis, mode="torsional", n_inserts=6, rpms=60.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'string'"):
        energy_model(string=thesis, motion="axial")
    with pytest.raises(ValueError, match="motion = 'sideways'"):
        energy_model(thesis, "sideways")
    with pytest.raises(TypeError, match="drillstring = "):
        RowObjective(None, "torsional", 6, 60.0)
