"""The three ideas of thesis chapter 2 computed on a drillstring (notebook 02).

* :func:`damping_models`: a constant ratio, Rayleigh damping (eq. 2-1) and the power law (eq. 2-2);
* :func:`damping_energy_table`: what each does to the steady-state RMS energy of the even row (J);
* :func:`zv_demo`: a zero-vibration input shaper (section 2.2.6) on one mode, with its response;
* :func:`two_insert_sweep`: variable pitch (section 2.2.7) for a row of two inserts.

The figures are in :mod:`bitlab.vibration.figures`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..checks import check_int, check_positive
from ..defaults import DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from .damping import ConstantDamping, PowerLawDamping, RayleighDamping
from .energy import energy_rms_batch
from .steady import SteadyEnergy
from .excitation import even_row
from .reduction import reduction_pct
from .response import sdof_impulse_response
from .shaping import residual_vibration, zv_shaper

__all__ = ["ILLUSTRATIVE_POWER_LAW", "TwoInsertSweep", "ZVDemo", "damping_energy_table", "damping_models",
           "two_insert_sweep", "zv_demo"]

#: (a, b) of the power law zeta = a f^b chosen for illustration: the thesis gives no values (section 2.2.5).
ILLUSTRATIVE_POWER_LAW = (0.01, 0.5)


def damping_models(frequencies_hz, zeta: float = DEFAULT_DAMPING_RATIO, fit_modes=(1, 9)) -> dict:
    """The three damping models of notebook 02, keyed by their label.

    Parameters
    ----------
    frequencies_hz : array
        Natural frequencies (Hz) of the modes the Rayleigh model is fitted to.
    zeta : float
        The constant ratio (default 1 %, section 5.5), also the Rayleigh ratio at the fitted modes.
    fit_modes : tuple of int
        The two mode numbers (1-based) at which Rayleigh damping (eq. 2-1) gives ``zeta``.

    Returns
    -------
    dict
        Label -> :class:`bitlab.vibration.damping.DampingModel`: constant, Rayleigh (eq. 2-1) and the
        power law (eq. 2-2) with :data:`ILLUSTRATIVE_POWER_LAW`.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    i, j = (check_int("fit_modes", k, lo=1, hi=f.size) - 1 for k in fit_modes)
    pct = f"{100 * zeta:g} %"
    a, b = ILLUSTRATIVE_POWER_LAW
    return {f"constant {pct}": ConstantDamping(zeta),
            f"Rayleigh, {pct} at lateral modes {i + 1} and {j + 1}": RayleighDamping.fit(f[i], f[j], zeta, zeta),
            f"power law a = {a:g}, b = {b:g}": PowerLawDamping(a, b)}


def damping_energy_table(drillstring, models: dict, n_inserts: int = 20, rpms=(60, 150),
                         motions=("lateral", "axial")) -> pd.DataFrame:
    """Steady-state RMS energy (J, unit impulses of 1 N s) of the even row under each damping model.

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    models : dict
        Label -> damping model (:func:`damping_models`).
    n_inserts : int
        Inserts of the evenly spaced row.
    rpms : tuple of float
        Bit speeds (rpm).
    motions : tuple of str
        Motions tabulated.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``damping``, one column ``"<motion> <rpm> rpm (J)"`` per motion and speed (section 5.5's
        objective).
    """
    rows = []
    for name, d in models.items():
        row = {"damping": name}
        for motion in motions:
            e = SteadyEnergy(drillstring.modal(motion), d)
            for rpm in rpms:
                row[f"{motion} {rpm} rpm (J)"] = e.rms(even_row(n_inserts), rpm)
        rows.append(row)
    return pd.DataFrame(rows).set_index("damping")


@dataclass(frozen=True)
class ZVDemo:
    """A ZV shaper on one mode and the mode's response to it (section 2.2.6).

    Parameters
    ----------
    frequency_hz : float
        Design frequency f1, Hz.
    damping_ratio : float
        Damping ratio zeta (-).
    times_s, amplitudes : numpy.ndarray
        The shaper's impulse times (s) and amplitudes (-, sum 1).
    t_s : numpy.ndarray
        Time grid, s.
    single, shaped : numpy.ndarray
        Modal displacement (m per N s, unit modal mass) after one unit impulse and after the shaped pair.
    residual : float
        Residual vibration of the pair relative to one impulse at f1 (-).
    frequency_ratio : numpy.ndarray
        f / f1 (-) of the sensitivity curve.
    sensitivity : numpy.ndarray
        Residual vibration there (-).
    """

    frequency_hz: float
    damping_ratio: float
    times_s: np.ndarray
    amplitudes: np.ndarray
    t_s: np.ndarray
    single: np.ndarray
    shaped: np.ndarray
    residual: float
    frequency_ratio: np.ndarray
    sensitivity: np.ndarray


