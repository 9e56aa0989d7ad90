"""Half-sine contact pulses (bitlab.pulse), the reduced evaluation (bitlab.reduced), the contact
duration and bit body (bitlab.contact), and the mesh convergence they give (bitlab.convergence)."""
import dataclasses

import numpy as np
import pytest

import bitlab
from bitlab.vibration.contact import (ASSUMED_PENETRATION_M, DEFAULT_PULSE_S, bit_body, bit_body_estimates, bit_diameter_m,
                            contact_duration_s, with_bit_body)
from bitlab.vibration.energy import energy_model, energy_rms, energy_rms_batch
from bitlab.vibration.steady import SteadyEnergy
from bitlab.vibration.strikes import Excitation
from bitlab.vibration.excitation import cone_period_s, even_row
from bitlab.patterns.objective import RowObjective
from bitlab.patterns.search import optimise_row
from bitlab.runs.parameters import optimisation_parameters
from bitlab.vibration.pulse_shape import half_sine_spectrum, pulse_force
from bitlab.vibration.pulse_reference import steady_rms_pulse_state_space

UNEVEN6 = np.array([0.0, 57.0, 121.0, 185.0, 248.0, 306.0])   # Table 6-2, 60 rpm column
MODES = ["lateral", "axial", "torsional"]


# ---------------------------------------------------------------------- exact closed form
@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("pulse_s, rpm", [(1e-3, 60.0),     # short, separate pulses
                                          (0.1, 60.0),      # neighbours overlap (gaps 0.08-0.11 s)
                                          (0.25, 60.0)])    # T = 0.5 s: two to three pulses at a time
def test_pulse_closed_form_matches_state_space_reference(thesis, mode, pulse_s, rpm):
    """Closed form against the physical state space with the pulse as an exact forcing oscillator."""
    mod = thesis.modal(mode)
    e = SteadyEnergy(mod, 0.01, Excitation(pulse_s=pulse_s))
    rms_ref, mean_ref = steady_rms_pulse_state_space(mod, UNEVEN6, rpm, pulse_s, panels_per_oscillation=1.0)
    assert e.rms(UNEVEN6, rpm) == pytest.approx(rms_ref, rel=1e-6)
    assert e.mean(UNEVEN6, rpm) == pytest.approx(mean_ref, rel=1e-6)


def test_pulse_of_one_revolution_matches_reference(thesis):
    """pulse_s equal to the cone period (the longest allowed): each pulse ends as its next one starts."""
    mod = thesis.modal("torsional")
    T = cone_period_s(90.0)
    e = SteadyEnergy(mod, 0.01, Excitation(pulse_s=T))
    rms_ref, _ = steady_rms_pulse_state_space(mod, UNEVEN6, 90.0, T, panels_per_oscillation=1.0)
    assert e.rms(UNEVEN6, 90.0) == pytest.approx(rms_ref, rel=1e-6)


@pytest.mark.parametrize("mode", MODES)
def test_short_pulse_tends_to_the_point_impulse(thesis, mode):
    point = SteadyEnergy(thesis.modal(mode), 0.01).rms(UNEVEN6, 60.0)
    errs = [abs(SteadyEnergy(thesis.modal(mode), 0.01, Excitation(pulse_s=d)).rms(UNEVEN6, 60.0) / point - 1) for d in (1e-5, 1e-6, 1e-7)]
    assert errs[-1] < 1e-5
    assert errs[-1] < errs[0]


def test_single_pulse_area_and_spectrum():
    d = 2e-3
    t = np.linspace(0, d, 20001)
    f = pulse_force(t, d)
    assert np.trapezoid(f, t) == pytest.approx(1.0, rel=1e-7)
    # |F| at omega from direct quadrature of the pulse
    for w in (0.0, 300.0, np.pi / d, 5000.0):
        direct = abs(np.trapezoid(f * np.exp(-1j * w * t), t))
        assert half_sine_spectrum(w, d) == pytest.approx(direct, rel=1e-6, abs=1e-9)


