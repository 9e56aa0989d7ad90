"""The paragraphs of notebooks 06, 06a and 06b that quote results, generated from the tables shown beside them.

Each function takes the table its paragraph discusses (the one the notebook has just shown) and returns
Markdown, so the text and the table cannot disagree: the time-stepped readings of the published rows
(:func:`time_step_markdown`), the cross-speed heat map (:func:`cross_speed_markdown`), the seed study of the
thesis model (:func:`seed_study_markdown`), the optimiser comparison (:func:`optimiser_comparison_markdown`)
and the converged model's conclusion (:func:`converged_conclusion_markdown`).
"""
from __future__ import annotations

import pandas as pd

from ..plotting import fmt_pct
from .search_evidence import TOLERANCE_PP, search_label

__all__ = ["AUTO_SEARCH", "LONG_SEARCH", "METHOD_NAMES", "case_label", "converged_conclusion_markdown", "cross_speed_markdown",
           "optimiser_comparison_markdown",
           "seed_study_markdown", "time_step_markdown"]

#: How the prose names the search methods of :mod:`bitlab.thesis.method_comparison`.
METHOD_NAMES = {"ga": "the GA port", "de": "differential evolution", "msl": "multistart SLSQP",
                "best": "the default", "vnd": "vnd"}


def case_label(key) -> str:
    """A case of the stored results as prose: "torsional 20 inserts at 60 rpm".

    Parameters
    ----------
    key : tuple
        ``(table, motion, inserts, speeds)``, the index of the stored results.

    Returns
    -------
    str
        The case in words.
    """
    _, motion, inserts, speeds = key
    return f"{motion} {int(inserts)} inserts at {str(speeds).replace('-', '/')} rpm"


def _label_of(label: str) -> str:
    """A table's case label "axial, 6 inserts, 150 rpm" as prose: "axial 6 inserts at 150 rpm"."""
    parts = label.split(", ")
    return f"{parts[0]} {parts[1]} at {parts[2]}" if len(parts) == 3 else label


def _count(n: int) -> str:
    return "none" if n == 0 else str(n)


def _pct(values, fmt: str = "+.1f") -> str:
    return ", ".join(format(float(v), fmt) for v in values)


def time_step_markdown(steps: pd.DataFrame) -> str:
    """What the time-stepped readings of the published rows show, as Markdown.

    Parameters
    ----------
    steps : pandas.DataFrame
        :func:`bitlab.thesis.chapter6_tables.time_step_table` with its default cases
        (:data:`~bitlab.thesis.chapter6_tables.KNIFE_EDGE_CASES`): the torsional case that a coarse step
        explains, the two axial "matches" and the two cases the exact model matches; columns claim (%),
        exact (%) and one "dt = <ms> ms (%)" column per step, the middle one the 1 ms step.

    Returns
    -------
    str
        Two paragraphs: the readings at the middle step against claim and exact value, and how they move
        with the step.
    """
    cols = [c for c in steps.columns if c.startswith("dt = ")]
    if len(steps) != 5 or len(cols) != 3:
        raise ValueError(f"steps: expected the 5 default cases and 3 steps of time_step_table, got "
                         f"{len(steps)} rows and steps {cols}")
    mid, names = cols[1], [c[len("dt = "):-len(" (%)")] for c in cols]
    r = [steps.iloc[i] for i in range(5)]
    label = [_label_of(str(i)) for i in steps.index]
    close = "; ".join(f"{label[i]} {r[i][mid]:.1f} % (claimed {r[i]['claim (%)']:.0f} %, exact "
                      f"{r[i]['exact (%)']:.1f} %)" for i in range(3))
    torsional_gap = max(abs(float(r[0][c]) - float(r[0]["claim (%)"])) for c in cols)
    return (f"At the {names[1]} step the readings come close to three single-speed claims: {close}. Changing "
            f"the step by 5 % either way ({names[0]} to {names[2]}), the {label[0]} reads {_pct(r[0][cols], '.1f')} %, "
            f"within {torsional_gap:.1f} points of its claim: for it, a too-coarse time-stepped simulation is a "
            f"plausible explanation. The two axial 6-insert \"matches\" sit on a knife edge: {_pct(r[1][cols])} % "
            f"({label[1]}) and {_pct(r[2][cols])} % ({label[2]}) for steps of {', '.join(names)}, so their "
            f"agreement at {names[1]} is a coincidence of the step. And the same {names[1]} step spoils cases the "
            f"exact model matches: {label[3]} (exact {r[3]['exact (%)']:.1f} %, claimed {r[3]['claim (%)']:.0f} %, "
            f"{names[1]} step {r[3][mid]:.1f} %) and {label[4]} (exact {r[4]['exact (%)']:.1f} %, claimed "
            f"{r[4]['claim (%)']:.0f} %, {names[1]} step {r[4][mid]:.1f} %). A coarse time step may explain the "
            "torsional case; it does not explain the axial ones.")


