"""Bad input is refused early, with the argument's name as the caller wrote it and the allowed range (issue 14).

Each case: a call, the exception type, and patterns the message must contain (the argument's name and the
allowed range or what is allowed). Cases that must be refused before any long work run with the energy model
booby-trapped: any objective evaluation (the GA's included) fails the test.
"""
from __future__ import annotations

import re

import numpy as np
import pytest

import bitlab
from bitlab.bearings import rating as br
from bitlab.bearings import contact as bc
from bitlab.checks import SEED_MAX
from bitlab.data import read_csv
from bitlab.fe.drillstring import Drillstring, Material, Segment
from bitlab.rig import records as rs
from bitlab.units import inch_to_m
from bitlab.vibration.steady import SteadyEnergy
from bitlab.vibration.excitation import MAX_RPM, even_row, validate_row

S = bitlab.thesis_drillstring()
ROW = [0.0, 120.0, 240.0]
BEARING = dict(mean_diameter_m=inch_to_m(3.0), cone_angle_deg=23.0, cup_angle_deg=25.0,
               roller_length_m=inch_to_m(0.6), roller_min_diameter_m=inch_to_m(0.6), rollers=14)


def _bearing(**kw):
    return br.TaperedRollerBearing(**{**BEARING, **kw})


# (id, call, exception, patterns in the message)
CASES = [
    ("duplicate angle", lambda: bitlab.energy_rms(S, "lateral", [0, 120, 120, 240], 90.0), ValueError,
     ["angles_deg", "120 degrees appears more than once", "allowed: distinct angles"]),
    ("all at one angle", lambda: bitlab.energy_rms(S, "lateral", [0, 0, 0], 90.0), ValueError,
     ["angles_deg", "appears more than once", "allowed: distinct angles"]),
    ("duplicate in a batch", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW, [0, 90, 90]], 90.0), ValueError,
     ["patterns_deg row 1", "90 degrees appears more than once"]),
    ("batch min_gap_deg NaN", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW], 90.0, min_gap_deg=float("nan")),
     ValueError, ["min_gap_deg = nan", r"\[0, 120\]"]),
    ("batch min_gap_deg -1", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW], 90.0, min_gap_deg=-1), ValueError,
     ["min_gap_deg = -1", r"\[0, 120\]"]),
    ("batch min_gap_deg 400", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW], 90.0, min_gap_deg=400), ValueError,
     ["min_gap_deg = 400", r"\[0, 120\]"]),
    ("batch min_gap_deg '9'", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW], 90.0, min_gap_deg="9"), TypeError,
     ["min_gap_deg = '9'", "not a real number", r"\[0, 120\]"]),
    ("optimise min_gap_deg NaN", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, min_gap_deg=float("nan")),
     ValueError, ["min_gap_deg = nan", r"\[0, 90\]"]),
    ("optimise min_gap_deg -1", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, min_gap_deg=-1), ValueError,
     ["min_gap_deg = -1", r"\[0, 90\]"]),
    ("optimise min_gap_deg 400", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, min_gap_deg=400), ValueError,
     ["min_gap_deg = 400", r"\[0, 90\]"]),
    ("optimise min_gap_deg '9'", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, min_gap_deg="9"), TypeError,
     ["min_gap_deg = '9'", r"\[0, 90\]"]),
    ("rpm 1e300", lambda: bitlab.energy_rms(S, "lateral", ROW, 1e300), ValueError,
     ["rpm = 1e\\+300", r"\(0, 1000\]"]),
    ("rpm 1e300 in a batch", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW], 1e300), ValueError,
     ["rpm = 1e\\+300", r"\(0, 1000\]"]),
    ("rpm 1e300 to optimise", lambda: bitlab.optimise_row(S, "lateral", 4, [60.0, 1e300]), ValueError,
     ["rpm = ", "1e\\+300", r"\(0, 1000\]"]),
    ("rpm a string", lambda: bitlab.energy_rms(S, "lateral", ROW, "90"), TypeError, ["rpm = '90'", r"\(0, 1000\]"]),
    ("cone_to_bit_ratio 1e300", lambda: bitlab.energy_rms(S, "lateral", ROW, 90.0, cone_to_bit_ratio=1e300),
     ValueError, ["cone_to_bit_ratio = 1e\\+300", r"\(0, 10\]"]),
    ("row as a string", lambda: bitlab.energy_rms(S, "lateral", "0,120", 90.0), TypeError,
     ["angles_deg = '0,120' is a string", "allowed: a sequence of angles"]),
    ("row of strings", lambda: bitlab.energy_rms(S, "lateral", ["0", "120"], 90.0), TypeError,
     ["angles_deg", "not numbers", r"\[0, 360\)"]),
    ("ragged batch", lambda: bitlab.energy_rms_batch(S, "lateral", [ROW, [0.0, 180.0]], 90.0), ValueError,
     ["patterns_deg is ragged", r"\[3, 2\]", "same number N of inserts"]),
    ("string as one Segment", lambda: bitlab.energy_rms(S.segments[0], "lateral", ROW, 90.0), TypeError,
     ["string = Segment", "one bitlab.Segment", "allowed: a Drillstring"]),
    ("string None", lambda: bitlab.energy_rms(None, "lateral", ROW, 90.0), TypeError,
     ["string = None", "allowed: a Drillstring"]),
    ("optimise on a Segment", lambda: bitlab.optimise_row(S.segments[0], "lateral", 4, 90.0), TypeError,
     ["string = Segment", "allowed: a Drillstring"]),
    ("Drillstring of one Segment", lambda: Drillstring(S.segments[0]), TypeError,
     ["segments = Segment", "allowed: a sequence of Segments"]),
    ("assumptions 'ISO'", lambda: _bearing(assumptions="ISO"), TypeError,
     ["assumptions = 'ISO'", "allowed: .*RatingAssumptions"]),
    ("seed 2**40", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, seed=2**40), ValueError,
     ["seed = 1099511627776", rf"\[0, {SEED_MAX}\]"]),
    ("seed -1", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, seed=-1), ValueError,
     ["seed = -1", rf"\[0, {SEED_MAX}\]"]),
    ("seed 2.0", lambda: bitlab.optimise_row(S, "lateral", 4, 90.0, seed=2.0), TypeError,
     ["seed = 2.0", "not an integer", rf"\[0, {SEED_MAX}\]"]),
    # plausibility: the likely unit slip is named
    ("bearing diameter in mm", lambda: _bearing(mean_diameter_m=76.2), ValueError,
     ["mean_diameter_m = 76.2 m", r"plausible range \[0.0005, 0.66\] m", "76.2 millimetres = 0.0762 m"]),
    ("roller length in mm", lambda: _bearing(roller_length_m=15.24), ValueError,
     ["roller_length_m = 15.24 m", "15.24 millimetres = 0.01524 m or 15.24 inches = 0.3871 m"]),
    ("bearing angle in radians", lambda: _bearing(cone_angle_deg=np.deg2rad(23.0), cup_angle_deg=25.0), ValueError,
     ["cone_angle_deg = 0.401", r"\[2, 60\] degrees", "radians = 23 degrees"]),
    ("E in GPa", lambda: Material(youngs_modulus_pa=207.0), ValueError,
     ["youngs_modulus_pa = 207.0 Pa", r"\[1e\+09, 1e\+12\] Pa", "207 GPa = 2.07e\\+11 Pa"]),
    ("E in psi", lambda: Material(youngs_modulus_pa=30e6), ValueError, ["youngs_modulus_pa", "psi = 2.068e\\+11 Pa"]),
    ("density in g/cm^3", lambda: Material(density_kgm3=7.833), ValueError,
     ["density_kgm3 = 7.833", "g/cm\\^3 = 7833 kg/m\\^3"]),
    ("collar diameter in mm", lambda: Segment(38.4, 203.0, 0.071), ValueError,
     ["outer_diameter_m = 203.0 m", r"\[0.01, 1\] m", "203 millimetres = 0.203 m"]),
    ("contact modulus in GPa", lambda: bc.hertz_line_contact(1e3, 0.01, 0.005, e1_pa=207.0), ValueError,
     ["e1_pa = 207.0 Pa", "GPa"]),
]


