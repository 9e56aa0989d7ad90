"""Result shapes of the energy-against-time calculations: a sampled energy curve and a build-up from rest."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["BuildUp", "EnergyCurve"]


@dataclass(frozen=True)
class EnergyCurve:
    """Total energy sampled on ``t`` (s): ``energy`` (J). ``period_s`` is the cone period.

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    energy : numpy.ndarray
        Total energy at each time, J.
    period_s : float
        The cone period, s.
    """

    t: np.ndarray
    energy: np.ndarray
    period_s: float


@dataclass(frozen=True)
class BuildUp:
    """Per-revolution RMS and mean of the total energy from rest (J).

    ``t_end[r]`` is the end time of revolution r (s); ``rms[r]``, ``mean[r]`` are the
    RMS and mean of E over that revolution; ``steady_rms`` is the exact limit.

    Parameters
    ----------
    t_end : numpy.ndarray
        End time of each revolution, s.
    rms : numpy.ndarray
        RMS of the energy over each revolution, J.
    mean : numpy.ndarray
        Mean of the energy over each revolution, J.
    steady_rms : float
        The exact steady-state limit of ``rms``, J.
    period_s : float
        The cone period, s.
    """

    t_end: np.ndarray
    rms: np.ndarray
    mean: np.ndarray
    steady_rms: float
    period_s: float

    def revolutions_to_within(self, rel_tol: float) -> int:
        """First revolution (1-based count) after which the RMS stays within ``rel_tol`` of steady state.

        Parameters
        ----------
        rel_tol : float
            Relative tolerance on the RMS, e.g. 0.01.
        """
        err = np.abs(self.rms / self.steady_rms - 1.0)
        bad = np.flatnonzero(err > rel_tol)
        return int(bad[-1] + 2) if bad.size else 1