#: The label of the long search in :func:`bitlab.thesis.search_evidence.agreement_summary`.
LONG_SEARCH = search_label("best", "long")
#: The label of the default search of rows of at most 8 inserts (``budget="auto"``) there.
AUTO_SEARCH = search_label("best", "auto")


def _auto_paragraph(agreement: pd.DataFrame, normal: pd.DataFrame, agree: str, near: str) -> str:
    """The paragraph on the default search of small rows (``budget="auto"``), when its runs are stored."""
    if AUTO_SEARCH not in agreement.index.get_level_values("method"):
        return ""
    a = agreement.loc[AUTO_SEARCH]
    ok = a[a[agree] & a[near]]
    missed = a.drop(ok.index)
    gain = a["min (%)"] - normal.loc[a.index, "min (%)"]
    text = (f"\n\nOn rows of at most 8 inserts the default search is `budget=\"auto\"`: vnd's descent with the "
            "symmetric screen of the long search (above 8 inserts `\"auto\"` is the normal budget above). Over its "
            f"{int(a['seeds'].min())} seeds it meets both tests in {_count(len(ok))} of the {len(a)} cases of "
            f"{_inserts(a)} inserts")
    if len(missed):
        text += (f"; in the other {len(missed)} ({'; '.join(case_label(k) for k in missed.index)}) its seeds spread "
                 f"by up to {missed['spread (pp)'].max():.2f} points and fall up to "
                 f"{missed['worst shortfall (pp)'].max():.2f} points short")
    return text + (f". Its worst seed lies {gain.min():.1f} to {gain.max():.1f} points above the normal budget's "
                   f"worst seed, at a median {a['median time (s)'].median():.1f} s a run.")


def _inserts(table: pd.DataFrame) -> str:
    counts = sorted({int(k[2]) for k in table.index})
    return " and ".join(str(c) for c in counts)


