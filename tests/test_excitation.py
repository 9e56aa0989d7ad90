"""Excitation model of section 4.5 and row validation."""
import numpy as np
import pytest

from bitlab.vibration import excitation as ex


def test_cone_period_default_ratio_reproduces_chapter_11_and_table_8_5():
    # chapter 11: 20 inserts at 150 rpm excite 100 Hz
    assert ex.insert_passing_frequency_hz(20, 150.0) == pytest.approx(100.0)
    assert ex.cone_period_s(150.0) == pytest.approx(0.2)
    # Table 8-5: 35 million cone revolutions are 2625 hours at 110 rpm (1 % rounding of the table)
    cone_rev = 2625 * 3600 / ex.cone_period_s(110.0)
    assert cone_rev / 35e6 == pytest.approx(1.0, abs=0.015)
    # the literal "d/D = 2" reading (cone slower than the bit) misses both by a factor of 4
    assert ex.insert_passing_frequency_hz(20, 150.0, cone_to_bit_ratio=0.5) == pytest.approx(25.0)


def test_even_spacing_eq_4_2():
    assert ex.even_spacing_s(60.0, 6) == pytest.approx(0.5 / 6)


def test_row_validation_and_times():
    a = ex.validate_row([120.0, 0.0, 240.0])
    assert np.array_equal(a, [0.0, 120.0, 240.0])
    t = ex.impulse_times_s([0.0, 90.0, 180.0, 270.0], 60.0)
    assert np.allclose(t, [0.0, 0.125, 0.25, 0.375])
    assert np.allclose(ex.cyclic_gaps_deg(ex.even_row(20)), 18.0)


@pytest.mark.parametrize("angles, match", [
    ([], "at least one"),
    ([0.0, 5.0, 180.0], "the gap from 0 to 5 degrees is 5 degrees"),
    ([0.0, 180.0, 355.0], "the gap from 355 to 0 degrees is 5 degrees"),
    ([0.0, 360.0], r"\[0, 360\)"),
    ([0.0, -10.0], r"\[0, 360\)"),
    ([0.0, float("nan")], "non-finite"),
    ([0.0, 0.0, 90.0], "is 0 degrees"),
])
def test_bad_rows(angles, match):
    with pytest.raises(ValueError, match=match):
        ex.validate_row(angles, 9.0)


def test_bad_speeds():
    for bad in (0.0, -60.0, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="rpm"):
            ex.cone_period_s(bad)
    with pytest.raises(ValueError, match="cone_to_bit_ratio"):
        ex.cone_period_s(60.0, 0.0)
