"""The future work of thesis section 11.1.2, computed.

* speed maps: RMS energy over a continuous range of bit speeds, and optimisation over a speed band;
* manufacturing tolerance: rounding to whole degrees, random angle errors, and a tolerance-robust
  optimisation (the mean energy over a fixed, seeded set of angle errors);
* mesh convergence of the objective and of the optimum;
* a whole bit: three cones with several rows each, their impulse trains superposed with phase
  offsets; and several vibration modes weighted into one objective;
* sensitivity to the damping ratio.

The composite objectives (:mod:`bitlab.patterns.composite`) are sums of terms
w_t * mean_s E_t(angles + delta_s) / E_t(even row), each with its exact adjoint gradient, optimised by
SLSQP from several starts under the gap constraints.

Keywords: ``drillstring`` is the model and ``motion`` one of "lateral", "axial", "torsional". Notebook 11
calls these through :mod:`bitlab.thesis.chapter11`.
"""
from __future__ import annotations


import numpy as np
import pandas as pd

from ..fe.models import thesis_drillstring
from ..vibration.energy import energy_model
from ..vibration.excitation import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_MIN_GAP_DEG, even_row, resonance_rpm
from ..patterns.composite import CompositeObjective, CompositeOptimum, Term, optimise_composite
from ..vibration.reduction import reduction_pct
from ..checks import check_int, check_positive, check_real, check_seed

__all__ = ["angle_errors", "band_objective", "damping_study", "mesh_study", "multi_mode_objective",
           "resonance_speeds", "robust_optimum", "speed_map", "tolerance_reductions", "whole_bit_angles",
           "whole_bit_energy"]


