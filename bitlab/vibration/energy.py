"""Exact periodic vibratory energy of a drillstring under a cone row's impulse train.

This is the thesis's objective (sections 5.3 and 5.5): the RMS, over one cone
revolution, of the total energy E(t) = KE + PE (eqs. 3-20..3-22) in the
steady-state response to a row of unit impulses at the bit (section 4.5).

The public calls: :func:`energy_model` (the cached model of a drillstring and a motion), :func:`energy_rms`
and :func:`energy_rms_batch`. The closed form of the point impulses (the method, without time stepping) is
:class:`bitlab.vibration.periodic.PeriodicEnergy`, re-exported here; half-sine pulses are
:mod:`bitlab.vibration.pulse` and :mod:`bitlab.vibration.reduced`.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..defaults import DEFAULT_DAMPING_RATIO, MOTIONS
from .damping import as_damping
from .excitation import (DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_MIN_GAP_DEG, check_operating_point, validate_row,
                         validate_rows)
from ..checks import check_choice, check_real, renamed_keywords
from .curves import BuildUp, EnergyCurve
from .periodic import PeriodicEnergy
from .pulse import PulseEnergy, check_pulse_s
from .reduction import change_pct, cross_speed_changes_pct, reduction_pct
from .reduced import DEFAULT_TOLERANCE, ReducedPulseEnergy, check_pulse_and_tolerance, check_tolerance

__all__ = ["BuildUp", "EnergyCurve", "MODES", "PeriodicEnergy", "change_pct", "cross_speed_changes_pct",
           "damping_key", "energy_model", "energy_rms", "energy_rms_batch", "reduction_pct"]   # PeriodicEnergy: .periodic

MODES = MOTIONS  #: the motions an energy model is built for (alias of :data:`bitlab.defaults.MOTIONS`)


@renamed_keywords(string="drillstring", mode="motion")
def energy_model(drillstring, motion: str, damping=DEFAULT_DAMPING_RATIO, impulse: float = 1.0, pulse_s: float = 0.0,
                 tolerance=None):
    """Cached energy model for a drillstring and a motion (lateral, axial or torsional).

    ``pulse_s = 0`` (default): the thesis's point impulses, :class:`PeriodicEnergy` (exact).
    ``pulse_s > 0``: half-sine contact pulses of that duration (s), :class:`bitlab.vibration.pulse.PulseEnergy`
    (exact) when ``tolerance`` is None, else :class:`bitlab.vibration.reduced.ReducedPulseEnergy` with that
    relative RMS tolerance (exact itself for models of up to 48 modes).

    Parameters
    ----------
    drillstring : :class:`bitlab.Drillstring`
        The string whose modes are used (old keyword ``string=`` warns).
    motion : {"lateral", "axial", "torsional"}
        The motion modelled (old keyword ``mode=`` warns).
    damping : float or damping model
        Modal damping ratio in (0, 1) (default 0.01) or a model of :mod:`bitlab.vibration.damping`.
    impulse : float
        Impulse per insert (N s or N m s; default 1, the thesis's unit impulse, eq. 4-2).
    pulse_s : float
        Contact duration of the half-sine pulse (s); 0 = point impulse.
    tolerance : float or None
        Relative RMS error allowed to the reduced pulse evaluation; None = exact.

    Returns
    -------
    PeriodicEnergy, PulseEnergy or ReducedPulseEnergy
        One model per distinct argument tuple (cached, however the arguments were passed).
    """
    return _cached_energy_model(drillstring, motion, damping, impulse, pulse_s, tolerance)


@lru_cache(maxsize=128)
def _cached_energy_model(drillstring, motion, damping, impulse, pulse_s, tolerance):
    """:func:`energy_model` on positional arguments (one cache key per model)."""
    check_choice("motion", motion, MODES)
    d = check_pulse_s(pulse_s)
    if tolerance is not None:
        check_tolerance(tolerance)
    modal = drillstring.modal(motion)
    if d == 0.0:
        return PeriodicEnergy(modal, damping, impulse)
    if tolerance is None:
        return PulseEnergy(modal, damping, d, impulse)
    return ReducedPulseEnergy(modal, damping, d, tolerance, impulse)


def damping_key(damping_ratio):
    """A hashable damping argument: a ratio in (0, 1) as a float, or a damping model (for the model cache)."""
    if isinstance(damping_ratio, (int, float)) and not isinstance(damping_ratio, bool):
        return float(check_real("damping_ratio", damping_ratio, lo=0.0, hi=1.0, lo_open=True, hi_open=True))
    return as_damping(damping_ratio)


def _checked_model(drillstring, motion, damping_ratio, pulse_s, tolerance, rpm, cone_to_bit_ratio):
    """The cached energy model of the public calls: point impulses, or pulses of a checked duration."""
    d = check_pulse_and_tolerance(pulse_s, tolerance, rpm, cone_to_bit_ratio)
    if d == 0.0:
        return energy_model(drillstring, motion, damping_key(damping_ratio))
    return energy_model(drillstring, motion, damping_key(damping_ratio), 1.0, d, tolerance)


@renamed_keywords(string="drillstring", mode="motion")
def energy_rms(drillstring, motion: str, angles_deg, rpm: float, damping_ratio=DEFAULT_DAMPING_RATIO,
               cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
               min_gap_deg: float = 0.0, *, pulse_s: float = 0.0,
               tolerance=DEFAULT_TOLERANCE) -> float:
    """Steady-state RMS of total vibratory energy (J) of ``drillstring`` in ``motion`` (old keywords ``string=``, ``mode=`` warn).

    Parameters
    ----------
    drillstring : :class:`bitlab.Drillstring`, e.g. ``bitlab.thesis_drillstring()``
    motion : ``"lateral"``, ``"axial"`` or ``"torsional"``
    angles_deg : insert angles of one cone row (degrees, in [0, 360))
    rpm : bit speed (rev/min), > 0
    damping_ratio : modal damping ratio in (0, 1) (default 1 %, section 5.5) or a damping model
    cone_to_bit_ratio : cone revolutions per bit revolution (default 2, see :mod:`bitlab.vibration.excitation`)
    min_gap_deg : minimum cyclic gap to enforce when validating the row (default 0: any
        distinct angles; the optimisers use 9 degrees)
    pulse_s : contact duration of each insert's half-sine pulse (s), in [0, one cone revolution];
        0 (default) is the thesis's point impulse (:mod:`bitlab.vibration.pulse`)
    tolerance : relative error of the RMS energy allowed to the reduced evaluation of large models
        under a pulse (:mod:`bitlab.vibration.reduced`), in (0, 0.1), default 1e-6; None: exact. Point
        impulses are always evaluated exactly.

    Examples
    --------
    >>> import bitlab
    >>> s = bitlab.thesis_drillstring()
    >>> round(bitlab.energy_rms(s, "axial", bitlab.even_row(20), 150.0), 5)
    0.02126
    """
    check_operating_point(drillstring, motion, rpm, cone_to_bit_ratio)
    a = validate_row(angles_deg, min_gap_deg)
    model = _checked_model(drillstring, motion, damping_ratio, pulse_s, tolerance, rpm, cone_to_bit_ratio)
    return model.rms(a, rpm, cone_to_bit_ratio)


@renamed_keywords(string="drillstring", mode="motion")
def energy_rms_batch(drillstring, motion: str, patterns_deg, rpm: float, damping_ratio=DEFAULT_DAMPING_RATIO,
                     cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                     min_gap_deg: float = 0.0, *, pulse_s: float = 0.0,
                     tolerance=DEFAULT_TOLERANCE) -> np.ndarray:
    """:func:`energy_rms` for many rows at once (``patterns_deg`` of shape (B, N)); returns (B,) J.

    Parameters
    ----------
    drillstring, motion, rpm, damping_ratio, cone_to_bit_ratio, min_gap_deg, pulse_s, tolerance
        As for :func:`energy_rms`.
    patterns_deg : array_like
        Rows of insert angles, degrees, shape (B, N).
    """
    check_operating_point(drillstring, motion, rpm, cone_to_bit_ratio)
    p = validate_rows(patterns_deg, min_gap_deg)
    model = _checked_model(drillstring, motion, damping_ratio, pulse_s, tolerance, rpm, cone_to_bit_ratio)
    return model.rms_batch(p, rpm, cone_to_bit_ratio, validate=False)
