"""The steady-state energy engine (bitlab.vibration.steady.SteadyEnergy) against closed forms, independent
methods and physical identities.

Every excitation the engine supports (``part="vibration"``, per-insert durations and impulses, the loading
pulse, all of them at once) is checked against:

* the truncated Fourier series of :func:`bitlab.vibration.fourier_reference.steady_rms_fourier` (no events,
  phasors or segment integrals), on refined meshes of every motion, its own truncation shown by doubling H;
* a time-stepped simulation here (``scipy.signal.lsim`` of the physical state space, the physical damping
  matrix, the force train written out in this file), for the steady state and for the build-up from rest;
* closed forms: the static energy 1/2 F^2 (K^-1)_bb, the contact-arc duration, the pulse's area and spectrum;
* identities: mean(E_total) - mean(E_vibration) = static energy, the Monte Carlo mean of the robust energy
  as a direct average, the gradient as 4th-order central differences in the caller's insert order, the decay
  of the build-up at the slowest mode's rate zeta omega_1.
"""
from functools import lru_cache

import numpy as np
import pytest
import scipy.linalg
import scipy.signal

import bitlab
from bitlab.vibration.contact import ASSUMED_PENETRATION_M, bit_diameter_m
from bitlab.vibration.excitation import cone_period_s
from bitlab.vibration.fourier_reference import steady_rms_fourier
from bitlab.vibration.pulse_shape import HalfSine, Loading
from bitlab.vibration.response import state_space
from bitlab.vibration.robust import RobustEnergy, Scatter
from bitlab.vibration.steady import SteadyEnergy
from bitlab.vibration.strikes import Excitation

MOTIONS = ("lateral", "axial", "torsional")
SPEEDS = (60.0, 150.0)
ROW = np.array([0.0, 57.0, 121.0, 185.0, 248.0, 306.0])          # Table 6-2, 60 rpm column
ROW_WRAP = np.array([0.0, 57.0, 121.0, 185.0, 248.0, 340.0])     # the last pulse runs into the next revolution
D0 = 5e-3                                                          # s, short separate pulses
SPREAD = 0.05 * np.array([0.8, -0.6, 0.3, -1.0, 0.5, -0.2])       # +-5 % duration scatter, one per insert
DURATIONS = tuple(D0 * (1.0 + SPREAD))
LONG = tuple(0.04 * (1.0 + SPREAD))             # 38-42 ms: at 150 rpm (gaps 30-36 ms) one or two pulses at a time
IMPULSES = (1.08, 0.93, 1.02, 0.90, 1.10, 0.97)                   # N s, one per insert


@lru_cache(maxsize=None)
def _string(elements: int):
    return bitlab.thesis_drillstring(elements)


def _harmonics(rpm: float) -> int:
    """Fourier harmonics up to about 1e5 rad/s: 160x the 5 ms half-sine's corner pi/d, 30x the loading unloading."""
    w0 = 2.0 * np.pi / cone_period_s(rpm)
    return int(2 ** np.ceil(np.log2(1e5 / w0)))


def _rel(a, b) -> float:
    return abs(a / b - 1.0)


def _central_differences(f, row, h=1e-2):
    """4th-order central differences of f (rows (B, N) -> (B,)) at ``row`` in every coordinate, all in one batch.

    h = 0.01 degree: the truncation (h^4, set by the pulse's corner frequency) and the rounding of the vibration
    part (about 1e-11 of the value on the lateral string, amplified by 1 / h) both stay near 1e-8 of the gradient.
    """
    N = row.size
    steps = np.array([-2.0, -1.0, 1.0, 2.0]) * h
    rows = np.repeat(row[None, :], 4 * N, axis=0)
    for i in range(N):
        rows[4 * i:4 * i + 4, i] += steps
    v = np.asarray(f(rows)).reshape(N, 4)
    return (v[:, 0] - 8.0 * v[:, 1] + 8.0 * v[:, 2] - v[:, 3]) / (12.0 * h)


