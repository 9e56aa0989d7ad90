"""Bad input, round 2: unit slips, inconsistent materials, buckling, rig records, bearings, drillstring
construction and the damping range. Each refusal names the argument and the allowed range; each warning names
the likely slip; where a value is now computed, it is checked against an independent reference.
"""
from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest

import bitlab as b
from bitlab.bearings import contact, formulas
from bitlab.fe.drillstring import MAX_ELEMENTS
from bitlab.rig import records as rs
from bitlab.rig.spectra import order_spectrum
from bitlab.vibration.damping import DAMPING_RATIO_RANGE, RayleighDamping
from bitlab.vibration.steady import SteadyEnergy
from bitlab.vibration.time_domain import steady_rms_state_space

S = b.thesis_drillstring()
COLLAR = dict(outer_diameter_m=0.203, inner_diameter_m=0.071, n_elements=16)


def _raises(call, exc, *patterns):
    with pytest.raises(exc) as info:
        call()
    msg = str(info.value)
    for p in patterns:
        assert re.search(p, msg), f"{p!r} not in {msg!r}"
    return msg


@pytest.fixture
def no_energy_evaluation(monkeypatch):
    """Any evaluation of the energy objective fails: refusals must come before the work."""
    def boom(*args, **kwargs):
        raise AssertionError("the energy was evaluated before the input was refused")
    monkeypatch.setattr(SteadyEnergy, "rms_batch", boom)
    monkeypatch.setattr(SteadyEnergy, "rms_and_gradient", boom)


@pytest.fixture
def no_eigen_solve(monkeypatch):
    """Any modal eigen-solve fails: refusals must come before it."""
    from bitlab.fe.modal import ModalModel

    def boom(*args, **kwargs):
        raise AssertionError("the modal eigen-solve ran before the input was refused")
    monkeypatch.setattr(ModalModel, "from_assembled", boom)


# ---------------------------------------------------------------------- 1. units
def test_row_in_radians_warns():
    row = np.radians(b.even_row(20))
    with pytest.warns(UserWarning, match=r"angles_deg.*look like radians.*numpy.degrees"):
        b.energy_rms(S, "lateral", row, 150.0)
    with pytest.warns(UserWarning, match=r"patterns_deg.*look like radians"):
        b.energy_rms_batch(S, "lateral", [row, row[::-1]], 150.0)


def test_rows_in_degrees_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        b.energy_rms(S, "lateral", b.even_row(20), 150.0)
        b.energy_rms(S, "lateral", [0.0], 150.0)                 # one insert: no judgement possible
        b.energy_rms(S, "lateral", [0.0, 3.0, 200.0], 150.0)       # clustered but spanning the cone


def test_segment_length_in_millimetres_is_refused():
    _raises(lambda: b.Segment(38400.0, .203, .071, 16), ValueError,
            "length_m = 38400.0 m", r"plausible range \[0.001, 20000\] m", "38400 millimetres = 38.4 m")


@pytest.mark.parametrize("force", [1e12, -1e12])
def test_axial_force_far_beyond_yield_is_refused(force, no_eigen_solve):
    _raises(lambda: b.Segment(38.4, axial_force_n=force, **COLLAR), ValueError,
            rf"axial_force_n = {force!r} N", r"plausible range \[-5.68\de\+07, 5.68\de\+07\] N", "yield")


def test_axial_force_at_a_plausible_stress_is_accepted():
    seg = b.Segment(38.4, axial_force_n=4e7, **COLLAR)      # 1.4 GPa: high, but a force a tube can carry
    assert seg.axial_force_n == 4e7


