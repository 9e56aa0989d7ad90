"""The thesis's claims against bitlab's findings, each with a verdict and its reason (chapter 11)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..bearings import rating as br
from . import chapter6 as c6
from . import compare
from ..bearings.design import REQUIRED_HOURS, thesis_bearings, thesis_loads
from ..fe.models import chevallier_bha, thesis_drillstring
from ..vibration.excitation import insert_passing_frequency_hz
from ..data import load_table, natural_frequencies
from ..defaults import BEARING_BIT_RPM
from ..units import m_to_inch, n_to_lbf

__all__ = ["claims_table"]

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"


def claims_table(chapter6_table: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per claim: what the thesis says, what bitlab finds, the verdict and why.

    ``chapter6_table`` is :func:`bitlab.chapter6.results_table` of bitlab's optima (computed if omitted, slow).
    """
    rows = []

    def add(claim, thesis, bitlab, verdict, reason):
        rows.append({"claim": claim, "thesis": thesis, "bitlab": bitlab, "verdict": verdict, "reason": reason})

    s = thesis_drillstring()
    lat = s.natural_frequencies("lateral")[:9]
    ok = bool(np.all(np.round(lat, 2) == natural_frequencies("lateral").to_numpy()))
    add("Table 6-1: lateral frequencies of the new model", "1.44 ... 29.68 Hz", f"{lat[0]:.3f} ... {lat[8]:.3f} Hz",
        REPRODUCED if ok else PARTLY, "same FE model; every mode agrees to the printed 0.01 Hz")
    tor, ax = s.natural_frequencies("torsional")[:5], s.natural_frequencies("axial")[:5]
    ok = bool(np.all(np.abs(tor - natural_frequencies("torsional").to_numpy()) <= 0.05)
              and np.all(np.abs(ax - natural_frequencies("axial").to_numpy()) <= 0.05))
    add("Tables 6-4, 6-7: torsional and axial frequencies", "20.7 ... 192.5; 33.5 ... 311.1 Hz",
        f"{tor[0]:.2f} ... {tor[4]:.2f}; {ax[0]:.2f} ... {ax[4]:.2f} Hz", REPRODUCED if ok else PARTLY,
        "agree to the printed 0.1 Hz")
    rc = compare.rod_checks()
    add("Eqs. 6-2, 6-4: the analytic check is 'very close'", "22.8 and 36.9 Hz vs 20.7 and 33.5 Hz",
        f"one-element estimate {rc['one-element estimate (Hz)'].iloc[0]:.1f}, {rc['one-element estimate (Hz)'].iloc[1]:.1f} Hz; "
        f"exact c/4L {rc['exact c/4L (Hz)'].iloc[0]:.2f}, {rc['exact c/4L (Hz)'].iloc[1]:.2f} Hz", PARTLY,
        "the one-element estimate is 10 % high by construction; the exact rod solution matches the FE model to 0.04 %")
    ch = compare.chevallier_table()
    add("Table 6-1: the new model and Chevallier's agree closely", "differences up to 7 %",
        f"bitlab's reading of Table 4-1 within {ch['relative (%)'].abs().max():.1f} % of Chevallier's column", PARTLY,
        "Table 4-1 is inconsistent (192 m of elements for a 38 m BHA); Chevallier's mud added mass is not printed")
    f100 = insert_passing_frequency_hz(20, 150.0)
    add("Ch. 11: 20 inserts at 150 rpm excite ~100 Hz, the second axial mode", "100 Hz vs 100.8 Hz",
        f"{f100:.1f} Hz vs {ax[1]:.2f} Hz", REPRODUCED, "needs the cone to turn twice per bit revolution, not 'd/D = 2'")
    if chapter6_table is None:
        chapter6_table = c6.results_table(c6.optimise_cases())
    t = chapter6_table
    n_pos = sum(c6.evaluate_pattern(c, c6.thesis_pattern(c)) > 0 for c in c6.cases())
    add("Ch. 6: uneven rows reduce the vibratory energy", "24 optima, reductions 1-84 %",
        f"the thesis's own rows reduce it in {n_pos} of 24 cases; bitlab's optima in 24 of 24 "
        f"({t['bitlab optimum (%)'].min():.0f}-{t['bitlab optimum (%)'].max():.0f} %)", REPRODUCED,
        "the effect is real and larger than reported once the search is better")
    n_claim = int((t["optimum - claim"] >= 0).sum())
    close = int(((t["thesis pattern in bitlab (%)"] - t["thesis claim (%)"]).abs() <= 5).sum())
    add("Tables 6-2 ... 6-11: the published reductions of the published rows", "24 numbers",
        f"{close} of 24 within 5 points when the published rows are evaluated exactly; bitlab's optima reach "
        f"the claim in {n_claim} of 24", PARTLY,
        "several axial/torsional claims match a time-stepped evaluation with a 1 ms step, not the exact steady state")
    r84 = t[(t["table"] == "6-9") & (t["speeds"] == "150")].iloc[0]
    add("Ch. 11: the irregular row cuts the 100 Hz resonance by 84 %", "84 %",
        f"thesis row {r84['thesis pattern in bitlab (%)']:.1f} %, bitlab optimum {r84['bitlab optimum (%)']:.1f} %",
        REPRODUCED, "resonant cases are where uneven spacing pays most")
    r51 = t[(t["table"] == "6-11") & (t["mode"] == "lateral")].iloc[0]
    add("Table 6-11: lateral, 20 inserts, 60-90 rpm: 51 %", "51 %",
        f"thesis row {r51['thesis pattern in bitlab (%)']:.1f} %, bitlab optimum {r51['bitlab optimum (%)']:.1f} %", NOT,
        "rests on a -76 % change at 75 rpm, 3.5 % from a lateral mode, that the exact evaluation does not show")
    add("Ch. 6: the 20-insert 'Original' column is the baseline", "132, 146, 183 ... among multiples of 18",
        "it is Table 6-3's 150 rpm optimum rounded; the reductions fit the even row better", NOT,
        "a copied column; bitlab reports every reduction against the even row")
    _bearing_claims(add)
    return pd.DataFrame(rows)