@pytest.fixture
def no_energy_evaluation(monkeypatch):
    """Any evaluation of the energy objective fails: refusals must come before the work."""
    def boom(*args, **kwargs):
        raise AssertionError("the energy was evaluated before the input was refused")
    monkeypatch.setattr(SteadyEnergy, "rms_batch", boom)
    monkeypatch.setattr(SteadyEnergy, "rms_and_gradient", boom)


@pytest.mark.parametrize("call, exc, patterns", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_refused_with_name_and_range(call, exc, patterns, no_energy_evaluation):
    with pytest.raises(exc) as info:
        call()
    msg = str(info.value)
    for p in patterns:
        assert re.search(p, msg), f"{p!r} not in {msg!r}"


def test_type_errors_are_also_value_errors():
    """Callers that catch every refused input with ``except ValueError`` keep working."""
    with pytest.raises(ValueError):
        bitlab.energy_rms(None, "lateral", ROW, 90.0)


def test_zero_d_arrays_count_as_scalars():
    e = bitlab.energy_rms(S, "lateral", ROW, 90.0)
    assert bitlab.energy_rms(S, "lateral", ROW, np.array(90.0)) == e
    assert bitlab.energy_rms(S, "lateral", ROW, np.float32(90.0)) == pytest.approx(e, rel=1e-12)
    assert bitlab.energy_rms_batch(S, "lateral", [ROW], 90.0, min_gap_deg=np.array(9.0))[0] == e


def test_rpm_bound_is_inclusive_and_finite():
    assert np.isfinite(bitlab.energy_rms(S, "lateral", ROW, MAX_RPM))
    with pytest.raises(ValueError, match=r"rpm = 1000.1 is outside the allowed range \(0, 1000\]"):
        bitlab.energy_rms(S, "lateral", ROW, 1000.1)


def test_optimise_row_with_zero_gap_works():
    """min_gap_deg = 0, which the docs allow, returns a row (no late "-1e-07 is outside the range" error)."""
    opt = bitlab.optimise_row(S, "lateral", 3, 90.0, method="de", budget="quick", min_gap_deg=0)
    assert opt.min_gap_deg == 0.0
    assert np.array_equal(validate_row(opt.angles_deg, 0.0), opt.angles_deg)
    even = bitlab.energy_rms(S, "lateral", even_row(3), 90.0)
    assert opt.even_energy_j == pytest.approx(even, rel=1e-12)
    assert opt.energy_j <= even
    assert bitlab.energy_rms(S, "lateral", opt.angles_deg, 90.0) == pytest.approx(opt.energy_j, rel=1e-9)


# ---------------------------------------------------------------------- CSV readers
def test_thesis_csv_reader_takes_bom_and_spaces(tmp_path):
    clean = tmp_path / "clean.csv"
    clean.write_text("mode,new_model_hz,note\n1,2.5,a\n2,7.25,b\n", encoding="utf-8")
    messy = tmp_path / "messy.csv"
    messy.write_text("\ufeff mode , new_model_hz , note \n1, 2.5, a \n2 ,7.25,b\n", encoding="utf-8")
    a, b = read_csv(clean), read_csv(messy)
    assert list(b.columns) == ["mode", "new_model_hz", "note"]
    assert b["new_model_hz"].tolist() == [2.5, 7.25] and b["note"].tolist() == ["a", "b"]
    assert a.equals(b)
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"\xff\xfe\x00a,b\n")
    with pytest.raises(ValueError, match="bad.bin: cannot be read as a UTF-8 CSV"):
        read_csv(bad)