def zv_demo(frequency_hz: float, damping_ratio: float = DEFAULT_DAMPING_RATIO, duration_s: float = 0.15,
            points: int = 3001) -> ZVDemo:
    """The ZV shaper for one mode, its response and its sensitivity to the mode frequency (Figs. 2-10, 2-11).

    Parameters
    ----------
    frequency_hz : float
        The mode's natural frequency f1 (Hz), e.g. the first axial mode.
    damping_ratio : float
        Its damping ratio (default 1 %).
    duration_s : float
        Length of the response (s).
    points : int
        Samples of the response.

    Returns
    -------
    ZVDemo
        The sensitivity curve spans f/f1 = 0.2 to 3 in 400 points.
    """
    f1 = check_positive("frequency_hz", frequency_hz)
    times, amps = zv_shaper(f1, damping_ratio)
    t = np.linspace(0, check_positive("duration_s", duration_s), check_int("points", points, lo=2))
    k = (2 * np.pi * f1) ** 2
    single = sdof_impulse_response(t, 1.0, k, damping_ratio)
    shaped = sum(a * sdof_impulse_response(t - ti, 1.0, k, damping_ratio) for ti, a in zip(times, amps))
    ratio = np.linspace(0.2, 3.0, 400)
    return ZVDemo(f1, float(damping_ratio), times, amps, t, single, shaped,
                  float(residual_vibration(times, amps, f1, damping_ratio)), ratio,
                  residual_vibration(times, amps, ratio * f1, damping_ratio))


@dataclass(frozen=True)
class TwoInsertSweep:
    """RMS energy of a two-insert row against the second insert's angle (section 2.2.7).

    Attributes
    ----------
    theta2_deg : numpy.ndarray
        Angles of the second insert (deg); the first sits at 0
    rpm : float
        Bit speed (rpm)
    energy_j : dict
        Motion -> RMS energy at each angle (J)
    even_j : dict
        Motion -> RMS energy of the evenly spaced row, theta2 = 180 deg (J)
    """

    theta2_deg: np.ndarray
    rpm: float
    energy_j: dict
    even_j: dict

    def relative(self, motion: str) -> np.ndarray:
        """E_rms(theta2) / E_rms(180 deg) (-) of ``motion``.

        Parameters
        ----------
        motion : {"lateral", "torsional", "axial"}
            The motion.
        """
        return self.energy_j[motion] / self.even_j[motion]

    def summary(self) -> pd.DataFrame:
        """Best theta2 (deg) in [9, 180] of each motion (a row and its mirror give the same energy) and its
        reduction against 180 deg (%, one decimal)."""
        half = self.theta2_deg <= 180.0
        rows = []
        for motion, e in self.energy_j.items():
            best = int(np.argmin(np.where(half, e, np.inf)))
            rows.append({"mode": motion, "best theta2 (deg, mirror 360 - theta2)": float(self.theta2_deg[best]),
                         "reduction vs 180 deg (%)": round(reduction_pct(e[best], self.even_j[motion]), 1)})
        return pd.DataFrame(rows).set_index("mode")


def two_insert_sweep(drillstring, rpm: float = 90.0, step_deg: float = 0.5, min_gap_deg: float = DEFAULT_MIN_GAP_DEG,
                     motions=("lateral", "torsional", "axial")) -> TwoInsertSweep:
    """Sweep the second insert of a two-insert row from ``min_gap_deg`` to 360 - ``min_gap_deg`` (Fig. 2-13).

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    rpm : float
        Bit speed (rpm), default 90.
    step_deg : float
        Angle step (deg).
    min_gap_deg : float
        The minimum gap of section 5.4 (deg), bounding the sweep.
    motions : tuple of str
        Motions swept (any of :data:`bitlab.defaults.MOTIONS`).

    Returns
    -------
    TwoInsertSweep
        The second insert's angles (degrees) and the RMS energies (J) per motion.
    """
    bad = [m for m in motions if m not in MOTIONS]
    if bad:
        raise ValueError(f"motions = {motions!r}; allowed: any of {MOTIONS}")
    theta2 = np.arange(min_gap_deg, 360.0 - min_gap_deg + 0.01, check_positive("step_deg", step_deg))
    rows = np.column_stack([np.zeros_like(theta2), theta2])
    energy, even = {}, {}
    for motion in motions:
        energy[motion] = energy_rms_batch(drillstring, motion, rows, rpm, min_gap_deg=min_gap_deg)
        even[motion] = float(energy[motion][np.argmin(np.abs(theta2 - 180.0))])
    return TwoInsertSweep(theta2, float(rpm), energy, even)
