"""The closed-form periodic energy against independent methods."""
import numpy as np
import pytest

import bitlab
from bitlab.fe import analytic as an
from bitlab.vibration.damping import RayleighDamping
from bitlab.vibration.energy import energy_model, energy_rms, energy_rms_batch
from bitlab.vibration.steady import SteadyEnergy
from bitlab.vibration.strikes import Excitation
from bitlab.vibration.excitation import even_row
from bitlab.vibration.time_domain import rms_lsim, steady_rms_state_space
from bitlab.vibration.response import impulse_response_modal

UNEVEN6 = np.array([0.0, 57.0, 121.0, 185.0, 248.0, 306.0])   # Table 6-2, 60 rpm column


@pytest.mark.parametrize("mode", ["lateral", "axial", "torsional"])
@pytest.mark.parametrize("rpm", [60.0, 150.0])
def test_closed_form_matches_state_space_quadrature_to_1e9(thesis, mode, rpm):
    e = energy_model(thesis, mode, 0.01)
    rms_ref, mean_ref = steady_rms_state_space(thesis.modal(mode), UNEVEN6, rpm, 0.01)
    assert e.rms(UNEVEN6, rpm) == pytest.approx(rms_ref, rel=1e-9)
    assert e.mean(UNEVEN6, rpm) == pytest.approx(mean_ref, rel=1e-9)


def test_closed_form_with_rayleigh_damping_matches_state_space(thesis):
    mod = thesis.modal("axial")
    d = RayleighDamping.fit(mod.frequencies_hz[0], mod.frequencies_hz[3], 0.01, 0.03)
    e = SteadyEnergy(mod, d)
    rms_ref, _ = steady_rms_state_space(mod, even_row(20), 90.0, d)
    assert e.rms(even_row(20), 90.0) == pytest.approx(rms_ref, rel=1e-9)


def test_rms_sampling_refinement_converges_to_closed_form(thesis):
    """Sampling E(t) exactly and averaging E^2 converges to the closed-form RMS."""
    e = energy_model(thesis, "lateral", 0.01)
    exact = e.rms(UNEVEN6, 90.0)
    errs = []
    for n in (500, 1000, 2000, 4000, 8000):
        c = e.steady_curve(UNEVEN6, 90.0, samples=n)
        errs.append(abs(np.sqrt(np.mean(c.energy**2)) / exact - 1))
    assert errs[-1] < 1e-4
    assert errs[-1] < errs[0] / 8            # at least first order: a rectangle rule across jumps


def test_steady_curve_continues_single_impulse_response(thesis):
    """With one insert, E(t) is the periodic sum of the single-impulse energy of eq. 3-22."""
    mod = thesis.modal("torsional")
    e = SteadyEnergy(mod, 0.01)
    c = e.steady_curve([0.0], 60.0, samples=50)
    # a long sum over past revolutions of the superposed single responses
    T = c.period_s
    n_past = 400
    t_all = (c.t[:, None] + T * np.arange(n_past)[None, :]).ravel()
    r = impulse_response_modal(mod, np.sort(t_all), 0.01)
    assert c.energy[0] > 0
    # energies do not superpose, displacements do: rebuild x and v from the series
    idx = np.argsort(t_all)
    x = np.empty((t_all.size, mod.K.shape[0])); v = np.empty_like(x)
    x[idx] = r.x; v[idx] = r.v
    x = x.reshape(50, n_past, -1).sum(axis=1); v = v.reshape(50, n_past, -1).sum(axis=1)
    energy = 0.5 * np.einsum("ti,ij,tj->t", v, mod.M, v) + 0.5 * np.einsum("ti,ij,tj->t", x, mod.K, x)
    assert np.allclose(c.energy, energy, rtol=1e-8)


def test_build_up_reaches_the_steady_state(thesis):
    e = energy_model(thesis, "axial", 0.01)
    b = e.build_up(even_row(6), 90.0, revolutions=300)
    assert b.rms[-1] == pytest.approx(b.steady_rms, rel=1e-6)
    assert b.revolutions_to_within(0.01) < 300