def test_static_correction_is_the_quasi_static_energy_of_a_high_mode():
    """One high mode alone: its exact energy is the quasi-static f^2 phi^2 / (2 omega^2) to (Omega / omega)^2."""
    s = bitlab.thesis_drillstring(64)
    mod = s.modal("axial")
    top = dataclasses.replace(mod, omega=mod.omega[-1:], shapes=mod.shapes[:, -1:])
    d, row, rpm = 5e-3, UNEVEN6, 60.0
    T = cone_period_s(rpm)
    t = np.linspace(0, T, 400001)[:-1]
    force = sum(pulse_force((t - a / 360 * T) % T, d) for a in row)
    phi, w = top.shapes[top.bit_dof, 0], top.omega[0]
    static = 0.5 * phi**2 / w**2 * np.sqrt(np.mean(force**4))
    exact = SteadyEnergy(top, 0.01, Excitation(pulse_s=d)).rms(row, rpm)
    assert exact == pytest.approx(static, rel=10 * (np.pi / d / w) ** 2 + 1e-5)


def test_energy_scales_with_impulse_squared(thesis):
    a = SteadyEnergy(thesis.modal("axial"), 0.01, Excitation(pulse_s=2e-3, impulse=1.0)).rms(UNEVEN6, 60.0)
    b = SteadyEnergy(thesis.modal("axial"), 0.01, Excitation(pulse_s=2e-3, impulse=3.0)).rms(UNEVEN6, 60.0)
    assert b == pytest.approx(9 * a, rel=1e-12)


def test_rotation_invariance_and_batch(thesis):
    e = SteadyEnergy(thesis.modal("lateral"), 0.01, Excitation(pulse_s=0.03))
    r0 = e.rms(UNEVEN6, 90.0)
    assert e.rms(np.sort((UNEVEN6 + 77.0) % 360.0), 90.0) == pytest.approx(r0, rel=1e-10)
    rng = np.random.default_rng(3)
    batch = np.sort(rng.uniform(0, 360, size=(5, 6)), axis=1)
    assert np.allclose(e.rms_batch(batch, 90.0), [e.rms(r, 90.0) for r in batch], rtol=1e-12)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("pulse_s", [1e-3, 0.06])
def test_pulse_gradient_matches_central_differences(thesis, mode, pulse_s):
    e = SteadyEnergy(thesis.modal(mode), 0.01, Excitation(pulse_s=pulse_s))
    rng = np.random.default_rng(11)
    rows = np.sort(rng.uniform(0, 360, (2, 6)), axis=1)
    rms, grad = e.rms_and_gradient(rows, 90.0)
    assert np.allclose(rms, e.rms_batch(rows, 90.0), rtol=1e-12)
    h = 1e-3                                  # degrees; fourth-order central differences
    fd = np.empty_like(grad)
    for k in range(rows.shape[1]):
        vals = []
        for step in (2 * h, h, -h, -2 * h):
            r = rows.copy()
            r[:, k] += step
            vals.append(e.rms_batch(r, 90.0))
        fd[:, k] = (-vals[0] + 8 * vals[1] - 8 * vals[2] + vals[3]) / (12 * h)
    assert np.abs(grad - fd).max() <= 1e-6 * np.abs(fd).max()


def test_pulse_s_zero_keeps_every_point_impulse_number(thesis):
    """The default pulse_s = 0 is the thesis's point impulse on the same engine: the same numbers bit for bit."""
    ref = SteadyEnergy(thesis.modal("axial"), 0.01).rms(even_row(20), 150.0)
    assert energy_rms(thesis, "axial", even_row(20), 150.0) == ref
    assert energy_rms(thesis, "axial", even_row(20), 150.0, pulse_s=0.0) == ref
    assert energy_model(thesis, "axial", 0.01).excitation.point_impulse


def test_public_calls_with_a_pulse(thesis):
    e = SteadyEnergy(thesis.modal("lateral"), 0.01, Excitation(pulse_s=4e-3))
    assert energy_rms(thesis, "lateral", UNEVEN6, 90.0, pulse_s=4e-3) == pytest.approx(e.rms(UNEVEN6, 90.0), rel=1e-12)
    rows = np.stack([UNEVEN6, even_row(6)])
    assert np.allclose(energy_rms_batch(thesis, "lateral", rows, 90.0, pulse_s=4e-3), e.rms_batch(rows, 90.0),
                       rtol=1e-12)


