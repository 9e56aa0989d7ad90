"""Chapter 10: the test-plan calculator, the record checks and the spectra."""
import numpy as np
import pytest

from bitlab.rig import plan as rig

from bitlab.rig import records as rs
from bitlab.rig.spectra import order_spectrum, welch_psd
from bitlab.vibration.excitation import even_row


def test_success_run_formula_and_its_inverse():
    t = rig.success_run_hours(200.0, 4, 0.9, 1.5)
    # closed form: one unit, beta = 1: t = L ln(1 - C) / ln(0.9)
    assert rig.success_run_hours(200.0, 1, 0.9, 1.0) == pytest.approx(200.0 * np.log(0.1) / np.log(0.9))
    assert rig.demonstrated_confidence(t, 200.0, 4, 1.5) == pytest.approx(0.9, rel=1e-12)
    # more units, less time each: n^(-1/beta)
    assert rig.success_run_hours(200.0, 8, 0.9, 1.5) / t == pytest.approx(0.5 ** (1 / 1.5))


def test_test_plan_reproduces_field_conditions_and_acceleration():
    p = rig.test_plan(4, 0.9, wob_per_cone_lbf=17700.0, bit_rpm=110.0, seal_pressure_psi=500.0)
    # the press adds the torque forces' share: the field weight per cone times the front bearing's
    # field-to-press load ratio (tests/test_corrections.py checks it against eqs. 9-8, 9-10)
    k = rig.press_equivalence().matching_factors["front"]
    assert p.press_force_lbf == pytest.approx(17700.0 * k, rel=1e-12) and 1.45 < k < 1.46
    assert p.cone_rpm == pytest.approx(220.0)
    assert p.drum_pressure_psi == pytest.approx(500.0)
    fast = rig.test_plan(4, 0.9, load_factor=1.5)
    assert p.hours_per_cone / fast.hours_per_cone == pytest.approx(1.5 ** (10 / 3))
    with pytest.raises(ValueError, match="wob_per_cone_lbf"):
        rig.test_plan(wob_per_cone_lbf=30000.0)
    with pytest.raises(ValueError, match="confidence"):
        rig.test_plan(confidence=1.0)


def _record(tmp_path, **kw):
    t, x = rs.virtual_record(even_row(6), 220.0, duration_s=1.0, fs=2000.0, **kw)
    return rs.write_record(tmp_path / "r.csv", t, x, "acceleration", "m/s^2",
                           {"source": "SYNTHETIC test", "cone_rpm": 220.0})


def test_record_round_trip_and_checks(tmp_path):
    p = _record(tmp_path, noise_rms=0.1, seed=3)
    r = rs.read_record(p)
    assert r.synthetic and r.unit == "m/s^2" and r.fs == pytest.approx(2000.0)
    lines = p.read_text().splitlines()
    head = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    cases = {"units": [l for l in head if "units" not in l] + body,
             "non-numeric": head + body[:5] + ["0.002,abc"] + body[6:],
             "does not increase": head + body[:5] + [body[6], body[5]] + body[7:],
             "not uniform": head + body[:20] + body[21:],
             "two columns": head + ["time,a,b", "0,1,2"] * 20}
    for match, text in cases.items():
        q = tmp_path / "bad.csv"
        q.write_text("\n".join(text) + "\n")
        with pytest.raises(ValueError, match=match):
            rs.read_record(q)
    with pytest.raises(ValueError, match="does not exist"):
        rs.read_record(tmp_path / "missing.csv")


def test_virtual_record_is_seeded_and_matches_the_sdof_response():
    a1 = rs.virtual_record(even_row(6), 220.0, duration_s=0.5, fs=2000.0, noise_rms=1.0, seed=5)[1]
    a2 = rs.virtual_record(even_row(6), 220.0, duration_s=0.5, fs=2000.0, noise_rms=1.0, seed=5)[1]
    assert np.array_equal(a1, a2)
    # one insert, one mode: m a = -c v - k x with x, v of eq. 3-10 (an SDOF oscillator between impulses)
    from bitlab.fe.drillstring import Drillstring, RigidBody, Segment
    s = Drillstring((Segment(1.0, 0.1, 0.05, 1),), rigid_bodies=(RigidBody(1.0, mass_kg=200.0),))
    t, acc = rs.virtual_record([0.0], 6.0, duration_s=0.2, fs=20000.0, drillstring=s, damping=0.05, settle_s=0.0)
    m = s.modal("axial")
    k, mass = m.K[0, 0], m.M[0, 0]
    from bitlab.vibration.response import sdof_impulse_response, sdof_impulse_velocity
    period = 60.0 / 6.0
    x = sdof_impulse_response(t, mass, k, 0.05) + sdof_impulse_response(t - period, mass, k, 0.05)
    v = sdof_impulse_velocity(t, mass, k, 0.05)
    c = 2 * 0.05 * np.sqrt(k * mass)
    a_ode = -(c * v + k * x) / mass
    assert np.allclose(acc[1:], a_ode[1:], rtol=1e-9, atol=1e-9 * np.abs(a_ode).max())


def test_order_spectrum_peaks_at_the_insert_order(tmp_path):
    r = rs.read_record(_record(tmp_path))
    o, a = order_spectrum(r, max_order=40)
    peak = o[np.argmax(a[1:]) + 1]
    assert peak % 6 == pytest.approx(0.0, abs=1e-9)      # an even 6-insert row excites multiples of order 6
    f, p = welch_psd(r, 0.5)
    assert np.trapezoid(p, f) == pytest.approx(np.var(r.x), rel=0.1)   # Parseval, within Welch's window loss


def test_each_broken_copy_is_refused_with_its_row(tmp_path):
    """The notebook-10 demonstration: six broken copies, six refusals naming the row or field."""
    p = _record(tmp_path, noise_rms=0.1, seed=3)
    out = rs.refusals(p, tmp_path)
    assert list(out) == ["no units", "a NaN", "time going back", "a dropped sample", "an infinite sample",
                         "an absurd sample"]
    assert "data row 50: acceleration = inf is not finite" in out["an infinite sample"]
    assert "data row 50: acceleration = 1e+308 is above any accelerometer's range" in out["an absurd sample"]
    assert out["no units"].startswith("broken.csv: metadata 'units' must give time and acceleration")
    assert "data row 50 has a missing or non-numeric value (['0.0099', 'nan'])" in out["a NaN"]
    # data rows 10 and 11 (t = 0.005 s, 0.0055 s at fs = 2000 Hz) swapped
    assert "time does not increase at data row 11 (0.0055 s -> 0.005 s)" in out["time going back"]
    assert "sampling is not uniform (step at data row 100 is 0.001 s" in out["a dropped sample"]
    assert "accepted (unexpected)" not in out.values()
    with pytest.raises(ValueError, match="at least 102"):
        short = tmp_path / "short.csv"
        short.write_text("\n".join(p.read_text().splitlines()[:60]) + "\n")
        rs.broken_copies(short)