def test_lsim_reference_converges_to_closed_form(thesis):
    """lsim from rest, revolution 30, against the closed-form build-up of the same revolution."""
    e = energy_model(thesis, "axial", 0.01)
    b = e.build_up(even_row(6), 150.0, revolutions=30)
    dts = (1e-4, 5e-5, 2.5e-5)
    errs = []
    for dt in dts:
        _, per_rev = rms_lsim(thesis.modal("axial"), even_row(6), 150.0, 0.01, dt=dt, revolutions=30)
        errs.append(abs(per_rev[-1] / b.rms[-1] - 1))
    assert errs[-1] < 1e-3
    assert an.observed_order(dts, errs) == pytest.approx(2.0, abs=0.2)


def test_even_row_of_one_insert_equals_row_of_n_at_n_times_speed(thesis):
    """N even inserts at rpm give the same impulse train as one insert at N x rpm."""
    e = energy_model(thesis, "torsional", 0.01)
    assert e.rms(even_row(6), 60.0) == pytest.approx(e.rms([0.0], 360.0), rel=1e-12)


def test_rotation_invariance_and_batch(thesis):
    e = energy_model(thesis, "lateral", 0.01)
    r0 = e.rms(UNEVEN6, 90.0)
    rotated = np.sort((UNEVEN6 + 77.0) % 360.0)
    assert e.rms(rotated, 90.0) == pytest.approx(r0, rel=1e-11)
    rng = np.random.default_rng(3)
    batch = np.sort(rng.uniform(0, 360, size=(7, 6)), axis=1)
    single = [e.rms(row, 90.0) for row in batch]
    assert np.allclose(e.rms_batch(batch, 90.0), single, rtol=1e-13)
    assert np.allclose(energy_rms_batch(thesis, "lateral", batch, 90.0), single, rtol=1e-13)


def test_public_call(thesis):
    r = energy_rms(bitlab.thesis_drillstring(), "axial", even_row(20), 150.0, damping_ratio=0.01,
                   cone_to_bit_ratio=2.0)
    assert isinstance(r, float) and r > 0
    # the 100 Hz excitation sits on the second axial mode (100.8 Hz): far above 120 rpm
    assert r > 3 * energy_rms(thesis, "axial", even_row(20), 120.0)


def test_energy_scales_with_impulse_squared(thesis):
    a = SteadyEnergy(thesis.modal("axial"), 0.01, Excitation(impulse=1.0)).rms(UNEVEN6, 60.0)
    b = SteadyEnergy(thesis.modal("axial"), 0.01, Excitation(impulse=3.0)).rms(UNEVEN6, 60.0)
    assert b == pytest.approx(9 * a, rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    (dict(motion="sideways"), "motion"),
    (dict(rpm=0.0), "rpm"),
    (dict(rpm=float("nan")), "rpm"),
    (dict(damping_ratio=0.0), "damping_ratio"),
    (dict(damping_ratio=1.2), "damping_ratio"),
    (dict(cone_to_bit_ratio=-1.0), "cone_to_bit_ratio"),
    (dict(angles_deg=[0.0, 400.0]), r"\[0, 360\)"),
    (dict(angles_deg=[0.0, 4.0], min_gap_deg=9.0), "min_gap_deg"),
])
def test_bad_input(thesis, kwargs, match):
    args = dict(drillstring=thesis, motion="lateral", angles_deg=even_row(6), rpm=60.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        energy_rms(**args)


def test_modal_steady_state_equals_state_space_fixed_point(thesis):
    """The geometric-series phasors, mapped to physical coordinates, are the fixed point of the
    state-space one-revolution map."""
    from bitlab.vibration.time_domain import steady_state_initial
    mod = thesis.modal("lateral")
    e = SteadyEnergy(mod, 0.01)
    a = np.sort(UNEVEN6)
    st = e.steady_state(a, 90.0)
    zb = st["phasors"][0] - st["jumps"][0]    # just before the first impulse
    q, qd = 2 * zb.real, 2 * (st["lam"] * zb).real
    x_modal = np.concatenate([mod.shapes @ q, mod.shapes @ qd])
    x_ss = steady_state_initial(mod, a, 90.0, 0.01)
    assert np.allclose(x_modal, x_ss, rtol=1e-9, atol=1e-9 * np.abs(x_ss).max())
