"""Symmetric rows (:mod:`bitlab.patterns.symmetric`): each family has the symmetry it claims, every row is
feasible, and the energy's gradient at a rotationally symmetric row is itself symmetric (the rows hold
critical points of the energy), checked on the closed form's adjoint gradient."""
import numpy as np
import pytest

import bitlab
from bitlab.patterns.relocation import same_row
from bitlab.patterns.symmetric import rows_from_zero, mirror_rows, rotational_rows, symmetric_rows
from bitlab.vibration.energy import energy_model
from bitlab.vibration.excitation import cyclic_gaps_deg


@pytest.mark.parametrize("n, folds", [(6, 2), (6, 3), (20, 4), (20, 5), (20, 10), (20, 20)])
def test_rotational_rows_repeat_every_sector(n, folds):
    rows = rotational_rows(n, folds, 9.0, 256, seed=3)
    assert rows.shape[1] == n and np.all(rows[:, 0] == 0.0)
    assert np.all(cyclic_gaps_deg(rows) >= 9.0 - 1e-9)
    gaps = cyclic_gaps_deg(rows)
    # the gap sequence repeats with period n / folds: the row turned by 360 / folds is the same row
    assert np.allclose(gaps, np.roll(gaps, n // folds, axis=1), atol=1e-9)
    if folds == n:
        assert np.allclose(rows, bitlab.even_row(n)[None, :])


@pytest.mark.parametrize("n", [5, 6, 7, 20])
def test_mirror_rows_equal_their_mirror_image(n):
    rows = mirror_rows(n, 9.0, 128, seed=1)
    assert len(rows) >= 128 and rows.shape[1] == n
    assert np.all(cyclic_gaps_deg(rows) >= 9.0 - 1e-9) and np.all(rows[:, 0] == 0.0)
    for row in rows[::17]:
        assert same_row(row, np.mod(-row, 360.0), tol_deg=1e-7)


def test_symmetric_rows_gather_every_family_and_are_canonical():
    rows = symmetric_rows(20, 9.0, 64, seed=0)
    # divisors 2, 4, 5, 10 (64 points each), the 20-fold family is the even row alone and not listed; two
    # mirror families of 64 points
    assert rows.shape == (4 * 64 + 2 * 64, 20)
    assert np.allclose(rows_from_zero(rows), rows)
    assert symmetric_rows(2, 9.0, 8).shape == (0, 2)
    # the seed scrambles the sets; the same seed gives the same rows
    assert np.array_equal(symmetric_rows(6, 9.0, 64, seed=5), symmetric_rows(6, 9.0, 64, seed=5))
    assert not np.array_equal(symmetric_rows(6, 9.0, 64, seed=5), symmetric_rows(6, 9.0, 64, seed=6))


def test_bad_folds_and_counts_are_refused():
    with pytest.raises(ValueError, match="folds = 4 does not divide n_inserts = 6"):
        rotational_rows(6, 4, 9.0, 16)
    with pytest.raises(ValueError, match="count"):
        symmetric_rows(6, 9.0, 0)
    with pytest.raises(ValueError, match="exceeds 360"):
        symmetric_rows(50, 9.0, 16)


@pytest.mark.parametrize("motion, rpm", [("lateral", 60.0), ("torsional", 150.0), ("axial", 90.0)])
def test_energy_gradient_is_symmetric_at_a_rotationally_symmetric_row(thesis, motion, rpm):
    """Turning a d-fold row by 360/d degrees maps it onto itself, so the gradient of its energy repeats every
    sector, and the sector's mean gradient (the direction that turns the whole row) is zero."""
    model = energy_model(thesis, motion)
    rows = rotational_rows(6, 3, 9.0, 8, seed=2)[1:4]
    value, grad = model.rms_and_gradient(rows, rpm)
    scale = np.abs(grad).max()
    assert scale > 0
    assert np.allclose(grad, np.roll(grad, 2, axis=1), atol=1e-9 * scale, rtol=0)
    assert np.allclose(grad.sum(axis=1), 0.0, atol=1e-9 * scale)
    # and a row that is not symmetric has no such gradient
    other = np.array([[0.0, 31.0, 97.0, 160.0, 230.0, 300.0]])
    _, g = model.rms_and_gradient(other, rpm)
    assert not np.allclose(g, np.roll(g, 2, axis=1), atol=1e-3 * np.abs(g).max())


def test_long_budget_of_the_default_method_is_the_descent_with_symmetric_starts(thesis, monkeypatch):
    """``optimise_row(budget="long")`` runs the screened descent with the symmetric screen (shrunk here so that
    the test is quick): the same row as ``method="vnd"``, and its screen includes every symmetric family."""
    import dataclasses
    from bitlab.patterns import relocation
    small = dataclasses.replace(relocation.BUDGETS["quick-small"], screen=256, chains=1, kicks=0, max_sweeps=2,
                                symmetric=64, symmetric_chains=1)
    monkeypatch.setitem(relocation.BUDGETS, "long-small", small)
    best = bitlab.optimise_row(thesis, "torsional", 6, 150.0, budget="long", announce_cost=False)
    vnd = bitlab.optimise_row(thesis, "torsional", 6, 150.0, method="vnd", budget="long")
    assert np.array_equal(best.angles_deg, vnd.angles_deg) and best.energy_j == vnd.energy_j
    # one symmetric chain, one screened (unless it is the same row, as here), and the mirror's descent
    assert best.budget == "long" and best.restarts in (2, 3)
    # the screen: 256 Sobol rows, the symmetric families of six inserts (2- and 3-fold, two mirror families)
    sym = symmetric_rows(6, 9.0, 64)
    assert best.evaluations > 256 + len(sym)
    # the best symmetric row of the screen is no better than the result
    e_sym = min(bitlab.energy_rms(thesis, "torsional", r, 150.0) for r in sym)
    assert best.energy_j <= e_sym * (1 + 1e-12)
