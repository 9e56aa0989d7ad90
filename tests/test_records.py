"""The result protocol: every record survives to_dict -> JSON -> from_dict unchanged."""
import json
from dataclasses import FrozenInstanceError, dataclass

import numpy as np
import pytest

from bitlab import RowOptimum, thesis_drillstring
from bitlab.bearings.design import DesignResult, thesis_bearings
from bitlab.patterns.composite import CompositeObjective, CompositeOptimum, Term, optimise_composite
from bitlab.records import Record, plain
from bitlab.rig import plan
from bitlab.runs import records as rr


def _through_json(record):
    return type(record).from_dict(json.loads(json.dumps(record.to_dict())))


def _optimum(**kw):
    base = dict(motion="axial", n_inserts=3, rpms=(60.0, 90.0), method="de", seed=1, min_gap_deg=9.0,
                cone_to_bit_ratio=2.0, damping_ratio=0.01, angles_deg=np.array([0.0, 100.0, 250.0]), energy_j=0.5,
                even_energy_j=1.0, reduction_pct=50.0, evaluations=12, history=[(1, 0.7), (12, 0.5)])
    return RowOptimum(**(base | kw))


def test_plain_and_a_small_record():
    assert plain({"a": np.float64(1.5), "b": (1, np.int64(2)), "c": np.arange(2.0)}) == {"a": 1.5, "b": [1, 2], "c": [0.0, 1.0]}

    @dataclass(frozen=True)
    class Pair(Record):
        x_m: np.ndarray
        span: tuple
    p = Pair(np.array([1.0, 2.0]), (3.0, 4.0))
    q = Pair.from_dict(p.to_dict())
    assert isinstance(q.x_m, np.ndarray) and np.array_equal(q.x_m, p.x_m) and q.span == (3.0, 4.0)
    with pytest.raises(ValueError, match="not fields of Pair"):
        Pair.from_dict({"x_m": [1.0], "span": [1.0], "y": 2})


def test_row_optimum_round_trip_keeps_the_json_schema():
    r = _optimum()
    d = r.to_dict()
    # the schema of today's result files: rpm (not rpms), no history, units in the names
    assert list(d) == ["motion", "n_inserts", "rpm", "method", "seed", "min_gap_deg", "cone_to_bit_ratio", "damping_ratio",
                       "angles_deg", "energy_j", "even_energy_j", "reduction_pct", "evaluations"]
    back = _through_json(r)
    assert back.to_dict() == d and back.rpms == (60.0, 90.0) and isinstance(back.angles_deg, np.ndarray)
    assert np.array_equal(back.angles_deg, r.angles_deg) and back.history == []
    with pytest.raises(FrozenInstanceError):
        r.energy_j = 0.0


def test_bearing_design_result_and_test_plan_round_trip():
    bs = thesis_bearings()
    d = DesignResult(bs["back"], bs["front"], 2051.0, 181.0, 2.8, 1.23, 1.0)
    back = _through_json(d)
    assert back == d and back.front.life_mrev(4.7e4, 2.2e4) == pytest.approx(bs["front"].life_mrev(4.7e4, 2.2e4))
    assert d.to_dict()["front"]["assumptions"]["b_m"] == 1.1
    p = plan.test_plan(4, 0.9)
    # the press force gives the governing (front) bearing its field load: 1.452 x Table 8-1's 17,700 lbf per cone
    field = plan.press_equivalence().matching_factors["front"] * 17700.0 * 4.4482216152605
    assert _through_json(p) == p and p.to_dict()["press_force_n"] == pytest.approx(field, rel=1e-9)


