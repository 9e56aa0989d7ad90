"""Closed-form solutions that check the finite-element model.

* fixed-free rods (axial, torsional): f_k = (2k - 1) c / (4 L), c = sqrt(E/rho) or sqrt(G/rho);
* the one-element estimate of eqs. (6-1)..(6-4): f = sqrt(3 E / rho) / (2 pi L);
* a clamped-free (cantilever) Euler-Bernoulli beam: f_k = (beta_k L)^2 sqrt(EI / (rho A L^4)) / (2 pi)
  with 1 + cos(beta L) cosh(beta L) = 0;
* a pinned-pinned Rayleigh beam (rotary inertia) under a constant axial force P
  (tension positive): omega_k^2 = (EI b^4 + P b^2) / (rho A (1 + r^2 b^2)), b = k pi / L, r^2 = I / A.

All in SI; frequencies in Hz.
"""
from __future__ import annotations

import numpy as np
import scipy.optimize

from ..checks import check_int, check_positive, check_real

__all__ = ["cantilever_beta_l", "cantilever_frequencies_hz", "FREQUENCY_ERROR_FLOOR", "FREQUENCY_ROUNDOFF_SCATTER",
           "observed_order", "one_element_rod_estimate_hz", "pinned_beam_frequencies_hz",
           "rod_fixed_free_frequencies_hz"]

#: How far the thesis string's relative frequency errors move from one OpenBLAS kernel or thread count to
#: another (measured: the 32- to 128-element lateral errors against the 512-element mesh under the default,
#: SandyBridge, Prescott and Nehalem kernels and two threads): the eigen-solve's round-off, because the
#: lateral stiffness spans about ten orders of magnitude. Mode 2 at 128 elements ranges from 5e-9 to 6e-8, mode 2
#: at 64 elements from 3.3e-7 to 3.8e-7.
FREQUENCY_ROUNDOFF_SCATTER = 5e-8
#: Relative frequency errors at or below this (20 times :data:`FREQUENCY_ROUNDOFF_SCATTER`) are left out of
#: order fits: they are round-off, not discretisation error.
FREQUENCY_ERROR_FLOOR = 1e-6


def rod_fixed_free_frequencies_hz(length_m: float, modulus_pa: float, density_kgm3: float, n: int = 5) -> np.ndarray:
    """Exact fixed-free rod frequencies (2k - 1) c / (4 L), k = 1..n (Hz).

    Parameters
    ----------
    length_m : float
        Rod length L (m), > 0.
    modulus_pa : float
        Young's modulus E (axial) or shear modulus G (torsion) (Pa), > 0.
    density_kgm3 : float
        Density rho (kg/m^3), > 0.
    n : int, default 5
        Number of frequencies, >= 1.
    """
    L = check_positive("length_m", length_m)
    c = np.sqrt(check_positive("modulus_pa", modulus_pa) / check_positive("density_kgm3", density_kgm3))
    k = np.arange(1, check_int("n", n, lo=1) + 1)
    return (2 * k - 1) * c / (4 * L)


def one_element_rod_estimate_hz(length_m: float, modulus_pa: float, density_kgm3: float) -> float:
    """Eqs. (6-1)/(6-3): sqrt(k_e / m_e) with k_e = E/l and m_e = rho l / 3, in Hz (eqs. 6-2, 6-4).

    Parameters
    ----------
    length_m : float
        Rod length L (m), > 0.
    modulus_pa : float
        Young's modulus E (or shear modulus G for torsion) (Pa); not checked.
    density_kgm3 : float
        Density rho (kg/m^3); not checked.
    """
    L = check_positive("length_m", length_m)
    return float(np.sqrt(3 * modulus_pa / density_kgm3) / (2 * np.pi * L))


def cantilever_beta_l(n: int = 5) -> np.ndarray:
    """Roots beta_k L of 1 + cos(x) cosh(x) = 0 (1.8751, 4.6941, 7.8548, ...).

    Parameters
    ----------
    n : int, default 5
        Number of roots, the lowest first.
    """
    n = check_int("n", n, lo=1)
    f = lambda x: 1.0 + np.cos(x) * np.cosh(x)
    # 1 + cos x cosh x changes sign between (k-1) pi and k pi, where cos x = +-1
    return np.array([scipy.optimize.brentq(f, (k - 1) * np.pi, k * np.pi, xtol=1e-14) for k in range(1, n + 1)])


def cantilever_frequencies_hz(length_m: float, ei_nm2: float, mass_per_length_kgm: float, n: int = 5) -> np.ndarray:
    """Clamped-free Euler-Bernoulli beam frequencies (Hz), no axial load or rotary inertia.

    Parameters
    ----------
    length_m : float
        Beam length L (m), > 0.
    ei_nm2 : float
        Bending rigidity E I (N m^2), > 0.
    mass_per_length_kgm : float
        Mass per unit length rho A (kg/m), > 0.
    n : int, default 5
        Number of frequencies, >= 1.
    """
    L = check_positive("length_m", length_m)
    ei = check_positive("ei_nm2", ei_nm2)
    m = check_positive("mass_per_length_kgm", mass_per_length_kgm)
    bl = cantilever_beta_l(n)
    return bl**2 * np.sqrt(ei / (m * L**4)) / (2 * np.pi)


def pinned_beam_frequencies_hz(length_m: float, ei_nm2: float, mass_per_length_kgm: float,
                               axial_force_n: float = 0.0, radius_of_gyration_m: float = 0.0,
                               n: int = 5) -> np.ndarray:
    """Pinned-pinned Rayleigh beam under axial force P (tension positive), Hz.

    ``radius_of_gyration_m`` r = sqrt(I/A) adds rotary inertia (0: Euler-Bernoulli).

    Parameters
    ----------
    length_m : float
        Beam length L (m), > 0.
    ei_nm2 : float
        Bending rigidity E I (N m^2), > 0.
    mass_per_length_kgm : float
        Mass per unit length rho A (kg/m), > 0.
    axial_force_n : float, default 0
        Axial force P (N), tension positive; must stay above the Euler buckling load.
    radius_of_gyration_m : float, default 0
        r = sqrt(I/A) (m), >= 0.
    n : int, default 5
        Number of frequencies, >= 1.
    """
    L = check_positive("length_m", length_m)
    ei = check_positive("ei_nm2", ei_nm2)
    m = check_positive("mass_per_length_kgm", mass_per_length_kgm)
    p = check_real("axial_force_n", axial_force_n)
    r = check_real("radius_of_gyration_m", radius_of_gyration_m, lo=0.0)
    b = np.arange(1, check_int("n", n, lo=1) + 1) * np.pi / L
    w2 = (ei * b**4 + p * b**2) / (m * (1 + r**2 * b**2))
    if np.any(w2 <= 0):
        raise ValueError(f"axial_force_n = {p!r} is beyond the Euler buckling load {-ei * (np.pi / L) ** 2:.6g} N")
    return np.sqrt(w2) / (2 * np.pi)


def observed_order(h, errors) -> float:
    """Convergence order p of errors ~ C h^p, from a least-squares fit in log-log.

    Parameters
    ----------
    h : array_like
        Mesh sizes (any consistent unit, e.g. m or 1/elements), positive.
    errors : array_like
        Errors at those sizes (same length, >= 2 values, nonzero; their absolute value is used).
    """
    h = np.asarray(h, dtype=float)
    e = np.abs(np.asarray(errors, dtype=float))
    if h.shape != e.shape or h.size < 2 or np.any(h <= 0) or np.any(e <= 0):
        raise ValueError("h and errors must be equal-length arrays (>= 2) of positive numbers")
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])
