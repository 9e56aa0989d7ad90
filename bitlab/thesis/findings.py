"""What each chapter finds, for the block that opens its notebook (answer first), computed from the results.

Every number in these blocks comes from a package call made when the notebook runs, so the opening
sentences and the tables below them cannot disagree. Notebooks whose chapter makes claims the thesis
states (4, 5, 8, 9) open with those claims' verdicts from :func:`bitlab.thesis.claims.claims_table`;
the chapters that set up methods (2, 3, 7, 10) open with the checks their notebooks show. Notebook 06
opens with :func:`bitlab.thesis.summary.chapter6_findings_markdown`, 06a with
:func:`bitlab.thesis.summary.chapter6_verdicts_markdown`, 06b with
:func:`bitlab.thesis.chapter6_prose.seed_study_markdown`, notebook 00 with :func:`bitlab.thesis.summary.lede_markdown`.
"""
from __future__ import annotations

import numpy as np

from ..bearings import chapter7
from ..bearings.ansi import ansi_dynamic_capacity_lbf
from ..bearings.design import thesis_bearings
from ..bearings.formulas import B_M_TAPERED
from ..bearings.rating import RatingAssumptions
from ..fe import element_checks
from ..fe.models import thesis_drillstring
from ..rig import plan as rig_plan
from .. import data
from ..units import n_to_lbf
from ..vibration import chapter2
from . import claims as thesis_claims
from . import compare, summary

__all__ = ["NOTEBOOK_CLAIMS", "bearing_criteria_findings", "chevallier_reading_markdown", "claims_findings",
           "damping_findings", "element_findings", "rig_findings"]

#: The thesis's claims each notebook checks (prefixes of :func:`bitlab.thesis.claims.claims_table`'s ``claim``).
NOTEBOOK_CLAIMS = {
    "04": ("Table 6-1: lateral frequencies", "Tables 6-4, 6-7", "Eqs. 6-2, 6-4",
           "Table 6-1: the new model and Chevallier"),
    "05": ("Ch. 11: 20 inserts at 150 rpm",),
    "08": ("Eqs. 9-1", "Table 8-5: lives", "Table 8-5: static safety", "Section 8.2"),
    "09": ("Table 9-2",),
}

_HEAD = "**What this chapter finds** (computed when this notebook runs; the evidence follows):\n\n"


def _block(items) -> str:
    return _HEAD + "\n".join(f"- {item}" for item in items)


def _sentence(text: str) -> str:
    """``text`` with its first letter in capitals, unless it starts with the package's own name."""
    return text if text.startswith("bitlab") else text[0].upper() + text[1:]


def _span(values, fmt: str) -> str:
    """``"a"`` when every value prints the same in ``fmt``, else ``"lowest-highest"``."""
    low, high = format(min(values), fmt), format(max(values), fmt)
    return low if low == high else f"{low}-{high}"


def claims_findings(notebook: str) -> str:
    """The verdicts on the thesis's claims that notebook ``notebook`` checks, as Markdown.

    Parameters
    ----------
    notebook : str
        A key of :data:`NOTEBOOK_CLAIMS` ("04", "05", "08" or "09").

    Returns
    -------
    str
        One bullet per claim: the claim, the verdict, the thesis's and bitlab's numbers and the reason.
    """
    if notebook not in NOTEBOOK_CLAIMS:
        raise ValueError(f"notebook={notebook!r}: expected one of {sorted(NOTEBOOK_CLAIMS)}")
    prefixes = NOTEBOOK_CLAIMS[notebook]
    chosen = tuple(c for c in thesis_claims.CLAIMS if c.claim.startswith(prefixes))
    table = thesis_claims.claims_table(summary.chapter6_table(), claims=chosen)
    return _block(f"*{r.claim}*: **{r.verdict}** (the thesis: {r.thesis}; found: {r.bitlab}). "
                  f"{_sentence(r.reason)}." for r in table.itertuples())


