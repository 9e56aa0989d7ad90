"""Chapter 11's studies as notebook 11 shows them: one call per study, returning its tables (floor 4).

The building blocks are in :mod:`bitlab.thesis.studies` (speed maps, tolerance, whole bit, composite
objectives, the point-impulse mesh and damping studies) and :mod:`bitlab.thesis.convergence` (both
excitation models: the thesis's point impulse and the finite contact pulse). Energies in J, speeds in rpm
(bit), angles in degrees, reductions in % against the even row, 100 (1 - E / E0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..checks import check_choice, check_int
from ..defaults import MOTIONS
from ..fe.models import thesis_drillstring
from ..patterns.composite import optimise_composite
from ..patterns.search import optimise_row
from ..vibration.energy import energy_rms
from ..vibration.damping import check_damping_ratio
from ..vibration.excitation import check_rpm, check_rpms, even_row
from ..vibration.reduction import reduction_pct
from . import studies as st
from .convergence import damping_convergence, energy_mesh_convergence

__all__ = ["FINE_MESHES", "SpeedBandStudy", "TOLERANCE_TEST_DRAWS", "WHOLE_BIT_ROWS", "check_parameters",
           "mesh_study_table",
           "speed_band_study", "band_summary", "tolerance_study", "mesh_models_table", "whole_bit_table",
           "multi_mode_study", "multi_mode_table", "damping_models", "damping_models_table"]

#: Fresh error draws on which the nominal and the robust rows are judged (not those the robust row saw).
TOLERANCE_TEST_DRAWS = 400
#: Meshes of the study on both models (elements): the thesis's 16 refined to 512, where the pulse has converged.
FINE_MESHES = (16, 32, 64, 128, 256, 512)
#: Inserts of each cone's gauge, middle and inner row in the whole-bit study (bitlab's example bit).
WHOLE_BIT_ROWS = (20, 14, 8)


def check_parameters(cases, band, rpm_range, damping_ratios) -> None:
    """Refuse notebook 11's study parameters before any long work (``ValueError`` naming the parameter).

    Parameters
    ----------
    cases : sequence of (str, int, float)
        (motion, inserts, bit rpm) of each study: motion one of lateral, axial, torsional; inserts >= 2.
    band : (float, float)
        Speed band of the band optimisation, rpm.
    rpm_range : (float, float)
        Speed map's range, rpm, 0 < low < high.
    damping_ratios : sequence of float
        Modal damping ratios of the damping study, each in [1e-6, 0.999]
        (:data:`bitlab.vibration.damping.DAMPING_RATIO_RANGE`).
    """
    for motion, n, rpm in cases:
        check_choice("motion", motion, MOTIONS)
        check_int("n_inserts", n, lo=2)
        check_rpm(rpm)
    check_rpms(list(band), "band")
    lo, hi = rpm_range
    if not 0 < lo < hi:
        raise ValueError(f"rpm_min = {lo!r}, rpm_max = {hi!r}; allowed: 0 < rpm_min < rpm_max")
    for z in damping_ratios:
        check_damping_ratio("damping_ratios", z)


@dataclass(frozen=True)
class SpeedBandStudy:
    """Section 1 of notebook 11: energy against bit speed for named rows, and the band optimum.

    Attributes
    ----------
    motion : str
        Motion studied.
    n_inserts : int
        Inserts of every row.
    band : tuple
        Band of the band optimum, rpm.
    rows : dict
        {label: angles (deg)}: the even row, the single-speed optimum, the three-speed optimum, the band optimum.
    energy : pandas.DataFrame
        RMS energy (J), index bit rpm, one column per row.
    resonances : list
        (rpm, mode number, harmonic) of the even row's resonances in the range.
    """

    motion: str
    n_inserts: int
    band: tuple
    rows: dict
    energy: pd.DataFrame
    resonances: list

    @property
    def summary(self) -> pd.DataFrame:
        """:func:`band_summary` of :attr:`energy`."""
        return band_summary(self.energy, self.band)


def speed_band_study(drillstring, motion: str, n_inserts: int, band, band_points: int, rpm_range, seed: int = 0,
                     single_rpm: float = 150.0, speeds: int = 341) -> SpeedBandStudy:
    """Optimise a row at ``single_rpm``, at the band's ends and middle (Table 6-11's three-speed objective), and
    over ``band_points`` speeds of the band (the band average, :func:`bitlab.thesis.studies.band_objective`,
    started from the three-speed optimum); map every row's energy at ``speeds`` speeds over ``rpm_range``.

    Parameters
    ----------
    drillstring : Drillstring
        The model (notebook 11: the thesis's 16-element model).
    motion : str
        "lateral", "torsional" or "axial".
    n_inserts : int
        Inserts of the row.
    band : (float, float)
        Speed band, rpm.
    band_points : int
        Speeds sampled in the band.
    rpm_range : (float, float)
        Range of the map, rpm.
    seed : int
        Seed of every search.
    single_rpm : float
        Speed of the single-speed optimum, rpm.
    speeds : int
        Speeds of the map.
    """
    lo, hi = float(band[0]), float(band[1])
    mid = 0.5 * (lo + hi)
    single = optimise_row(drillstring, motion, n_inserts, single_rpm, seed=seed, announce_cost=False)
    three = optimise_row(drillstring, motion, n_inserts, [lo, mid, hi], seed=seed, announce_cost=False)
    obj = st.band_objective(drillstring, motion, n_inserts, lo, hi, band_points)
    banded = optimise_composite(obj, [three.angles_deg], random_starts=4, seed=seed)
    rows = {"even": even_row(n_inserts), f"optimum at {single_rpm:g} rpm": single.angles_deg,
            f"optimum for {lo:g}/{mid:g}/{hi:g} rpm": three.angles_deg, f"band optimum {lo:g}-{hi:g} rpm": banded.angles_deg}
    rpm = np.linspace(rpm_range[0], rpm_range[1], check_int("speeds", speeds, lo=2))
    energy = st.speed_map(drillstring, motion, rows, rpm)
    res = st.resonance_speeds(drillstring, motion, n_inserts, tuple(rpm_range))
    return SpeedBandStudy(motion, int(n_inserts), (lo, hi), rows, energy, res)


def band_summary(energy: pd.DataFrame, band) -> pd.DataFrame:
    """Each row's energy relative to the even row's: mean over the band, worst speed in the band (the largest
    ratio E / E_even at one speed), mean over the whole map; rounded to 3 decimals.

    Parameters
    ----------
    energy : pandas.DataFrame
        RMS energy (J), index rpm, one column per row, an ``even`` column (:func:`bitlab.thesis.studies.speed_map`).
    band : (float, float)
        The band, rpm.
    """
    inside = (energy.index >= band[0]) & (energy.index <= band[1])
    e = energy[inside]
    lo, hi = energy.index.min(), energy.index.max()
    return pd.DataFrame({"mean energy in the band / even": (e.mean() / e["even"].mean()).round(3),
                         "worst speed in the band / even there": (e.div(e["even"], axis=0).max()).round(3),
                         f"{lo:g}-{hi:g} rpm mean / even": (energy.mean() / energy["even"].mean()).round(3)})


def tolerance_study(drillstring, motion: str, n_inserts: int, rpm: float, tolerance_deg: float, samples: int,
                    seed: int = 0, test_draws: int = TOLERANCE_TEST_DRAWS):
    """The nominal optimum against a tolerance-robust one (mean energy over ``samples`` seeded errors of
    +-``tolerance_deg``): reductions as designed, rounded to whole degrees, and the 5th, 50th and 95th percentiles
    under ``test_draws`` fresh error draws (seed + 1000).

    Parameters
    ----------
    drillstring : Drillstring
        The model.
    motion : str
        "lateral", "torsional" or "axial".
    n_inserts : int
        Inserts of the row.
    rpm : float
        Bit speed, rpm.
    tolerance_deg : float
        Half-width of the uniform angle errors, degrees.
    samples : int
        Error draws in the robust objective.
    seed : int
        Seed of the searches and of the draws.
    test_draws : int
        Fresh draws the two rows are judged on.

    Returns
    -------
    (pandas.DataFrame, dict)
        The table (%, rounded to 0.1) with one row per design; {design: the reductions (%) under the fresh draws}.
    """
    nominal = optimise_row(drillstring, motion, n_inserts, rpm, seed=seed, announce_cost=False)
    robust = st.robust_optimum(drillstring, motion, n_inserts, rpm, tolerance_deg, samples, seed=seed,
                               starts=[nominal.angles_deg])
    draws = st.angle_errors(n_inserts, tolerance_deg, test_draws, seed=seed + 1000)
    zero = np.zeros((1, n_inserts))
    table, under = {}, {}
    for name, row in (("nominal optimum", nominal.angles_deg), ("robust optimum", robust.angles_deg)):
        u = st.tolerance_reductions(drillstring, motion, row, rpm, draws)
        under[name] = u
        table[name] = {"as designed (%)": st.tolerance_reductions(drillstring, motion, row, rpm, zero)[0],
                       "rounded to whole degrees (%)": st.tolerance_reductions(drillstring, motion, np.round(row), rpm,
                                                                               zero)[0],
                       f"+-{tolerance_deg:g} deg errors: 5th pct (%)": np.percentile(u, 5),
                       "median (%)": np.median(u), "95th pct (%)": np.percentile(u, 95)}
    return pd.DataFrame(table).T.round(1), under


def mesh_study_table(mesh: pd.DataFrame) -> pd.DataFrame:
    """:func:`bitlab.thesis.studies.mesh_study` as shown: the re-optimised rows' numbers to their stable precision.

    A re-optimised row is a local optimum of SLSQP from a few starts on a flat landscape; another BLAS thread
    count or kernel changes its round-off path and ends it on a neighbouring optimum, a few hundredths of a point
    away (measured: 76.45-76.50 % on 128 elements; 82.10 and 82.12 % on 64). So its reduction is shown as the
    whole percent it reaches on any of them ("at least"). How far its angles moved is not shown: neighbouring
    optima of nearly the same reduction can lie far apart (on 64 elements one kernel's row moved 28.9 degrees
    from the 16-element optimum, another's 2.7), so that number says which optimum a search happened to end
    on, not anything about the mesh. The evaluated columns (energy, the 16-element optimum's reduction) are
    exact and kept.

    Parameters
    ----------
    mesh : pandas.DataFrame
        Of :func:`bitlab.thesis.studies.mesh_study`.

    Returns
    -------
    pandas.DataFrame
        The same rows; "re-optimised, at least (%)" (whole percent, rounded down) replaces the re-optimised
        reduction, and the angle change is left out.
    """
    out = mesh.drop(columns=["re-optimised, reduction (%)", "max angle change vs 16 elements (deg)"])
    out["re-optimised, at least (%)"] = np.floor(mesh["re-optimised, reduction (%)"] + 1e-9).astype(int)
    return out


def mesh_models_table(motion: str, n_inserts: int, rpm: float, meshes, tolerance: float = 1e-4, other_inserts: int = 6):
    """The mesh study on both models: the second natural frequency (Hz) and, for ``n_inserts`` and for
    ``other_inserts`` inserts, the even row's energy under the point impulse and under the default contact
    pulse (J, 4 significant digits) and the pulse optimum's reduction (%) on each of ``meshes`` elements.

    Parameters
    ----------
    motion : str
        "lateral", "torsional" or "axial".
    n_inserts : int
        Inserts of the main case.
    rpm : float
        Bit speed, rpm.
    meshes : sequence of int
        Elements of the refined thesis models.
    tolerance : float
        Tolerance of the reduced pulse model (:mod:`bitlab.vibration.reduced`).
    other_inserts : int
        Inserts of the second case (pulses that do not overlap).

    Returns
    -------
    (pandas.DataFrame, dict)
        The table indexed by elements; {inserts: :func:`bitlab.thesis.convergence.energy_mesh_convergence` table}.
    """
    conv = {n: energy_mesh_convergence(motion, meshes, n_inserts=n, rpm=rpm, tolerance=tolerance).set_index("elements")
            for n in (n_inserts, other_inserts)}
    cols = {"2nd mode (Hz)": pd.Series({ne: thesis_drillstring(ne).natural_frequencies(motion)[1]
                                        for ne in meshes}).round(3)}
    for n, t in conv.items():
        cols[f"{n} inserts: even, point (J)"] = t["even_point_j"].map(lambda v: f"{v:.4g}")
        cols[f"{n} inserts: even, pulse (J)"] = t["even_pulse_j"].map(lambda v: f"{v:.4g}")
        cols[f"{n} inserts: pulse optimum (%)"] = t["reduction_pulse_pct"].round(1) + 0.0
    return pd.DataFrame(cols).rename_axis("elements"), conv


def whole_bit_table(drillstring, motion: str, rpm: float, gauge_angles, seed: int = 0, phase_samples: int = 32,
                    rows=WHOLE_BIT_ROWS) -> pd.DataFrame:
    """A whole bit (three identical cones, each with even rows of ``rows`` inserts, random cone phases): the
    mean, 5th and 95th percentile of its RMS energy (J) with even rows and with each gauge row replaced by
    ``gauge_angles``, and the reduction of the mean (%, 0.1).

    Parameters
    ----------
    drillstring : Drillstring
        The model.
    motion : str
        "lateral", "torsional" or "axial".
    rpm : float
        Bit speed, rpm.
    gauge_angles : array_like
        The gauge row to try (degrees), with ``rows[0]`` inserts.
    seed : int
        Seed of the cone phases.
    phase_samples : int
        Random phase draws.
    rows : sequence of int
        Inserts of the gauge, middle and inner rows.
    """
    others = [even_row(n) for n in rows[1:]]
    out = {name: st.whole_bit_energy(drillstring, motion, [gauge] + others, rpm, phase_samples=phase_samples, seed=seed)
           for name, gauge in (("even rows", even_row(rows[0])), ("optimised gauge rows", gauge_angles))}
    wb = pd.DataFrame(out, index=["mean (J)", "5th pct (J)", "95th pct (J)"]).T
    wb["reduction of the mean (%)"] = reduction_pct(wb["mean (J)"], wb.loc["even rows", "mean (J)"]).round(1)
    return wb


def multi_mode_table(drillstring, rows: dict, n_inserts: int, rpm: float) -> pd.DataFrame:
    """Reduction (%, 0.1) of each motion's energy under each named row (index: row label, columns: the lateral,
    torsional and axial reductions), the even row of ``n_inserts`` as baseline.

    Parameters
    ----------
    drillstring : Drillstring
        The model.
    rows : dict
        {label: angles (deg)}.
    n_inserts : int
        Inserts of each row.
    rpm : float
        Bit speed, rpm.
    """
    motions = ("lateral", "torsional", "axial")
    e0 = {m: energy_rms(drillstring, m, even_row(n_inserts), rpm) for m in motions}
    tab = {name: {f"{m} reduction (%)": round(reduction_pct(energy_rms(drillstring, m, row, rpm), e0[m]), 1)
                  for m in motions} for name, row in rows.items()}
    return pd.DataFrame(tab).T


def multi_mode_study(drillstring, n_inserts: int, rpm: float, seed: int = 0) -> pd.DataFrame:
    """Each motion's optimum and the three-motion optimum (equal weights on the energies normalised by the even
    row's, :func:`bitlab.thesis.studies.multi_mode_objective`, started from the three single optima), each
    judged on every motion (:func:`multi_mode_table`).

    Parameters
    ----------
    drillstring : Drillstring
        The model.
    n_inserts : int
        Inserts of the row.
    rpm : float
        Bit speed, rpm.
    seed : int
        Seed of every search.
    """
    single = {m: optimise_row(drillstring, m, n_inserts, rpm, seed=seed, announce_cost=False)
              for m in ("lateral", "torsional", "axial")}
    obj = st.multi_mode_objective(drillstring, n_inserts, rpm)
    both = optimise_composite(obj, [r.angles_deg for r in single.values()], random_starts=4, seed=seed)
    rows = {f"optimum for {m}": r.angles_deg for m, r in single.items()} | {"three-mode optimum": both.angles_deg}
    return multi_mode_table(drillstring, rows, n_inserts, rpm)


def damping_models(drillstring, motion: str, n_inserts: int, rpm: float, ratios, seed: int = 0,
                   other_inserts: int = 6):
    """The damping study on both models. On ``drillstring`` (the thesis's 16 elements, point impulse): the 1 %
    optimum's reduction at each ratio and a row re-optimised there (:func:`bitlab.thesis.studies.damping_study`).
    For ``n_inserts`` and ``other_inserts``: :func:`bitlab.thesis.convergence.damping_convergence` (the 1 %
    optimum on 16 and 128 point-impulse elements, a row re-optimised under the contact pulse on 256 elements).

    Parameters
    ----------
    drillstring : Drillstring
        The 16-element model.
    motion : str
        "lateral", "torsional" or "axial".
    n_inserts : int
        Inserts of the main case.
    rpm : float
        Bit speed, rpm.
    ratios : sequence of float
        Modal damping ratios, each in [1e-6, 0.999] (:data:`bitlab.vibration.damping.DAMPING_RATIO_RANGE`).
    seed : int
        Seed of every search.
    other_inserts : int
        Inserts of the second case.

    Returns
    -------
    (pandas.DataFrame, dict)
        The 16-element study; {"<N> inserts": the table on both models}.
    """
    both, point = {}, None
    for n in (n_inserts, other_inserts):
        opt = optimise_row(drillstring, motion, n, rpm, seed=seed, announce_cost=False)
        if point is None:
            point = st.damping_study(drillstring, motion, n, rpm, opt.angles_deg, ratios, reoptimise=True, seed=seed)
        both[f"{n} inserts"] = damping_convergence(motion, n, rpm, ratios, opt.angles_deg, seed=seed)
    return point, both


def damping_models_table(both: dict) -> pd.DataFrame:
    """The reductions (%, 0.1) of :func:`damping_models`' tables side by side (the even-row energies left out),
    one column group per number of inserts.

    Parameters
    ----------
    both : dict
        The result of :func:`damping_models`: a table per number of inserts.
    """
    return pd.concat({k: v.drop(columns=[c for c in v.columns if "even" in c]).round(1) + 0.0
                      for k, v in both.items()}, axis=1)
