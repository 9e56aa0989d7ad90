"""Diagnostics of the chapter-6 reproduction (notebook 06): time stepping.

Why a published reduction does not reproduce: :func:`time_stepped_reduction` (what a time-stepped simulation
with a coarse step would have reported).
"""
from __future__ import annotations

import numpy as np

from ..defaults import DEFAULT_DAMPING_RATIO
from ..fe.models import thesis_drillstring
from ..vibration.reduction import reduction_pct
from ..vibration.excitation import DEFAULT_CONE_TO_BIT_RATIO, even_row

__all__ = ["time_stepped_reduction"]


def time_stepped_reduction(case: Case, angles, dt: float, revolutions: int = 40, damping_ratio: float = DEFAULT_DAMPING_RATIO,
                           cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> float:
    """Reduction (%) against the even row as a time-stepped simulation with step ``dt`` would report it
    (``scipy.signal.lsim`` from rest, impulses on the nearest sample, RMS of the last revolution).

    Parameters
    ----------
    case : Case
        The chapter-6 case.
    angles : array_like
        The row, degrees.
    dt : float
        Time step of the simulation, s.
    revolutions : int
        Cone revolutions simulated from rest.
    damping_ratio : float
        Modal damping ratio (default 0.01).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, eq. 4-1).
    """
    from ..vibration.time_domain import rms_lsim

    modal = thesis_drillstring().modal(case.motion)
    e = np.mean([rms_lsim(modal, angles, r, damping_ratio, cone_to_bit_ratio, dt, revolutions)[0] for r in case.rpms])
    e0 = np.mean([rms_lsim(modal, even_row(case.n_inserts), r, damping_ratio, cone_to_bit_ratio, dt, revolutions)[0]
                  for r in case.rpms])
    return float(reduction_pct(e, e0))