def damping_findings(drillstring=None) -> str:
    """Chapter 2 in three sentences: the damping model, the input shaper and two inserts, as Markdown.

    Parameters
    ----------
    drillstring : Drillstring, optional
        The model (default :func:`bitlab.thesis_drillstring`).

    Returns
    -------
    str
        Markdown: the spread of the even row's energy over the damping models (thesis eqs. 2-1, 2-2),
        the zero-vibration shaper's residual and the best two-insert row's reduction against 180 degrees.
    """
    drillstring = drillstring or thesis_drillstring()
    models = chapter2.damping_models(drillstring.modal("lateral").frequencies_hz)
    energies = chapter2.damping_energy_table(drillstring, models)
    spread = energies.max() / energies.min()
    zv = chapter2.zv_demo(float(drillstring.modal("axial").frequencies_hz[0]))
    sweep = chapter2.two_insert_sweep(drillstring)
    best = sweep.summary()
    red = best.columns[-1]
    widest = spread.idxmax()
    pitch = ", ".join(f"{m} {best.loc[m, red]:.1f} %" for m in best.index)
    return _block([
        f"The damping model sets the absolute energies: over the {len(models)} models compared, the even "
        f"20-insert row's RMS energy spans a factor {spread.min():.1f}-{spread.max():.0f} "
        f"(widest: {widest.replace(' (J)', '')}).",
        f"A zero-vibration input shaper for the first axial mode ({zv.frequency_hz:.2f} Hz) leaves "
        f"{compare.small(zv.residual)} of a single impulse's residual vibration: it cancels its own mode.",
        f"Even for two inserts the evenly spaced row is not the quietest: at {sweep.rpm:g} rpm the best "
        f"position of the second insert cuts the energy against 180 degrees by {pitch}.",
    ])


def element_findings() -> str:
    """Chapter 3 in three sentences: element checks, mesh convergence and the impulse methods, as Markdown.

    Returns
    -------
    str
        Markdown: the rigid-body checks of the lateral element (eqs. 3-1, 3-2), the observed convergence
        orders of modes 1-3, and the agreement of modal superposition with the state-space reference
        (eqs. 3-9 to 3-30).
    """
    drillstring = thesis_drillstring()
    rb = element_checks.rigid_body_checks(drillstring.segments[0])
    conv = {m: compare.frequency_convergence(m) for m in ("axial", "torsional", "lateral")}
    orders = compare.convergence_orders(conv)
    methods = compare.impulse_method_table(drillstring)
    agree = int(methods["agree to 1e-9"].sum())
    order_text = "; ".join(f"{m} {_span(o, '.1f')}" for m, o in orders.items())
    return _block([
        f"The element matrices pass the rigid-body checks: K and M "
        f"{'are symmetric' if rb['symmetric_k'] and rb['symmetric_m'] else 'are NOT symmetric'}, "
        f"{rb['zero_eigenvalues']} zero eigenvalues of the "
        f"free beam element (a rigid translation and a rotation), |K t| / |K| "
        f"{compare.small(max(rb['translation'], rb['rotation']))}.",
        f"Observed convergence orders of modes 1-3 with mesh refinement: {order_text} (order 2 is the "
        f"rods' and 4 the cubic beam's theory).",
        f"Modal superposition and the state-space reference give the same impulse energy in {agree} of "
        f"{len(methods)} motions (to 1e-9).",
    ])


def bearing_criteria_findings() -> str:
    """Chapter 7 in three sentences: Hertz, the static rating and the rating forms, as Markdown.

    Returns
    -------
    str
        Markdown: the Hertz line contact against its closed form (eqs. 8-1, 8-2), the inner-race stress
        at ISO 76's static rating against its 4000 MPa definition, and ISO 281's and ANSI's dynamic
        ratings side by side.
    """
    hertz = chapter7.hertz_check_table(loads_n=(1e3, 1e4, 4e4), length_m=0.015, radius_m=0.0075)
    gap = float(np.max(np.abs(hertz["sigma_max (MPa)"] / hertz.iloc[:, -1] - 1.0)))
    static = chapter7.static_rating_check_table(thesis_bearings())
    back_1 = thesis_bearings(RatingAssumptions(b_m=1.0))["back"]
    inner = static["Hertz, inner race (MPa)"]
    target = float(static["ISO 76 definition (MPa)"].iloc[0])
    return _block([
        f"The Hertz line contact agrees with its closed form to {compare.small(gap)} (relative).",
        f"Loaded to ISO 76's static rating C0, the inner race of both thesis bearings carries "
        f"{_span(inner, '.0f')} MPa against the {target:.0f} MPa that defines C0 "
        f"({100 * (inner.max() / target - 1):+.1f} %).",
        f"ISO 281's dynamic rating (N, mm) and ANSI/ABMA 11's (lbf, inch) of the back bearing agree at b_m = 1: "
        f"{n_to_lbf(back_1.dynamic_capacity_n()):.1f} and {ansi_dynamic_capacity_lbf(back_1):.1f} lbf; ISO's "
        f"b_m = {B_M_TAPERED:g} for tapered roller bearings raises it to "
        f"{n_to_lbf(thesis_bearings()['back'].dynamic_capacity_n()):.1f} lbf.",
    ])


