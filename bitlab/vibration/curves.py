"""Result records of the energy against time: a sampled steady-state curve and a build-up from rest.

Both are :class:`bitlab.records.Record` results: ``to_pandas()`` gives their samples as a table, ``plot()``
draws them, ``save`` / ``load`` keep them as JSON.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..records import Record, plot_axes

__all__ = ["BuildUp", "EnergyCurve"]


@dataclass(frozen=True)
class EnergyCurve(Record):
    """The energy E(t) (J) of one steady-state cone revolution, sampled on ``t`` (s).

    Parameters
    ----------
    t : numpy.ndarray
        Times from the revolution's first event, s.
    energy : numpy.ndarray
        Energy at each time, J (total or vibration part, as the engine counts it).
    period_s : float
        The cone period, s.
    """

    t: np.ndarray
    energy: np.ndarray
    period_s: float

    def to_pandas(self):
        """The samples: columns ``t_s`` (s) and ``energy_j`` (J).

        Returns
        -------
        pandas.DataFrame
            One row per sample.
        """
        import pandas as pd
        return pd.DataFrame({"t_s": np.asarray(self.t, float), "energy_j": np.asarray(self.energy, float)})

    def plot(self, ax=None):
        """E(t) over the revolution, with its RMS (the thesis's objective) as a dashed line.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        ax = plot_axes(ax)
        t_ms, e = 1e3 * np.asarray(self.t, float), np.asarray(self.energy, float)
        ax.plot(t_ms, e, lw=0.8, label="E(t)")
        ax.axhline(float(np.sqrt(np.mean(e**2))), ls="--", lw=0.8, color="k", label="RMS of the samples")
        ax.set(xlabel="time in the cone revolution (ms)", ylabel="energy (J)",
               title=f"energy over one revolution (T = {self.period_s * 1e3:.4g} ms)")
        ax.legend(loc="upper right")
        return ax


@dataclass(frozen=True)
class BuildUp(Record):
    """Per-revolution RMS and mean of the energy from rest (J), and the exact steady-state limit.

    ``t_end[r]`` is the end time of revolution r (s); ``rms[r]``, ``mean[r]`` are the RMS and mean of E over
    that revolution.

    Parameters
    ----------
    t_end : numpy.ndarray
        End time of each revolution, s.
    rms : numpy.ndarray
        RMS of the energy over each revolution, J.
    mean : numpy.ndarray
        Mean of the energy over each revolution, J.
    steady_rms : float
        The exact steady-state limit of ``rms``, J.
    period_s : float
        The cone period, s.
    """

    t_end: np.ndarray
    rms: np.ndarray
    mean: np.ndarray
    steady_rms: float
    period_s: float

    def revolutions_to_within(self, rel_tol: float) -> int:
        """First revolution (1-based count) after which the RMS stays within ``rel_tol`` of steady state.

        Parameters
        ----------
        rel_tol : float
            Relative tolerance on the RMS, e.g. 0.01.
        """
        err = np.abs(self.rms / self.steady_rms - 1.0)
        bad = np.flatnonzero(err > rel_tol)
        return int(bad[-1] + 2) if bad.size else 1

    def to_pandas(self):
        """One row per revolution: ``revolution`` (1-based), ``t_end_s`` (s), ``rms_j`` and ``mean_j`` (J),
        and ``rms_to_steady`` (the RMS over its steady-state limit).

        Returns
        -------
        pandas.DataFrame
            One row per revolution.
        """
        import pandas as pd
        rms = np.asarray(self.rms, float)
        return pd.DataFrame({"revolution": np.arange(1, rms.size + 1), "t_end_s": np.asarray(self.t_end, float),
                             "rms_j": rms, "mean_j": np.asarray(self.mean, float), "rms_to_steady": rms / self.steady_rms})

    def plot(self, ax=None):
        """The per-revolution RMS and mean against time, and the steady-state RMS (the curves of figures 5-4..5-9).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.
        """
        ax = plot_axes(ax)
        ax.plot(self.t_end, self.rms, lw=1.0, label="RMS per revolution")
        ax.plot(self.t_end, self.mean, lw=0.8, ls=":", label="mean per revolution")
        ax.axhline(self.steady_rms, ls="--", lw=0.8, color="k", label="steady-state RMS")
        ax.set(xlabel="time from rest (s)", ylabel="energy (J)",
               title=f"build-up: within 1 % after {self.revolutions_to_within(0.01)} revolutions")
        ax.legend(loc="lower right")
        return ax
