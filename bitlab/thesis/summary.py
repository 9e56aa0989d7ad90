"""The front door's numbers: the headline claims of the thesis beside bitlab's findings (floor 4).

Everything here is a selection from :func:`bitlab.thesis.claims.claims_table` and
:func:`bitlab.thesis.chapter6.results_table`, so the summary notebook shows the same numbers as the chapters.
"""
from __future__ import annotations

import pandas as pd

from .. import paths

__all__ = ["HEADLINE_CLAIMS", "CLAIM_MODELS", "chapter6_findings_markdown", "chapter6_table", "chapter6_verdicts_markdown", "converged_verdicts", "headline_claims",
           "lede_markdown", "physical_verdicts", "verdict_counts", "reduction_overview"]

#: The model each headline claim is checked on, by the claim's prefix (Table 0.1's "checked on" column).
CLAIM_MODELS = {"Ch. 6": "thesis model (16 elements, point impulses)", "Ch. 11: the irregular": "thesis model",
                "Tables 6-2": "thesis model", "Table 6-11": "thesis model",
                "Ch. 11: 20 inserts": "thesis model (modes)", "Table 6-1": "thesis model (modes)",
                "Table 8-5": "ISO 281 / ISO 76 bearing formulas", "Section 8.2": "ISO 281 bearing formulas"}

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
    """The rows of ``claims`` named in :data:`HEADLINE_CLAIMS`, in that order, without the reasons.

    Parameters
    ----------
    claims : pandas.DataFrame
        The claims table (:func:`bitlab.thesis.claims.claims_table`).
    """
    rows = []
    for prefix in HEADLINE_CLAIMS:
        hit = claims[claims["claim"].str.startswith(prefix)]
        if hit.empty:
            raise ValueError(f"claims has no claim starting {prefix!r}")
        rows.append(hit.iloc[0])
    out = pd.DataFrame(rows)[["claim", "thesis", "bitlab", "verdict"]].reset_index(drop=True)
    out["checked on"] = [next(m for p, m in CLAIM_MODELS.items() if c.startswith(p)) for c in out["claim"]]
    return out


def verdict_counts(claims: pd.DataFrame) -> pd.DataFrame:
    """How many claims are reproduced, partly reproduced and not reproduced.

    Parameters
    ----------
    claims : pandas.DataFrame
        The claims table (:func:`bitlab.thesis.claims.claims_table`).
    """
    order = ["reproduced", "partly", "not reproduced"]
    counts = claims["verdict"].value_counts()
    return pd.DataFrame({"claims": [int(counts.get(v, 0)) for v in order]}, index=pd.Index(order, name="verdict"))


def reduction_overview(table: pd.DataFrame) -> pd.DataFrame:
    """Per motion: the thesis's claimed reductions, its rows evaluated by bitlab, and bitlab's optima
    (median and range over the motion's 8 cases, %).

    Parameters
    ----------
    table : pandas.DataFrame
        The results table of :func:`bitlab.thesis.chapter6.results_table`.
    """
    out = {}
    for motion, g in table.groupby("motion", sort=False):
        out[motion] = {}
        for col, name in (("thesis claim (%)", "thesis claim"), ("thesis pattern in bitlab (%)", "thesis row in bitlab"),
                          ("bitlab optimum (%)", "bitlab optimum")):
            out[motion][f"{name}: median (%)"] = float(g[col].median())
            out[motion][f"{name}: range (%)"] = f"{g[col].min():.1f} to {g[col].max():.1f}"
    df = pd.DataFrame(out).T
    df.index.name = "motion"
    return df