# ---------------------------------------------------------------------- 1. against the Fourier series
FEATURES = {
    "vibration": Excitation(pulse_s=D0, part="vibration"),
    "durations": Excitation(pulse_s=DURATIONS),
    "impulses": Excitation(pulse_s=D0, impulse=IMPULSES),
    "loading": Excitation(pulse_s=D0, pulse_shape="loading"),
    "combined": Excitation(pulse_s=DURATIONS, impulse=IMPULSES, pulse_shape="loading", part="vibration"),
    "combined-overlapping": Excitation(pulse_s=LONG, impulse=IMPULSES, pulse_shape="loading", part="vibration"),
}


@pytest.mark.parametrize("feature", list(FEATURES))
@pytest.mark.parametrize("motion", MOTIONS)
def test_exact_engine_matches_fourier_series_64_elements(motion, feature):
    """Exact evaluation (every mode) of the 64-element string against the Fourier series, at 60 and 150 rpm."""
    mod = _string(64).modal(motion)
    exc = FEATURES[feature]
    engine = SteadyEnergy(mod, 0.01, exc, tolerance=None)
    for rpm in SPEEDS:
        ref = steady_rms_fourier(mod, ROW, rpm, exc, 0.01, harmonics=_harmonics(rpm))
        assert engine.modes_kept(rpm, ROW.size) == mod.omega.size
        assert engine.rms(ROW, rpm) == pytest.approx(ref, rel=1e-6)


# 256 elements: the exact model of the axial and torsional rods (256 modes) under the combined excitation; the
# lateral string (510 modes) exactly under two loading durations, and by the reduced evaluation with a checked
# tolerance of 1e-6 (its exact evaluation under six distinct loading durations costs about 30 s here)
TWO_DURATIONS = tuple(D0 * np.array([1.05, 0.95, 1.05, 0.95, 1.05, 0.95]))
CASES_256 = {
    "lateral-reduced": ("lateral", Excitation(pulse_s=TWO_DURATIONS, impulse=IMPULSES, part="vibration"), 1e-6, 3e-6),
    "lateral-exact": ("lateral", Excitation(pulse_s=TWO_DURATIONS, impulse=IMPULSES, pulse_shape="loading",
                                            part="vibration"), None, 1e-6),
    "axial-exact": ("axial", FEATURES["combined"], None, 1e-6),
    "torsional-exact": ("torsional", FEATURES["combined"], None, 1e-6),
}


@pytest.mark.parametrize("case", list(CASES_256))
def test_engine_matches_fourier_series_256_elements(case):
    motion, exc, tolerance, rel = CASES_256[case]
    mod = _string(256).modal(motion)
    engine = SteadyEnergy(mod, 0.01, exc, tolerance=tolerance)
    for rpm in SPEEDS:
        ref = steady_rms_fourier(mod, ROW, rpm, exc, 0.01, harmonics=_harmonics(rpm))
        assert engine.rms(ROW, rpm) == pytest.approx(ref, rel=rel)
        kept = engine.modes_kept(rpm, ROW.size)
        assert kept < mod.omega.size if tolerance is not None else kept == mod.omega.size