def test_mud_density_slips():
    seg = b.Segment(38.4, **COLLAR)
    _raises(lambda: b.Drillstring((seg,), mud_density_kgm3=1e9), ValueError,
            "mud_density_kgm3 = 1000000000.0 kg/m\\^3", r"plausible range \[0, 3500\] kg/m\^3")
    with pytest.warns(UserWarning, match=r"mud_density_kgm3 = 1.2 kg/m\^3.*1.2 specific gravity or g/cm\^3 = 1200"):
        b.Drillstring((seg,), mud_density_kgm3=1.2)
    with pytest.warns(UserWarning, match=r"10 ppg \(lb/gal\) = 1198 kg/m\^3"):
        b.Drillstring((seg,), mud_density_kgm3=10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        b.Drillstring((seg,), mud_density_kgm3=1200.0)
        b.Drillstring((seg,), mud_density_kgm3=0.0)


# ---------------------------------------------------------------------- 2. material
def test_inconsistent_moduli_are_refused():
    _raises(lambda: b.Material(youngs_modulus_pa=207e9, shear_modulus_pa=0.5e9), ValueError,
            "youngs_modulus_pa = 2.07e\\+11 Pa", "shear_modulus_pa = 5e\\+08 Pa", "Poisson's ratio", "= 206",
            r"\(-1, 0.5\]", "shear_modulus_pa >= youngs_modulus_pa / 3 = 6.9e\\+10 Pa")


def test_consistent_moduli_are_accepted():
    assert b.Material(youngs_modulus_pa=207e9, shear_modulus_pa=69e9).shear_modulus_pa == 69e9   # nu = 0.5
    assert b.STEEL.youngs_modulus_pa / (2 * b.STEEL.shear_modulus_pa) - 1 == pytest.approx(0.305, abs=1e-3)


# ---------------------------------------------------------------------- 3. buckling
@pytest.mark.parametrize("motion", ["lateral", "axial", "torsional"])
def test_compression_past_buckling_refused_for_every_motion_before_the_eigen_solve(motion, no_eigen_solve):
    s = b.Drillstring((b.Segment(38.4, axial_force_n=-1e7, **COLLAR),), (16.8, 31.2))
    _raises(lambda: s.natural_frequencies(motion), ValueError,
            "axial_force_n = -10000000.0 N of segment 0", "lateral buckling",
            r"allowed: axial_force_n > -\d+(\.\d+)? N")


def test_buckling_limit_is_the_load_where_the_lowest_frequency_vanishes():
    s = b.Drillstring((b.Segment(38.4, axial_force_n=-1e7, **COLLAR),), (16.8, 31.2))
    msg = _raises(lambda: s.modal("axial"), ValueError, "allowed")
    limit = float(re.search(r"axial_force_n > (-[\d.e+]+) N", msg).group(1))
    below = b.Drillstring((b.Segment(38.4, axial_force_n=0.999 * limit, **COLLAR),), (16.8, 31.2))
    assert below.natural_frequencies("lateral")[0] > 0           # just inside: a model
    above = b.Drillstring((b.Segment(38.4, axial_force_n=1.001 * limit, **COLLAR),), (16.8, 31.2))
    with pytest.raises(ValueError, match="lateral buckling"):
        above.natural_frequencies("torsional")
    # the thesis's weight on bit (1e4 N) is far inside
    assert S.natural_frequencies("axial")[0] == pytest.approx(33.48, abs=0.01)


def test_energy_call_refuses_buckled_string_before_work(no_energy_evaluation):
    s = b.Drillstring((b.Segment(38.4, axial_force_n=-1e7, **COLLAR),), (16.8, 31.2))
    _raises(lambda: b.energy_rms(s, "axial", b.even_row(4), 90.0), ValueError, "axial_force_n", "buckling")


# ---------------------------------------------------------------------- 4. rig records
def _write(tmp_path, text, name="r.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _body(n=100, fs=3000.0):
    return "".join(f"{k / fs!r},{0.1 * math.sin(k)!r}\n" for k in range(n))


def test_conflicting_units_entries_are_refused(tmp_path):
    p = _write(tmp_path, "# units: time=s, acceleration=m/s^2, acceleration=g\ntime,acceleration\n" + _body())
    _raises(lambda: rs.read_record(p), ValueError, "r.csv", "'acceleration' twice", "'m/s\\^2'", "'g'",
            "one unit per column")


def test_unit_G_is_read_as_g(tmp_path):
    lower = rs.read_record(_write(tmp_path, "# units: time=s, acceleration=g\ntime,acceleration\n" + _body(), "a.csv"))
    upper = rs.read_record(_write(tmp_path, "# units: time=s, acceleration=G\ntime,acceleration\n" + _body(), "b.csv"))
    assert upper.unit == "m/s^2" and upper.meta["unit_as_recorded"] == "G"
    assert np.array_equal(upper.x, lower.x)
    assert upper.x[1] == pytest.approx(0.1 * math.sin(1) * 9.80665, rel=1e-12)


def test_unknown_acceleration_unit_is_refused_with_the_allowed_units(tmp_path):
    p = _write(tmp_path, "# units: time=s, acceleration=gee\ntime,acceleration\n" + _body())
    _raises(lambda: rs.read_record(p), ValueError, "acceleration='gee'", "allowed: .*'g'.*'m/s\\^2'")


def test_absurd_sample_in_G_is_still_caught(tmp_path):
    body = _body().splitlines()
    body[20] = body[20].split(",")[0] + ",1e7"
    p = _write(tmp_path, "# units: time=s, acceleration=G\ntime,acceleration\n" + "\n".join(body) + "\n")
    _raises(lambda: rs.read_record(p), ValueError, "acceleration = 10000000.0", "accelerometer",
            r"<= 1.01972e\+06 G")


@pytest.mark.parametrize("meta, patterns", [
    ({"note": "two\nlines"}, [r"meta\['note'\]", "line break", "allowed: a one-line value"]),
    ({"units": "time=s, acceleration=g"}, ["meta key 'units'", "allowed: any key but 'units'"]),
    ({"a:b": 1}, ["meta key 'a:b'", "allowed: a non-empty string without ':'"]),
    ({"cone_rpm": "fast"}, [r"meta\['cone_rpm'\] = 'fast'", "allowed: a finite number > 0"]),
])
def test_write_record_refuses_metadata_read_record_would_refuse(tmp_path, meta, patterns):
    t = np.arange(32) / 100.0
    _raises(lambda: rs.write_record(tmp_path / "w.csv", t, 0 * t, "acceleration", "m/s^2", meta), ValueError, *patterns)
    assert not (tmp_path / "w.csv").exists()


def test_written_metadata_reads_back(tmp_path):
    t = np.arange(32) / 100.0
    meta = {"source": "SYNTHETIC test", "cone_rpm": 220.0, "note": "a: b, c = d"}
    r = rs.read_record(rs.write_record(tmp_path / "w.csv", t, 0 * t, "acceleration", "m/s^2", meta))
    assert {k: r.meta[k] for k in meta} == {k: str(v) for k, v in meta.items()}


def test_record_without_final_newline_warns_truncated(tmp_path):
    p = _write(tmp_path, "# units: time=s, acceleration=m/s^2\ntime,acceleration\n" + _body().rstrip("\n")[:-3])
    with pytest.warns(UserWarning, match="r.csv: the last line .* no final newline: the file may be truncated"):
        rs.read_record(p)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rs.read_record(_write(tmp_path, "# units: time=s, acceleration=m/s^2\ntime,acceleration\n" + _body(), "ok.csv"))


def test_read_record_of_a_directory_none_or_bytes(tmp_path):
    _raises(lambda: rs.read_record(tmp_path), ValueError, "path = .* is a directory", "allowed: a record file")
    _raises(lambda: rs.read_record(None), TypeError, "path = None is not a path", "allowed: a str or os.PathLike")
    _raises(lambda: rs.read_record(b"time,acceleration\n"), TypeError, "path = b'time,acceleration", "is bytes",
            "allowed: a str or os.PathLike")


def test_non_numeric_cone_rpm_is_refused_at_read(tmp_path):
    p = _write(tmp_path, "# units: time=s, acceleration=m/s^2\n# cone_rpm: fast\ntime,acceleration\n" + _body())
    _raises(lambda: rs.read_record(p), ValueError, "r.csv: metadata cone_rpm = 'fast'", "allowed: a finite number > 0")


def test_order_spectrum_names_a_missing_cone_rpm(tmp_path):
    r = rs.read_record(_write(tmp_path, "# units: time=s, acceleration=m/s^2\ntime,acceleration\n" + _body()))
    _raises(lambda: order_spectrum(r), ValueError, "cone_rpm = None", "allowed: a speed in rev/min > 0")


def test_virtual_record_too_short_is_refused():
    _raises(lambda: rs.virtual_record(b.even_row(4), 220.0, duration_s=1e-6), ValueError,
            "duration_s = 1e-06 s gives 0 samples", r"allowed: duration_s >= MIN_SAMPLES / fs = 16 / 5000 = 0.0032 s")
    t, x = rs.virtual_record(b.even_row(4), 220.0, duration_s=16 / 5000.0)
    assert t.size == 16 and np.all(np.isfinite(x))


# ---------------------------------------------------------------------- 5. bearings
@pytest.mark.parametrize("kw, name", [(dict(nu1=2.0), "nu1 = 2.0"), (dict(nu1=1.0, nu2=1.0), "nu1 = 1.0"),
                                      (dict(nu2=-1.0), "nu2 = -1.0"), (dict(nu1=float("nan")), "nu1 = nan")])
def test_hertz_refuses_impossible_poisson_ratios(kw, name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # no RuntimeWarning on the way
        _raises(lambda: contact.hertz_line_contact(1e3, 0.01, 0.005, **kw), ValueError, name, r"\(-1, 0.5\]")


def test_hertz_at_poisson_half_matches_the_formula():
    c = contact.hertz_line_contact(1e3, 0.01, 0.005, nu1=0.5, nu2=0.5)
    e_star = 1 / (2 * 0.75 / contact.STEEL_E_PA)
    assert c.b_m == pytest.approx(math.sqrt(4 * 1e3 * 0.005 / (math.pi * 0.01 * e_star)), rel=1e-14)


@pytest.mark.parametrize("exponent, pattern", [(-3, "exponent = -3 is outside"), (float("nan"), "exponent = nan"),
                                               (0, "exponent = 0 is outside"), (float("inf"), "exponent = inf")])
def test_life_exponent_must_be_finite_positive(exponent, pattern):
    _raises(lambda: formulas.life_ratio(1.0, 2.0, exponent=exponent), ValueError, pattern, r"\(0, inf", "10/3")
    _raises(lambda: formulas.life_mrev(1e5, 1e3, exponent=exponent), ValueError, pattern, "10/3")


def test_life_beyond_the_floats_is_infinite_not_an_overflow():
    assert formulas.life_mrev(1e-90, 0) == math.inf
    assert formulas.life_mrev(1e-90, 1e-300) == math.inf          # (1e210)^(10/3) = 1e700
    assert formulas.life_mrev(1.0, 1e-300) == math.inf
    assert formulas.life_ratio(1e-300, 1.0) == math.inf
    assert formulas.life_mrev(1e5, 1e3) == 100.0 ** (10 / 3)        # unchanged where it fits
    assert formulas.life_mrev(1e3, 1e300) == 0.0


# ---------------------------------------------------------------------- 6. drillstring construction
def test_scalar_stabiliser_depth_is_refused_asking_for_a_sequence():
    seg = b.Segment(38.4, **COLLAR)
    _raises(lambda: b.Drillstring((seg,), 16.8), TypeError, "stabiliser_depths_m = 16.8 is not a sequence",
            r"allowed: a sequence of depths in m, e.g. \(16.8,\)")
    assert b.Drillstring((seg,), (16.8,)).stabiliser_depths_m == (16.8,)


def test_stabiliser_at_the_bit_refused_for_the_lateral_energy(no_energy_evaluation):
    s = b.Drillstring((b.Segment(38.4, **COLLAR),), (38.4,))
    _raises(lambda: b.energy_rms(s, "lateral", b.even_row(3), 90.0), ValueError,
            r"stabiliser_depths_m = \(38.4,\)", "at 38.4 m, the bit", r"allowed for the lateral energy: .*\(0, 38.4\) m")
    _raises(lambda: SteadyEnergy(s.modal("lateral")), ValueError, "dof = None", "stabiliser or support at the bit")
    assert s.natural_frequencies("lateral")[0] > 0      # a pinned support at the bit is still a modal model


def test_stabiliser_at_the_bit_fine_for_axial_energy():
    s = b.Drillstring((b.Segment(38.4, **COLLAR),), (38.4,))
    assert b.energy_rms(s, "axial", b.even_row(3), 90.0) > 0


def test_too_many_elements_refused_before_allocating():
    _raises(lambda: b.Segment(38.4, .203, .071, 10**6), ValueError, "n_elements = 1000000",
            rf"allowed range \[1, {MAX_ELEMENTS}\]", "MAX_ELEMENTS", "TiB")
    half = b.Segment(19.2, .203, .071, MAX_ELEMENTS // 2 + 1)
    _raises(lambda: b.Drillstring((half, half)), ValueError, f"{MAX_ELEMENTS + 2} elements in all",
            rf"\[1, {MAX_ELEMENTS}\]")
    _raises(lambda: S.refined(10**5), ValueError, "factor = 100000", rf"allowed: factor in \[1, {MAX_ELEMENTS // 16}\]")


# ---------------------------------------------------------------------- 7. damping range
@pytest.mark.parametrize("zeta", [1e-20, 1e-12, 0.5e-6, 0.9991, 1 - 1e-12])
def test_damping_outside_the_accurate_range_is_refused(zeta, no_energy_evaluation):
    _raises(lambda: b.energy_rms(S, "lateral", b.even_row(20), 150.0, damping_ratio=zeta), ValueError,
            "damping_ratio = ", r"allowed range \[1e-06, 0.999\]", "closed-form steady-state energy is accurate")


def test_damping_models_and_fits_use_the_same_range(thesis_axial_omega=None):
    _raises(lambda: RayleighDamping.fit(5.0, 50.0, zeta1=1e-9), ValueError, "zeta1 = 1e-09", r"\[1e-06, 0.999\]")
    _raises(lambda: RayleighDamping(0.0, 1.0).ratios(S.modal("axial").omega), ValueError, r"\[1e-06, 0.999\]",
            r"\(0, 1\)")


@pytest.mark.parametrize("motion, rpm, n", [("lateral", 150.0, 20), ("axial", 150.0, 20), ("torsional", 60.0, 12)])
@pytest.mark.parametrize("zeta", list(DAMPING_RATIO_RANGE) + [0.01])
def test_closed_form_accurate_at_the_ends_of_the_range(motion, rpm, n, zeta):
    """Against the independent state-space reference (physical coordinates, matrix exponentials)."""
    closed = b.energy_rms(S, motion, b.even_row(n), rpm, damping_ratio=zeta)
    reference, _ = steady_rms_state_space(S.modal(motion), b.even_row(n), rpm, zeta)
    assert closed == pytest.approx(reference, rel=1e-9)
