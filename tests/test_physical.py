"""bitlab's physical model (bitlab.vibration.physical) and its chapter-6 study (bitlab.thesis.physical_study)."""
import numpy as np
import pandas as pd
import pytest

import bitlab
from bitlab import units
from bitlab.data import bit_specification
from bitlab.thesis import physical_study as ps
from bitlab.thesis.search_evidence import append_row
from bitlab.vibration.contact import contact_duration_s
from bitlab.vibration.excitation import cone_period_s, even_row
from bitlab.vibration.physical import PHYSICAL_ELEMENTS, physical_model, row_mean_force
from bitlab.vibration.strikes import Excitation


def test_row_mean_force_is_the_rows_share_of_table_8_1():
    axial = units.lbf_to_n(bit_specification("total_wob_per_cone")) / 3
    assert row_mean_force("axial") == pytest.approx(axial, rel=1e-15)
    assert row_mean_force("axial") == pytest.approx(17700 * 4.4482216152605 / 3, rel=1e-12)
    assert row_mean_force("lateral") == pytest.approx(axial / np.tan(np.radians(56.0)), rel=1e-14)
    assert row_mean_force("torsional") == pytest.approx(15300 * 1.3558179483314004 / 9, rel=1e-12)
    with pytest.raises(ValueError, match="motion"):
        row_mean_force("sideways")


@pytest.mark.parametrize("rpm, n", [(60.0, 6), (150.0, 20)])
def test_mean_force_gives_each_strike_F_T_over_N(rpm, n):
    s = Excitation(mean_force_n=1234.0, pulse_s="arc").at_speed(rpm, n)
    T = cone_period_s(rpm)
    assert np.allclose(s.impulses, 1234.0 * T / n, rtol=1e-15)
    assert s.mean_force_n == pytest.approx(1234.0, rel=1e-14)
    assert s.durations_s == (pytest.approx(contact_duration_s(rpm), rel=1e-15),) * n


def test_energy_scales_with_the_mean_force_squared(thesis):
    a = bitlab.energy_rms(thesis, "axial", even_row(6), 90.0, excitation=Excitation(pulse_s=0.01, mean_force_n=1.0))
    b = bitlab.energy_rms(thesis, "axial", even_row(6), 90.0, excitation=Excitation(pulse_s=0.01, mean_force_n=3.0))
    assert b == pytest.approx(9.0 * a, rel=1e-12)
    # 1 N s a strike is the mean force N / T
    c = bitlab.energy_rms(thesis, "axial", even_row(6), 90.0, pulse_s=0.01)
    d = bitlab.energy_rms(thesis, "axial", even_row(6), 90.0,
                          excitation=Excitation(pulse_s=0.01, mean_force_n=6 / cone_period_s(90.0)))
    assert d == pytest.approx(c, rel=1e-12)


def test_physical_model_settings_and_refusals():
    m = physical_model()
    assert dict(m.elements) == PHYSICAL_ELEMENTS
    assert m.drillstring("lateral").n_elements == PHYSICAL_ELEMENTS["lateral"]
    assert m.drillstring("axial").rigid_bodies[-1].mass_kg == pytest.approx(77.0)
    e = m.excitation("torsional")
    assert e.part == "vibration" and e.pulse_s == "arc" and e.mean_force_n == pytest.approx(row_mean_force("torsional"))
    assert physical_model(bit_body=False).drillstring("axial").rigid_bodies == ()
    for kw, word in (({"elements": 100}, "elements"), ({"elements": 8}, "elements"), ({"pulse_s": -1.0}, "pulse_s"),
                     ({"part": "static"}, "part"), ({"pulse_shape": "square"}, "pulse_shape"),
                     ({"penetration_m": 1.0}, "penetration_m")):
        with pytest.raises(ValueError, match=word):
            physical_model(**kw)
    table = m.assumptions()
    assert list(table["choice"]) == ["mesh", "bit body", "contact duration", "pulse shape", "mean force of the row",
                                     "energy counted", "damping"]


@pytest.mark.parametrize("motion, rpm, chosen, coarser", [("lateral", 150.0, 128, 64), ("axial", 150.0, 256, 128)])
def test_the_mesh_is_the_coarsest_within_a_tenth_of_a_percent_of_512(motion, rpm, chosen, coarser):
    """The mesh choice re-derived where it binds: the chosen mesh is within 0.1 % of 512 elements, the next
    coarser is not (even row and four seeded random rows, 6 inserts)."""
    assert PHYSICAL_ELEMENTS[motion] == chosen
    rng = np.random.default_rng(5)
    rows = np.concatenate([even_row(6)[None], np.sort(rng.uniform(0, 360, (4, 6)), axis=1)])
    ref = physical_model(512).energy_model(motion).rms_batch(rows, rpm)
    err = {n: np.max(np.abs(physical_model(n).energy_model(motion).rms_batch(rows, rpm) / ref - 1))
           for n in (chosen, coarser)}
    assert err[chosen] < 1e-3 < err[coarser]


