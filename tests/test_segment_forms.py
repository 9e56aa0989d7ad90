"""The closed-form segment integrals (bitlab.vibration.segments.SegmentForms) against a direct quadrature of E(t)^2.

E(t) is built here from the modal coordinates themselves (homogeneous phasors plus the forced terms of each slot),
not from the forms' exponent coefficients, and integrated by Gauss-Legendre; the forms merge the terms of equal
exponent (a constant slot's lambda +- j0) and restrict the quadratic form to the slots a segment has active.
"""
import numpy as np
import pytest

import bitlab
from bitlab.vibration.segments import SegmentForms


def _modal_energy(omega, sigma, omega_d, phi, slots, x, S, s):
    """E(s) = sum_i (q_i'^2 + omega_i^2 q_i^2) / 2 from the modal coordinates, for one segment state (x, S)."""
    lam = -sigma + 1j * omega_d
    pi = phi[None, :] / (2.0 * (omega**2 - slots[:, None]**2 + 2j * sigma * slots[:, None]))     # (C, n)
    hom = x[None, :] * np.exp(lam[None, :] * s[:, None])                                        # (nodes, n)
    forced = np.einsum("c,cn,tc->tn", S, pi, np.exp(1j * slots[None, :] * s[:, None]))
    forced_rate = np.einsum("c,cn,tc->tn", S * 1j * slots, pi, np.exp(1j * slots[None, :] * s[:, None]))
    q = 2.0 * (hom + forced).real
    qd = 2.0 * (lam[None, :] * hom + forced_rate).real
    return 0.5 * (qd**2 + omega**2 * q**2).sum(axis=1)


@pytest.mark.parametrize("known_length", [False, True])
@pytest.mark.parametrize("active", [(True, True), (False, True), (True, False), (False, False)])
def test_segment_integral_matches_quadrature_of_the_modal_energy(active, known_length):
    engine = bitlab.SteadyEnergy(bitlab.thesis_drillstring().modal("axial"), 0.01)
    m = 12
    omega, sigma, omega_d, phi = engine.omega[:m], engine.sigma[:m], engine.omega_d[:m], engine.phi[:m]
    slots = np.array([2.0 * np.pi / 0.01, 0.0])               # a 5 ms half-sine's frequency and the constant force
    tau = 0.0123
    # a segment of a known length (a pulse piece's) is integrated on nodes where that is cheaper than the form
    forms = SegmentForms(omega, sigma, omega_d, phi, slots, lengths=(tau,) if known_length else ())
    # 2 lambda_i, lambda_i + j Omega, lambda_i - j Omega, lambda_i (lambda_i +- j0 merged), 2 j Omega, j Omega
    # (j Omega + j0 and j Omega - j0 merged) and 0: 4 m + 3 exponents instead of 5 m + 4
    assert forms.Mc == 4 * m + 3
    rng = np.random.default_rng(7)
    x = (rng.normal(size=m) + 1j * rng.normal(size=m)) * 1e-4
    S = np.where(active, [300.0 - 200.0j, -250.0], 0.0).astype(complex)
    value = forms.square_integrals(x[None, :], S[None, :], np.array([tau]))[0][0]
    nodes, weights = np.polynomial.legendre.leggauss(400)
    s = 0.5 * tau * (nodes + 1.0)
    e = _modal_energy(omega, sigma, omega_d, phi, slots, x, S, s)
    assert value == pytest.approx(0.5 * tau * np.sum(weights * e**2), rel=1e-11)
    by_nodes = [plan for plan in forms.quadratic["nodes"].values() if plan is not None]
    if known_length and all(active):           # both slots: the nodes (about 60) are cheaper than the form (115)
        assert len(by_nodes) == 1 and by_nodes[0][2].size < 115
    grad_val, gx, gS, e_end2 = forms.square_integrals(x[None, :], S[None, :], np.array([tau]), grad=True)
    assert grad_val[0] == pytest.approx(value, rel=1e-12)
    assert e_end2[0] == pytest.approx(_modal_energy(omega, sigma, omega_d, phi, slots, x, S, np.array([tau]))[0]**2,
                                      rel=1e-11)
    # the Wirtinger derivative dF = 2 Re(gx dx) against central differences of the quadrature
    def quad(xx):
        return 0.5 * tau * np.sum(weights * _modal_energy(omega, sigma, omega_d, phi, slots, xx, S, s)**2)
    h = 1e-9
    for k in (0, 5, m - 1):
        for step, part in ((h, 2.0 * gx[0, k].real), (1j * h, -2.0 * gx[0, k].imag)):
            dx = np.zeros(m, dtype=complex)
            dx[k] = step
            assert (quad(x + dx) - quad(x - dx)) / (2 * h) == pytest.approx(part, rel=1e-6, abs=1e-9 * abs(gx).max())


@pytest.mark.parametrize("zeta", [0.01, 0.95, 0.999])
def test_known_length_on_nodes_holds_for_heavy_damping_and_its_slot_derivative(zeta):
    """The node count follows |exponent| (decay included), so a heavily damped mode is integrated as accurately;
    dF/dS against central differences of the direct quadrature."""
    engine = bitlab.SteadyEnergy(bitlab.thesis_drillstring().modal("axial"), zeta)
    m = 16
    omega, sigma, omega_d, phi = engine.omega[:m], engine.sigma[:m], engine.omega_d[:m], engine.phi[:m]
    slots = np.array([2.0 * np.pi / 0.01, 0.0])
    tau = 0.0123
    forms = SegmentForms(omega, sigma, omega_d, phi, slots, lengths=(tau,))
    rng = np.random.default_rng(11)
    x = (rng.normal(size=m) + 1j * rng.normal(size=m)) * 1e-4
    S = np.array([300.0 - 200.0j, -250.0])
    value, gx, gS, _ = forms.square_integrals(x[None, :], S[None, :], np.array([tau]), grad=True)
    assert any(plan is not None for plan in forms.quadratic["nodes"].values())       # the nodes path was taken
    nodes, weights = np.polynomial.legendre.leggauss(600)
    s = 0.5 * tau * (nodes + 1.0)

    def quad(SS):
        return 0.5 * tau * np.sum(weights * _modal_energy(omega, sigma, omega_d, phi, slots, x, SS, s)**2)
    assert value[0] == pytest.approx(quad(S), rel=1e-11)
    h = 1e-2          # F is a quartic in S (|S| ~ 300): central differences exact to (h / |S|)^2, round-off 1e-16 F / h
    for c in range(2):
        for step, part in ((h, 2.0 * gS[0, c].real), (1j * h, -2.0 * gS[0, c].imag)):
            dS = np.zeros(2, dtype=complex)
            dS[c] = step
            assert (quad(S + dS) - quad(S - dS)) / (2 * h) == pytest.approx(part, rel=1e-7, abs=1e-12 * value[0] / h)
