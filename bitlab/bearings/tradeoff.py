"""Life against the static safety factor: one design search per required S0 (section 8.5, beyond the thesis).

A design feasible at one required static safety factor is feasible at every lower one, so the best front
life known at a requirement is the best found at that or any higher requirement; :func:`safety_tradeoff`
reports both, and :func:`tradeoff_misses` says where a single seeded run fell short of it.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..checks import check_positive, check_seed
from ..progress import progress
from .design import design_search

__all__ = ["safety_tradeoff", "tradeoff_misses"]


def safety_tradeoff(levels, seed: int = 0, known: dict | None = None) -> pd.DataFrame:
    """The searched design's lives and safety factors for each required static safety factor.

    Parameters
    ----------
    levels : sequence of float
        Required static safety factors S0 (both bearings), each > 0.
    seed : int
        Seed of every search.
    known : dict, optional
        {S0: :class:`bitlab.bearings.design.DesignResult`} already computed (not searched again).

    Returns
    -------
    pandas.DataFrame
        Indexed by "required S0": "front life (h)", "back life (h)", "front S0", "back S0" (NaN where no
        design meets the requirement) and "best known front life (h)".
    """
    seed = check_seed("seed", seed)
    rows = []
    for s in progress([check_positive("levels", v) for v in levels], desc="safety levels"):
        try:
            r = (known or {}).get(s) or design_search(s, seed=seed)
            rows.append({"required S0": s, "front life (h)": r.front_life_h, "back life (h)": r.back_life_h,
                         "front S0": r.front_s0, "back S0": r.back_s0})
        except ValueError:          # no feasible design at this level: the row stays empty
            rows.append({"required S0": s, "front life (h)": np.nan, "back life (h)": np.nan,
                         "front S0": np.nan, "back S0": np.nan})
    trade = pd.DataFrame(rows).set_index("required S0").sort_index()
    trade["best known front life (h)"] = trade["front life (h)"][::-1].cummax()[::-1]
    return trade


def tradeoff_misses(trade: pd.DataFrame) -> list:
    """One sentence for each requirement where the run found less front life than the best known there.

    Parameters
    ----------
    trade : pandas.DataFrame
        As returned by :func:`safety_tradeoff`.
    """
    out = []
    for s, r in trade[trade["front life (h)"] < trade["best known front life (h)"]].iterrows():
        miss = 100 * (1 - r["front life (h)"] / r["best known front life (h)"])
        out.append(f"S0 >= {s:g}: this run found {r['front life (h)']:.0f} h, but a design found at a higher S0 "
                   f"gives {r['best known front life (h)']:.0f} h here too ({miss:.0f} % missed)")
    return out