def test_optimisation_record_written_and_read(tmp_path):
    params = {"motion": "axial", "n_inserts": 3, "rpm": [60.0, 90.0], "method": "de", "seed": 1, "min_gap_deg": 9.0,
              "cone_to_bit_ratio": 2.0, "damping_ratio": 0.01, "budget": "quick"}
    path = rr.write_optimisation_record(tmp_path, params, _optimum(), {60.0: -50.0, 75.0: np.float64(12.5)})
    assert path.name == "motion=axial_n_inserts=3_rpm=60-90_method=de_seed=1_budget=quick.json"  # every non-default parameter named
    raw = json.loads(path.read_text())
    assert list(raw) == ["parameters", "result", "cross_speed_change_pct", "thesis_case", "run", "provenance"]
    assert raw["cross_speed_change_pct"] == {"60": -50.0, "75": 12.5}
    assert raw["thesis_case"] is None and raw["run"] is None           # not a chapter-6 case; not timed
    rec = rr.read_optimisation_record(path)
    assert rec.result.to_dict() == _optimum().to_dict() and rec.parameters == params and "git_revision" in rec.provenance
    assert rr.result_fields(path)["reduction_pct"] == 50.0
    (tmp_path / "other.json").write_text(json.dumps({"result": {"product": 2.0}}))
    assert rr.result_fields(tmp_path / "other.json") == {"product": 2.0}
    with pytest.raises(ValueError, match="not a record of type OptimisationRecord: data lacks the keys"):
        rr.read_optimisation_record(tmp_path / "other.json")
    with pytest.raises(ValueError, match="params lacks"):
        rr.optimisation_record({"motion": "axial"}, _optimum(), {})


def test_optimisation_record_keeps_the_precision_numbers_have_and_its_case(tmp_path):
    thesis = {"motion": "axial", "n_inserts": 20, "rpm": [150.0], "method": "best", "seed": 0, "min_gap_deg": 9.0,
              "cone_to_bit_ratio": 2.0, "damping_ratio": 0.01, "budget": "normal"}
    opt = _optimum(motion="axial", n_inserts=20, rpms=(150.0,), energy_j=0.00244112004641979,
                   even_energy_j=0.02125686651827751, reduction_pct=88.51608705205531, wall_time_s=3.7359245999978157,
                   restarts=24, restart_best_pct=88.51608705205531, restart_median_pct=86.6892519076713,
                   restart_worst_pct=84.38925851176894)
    path = rr.write_optimisation_record(tmp_path, thesis, opt, {60.0: 38.713762570367805, 150.0: -88.51608705205531},
                                        start=0.0)
    raw = json.loads(path.read_text())
    res = raw["result"]
    assert (res["energy_j"], res["even_energy_j"]) == (0.002441120, 0.02125687)            # 7 significant digits
    assert (res["reduction_pct"], res["restart_best_pct"], res["restart_median_pct"], res["restart_worst_pct"]) == \
        (88.5161, 88.5161, 86.6893, 84.3893)                                               # 1e-4 pp
    assert res["wall_time_s"] == 3.74 and res["angles_deg"] == [0.0, 100.0, 250.0]       # 0.01 s; angles as found
    assert raw["cross_speed_change_pct"] == {"60": 38.7138, "150": -88.5161}
    assert raw["thesis_case"] == {"table": "6-9", "label": "axial, 20 inserts, 150 rpm", "claimed_reduction_pct": 84.0}
    assert raw["run"]["duration_s"] == round(raw["run"]["duration_s"], 2) > 1e9            # timed from the epoch
    # a record with a case and a run (notebook 05a's) reads back, also as a sweep's result fields
    assert rr.read_optimisation_record(path).thesis_case["table"] == "6-9"
    assert rr.result_fields(path)["wall_time_s"] == 3.74


def test_a_run_saved_only_where_it_is_told(tmp_path):
    """Notebook 05a's last cell: no ``result_dir``, nothing written and said so; a folder, one record in it."""
    from bitlab.runs import single_run
    params = {"motion": "axial", "n_inserts": 3, "rpm": [60.0], "method": "de", "seed": 1, "min_gap_deg": 9.0,
              "cone_to_bit_ratio": 2.0, "damping_ratio": 0.01, "budget": "quick"}
    assert single_run.save_run("", params, _optimum(), {}) == "no result_dir given: nothing written (a sweep passes one)"
    assert not list(tmp_path.iterdir())
    said = single_run.save_run(str(tmp_path), params, _optimum(), {60.0: -50.0})
    [path] = tmp_path.glob("*.json")
    assert said == f"result written to {path.name} in result_dir"
    assert rr.read_optimisation_record(path).parameters == params


def test_composite_optimum_round_trips_as_a_record():
    obj = CompositeObjective(thesis_drillstring(), 6, [Term("axial", 60.0, 0.5), Term("lateral", 90.0, 0.5)])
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
