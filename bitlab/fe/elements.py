"""Finite-element matrices of one drillstring element (thesis chapter 3).

Each function returns a symmetric ``numpy`` array in SI units for one element of
length ``length_m``. Degree-of-freedom order:

* lateral beam: ``[v1, theta1, v2, theta2]`` (lateral displacement in m, slope in rad);
* torsional rod: ``[phi1, phi2]`` (twist angle in rad);
* axial rod: ``[u1, u2]`` (axial displacement in m).

References
----------
Przemieniecki, J. S. (1968). *Theory of Matrix Structural Analysis*. McGraw-Hill.
Chevallier, A. M. (2000). *Nonlinear stochastic drilling vibrations*. PhD thesis, Rice University.
"""
from __future__ import annotations

import numpy as np

from ..checks import check_nonnegative, check_positive, check_real

__all__ = ["added_mass_total", "axial_mass", "axial_stiffness", "beam_elastic_stiffness",
           "beam_geometric_stiffness", "beam_mass", "beam_rotary_inertia_mass", "beam_stiffness",
           "beam_translational_mass", "rod_mass", "rod_stiffness", "torsional_mass", "torsional_stiffness",
           "tube_area", "tube_polar_moment", "tube_second_moment"]


def beam_elastic_stiffness(length_m: float, ei_nm2: float) -> np.ndarray:
    """Euler-Bernoulli bending stiffness, the ``EI`` part of eq. (3-1).

    Parameters
    ----------
    length_m : float
        Element length l_e (m)
    ei_nm2 : float
        Bending rigidity E I_z (N m^2)
    """
    l = check_positive("length_m", length_m)
    ei = check_positive("ei_nm2", ei_nm2)
    return ei / l**3 * np.array([
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ])


def _second_order_matrix(l: float) -> np.ndarray:
    """The matrix shared by the geometric stiffness and the rotary inertia, times l:
    both are (scalar / l) * this (Przemieniecki 1968)."""
    return np.array([
        [6.0 / 5.0, l / 10.0, -6.0 / 5.0, l / 10.0],
        [l / 10.0, 2.0 * l * l / 15.0, -l / 10.0, -l * l / 30.0],
        [-6.0 / 5.0, -l / 10.0, 6.0 / 5.0, -l / 10.0],
        [l / 10.0, -l * l / 30.0, -l / 10.0, 2.0 * l * l / 15.0],
    ])


def beam_geometric_stiffness(length_m: float, axial_force_n: float) -> np.ndarray:
    """Geometric (axial-load) stiffness, the ``P`` part of eq. (3-1).

    ``axial_force_n`` is P in newtons, positive in tension: tension stiffens the
    string, compression (P < 0, e.g. weight on bit) softens it.

    Parameters
    ----------
    length_m : float
        Element length l_e (m), > 0.
    axial_force_n : float
        Constant axial force P (N), tension positive.
    """
    l = check_positive("length_m", length_m)
    p = check_real("axial_force_n", axial_force_n)
    return p / l * _second_order_matrix(l)


def beam_stiffness(length_m: float, ei_nm2: float, axial_force_n: float = 0.0) -> np.ndarray:
    """Lateral beam stiffness with a constant axial force, eq. (3-1) (N/m, N, N m).

    Parameters
    ----------
    length_m : float
        Element length l_e (m), > 0.
    ei_nm2 : float
        Bending rigidity E I_z (N m^2), > 0.
    axial_force_n : float, default 0
        Constant axial force P (N), tension positive, compression (weight on bit) negative.
    """
    return beam_elastic_stiffness(length_m, ei_nm2) + beam_geometric_stiffness(length_m, axial_force_n)


