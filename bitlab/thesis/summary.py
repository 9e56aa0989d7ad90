"""The front door's numbers: the headline claims of the thesis beside bitlab's findings (floor 4).

Everything here is a selection from :func:`bitlab.thesis.claims.claims_table` and
:func:`bitlab.thesis.chapter6.results_table`, so the summary notebook shows the same numbers as the chapters.
"""
from __future__ import annotations

import pandas as pd

from .. import paths

__all__ = ["HEADLINE_CLAIMS", "chapter6_table", "converged_verdicts", "headline_claims", "verdict_counts",
           "reduction_overview"]

#: The claims the summary opens with (prefixes of :func:`bitlab.thesis.claims.claims_table`'s ``claim``).
HEADLINE_CLAIMS = ("Ch. 6: uneven rows reduce", "Ch. 11: the irregular row cuts", "Tables 6-2 ... 6-11",
                   "Table 6-11: lateral", "Ch. 11: 20 inserts at 150 rpm", "Table 6-1: lateral frequencies",
                   "Table 8-5: lives", "Table 8-5: static safety", "Section 8.2: the bearings last")


def chapter6_table() -> pd.DataFrame:
    """The 24 chapter-6 cases as notebook 06 last wrote them (``results/chapter6_reductions.csv``).

    Raises ``FileNotFoundError`` naming the file if notebook 06 has not run.
    """
    csv = paths.RESULTS / "chapter6_reductions.csv"
    if not csv.exists():
        raise FileNotFoundError(f"{csv} not found: run notebook 06 first (bitlab reproduce --only 06)")
    return pd.read_csv(csv, dtype={"table": str, "speeds": str})


def headline_claims(claims: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``claims`` named in :data:`HEADLINE_CLAIMS`, in that order, without the reasons."""
    rows = []
    for prefix in HEADLINE_CLAIMS:
        hit = claims[claims["claim"].str.startswith(prefix)]
        if hit.empty:
            raise ValueError(f"claims has no claim starting {prefix!r}")
        rows.append(hit.iloc[0])
    return pd.DataFrame(rows)[["claim", "thesis", "bitlab", "verdict"]].reset_index(drop=True)


def verdict_counts(claims: pd.DataFrame) -> pd.DataFrame:
    """How many claims are reproduced, partly reproduced and not reproduced."""
    order = ["reproduced", "partly", "not reproduced"]
    counts = claims["verdict"].value_counts()
    return pd.DataFrame({"claims": [int(counts.get(v, 0)) for v in order]}, index=pd.Index(order, name="verdict"))


def reduction_overview(table: pd.DataFrame) -> pd.DataFrame:
    """Per mode: the thesis's claimed reductions, its rows evaluated by bitlab, and bitlab's optima
    (median and range over the mode's 8 cases, %)."""
    out = {}
    for mode, g in table.groupby("mode", sort=False):
        out[mode] = {}
        for col, name in (("thesis claim (%)", "thesis claim"), ("thesis pattern in bitlab (%)", "thesis row in bitlab"),
                          ("bitlab optimum (%)", "bitlab optimum")):
            out[mode][f"{name}: median (%)"] = float(g[col].median())
            out[mode][f"{name}: range (%)"] = f"{g[col].min():.1f} to {g[col].max():.1f}"
    df = pd.DataFrame(out).T
    df.index.name = "mode"
    return df


def converged_verdicts(pays_off_pct: float = 5.0) -> pd.DataFrame:
    """Per motion: does uneven spacing still pay off on the converged model (notebook 06's verdict table)?

    bitlab's best-known rows on the thesis model (``results/best_known_rows.csv``) and its stored optima on the
    converged model (``results/chapter6_converged_optima.csv``: a half-sine contact pulse on a mesh-converged
    string), re-evaluated and summarised by :func:`bitlab.thesis.converged.motion_verdicts`.

    Parameters
    ----------
    pays_off_pct : float
        Reduction (%) an optimum must reach to count as paying off (default 5).

    Returns
    -------
    pandas.DataFrame
        One row per motion (lateral, torsional, axial).
    """
    from . import converged as cv
    from . import search_evidence as se

    runs = se.read_result("chapter6_converged_optima.csv")
    five = cv.five_way_table(se.best_known_rows(), cv.converged_optima(runs))
    return cv.motion_verdicts(five, pays_off_pct)
