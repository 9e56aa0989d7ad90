"""Where the explorer's rows come from: the thesis's chapter-6 cases and bitlab's stored optima."""
from __future__ import annotations

import json

import numpy as np

from .. import paths
from ..thesis import chapter6
from ..checks import check_int, check_positive

__all__ = ["PrecomputedBuildUps", "check_n_inserts", "check_speed_range", "stored_optimum",
           "thesis_case"]


def thesis_case(motion: str, n: int, pattern: str):
    """The chapter-6 case of ``motion``, ``n`` inserts and speed ``pattern`` ("60", "90", "150", "60-75-90").

    Parameters
    ----------
    motion : str
        Motion: "axial", "torsional" or "lateral".
    n : int
        Number of inserts (the thesis publishes 6 and 20).
    pattern : str
        Speed pattern: "60", "90", "150" (rpm) or "60-75-90".
    """
    for c in chapter6.cases():
        if (c.motion, c.n_inserts, c.pattern) == (motion, n, pattern):
            return c
    raise ValueError(f"row = 'thesis' with n_inserts = {n}: the thesis (Tables 6-2..6-11) publishes rows of 6 and "
                     "20 inserts only; allowed: n_inserts 6 or 20")


def stored_optimum(motion: str, n_inserts: int, pattern: str):
    """bitlab's stored chapter-6 optimum (notebook 06, ``results/chapter6_optima.json``) or None.

    Parameters
    ----------
    motion : str
        Motion: "axial", "torsional" or "lateral".
    n_inserts : int
        Number of inserts in the row.
    pattern : str
        Speed pattern: "60", "90", "150" (rpm) or "60-75-90".
    """
    f = paths.RESULTS / "chapter6_optima.json"
    try:
        records = json.loads(f.read_text())
    except (OSError, ValueError):
        return None
    rpms = list(chapter6.RANGE_SPEEDS) if pattern == "60-75-90" else [float(pattern)]
    for r in records:
        if r.get("motion") == motion and r.get("n_inserts") == n_inserts and r.get("rpm") == rpms:
            return np.asarray(r["angles_deg"], dtype=float)
    return None


class PrecomputedBuildUps:
    """Stands in for the energy model in :func:`bitlab.vibration.figures.plot_build_up`: hands back build-ups
    already computed.

    Parameters
    ----------
    builds : dict
        {row name: build-up} already computed.
    rows : dict
        {row name: angles (degrees)} of the same rows.
    """

    def __init__(self, builds: dict, rows: dict):
        self._by_row = {tuple(np.asarray(rows[k], dtype=float)): b for k, b in builds.items()}

    def build_up(self, angles, rpm, cone_to_bit_ratio, revolutions):
        """The stored build-up from rest of ``angles`` at ``rpm`` (same call as :meth:`bitlab.SteadyEnergy.build_up`).

        Parameters
        ----------
        angles : array_like
            A stored row (degrees).
        rpm : float
            Bit speed (rpm = rev/min), as in :meth:`bitlab.SteadyEnergy.build_up`.
        cone_to_bit_ratio : float
            Cone revolutions per bit revolution.
        revolutions : int
            Cone revolutions; must equal the stored build-up's.
        """
        b = self._by_row[tuple(np.asarray(angles, dtype=float))]
        assert len(b.rms) == revolutions, (len(b.rms), revolutions)
        return b


def check_n_inserts(n, gap: float) -> int:
    """Number of inserts, >= 2 and fitting the minimum gap ``gap`` (degrees) around the cone.

    Parameters
    ----------
    n : int
        Number of inserts in the row, 2..200.
    gap : float
        Minimum gap between neighbouring inserts (degrees); ``n * gap`` must not exceed 360.
    """
    n = check_int("n_inserts", n, lo=2, hi=200)
    if n * gap > 360.0 + 1e-9:
        raise ValueError(f"n_inserts * min_gap_deg = {n} * {gap:g} = {n * gap:g} degrees exceeds 360; "
                         "allowed: n_inserts * min_gap_deg <= 360")
    return n


def check_speed_range(r) -> tuple:
    """(low, high) bit speeds of the speed map (rpm), 0 < low < high.

    Parameters
    ----------
    r : sequence of two floats
        (low, high) bit speeds, rpm; ``ValueError`` unless 0 < low < high.
    """
    lo, hi = (check_positive("speed_range", float(x)) for x in r)
    if hi <= lo:
        raise ValueError(f"speed_range = ({float(r[0]):g}, {float(r[1]):g}) is empty; allowed: low < high (rpm)")
    return lo, hi