def beam_translational_mass(length_m: float, total_mass_kg: float) -> np.ndarray:
    """Consistent translational mass, the ``M_t`` part of eq. (3-2) (kg, kg m, kg m^2).

    Parameters
    ----------
    length_m : float
        Element length l_e (m), > 0.
    total_mass_kg : float
        Element mass M_t of eq. (3-3) (kg), > 0: steel plus fluid added mass.
    """
    l = check_positive("length_m", length_m)
    m = check_positive("total_mass_kg", total_mass_kg)
    return m / 420.0 * np.array([
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ])


def beam_rotary_inertia_mass(length_m: float, rho_i_kgm: float) -> np.ndarray:
    """Rotary-inertia mass, the ``rho I_z`` part of eq. (3-2).

    ``rho_i_kgm`` is density times the second moment of area, rho I_z (kg m).

    Parameters
    ----------
    length_m : float
        Element length l_e (m), > 0.
    rho_i_kgm : float
        Density times second moment of area, rho I_z (kg m), >= 0.
    """
    l = check_positive("length_m", length_m)
    r = check_nonnegative("rho_i_kgm", rho_i_kgm)
    return r / l * _second_order_matrix(l)


def beam_mass(length_m: float, total_mass_kg: float, rho_i_kgm: float = 0.0) -> np.ndarray:
    """Lateral beam consistent mass with rotary inertia, eq. (3-2).

    ``total_mass_kg`` is M_t of eq. (3-3): the steel plus any fluid added mass.

    Parameters
    ----------
    length_m : float
        Element length l_e (m), > 0.
    total_mass_kg : float
        Element mass M_t of eq. (3-3) (kg), > 0.
    rho_i_kgm : float, default 0
        Rotary inertia rho I_z (kg m), >= 0; 0 drops the rotary-inertia term.
    """
    return beam_translational_mass(length_m, total_mass_kg) + beam_rotary_inertia_mass(length_m, rho_i_kgm)


def added_mass_total(steel_mass_kg: float, inner_fluid_mass_kg: float = 0.0,
                     displaced_fluid_mass_kg: float = 0.0, added_mass_coefficient: float = 0.0) -> float:
    """Total element mass with drilling-fluid added mass, eq. (3-3): M_t = M + M_i + C_m M_o (kg).

    Parameters
    ----------
    steel_mass_kg : float
        Steel mass of the element M (kg), > 0.
    inner_fluid_mass_kg : float, default 0
        Mass of the fluid inside the pipe M_i (kg), >= 0.
    displaced_fluid_mass_kg : float, default 0
        Mass of the fluid displaced by the pipe M_o (kg), >= 0.
    added_mass_coefficient : float, default 0
        Added-mass coefficient C_m (dimensionless), >= 0.
    """
    m = check_positive("steel_mass_kg", steel_mass_kg)
    mi = check_nonnegative("inner_fluid_mass_kg", inner_fluid_mass_kg)
    mo = check_nonnegative("displaced_fluid_mass_kg", displaced_fluid_mass_kg)
    cm = check_nonnegative("added_mass_coefficient", added_mass_coefficient)
    return m + mi + cm * mo


def rod_stiffness(length_m: float, rigidity: float) -> np.ndarray:
    """Two-node rod stiffness ``(rigidity / l) [[1, -1], [-1, 1]]``.

    Torsion, eq. (3-4): rigidity = G J (N m^2), result in N m / rad.
    Axial, eq. (3-7): rigidity = E A (N), result in N / m.

    Parameters
    ----------
    length_m : float
        Element length l (m), > 0.
    rigidity : float
        G J (N m^2) for torsion, eq. (3-4), or E A (N) for axial motion, eq. (3-7); > 0.
    """
    l = check_positive("length_m", length_m)
    k = check_positive("rigidity", rigidity)
    return k / l * np.array([[1.0, -1.0], [-1.0, 1.0]])