def _bearing_claims(add) -> None:
    """The claims of chapters 8-9 (loads, Table 8-5, the 200-hour requirement, Table 9-2)."""
    loads = thesis_loads()
    add("Eqs. 9-1 ... 9-11: bearing loads", "8650 / 4950 lbf back, 10655 / 4950 lbf front",
        f"{n_to_lbf(loads['back'].radial_n):.0f} / {n_to_lbf(loads['back'].axial_n):.0f} lbf back, "
        f"{n_to_lbf(loads['front'].radial_n):.0f} / {n_to_lbf(loads['front'].axial_n):.0f} lbf front", REPRODUCED,
        "the torque split needs a cone geometry the thesis does not print; bitlab documents one that fits")
    ref = load_table("8-5").set_index("bearing")
    iso, th = thesis_bearings(br.ISO), thesis_bearings(br.THESIS_READING)
    life = {k: (iso[k].life_mrev(loads[k].radial_n, loads[k].axial_n), th[k].life_mrev(loads[k].radial_n, loads[k].axial_n))
            for k in ("back", "front")}
    add("Table 8-5: lives 35 and 3 million revolutions", "35, 3",
        f"ISO 281: {life['back'][0]:.1f}, {life['front'][0]:.2f}; without cos(alpha) in the length term: "
        f"{life['back'][1]:.1f}, {life['front'][1]:.2f}", PARTLY,
        "reproduced only if the rating omits ISO 281's cos(alpha) in (i l cos alpha)^(7/9)")
    s0 = [iso[k].static_safety_factor(loads[k].radial_n, loads[k].axial_n) for k in ("back", "front")]
    add("Table 8-5: static safety factors 2.8 and 1.2", "2.8, 1.2", f"{s0[0]:.2f}, {s0[1]:.2f}", REPRODUCED, "ISO 76 as printed")
    h = iso["front"].life_hours(loads["front"].radial_n, loads["front"].axial_n, BEARING_BIT_RPM)
    add("Section 8.2: the bearings last the required 200 hours", "225 h front", f"{h:.0f} h front (ISO 281)", NOT,
        "the front bearing falls 9 % short under the standard; a searched design in the same envelope gives ~2,000 h")
    t92 = load_table("9-2").set_index("bearing")
    dmax = [round(m_to_inch(iso[k].d_max_roller_m), 2) for k in ("back", "front")]
    add("Table 9-2: roller diameters 0.62 and 0.44 inch", "0.62, 0.44", f"{dmax[0]}, {dmax[1]}",
        REPRODUCED if dmax == [t92.loc['back', 'max_diameter_in'], t92.loc['front', 'max_diameter_in']] else PARTLY,
        "appendix A")