# ---------------------------------------------------------------------- validation table
BAD_PULSES = [(-1e-3, "pulse_s"), (float("nan"), "pulse_s"), (float("inf"), "pulse_s"), (1j, "pulse_s"),
              ("1ms", "pulse_s"), (True, "pulse_s"), (0.3, "longer than one cone revolution")]   # T = 0.2 s at 150 rpm
BAD_TOLERANCES = [0.0, 0.1, -1e-6, 0.5, float("nan"), "1e-6"]


@pytest.mark.parametrize("pulse_s, match", BAD_PULSES)
def test_bad_pulse_s_refused_everywhere(thesis, pulse_s, match):
    calls = [lambda: energy_rms(thesis, "axial", even_row(6), 150.0, pulse_s=pulse_s),
             lambda: energy_rms_batch(thesis, "axial", even_row(6)[None], 150.0, pulse_s=pulse_s),
             lambda: optimise_row(thesis, "axial", 6, 150.0, pulse_s=pulse_s, budget="quick"),
             lambda: optimise_row(thesis, "axial", 6, [60.0, 150.0], pulse_s=pulse_s, budget="quick"),
             lambda: optimisation_parameters(rpm=150.0, pulse_s=pulse_s)]
    if match == "pulse_s":
        calls.append(lambda: SteadyEnergy(thesis.modal("axial"), 0.01, Excitation(pulse_s=pulse_s)))
    for call in calls:
        with pytest.raises(ValueError, match=match):
            call()


@pytest.mark.parametrize("tolerance", BAD_TOLERANCES)
def test_bad_tolerance_refused(thesis, tolerance):
    with pytest.raises(ValueError, match="tolerance"):
        energy_rms(thesis, "axial", even_row(6), 150.0, pulse_s=1e-3, tolerance=tolerance)
    with pytest.raises(ValueError, match="tolerance"):
        energy_rms(thesis, "axial", even_row(6), 150.0, tolerance=tolerance)
    with pytest.raises(ValueError, match="tolerance"):
        RowObjective(thesis, "axial", 6, 150.0, pulse_s=1e-3, tolerance=tolerance)
    with pytest.raises(ValueError, match="tolerance"):
        SteadyEnergy(thesis.modal("axial"), 0.01, Excitation(pulse_s=1e-3), tolerance)