def rig_findings(**plan_inputs) -> str:
    """Chapter 10 in two sentences: the press force and the test duration, as Markdown.

    Parameters
    ----------
    **plan_inputs
        Keywords of :func:`bitlab.rig.plan.test_plan` (its defaults otherwise).

    Returns
    -------
    str
        Markdown: the press force that matches the field life of the governing bearing and the hours a
        zero-failure test of the 200-hour life needs.
    """
    plan = rig_plan.test_plan(**plan_inputs)
    total = plan.hours_per_cone * plan.n_cones
    return _block([
        f"To load the {plan.governing_bearing} bearing as in the field, the press must apply "
        f"{plan.matching_factor:.2f} x the weight per cone: {plan.press_force_n / 1e3:.0f} kN.",
        f"A zero-failure test at {plan.confidence:.0%} confidence (Weibull slope {plan.weibull_slope:g}) runs "
        f"{plan.n_cones} cones for {plan.hours_per_cone:.0f} h each ({total:.0f} cone-hours) at "
        f"{plan.cone_rpm:.0f} rpm of the cone.",
    ])


def chevallier_reading_markdown() -> str:
    """Table 4-1's inconsistency and bitlab's reading of Chevallier's model (section 4.3), as Markdown.

    The lengths are computed from Table 4-1's element counts and length and the new model's length of
    section 4.4 (``data/thesis/``); the checks from :func:`bitlab.thesis.compare.literal_chevallier_error`
    and :func:`bitlab.thesis.compare.chevallier_table`.

    Returns
    -------
    str
        Two paragraphs: the inconsistency, and bitlab's decision with the two checks that support it.
    """
    pipe, collar = data.chevallier_properties("drill_pipes"), data.chevallier_properties("drill_collars")
    n_pipe, n_collar = int(pipe["number_of_elements"]), int(collar["number_of_elements"])
    n, length = n_pipe + n_collar, data.new_model_settings()["length"]
    literal, element = n * collar["element_length"], length / n
    buckles = "buckles" in compare.literal_chevallier_error()
    table = compare.chevallier_table()
    worst = float(table["relative (%)"].abs().max())
    rms = compare.chevallier_rms_differences(table)
    closer = "closer" if rms["bitlab_reading_hz"] < rms["new_model_hz"] else "though not closer"
    return (f"Table 4-1 lists {n_pipe} drill-pipe and {n_collar} drill-collar elements, each "
            f"{collar['element_length']:g} m long. Taken literally that is {literal:g} m, but the text says the BHA "
            f"is about 38 m long with stabilisers at 16.8 m and 31.2 m, and calls the pipes \"one third\" of the "
            f"length, while {n_pipe} of {n} elements is 1/{n // n_pipe}.\n\n"
            f"**bitlab's decision.** Keep the element *counts*, the stabiliser positions and the {length:g} m length "
            f"of the new model: the elements are {length:g}/{n} = {element:g} m, the {n_pipe} pipe elements "
            f"({n_pipe * element:g} m) are at the top without axial force, the {n_collar} collar elements below carry "
            f"the {collar['compressive_force'] / 1e3:g} kN compression. Two checks support it:\n\n"
            f"1. the literal {literal:g} m reading is {'not even a stable structure' if buckles else 'stable'}: "
            f"{n_collar * collar['element_length']:g} m of collar under {collar['compressive_force'] / 1e3:g} kN with a "
            f"free end {'buckles (a negative eigenvalue), so it cannot have produced Table 6-1' if buckles else 'stands'};\n"
            f"2. the {length:g} m reading lands within {worst:.1f} % of every one of Chevallier's published "
            f"frequencies, {closer} overall than the {int(data.new_model_settings()['elements'])}-element new model "
            f"(RMS differences {rms['bitlab_reading_hz']:.3f} and {rms['new_model_hz']:.3f} Hz).")