def test_payoff_verdicts_are_computed_from_the_map():
    rows = []
    for motion, reds in (("lateral", [40, 30, 20]), ("axial", [2, 8, 9]), ("torsional", [1, 2, 3]),
                         ("both", [9, 2, 9])):
        for d, r in zip([7.5, 15.0, 30.0], reds):
            for lvl, drop in ((0.0, 0.0), (5.0, 0.5)):
                rows.append({"motion": motion, "inserts": 6, "duration (ms)": d, "scatter (%)": lvl,
                             "reduction (%)": r - drop})
    v = ps.payoff_verdicts(pd.DataFrame(rows)).set_index("motion")["verdict"]
    assert v["lateral"] == "pays off across the band"
    assert v["axial"] == "only between 15.0 and 30.0 ms"
    assert v["torsional"] == "no"
    assert v["both"] == "only at 7.5 ms and at 30.0 ms"


def test_arc_duration_table_matches_the_chord_formula():
    t = ps.arc_duration_table()
    assert list(t["bit speed (rpm)"]) == [60.0, 75.0, 90.0, 110.0, 150.0]
    assert np.allclose(t["contact duration (ms)"], [1e3 * contact_duration_s(r) for r in t["bit speed (rpm)"]])
    assert t["contact duration (ms)"].iloc[0] == pytest.approx(27.4, abs=0.05)
    assert t["contact duration (ms)"].iloc[-1] == pytest.approx(11.0, abs=0.05)


def test_robust_optimisation_minimises_the_expected_energy(thesis):
    from bitlab.vibration.energy import energy_model
    from bitlab.vibration.robust import RobustEnergy, Scatter
    sc = Scatter(duration=0.05, impulse=0.05, samples=4, seed=3)
    r = bitlab.optimise_row(thesis, "axial", 4, 150.0, pulse_s=0.01, robust=sc, method="polish", budget="quick")
    exc = Excitation(pulse_s=0.01)
    robust = RobustEnergy(lambda e: energy_model(thesis, "axial", 0.01, excitation=e, tolerance=None), exc, sc, 4)
    assert r.energy_j == pytest.approx(float(robust.rms_batch(r.angles_deg[None], 150.0)[0]), rel=1e-12)
    assert r.even_energy_j == pytest.approx(float(robust.rms_batch(even_row(4)[None], 150.0)[0]), rel=1e-12)
    assert r.to_dict()["robust"] == {"duration": 0.05, "impulse": 0.05, "angle_deg": 0.0, "samples": 4, "seed": 3}
    with pytest.raises(TypeError, match="robust"):
        bitlab.optimise_row(thesis, "axial", 4, 150.0, robust={"duration": 0.05})


@pytest.mark.parametrize("kw, word", [({"part": "static"}, "part"), ({"pulse_s": "arcs"}, "pulse_s"),
                                      ({"pulse_s": (0.0, 0.01)}, "pulse_s"), ({"impulse": (1.0, -1.0)}, "impulse"),
                                      ({"impulse": ()}, "impulse"), ({"pulse_shape": "square"}, "pulse_shape"),
                                      ({"mean_force_n": 0.0}, "mean_force_n"), ({"penetration_m": 0.2}, "penetration_m")])
def test_bad_excitations_are_refused_by_name(kw, word):
    with pytest.raises(ValueError, match=word):
        Excitation(**kw)


def test_per_insert_values_must_match_the_row(thesis):
    with pytest.raises(ValueError, match="per-insert values but the row has 6"):
        bitlab.energy_rms(thesis, "axial", even_row(6), 90.0, pulse_s=(0.01,) * 5)
    with pytest.raises(ValueError, match="one per insert must agree"):
        Excitation(pulse_s=(0.01,) * 5, impulse=(1.0,) * 6).at_speed(90.0, 6)
    with pytest.raises(ValueError, match="longer than one cone revolution"):
        bitlab.energy_rms(thesis, "axial", even_row(6), 150.0, pulse_s=(0.01,) * 5 + (0.3,))


def _runs(values):
    """Run rows (the physical_runs columns that the agreement needs) for the first two chapter-6 cases."""
    keys = [("6-2", "lateral", 6, "60"), ("6-2", "lateral", 6, "90")]
    rows = []
    for key, reds in zip(keys, values):
        for seed, red in enumerate(reds):
            rows.append(dict(zip(ps.KEY, key)) | {"method": "best", "budget": "normal", "seed": seed,
                                                  "reduction_pct": red, "seconds": 1.0 + seed,
                                                  "angles_deg": f"0 {120 + seed} 240"})
    return pd.DataFrame(rows)