def test_fourier_reference_truncation_is_below_the_comparison_tolerance():
    """Doubling H moves the reference by < 1e-9 (relative); a quarter of H moves it by far more (it converges)."""
    mod = _string(64).modal("torsional")
    exc, rpm = FEATURES["combined"], 60.0
    H = _harmonics(rpm)
    r_quarter, r_h, r_2h = (steady_rms_fourier(mod, ROW, rpm, exc, 0.01, harmonics=h) for h in (H // 4, H, 2 * H))
    assert _rel(r_h, r_2h) < 1e-9
    assert _rel(r_quarter, r_2h) > 100 * _rel(r_h, r_2h)
    assert SteadyEnergy(mod, 0.01, exc).rms(ROW, rpm) == pytest.approx(r_2h, rel=1e-9)


# ---------------------------------------------------------------------- 2. static energy and the two parts
STATIC_CASES = {
    "point impulses": dict(impulse=IMPULSES),
    "loading pulses": dict(impulse=IMPULSES, pulse_s=DURATIONS, pulse_shape="loading"),
    "overlapping half sines": dict(impulse=IMPULSES, pulse_s=LONG),
}


@pytest.mark.parametrize("case", list(STATIC_CASES))
@pytest.mark.parametrize("motion", MOTIONS)
def test_static_energy_and_mean_of_total_minus_vibration(thesis, motion, case):
    """static_energy = 1/2 F^2 (K^-1)_bb, F = sum I / T; mean(E_total) - mean(E_vibration) = that energy.

    The static deflection x_s adds 1/2 x_s K x_s to the potential energy; the cross term x_s K x_v averages
    to zero because the vibration about x_s has zero mean in the steady state.
    """
    mod = thesis.modal(motion)
    e_bit = np.zeros(mod.K.shape[0])
    e_bit[mod.bit_dof] = 1.0
    flexibility = np.linalg.solve(mod.K, e_bit)[mod.bit_dof]
    total = SteadyEnergy(mod, 0.01, Excitation(part="total", **STATIC_CASES[case]))
    vib = SteadyEnergy(mod, 0.01, Excitation(part="vibration", **STATIC_CASES[case]))
    rows = np.stack([ROW, ROW_WRAP])
    for rpm in SPEEDS:
        F = sum(IMPULSES) / cone_period_s(rpm)
        static = 0.5 * F**2 * flexibility
        assert vib.static_energy(rpm, ROW.size) == pytest.approx(static, rel=1e-12)
        assert total.static_energy(rpm, ROW.size) == pytest.approx(static, rel=1e-12)
        diff = total.mean_batch(rows, rpm) - vib.mean_batch(rows, rpm)
        np.testing.assert_allclose(diff, static, rtol=1e-9)


def test_static_energy_under_a_fixed_mean_force(thesis):
    """mean_force_n F: each strike delivers F T / N times its weight w, so 1/2 (F mean(w))^2 (K^-1)_bb at any speed."""
    mod = thesis.modal("axial")
    e_bit = np.zeros(mod.K.shape[0])
    e_bit[mod.bit_dof] = 1.0
    flexibility = np.linalg.solve(mod.K, e_bit)[mod.bit_dof]
    exc = Excitation(impulse=IMPULSES, pulse_s=DURATIONS, part="vibration", mean_force_n=2500.0)
    engine = SteadyEnergy(mod, 0.01, exc)
    for rpm in SPEEDS:
        T = cone_period_s(rpm)
        s = exc.at_speed(rpm, ROW.size)
        np.testing.assert_allclose(s.impulses, 2500.0 * T / ROW.size * np.array(IMPULSES), rtol=1e-14)
        assert engine.static_energy(rpm, ROW.size) == pytest.approx(
            0.5 * (2500.0 * np.mean(IMPULSES))**2 * flexibility, rel=1e-12)


# ---------------------------------------------------------------------- 3. against a time-stepped simulation
def _half_sine_train(t, starts, durations, impulses, period=None):
    """Sum of half sines (pi / 2d) I sin(pi (t - s) / d) on [s, s + d); periodic in ``period`` if given."""
    age = t[:, None] - np.asarray(starts)[None, :]
    if period is not None:
        age = np.mod(age, period)
    d, imp = np.asarray(durations), np.asarray(impulses)
    on = (age >= 0.0) & (age < d)
    return np.sum(np.where(on, imp * np.pi / (2 * d) * np.sin(np.pi * np.clip(age, 0.0, d) / d), 0.0), axis=1)


def _lsim_states(ss, force, t, x0=None):
    n2 = ss.A.shape[0]
    _, _, x = scipy.signal.lsim((ss.A, ss.B, np.zeros((1, n2)), np.zeros((1, 1))), force, t, X0=x0)
    return x


def _energy(ss, x, static):
    n = ss.n_dof
    z, v = x[:, :n] - static, x[:, n:]
    return 0.5 * np.einsum("ti,ij,tj->t", v, ss.M, v) + 0.5 * np.einsum("ti,ij,tj->t", z, ss.K, z)


def _static_deflection(mod, ss, force):
    e_bit = np.zeros(ss.n_dof)
    e_bit[mod.bit_dof] = 1.0
    return np.linalg.solve(ss.K, e_bit) * force


def _simulated_steady(mod, rpm, steps, damping=0.01):
    """RMS and mean of E (vibration and total) over one steady revolution, by lsim (first-order hold).

    One revolution is simulated from rest; the periodic state is the fixed point x0 = (I - e^{AT})^-1 x(T) of
    the affine one-revolution map; a second revolution from x0 gives E(t) on ``steps`` equal steps, whose
    mean over the (periodic) samples is the trapezoid rule.
    """
    ss = state_space(mod, damping)
    T = cone_period_s(rpm)
    t = np.linspace(0.0, T, steps + 1)
    f = _half_sine_train(t, ROW / 360.0 * T, LONG, IMPULSES, T)
    x_rest = _lsim_states(ss, f, t)
    x0 = np.linalg.solve(np.eye(ss.A.shape[0]) - scipy.linalg.expm(ss.A * T), x_rest[-1])
    x = _lsim_states(ss, f, t, x0)
    assert np.abs(x[-1] - x0).max() < 1e-8 * np.abs(x0).max()          # periodic
    out = {}
    for part, static in (("vibration", _static_deflection(mod, ss, sum(IMPULSES) / T)), ("total", 0.0)):
        E = _energy(ss, x[:-1], static)
        out[part] = (np.sqrt(np.mean(E**2)), np.mean(E))
    return out


@pytest.mark.parametrize("motion", MOTIONS)
def test_vibration_part_matches_time_stepped_simulation(thesis, motion):
    """16-element string, overlapping half sines with per-insert durations and impulses, 150 rpm."""
    mod, rpm = thesis.modal(motion), 150.0
    sim = _simulated_steady(mod, rpm, 20000)
    for part in ("vibration", "total"):
        engine = SteadyEnergy(mod, 0.01, Excitation(pulse_s=LONG, impulse=IMPULSES, part=part))
        rms, mean = sim[part]
        assert engine.rms(ROW, rpm) == pytest.approx(rms, rel=1e-5)
        assert engine.mean(ROW, rpm) == pytest.approx(mean, rel=1e-5)


def test_time_stepped_simulation_converges_to_the_engine(thesis):
    """A four times finer step brings the simulation 4x+ closer to the engine (the engine is its limit)."""
    mod, rpm = thesis.modal("axial"), 150.0
    exact = SteadyEnergy(mod, 0.01, Excitation(pulse_s=LONG, impulse=IMPULSES, part="vibration")).rms(ROW, rpm)
    coarse, fine = (_rel(_simulated_steady(mod, rpm, n)["vibration"][0], exact) for n in (5000, 20000))
    assert fine < coarse / 4.0


# an even row of 20 inserts under long overlapping pulses: the force is almost constant, so the vibration
# energy is 6.5e-6 of the static energy (thesis lateral string, 50 ms half sines, 150 rpm)
EVEN20 = np.arange(20) * 18.0


def _even_row_vibration_references(mod, rpm=150.0, d=0.05, steps=40000):
    """Fourier series (H = 1024 and 4096) and lsim under f - F from the periodic fixed point: (rms, mean)."""
    exc = Excitation(pulse_s=d, part="vibration")
    fourier = [steady_rms_fourier(mod, EVEN20, rpm, exc, 0.01, harmonics=h) for h in (1024, 4096)]
    ss = state_space(mod, 0.01)
    T = cone_period_s(rpm)
    t = np.linspace(0.0, T, steps + 1)
    f = _half_sine_train(t, EVEN20 / 360.0 * T, (d,) * 20, (1.0,) * 20, T) - 20.0 / T
    x0 = np.linalg.solve(np.eye(ss.A.shape[0]) - scipy.linalg.expm(ss.A * T), _lsim_states(ss, f, t)[-1])
    E = _energy(ss, _lsim_states(ss, f, t, x0)[:-1], 0.0)
    return exc, fourier, (np.sqrt(np.mean(E**2)), np.mean(E))


def test_small_vibration_energy_references_agree(thesis):
    """The two references of the case below agree (so its expected value is known), and the engine's mean does."""
    mod = thesis.modal("lateral")
    exc, fourier, (rms, mean) = _even_row_vibration_references(mod)
    assert _rel(fourier[0], fourier[1]) < 1e-9
    assert rms == pytest.approx(fourier[1], rel=1e-6)
    engine = SteadyEnergy(mod, 0.01, exc)
    assert engine.mean(EVEN20, 150.0) == pytest.approx(mean, rel=1e-6)
    assert engine.mean(EVEN20, 150.0) / engine.static_energy(150.0, 20) < 1e-5


def test_small_vibration_energy_rms(thesis):
    """The vibration part where it is far below the static energy (thesis lateral string, even row of 20, half
    sines of 50 ms, 150 rpm): the slow terms' square by quadrature keeps it at the Fourier series' value (the
    quadratic form alone gave 6.7859e-7 J against 6.7317e-7 J, +8.0e-3)."""
    mod = thesis.modal("lateral")
    exc = Excitation(pulse_s=0.05, part="vibration")
    ref = steady_rms_fourier(mod, EVEN20, 150.0, exc, 0.01, harmonics=4096)
    assert SteadyEnergy(mod, 0.01, exc).rms(EVEN20, 150.0) == pytest.approx(ref, rel=1e-6)


def test_physical_model_even_row_far_below_its_static_energy():
    """The physical model's lateral even row of 20 under 40 ms half sines at 130 rpm, vibration energy 5e-7 of
    the static: the engine agrees with the Fourier series to 1e-6 (the quadratic form alone gave 1.984e-3 J
    against 1.5724e-3 J, +26 %, its mean square squaring a cancellation of coefficients of the static's size)."""
    from bitlab.vibration.excitation import even_row
    from bitlab.vibration.physical import physical_model
    pm = physical_model(pulse_s=0.04)
    mod = pm.drillstring("lateral").modal("lateral")
    ref = steady_rms_fourier(mod, even_row(20), 130.0, pm.excitation("lateral"), 0.01, harmonics=2048)
    assert ref == pytest.approx(1.5724392e-3, rel=1e-6)           # the series has converged (4096, 8192: 1e-12)
    engine = pm.energy_model("lateral", tolerance=None)
    assert engine.mean(even_row(20), 130.0) == pytest.approx(ref, rel=2e-3)     # RMS >= mean; they differ by 0.1 %
    assert engine.rms(even_row(20), 130.0) == pytest.approx(ref, rel=1e-6)


def test_gradient_where_the_slow_terms_go_to_quadrature(thesis, monkeypatch):
    """Near the even row of 20 under 50 ms pulses (vibration energy about 1e-5 of the static) the segments'
    coefficients cancel, their slow terms go to quadrature, and the adjoint gradient still matches central
    differences; the value matches the Fourier series."""
    from bitlab.vibration.segments import CANCELLATION, SegmentForms
    mod = thesis.modal("lateral")
    exc = Excitation(pulse_s=0.05, part="vibration")
    row = EVEN20 + 1.0 + np.random.default_rng(3).uniform(-0.3, 0.3, 20)
    engine = SteadyEnergy(mod, 0.01, exc)
    seen = []
    real = SegmentForms.cancelling

    def spy(*args):
        out = real(*args)
        seen.append(int(out.sum()))
        return out
    monkeypatch.setattr(SegmentForms, "cancelling", staticmethod(spy))
    value, grad = engine.rms_and_gradient(row[None, :], 150.0)
    monkeypatch.undo()
    assert sum(seen) > 0 and CANCELLATION == 100.0                   # the split is exercised here
    ref = steady_rms_fourier(mod, row, 150.0, exc, 0.01, harmonics=4096)
    assert value[0] == pytest.approx(ref, rel=1e-6)
    fd = _central_differences(lambda rows: engine.rms_batch(rows, 150.0), row)
    assert np.max(np.abs(grad[0] - fd)) < 1e-5 * np.max(np.abs(grad))


# ---------------------------------------------------------------------- 4. robust energy
def _direct_draw_rms(mod, d0, delta, eps, eta, row, rpm, part):
    """RMS of one draw, the row sorted here and the per-insert values carried with it."""
    angles = np.mod(row + eta, 360.0)
    order = np.argsort(angles)
    exc = Excitation(pulse_s=tuple((d0 * (1.0 + delta))[order]), impulse=tuple((1.0 + eps)[order]), part=part)
    return SteadyEnergy(mod, 0.01, exc).rms(angles[order], rpm)


def test_robust_summary_is_the_average_over_the_draws(thesis):
    mod, rpm, d0 = thesis.modal("axial"), 120.0, 0.02
    scatter = Scatter(duration=0.05, impulse=0.05, angle_deg=0.5, samples=6, seed=7)
    nominal = Excitation(pulse_s=d0, part="vibration")
    robust = RobustEnergy(lambda exc: SteadyEnergy(mod, 0.01, exc), nominal, scatter, ROW.size)
    rows = np.stack([ROW, ROW_WRAP])
    summary = robust.summary(rows, rpm)
    delta, eps, eta = scatter.draws(ROW.size)
    assert np.any(ROW[0] + eta[:, 0] < 0.0)              # some draws wrap the first insert past 360 degrees
    for b, row in enumerate(rows):
        direct = np.array([_direct_draw_rms(mod, d0, delta[k], eps[k], eta[k], row, rpm, "vibration")
                           for k in range(scatter.samples)])
        assert summary["mean"][b] == pytest.approx(direct.mean(), rel=1e-12)
        assert summary["standard_error"][b] == pytest.approx(direct.std(ddof=1) / np.sqrt(scatter.samples), rel=1e-9)
        assert summary["p90"][b] == pytest.approx(np.percentile(direct, 90.0), rel=1e-12)
    np.testing.assert_allclose(robust.rms_batch(rows, rpm), summary["mean"], rtol=1e-14)


def test_robust_gradient_matches_central_differences(thesis):
    mod, rpm = thesis.modal("axial"), 120.0
    scatter = Scatter(duration=0.05, impulse=0.05, angle_deg=0.5, samples=4, seed=3)
    robust = RobustEnergy(lambda exc: SteadyEnergy(mod, 0.01, exc), Excitation(pulse_s=0.02, part="vibration"),
                          scatter, ROW.size)
    _, grad = robust.rms_and_gradient(ROW[None, :], rpm)
    fd = _central_differences(lambda rows: robust.rms_batch(rows, rpm), ROW)
    assert np.max(np.abs(grad[0] - fd)) < 1e-6 * np.max(np.abs(grad))


def test_zero_scatter_gives_the_nominal_row_exactly(thesis):
    mod, rpm = thesis.modal("torsional"), 120.0
    nominal = Excitation(pulse_s=0.02, impulse=1.3, part="vibration")
    robust = RobustEnergy(lambda exc: SteadyEnergy(mod, 0.01, exc), nominal, Scatter(samples=4), ROW.size)
    summary = robust.summary(ROW[None, :], rpm)
    value = SteadyEnergy(mod, 0.01, nominal).rms(ROW, rpm)
    assert summary["mean"][0] == value
    assert summary["standard_error"][0] == 0.0
    assert summary["p90"][0] == value


# ---------------------------------------------------------------------- 5. contact-arc duration
def test_arc_duration_is_the_contact_arc_over_the_cone_speed():
    """d = 2 arccos(1 - delta / r) / omega_cone, r = D / (2 k), omega_cone = 2 pi k rpm / 60."""
    exc = Excitation(pulse_s="arc")
    for k in (2.0, 1.5):
        r = bit_diameter_m() / (2.0 * k)
        for rpm in (60.0, 110.0, 150.0):
            expected = 2.0 * np.arccos(1.0 - ASSUMED_PENETRATION_M / r) / (2.0 * np.pi * k * rpm / 60.0)
            d = exc.at_speed(rpm, 20, cone_to_bit_ratio=k).durations_s
            assert len(d) == 20
            np.testing.assert_allclose(d, expected, rtol=1e-12)
    assert exc.at_speed(60.0, 20).durations_s[0] == pytest.approx(27.4e-3, abs=0.05e-3)
    assert exc.at_speed(150.0, 20).durations_s[0] == pytest.approx(11.0e-3, abs=0.05e-3)


# ---------------------------------------------------------------------- 6. gradient
@pytest.mark.parametrize("motion", MOTIONS)
def test_gradient_matches_central_differences(thesis, motion):
    """Vibration part, per-insert (overlapping) durations and impulses, loading shape, 150 rpm."""
    mod, rpm = thesis.modal(motion), 150.0
    engine = SteadyEnergy(mod, 0.01, Excitation(pulse_s=LONG, impulse=IMPULSES, pulse_shape="loading",
                                                part="vibration"))
    rms, grad = engine.rms_and_gradient(ROW[None, :], rpm)
    assert rms[0] == pytest.approx(engine.rms(ROW, rpm), rel=1e-13)
    fd = _central_differences(lambda rows: engine.rms_batch(rows, rpm, validate=False), ROW)
    assert np.max(np.abs(grad[0] - fd)) < 1e-6 * np.max(np.abs(grad))


def test_gradient_follows_the_callers_insert_order(thesis):
    """An unsorted row with its per-insert values permuted alike: same energy, the permuted gradient, and the
    central differences of that row taken in the caller's order."""
    mod, rpm = thesis.modal("lateral"), 150.0
    perm = np.array([3, 0, 5, 1, 4, 2])

    def engine(p):
        exc = Excitation(pulse_s=tuple(np.array(LONG)[p]), impulse=tuple(np.array(IMPULSES)[p]), pulse_shape="loading",
                         part="vibration")
        return SteadyEnergy(mod, 0.01, exc)
    ref_rms, ref_grad = engine(np.arange(6)).rms_and_gradient(ROW[None, :], rpm)
    shuffled = engine(perm)
    rms, grad = shuffled.rms_and_gradient(ROW[perm][None, :], rpm)
    assert rms[0] == pytest.approx(ref_rms[0], rel=1e-12)
    assert shuffled.rms(ROW[perm], rpm) == pytest.approx(ref_rms[0], rel=1e-12)
    np.testing.assert_allclose(grad[0], ref_grad[0][perm], rtol=0, atol=1e-10 * np.max(np.abs(ref_grad)))
    fd = _central_differences(lambda rows: shuffled.rms_batch(rows, rpm, validate=False), ROW[perm])
    assert np.max(np.abs(grad[0] - fd)) < 1e-6 * np.max(np.abs(grad))


# ---------------------------------------------------------------------- 7. build-up from rest
@pytest.mark.parametrize("part", ["total", "vibration"])
def test_build_up_tends_to_the_steady_state_at_the_slowest_modes_rate(thesis, part):
    """5 % damping: the last of 200 revolutions within 1e-6 of the steady RMS; the error's envelope decays as
    exp(-zeta omega_1 t), the slowest mode's (lateral, omega_1 = 9.0 rad/s)."""
    mod, rpm = thesis.modal("lateral"), 150.0
    engine = SteadyEnergy(mod, 0.05, Excitation(pulse_s=LONG, impulse=IMPULSES, pulse_shape="loading", part=part))
    bu = engine.build_up(ROW_WRAP, rpm, revolutions=200)
    steady = engine.rms(ROW_WRAP, rpm)
    assert bu.steady_rms == steady
    err = np.abs(bu.rms / steady - 1.0)
    assert err[-1] < 1e-6
    starts = np.arange(60, 186, 7)
    envelope = np.array([err[i:i + 7].max() for i in starts])
    slope = np.polyfit(starts, np.log(envelope), 1)[0]           # per revolution
    assert slope == pytest.approx(-engine.sigma[0] * bu.period_s, rel=0.1)


@pytest.mark.parametrize("motion", MOTIONS)
def test_build_up_matches_a_simulation_from_rest(thesis, motion):
    """The first two revolutions from rest against lsim from rest under the same pulses.

    The row starts striking at its first insert's angle with the string at rest and undeflected; the last
    insert's pulse runs into the second revolution (in the first, nothing carries over from before). For
    ``part="vibration"`` the energy is that of the motion about the static deflection under the mean force.
    """
    mod, rpm, steps = thesis.modal(motion), 150.0, 20000
    ss = state_space(mod, 0.01)
    T = cone_period_s(rpm)
    t = np.linspace(0.0, 2 * T, 2 * steps + 1)
    starts = np.concatenate([ROW_WRAP, ROW_WRAP + 360.0]) / 360.0 * T
    x = _lsim_states(ss, _half_sine_train(t, starts, LONG * 2, IMPULSES * 2), t)
    for part, static in (("total", 0.0), ("vibration", _static_deflection(mod, ss, sum(IMPULSES) / T))):
        E = _energy(ss, x, static)
        bu = SteadyEnergy(mod, 0.01, Excitation(pulse_s=LONG, impulse=IMPULSES, part=part)).build_up(
            ROW_WRAP, rpm, revolutions=3)
        for r in range(2):
            sl = slice(r * steps, (r + 1) * steps + 1)
            assert bu.rms[r] == pytest.approx(np.sqrt(np.trapezoid(E[sl]**2, t[sl]) / T), rel=1e-5)
            assert bu.mean[r] == pytest.approx(np.trapezoid(E[sl], t[sl]) / T, rel=1e-5)


# ---------------------------------------------------------------------- 8. the pulse shapes
@pytest.mark.parametrize("shape", [Loading(), Loading(peak_fraction=0.7, unload_ratio=0.4), HalfSine()],
                         ids=["loading", "loading-0.7-0.4", "half-sine"])
def test_pulse_shape_area_continuity_and_spectrum(shape):
    d = 0.02
    support = shape.support_s(d)
    t = np.linspace(0.0, support, 400001)
    f = shape.force(t, d)
    assert np.trapezoid(f, t) == pytest.approx(1.0, rel=1e-9)                           # unit impulse
    assert shape.spectrum(0.0, d) == pytest.approx(1.0, abs=1e-13)
    for w in (50.0, 400.0, 3000.0):
        direct = np.trapezoid(f * np.exp(-1j * w * t), t)
        assert abs(shape.spectrum(w, d) - direct) < 1e-8
    assert np.abs(shape.force(np.array([0.0]), d)[0]) < 1e-12                           # starts from zero
    assert np.abs(shape.force(np.array([support * (1 - 1e-12)]), d)[0]) < 1e-8 / d     # ends at zero
    if isinstance(shape, Loading):
        tr = shape.peak_fraction * d
        tf = shape.unload_ratio * tr
        assert support == pytest.approx(tr + tf, rel=1e-14)
        peak = np.pi / (2.0 * (tr + tf))
        eps = 1e-9 * d
        left, at, right = shape.force(np.array([tr - eps, tr, tr + eps]), d)
        assert left == pytest.approx(peak, rel=1e-12)                                    # continuous at the peak
        assert at == pytest.approx(peak, rel=1e-12)
        assert right == pytest.approx(peak, rel=1e-12)
        h = 1e-4 * tr                                                                    # and C1: flat there
        slope_in = (peak - shape.force(np.array([tr - h]), d)[0]) / h
        slope_out = (shape.force(np.array([tr + h]), d)[0] - peak) / h
        assert abs(slope_in) < 1e-3 * peak / tr and abs(slope_out) < 1e-3 * peak / tf
        assert t[np.argmax(f)] == pytest.approx(tr, abs=2 * support / 400000)          # the peak at t_r


def test_a_negative_mean_square_is_reported_not_clipped_in_silence():
    """sqrt(integral / T) where the integral of E^2 is >= 0; a negative one (rounding) warns and gives 0 J."""
    import warnings
    from bitlab.vibration.steady import rms_from_square_integral
    assert rms_from_square_integral(np.array([8.0, 18.0]), 2.0).tolist() == [2.0, 3.0]
    with pytest.warns(RuntimeWarning, match=r"negative in 1 of 2 row\(s\), down to -2e-30 J\^2"):
        rms = rms_from_square_integral(np.array([-4e-30, 18.0]), 2.0)
    assert rms.tolist() == [0.0, 3.0] and not np.isnan(rms).any()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rms_from_square_integral(np.zeros(3), 1.0)         # zero is E = 0, not rounding: no warning
