"""The thesis's claims against bitlab's findings, each verdict computed against a stated tolerance (chapter 11).

:data:`CLAIMS` is a tuple of :class:`~bitlab.thesis.verdicts.Claim` records: the thesis's values are read
from ``data/thesis/`` through :mod:`bitlab.data` (or the chapter-6 readers built on it), bitlab's are
computed from the model in :class:`Evidence`, and each claim's rule turns the two into a verdict and a
reason written from the numbers. :func:`claims_table` runs them all.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from .. import data
from ..bearings import rating as br
from ..bearings.design import thesis_bearings, thesis_loads
from ..fe.models import thesis_drillstring
from ..vibration.excitation import insert_passing_frequency_hz
from . import chapter6 as c6
from . import compare
from .bearing_claims import BEARING_CLAIMS
from .verdicts import NOT, PARTLY, REPRODUCED, Claim, assess, first_that_holds, within

__all__ = ["CLAIMS", "Evidence", "claims_table"]


@dataclass
class Evidence:
    """What bitlab's side of the claims is computed from.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model of section 4.4 (:func:`bitlab.thesis_drillstring` by default).
    chapter6_table : pandas.DataFrame
        :func:`bitlab.thesis.chapter6.results_table` of bitlab's optima.
    """

    drillstring: object
    chapter6_table: pd.DataFrame

    def frequencies(self, motion: str, n: int) -> np.ndarray:
        """The first ``n`` natural frequencies (Hz) of ``motion`` ("lateral", "axial", "torsional").

        Parameters
        ----------
        motion : str
            "lateral", "axial" or "torsional".
        n : int
            Number of frequencies.
        """
        return self.drillstring.natural_frequencies(motion)[:n]

    def case_row(self, table: str, **match) -> pd.Series:
        """The row of the chapter-6 table of Table ``table`` whose columns equal ``match``.

        Parameters
        ----------
        table : str
            The chapter-6 table, e.g. ``"6-9"``.
        **match
            Column values the row must have, e.g. ``motion="axial", n_inserts=20``.
        """
        t = self.chapter6_table
        sel = t["table"] == table
        for k, v in match.items():
            sel &= t[k] == v
        return t[sel].iloc[0]

    @cached_property
    def bearings(self) -> dict:
        """Table 8-4's bearings under ISO 281 and under the thesis's reading: {"iso"/"thesis": {name: bearing}}."""
        return {"iso": thesis_bearings(br.ISO), "thesis": thesis_bearings(br.THESIS_READING)}

    @cached_property
    def loads(self) -> dict:
        """The bearing loads of eqs. 9-8..9-11: {"back"/"front": loads}, N."""
        return thesis_loads()




def _published_frequencies():
    f = {m: data.natural_frequencies(m).to_numpy() for m in ("lateral", "torsional", "axial")}
    return {"lat": f["lateral"], "tor": f["torsional"], "ax": f["axial"]}


def _bitlab_frequencies(ev):
    th = _published_frequencies()
    lat, tor, ax = (ev.frequencies(m, len(th[k])) for m, k in (("lateral", "lat"), ("torsional", "tor"), ("axial", "ax")))
    return {"b_lat": lat, "b_tor": tor, "b_ax": ax, "d_lat": float(np.abs(lat - th["lat"]).max()),
            "d_torax": float(max(np.abs(tor - th["tor"]).max(), np.abs(ax - th["ax"]).max()))}


def _rod_estimates():
    stated, rc = data.text_values(), compare.rod_checks()
    return {"est_tor": stated["eq_6-2_torsional_estimate_hz"], "est_ax": stated["eq_6-4_axial_estimate_hz"],
            "fe_tor": float(data.natural_frequencies("torsional").iloc[0]),
            "fe_ax": float(data.natural_frequencies("axial").iloc[0]),
            "b_est": rc["one-element estimate (Hz)"].to_numpy(), "b_exact": rc["exact c/4L (Hz)"].to_numpy(),
            "b_fe": rc["FE, 16 elements (Hz)"].to_numpy()}


def _judge_rod(th, bl, tol):
    same_numbers = within(np.round(th["b_est"], 1) - [th["est_tor"], th["est_ax"]], 0.0)
    close = within(100 * (th["b_est"] / th["b_fe"] - 1), tol)
    return first_that_holds(same_numbers and close, same_numbers)


def _rod_gaps(ev):
    r = _rod_estimates()
    return {"est_gap": float(np.max(100 * (r["b_est"] / r["b_fe"] - 1))),
            "exact_gap": float(np.max(np.abs(100 * (r["b_exact"] / r["b_fe"] - 1))))}


def _chevallier_published():
    t = data.load_table("6-1")
    return {"printed_diff": float((100 * (t["new_model_hz"] / t["chevallier_hz"] - 1)).abs().max())}


def _resonance_published():
    s = data.text_values()
    return {"n": int(s["resonance_example_inserts"]), "rpm": s["resonance_example_rpm"],
            "f_stated": s["resonance_example_excitation_hz"], "ax2": float(data.natural_frequencies("axial").loc[2])}


def _resonance_bitlab(ev):
    th = _resonance_published()
    f = float(insert_passing_frequency_hz(th["n"], th["rpm"]))
    b_ax2 = float(ev.frequencies("axial", 2)[1])
    return {"f": f, "b_ax2": b_ax2, "detune": 100 * (f / b_ax2 - 1), "off_stated": 100 * (f / th["f_stated"] - 1)}


def _reductions_published():
    claims = np.array([c6.thesis_reduction(c) for c in c6.cases()])
    return {"n_cases": len(claims), "claim_min": claims.min(), "claim_max": claims.max(), "claims": claims}


def _reductions_bitlab(ev):
    t = ev.chapter6_table
    rows = [c6.evaluate_pattern(c, c6.thesis_pattern(c), drillstring=ev.drillstring) for c in c6.cases()]
    return {"n_thesis_rows": int(np.sum(np.array(rows) > 0)), "n_optima": int((t["bitlab optimum (%)"] > 0).sum()),
            "opt_min": t["bitlab optimum (%)"].min(), "opt_max": t["bitlab optimum (%)"].max(),
            "n_close": int(((t["thesis pattern in bitlab (%)"] - t["thesis claim (%)"]).abs() <= 5 + 1e-12).sum()),
            "n_reach": int((t["optimum - claim"] >= 0).sum())}


def _judge_reduce(th, bl, tol):
    n = th["n_cases"]
    return first_that_holds(bl["n_optima"] == n, bl["n_optima"] > n / 2)


def _judge_published(th, bl, tol):
    n = th["n_cases"]
    return first_that_holds(bl["n_close"] == n, max(bl["n_close"], bl["n_reach"]) >= n / 2)


def _one_case(table, motion, pattern):
    def published():
        case = c6.Case(table, motion, 20, pattern)
        return {"claim_pct": c6.thesis_reduction(case), "cross": {round(r): v for r, v in c6.thesis_cross_speed(case).items()}}

    def bitlab(ev):
        r = ev.case_row(table, motion=motion, speeds=pattern)
        return {"row_pct": float(r["thesis pattern in bitlab (%)"]), "opt_pct": float(r["bitlab optimum (%)"])}
    return published, bitlab


def _judge_case(th, bl, tol):
    return first_that_holds(within(bl["row_pct"] - th["claim_pct"], tol), bl["opt_pct"] >= th["claim_pct"] - tol)


def _lateral_band_bitlab(ev):
    out = _one_case("6-11", "lateral", "60-75-90")[1](ev)
    f = float(insert_passing_frequency_hz(20, 75.0))
    lat = ev.drillstring.natural_frequencies("lateral")
    nearest = lat[np.argmin(np.abs(lat - f))]
    return {**out, "detune_75": 100 * abs(f / nearest - 1)}


def _original_published():
    case = c6.Case("6-3", "lateral", 20, "150")
    orig = c6.thesis_pattern(case, "original")
    off = orig[np.abs(orig / 18 - np.round(orig / 18)) > 1e-9]
    return {"off_grid": ", ".join(f"{a:.0f}" for a in off[:3]), "copied": bool(np.array_equal(np.round(c6.thesis_pattern(case)), orig))}


def _original_bitlab(ev):
    err_even, err_orig = [], []
    for c in (c for c in c6.cases() if c.n_inserts == 20):
        pat, claim = c6.thesis_pattern(c), c6.thesis_reduction(c)
        err_even.append(abs(c6.evaluate_pattern(c, pat, drillstring=ev.drillstring) - claim))
        err_orig.append(abs(c6.evaluate_pattern(c, pat, drillstring=ev.drillstring, baseline=c6.thesis_pattern(c, "original")) - claim))
    return {"err_even": float(np.mean(err_even)), "err_orig": float(np.mean(err_orig))}


def _judge_original(th, bl, tol):
    if bl["err_even"] < bl["err_orig"] - tol:
        return NOT
    return first_that_holds(bl["err_orig"] < bl["err_even"] - tol, True)


CLAIMS = (
    Claim("Table 6-1: lateral frequencies of the new model", _published_frequencies, _bitlab_frequencies, 0.005, "Hz",
          "reproduced if every mode is within half the printed digit, else partly",
          lambda th, bl, tol: first_that_holds(within(bl["d_lat"], tol), True),
          ("{lat[0]:.2f} ... {lat[8]:.2f} Hz", "{b_lat[0]:.3f} ... {b_lat[8]:.3f} Hz"),
          {REPRODUCED: "same FE model; every mode agrees to the printed 0.01 Hz (largest difference {d_lat:.4f} Hz)",
           PARTLY: "a mode differs by {d_lat:.3f} Hz, more than the printed precision allows"}),
    Claim("Tables 6-4, 6-7: torsional and axial frequencies", _published_frequencies, _bitlab_frequencies, 0.05, "Hz",
          "reproduced if every mode is within half the printed digit, else partly",
          lambda th, bl, tol: first_that_holds(within(bl["d_torax"], tol), True),
          ("{tor[0]:.1f} ... {tor[4]:.1f}; {ax[0]:.1f} ... {ax[4]:.1f} Hz",
           "{b_tor[0]:.2f} ... {b_tor[4]:.2f}; {b_ax[0]:.2f} ... {b_ax[4]:.2f} Hz"),
          {REPRODUCED: "agree to the printed 0.1 Hz (largest difference {d_torax:.3f} Hz)",
           PARTLY: "a mode differs by {d_torax:.2f} Hz, more than the printed precision allows"}),
    Claim("Eqs. 6-2, 6-4: the analytic check is 'very close'", _rod_estimates, _rod_gaps, 5.0, "%",
          "reproduced if bitlab's one-element estimates give the printed numbers and lie within the tolerance of "
          "the FE frequencies; partly if only the numbers agree", _judge_rod,
          ("{est_tor:g} and {est_ax:g} Hz vs {fe_tor:g} and {fe_ax:g} Hz",
           "one-element estimate {b_est[0]:.1f}, {b_est[1]:.1f} Hz; exact c/4L {b_exact[0]:.2f}, {b_exact[1]:.2f} Hz"),
          {REPRODUCED: "the one-element estimate is within {est_gap:.1f} % of the FE model",
           PARTLY: "the one-element estimate is {est_gap:.0f} % high by construction (more than {tol:g} %); the exact "
                   "rod solution matches the FE model to {exact_gap:.2f} %",
           NOT: "bitlab's one-element estimates {b_est[0]:.2f}, {b_est[1]:.2f} Hz do not give the printed numbers"}),
    Claim("Table 6-1: the new model and Chevallier's agree closely", _chevallier_published,
          lambda ev: {"rebuilt_diff": float(compare.chevallier_table()["relative (%)"].abs().max())}, 1.0, "%",
          "reproduced if bitlab's rebuild of Chevallier's model (Table 4-1) is within the tolerance of his printed "
          "column, else partly (the comparison then rests on the printed column alone)",
          lambda th, bl, tol: first_that_holds(within(bl["rebuilt_diff"], tol), True),
          ("differences up to {printed_diff:.0f} %",
           "bitlab's reading of Table 4-1 within {rebuilt_diff:.1f} % of Chevallier's column"),
          {REPRODUCED: "bitlab's rebuild of Table 4-1 reproduces Chevallier's column",
           PARTLY: "bitlab's rebuild is {rebuilt_diff:.1f} % off: Table 4-1 is inconsistent (192 m of elements for a "
                   "38 m BHA) and Chevallier's mud added mass is not printed"}),
    Claim("Ch. 11: 20 inserts at 150 rpm excite ~100 Hz, the second axial mode", _resonance_published,
          _resonance_bitlab, 2.0, "%",
          "reproduced if the even row's insert rate is within the tolerance of both the stated 100 Hz and bitlab's "
          "second axial mode; partly if of one of them",
          lambda th, bl, tol: first_that_holds(within([bl["detune"], bl["off_stated"]], tol),
                                               within(bl["detune"], tol) or within(bl["off_stated"], tol)),
          ("{f_stated:g} Hz vs {ax2:g} Hz", "{f:.1f} Hz vs {b_ax2:.2f} Hz"),
          {REPRODUCED: "{detune:+.1f} % from the mode; needs the cone to turn twice per bit revolution, not 'd/D = 2'",
           PARTLY: "the insert rate {f:.1f} Hz is {detune:+.1f} % from the second axial mode ({b_ax2:.2f} Hz)",
           NOT: "the insert rate {f:.1f} Hz is neither the stated {f_stated:g} Hz nor near the second axial mode"}),
    Claim("Ch. 6: uneven rows reduce the vibratory energy", _reductions_published, _reductions_bitlab, 0.0, "%",
          "reproduced if bitlab's optimum reduces the energy (reduction above the tolerance) in every case; "
          "partly if in more than half", _judge_reduce,
          ("{n_cases} optima, reductions {claim_min:.0f}-{claim_max:.0f} %",
           "the thesis's own rows reduce it in {n_thesis_rows} of {n_cases} cases; bitlab's optima in {n_optima} of "
           "{n_cases} ({opt_min:.0f}-{opt_max:.0f} %)"),
          {REPRODUCED: "the effect is real and larger than reported once the search is better (up to {opt_max:.0f} % "
                       "against {claim_max:.0f} %)",
           PARTLY: "bitlab's optima reduce the energy in only {n_optima} of {n_cases} cases",
           NOT: "bitlab's optima reduce the energy in only {n_optima} of {n_cases} cases"}),
    Claim("Tables 6-2 ... 6-11: the published reductions of the published rows", _reductions_published,
          _reductions_bitlab, 5.0, "points",
          "reproduced if every published row, evaluated exactly, is within the tolerance of its claim; partly if "
          "at least half are, or bitlab's optima reach at least half the claims", _judge_published,
          ("{n_cases} numbers", "{n_close} of {n_cases} within 5 points when the published rows are evaluated exactly; "
                                "bitlab's optima reach the claim in {n_reach} of {n_cases}"),
          {REPRODUCED: "every published reduction is reproduced",
           PARTLY: "{n_close} of {n_cases} reproduced; several axial/torsional claims match a time-stepped evaluation "
                   "with a 1 ms step, not the exact steady state (notebook 06)",
           NOT: "only {n_close} of {n_cases} reproduced and bitlab's optima reach only {n_reach}"}),
    Claim("Ch. 11: the irregular row cuts the 100 Hz resonance by 84 %", *_one_case("6-9", "axial", "150"), 5.0,
          "points", "reproduced if the published row gives the claim within the tolerance; partly if only bitlab's "
          "optimum reaches it", _judge_case,
          ("{claim_pct:.0f} %", "thesis row {row_pct:.1f} %, bitlab optimum {opt_pct:.1f} %"),
          {REPRODUCED: "resonant cases are where uneven spacing pays most ({row_pct:.1f} % against {claim_pct:.0f} %)",
           PARTLY: "the published row gives only {row_pct:.1f} %; bitlab's optimum reaches {opt_pct:.1f} %",
           NOT: "neither the published row ({row_pct:.1f} %) nor bitlab's optimum ({opt_pct:.1f} %) reaches it"}),
    Claim("Table 6-11: lateral, 20 inserts, 60-90 rpm: 51 %", _one_case("6-11", "lateral", "60-75-90")[0],
          _lateral_band_bitlab, 5.0, "points",
          "reproduced if the published row gives the claim within the tolerance; partly if only bitlab's optimum "
          "reaches it", _judge_case,
          ("{claim_pct:.0f} %", "thesis row {row_pct:.1f} %, bitlab optimum {opt_pct:.1f} %"),
          {REPRODUCED: "the published row gives {row_pct:.1f} % against {claim_pct:.0f} %",
           PARTLY: "the published row gives only {row_pct:.1f} %; bitlab's optimum reaches {opt_pct:.1f} %",
           NOT: "rests on a {cross[75]:.0f} % change at 75 rpm, {detune_75:.1f} % from a lateral mode, that the "
                "exact evaluation does not show"}),
    Claim("Ch. 6: the 20-insert 'Original' column is the baseline", _original_published, _original_bitlab, 1.0, "points",
          "reproduced if the published reductions fit the printed column better than the even row by more than the "
          "tolerance (mean |reduction - claim| over the 20-insert cases), not reproduced if they fit the even row "
          "better, else partly", _judge_original,
          ("{off_grid} ... among multiples of 18",
           "mean |bitlab - claim| {err_even:.1f} points against the even row, {err_orig:.1f} against the printed column"),
          {REPRODUCED: "the reductions fit the printed column better",
           PARTLY: "the two baselines fit the reductions equally well",
           NOT: "the reductions fit the even row better; the column is Table 6-3's 150 rpm optimum rounded "
                "(copied: {copied}); bitlab reports every reduction against the even row"}),
    *BEARING_CLAIMS,
)


def claims_table(chapter6_table: pd.DataFrame | None = None, drillstring=None, claims=CLAIMS) -> pd.DataFrame:
    """One row per claim: what the thesis says, what bitlab finds, the tolerance, the verdict and why.

    Parameters
    ----------
    chapter6_table : pandas.DataFrame, optional
        :func:`bitlab.thesis.chapter6.results_table` of bitlab's optima (computed if omitted: 24
        optimisations, slow).
    drillstring : Drillstring, optional
        The model the vibration claims are checked on (default :func:`bitlab.thesis_drillstring`).
    claims : tuple of Claim
        The claims to check (default :data:`CLAIMS`).

    Returns
    -------
    pandas.DataFrame
        Columns ``claim``, ``thesis``, ``bitlab``, ``tolerance``, ``verdict``, ``reason``.
    """
    if chapter6_table is None:
        chapter6_table = c6.results_table(c6.optimise_cases())
    evidence = Evidence(drillstring or thesis_drillstring(), chapter6_table)
    return pd.DataFrame([assess(c, evidence) for c in claims])