def test_cli_pulse_option(capsys):
    from bitlab.runs.cli import main
    with pytest.raises(SystemExit) as exc:
        main(["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "150", "--pulse-s", "-1"])
    assert exc.value.code == 2
    assert "--pulse-s" in capsys.readouterr().err
    assert main(["optimise", "--motion", "torsional", "--inserts", "3", "--rpm", "150", "--pulse-s", "0.004",
                 "--method", "polish", "--budget", "quick", "--json"]) == 0
    out = capsys.readouterr().out
    assert '"pulse_s": 0.004' in out


def test_cli_converged_model_option(capsys):
    """``--elements`` optimises on a refined thesis string; bad counts refused."""
    import json
    from bitlab.runs.cli import main
    for bad, words in (("100", "--elements = 100 must be a multiple of 16"), ("2048", "--elements = 2048")):
        with pytest.raises(SystemExit) as exc:
            main(["optimise", "--motion", "axial", "--inserts", "6", "--rpm", "150", "--elements", bad])
        assert exc.value.code == 2 and words in capsys.readouterr().err
    assert main(["optimise", "--motion", "axial", "--inserts", "4", "--rpm", "150", "--elements", "64",
                 "--pulse-s", "0.004", "--method", "polish", "--budget", "quick", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["elements"] == 64 and out["motion"] == "axial"
    refined = bitlab.thesis_drillstring(64)
    assert out["even_energy_j"] == pytest.approx(energy_rms(refined, "axial", even_row(4), 150.0, pulse_s=0.004),
                                                 rel=1e-9)
    assert out["energy_j"] == pytest.approx(energy_rms(refined, "axial", out["angles_deg"], 150.0, pulse_s=0.004),
                                            rel=1e-9)


# ---------------------------------------------------------------------- reduced evaluation
@pytest.mark.parametrize("mode, pulse_s", [("lateral", DEFAULT_PULSE_S), ("lateral", 3e-3),
                                           ("axial", DEFAULT_PULSE_S), ("torsional", DEFAULT_PULSE_S),
                                           ("torsional", 5e-3)])
def test_reduced_matches_full_exact_on_random_rows(mode, pulse_s):
    s = bitlab.thesis_drillstring(64)
    mod = s.modal(mode)
    red = SteadyEnergy(mod, 0.01, Excitation(pulse_s=pulse_s), 1e-6)
    full = SteadyEnergy(mod, 0.01, Excitation(pulse_s=pulse_s))
    rng = np.random.default_rng(2024)
    for n, rpm in ((20, 150.0), (6, 90.0)):
        rows = np.concatenate([even_row(n)[None], np.sort(rng.uniform(0, 360, (6, n)), axis=1)])
        assert np.abs(red.rms_batch(rows, rpm) / full.rms_batch(rows, rpm) - 1).max() <= 1e-6
        m = red.modes_kept(rpm, n)
        assert m <= mod.n_modes
        # the gradient of the reduced model is the exact gradient of the model it evaluates
        v, g = red.rms_and_gradient(rows[:2], rpm)
        v2, g2 = red.with_modes(m).rms_and_gradient(rows[:2], rpm)
        assert np.array_equal(v, v2) and np.array_equal(g, g2)
    if mode == "lateral":
        assert red.modes_kept(150.0, 20) < mod.n_modes    # the 126-mode lateral model is reduced


def test_static_correction_beats_plain_truncation():
    s = bitlab.thesis_drillstring(64)
    mod = s.modal("lateral")
    full = SteadyEnergy(mod, 0.01, Excitation(pulse_s=5e-3)).rms(UNEVEN6, 60.0)
    red = SteadyEnergy(mod, 0.01, Excitation(pulse_s=5e-3), 1e-6)
    with_corr = red.with_modes(60).rms(UNEVEN6, 60.0)
    plain = SteadyEnergy(mod.truncated(60), 0.01, Excitation(pulse_s=5e-3)).rms(UNEVEN6, 60.0)
    assert abs(with_corr / full - 1) < abs(plain / full - 1) / 10


def test_optimiser_uses_the_reduced_model_for_a_pulse_on_a_fine_mesh():
    s = bitlab.thesis_drillstring(64)
    obj = RowObjective(s, "lateral", 6, 90.0, pulse_s=DEFAULT_PULSE_S)
    assert obj.model.modes_kept(90.0, 6) < s.modal("lateral").n_modes
    assert RowObjective(s, "lateral", 6, 90.0).model.excitation.point_impulse
    exact = RowObjective(s, "lateral", 6, 90.0, pulse_s=DEFAULT_PULSE_S, tolerance=None).model
    assert exact.tolerance is None and exact.modes_kept(90.0, 6) == s.modal("lateral").n_modes


# ---------------------------------------------------------------------- contact duration and bit body
def test_default_contact_duration_from_the_geometry():
    r = bit_diameter_m() / 4.0                         # row radius at cone-to-bit ratio 2
    alpha = np.arccos(1 - ASSUMED_PENETRATION_M / r)
    omega_cone = 2 * np.pi * 2 * 110.0 / 60.0
    assert DEFAULT_PULSE_S == pytest.approx(2 * alpha / omega_cone, rel=1e-12)
    assert 0.010 < DEFAULT_PULSE_S < 0.020                      # about 15 ms
    assert contact_duration_s(220.0) == pytest.approx(DEFAULT_PULSE_S / 2, rel=1e-12)   # inverse in speed
    # small-angle form: 2 sqrt(2 delta / r) / omega
    assert DEFAULT_PULSE_S == pytest.approx(2 * np.sqrt(2 * ASSUMED_PENETRATION_M / r) / omega_cone, rel=5e-3)
    with pytest.raises(ValueError, match="penetration_m"):
        contact_duration_s(110.0, penetration_m=0.2)


def test_bit_body_estimate_and_its_effect(thesis):
    est = bit_body_estimates()
    m, L = est["mass"][0], est["length"][0]
    R = bit_diameter_m() / 2
    assert est["polar_inertia"][0] == pytest.approx(m * R**2 / 2, rel=0.01)
    assert est["transverse_inertia"][0] == pytest.approx(m * (R**2 / 4 + L**2 / 12), rel=0.01)
    # the cross-check of the basis column: half-solid steel cylinder
    assert 0.5 * 7833 * np.pi / 4 * (2 * R) ** 2 * L == pytest.approx(m, rel=0.1)
    body = bit_body(thesis)
    assert body.depth_m == pytest.approx(thesis.length_m)
    heavy = with_bit_body(thesis)
    for mode in MODES:
        a0, a1 = thesis.matrices(mode), heavy.matrices(mode)
        dM = a1.M - a0.M
        assert dM[a0.bit_dof, a0.bit_dof] == pytest.approx(
            {"lateral": m, "axial": m, "torsional": est["polar_inertia"][0]}[mode])
        assert heavy.natural_frequencies(mode)[0] < thesis.natural_frequencies(mode)[0]


# ---------------------------------------------------------------------- mesh convergence (issue 10)
@pytest.mark.parametrize("mode", MODES)
def test_mesh_convergence_under_the_default_pulse(mode):
    """From 256 to 512 elements, with the default pulse: even-row energy within 1 %, the optimum's
    reduction within 1 percentage point; the point impulse's even-row energy drifts by more."""
    from bitlab.thesis.convergence import energy_mesh_convergence
    t = energy_mesh_convergence(mode, (256, 512), n_inserts=6, rpm=150.0, tolerance=1e-4)
    change = t["even_pulse_j"].iloc[1] / t["even_pulse_j"].iloc[0] - 1
    assert abs(change) < 0.01
    assert abs(t["reduction_pulse_pct"].iloc[1] - t["reduction_pulse_pct"].iloc[0]) < 1.0
    point_change = t["even_point_j"].iloc[1] / t["even_point_j"].iloc[0] - 1
    assert abs(point_change) > 3 * abs(change)


def test_sweep_validates_pulse_s_for_notebook_05():
    from bitlab.runs.sweep import resolve_notebook, validate_runs
    nb = resolve_notebook("05")
    validate_runs(nb, [{"pulse_s": 0.005, "rpm": 150.0}])
    with pytest.raises(ValueError, match="pulse_s"):
        validate_runs(nb, [{"pulse_s": -0.005}])
    with pytest.raises(ValueError, match="longer than one cone revolution"):
        validate_runs(nb, [{"pulse_s": 0.5, "rpm": 150.0}])


def test_sweep_task_passes_pulse_s():
    from bitlab.runs.sweep import sweep
    t = sweep("optimise", {"motion": ["torsional"], "n_inserts": [3], "rpm": [150.0], "method": ["polish"],
                           "budget": ["quick"], "pulse_s": [0.0, 0.004]})
    assert len(t) == 2
    r0, r1 = t.sort_values("pulse_s")["even_energy_j"].to_numpy()
    assert r0 == pytest.approx(energy_rms(bitlab.thesis_drillstring(), "torsional", even_row(3), 150.0), rel=1e-12)
    assert r1 == pytest.approx(energy_rms(bitlab.thesis_drillstring(), "torsional", even_row(3), 150.0, pulse_s=0.004),
                               rel=1e-12)


def test_pulse_sensitivity_zero_duration_is_the_point_impulse(thesis):
    from bitlab.thesis.convergence import pulse_sensitivity
    t = pulse_sensitivity(thesis, "torsional", 4, 90.0, [0.0, 2e-3])
    point = optimise_row(thesis, "torsional", 4, 90.0, method="polish", budget="quick")
    assert t["reduction_pct"].iloc[0] == pytest.approx(point.reduction_pct, abs=1e-9)
    assert t["even_energy_j"].iloc[1] == pytest.approx(
        energy_rms(thesis, "torsional", even_row(4), 90.0, pulse_s=2e-3), rel=1e-12)