def test_seed_agreement_against_the_best_known_rows():
    runs = _runs([(10.0, 10.3, 4.0), (50.0, 49.8, 49.9)])
    extra = _runs([(11.0,), (49.0,)]).assign(seed=7)
    best = ps.physical_best_known(runs, extra)
    assert best["reduction_pct"].tolist() == [11.0, 50.0]
    assert best["seed"].tolist() == [7, 0]
    t = ps.physical_seed_agreement(runs, best)
    first, second = t.iloc[0], t.iloc[1]
    assert first["spread (pp)"] == pytest.approx(6.3) and first["worst shortfall (pp)"] == pytest.approx(7.0)
    assert not first["seeds agree within 0.5 pp"] and not first["same verdict for every seed"]   # 4 % < 5 % <= 10 %
    assert second["spread (pp)"] == pytest.approx(0.2) and second["worst shortfall (pp)"] == pytest.approx(0.2)
    assert second["seeds agree within 0.5 pp"] and second["same verdict for every seed"]
    text = ps.seed_agreement_markdown(t)
    assert "With 3 seeds a case, they agree within 0.5 pp in 1 of 2" in text and "same verdict (at least 5 % or not) in 1 of 2" in text
    assert "lateral 6 at 60 rpm (6.3 pp)" in text


def test_a_stored_map_point_re_evaluates_to_its_stored_reduction():
    dmap = ps.read_duration_map()
    point = dmap[(dmap["motion"] == "axial") & (dmap["inserts"] == 6) & (dmap["depth (mm)"] == 0.25)]
    live = ps.map_recheck(point, levels=(0.0,))
    assert len(live) == 1
    assert abs(live["difference (pp)"].iloc[0]) <= 2 * 100 * ps.MAP_TOLERANCE
    assert live["live (%)"].iloc[0] > ps.PAYOFF_PCT        # the stored optimum, not the even row


def test_nominal_map_points_agree_with_the_independent_fourier_series():
    # the deep-crater 20-insert lateral points, where the closed form's vibration part loses digits to cancellation
    dmap = ps.read_duration_map()
    deep = dmap[(dmap["motion"] == "lateral") & (dmap["inserts"] == 20) & (dmap["depth (mm)"] >= 2.0)]
    ref = ps.map_reference_check(deep)
    assert len(ref) == 2 and (ref["scatter (%)"] == 0.0).all()
    assert (ref["difference (pp)"].abs() <= 2 * 100 * ps.MAP_TOLERANCE).all()
    assert (ref["live (%)"].abs() < 0.01).all()            # even spacing is optimal there: the reduction is 0 %


def test_physical_runs_in_two_processes_are_the_serial_runs(tmp_path):
    """Two worker processes give the serial runs' rows (everything but the seconds), in the serial order, and
    the checkpoint holds the same rows; a worker count below 1 is refused before any work."""
    six = [c for c in ps.cases() if c.n_inserts == 6 and len(c.rpms) == 1][:2]
    serial = ps.physical_runs(six, seeds=(0,), budget="quick")
    parallel = ps.physical_runs(six, seeds=(0,), budget="quick", workers=2, checkpoint=tmp_path / "part.csv")
    pd.testing.assert_frame_equal(serial.drop(columns="seconds"), parallel.drop(columns="seconds"))
    kept = pd.read_csv(tmp_path / "part.csv", dtype={"table": str, "speeds": str})
    assert kept["angles_deg"].tolist() == parallel["angles_deg"].tolist()
    assert list(serial["speeds"]) == [c.pattern for c in six]
    assert (serial["reduction_pct"] > 5.0).all()         # both rows cut the energy, as the stored normal runs do
    with pytest.raises(ValueError, match=r"workers = 0 .*\[1, inf\]"):
        ps.physical_runs(six, workers=0)


def test_reference_runs_keep_the_runs_of_a_stopped_study(tmp_path, monkeypatch, capsys):
    """A run already in the checkpoint (same case, method and budget) is kept as it is, not run again; the
    others are run and appended to it, and the table is in the cases' order."""
    monkeypatch.setitem(ps.REFERENCE_SEARCH, 6, ("best", "quick"))   # a quick stand-in for the long search
    first, second = [c for c in ps.cases() if c.n_inserts == 6 and len(c.rpms) == 1][:2]
    checkpoint = tmp_path / "part.csv"
    done = ps.physical_run(first, 0, "quick") | {"evaluations": 7}  # marked, so a re-run would show
    append_row(checkpoint, done)
    table = ps.reference_runs(case_list=[first, second], checkpoint=checkpoint)
    assert "1 of 2 runs kept" in capsys.readouterr().out
    assert table["speeds"].tolist() == [first.pattern, second.pattern]
    assert table["evaluations"].iloc[0] == 7 and table["evaluations"].iloc[1] > 1000
    assert (table["method"] == "best").all() and (table["budget"] == "quick").all()
    assert len(pd.read_csv(checkpoint)) == 2
