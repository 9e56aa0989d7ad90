"""Plain-text summaries of the explorer's and the calculator's current state, and static copies of the panels.

Notebook 12 prints these below the live widgets so that a rendered page (and nbval) shows the numbers:
each one is the widget's ``shown`` dict, and the row summary re-checks its energy with an independent
:func:`bitlab.energy_rms` call.
"""
from __future__ import annotations

from ..vibration.energy import energy_rms

__all__ = ["row_summary", "bearing_summary", "panel_images"]


def row_summary(explorer) -> str:
    """The row explorer's numbers: the row and its case, the steady RMS energy (J) of the row and of the even
    row, the reduction 100 (1 - E / E0) (%), and whether :func:`bitlab.energy_rms` on the same inputs gives
    exactly the shown energy (the thesis's Table 6-9 row: 0.00360183 J, 0.0212569 J, 83.06 %).

    Parameters
    ----------
    explorer : RowExplorer
        An explorer whose current inputs were accepted (``explorer.shown`` not empty).
    """
    s = explorer.shown
    if not s:
        raise ValueError("explorer.shown is empty: the explorer's current inputs were refused; fix them first")
    v = s["inputs"]
    kw = {} if v["pulse_s"] is None else {"pulse_s": v["pulse_s"]}
    check = energy_rms(explorer.string, v["motion"], v["angles_deg"], v["rpm"], v["damping_ratio"], explorer.ratio,
                       min_gap_deg=v["min_gap_deg"] - 1e-7, **kw)
    return "\n".join([f"{v['row_label']}: {v['motion']}, {v['n_inserts']} inserts, {v['rpm']:g} rpm, damping "
                      f"{100 * v['damping_ratio']:g} %",
                      f"  steady RMS energy  {s['energy_j']:.6g} J",
                      f"  even row           {s['even_energy_j']:.6g} J",
                      f"  reduction          {s['reduction_pct']:.2f} %",
                      f"  equals bitlab.energy_rms on the same row: {check == s['energy_j']}"])


def bearing_summary(calculator) -> str:
    """The bearing calculator's numbers: loads (kN), ratings C and C0 (kN), L10 (cone revolutions and hours at
    the cone speed) against the required life (200 h by default), S0 against 1 and the inner-raceway contact stress (MPa)
    (the thesis's front bearing under ISO 281: 181.3 h, S0 = 1.23, 3604 MPa).

    Parameters
    ----------
    calculator : BearingCalculator
        A calculator whose current inputs were accepted.
    """
    s = calculator.shown
    if not s:
        raise ValueError("calculator.shown is empty: the calculator's current inputs were refused; fix them first")
    d = s["design"]
    bearing = calculator.fields["bearing"].value
    required = calculator.fields["required_hours"].value
    return "\n".join([
        f"{bearing} bearing, radial {s['radial_n'] / 1e3:.2f} kN, axial {s['axial_n'] / 1e3:.2f} kN",
        f"  C  = {d['C_n'] / 1e3:.2f} kN   C0 = {d['C0_n'] / 1e3:.2f} kN",
        f"  L10 = {d['L10_rev']:.4g} cone revolutions = {d['L10_h']:.4g} h at {d['cone_rpm']:g} cone rpm"
        f" (meets {required:g} h: {d['meets_life']})",
        f"  S0 = {d['S0']:.3g} (meets S0 >= 1: {d['meets_s0']}),  inner-raceway contact stress "
        f"{d['sigma_inner_pa'] / 1e6:.0f} MPa"])


def panel_images(explorer) -> list:
    """Static PNG copies (:class:`IPython.display.Image`) of the explorer's live panels, in their order (the row
    against the even row, energy against speed, the build-up), for a rendered page.

    Parameters
    ----------
    explorer : bitlab.explore.RowExplorer
        The explorer whose panels are copied.
    """
    from IPython.display import Image

    return [Image(data=panel.image.value, format="png") for panel in explorer.panels.values()]
