"""Impulse responses: SDOF closed form, modal versus state space, damping models."""
import numpy as np
import pytest

import bitlab
from bitlab.vibration.damping import ConstantDamping, PowerLawDamping, RayleighDamping, as_damping
from bitlab.fe.drillstring import Drillstring, Segment
from bitlab.vibration.response import (impulse_response_modal, impulse_response_state_space, sdof_impulse_response,
                             sdof_impulse_velocity, state_space)


def test_sdof_eq_3_10_solves_the_ode():
    """x(t) of eq. 3-10 satisfies m x'' + c x' + k x = 0 with x(0) = 0, x'(0) = f / m."""
    m, k, z, f = 2.0, 800.0, 0.05, 3.0
    t = np.linspace(0, 2, 20001)
    x = sdof_impulse_response(t, m, k, z, f)
    v = sdof_impulse_velocity(t, m, k, z, f)
    assert x[0] == 0.0 and v[0] == pytest.approx(f / m)
    c = 2 * z * np.sqrt(k * m)
    a = np.gradient(v, t)
    resid = m * a[1:-1] + c * v[1:-1] + k * x[1:-1]
    assert np.abs(resid).max() < 1e-3 * k * np.abs(x).max()
    # logarithmic decrement of the peaks: exp(-zeta omega_n T_d)
    wn = np.sqrt(k / m)
    wd = wn * np.sqrt(1 - z * z)
    assert x[np.argmin(np.abs(t - (np.pi / 2) / wd))] == pytest.approx(
        f / (m * wd) * np.exp(-z * wn * np.pi / 2 / wd), rel=1e-3)


def test_one_element_modal_response_equals_sdof():
    """A one-element axial rod is an SDOF system: the modal path must give eq. 3-10 exactly."""
    s = Drillstring((Segment(2.0, 0.203, 0.071, 1),))
    mod = s.modal("axial")
    k, m = mod.K[0, 0], mod.M[0, 0]
    t = np.linspace(0, 0.01, 101)
    r = impulse_response_modal(mod, t, 0.02)
    assert np.allclose(r.x[:, 0], sdof_impulse_response(t, m, k, 0.02), rtol=1e-12, atol=1e-20)


@pytest.mark.parametrize("mode", ["lateral", "axial", "torsional"])
def test_modal_and_state_space_agree_to_1e9(thesis, mode):
    mod = thesis.modal(mode)
    t = np.linspace(0.0, 0.5, 41)
    a = impulse_response_modal(mod, t, 0.01)
    b = impulse_response_state_space(mod, t, 0.01)
    scale = np.abs(a.total).max()
    assert np.abs(a.total - b.total).max() <= 1e-9 * scale
    assert np.abs(a.x - b.x).max() <= 1e-9 * np.abs(a.x).max()
    # at t = 0+ all energy is kinetic: F^T M^-1 F / 2
    f = np.zeros(mod.K.shape[0]); f[mod.bit_dof] = 1.0
    assert a.kinetic[0] == pytest.approx(0.5 * f @ np.linalg.solve(mod.M, f), rel=1e-10)
    assert a.potential[0] == 0.0


def test_energy_decays_under_damping(thesis):
    r = impulse_response_modal(thesis.modal("axial"), np.linspace(0, 2, 400), 0.01)
    e = r.total
    # total energy never increases with positive damping
    assert np.all(np.diff(e) <= 1e-15 * e[0])


def test_rayleigh_fit_and_matrix(thesis):
    mod = thesis.modal("lateral")
    f = mod.frequencies_hz
    d = RayleighDamping.fit(f[0], f[4], 0.01, 0.02)
    z = d.ratios(mod.omega)
    assert z[0] == pytest.approx(0.01) and z[4] == pytest.approx(0.02)
    # C = alpha M + beta K is diagonal in modal coordinates with 2 zeta omega
    c_modal = mod.shapes.T @ d.matrix(mod) @ mod.shapes
    assert np.allclose(c_modal, np.diag(2 * z * mod.omega), atol=1e-9 * c_modal.max())
    # the generic modal construction of C gives the same matrix
    from bitlab.vibration.damping import DampingModel
    assert np.allclose(DampingModel.matrix(d, mod), d.matrix(mod), rtol=1e-8, atol=1e-8 * np.abs(d.matrix(mod)).max())


def test_power_law_eq_2_2():
    d = PowerLawDamping(0.01, 0.5)
    assert d.ratios(np.array([2 * np.pi * 4.0]))[0] == pytest.approx(0.02)


def test_state_space_blocks(thesis):
    mod = thesis.modal("axial")
    ss = state_space(mod, 0.01)
    n = mod.K.shape[0]
    assert np.allclose(ss.A[:n, n:], np.eye(n))
    assert np.allclose(mod.M @ ss.A[n:, :n], -mod.K, rtol=1e-10, atol=1e-10 * np.abs(mod.K).max())
    ev = np.linalg.eigvals(ss.A)
    assert np.allclose(np.sort(np.abs(ev.imag))[::2], np.sort(mod.omega * np.sqrt(1 - 0.01**2)), rtol=1e-8)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.1, float("nan"), 1.5])
def test_bad_damping_ratio(bad):
    with pytest.raises(ValueError, match="damping_ratio"):
        as_damping(bad)
    with pytest.raises(ValueError, match="damping_ratio"):
        ConstantDamping(bad)


def test_rayleigh_that_overdamps_is_refused(thesis):
    with pytest.raises(ValueError, match=r"\(0, 1\)"):
        RayleighDamping(0.0, 1.0).ratios(thesis.modal("axial").omega)


def test_zv_shaper_cancels_its_mode_and_not_others():
    from bitlab.vibration.shaping import residual_vibration, zv_shaper
    t, a = zv_shaper(10.0, 0.05)
    assert a.sum() == pytest.approx(1.0)
    assert residual_vibration(t, a, 10.0, 0.05) < 1e-12
    assert residual_vibration([0.0], [1.0], 10.0, 0.05) == pytest.approx(1.0)
    # undamped ZV: two half impulses half a period apart; at 20 Hz they add again
    t0, a0 = zv_shaper(10.0, 0.0)
    assert np.allclose(a0, 0.5) and t0[1] == pytest.approx(0.05)
    assert residual_vibration(t0, a0, 20.0, 0.0) == pytest.approx(1.0)