def seed_study_markdown(agreement: pd.DataFrame, best_known: pd.DataFrame, tolerance_pp: float = TOLERANCE_PP) -> str:
    """The verdict of the stored seed study on the thesis model, as Markdown.

    Parameters
    ----------
    agreement : pandas.DataFrame
        :func:`bitlab.thesis.search_evidence.agreement_summary` of the stored runs (index method, case): the
        default method's normal budget ``"best"``, ``"vnd"`` and, when stored, the long search ``"best (long)"``
        and the default search of small rows ``"best (auto)"``.
    best_known : pandas.DataFrame
        The best-known rows (``results/best_known_rows.csv``; columns ``method`` and ``budget``).
    tolerance_pp : float, default :data:`~bitlab.thesis.search_evidence.TOLERANCE_PP`
        The agreement target, percentage points.
    """
    agree, near = f"seeds agree within {tolerance_pp:g} pp", f"within {tolerance_pp:g} pp of best known"
    if not {agree, near} <= set(agreement.columns):
        raise ValueError(f"agreement has no columns {agree!r}, {near!r}: made with another tolerance_pp than "
                         f"{tolerance_pp!r}")
    has_long = LONG_SEARCH in agreement.index.get_level_values("method")
    b, v = agreement.loc["best"], agreement.loc["vnd"]
    both = v[v[agree] & v[near]]
    n = len(b)
    budgets = best_known["budget"] if "budget" in best_known else pd.Series("normal", index=best_known.index)
    vnd_rows = int(((best_known["method"] == "vnd") & (budgets == "normal")).sum())
    worst_b, worst_v = b["spread (pp)"].idxmax(), v["worst shortfall (pp)"].idxmax()
    few = int((v["seeds"] == v["seeds"].min()).sum())
    g = agreement.loc[LONG_SEARCH] if has_long else None
    ok = g[g[agree] & g[near]] if has_long else None
    lead = ("Neither search meets the target." if not has_long else
            "The long search meets the target; the default and vnd do not." if len(ok) == n else
            "No search meets the target.")
    text = (f"{lead} The default "
            f"method's normal budget (`best`, the default search on rows of more than 8 inserts) agrees within {tolerance_pp:g} points over its {int(b['seeds'].min())} seeds in "
            f"{_count(int(b[agree].sum()))} of the {n} cases: its spread is {b['spread (pp)'].min():.2f}-"
            f"{b['spread (pp)'].max():.2f} points (worst: {case_label(worst_b)}) and its worst seed falls up to "
            f"{b['worst shortfall (pp)'].max():.1f} points short of the best-known row; it is quick (a median "
            f"{b['median time (s)'].median():.2f} s a run here) but its result is a draw from a wide distribution. "
            f"vnd is better and slower (a median {v['median time (s)'].median():.1f} s a run): {len(both)} of {n} "
            f"cases meet both tests ({'; '.join(case_label(k) for k in both.index) or 'none'}), its worst spread is "
            f"{v['spread (pp)'].max():.2f} and its worst shortfall {v['worst shortfall (pp)'].max():.2f} points "
            f"({case_label(worst_v)}), and {vnd_rows} of the {n} best-known rows are vnd's. The vnd study has "
            f"only {int(v['seeds'].min())} seeds for {few} cases (what the shared machine could run), so its "
            "agreement is if anything overstated.")
    text += _auto_paragraph(agreement, b, agree, near)
    last = (" And a number in this notebook must not come from a live search: the stored best-known rows, "
            "re-evaluated, give the same output on every machine.")
    if not has_long:
        return text + (" Two conclusions follow. bitlab's reductions in the thesis model are lower bounds of the "
                       f"model's optimum, good to a few points, not to {tolerance_pp:g}: quote them to the nearest few "
                       "points and compare rows, not seeds." + last)
    missed = g.drop(ok.index)
    long_rows = int(((best_known["method"] == "best") & (budgets == "long")).sum())
    text += (f"\n\nThe long search (`budget=\"long\"`: vnd's descent with a larger screen, more descents, and "
             "starts at the best rows of every rotationally and mirror symmetric family) meets both tests over its "
             f"{int(g['seeds'].min())} seeds in {_count(len(ok))} of the {n} cases")
    if len(missed):
        text += (f"; in the other {len(missed)} ({'; '.join(case_label(k) for k in missed.index)}) its seeds spread "
                 f"by up to {missed['spread (pp)'].max():.2f} points and fall up to "
                 f"{missed['worst shortfall (pp)'].max():.2f} points short")
    text += (f". It takes a median {g['median time (s)'].median():.0f} s a run here (at most "
             f"{g['median time (s)'].max():.0f} s, the median of a case's seeds), and {long_rows} of the {n} "
             "best-known rows are its.")
    if not len(missed):
        return text + (" Two conclusions follow. The long search's reductions are the thesis model's optimum as far "
                       f"as its seeds can tell, good to {tolerance_pp:g} points; the default search's are lower bounds, "
                       "good to a few points." + last)
    return text + (" Two conclusions follow. bitlab's reductions in the thesis model are lower bounds of the model's "
                   f"optimum; they are good to {tolerance_pp:g} points where the long search's seeds agree and to a few "
                   "points elsewhere." + last)


def _method_ranking(final: pd.DataFrame, case: str) -> str:
    g = final.loc[case].sort_values("median (%)", ascending=False)
    top, rest = g.index[0], g.iloc[1:]
    inserts = int(case.split(", ")[1].split()[0])
    parts = [f"{r['median (%)']:.1f} % for {METHOD_NAMES.get(m, m)}" for m, r in rest.iterrows()]
    if rest.index[-1] == "de":
        parts[-1] += f" (far from converged on {inserts - 1} variables within its budget)"
    t = g.iloc[0]
    return (f"{case}, {METHOD_NAMES.get(top, top)} median {t['median (%)']:.1f} % ({t['min (%)']:.1f}-"
            f"{t['max (%)']:.1f}) against " + ", ".join(parts))


