"""Notebook 11's paragraphs that quote results, generated from the studies the notebook has just run.

Each function takes the study's output as the notebook holds it and returns Markdown, so the text and the
tables beside it cannot disagree: manufacturing tolerance (:func:`tolerance_markdown`), mesh convergence on
both models (:func:`mesh_markdown`) and the damping study (:func:`damping_markdown`).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from . import chapter11 as ch11

__all__ = ["damping_markdown", "mesh_markdown", "tolerance_markdown"]


def tolerance_markdown(tol: pd.DataFrame, tolerance_deg: float) -> str:
    """What rounding and random angle errors cost the nominal and the robust optimum, as Markdown.

    Parameters
    ----------
    tol : pandas.DataFrame
        The first result of :func:`bitlab.thesis.chapter11.tolerance_study` (rows "nominal optimum", "robust
        optimum"; columns as designed, rounded to whole degrees, and the 5th, median and 95th percentile
        under the errors, %).
    tolerance_deg : float
        The +- error of each angle the study drew, degrees.
    """
    if list(tol.index) != ["nominal optimum", "robust optimum"]:
        raise ValueError(f"tol: expected the rows 'nominal optimum', 'robust optimum' of tolerance_study, got {list(tol.index)}")
    designed, rounded, median = tol.columns[0], tol.columns[1], tol.columns[3]
    n, r = tol.loc["nominal optimum"], tol.loc["robust optimum"]
    loss_round, loss_err = n[designed] - n[rounded], n[designed] - n[median]
    robust_less = (r[designed] - r[rounded] < loss_round) and (r[designed] - r[median] < loss_err)
    nominal = (f"and, here, even has a slightly better nominal reduction ({r[designed]:.1f} % against "
               f"{n[designed]:.1f} %), the averaged objective having led the search to a broader valley"
               if r[designed] > n[designed] else f"at a nominal reduction of {r[designed]:.1f} %")
    return (f"Precision matters in this case: merely rounding the nominal optimum to whole degrees costs "
            f"{loss_round:.0f} points ({n[designed]:.1f} % to {n[rounded]:.1f} %), and random errors of "
            f"±{tolerance_deg:g}° cost a median {loss_err:.0f} points. The robust row loses "
            f"{'less under both' if robust_less else 'about as much'} ({r[rounded]:.1f} % rounded, median "
            f"{r[median]:.1f} % under errors) {nominal}. Insert positions should be held to a fraction of a degree, "
            "or the row designed for its tolerance. (The thesis published its rows rounded to whole degrees.)")


def _settled_from(series: pd.Series, digits: int = 4) -> int:
    """The coarsest mesh from which ``series`` (indexed by elements) equals its finest value to ``digits`` digits."""
    fmt = f"{{:.{digits}g}}"
    last = fmt.format(series.iloc[-1])
    same = [fmt.format(v) == last for v in series]
    first = len(same) - (same[::-1].index(False) if False in same else len(same))
    return int(series.index[first])


def _point_paragraph(study: pd.DataFrame, both: pd.DataFrame, prefixes, motion: str) -> str:
    even, opt = "even energy (J)", "16-element optimum, reduction (%)"
    reopt = "re-optimised, at least (%)"
    first, last = study.index[0], study.index[-1]
    growth = {p: both[f"{p}: even, point (J)"].iloc[-1] / both[f"{p}: even, point (J)"].iloc[0] for p in prefixes}
    mode = both["2nd mode (Hz)"]
    return ("**The answer, for this case: under the thesis's point impulse no mesh is converged.** The even row's "
            f"energy rises by {100 * (study[even].iloc[-1] / study[even].iloc[0] - 1):.0f} % from {first} to {last} "
            f"elements and keeps rising ({growth[prefixes[0]]:.2f} times its {both.index[0]}-element value at "
            f"{both.index[-1]} elements; {growth[prefixes[1]]:.1f} times for {prefixes[1]}), while the second "
            f"{motion}mode, the one the excitation sits on, has settled at {mode.loc[last]:.2f} Hz to four digits by {last} elements "
            f"(it ends at {mode.iloc[-1]:.2f} Hz): refining the mesh hardly moves that mode, so it is not what drives "
            "the rise. A point impulse on a continuum carries unbounded energy: the energy it gives the string grows "
            "with the sum of the squared bit mode shapes, and every refinement adds modes that carry a share no "
            f"spacing can remove. The {first}-element optimum's {study[opt].iloc[0]:.1f} % falls to "
            f"{study[opt].iloc[-1]:.1f} % on {last} elements (at least {study[reopt].iloc[-1]:.0f} % for a row "
            f"re-optimised there from the {first}-element optimum and random rows; a re-optimised row is a local "
            "optimum of a few starts, and another BLAS thread count or kernel ends it on a neighbouring optimum a "
            "few hundredths of a point away, so the table gives its reduction to the whole percent that holds for "
            "all of them: "
            "`bitlab.thesis.chapter11.mesh_study_table`), and no finer point-impulse mesh settles it.")


def mesh_markdown(mesh, both: pd.DataFrame, case=None) -> str:
    """Mesh convergence of the objective and of the optimum on both models, as Markdown.

    Parameters
    ----------
    mesh : MeshStudy
        :func:`bitlab.thesis.studies.mesh_study` (point impulse), shown through
        :func:`bitlab.thesis.chapter11.mesh_study_table`.
    both : pandas.DataFrame
        The first result of :func:`bitlab.thesis.chapter11.mesh_models_table` (index elements; the second mode
        and, per insert count, the even row's energy under the point impulse and the pulse and the pulse
        optimum's reduction).
    case : tuple, optional
        The study's case ``(motion, inserts, rpm)``; it names the motion and speed in the text (default: none).

    Returns
    -------
    str
        Two paragraphs: the point impulse (no mesh converged) and the contact pulse (converged).
    """
    # the study as notebook 11 shows it (re-optimised columns to their stable precision), raw or already shown
    study = mesh if "re-optimised, at least (%)" in getattr(mesh, "columns", ()) else ch11.mesh_study_table(mesh)
    both = both.apply(pd.to_numeric)            # the energies are stored as their four printed digits
    prefixes = [c.split(":")[0] for c in both.columns if c.endswith(": even, point (J)")]
    if len(prefixes) != 2:
        raise ValueError(f"both: expected two insert counts in the columns of mesh_models_table, got {prefixes}")
    settled = {p: _settled_from(both[f"{p}: even, pulse (J)"]) for p in prefixes}
    moves = max(float(np.ptp(both[f"{p}: pulse optimum (%)"])) for p in prefixes)
    dense, sparse = (both[f"{p}: pulse optimum (%)"] for p in prefixes)
    first = int(both.index[0])
    where = " and ".join(f"{'on every mesh from ' if settled[p] == first else 'from '}{settled[p]} elements for {p}"
                         for p in prefixes)
    dense_text = ("the even row is already the best row found (0 % reduction on every mesh), which is also why "
                  "those rows look perfectly mesh-converged" if dense.abs().max() < 0.05 else
                  f"the pulse optimum cuts the converged energy by {dense.iloc[-1]:.1f} %")
    motion, at = (f"{case[0]} ", f" at {float(case[2]):g} rpm") if case else ("", "")
    return (_point_paragraph(study, both, prefixes, motion) + "\n\n"
            f"Under the contact pulse the objective converges: the even row's energy is the same to four digits "
            f"{where}, up to {both.index[-1]} elements, and the pulse optimum moves by at most {max(moves, 0.1):.1f} "
            f"point. The physical conclusion for this case changes, too. With {prefixes[0]}{at} the even row's "
            "insert-passing frequency falls on the first zero of the default pulse's spectrum (at 1.5/d), and the "
            "strain energy of the static deflection under the mean force, which no spacing changes and which a "
            f"uniform bar gets exactly on any mesh, is almost all of the objective: {dense_text}; with {prefixes[1]}, "
            f"whose pulses do not overlap, the optimum cuts the converged energy by {sparse.iloc[-1]:.1f} %. The "
            "contact duration decides whether uneven spacing pays, and it is an assumption until measured "
            "(notebook 05 shows how the results move with it).")


def damping_markdown(damp: pd.DataFrame, both, ratios=(0.05, 0.10), case=None) -> str:
    """How the reductions move with the damping ratio, on the thesis's model and on the converged one, as Markdown.

    Parameters
    ----------
    damp : pandas.DataFrame
        The first result of :func:`bitlab.thesis.chapter11.damping_models` (index damping ratio; the 1 %
        optimum's and the re-optimised row's reductions, %).
    both : dict or pandas.DataFrame
        Its second result, or :func:`bitlab.thesis.chapter11.damping_models_table` of it.
    ratios : pair of float, default (0.05, 0.10)
        The two damping ratios the text quotes (rows of ``damp``).
    case : tuple, optional
        The study's (motion, inserts, rpm), whose speed the text names when given.
    """
    table = both if isinstance(both, pd.DataFrame) else ch11.damping_models_table(both)
    missing = [r for r in ratios if not np.isclose(damp.index.to_numpy(float), r).any()]
    if missing:
        raise ValueError(f"ratios = {ratios!r}: {missing} not among the study's damping ratios {list(damp.index)}")
    row = {r: damp.index[np.isclose(damp.index.to_numpy(float), r)][0] for r in ratios}
    one, re_ = "1 % optimum, reduction (%)", "re-optimised, reduction (%)"
    (dense, sparse), (a, b) = list(dict.fromkeys(table.columns.get_level_values(0))), ratios
    (pt16, pt128), pulse = (f"{e} el., point: 1 % optimum (%)" for e in (16, 128)), "256 el., pulse: re-optimised (%)"
    first, low, high = table.index[0], table.index[0], table.index[-1]
    s = table[sparse]
    d128 = table[(dense, pt128)]
    quiet = table[(dense, pulse)].abs().max() < 0.05
    pct = (lambda r: f"{100 * float(r):g} %")
    at = f" at {float(case[2]):g} rpm" if case else ""
    return ("On the thesis's model (16 elements, point impulses) the benefit of uneven spacing shrinks as damping "
            "grows: with heavy damping each impulse's response dies before the next arrives, so timing matters less "
            "and the energy approaches that of independent impulses. The row optimised for 1 % damping keeps a "
            f"reduction over the lower part of the published range ({damp.loc[row[a], one]:.0f} % at {pct(a)}, "
            f"{damp.loc[row[b], one]:.0f} % at {pct(b)}), and re-optimising adds a few points "
            f"({damp.loc[row[a], re_]:.1f} % and {damp.loc[row[b], re_]:.1f} %); the thesis's 1 % is the most "
            f"favourable assumption. These numbers are mesh-dependent as well (table below): the same row's "
            f"{damp.loc[row[a], one]:.0f} % at {pct(a)} damping is {d128.iloc[_pos(table, a)]:.0f} % on 128 elements, "
            f"and the {sparse.replace(' inserts', '-insert')} row's {s[pt16].iloc[0]:.0f} % at {pct(first)} is {s[pt128].iloc[0]:.1f} %.\n\n"
            "On the converged model (the contact pulse on 256 elements) the answer does not depend on the mesh: for "
            f"{dense}{at} there is {'nothing to gain at any damping (the overlapping pulses make the even row best)' if quiet else 'a gain'}"
            f", while for {sparse} a re-optimised row keeps most of its benefit up to {pct(b)} damping "
            f"({s[pulse].iloc[0]:.1f} % at {pct(low)}, {s[pulse].iloc[_pos(table, b)]:.1f} % at {pct(b)}) and still "
            f"{s[pulse].iloc[-1]:.1f} % at {pct(high)}. Either way a field campaign (the rig of chapter 10) would "
            "have to establish the real damping, and the contact duration, before the reductions can be quoted.")


def _pos(table: pd.DataFrame, ratio: float) -> int:
    return int(np.flatnonzero(np.isclose(table.index.to_numpy(float), ratio))[0])
