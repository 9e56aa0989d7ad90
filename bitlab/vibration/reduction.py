"""Reductions and cross-speed changes of the RMS energy: the one home of the thesis's two comparisons.

* :func:`reduction_pct`: the "Total Energy RMS Reduction %" rows of Tables 6-2..6-11, 100 (1 - E / E0);
* :func:`change_pct` and :func:`cross_speed_changes_pct`: their "Change in Total Absorbed Energy (%)" rows,
  100 (E / E0 - 1), + an increase.
"""
from __future__ import annotations

import numpy as np

from .excitation import DEFAULT_CONE_TO_BIT_RATIO, even_row

__all__ = ["change_pct", "cross_speed_changes_pct", "reduction_pct"]


def reduction_pct(energy: float, baseline: float) -> float:
    """Percentage reduction of ``energy`` against ``baseline``: 100 (1 - E / E0).

    Parameters
    ----------
    energy, baseline : float or array_like
        E and E0, in the same unit (e.g. J); E0 != 0.
    """
    return 100.0 * (1.0 - energy / baseline)


def change_pct(energy: float, baseline: float) -> float:
    """Percentage change of ``energy`` against ``baseline``: 100 (E / E0 - 1); + is an increase
    (the thesis's "Change in Total Absorbed Energy" rows of Tables 6-2..6-11).

    Parameters
    ----------
    energy, baseline : float or array_like
        E and E0, in the same unit (e.g. J); E0 != 0.
    """
    return 100.0 * (energy / baseline - 1.0)


def cross_speed_changes_pct(model, angles_deg, rpms,
                            cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> dict:
    """{rpm: :func:`change_pct` of the RMS energy of ``angles_deg`` against the even row of as many inserts}.

    Parameters
    ----------
    model : SteadyEnergy
        The closed-form steady-state energy of one motion (:func:`energy_model`).
    angles_deg, rpms, cone_to_bit_ratio
        The row (degrees), the bit speeds (rpm), cone revolutions per bit revolution (default 2).
    """
    a = np.asarray(angles_deg, dtype=float)
    even = even_row(a.size)
    return {float(r): float(change_pct(model.rms(a, r, cone_to_bit_ratio), model.rms(even, r, cone_to_bit_ratio)))
            for r in rpms}