def optimiser_comparison_markdown(final: pd.DataFrame, agreement: pd.DataFrame,
                                  tolerance_pp: float = TOLERANCE_PP) -> str:
    """What the optimiser comparison shows and what reaching the seed target would take, as Markdown.

    Parameters
    ----------
    final : pandas.DataFrame
        :func:`bitlab.thesis.method_comparison.final_values` of the stored comparison (index case, method).
    agreement : pandas.DataFrame
        :func:`bitlab.thesis.search_evidence.agreement_summary` of the 24 cases (for vnd's worst spread).
    tolerance_pp : float, default :data:`~bitlab.thesis.search_evidence.TOLERANCE_PP`
        The agreement target, percentage points.
    """
    cases = list(dict.fromkeys(final.index.get_level_values("case")))
    leaders = {final.loc[c]["median (%)"].idxmax() for c in cases}
    lead = METHOD_NAMES.get(next(iter(leaders)), "") if len(leaders) == 1 else "no one method"
    v = final.xs("vnd", level="method")
    d = final.xs("best", level="method")["median time (s)"]
    secs = sorted(v["median time (s)"], reverse=True)
    return (f"On {'both cases' if len(cases) == 2 else 'every case'} {lead} ends highest: "
            + "; ".join(_method_ranking(final, c) for c in cases) + ". The GA port does what the thesis's GA did: "
            "a quick local improvement of the even row, then a stall. Multistart SLSQP shows why the objective is "
            "hard: from its uniform starts with the exact gradient it lands in a different local minimum almost every "
            "time. Screening many cheap batched evaluations and moving one insert at a time (vnd's relocation "
            f"neighbourhood) is what lifts the level, at the price of time (median {' s and '.join(f'{s:.0f}' for s in secs)} s "
            f"a run here, against {d.min():.0f}-{d.max():.0f} s for the default).\n\n"
            + (_long_search_paragraph(agreement, tolerance_pp) if LONG_SEARCH in agreement.index.get_level_values(
                "method") else _what_it_would_take(v, secs, agreement, tolerance_pp)))


def _long_search_paragraph(agreement: pd.DataFrame, tolerance_pp: float) -> str:
    agree, near = f"seeds agree within {tolerance_pp:g} pp", f"within {tolerance_pp:g} pp of best known"
    g = agreement.loc[LONG_SEARCH]
    met = int((g[agree] & g[near]).sum())
    text = ("**A search that uses the objective's structure.** The energy does not change when the row turns, so a "
            "row that repeats every 360/d degrees is mapped onto itself by that turn, its gradient is symmetric too, "
            "and such rows hold critical points of the energy (the principle of symmetric criticality); they are also "
            "how a row skips resonant harmonics, since its excitation has harmonics only at multiples of d. Each "
            "symmetric family has a few free angles, which a screen of a few thousand points covers densely. The long "
            "search (`budget=\"long\"`) screens every rotational and mirror family beside vnd's larger Sobol screen "
            f"and descends from the best of both: its seeds meet both tests in {_count(met)} of the {len(g)} cases, "
            f"at a median {g['median time (s)'].median():.0f} s a run (table above)")
    if met == len(g):
        return text + "."
    return (text + f", and in the others they still spread by up to {g['spread (pp)'].max():.1f} points. Rows "
            "better than every earlier one keep appearing there, so the thesis model's optimum is not yet known to "
            f"{tolerance_pp:g} points: bitlab quotes the best-known row of a stored, documented study, re-evaluated "
            "live, and calls its reductions lower bounds of the model's optimum.")


def _what_it_would_take(v: pd.DataFrame, secs: list, agreement: pd.DataFrame, tolerance_pp: float) -> str:
    return (f"**What it would take.** No method compared reaches the target (seeds within {tolerance_pp:g} points of "
            "each other and of the best-known row, at most 20 s a case): the closest, vnd, spreads by "
            f"{' and '.join(f'{s:.1f}' for s in v['spread (pp)'])} points over its seeds on these cases at "
            f"{min(secs):.0f}-{max(secs):.0f} s a run, and by up to "
            f"{agreement.loc['vnd']['spread (pp)'].max():.2f} points on the {len(agreement.loc['vnd'])} cases (table "
            "above). In an earlier exploratory run (not stored), tripling vnd's screened descents cut the spread "
            "of the lateral 6-insert "
            f"row at 60 rpm by a little over half, so on that evidence {tolerance_pp:g} points needs several times more "
            "descents again: minutes a case on one core, an order of magnitude over the budget. A search that uses "
            "the objective's structure is the open candidate (the mean energy over a revolution is a sum of pair "
            "interactions between inserts, so a row is a placement problem on a grid, which exact or branch-and-bound "
            "methods can certify); it is not built. Until then bitlab quotes the best-known row of a stored, "
            "documented study, re-evaluated live, and calls its reductions lower bounds of the model's optimum.")


