"""Renamed keywords keep working for one release, and the composite optimum is a record (issue 11)."""
import warnings

import numpy as np
import pytest

from bitlab import thesis_drillstring
from bitlab.patterns.composite import CompositeObjective, CompositeOptimum, Term, optimise_composite
from bitlab.patterns.objective import RowObjective
from bitlab.vibration.energy import energy_model

thesis = thesis_drillstring()


def test_energy_model_old_keywords_warn_and_give_the_same_model():
    new = energy_model(drillstring=thesis, motion="axial", damping=0.01)
    with pytest.warns(DeprecationWarning, match="string="):
        old = energy_model(string=thesis, motion="axial", damping=0.01)
    assert old is new          # the same cached model
    with pytest.raises(ValueError, match="motion = 'sideways'"):
        energy_model(thesis, "sideways")


def test_row_objective_motion_and_deprecated_mode():
    row = np.array([0.0, 50.0, 101.0, 132.0, 148.0, 300.0])
    new = RowObjective(thesis, "torsional", 6, 60.0)
    with pytest.warns(DeprecationWarning, match="mode="):
        old = RowObjective(drillstring=thesis, mode="torsional", n_inserts=6, rpms=60.0)
    assert new.motion == "torsional"
    assert old(row[None, :], count=False)[0] == pytest.approx(new(row[None, :], count=False)[0], rel=1e-14)
    with pytest.warns(DeprecationWarning, match="RowObjective.mode"):
        assert new.mode == "torsional"
    with pytest.raises(TypeError, match="drillstring = "):
        RowObjective(None, "torsional", 6, 60.0)


def test_composite_optimum_round_trips_as_a_record():
    obj = CompositeObjective(thesis, 6, [Term("axial", 60.0, 0.5), Term("lateral", 90.0, 0.5)])
    with pytest.warns(DeprecationWarning, match="string="):
        CompositeObjective(string=thesis, n_inserts=6, terms=[Term("axial", 60.0)])
    res = optimise_composite(obj, random_starts=1, seed=0, maxiter=20)
    d = res.to_dict()
    assert "history" not in d and d["terms"][0] == {"motion": "axial", "rpm": 60.0, "weight": 0.5,
                                                    "damping_ratio": 0.01}
    back = CompositeOptimum.from_dict(d)
    assert back.terms == res.terms and isinstance(back.terms[1], Term)
    np.testing.assert_array_equal(back.angles_deg, res.angles_deg)
    assert back.reduction_pct == res.reduction_pct
    # the reduction is the objective against the even row's, as a percentage
    assert res.reduction_pct == pytest.approx(100 * (1 - res.objective / res.even_objective), rel=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Term("axial", 60.0).motion == "axial"