def rod_mass(length_m: float, inertia_per_length: float) -> np.ndarray:
    """Two-node consistent rod mass ``(mu l / 6) [[2, 1], [1, 2]]``.

    Torsion, eq. (3-6): mu = rho J_x (kg m). Axial, eq. (3-8): mu = rho A (kg/m).

    Parameters
    ----------
    length_m : float
        Element length l (m), > 0.
    inertia_per_length : float
        mu = rho J_x (kg m) for torsion, eq. (3-6), or rho A (kg/m) for axial motion, eq. (3-8); > 0.
    """
    l = check_positive("length_m", length_m)
    mu = check_positive("inertia_per_length", inertia_per_length)
    return mu * l / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])


def torsional_stiffness(length_m: float, g_pa: float, polar_moment_m4: float) -> np.ndarray:
    """Torsional rod stiffness, eq. (3-4), with J from eq. (3-5) (N m / rad).

    Parameters
    ----------
    length_m : float
        Element length l (m), > 0.
    g_pa : float
        Shear modulus G (Pa), > 0.
    polar_moment_m4 : float
        Polar moment of area J, eq. (3-5) (m^4), > 0.
    """
    return rod_stiffness(length_m, check_positive("g_pa", g_pa) * check_positive("polar_moment_m4", polar_moment_m4))


def torsional_mass(length_m: float, rho_kgm3: float, polar_moment_m4: float) -> np.ndarray:
    """Torsional rod mass, eq. (3-6) (kg m^2).

    Parameters
    ----------
    length_m : float
        Element length l (m), > 0.
    rho_kgm3 : float
        Density rho (kg/m^3), > 0.
    polar_moment_m4 : float
        Polar moment of area J_x (m^4), > 0.
    """
    return rod_mass(length_m, check_positive("rho_kgm3", rho_kgm3) * check_positive("polar_moment_m4", polar_moment_m4))


def axial_stiffness(length_m: float, e_pa: float, area_m2: float) -> np.ndarray:
    """Axial rod stiffness, eq. (3-7) (N/m).

    Parameters
    ----------
    length_m : float
        Element length l (m), > 0.
    e_pa : float
        Young's modulus E (Pa), > 0.
    area_m2 : float
        Cross-section area A (m^2), > 0.
    """
    return rod_stiffness(length_m, check_positive("e_pa", e_pa) * check_positive("area_m2", area_m2))


def axial_mass(length_m: float, rho_kgm3: float, area_m2: float) -> np.ndarray:
    """Axial rod mass, eq. (3-8) (kg).

    Parameters
    ----------
    length_m : float
        Element length l (m), > 0.
    rho_kgm3 : float
        Density rho (kg/m^3), > 0.
    area_m2 : float
        Cross-section area A (m^2), > 0.
    """
    return rod_mass(length_m, check_positive("rho_kgm3", rho_kgm3) * check_positive("area_m2", area_m2))


def tube_area(outer_diameter_m: float, inner_diameter_m: float) -> float:
    """Cross-section area of a tube, A = pi (D^2 - d^2) / 4 (m^2).

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float
        Outer and inner diameters D, d (m); not checked.
    """
    return np.pi / 4.0 * (outer_diameter_m**2 - inner_diameter_m**2)


def tube_second_moment(outer_diameter_m: float, inner_diameter_m: float) -> float:
    """Second moment of area about a diameter, I = pi (D^4 - d^4) / 64 (m^4).

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float
        Outer and inner diameters D, d (m); not checked.
    """
    return np.pi / 64.0 * (outer_diameter_m**4 - inner_diameter_m**4)


def tube_polar_moment(outer_diameter_m: float, inner_diameter_m: float) -> float:
    """Polar moment of area, eq. (3-5): J = pi (r_o^4 - r_i^4) / 2 (m^4).

    (The thesis writes r_o, r_i and calls them diameters; J uses the radii.)

    Parameters
    ----------
    outer_diameter_m, inner_diameter_m : float
        Outer and inner diameters (m), not radii; not checked.
    """
    return np.pi / 32.0 * (outer_diameter_m**4 - inner_diameter_m**4)