# ---------------------------------------------------------------------- speed maps
def speed_map(drillstring, motion: str, rows: dict, rpm, damping_ratio: float = 0.01,
              cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> pd.DataFrame:
    """RMS energy (J) of each named row at every speed of ``rpm`` (one column per row).

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    rows : dict
        Name -> insert angles (degrees).
    rpm : array_like
        Bit speeds (rpm = rev/min).
    damping_ratio : float, default 0.01
        Modal damping ratio.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    m = energy_model(drillstring, motion, damping_ratio)
    rpm = np.asarray(rpm, dtype=float)
    out = {"rpm": rpm}
    for name, angles in rows.items():
        a = np.asarray(angles, dtype=float)[None, :]
        out[name] = np.array([m.rms_batch(a, r, cone_to_bit_ratio, validate=False)[0] for r in rpm])
    return pd.DataFrame(out).set_index("rpm")


def resonance_speeds(drillstring, motion: str, n_inserts: int, rpm_range, harmonics=(1, 2),
                     cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> list:
    """(rpm, mode number, harmonic) where an even row's impulse rate (or harmonic) meets a natural frequency.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the (even) row.
    rpm_range : (float, float)
        Lowest and highest bit speed searched (rpm = rev/min).
    harmonics : sequence of int, default (1, 2)
        Harmonics of the impulse rate.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    f = drillstring.natural_frequencies(motion)
    lo, hi = rpm_range
    out = []
    for h in harmonics:
        for k, r in enumerate(resonance_rpm(n_inserts, f, cone_to_bit_ratio, h)):
            if lo <= r <= hi:
                out.append((float(r), k + 1, h))
    return sorted(out)


def band_objective(drillstring, motion: str, n_inserts: int, rpm_lo: float, rpm_hi: float, points: int = 16,
                   min_gap_deg: float = DEFAULT_MIN_GAP_DEG) -> CompositeObjective:
    """Mean normalised energy over ``points`` equally spaced speeds of the band (a quadrature of its average).

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the row.
    rpm_lo, rpm_hi : float
        Ends of the speed band (rpm = rev/min), 0 < rpm_lo < rpm_hi.
    points : int, default 16
        Speeds in the band, >= 2.
    min_gap_deg : float, default 9
        Least gap between neighbouring inserts (degrees).
    """
    lo = check_positive("rpm_lo", rpm_lo)
    hi = check_real("rpm_hi", rpm_hi, lo=lo, lo_open=True)
    p = check_int("points", points, lo=2)
    speeds = np.linspace(lo, hi, p)
    return CompositeObjective(drillstring, n_inserts, [Term(motion, float(r), 1.0 / p) for r in speeds], None, min_gap_deg)


# ---------------------------------------------------------------------- tolerance
def angle_errors(n_inserts: int, half_width_deg: float, samples: int, seed: int = 0) -> np.ndarray:
    """Seeded uniform angle errors in [-w, w] (S, N), the first insert (the reference) exact.

    Parameters
    ----------
    n_inserts : int
        Inserts per row N, >= 2.
    half_width_deg : float
        Half-width w of the uniform error (degrees), >= 0.
    samples : int
        Error samples S, >= 1.
    seed : int, default 0
        Seed of :func:`numpy.random.default_rng`.
    """
    w = check_real("half_width_deg", half_width_deg, lo=0.0)
    rng = np.random.default_rng(check_seed("seed", seed))
    d = rng.uniform(-w, w, size=(check_int("samples", samples, lo=1), check_int("n_inserts", n_inserts, lo=2)))
    d[:, 0] = 0.0
    return d


def tolerance_reductions(drillstring, motion: str, angles, rpm: float, errors: np.ndarray, damping_ratio: float = 0.01,
                         cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO) -> np.ndarray:
    """Reduction (%) against the even row of ``angles + errors[s]`` for every error sample.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    angles : array_like
        The nominal row (degrees), N angles.
    rpm : float
        Bit speed (rpm = rev/min).
    errors : numpy.ndarray, shape (S, N)
        Angle errors (degrees), e.g. from :func:`angle_errors`.
    damping_ratio : float, default 0.01
        Modal damping ratio.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    m = energy_model(drillstring, motion, damping_ratio)
    a = np.asarray(angles, dtype=float)
    rows = np.sort(a[None, :] + errors, axis=1)
    e = m.rms_batch(rows, rpm, cone_to_bit_ratio, validate=False)
    e0 = m.rms(even_row(a.size), rpm, cone_to_bit_ratio)
    return reduction_pct(e, e0)


def robust_optimum(drillstring, motion: str, n_inserts: int, rpm: float, half_width_deg: float = 0.5, samples: int = 16,
                   seed: int = 0, starts=(), random_starts: int = 6) -> CompositeOptimum:
    """Minimise the mean energy over ``samples`` seeded angle errors of +-``half_width_deg``.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the row.
    rpm : float
        Bit speed (rpm = rev/min).
    half_width_deg : float, default 0.5
        Half-width of the uniform angle errors (degrees).
    samples : int, default 16
        Error samples averaged.
    seed : int, default 0
        Seed of the errors and the optimiser.
    starts : sequence of array_like, default ()
        Start rows (degrees).
    random_starts : int, default 6
        Random feasible starts added.
    """
    delta = angle_errors(n_inserts, half_width_deg, samples, seed)
    obj = CompositeObjective(drillstring, n_inserts, [Term(motion, float(rpm))], delta,
                             min_gap_deg=DEFAULT_MIN_GAP_DEG)
    return optimise_composite(obj, starts, random_starts, seed)


# ---------------------------------------------------------------------- whole bit
def whole_bit_angles(rows_per_cone, cone_phases_deg=(0.0, 120.0, 240.0)) -> np.ndarray:
    """All impulse angles (degrees of cone rotation) of a bit whose identical cones carry ``rows_per_cone``
    (a list of rows, each a list of angles), the cones offset by ``cone_phases_deg``.

    Parameters
    ----------
    rows_per_cone : sequence of array_like
        The rows of one cone, each a list of insert angles (degrees).
    cone_phases_deg : sequence of float, default (0, 120, 240)
        Angular offset of each cone (degrees).
    """
    angs = [np.mod(np.asarray(r, dtype=float) + ph, 360.0) for ph in cone_phases_deg for r in rows_per_cone]
    return np.sort(np.concatenate(angs))


def whole_bit_energy(drillstring, motion: str, rows_per_cone, rpm: float, phase_samples: int = 32, seed: int = 0,
                     damping_ratio: float = 0.01, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
    """Mean and spread of the whole bit's RMS energy over random cone phases (cones roll independently):
    (mean J, 5th percentile, 95th percentile).

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    rows_per_cone : sequence of array_like
        The rows of one cone (degrees); the bit has three identical cones.
    rpm : float
        Bit speed (rpm = rev/min).
    phase_samples : int, default 32
        Random cone-phase samples, >= 1.
    seed : int, default 0
        Seed of the phases.
    damping_ratio : float, default 0.01
        Modal damping ratio.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    m = energy_model(drillstring, motion, damping_ratio)
    rng = np.random.default_rng(check_seed("seed", seed))
    vals = []
    for _ in range(check_int("phase_samples", phase_samples, lo=1)):
        ph = np.r_[0.0, rng.uniform(0, 360, 2)]
        vals.append(m.rms_batch(whole_bit_angles(rows_per_cone, ph)[None, :], rpm, cone_to_bit_ratio, validate=False)[0])
    vals = np.array(vals)
    return float(vals.mean()), float(np.percentile(vals, 5)), float(np.percentile(vals, 95))


def multi_mode_objective(drillstring, n_inserts: int, rpm: float, weights=None,
                         min_gap_deg: float = DEFAULT_MIN_GAP_DEG) -> CompositeObjective:
    """Weighted sum of the lateral, torsional and axial energies, each normalised by its even row.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    n_inserts : int
        Inserts in the row.
    rpm : float
        Bit speed (rpm = rev/min).
    weights : dict, optional
        Motion -> weight; default 1/3 each for lateral, torsional and axial.
    min_gap_deg : float, default 9
        Least gap between neighbouring inserts (degrees).
    """
    weights = weights or {"lateral": 1 / 3, "torsional": 1 / 3, "axial": 1 / 3}
    return CompositeObjective(drillstring, n_inserts, [Term(m, float(rpm), float(w)) for m, w in weights.items()], None,
                              min_gap_deg)


# ---------------------------------------------------------------------- mesh and damping
def mesh_study(motion: str, n_inserts: int, rpm: float, meshes=(16, 32, 64, 128), starts=(), seed: int = 0,
               random_starts: int = 4) -> pd.DataFrame:
    """Objective and optimum on refined meshes: even-row energy, the reduction of the 16-element optimum on each
    mesh, the reduction of a re-optimised row, and how far its angles moved from the 16-element optimum.

    Parameters
    ----------
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the row.
    rpm : float
        Bit speed (rpm = rev/min).
    meshes : sequence of int, default (16, 32, 64, 128)
        Element counts of the thesis string; the first gives the reference optimum.
    starts : sequence of array_like, default ()
        Start rows (degrees).
    seed : int, default 0
        Optimiser seed.
    random_starts : int, default 4
        Random feasible starts added.
    """
    from ..progress import progress
    rows = []
    base = None
    for n_el in progress(meshes, desc="mesh study", unit="mesh"):
        s = thesis_drillstring(n_el)
        obj = CompositeObjective(s, n_inserts, [Term(motion, float(rpm))])
        seeds = list(starts) + ([base.angles_deg] if base is not None else [])
        opt = optimise_composite(obj, seeds, random_starts, seed)
        if base is None:
            base = opt
        m = energy_model(s, motion, 0.01)
        e0 = m.rms(even_row(n_inserts), rpm)
        rows.append({"elements": n_el, "modes": len(s.natural_frequencies(motion)), "even energy (J)": e0,
                     "16-element optimum, reduction (%)": reduction_pct(m.rms(base.angles_deg, rpm), e0),
                     "re-optimised, reduction (%)": opt.reduction_pct,
                     "max angle change vs 16 elements (deg)": float(np.abs(opt.angles_deg - base.angles_deg).max())})
    return pd.DataFrame(rows).set_index("elements")


def damping_study(drillstring, motion: str, n_inserts: int, rpm: float, angles, ratios=(0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.65),
                  reoptimise: bool = True, seed: int = 0,
                  random_starts: int = 16) -> pd.DataFrame:
    """Reduction of ``angles`` (optimised at 1 %) and of a row re-optimised at each damping ratio.

    Parameters
    ----------
    drillstring : Drillstring
        The FE model.
    motion : str
        "lateral", "axial" or "torsional".
    n_inserts : int
        Inserts in the row.
    rpm : float
        Bit speed (rpm = rev/min).
    angles : array_like
        The row optimised at 1 % damping (degrees).
    ratios : sequence of float
        Modal damping ratios.
    reoptimise : bool, default True
        Also re-optimise a row at each ratio.
    seed : int, default 0
        Optimiser seed.
    random_starts : int, default 16
        Seeded random starts of each re-optimisation besides the given row and the even row. Fewer leave the
        result on whichever local optimum round-off favours: with 3, two BLAS settings gave 46.1 and 46.4 % at
        5 % damping; with 16, all three tested settings give the same row to 0.01 pp.
    """
    from ..progress import progress
    rows = []
    for z in progress(ratios, desc="damping study", unit="ratio"):
        m = energy_model(drillstring, motion, float(z))
        e0 = m.rms(even_row(n_inserts), rpm)
        row = {"damping ratio": z, "even energy (J)": e0,
               "1 % optimum, reduction (%)": reduction_pct(m.rms(np.asarray(angles, float), rpm), e0)}
        if reoptimise:
            obj = CompositeObjective(drillstring, n_inserts, [Term(motion, float(rpm), 1.0, float(z))])
            row["re-optimised, reduction (%)"] = optimise_composite(obj, [angles], random_starts, seed).reduction_pct
        rows.append(row)
    return pd.DataFrame(rows).set_index("damping ratio")