def _motion_bullet(motion: str, verdict: pd.Series, cases: pd.DataFrame) -> str:
    opt, row = "bitlab optimum, converged model (%)", "thesis row, converged model (%)"
    thr = float(verdict["threshold (%)"])
    gain = cases[cases[opt] >= thr]
    rest = cases[cases[opt] < thr]
    best = cases[opt].idxmax()
    pays = verdict["pays off"] in (True, "yes")
    head = f"**{motion.capitalize()}: {'yes' if pays else 'no'}.**"
    text = (f"{head} bitlab's converged optima gain {thr:g} % or more in {len(gain)} of {int(verdict['cases'])} cases"
            + ("" if pays or gain.empty else f" ({'; '.join(case_label(k) for k in gain.index)})")
            + f", median {verdict['median, converged model (%)']:.1f} % (thesis model "
            f"{verdict['median, thesis model (%)']:.1f} %), up to {cases[opt].max():.1f} % ({case_label(best)})")
    if len(rest):
        names = "; ".join(case_label(k) for k in rest.index)
        text += (f"; in the other {len(rest)} ({names}) the even row is the optimum found" if rest[opt].max() < 0.05
                 else f"; in the other {len(rest)} they gain at most {rest[opt].max():.1f} %, the even row being the "
                 "optimum or nearly")
    worse = cases[cases[row] < 0]
    text += (f". The thesis's own rows gain {thr:g} % or more in the converged model in {int((cases[row] >= thr).sum())} "
             f"of these cases and are worse than the even row in {len(worse)}")
    if len(worse):
        text += f", by up to {-worse[row].min():.1f} % ({case_label(worse[row].idxmin())})"
    return text + "."


def converged_conclusion_markdown(five: pd.DataFrame, verdicts: pd.DataFrame, spread: pd.DataFrame,
                                  ratio: pd.DataFrame, tolerance_pp: float = TOLERANCE_PP) -> str:
    """The converged model's conclusion per motion, its seed agreement and its cost, as Markdown.

    Parameters
    ----------
    five : pandas.DataFrame
        :func:`bitlab.thesis.converged.five_way_table` (index table, motion, inserts, speeds).
    verdicts : pandas.DataFrame
        :func:`bitlab.thesis.converged.motion_verdicts` of ``five``.
    spread : pandas.DataFrame
        :func:`bitlab.thesis.converged.converged_spread` of the stored converged-model runs.
    ratio : pandas.DataFrame
        :func:`bitlab.thesis.converged.time_ratio` of the same runs.
    tolerance_pp : float, default :data:`~bitlab.thesis.search_evidence.TOLERANCE_PP`
        How close (percentage points) the seeds must agree.
    """
    opt, row = "bitlab optimum, converged model (%)", "thesis row, converged model (%)"
    motions = five.index.get_level_values("motion")
    bullets = [_motion_bullet(m, verdicts.loc[m], five[motions == m]) for m in verdicts.index]
    thr = float(verdicts["threshold (%)"].iloc[0])
    worse = int((five[row] < 0).sum())
    apart = spread[spread["spread (pp)"] > tolerance_pp].sort_values("spread (pp)", ascending=False)
    spreads = ", ".join(f"{r['spread (pp)']:.2f} points for {case_label(k)}" for k, r in apart.iterrows())
    per = ", ".join(f"{m} {ratio.loc[m, 'ratio (-)']:.1f}" for m in ratio.index if m != "all")
    top = five["claim (%)"].idxmax()
    headline = (f"The thesis's headline case ({case_label(top)}, claimed {five.loc[top, 'claim (%)']:.0f} %) gains "
                f"{fmt_pct(five.loc[top, opt], 1)} % on the converged model.")
    return (f"**Conclusion, per motion** (from the verdict table: a motion \"pays off\" when at least half of its "
            f"cases gain {thr:g} % or more on the converged model):\n\n" + "\n".join(f"* {b}" for b in bullets)
            + f"\n\n{headline} So uneven spacing still pays off physically, but not as the thesis's tables say: where the even "
            "row's insert-passing frequency sits near a low mode of the string it pays, often more than in the "
            f"thesis model (up to {five[opt].max():.0f} %), and where it does not, the even row is best and an uneven "
            "row is harmful. The thesis's published rows, optimised on a model that is not converged, are worse than "
            f"the even row in the converged model in {worse} of the {len(five)} cases (last column of the verdict "
            "table), so none of them should be built on this evidence.\n\n"
            f"**Seed agreement and cost on the converged model** (stored runs, seeds of the default method's normal budget). The "
            f"{int(spread['seeds'].min())} seeds agree within {tolerance_pp:g} points in "
            f"{int((spread['spread (pp)'] <= tolerance_pp).sum())} of {len(spread)} cases, most of them trivially "
            f"(where the even row is the optimum every seed finds it); they spread by {spreads}, so the converged "
            f"optima are lower bounds too. The searches took {ratio.loc['all', 'ratio (-)']:.1f} times as long on the "
            f"converged model as on the 16-element thesis model ({per} times; wall times of the same seeds run one "
            "after the other under the same load), far over the 3 times the target allows. Not measured here, but "
            "the likely costs are the larger modal basis the reduced evaluation keeps for the converged mesh and the "
            "superposition of overlapping pulses; a search on a coarser mesh under the same pulse with a final "
            "re-evaluation on the converged mesh is the first thing to try.")


