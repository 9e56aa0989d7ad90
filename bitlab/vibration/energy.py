"""The public calls of the steady-state energy of a drillstring under a cone row.

This is the thesis's objective (sections 5.3 and 5.5): the RMS, over one cone revolution, of the energy
E(t) = KE + PE (eqs. 3-20..3-22) in the steady-state response to the load a row of inserts delivers at the
bit (section 4.5). :func:`energy_model` is the cached engine (:class:`bitlab.vibration.steady.SteadyEnergy`)
of a drillstring, a motion and an :class:`bitlab.vibration.strikes.Excitation`; :func:`energy_rms` and
:func:`energy_rms_batch` evaluate rows, with every input checked before any work.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..defaults import DEFAULT_DAMPING_RATIO, MOTIONS
from .damping import as_damping, check_damping_ratio
from .excitation import (DEFAULT_CONE_TO_BIT_RATIO, check_operating_point, validate_row,
                         validate_rows)
from ..checks import check_choice
from .reduced import DEFAULT_TOLERANCE, check_tolerance
from .steady import SteadyEnergy
from .strikes import POINT_IMPULSE, Excitation

__all__ = ["damping_key", "energy_model", "energy_rms", "energy_rms_batch", "excitation_of", "BATCH_ROWS"]

def excitation_of(excitation=None, *, impulse=1.0, pulse_s=0.0, pulse_shape="half-sine", part="total") -> Excitation:
    """The :class:`Excitation` of the public calls: ``excitation`` itself, or one made of the four keywords.

    Parameters
    ----------
    excitation : Excitation, optional
        A complete excitation (then the four keywords must keep their defaults).
    impulse, pulse_s, pulse_shape, part
        As for :class:`bitlab.vibration.strikes.Excitation`.
    """
    if excitation is None:
        if _is_default(impulse, 1.0) and _is_default(pulse_s, 0.0) and pulse_shape == "half-sine" and part == "total":
            return POINT_IMPULSE
        return Excitation(impulse=impulse, pulse_s=pulse_s, pulse_shape=pulse_shape, part=part)
    if not isinstance(excitation, Excitation):
        raise TypeError(f"excitation = {excitation!r} is not a bitlab.Excitation; allowed: None or an Excitation")
    given = {k: v for k, v in dict(impulse=impulse, pulse_s=pulse_s, pulse_shape=pulse_shape, part=part).items()
             if not (v == {"impulse": 1.0, "pulse_s": 0.0, "pulse_shape": "half-sine", "part": "total"}[k]
                     if isinstance(v, (int, float, str)) else False)}
    if given:
        raise ValueError(f"excitation is given together with {sorted(given)}; allowed: one or the other")
    return excitation


def _is_default(value, default: float) -> bool:
    """True for a plain number equal to ``default`` (not a bool, a sequence or a string)."""
    return type(value) in (int, float) and value == default


def energy_model(drillstring, motion: str, damping=DEFAULT_DAMPING_RATIO, impulse=1.0, pulse_s=0.0,
                 tolerance=None, *, pulse_shape="half-sine", part="total", excitation=None) -> SteadyEnergy:
    """Cached steady-state energy engine for a drillstring, a motion (lateral, axial or torsional) and an excitation.

    Parameters
    ----------
    drillstring : :class:`bitlab.Drillstring`
        The string whose modes are used.
    motion : {"lateral", "axial", "torsional"}
        The motion modelled.
    damping : float or damping model
        Modal damping ratio in [1e-6, 0.999] (default 0.01; :data:`bitlab.vibration.damping.DAMPING_RATIO_RANGE`)
        or a model of :mod:`bitlab.vibration.damping`.
    impulse : float or sequence of float
        Impulse per insert (N s or N m s; default 1, the thesis's unit impulse, eq. 4-2), or one per insert.
    pulse_s : float, sequence of float or "arc"
        Contact duration (s); 0 = point impulse; one per insert; "arc" = the contact arc at each speed.
    tolerance : float or None
        Relative RMS error allowed to the reduced evaluation of large models under a pulse; None = exact.
    pulse_shape : {"half-sine", "loading"}
        The pulse shape (:mod:`bitlab.vibration.pulse_shape`).
    part : {"total", "vibration"}
        The energy counted (:mod:`bitlab.vibration.strikes`).
    excitation : Excitation, optional
        All of impulse, pulse_s, pulse_shape and part at once.

    Returns
    -------
    SteadyEnergy
        One engine per distinct argument tuple (cached, however the arguments were passed).
    """
    exc = excitation_of(excitation, impulse=impulse, pulse_s=pulse_s, pulse_shape=pulse_shape, part=part)
    return _cached_energy_model(drillstring, motion, damping, exc, tolerance)


@lru_cache(maxsize=128)
def _cached_energy_model(drillstring, motion, damping, excitation, tolerance):
    """:func:`energy_model` on positional arguments (one cache key per model)."""
    check_choice("motion", motion, MOTIONS)
    if tolerance is not None:
        check_tolerance(tolerance)
    return SteadyEnergy(drillstring.modal(motion), damping, excitation, tolerance)


def damping_key(damping_ratio):
    """A hashable damping argument: a ratio in [1e-6, 0.999] as a float, or a damping model (for the model cache).

    Parameters
    ----------
    damping_ratio : float or DampingModel
        The damping argument of an energy call.
    """
    if isinstance(damping_ratio, (int, float)) and not isinstance(damping_ratio, bool):
        return float(check_damping_ratio("damping_ratio", damping_ratio))
    return as_damping(damping_ratio)


def _checked_model(drillstring, motion, damping_ratio, excitation, tolerance, rpm, cone_to_bit_ratio, n_inserts):
    """The cached engine of the public calls, its excitation checked at ``rpm`` for ``n_inserts`` first."""
    if tolerance is not None:
        check_tolerance(tolerance)
    excitation.at_speed(rpm, n_inserts, cone_to_bit_ratio)
    if excitation.point_impulse:
        tolerance = None
    return energy_model(drillstring, motion, damping_key(damping_ratio), excitation=excitation, tolerance=tolerance)


def energy_rms(drillstring, motion: str, angles_deg, rpm: float, damping_ratio=DEFAULT_DAMPING_RATIO,
               cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
               min_gap_deg: float = 0.0, *, pulse_s=0.0, tolerance=DEFAULT_TOLERANCE, impulse=1.0,
               pulse_shape="half-sine", part="total", excitation=None) -> float:
    """Steady-state RMS of the vibratory energy (J) of ``drillstring`` in ``motion``.

    Parameters
    ----------
    drillstring : Drillstring
        :class:`bitlab.Drillstring`, e.g. ``bitlab.thesis_drillstring()``
    motion : {"lateral", "axial", "torsional"}
        ``"lateral"``, ``"axial"`` or ``"torsional"``
    angles_deg : array_like
        Insert angles of one cone row (degrees, in [0, 360)); per-insert values follow this order
    rpm : float
        Bit speed (rev/min), > 0
    damping_ratio : float or DampingModel
        Modal damping ratio in [1e-6, 0.999] (default 1 %, section 5.5; outside it the closed form
        loses accuracy, :data:`bitlab.vibration.damping.DAMPING_RATIO_RANGE`) or a damping model
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, see :mod:`bitlab.vibration.excitation`)
    min_gap_deg : float
        Minimum cyclic gap to enforce when validating the row (default 0: any
        distinct angles; the optimisers use 9 degrees)
    pulse_s : float, array_like or "arc"
        Contact duration of each insert's pulse (s), in [0, one cone revolution]; 0 (default) is the
        thesis's point impulse; one value per insert; or ``"arc"``, the contact arc's duration at ``rpm``
    tolerance : float or None
        Relative error of the RMS energy allowed to the reduced evaluation of large models
        under a pulse (:mod:`bitlab.vibration.reduced`), in (0, 0.1), default 1e-6; None: exact. Point
        impulses are always evaluated exactly.
    impulse : float or array_like
        Impulse of each strike (N s, or N m s in torsion), > 0, default 1; or one per insert
    pulse_shape : {"half-sine", "loading"}
        ``"half-sine"`` (default) or ``"loading"`` (:mod:`bitlab.vibration.pulse_shape`)
    part : {"total", "vibration"}
        ``"total"`` (default, the thesis's objective) or ``"vibration"`` (about the static deflection)
    excitation : Excitation, optional
        A :class:`bitlab.Excitation` in place of impulse, pulse_s, pulse_shape and part

    Examples
    --------
    >>> import bitlab
    >>> s = bitlab.thesis_drillstring()
    >>> round(bitlab.energy_rms(s, "axial", bitlab.even_row(20), 150.0), 5)
    0.02126
    """
    exc = excitation_of(excitation, impulse=impulse, pulse_s=pulse_s, pulse_shape=pulse_shape, part=part)
    check_operating_point(drillstring, motion, rpm, cone_to_bit_ratio)
    a = validate_row(angles_deg, min_gap_deg)
    model = _checked_model(drillstring, motion, damping_ratio, exc, tolerance, rpm, cone_to_bit_ratio, a.size)
    return float(model.rms_batch(np.asarray(angles_deg, dtype=float)[None, :], rpm, cone_to_bit_ratio, validate=False)[0])


#: rows evaluated at once by :func:`energy_rms_batch` (bounds the memory of large batches)
BATCH_ROWS = 4096


def energy_rms_batch(drillstring, motion: str, patterns_deg, rpm: float, damping_ratio=DEFAULT_DAMPING_RATIO,
                     cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO,
                     min_gap_deg: float = 0.0, *, pulse_s=0.0, tolerance=DEFAULT_TOLERANCE, impulse=1.0,
                     pulse_shape="half-sine", part="total", excitation=None) -> np.ndarray:
    """:func:`energy_rms` for many rows at once (``patterns_deg`` of shape (B, N)); returns (B,) J.

    Parameters
    ----------
    drillstring, motion
        As for :func:`energy_rms`.
    patterns_deg : array_like
        Rows of insert angles, degrees, shape (B, N).
    rpm, damping_ratio, cone_to_bit_ratio, min_gap_deg, pulse_s, tolerance, impulse, pulse_shape, part, excitation
        As for :func:`energy_rms`.
    """
    exc = excitation_of(excitation, impulse=impulse, pulse_s=pulse_s, pulse_shape=pulse_shape, part=part)
    check_operating_point(drillstring, motion, rpm, cone_to_bit_ratio)
    p = validate_rows(patterns_deg, min_gap_deg)
    model = _checked_model(drillstring, motion, damping_ratio, exc, tolerance, rpm, cone_to_bit_ratio, p.shape[1])
    raw = np.atleast_2d(np.asarray(patterns_deg, dtype=float))
    out = np.empty(raw.shape[0])
    for i in range(0, raw.shape[0], BATCH_ROWS):
        out[i:i + BATCH_ROWS] = model.rms_batch(raw[i:i + BATCH_ROWS], rpm, cone_to_bit_ratio, validate=False)
    return out
