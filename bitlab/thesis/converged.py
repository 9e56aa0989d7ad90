"""Chapter 6 on the converged model: the 24 optima under a finite contact pulse on a converged mesh (issue 10).

The thesis's model (16 elements, point impulses) does not converge with the mesh
(:mod:`bitlab.thesis.convergence`); under the default half-sine contact pulse
(:data:`bitlab.DEFAULT_PULSE_S`) the even row's energy and the optimum's reduction change by less than 1 %
from :data:`CONVERGED_ELEMENTS` elements to twice as many. :func:`converged_runs` optimises every case on
both models for the same seeds, timing each run (``benchmarks/chapter6_search.py converged`` writes
``results/chapter6_converged_optima.csv``); :func:`five_way_table` puts, per case, the thesis's claim, its row
and bitlab's optimum on the thesis model and on the converged model side by side, every row re-evaluated;
:func:`motion_verdicts` concludes per motion.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..fe.models import thesis_drillstring
from ..vibration.contact import DEFAULT_PULSE_S
from .chapter6 import cases, evaluate_pattern, thesis_pattern, thesis_reduction
from .search_evidence import KEY, append_row, case_key, one_run, parse_row

__all__ = ["CONVERGED_ELEMENTS", "converged_drillstring", "converged_optima", "converged_runs", "converged_spread", "five_way_table",
           "motion_verdicts", "passing_table", "time_ratio", "zero_cause", "SPECTRAL_ZERO_WEIGHT",
           "STATIC_FLOOR_PCT"]

#: elements of the converged model (256 -> 512 moves the even row's energy and the optimum by < 1 %)
CONVERGED_ELEMENTS = 256


def converged_drillstring(elements: int = CONVERGED_ELEMENTS):
    """The thesis drillstring (Table 4-1 geometry) meshed with ``elements`` elements.

    Parameters
    ----------
    elements : int, default 256
        Number of elements.
    """
    return thesis_drillstring(int(elements))


def converged_runs(case_list=None, seeds=(0, 1, 2), method: str = "best", elements: int = CONVERGED_ELEMENTS,
                   pulse_s: float = DEFAULT_PULSE_S, budget: str = "normal", checkpoint=None) -> pd.DataFrame:
    """Optimise every case on the thesis model and on the converged model, seed by seed, interleaved.

    Parameters
    ----------
    case_list : list of Case, optional
        Default: all 24.
    seeds : sequence of int
        Seeds of :func:`bitlab.optimise_row`.
    method : str
        Of :func:`bitlab.optimise_row`.
    elements : int
        Elements of the converged model.
    pulse_s : float
        Contact pulse of the converged model, s.
    budget : str
        Of :func:`bitlab.optimise_row`.
    checkpoint : str or Path, optional
        A CSV each finished run is appended to (seed by seed over all cases).

    Returns
    -------
    pandas.DataFrame
        :func:`bitlab.thesis.search_evidence.seed_runs` columns plus ``model`` ("thesis": 16 elements, point
        impulse; "converged"); the two runs of one (case, seed) follow each other, so their ``seconds`` compare
        under the same machine load.
    """
    rows = []
    for s in seeds:
        for c in list(case_list or cases()):
            for model, ne, p in (("thesis", 16, 0.0), ("converged", int(elements), float(pulse_s))):
                rows.append(one_run(c, method, int(s), budget, ne, p) | {"model": model})
                if checkpoint is not None:
                    append_row(checkpoint, rows[-1])
    return pd.DataFrame(rows)


def converged_optima(runs: pd.DataFrame) -> dict:
    """{Case: angles (degrees)} of the best converged-model row over the seeds of ``runs``.

    Parameters
    ----------
    runs : pandas.DataFrame
        The table of :func:`converged_runs`.
    """
    conv = runs[runs["model"] == "converged"]
    by_key = {case_key(c): c for c in cases()}
    out = {}
    for key, grp in conv.groupby(KEY, sort=False):
        out[by_key[tuple(key)]] = parse_row(grp.loc[grp["reduction_pct"].idxmax(), "angles_deg"])
    return out


def converged_spread(runs: pd.DataFrame, model: str = "converged") -> pd.DataFrame:
    """Seed agreement of the ``model`` runs ("converged" or "thesis") of :func:`converged_runs`: per case (index
    KEY) the seeds, min, max and spread (pp, to 0.01) of the reduction, the median evaluations and seconds per run.

    Parameters
    ----------
    runs : pandas.DataFrame
        Of :func:`converged_runs` (reduction in %, seconds, evaluations).
    model : {"converged", "thesis"}
        Which model's runs.
    """
    g = runs[runs["model"] == model].groupby(KEY, sort=False)
    out = pd.DataFrame({"seeds": g["seed"].nunique(), "min (%)": g["reduction_pct"].min(),
                        "max (%)": g["reduction_pct"].max()})
    out["spread (pp)"] = (out["max (%)"] - out["min (%)"]).round(2)
    if "evaluations" in runs:
        out["median evaluations"] = g["evaluations"].median()
    out["median time (s)"] = g["seconds"].median()
    return out


def time_ratio(runs: pd.DataFrame) -> pd.DataFrame:
    """Per motion and overall: total seconds of the converged-model runs over those of the thesis-model runs.

    Columns: thesis (s), converged (s), ratio (-); index the motions and "all".

    Parameters
    ----------
    runs : pandas.DataFrame
        The table of :func:`converged_runs`, with the thesis-model and converged-model runs.
    """
    t = runs.pivot_table(index="motion", columns="model", values="seconds", aggfunc="sum")
    t.loc["all"] = t.sum()
    out = pd.DataFrame({"thesis (s)": t["thesis"], "converged (s)": t["converged"]})
    out["ratio (-)"] = out["converged (s)"] / out["thesis (s)"]
    return out


def five_way_table(thesis_optima: dict, converged: dict, elements: int = CONVERGED_ELEMENTS,
                   pulse_s: float = DEFAULT_PULSE_S) -> pd.DataFrame:
    """Per case: the thesis's claim and four live evaluations, reductions against the even row (%).

    Parameters
    ----------
    thesis_optima : dict
        {Case: angles} of bitlab's optima on the thesis model (e.g. the best-known rows).
    converged : dict
        {Case: angles} of bitlab's optima on the converged model (:func:`converged_optima`); a case missing
        from it gets NaN.
    elements : int
        Elements of the converged model.
    pulse_s : float
        Contact pulse of the converged model, s.

    Returns
    -------
    pandas.DataFrame
        Index KEY; columns "claim (%)", "thesis row, thesis model (%)", "bitlab optimum, thesis model (%)",
        "thesis row, converged model (%)", "bitlab optimum, converged model (%)".
    """
    from ..vibration.energy import energy_model
    from ..vibration.reduction import reduction_pct
    from ..vibration.excitation import even_row

    string = converged_drillstring(elements)
    rows = []
    for c, best in thesis_optima.items():
        m = energy_model(string, c.motion, 0.01, 1.0, float(pulse_s), 1e-6)
        e0 = np.mean([m.rms(even_row(c.n_inserts), r, 2.0) for r in c.rpms])

        def conv(a):
            return float(reduction_pct(np.mean([m.rms(np.asarray(a, float), r, 2.0) for r in c.rpms]), e0))

        p = thesis_pattern(c)
        rows.append(dict(zip(KEY, case_key(c))) | {
            "claim (%)": thesis_reduction(c), "thesis row, thesis model (%)": evaluate_pattern(c, p),
            "bitlab optimum, thesis model (%)": evaluate_pattern(c, best),
            "thesis row, converged model (%)": conv(p),
            "bitlab optimum, converged model (%)": conv(converged[c]) if c in converged else np.nan})
    return pd.DataFrame(rows).set_index(KEY)


def passing_table(table: pd.DataFrame, elements: int = CONVERGED_ELEMENTS, pulse_s: float = DEFAULT_PULSE_S,
                  cone_to_bit_ratio: float = 2.0) -> pd.DataFrame:
    """Why the converged model differs, per single-speed case of ``table`` (:func:`five_way_table`).

    The even row excites only the harmonics of its insert-passing frequency f_p = N x cone speed; an uneven
    row spreads the energy over all harmonics of the cone speed. Under the half-sine pulse a harmonic f is
    weighted by the pulse spectrum |F(f)| (:func:`bitlab.vibration.pulse_shape.half_sine_spectrum`, 1 at f = 0, its
    first zero at 1.5 / pulse_s), so the even row's energy depends on |F(f_p)| and on how close f_p sits to a mode.

    Parameters
    ----------
    table : pandas.DataFrame
        Of :func:`five_way_table`.
    elements : int
        Elements of the converged model.
    pulse_s : float
        Contact pulse duration, s.
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution (default 2, eq. 4-1).

    Returns
    -------
    pandas.DataFrame
        Index KEY (single-speed cases); columns passing frequency (Hz), pulse weight |F| at it (-), nearest
        mode of the converged model (Hz), its distance (%), the static share of the even row's energy (%: the
        strain energy 1/2 F^2 (K^-1)_bb of the deflection under the mean force over the even row's RMS energy,
        a floor no spacing changes), the two optima's reductions (%), and the cause (:func:`zero_cause`) where
        the converged optimum gains less than 5 %.
    """
    from ..vibration.energy import energy_model
    from ..vibration.excitation import even_row
    from ..vibration.pulse_shape import half_sine_spectrum

    string = converged_drillstring(elements)
    freqs = {m: string.modal(m).omega / (2 * np.pi) for m in ("lateral", "torsional", "axial")}
    rows = []
    for key, r in table.iterrows():
        if key[3] == "60-75-90":
            continue
        fp = key[2] * cone_to_bit_ratio * float(key[3]) / 60.0
        f = freqs[key[1]]
        near = float(f[np.argmin(np.abs(f - fp))])
        m = energy_model(string, key[1], 0.01, 1.0, float(pulse_s), 1e-6)
        rpm, n = float(key[3]), int(key[2])
        static = 100.0 * m.static_energy(rpm, n, cone_to_bit_ratio) / m.rms(even_row(n), rpm, cone_to_bit_ratio)
        weight = float(half_sine_spectrum(2 * np.pi * fp, pulse_s))
        gain = r["bitlab optimum, converged model (%)"]
        rows.append(dict(zip(KEY, key)) | {
            "passing frequency (Hz)": fp, "pulse weight at it (-)": weight,
            "nearest mode (Hz)": near, "distance to it (%)": 100.0 * (fp - near) / near,
            "static share of the even row (%)": static,
            "optimum, thesis model (%)": r["bitlab optimum, thesis model (%)"],
            "optimum, converged model (%)": gain, "cause": zero_cause(gain, weight, static)})
    return pd.DataFrame(rows).set_index(KEY)


#: Below this pulse weight |F(f_p)| the even row's passing frequency sits on a zero of the pulse spectrum.
SPECTRAL_ZERO_WEIGHT = 0.05
#: At or above this static share (%) of the even row's energy the objective is dominated by the static floor.
STATIC_FLOOR_PCT = 50.0


def zero_cause(gain_pct: float, pulse_weight: float, static_share_pct: float, pays_off_pct: float = 5.0) -> str:
    """Why an optimum gains less than ``pays_off_pct``: "spectral zero", "static floor", both, or "" (it gains).

    Parameters
    ----------
    gain_pct : float
        The optimum's reduction (%).
    pulse_weight : float
        |F(f_p)| of the pulse at the even row's passing frequency (-).
    static_share_pct : float
        The static energy over the even row's RMS energy (%).
    pays_off_pct : float, default 5
        The reduction that counts (%).
    """
    if not gain_pct < pays_off_pct:
        return ""
    causes = [name for name, hit in (("spectral zero", pulse_weight < SPECTRAL_ZERO_WEIGHT),
                                     ("static floor", static_share_pct >= STATIC_FLOOR_PCT)) if hit]
    return " and ".join(causes) if causes else "neither (the even row excites no low mode)"


def motion_verdicts(table: pd.DataFrame, pays_off_pct: float = 5.0) -> pd.DataFrame:
    """Per motion, from :func:`five_way_table`: whether uneven spacing still pays off on the converged model.

    Columns: cases, median reduction of bitlab's optimum on the thesis model and on the converged model (%),
    the largest converged reduction (%), the threshold ``pays_off_pct`` (%), the cases whose converged optimum
    cuts the energy by at least that much, the verdict "pays off" (at least half of the motion's cases do) and,
    if ``table`` has it, how many of the thesis's rows are worse than the even row on the converged model.

    Parameters
    ----------
    table : pandas.DataFrame
        Of :func:`five_way_table` (reductions in %).
    pays_off_pct : float
        Reduction (%) an optimum must reach to count as paying off (default 5).
    """
    g = table.groupby(level="motion", sort=False)
    th, cv = "bitlab optimum, thesis model (%)", "bitlab optimum, converged model (%)"
    out = pd.DataFrame({"cases": g.size(), "median, thesis model (%)": g[th].median(),
                        "median, converged model (%)": g[cv].median(), "max, converged model (%)": g[cv].max(),
                        "cases at or above the threshold": g[cv].apply(lambda s: int((s >= pays_off_pct).sum()))})
    out.insert(4, "threshold (%)", float(pays_off_pct))
    out["pays off"] = out["cases at or above the threshold"] >= out["cases"] / 2
    if "thesis row, converged model (%)" in table:
        out["thesis rows worse than even, converged model"] = g["thesis row, converged model (%)"].apply(
            lambda s: int((s < 0).sum()))
    return out
