"""Validation of notebook (papermill) parameters, with the same clear errors as the library."""
from __future__ import annotations

import re

from ..checks import check_choice, check_int, check_real
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..patterns.objective import check_rpms
from ..patterns.search import METHODS

__all__ = ["optimisation_parameters", "slug"]


def optimisation_parameters(mode="axial", n_inserts=20, rpm=150.0, method="best", seed=0,
                            min_gap_deg=DEFAULT_MIN_GAP_DEG, cone_to_bit_ratio=DEFAULT_CONE_TO_BIT_RATIO,
                            damping_ratio=DEFAULT_DAMPING_RATIO, budget="normal") -> dict:
    """Check the parameters of an optimisation run and return them normalised (rpm as a list)."""
    p = {"mode": check_choice("mode", mode, MOTIONS),
         "n_inserts": check_int("n_inserts", n_inserts, lo=2),
         "rpm": list(check_rpms(rpm)),
         "method": check_choice("method", method, METHODS),
         "seed": check_int("seed", seed, lo=0),
         "min_gap_deg": check_real("min_gap_deg", min_gap_deg, lo=0.0, hi=180.0),
         "cone_to_bit_ratio": check_real("cone_to_bit_ratio", cone_to_bit_ratio, lo=0.0, lo_open=True),
         "damping_ratio": check_real("damping_ratio", damping_ratio, lo=0.0, hi=1.0, lo_open=True, hi_open=True),
         "budget": check_choice("budget", budget, ("normal", "quick"))}
    if p["n_inserts"] * p["min_gap_deg"] > 360.0 + 1e-9:
        raise ValueError(f"n_inserts * min_gap_deg = {p['n_inserts']} * {p['min_gap_deg']:g} exceeds 360; "
                         "allowed: n_inserts * min_gap_deg <= 360")
    return p


def slug(params: dict) -> str:
    """A file-name-safe label of a parameter set, e.g. ``mode=axial_n_inserts=20_rpm=150``."""
    parts = []
    for k, v in params.items():
        if isinstance(v, (list, tuple)):
            v = "-".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v)
        elif isinstance(v, float):
            v = f"{v:g}"
        parts.append(f"{k}={v}")
    return re.sub(r"[^A-Za-z0-9=._-]+", "_", "_".join(parts))
