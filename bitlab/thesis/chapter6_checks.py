"""Diagnostics of the chapter-6 reproduction (notebook 06): time stepping and optimiser histories.

Why a published reduction does not reproduce: :func:`time_stepped_reduction` (what a time-stepped simulation
with a coarse step would have reported); how the searches compare: :func:`optimiser_histories` (best reduction
against evaluations). Re-exported by :mod:`bitlab.thesis.chapter6`.
"""
from __future__ import annotations

import numpy as np

from ..defaults import DEFAULT_DAMPING_RATIO
from ..fe.models import thesis_drillstring
from ..patterns.search import optimise_row
from ..vibration.energy import reduction_pct
from ..vibration.excitation import DEFAULT_CONE_TO_BIT_RATIO, even_row

__all__ = ["optimiser_histories", "time_stepped_reduction"]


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


def optimiser_histories(case: Case, methods=("ga", "de", "polish"), seeds=(0, 1, 2), budget: str = "quick"):
    """Best reduction (%) versus objective evaluations for each method and seed: {(method, seed): (evals, reduction)}.

    Parameters
    ----------
    case : Case
        The chapter-6 case.
    methods : sequence of str
        Methods of :func:`bitlab.optimise_row`.
    seeds : sequence of int
        Seeds per method.
    budget : str
        Budget of :func:`bitlab.optimise_row`.
    """
    out = {}
    for method in methods:
        for seed in seeds:
            r = optimise_row(thesis_drillstring(), case.motion, case.n_inserts, list(case.rpms), method=method,
                             seed=seed, budget=budget, announce_cost=False)
            ev = np.array([h[0] for h in r.history], dtype=float)
            best = np.array([h[1] for h in r.history])
            out[(method, seed)] = (ev, reduction_pct(best, r.even_energy_j))
    return out