def _optimum_words(key) -> str:
    """A key of :func:`bitlab.thesis.chapter6_tables.cross_speed_data` without its speed applied, as prose."""
    table, motion, inserts, optimised = key[:4]
    return f"the {motion} {int(inserts)}-insert optimum for {optimised} (Table {table})"


def cross_speed_markdown(data: pd.DataFrame, much_pct: float = 50.0) -> str:
    """What the cross-speed heat map shows of bitlab's optima, as Markdown (the thesis's sign: + is more energy).

    Parameters
    ----------
    data : pandas.DataFrame
        :func:`bitlab.thesis.chapter6_tables.cross_speed_data`.
    much_pct : float, default 50
        A rise (%) counted as large.
    """
    col = "bitlab optimum (%)"
    if col not in data:
        raise ValueError(f"data has no column {col!r}: pass bitlab.thesis.chapter6_tables.cross_speed_data(...)")
    worst = data[col].groupby(level=[0, 1, 2, 3], sort=False).agg(["max", "idxmax"])
    multi = worst.index.get_level_values("optimised for").str.contains("/")
    single, several = worst[~multi], worst[multi]
    up, big = single[single["max"] > 0], single[single["max"] > much_pct]
    top = single["max"].idxmax()
    calm = "; ".join(_optimum_words(k) for k in single[single["max"] <= 0].index) or "none"
    rises = several[several["max"] > 0]
    tail = ("" if rises.empty else "; the others raise it at one speed, by at most "
            f"{rises['max'].max():.1f} % (" + "; ".join(f"{_optimum_words(k)} at {r['idxmax'][4]:g} rpm"
                                                        for k, r in rises.iterrows()) + ")")
    verdict = ("so where a bit runs over a range of speeds the multi-speed objective is the one to use"
               if len(several) - len(rises) > len(several) / 2 else "so neither objective holds across speeds")
    return (f"**Across speeds** (bitlab's optima, from the heat map's data, in its sign): "
            f"{len(up)} of the {len(single)} single-speed optima raise the energy at one of their table's other "
            f"speeds, {len(big)} of them by more than {much_pct:g} % (the most: {_optimum_words(top)}, "
            f"{single.loc[top, 'max']:+.1f} % at {single.loc[top, 'idxmax'][4]:g} rpm); lower at every speed: {calm}. "
            f"The single-speed optima are speed-specific, as the thesis found. Of the {len(several)} multi-speed "
            f"optima, {len(several) - len(rises)} lower the energy at every speed{tail}: {verdict}.")