def _write(tmp_path, text, name="r.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _body(t, x, fmt="{!r},{!r}"):
    return "".join(fmt.format(float(a), float(b)) + "\n" for a, b in zip(t, x))


@pytest.mark.parametrize("fs", [3000.0, 4096.0, 44100.0])
def test_records_round_trip_at_any_rate(tmp_path, fs):
    t = np.arange(int(fs)) / fs
    x = np.sin(2 * np.pi * 37.0 * t)
    r = rs.read_record(rs.write_record(tmp_path / "r.csv", t, x, "acceleration", "m/s^2", {"source": "test"}))
    assert np.array_equal(r.t, t)
    assert r.fs == pytest.approx(fs, rel=1e-12)
    # the signal is written at its stated precision: 7 significant digits of the peak (rs.RECORD_SIGNAL_DIGITS)
    assert np.abs(r.x - x).max() <= 0.5 * rs.signal_resolution(x) * (1 + 1e-9)


def test_logger_six_decimal_stamps_bom_spaces_and_g(tmp_path):
    fs = 44100.0
    t = np.arange(4410) / fs
    g = 0.5 * np.sin(2 * np.pi * 50.0 * t)
    text = "\ufeff# units: time = s, acceleration = g\n time , acceleration \n" + _body(t, g, "{:.6f}, {:.6f}")
    r = rs.read_record(_write(tmp_path, text))
    assert r.unit == "m/s^2" and r.meta["unit_as_recorded"] == "g"
    assert np.allclose(r.x, np.round(g, 6) * 9.80665, rtol=0, atol=1e-12)
    assert r.fs == pytest.approx(fs, rel=1e-4)
    # a dropped sample is still caught at this resolution
    keep = np.r_[0:2000, 2001:4410]
    with pytest.raises(ValueError, match="sampling is not uniform"):
        rs.read_record(_write(tmp_path, "# units: time=s, acceleration=g\ntime,acceleration\n"
                              + _body(t[keep], g[keep], "{:.6f},{:.6f}"), "drop.csv"))


@pytest.mark.parametrize("sample, patterns", [
    ("inf", ["data row 21", "acceleration = inf", r"\|acceleration\| <= 1e\+07 m/s\^2"]),
    ("-inf", ["acceleration = -inf"]),
    ("1e308", ["acceleration = 1e\\+308", "accelerometer", r"<= 1e\+07 m/s\^2"]),
])
def test_records_refuse_infinite_and_absurd_samples(tmp_path, sample, patterns):
    t = np.arange(100) / 3000.0
    lines = [f"{float(a)!r},{sample if i == 20 else 0.0}" for i, a in enumerate(t)]
    p = _write(tmp_path, "# units: time=s, acceleration=m/s^2\ntime,acceleration\n" + "\n".join(lines) + "\n")
    with pytest.raises(ValueError) as info:
        rs.read_record(p)
    for pat in patterns:
        assert re.search(pat, str(info.value)), str(info.value)


def test_records_units_entry_with_two_equals_signs_is_refused(tmp_path):
    t = np.arange(100) / 3000.0
    p = _write(tmp_path, "# units: time=s, acceleration=g=9.81\ntime,acceleration\n" + _body(t, 0 * t))
    with pytest.raises(ValueError, match="units entry 'acceleration=g=9.81' must be 'column=unit' with one '='"):
        rs.read_record(p)


def test_write_record_refuses_non_finite(tmp_path):
    t = np.arange(20) / 100.0
    with pytest.raises(ValueError, match=r"x\[3\] = nan is not finite"):
        rs.write_record(tmp_path / "w.csv", t, np.where(np.arange(20) == 3, np.nan, 0.0), "a", "m/s^2", {})
