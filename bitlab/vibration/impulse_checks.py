"""Impulse responses checked against each other (thesis section 3.6; notebook 03).

* :func:`sdof_check`: a one-element axial rod is an SDOF system, so modal superposition must give
  eq. 3-10 exactly;
* :func:`resolved_impulse_energies`: the energies of the thesis model after a unit impulse at the bit,
  sampled finely enough for every mode (:func:`bitlab.vibration.figures.resolved_time_grid`).

The table of modal superposition against state space is :func:`bitlab.thesis.compare.impulse_method_table`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_int, check_positive
from ..defaults import DEFAULT_DAMPING_RATIO
from ..fe.drillstring import Drillstring, Segment
from .figures import resolved_time_grid
from .response import impulse_response_modal, sdof_impulse_response

__all__ = ["SDOFCheck", "resolved_impulse_energies", "sdof_check"]


@dataclass(frozen=True)
class SDOFCheck:
    """Eq. 3-10 against bitlab's modal superposition for a one-element axial rod.

    Parameters
    ----------
    t_s : numpy.ndarray
        Times, s.
    x_modal, x_sdof : numpy.ndarray
        Displacement of the free end per unit impulse, m per N s: by modes and by eq. 3-10.
    mass_kg, stiffness_npm : float
        The SDOF mass (kg) and stiffness (N/m).
    frequency_hz : float
        Its natural frequency f_n, Hz.
    damping_ratio : float
        Damping ratio zeta (-).
    """

    t_s: np.ndarray
    x_modal: np.ndarray
    x_sdof: np.ndarray
    mass_kg: float
    stiffness_npm: float
    frequency_hz: float
    damping_ratio: float

    @property
    def rel_error(self) -> float:
        """max |x_modal - x_sdof| / max |x_sdof| (-)."""
        return float(np.abs(self.x_modal - self.x_sdof).max() / np.abs(self.x_sdof).max())


def sdof_check(segment: Segment, damping_ratio: float = 0.05, duration_s: float = 0.01, points: int = 501) -> SDOFCheck:
    """Impulse response of one axial element of ``segment`` (fixed-free) by modes and by eq. 3-10.

    Parameters
    ----------
    segment : bitlab.Segment
        Gives the element length, tube and material.
    damping_ratio : float
        zeta (default 5 %).
    duration_s : float
        Length of the response (s).
    points : int
        Samples.

    Returns
    -------
    SDOFCheck
        The modal and the single-degree-of-freedom responses and their parameters.
    """
    one = Drillstring((Segment(segment.element_length_m, segment.outer_diameter_m, segment.inner_diameter_m, 1,
                               segment.material),))
    modal = one.modal("axial")
    t = np.linspace(0, check_positive("duration_s", duration_s), check_int("points", points, lo=2))
    x_modal = impulse_response_modal(modal, t, damping_ratio).x[:, 0]
    x_sdof = sdof_impulse_response(t, modal.M[0, 0], modal.K[0, 0], damping_ratio)
    return SDOFCheck(t, x_modal, x_sdof, float(modal.M[0, 0]), float(modal.K[0, 0]), float(modal.frequencies_hz[0]),
                     float(damping_ratio))


def resolved_impulse_energies(drillstring, damping_ratio: float = DEFAULT_DAMPING_RATIO,
                              durations_s=None):
    """Energies (J per (N s)^2) of each motion after a unit impulse at the bit, 20 samples per period of
    the highest mode (eqs. 3-20 to 3-22).

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    damping_ratio : float
        Modal damping ratio (default 1 %).
    durations_s : dict, optional
        Motion -> duration (s); default 0.5 s lateral, 0.05 s torsional and axial.

    Returns
    -------
    tuple of dict
        ``(responses, f_max_hz)``: motion -> :class:`bitlab.vibration.response.ImpulseResponse`, and
        motion -> highest natural frequency (Hz).
    """
    durations_s = durations_s or {"lateral": 0.5, "torsional": 0.05, "axial": 0.05}
    responses, f_max = {}, {}
    for motion, duration in durations_s.items():
        modal = drillstring.modal(motion)
        f_max[motion] = float(modal.frequencies_hz.max())
        responses[motion] = impulse_response_modal(modal, resolved_time_grid(f_max[motion], duration), damping_ratio)
    return responses, f_max