def converged_verdicts(pays_off_pct: float = 5.0) -> pd.DataFrame:
    """Per motion: whether uneven spacing still pays off on the converged model (notebook 06a's verdict table).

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


def physical_verdicts(duration_map: pd.DataFrame | None = None, optima: pd.DataFrame | None = None) -> pd.DataFrame:
    """Per motion: whether uneven spacing pays off on bitlab's physical model, across its uncertainties.

    From the stored duration map (``results/physical_duration_map.csv``: the optimum's reduction across the
    plausible contact durations, 0, 5 and 10 % insert scatter) and the 24 chapter-6 cases re-optimised on the
    physical model (``results/physical_optima.csv``, re-evaluated live).

    Parameters
    ----------
    duration_map : pandas.DataFrame, optional
        Default the stored map.
    optima : pandas.DataFrame, optional
        Default :func:`bitlab.thesis.physical_study.physical_table` of the stored runs.

    Returns
    -------
    pandas.DataFrame
        One row per motion: the chapter-6 cases' median and range on the physical model (%), and the verdict
        across the duration band for 6 and for 20 inserts.
    """
    from . import physical_study as ps
    from .search_evidence import read_result

    dmap = read_result("physical_duration_map.csv") if duration_map is None else duration_map
    table = ps.physical_table() if optima is None else optima
    band = ps.payoff_verdicts(dmap)
    out = []
    for motion, grp in table.groupby("motion", sort=False):
        row = {"motion": motion, "cases": len(grp), "median, physical model (%)": float(grp["reduction (%)"].median()),
               "range, physical model (%)": f"{round(grp['reduction (%)'].min(), 1) + 0.0:.1f} to "
                                            f"{round(grp['reduction (%)'].max(), 1) + 0.0:.1f}"}
        for r in band[band["motion"] == motion].itertuples():
            row[f"{r.inserts} inserts, across durations and scatter"] = r.verdict
        out.append(row)
    return pd.DataFrame(out).set_index("motion")


def lede_markdown(claims: pd.DataFrame, verdicts: pd.DataFrame) -> str:
    """The front door's answer in two sentences, generated from the claims and the physical-model verdicts.

    Parameters
    ----------
    claims : pandas.DataFrame
        :func:`bitlab.thesis.claims.claims_table`.
    verdicts : pandas.DataFrame
        :func:`physical_verdicts`.
    """
    def verdict(prefix):
        v = claims[claims["claim"].str.startswith(prefix)].iloc[0]["verdict"]
        return "partly reproduced" if v == "partly" else v
    cols = [c for c in verdicts.columns if c.endswith("across durations and scatter")]
    parts = []
    for motion, r in verdicts.iterrows():
        v = [f"{c.split(' across')[0].replace(',', '')}: {r[c]}" for c in cols]
        parts.append(f"**{motion}** ({'; '.join(v)})")
    from ..defaults import REQUIRED_LIFE_H
    from ..vibration.contact import REFERENCE_RPM
    from .physical_study import DEPTHS_MM, SCATTER_LEVELS
    first = verdict("Ch. 6: uneven rows reduce")
    bearing = verdict("Section 8.2: the bearings last")
    published = verdict("Tables 6-2")
    return (f"**In short.** On the thesis's own model (16 elements, point impulses) the first claim is "
            f"*{first}*, and the published reductions of its tables are *{published}*. On bitlab's physical model "
            "(a converged mesh with the bit body, each strike a contact pulse lasting the contact arc, the row's share "
            f"of the weight on bit, and only the vibration about the static deflection counted), across crater depths "
            f"of {min(DEPTHS_MM):g}-{max(DEPTHS_MM):g} mm and up to {100 * max(SCATTER_LEVELS):g} % scatter between "
            f"inserts at {REFERENCE_RPM:g} rpm (notebook 11), uneven spacing pays off as follows: " + ", ".join(parts)
            + f". The second claim, that the bearings last the required {REQUIRED_LIFE_H:g} hours, is *{bearing}* "
            "under ISO 281 (Table 0.1).")


def chapter6_findings_markdown(table: pd.DataFrame | None = None, best: pd.DataFrame | None = None,
                               agreement: pd.DataFrame | None = None, tolerance_pp: float = 0.5,
                               pays_off_pct: float = 5.0, row_match_pp: float = 2.0) -> str:
    """Notebook 06's answer, first: generated from its stored results (the evidence follows in notebooks 06 to 06b).

    Parameters
    ----------
    table : pandas.DataFrame, optional
        The 24 cases on the thesis model; default: the stored best-known rows re-evaluated
        (:func:`bitlab.thesis.chapter6.results_table`), not :func:`chapter6_table`, which notebook 06 writes
        after it opens with these findings.
    best : pandas.DataFrame, optional
        The physical model's best-known rows; default ``results/physical_best_known.csv``.
    agreement : pandas.DataFrame, optional
        :func:`bitlab.thesis.physical_study.physical_seed_agreement` (default: of the stored runs).
    tolerance_pp : float, default 0.5
        How close (percentage points) counts as reaching a claim.
    pays_off_pct : float, default 5
        The reduction that counts as paying off (%).
    row_match_pp : float, default 2
        How close (percentage points) a published row's exact reduction must come to its claim to count as a match.
    """
    from . import physical_study as ps
    from .chapter6 import results_table
    from .search_evidence import best_known_rows, read_result
    table = results_table(best_known_rows()) if table is None else table
    best = read_result("physical_best_known.csv") if best is None else best
    agreement = ps.physical_seed_agreement() if agreement is None else agreement
    n = len(table)
    beat = table["optimum - claim"] >= -tolerance_pp
    rows_match = (table["thesis pattern in bitlab (%)"] - table["thesis claim (%)"]).abs() <= row_match_pp
    parts = [f"{int((g['reduction_pct'] >= pays_off_pct).sum())} of {len(g)} {motion}"
             for motion, g in best.groupby("motion", sort=False)]
    per_motion = ", ".join(parts[:-1]) + " and " + parts[-1]
    same = int(agreement["same verdict for every seed"].sum())
    return (f"**What this chapter finds.** On the thesis's own model (16 elements, point impulses), bitlab's optimum "
            f"reaches the thesis's claimed reduction, to within {tolerance_pp:g} points or better, in "
            f"{int(beat.sum())} of {n} cases (median {table['optimum - claim'].median():+.1f} points against the "
            f"claim), and the thesis's own published rows, evaluated exactly, come within {row_match_pp:g} points of "
            f"their claims "
            f"in {int(rows_match.sum())} of {n}. On bitlab's physical model (notebook 05) uneven spacing cuts the "
            f"vibration by at least {pays_off_pct:g} % in {per_motion} cases; {int(agreement['seeds'].min())} seeds of the "
            f"search give the "
            f"same verdict in {same} of {len(agreement)} cases, though their reductions differ by more than "
            f"{tolerance_pp:g} points in {int((~agreement[f'seeds agree within {tolerance_pp:g} pp']).sum())}. "
            "This notebook shows the evidence on the thesis model (the baseline of the published reductions, the "
            "24 cases, why some claims do not reproduce, each optimum at its table's other speeds); notebook 06a "
            "gives the verdicts on the converged and the physical models, notebook 06b the seeds and the optimisers "
            "behind the optima.")


def chapter6_verdicts_markdown(verdicts: pd.DataFrame, physical: pd.DataFrame, agreement: pd.DataFrame,
                               pays_off_pct: float = 5.0, tolerance_pp: float = 0.5) -> str:
    """Notebook 06a's answer, first: whether uneven spacing pays off on the converged and on the physical model.

    Parameters
    ----------
    verdicts : pandas.DataFrame
        :func:`bitlab.thesis.converged.motion_verdicts` (one row per motion; "cases at or above the threshold",
        "cases", "pays off").
    physical : pandas.DataFrame
        :func:`bitlab.thesis.physical_study.physical_table` ("motion", "reduction (%)").
    agreement : pandas.DataFrame
        :func:`bitlab.thesis.physical_study.physical_seed_agreement`.
    pays_off_pct : float, default 5
        The reduction that counts as paying off on the physical model (%).
    tolerance_pp : float, default 0.5
        How close (percentage points) the seeds must agree.
    """
    if "reduction (%)" not in physical or "motion" not in physical:
        raise ValueError("physical needs columns 'motion' and 'reduction (%)' (bitlab.thesis.physical_study.physical_table)")
    conv = "; ".join(f"{m} **{'yes' if r['pays off'] else 'no'}** ({int(r['cases at or above the threshold'])} of "
                     f"{int(r['cases'])} cases gain {float(r['threshold (%)']):g} % or more)"
                     for m, r in verdicts.iterrows())
    phys = [f"{int((g['reduction (%)'] >= pays_off_pct).sum())} of {len(g)} {motion}"
            for motion, g in physical.groupby("motion", sort=False)]
    same = int(agreement["same verdict for every seed"].sum())
    apart = int((~agreement[f"seeds agree within {tolerance_pp:g} pp"]).sum())
    return ("**What this notebook finds** (computed when it runs; the evidence follows):\n\n"
            f"- *Converged model* (a mesh-converged string under a finite contact pulse): does uneven spacing pay "
            f"off, per motion? {conv}.\n"
            f"- *Physical model* (notebook 05): uneven spacing cuts the vibration by at least {pays_off_pct:g} % in "
            f"{', '.join(phys[:-1])} and {phys[-1]} cases; {int(agreement['seeds'].min())} seeds of the search give "
            f"the same verdict in {same} of {len(agreement)} cases, their reductions more than {tolerance_pp:g} points "
            f"apart in {apart}.\n"
            "- The thesis model's reproduction, case by case, is notebook 06; the seeds and optimisers behind its "
            "optima, notebook 06b.")
