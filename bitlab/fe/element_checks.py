"""Checks of the element matrices and of the axial-force effect (thesis sections 3.3-3.5; notebook 03).

* :func:`lateral_element_matrices` and :func:`lateral_element_text`: eqs. 3-1 and 3-2 of one element;
* :func:`rigid_body_checks`: symmetry and the rigid motions a free beam element must allow;
* :func:`rod_element_text`: the torsional and axial rod elements (eqs. 3-4 to 3-8);
* :func:`pinned_beam_table`: FE against the closed form of a pinned beam under axial force (section 3.3);
* :func:`axial_load_table`: the lateral frequencies of the thesis model under compression, none, tension.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from . import analytic
from . import elements as el
from .drillstring import Drillstring, Segment
from .models import LENGTH_M, STABILISER_DEPTHS_M, WOB_COMPRESSION_N

__all__ = ["BEAM_DOF_LABELS", "axial_load_table", "lateral_element_matrices", "lateral_element_text",
           "matrix_text", "pinned_beam_table", "rigid_body_checks", "rod_element_text"]

#: DOF order of a beam element, eqs. 3-1, 3-2.
BEAM_DOF_LABELS = ("v1", "theta1", "v2", "theta2")


def lateral_element_matrices(segment: Segment):
    """Stiffness (eq. 3-1, with the geometric stiffness of ``segment.axial_force_n``) and mass (eq. 3-2,
    with rotary inertia) of one element of ``segment``.

    Parameters
    ----------
    segment : bitlab.Segment
        The segment.

    Returns
    -------
    tuple of numpy.ndarray
        ``(K, M)``, 4 x 4 in N/m, N, N m and kg, kg m, kg m^2 for DOFs :data:`BEAM_DOF_LABELS`.
    """
    le, mat = segment.element_length_m, segment.material
    k = el.beam_stiffness(le, mat.youngs_modulus_pa * segment.second_moment_m4, segment.axial_force_n)
    m = el.beam_mass(le, mat.density_kgm3 * segment.area_m2 * le, mat.density_kgm3 * segment.second_moment_m4)
    return k, m


def matrix_text(matrix, labels=BEAM_DOF_LABELS) -> str:
    """A matrix as a labelled text table, every entry in ``% .5e`` format.

    Parameters
    ----------
    matrix : numpy.ndarray
        Array, n x n
    labels : sequence of str
        Row and column labels.
    """
    return pd.DataFrame(matrix, index=list(labels), columns=list(labels)).map(lambda x: f"{x: .5e}").to_string()


def lateral_element_text(segment: Segment) -> str:
    """K (eq. 3-1) and M (eq. 3-2) of one element of ``segment`` as text, with their units.

    Parameters
    ----------
    segment : Segment
        The segment whose element is written out.
    """
    k, m = lateral_element_matrices(segment)
    return (f"K (eq. 3-1), N/m, N, N m:\n{matrix_text(k)}\n\n"
            f"M (eq. 3-2), kg, kg m, kg m^2:\n{matrix_text(m)}")


def rigid_body_checks(segment: Segment, element_mass_kg: float = 100.0) -> dict:
    """Symmetry and rigid-body checks of one beam element of ``segment``.

    Parameters
    ----------
    segment : bitlab.Segment
        The segment.
    element_mass_kg : float
        Mass (kg) of the test element whose translational mass (eq. 3-2) a rigid translation must see.

    Returns
    -------
    dict
        ``symmetric_k``, ``symmetric_m`` (bool); ``zero_eigenvalues`` of the elastic K (of 4, expected 2);
        ``translation``, ``rotation``: max |K u| / max |K| (-) for the rigid translation [1, 0, 1, 0] and
        rotation [-l/2, 1, l/2, 1]; ``rigid_mass_kg``: u^T M_t u for the translation (kg).
    """
    le = segment.element_length_m
    k, m = lateral_element_matrices(segment)
    k_el = el.beam_elastic_stiffness(le, segment.material.youngs_modulus_pa * segment.second_moment_m4)
    trans = np.array([1.0, 0.0, 1.0, 0.0])
    rot = np.array([-le / 2, 1.0, le / 2, 1.0])
    eig = np.linalg.eigvalsh(k_el)
    scale = np.abs(k_el).max()
    return {"symmetric_k": bool(np.allclose(k, k.T)), "symmetric_m": bool(np.allclose(m, m.T)),
            "zero_eigenvalues": int(np.sum(np.abs(eig) < 1e-9 * eig.max())),
            "translation": float(np.abs(k_el @ trans).max() / scale),
            "rotation": float(np.abs(k_el @ rot).max() / scale),
            "rigid_mass_kg": float(trans @ el.beam_translational_mass(le, element_mass_kg) @ trans)}


def rod_element_text(segment: Segment) -> str:
    """The torsional (eqs. 3-4, 3-5) and axial (eqs. 3-7, 3-8) rod elements of ``segment``, as text.

    One line each: k11, k12 (N m/rad or N/m), m11, m12 (kg m^2 or kg) and whether the rigid motion
    [1, 1] meets zero force.

    Parameters
    ----------
    segment : Segment
        The segment whose elements are written out.
    """
    le, mat = segment.element_length_m, segment.material
    lines = []
    for name, k, m in [("torsional (N m/rad, kg m^2)", el.torsional_stiffness(le, mat.shear_modulus_pa, segment.polar_moment_m4),
                        el.torsional_mass(le, mat.density_kgm3, segment.polar_moment_m4)),
                       ("axial (N/m, kg)", el.axial_stiffness(le, mat.youngs_modulus_pa, segment.area_m2),
                        el.axial_mass(le, mat.density_kgm3, segment.area_m2))]:
        lines.append(f"{name}: k11 = {k[0, 0]:.6e}, k12 = {k[0, 1]:.6e}, m11 = {m[0, 0]:.6e}, m12 = {m[0, 1]:.6e}; "
                     f"rigid mode has zero force: {bool(np.all(k @ np.ones(2) == 0))}")
    return "\n".join(lines)


def pinned_beam_table(segment: Segment, forces_n=(-1e5, -1e4, 0.0, 1e4, 1e5), n_elements: int = 32,
                      length_m: float = LENGTH_M) -> pd.DataFrame:
    """FE lateral frequencies of a pinned-pinned beam under axial force against the closed form (section 3.3).

    Parameters
    ----------
    segment : bitlab.Segment
        Gives the tube and the material.
    forces_n : tuple of float
        Axial forces P (N, tension positive).
    n_elements : int
        Elements of the FE beam.
    length_m : float
        Beam length (m), default the thesis model's 38.4 m.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``P (N)``: exact and FE f1 and f3 (Hz, 5 decimals) and the largest relative difference
        of the first three modes (text, 1 significant digit).
    """
    a, i, mat = segment.area_m2, segment.second_moment_m4, segment.material
    rows = []
    for p in forces_n:
        exact = analytic.pinned_beam_frequencies_hz(length_m, mat.youngs_modulus_pa * i, mat.density_kgm3 * a, p,
                                                    np.sqrt(i / a), 3)
        beam = Segment(length_m, segment.outer_diameter_m, segment.inner_diameter_m, n_elements, mat, p)
        fe = Drillstring((beam,), (length_m,), top="pinned").natural_frequencies("lateral")[:3]
        rows.append({"P (N)": p, "exact f1 (Hz)": round(exact[0], 5), "FE f1 (Hz)": round(fe[0], 5),
                     "exact f3 (Hz)": round(exact[2], 5), "FE f3 (Hz)": round(fe[2], 5),
                     "max rel. diff": f"{np.abs(fe / exact - 1).max():.1e}"})
    return pd.DataFrame(rows).set_index("P (N)")


def axial_load_table(segment: Segment, force_n: float = -WOB_COMPRESSION_N, n_modes: int = 5) -> pd.DataFrame:
    """The first lateral frequencies (Hz, 4 decimals) of the thesis model under compression, no load and
    tension of ``force_n`` (section 3.3).

    Parameters
    ----------
    segment : bitlab.Segment
        The thesis model's collar segment (its own axial force is replaced).
    force_n : float
        Magnitude of the axial force (N), default the thesis's 10 kN weight on bit.
    n_modes : int
        Modes listed.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``mode`` (1-based), columns ``compression 10 kN (Hz)``, ``no load (Hz)``, ``tension 10 kN (Hz)``.
    """
    kn = f"{force_n / 1e3:g} kN"
    cols = {}
    for label, p in ((f"compression {kn} (Hz)", -force_n), ("no load (Hz)", 0.0), (f"tension {kn} (Hz)", force_n)):
        s = Drillstring((replace(segment, axial_force_n=p + 0.0),), STABILISER_DEPTHS_M)
        cols[label] = s.natural_frequencies("lateral")[:n_modes].round(4)
    return pd.DataFrame(cols, index=pd.Index(range(1, n_modes + 1), name="mode"))
