"""Figures of the vibration half (notebooks 02, 03, 05 and the runs of 05a): damping models, input shaping
and variable pitch (chapter 2), the SDOF response and mesh convergence (chapter 3), build-up, resonance map,
impulse energy, and the rows of one optimisation compared.

Each function takes results the notebooks compute with bitlab (natural frequencies,
:class:`bitlab.vibration.curves.BuildUp` objects, convergence tables, impulse responses, what
:mod:`bitlab.vibration.chapter2` computes) and draws one journal-style figure: mathtext labels with units,
panel letters, no hidden curves. The notebooks compute, call one of these and save with
:func:`bitlab.plotting.save_figure`.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .. import data
from ..fe.models import LENGTH_M
from ..plotting import describe_figure, fmt_pct, panel_letters, polar_row
from .excitation import DEFAULT_CONE_TO_BIT_RATIO, cone_period_s, insert_passing_frequency_hz

__all__ = ["build_up_grid", "damping_ratio_figure", "DENSE_POINTS", "energy_vs_time", "energy_vs_time_alt_text",
           "frequency_convergence_figure", "impulse_energy", "input_shaping_figure", "MESH_ERROR_FLOOR", "MODE_TEX",
           "plot_build_up", "resolved_time_grid", "resonance_map", "RESONANCE_TOPS_HZ", "row_comparison_figure",
           "ROW_STYLES", "sdof_figure", "thesis_resonance_map", "two_insert_figure"]


def plot_build_up(ax, energy_model, rows: dict, rpm: float, seconds: float = 60.0, cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO):
    """Per-revolution RMS of total energy from rest for each named row (dict name -> angles).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes drawn on.
    energy_model : SteadyEnergy
        Model with a ``build_up(angles, rpm, cone_to_bit_ratio, revolutions=)`` method.
    rows : dict
        Name -> insert angles (degrees).
    rpm : float
        Bit speed (rpm = rev/min).
    seconds : float, default 60
        Simulated time from rest (s), at least two cone revolutions.
    cone_to_bit_ratio : float, default 2
        Cone revolutions per bit revolution.
    """
    revs = max(2, int(seconds / cone_period_s(rpm, cone_to_bit_ratio)))
    for name, angles in rows.items():
        b = energy_model.build_up(angles, rpm, cone_to_bit_ratio, revolutions=revs)
        ax.plot(b.t_end, b.rms, label=f"{name}: {b.steady_rms:.3g} J")
    ax.set_xlabel(r"time $t$ (s)")
    ax.set_ylabel(r"RMS of total energy $E_{\mathrm{rms}}$ (J)")
    ax.legend(fontsize=7)
    return ax


#: Line styles of the three rows compared in chapter 6 (even, thesis's published row, bitlab's optimum).
ROW_STYLES = {"even row": dict(color="black", ls="-", lw=1.4),
              "thesis row (bitlab model)": dict(color="tab:blue", ls="--", lw=1.3),
              "bitlab optimum": dict(color="tab:red", ls="-", lw=1.3)}
#: Names of the modes as shown in panel titles.
MODE_TEX = {"lateral": "lateral", "torsional": "torsional", "axial": "axial"}
_RPM_COLOURS = {60.0: "tab:blue", 90.0: "tab:green", 150.0: "tab:red"}



def _rpm_colour(rpm, i):
    return _RPM_COLOURS.get(float(rpm), f"C{i}")


def resonance_map(natural_hz: dict, passing_hz, inserts=(6, 20), rpm=None, tops=None, tolerance=0.05,
                  marks=(60.0, 90.0, 150.0), highlight=None):
    """Insert-passing frequency against bit speed over the natural frequencies, with resonance bands.

    Parameters
    ----------
    natural_hz : dict
        Mode name -> natural frequencies (Hz), one panel per mode.
    passing_hz : callable
        ``passing_hz(n_inserts, rpm)`` -> insert-passing frequency (Hz), e.g.
        :func:`bitlab.vibration.excitation.insert_passing_frequency_hz`.
    inserts : tuple of int
        Row sizes drawn (first harmonic solid, second dotted).
    rpm : array, optional
        Bit speeds (rpm), default 30-200.
    tops : dict, optional
        Mode -> upper frequency limit of its panel (Hz).
    tolerance : float
        Half-width of the resonance band around each natural frequency, relative (default 5 %).
    marks : tuple of float
        Speeds marked by vertical lines (rpm).
    highlight : tuple, optional
        ``(mode, rpm, hz, text)`` annotated with a star.

    Returns
    -------
    matplotlib.figure.Figure
        Grey bands are f_k (1 +- tolerance), and a line is thick inside a band.
    """
    rpm = np.linspace(30, 200, 400) if rpm is None else np.asarray(rpm, dtype=float)
    modes = list(natural_hz)
    fig, axes = plt.subplots(1, len(modes), figsize=(4.0 * len(modes), 3.8))
    axes = np.atleast_1d(axes)
    colours = dict(zip(inserts, ("tab:blue", "tab:red", "tab:green", "tab:purple")))
    for ax, mode in zip(axes, modes):
        fn = np.asarray(natural_hz[mode], dtype=float)
        top = (tops or {}).get(mode, 1.1 * 2 * max(inserts) * rpm.max() / 60.0 * 2)
        for f in fn[fn < top]:
            ax.axhspan(f * (1 - tolerance), f * (1 + tolerance), color="0.85", lw=0, zorder=0)
            ax.axhline(f, color="0.55", lw=0.6, zorder=1)
        for n in inserts:
            for h, ls in ((1, "-"), (2, ":")):
                f = h * np.asarray(passing_hz(n, rpm), dtype=float)
                ax.plot(rpm, f, color=colours[n], ls=ls, lw=0.9, zorder=2,
                        label=rf"$N = {n}$" + ("" if h == 1 else r", $2\times$"))
                near = np.min(np.abs(f[:, None] / fn[None, :] - 1.0), axis=1) <= tolerance
                fn_near = np.where(near, f, np.nan)
                ax.plot(rpm, fn_near, color=colours[n], ls="-", lw=3.2, alpha=0.8, zorder=3,
                        solid_capstyle="butt")
        for r in marks:
            ax.axvline(r, color="k", lw=0.5, ls="--", zorder=1)
        ax.set_ylim(0, top)
        ax.set_xlim(rpm.min(), rpm.max())
        ax.set_xlabel(r"bit speed $n_{\mathrm{bit}}$ (rpm)")
        ax.set_title(f"{MODE_TEX.get(mode, mode)} modes")
        if highlight and highlight[0] == mode:
            _, hr, hf, text = highlight
            ax.plot([hr], [hf], "k*", ms=10, zorder=4)
            ax.annotate(text, (hr, hf), (0.08, 0.78), textcoords="axes fraction", fontsize=8,
                        arrowprops=dict(arrowstyle="->"), zorder=4)
    axes[0].set_ylabel(r"frequency $f$ (Hz)")
    axes[0].legend(loc="upper left", fontsize=7, framealpha=0.9)
    panel_letters(axes)
    fig.tight_layout()
    return fig


#: Upper frequency limit of each panel of :func:`thesis_resonance_map` (Hz): a few modes each.
RESONANCE_TOPS_HZ = {"lateral": 60, "torsional": 220, "axial": 330}


def thesis_resonance_map(drillstring, motions=("lateral", "torsional", "axial"), **kwargs):
    """:func:`resonance_map` of ``drillstring`` with chapter 11's example starred: 20 inserts at 150 rpm
    excite 100 Hz, beside the second axial mode of Table 6-7 (read from ``data/thesis/``).

    Parameters
    ----------
    drillstring : bitlab.Drillstring
        The FE model.
    motions : tuple of str
        One panel per motion.
    **kwargs
        Passed to :func:`resonance_map` (default panel tops :data:`RESONANCE_TOPS_HZ`).

    Returns
    -------
    matplotlib.figure.Figure
        The resonance map.
    """
    text = data.text_values()
    n, rpm, hz = int(text["resonance_example_inserts"]), text["resonance_example_rpm"], text["resonance_example_excitation_hz"]
    f2 = float(data.natural_frequencies("axial").iloc[1])
    kwargs.setdefault("tops", RESONANCE_TOPS_HZ)
    return resonance_map({m: drillstring.natural_frequencies(m) for m in motions}, insert_passing_frequency_hz,
                         highlight=("axial", rpm, hz, f"{n} inserts, {rpm:g} rpm:\n{hz:g} Hz vs {f2:g} Hz"), **kwargs)


def _settle_time(b, rel_tol=0.01):
    return b.revolutions_to_within(rel_tol) * b.period_s


def build_up_grid(build_ups: dict, rel_tol: float = 0.01, min_revolutions: int = 6):
    """Build-up of the RMS energy from rest, normalised by its exact steady state, one panel per case.

    Parameters
    ----------
    build_ups : dict
        ``(mode, n_inserts)`` -> {rpm: :class:`bitlab.vibration.curves.BuildUp`}; panels in rows of two
        (one row per mode).
    rel_tol : float
        The settling band drawn around 1 (default 1 %).
    min_revolutions : int
        The panels of one mode share a time axis running to 1.5 times their slowest settling time, and at
        least this many revolutions of the fastest speed, so no curve is a flat line on a long axis.

    Returns
    -------
    matplotlib.figure.Figure
        The exact steady state is the line at 1, drawn on top of the curves. Panels of the same mode have
        the same x-limits (a torsional or axial row settles within seconds, a lateral one in about a minute,
        so each mode keeps its own axis).
    """
    keys = list(build_ups)
    ncol = 2
    nrow = int(np.ceil(len(keys) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(10.5, 2.9 * nrow), squeeze=False)
    t_max = {}
    for mode, n in keys:
        items = build_ups[(mode, n)].values()
        t = max(max(1.5 * _settle_time(b, rel_tol) for b in items), min_revolutions * min(b.period_s for b in items))
        t_max[mode] = max(t_max.get(mode, 0.0), t)
    for ax, key in zip(axes.ravel(), keys):
        mode, n = key
        for i, (r, b) in enumerate(build_ups[key].items()):
            few = t_max[mode] / b.period_s < 60
            ax.plot(b.t_end, b.rms / b.steady_rms, color=_rpm_colour(r, i), lw=1.0 if few else 0.7, alpha=0.9,
                    marker="o" if few else None, ms=2.5,
                    label=rf"{r:g} rpm: $E_\infty$ = {b.steady_rms:.3g} J, 1 % in {_settle_time(b, rel_tol):.2g} s")
        ax.axhspan(1 - rel_tol, 1 + rel_tol, color="0.85", lw=0, zorder=0)
        ax.axhline(1.0, color="black", ls=(0, (4, 2)), lw=1.0, zorder=5, label="exact steady state")
        ax.set_xlim(0, t_max[mode])
        ax.set_title(f"{MODE_TEX.get(mode, mode)}, {n} inserts (even row)")
        ax.set_xlabel(r"time from rest $t$ (s)")
        ax.set_ylabel(r"$E_{\mathrm{rms}}(t)\,/\,E_{\mathrm{rms},\infty}$ (–)")
        ax.legend(fontsize=6.5, loc="best", framealpha=0.9)
    for ax in axes.ravel()[len(keys):]:
        ax.set_visible(False)
    panel_letters(axes.ravel()[:len(keys)])
    fig.tight_layout()
    return fig


def _guide(ax, h, e, order, style, label, floor: float = 0.0):
    """A slope-``order`` guide through the coarsest point of (h, e), drawn a factor 2 below it, down to ``floor``."""
    h = np.asarray(h, dtype=float)
    anchor_h, anchor_e = h.max(), np.asarray(e, dtype=float)[np.argmax(h)] / 2
    low = h.min() if floor <= 0 else max(h.min(), anchor_h * (floor / anchor_e) ** (1.0 / order))
    hh = np.array([low, h.max()])
    ax.loglog(hh, anchor_e * (hh / anchor_h) ** order, style, color="0.3", lw=1, label=label)


#: Relative frequency errors at or below this are drawn on it by :func:`frequency_convergence_figure` (Figure 3.1): 40 times
#: the eigen-solve's kernel-to-kernel scatter :data:`bitlab.fe.analytic.FREQUENCY_ROUNDOFF_SCATTER` (5e-8), so
#: every error drawn above it is known to 2.5 %; below it the 64- and 128-element lateral errors are round-off
#: (they change sign from one BLAS kernel to another) and would move the figure from machine to machine.
MESH_ERROR_FLOOR = 2e-6


def frequency_convergence_figure(conv: dict, length_m: float = LENGTH_M, modes_k=(1, 3), floor: float = MESH_ERROR_FLOOR):
    """Relative frequency error against element length: (a) the rods, (b) the lateral beam.

    Parameters
    ----------
    conv : dict
        ``"axial"``, ``"torsional"``, ``"lateral"`` -> DataFrame indexed by element count with columns
        ``"rel. error f<k>"`` (:func:`bitlab.thesis.compare.frequency_convergence`).
    length_m : float
        Length of the string (m), for :math:`h = L / n_e`; default the new model's 38.4 m (section 4.4).
    modes_k : tuple of int
        Modes drawn.
    floor : float, default :data:`MESH_ERROR_FLOOR` (2e-6)
        The round-off floor of the errors drawn: errors at or below it are drawn on it (a dashed grey line,
        labelled in the legend), because below it the error is round-off that changes from one BLAS kernel
        to another, not discretisation error.

    Notes
    -----
    The slope guides pass a factor 2 below the coarsest mesh's error (mode 1 of the rods, the last mode
    drawn of the beam), so their position is tied to the data, and stop at the floor. The axial and
    torsional errors coincide (a uniform rod's relative error does not depend on its wave speed): axial is
    drawn with filled markers, torsional with open ones on top. A panel with an error at or below the floor
    shows the floor as a dashed line named in its legend ("round-off floor 2e-6: smaller errors drawn on
    it"), so the figure says itself which points are clipped.
    """
    floor = float(floor)
    if not floor > 0:
        raise ValueError(f"floor = {floor!r}; allowed: > 0 (a relative error on a log axis)")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.9))
    markers = {1: "o", 2: "^", 3: "s"}
    colours = {1: "tab:blue", 2: "tab:green", 3: "tab:red"}
    for mode, face, size in (("axial", None, 4), ("torsional", "none", 8)):
        df = conv[mode]
        h = length_m / df.index.to_numpy()
        for k in modes_k:
            e = np.maximum(np.abs(df[f"rel. error f{k}"].to_numpy()), floor)
            axes[0].loglog(h, e, marker=markers.get(k, "o"), ms=size, color=colours.get(k, "k"),
                           mfc=face if face else colours.get(k, "k"), ls="-" if mode == "axial" else "none",
                           lw=1, label=f"{mode}, mode {k}")
    h = length_m / conv["axial"].index.to_numpy()
    _guide(axes[0], h, np.abs(conv["axial"][f"rel. error f{modes_k[0]}"]), 2, ":", r"slope 2 ($\propto h^2$)", floor)
    df = conv["lateral"]
    h = length_m / df.index.to_numpy()
    for k in modes_k:
        e = np.maximum(np.abs(df[f"rel. error f{k}"].to_numpy()), floor)
        axes[1].loglog(h, e, marker=markers.get(k, "o"), ms=4, color=colours.get(k, "k"), lw=1,
                       label=f"lateral, mode {k}")
    _guide(axes[1], h, np.abs(df[f"rel. error f{modes_k[-1]}"]), 4, "-.", r"slope 4 ($\propto h^4$)", floor)
    axes[0].set_title("rods: exact $f_k = (2k-1)c/4L$")
    axes[1].set_title("beam: against a 512-element mesh")
    clipped = [any((np.abs(conv[m][f"rel. error f{k}"]) <= floor).any() for m in motions for k in modes_k)
               for motions in (("axial", "torsional"), ("lateral",))]
    for ax, at_floor in zip(axes, clipped):
        if at_floor:                  # the floor is drawn (and named in the legend) where an error sits on it
            ax.axhline(floor, color="0.5", ls="--", lw=0.8,
                       label=f"round-off floor {floor:.0e}: smaller errors drawn on it".replace("e-0", "e-"))
            ax.set_ylim(bottom=floor / 2)
        ax.set_xlabel(r"element length $h$ (m)")
        ax.legend(fontsize=7, loc="upper left" if at_floor else "lower right")
    axes[0].set_ylabel(r"relative error $|f_{\mathrm{FE}}/f - 1|$ (–)")
    panel_letters(axes)
    fig.tight_layout()
    return fig


def resolved_time_grid(f_max_hz: float, duration_s: float, points_per_period: int = 20) -> np.ndarray:
    """Times (s) from 0 to ``duration_s`` sampling a ``f_max_hz`` oscillation ``points_per_period`` times.

    Energy oscillates at twice the modal frequency, so 20 points per period of the highest mode keep
    10 per energy oscillation, well clear of aliasing.

    Parameters
    ----------
    f_max_hz : float
        Highest natural frequency to resolve (Hz), > 0.
    duration_s : float
        End time (s), > 0.
    points_per_period : int, default 20
        Samples per period of ``f_max_hz``, >= 4.
    """
    if not (f_max_hz > 0 and duration_s > 0 and points_per_period >= 4):
        raise ValueError(f"f_max_hz = {f_max_hz!r}, duration_s = {duration_s!r}, points_per_period = "
                         f"{points_per_period!r}; allowed: positive, positive, >= 4")
    dt = 1.0 / (points_per_period * f_max_hz)
    return np.arange(int(np.ceil(duration_s / dt)) + 1) * dt


def impulse_energy(responses: dict, f_max_hz: dict | None = None):
    """Kinetic, potential and total energy after a unit impulse at the bit, one panel per mode.

    ``responses``: mode -> :class:`bitlab.vibration.response.ImpulseResponse` (sampled finely enough, see
    :func:`resolved_time_grid`); ``f_max_hz``: mode -> highest natural frequency, shown in the title.

    Parameters
    ----------
    responses : dict
        Motion -> :class:`bitlab.vibration.response.ImpulseResponse` (t in s, energies in J).
    f_max_hz : dict, optional
        Motion -> highest natural frequency (Hz), shown in the panel title.
    """
    fig, axes = plt.subplots(1, len(responses), figsize=(11, 3.2))
    axes = np.atleast_1d(axes)
    for ax, (mode, r) in zip(axes, responses.items()):
        ax.plot(r.t * 1e3, r.kinetic, color="tab:orange", label="kinetic $T$ (3-20)", lw=0.6)
        ax.plot(r.t * 1e3, r.potential, color="tab:blue", label="potential $V$ (3-21)", lw=0.6)
        ax.plot(r.t * 1e3, r.total, "k", label="total $E = T + V$ (3-22)", lw=1.3)
        dt = float(r.t[1] - r.t[0])
        extra = f", $f_{{\\max}}$ = {f_max_hz[mode]:.0f} Hz" if f_max_hz and mode in f_max_hz else ""
        ax.set_title(f"{mode}: $\\Delta t$ = {dt * 1e6:.0f} µs{extra}", fontsize=8)
        ax.set_xlabel(r"time $t$ (ms)")
        ax.set_xlim(0, r.t[-1] * 1e3)
    axes[0].set_ylabel(r"energy per unit impulse (J/(N s)$^2$)")
    axes[0].legend(fontsize=7)
    panel_letters(axes)
    fig.tight_layout()
    return fig


#: :func:`energy_vs_time` draws a series with more points than this on its time axis as windowed bands.
DENSE_POINTS = 60


def _windowed(t, y, t_max: float, windows: int = DENSE_POINTS):
    """(window centres, mean, min, max) of ``y`` over ``windows`` equal windows of [0, ``t_max``]."""
    edges = np.linspace(0.0, t_max, windows + 1)
    k = np.digitize(t, edges) - 1
    rows = [(0.5 * (edges[i] + edges[i + 1]), y[k == i].mean(), y[k == i].min(), y[k == i].max())
            for i in range(windows) if np.any(k == i)]
    return tuple(np.array(c) for c in zip(*rows))


def _energy_panel(ax, builds: dict, ref: float, t_max: float):
    """One panel of :func:`energy_vs_time`; returns whether a series was drawn as bands."""
    banded = False
    for label, b in builds.items():
        style = dict(ROW_STYLES.get(label, {}))
        y = b.rms / ref
        inside = b.t_end <= t_max * (1 + 1e-9)
        name = label if label == "even row" else f"{label}: {fmt_pct(100 * (1 - b.steady_rms / ref))} %"
        if inside.sum() > DENSE_POINTS:
            tc, mean, lo, hi = _windowed(b.t_end[inside], y[inside], t_max)
            ax.fill_between(tc, lo, hi, color=style.get("color", "k"), alpha=0.18, lw=0)
            ax.plot(tc, mean, **style, label=name)
            banded = True
        else:
            ax.plot(b.t_end[inside], y[inside], marker="o", ms=2.5, **style, label=name)
        ax.axhline(b.steady_rms / ref, color=style.get("color", "k"), lw=0.6, ls=":", zorder=0)
    return banded


def energy_vs_time(panels, rel_tol: float = 0.01, min_revolutions: int = 10, ncols: int = 3):
    """RMS energy from rest of the even row, the thesis's row and bitlab's optimum, normalised.

    Every panel has the same time axis: 1.3 times the slowest settling time (to ``rel_tol``) of any panel and
    at least ``min_revolutions`` revolutions, within the shortest simulated time. A series with more than
    :data:`DENSE_POINTS` revolutions on it is drawn as the mean over :data:`DENSE_POINTS` equal time windows
    (line) and its range in each (band), so a transient that swings from one revolution to the next reads
    as its envelope; sparse series are drawn per revolution with markers. Reductions in the legend print
    "0 %", never "-0 %".

    Parameters
    ----------
    panels : list of (title, dict)
        Each dict maps a row label (keys of :data:`ROW_STYLES`) to its :class:`bitlab.vibration.curves.BuildUp`;
        the even row's steady state normalises the panel, so the right-hand levels read as
        1 - reduction.
    rel_tol, min_revolutions
        The time axis, as above.
    ncols : int, default 3
        Panels per row of the figure.
    """
    nrow = int(np.ceil(len(panels) / ncols))
    fig, axes = plt.subplots(nrow, ncols, figsize=(4.0 * ncols, 3.0 * nrow), squeeze=False)
    builds_all = [b for _, builds in panels for b in builds.values()]
    t_max = max(max(1.3 * _settle_time(b, rel_tol), min_revolutions * b.period_s) for b in builds_all)
    t_max = min(t_max, min(float(b.t_end[-1]) for b in builds_all))
    banded = False
    for ax, (title, builds) in zip(axes.ravel(), panels):
        even = builds.get("even row") or next(iter(builds.values()))
        banded |= _energy_panel(ax, builds, even.steady_rms, t_max)
        ax.set_xlim(0, t_max)
        ax.set_ylim(0, None)
        ax.set_title(title)
        ax.set_xlabel(r"time from rest $t$ (s)")
        ax.set_ylabel(r"$E_{\mathrm{rms}}\,/\,E_{\mathrm{rms},\infty}^{\mathrm{even}}$ (–)")
        ax.legend(fontsize=6.5, loc="best", framealpha=0.9)
    for ax in axes.ravel()[len(panels):]:
        ax.set_visible(False)
    panel_letters(axes.ravel()[:len(panels)])
    if banded:
        fig.text(0.5, 0.0, f"Lines: mean over each {t_max / DENSE_POINTS:.2g} s window; bands: the range of the "
                 "per-revolution values in it; dotted: the steady states.", ha="center", va="bottom", fontsize=7)
    fig.tight_layout(rect=(0, 0.03 if banded else 0, 1, 1))
    return describe_figure(fig, energy_vs_time_alt_text(panels, t_max))


def energy_vs_time_alt_text(panels, t_max: float) -> str:
    """Alt text of :func:`energy_vs_time`, generated from its build-ups.

    Parameters
    ----------
    panels : list of (title, dict)
        As for :func:`energy_vs_time`.
    t_max : float
        The time axis' end (s).
    """
    parts = []
    for title, builds in panels:
        even = builds.get("even row") or next(iter(builds.values()))
        red = [f"{k} {fmt_pct(100 * (1 - b.steady_rms / even.steady_rms))} %" for k, b in builds.items() if b is not even]
        peak = max(float(np.max(b.rms / even.steady_rms)) for b in builds.values())
        parts.append(f"{title}: peak {peak:.2f}, reductions " + ", ".join(red))
    return (f"{len(panels)} panels of the RMS energy per revolution, normalised by the even row's steady state, "
            f"against time from rest from 0 to {t_max:.3g} s in every panel; the even row levels off at 1 and the "
            "other rows at 1 minus their reduction. " + "; ".join(parts) + ".")


def damping_ratio_figure(modal, models: dict):
    """Modal damping ratio (%) against natural frequency (Hz) under each damping model (eqs. 2-1, 2-2).

    Parameters
    ----------
    modal : bitlab.fe.modal.ModalModel
        The modes (here the lateral modes of the thesis model).
    models : dict
        Label -> damping model (:func:`bitlab.vibration.chapter2.damping_models`), one line each.

    Returns
    -------
    matplotlib.figure.Figure
        Log-log axes; line ``i`` holds (f_k in Hz, 100 zeta_k in %).
    """
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name, d in models.items():
        ax.plot(modal.frequencies_hz, 100 * d.ratios(modal.omega), "o-", ms=3, label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"natural frequency $f_k$ (Hz), lateral modes of the thesis model")
    ax.set_ylabel(r"damping ratio $\zeta_k$ (%)")
    ax.legend(fontsize=7)
    ax.set_title(r"modal damping ratio $\zeta_k$ against $f_k$")
    return fig


def input_shaping_figure(demo):
    """(a) One mode's response to one impulse and to the ZV pair; (b) residual vibration against f/f1.

    Parameters
    ----------
    demo : bitlab.vibration.chapter2.ZVDemo
        The demonstration to draw.

    Returns
    -------
    matplotlib.figure.Figure
        Panel (a): time (ms) against x / max x of the single impulse (-); panel (b): f/f1 (-) against the
        residual vibration ratio (-). Cf. thesis Figs. 2-10, 2-11.
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 3))
    peak = demo.single.max()
    axes[0].plot(demo.t_s * 1e3, demo.single / peak, label="one unit impulse")
    axes[0].plot(demo.t_s * 1e3, demo.shaped / peak, label="ZV-shaped pair")
    axes[0].set_xlabel(r"time $t$ (ms)")
    axes[0].set_ylabel(r"modal displacement $x/x_{\max}$ (–)")
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"first axial mode, $f_1$ = {demo.frequency_hz:.2f} Hz, $\\zeta$ = {100 * demo.damping_ratio:g} %")
    axes[1].plot(demo.frequency_ratio, demo.sensitivity)
    axes[1].set_xlabel(r"mode frequency / design frequency $f/f_1$ (–)")
    axes[1].set_ylabel("residual vibration ratio (–)")
    axes[1].set_title("the shaper cancels its own mode, and odd multiples")
    panel_letters(axes)
    fig.tight_layout()
    return fig


def two_insert_figure(sweep):
    """E_rms(theta2) / E_rms(180 deg) of each motion for a two-insert row (cf. thesis Figs. 2-13, 5-1).

    Parameters
    ----------
    sweep : bitlab.vibration.chapter2.TwoInsertSweep
        The sweep to draw.

    Returns
    -------
    matplotlib.figure.Figure
        One line per motion: (theta2 in deg, relative energy, -); a dotted line at 180 deg.
    """
    fig, ax = plt.subplots(figsize=(6.5, 3.5))
    for motion in sweep.energy_j:
        ax.plot(sweep.theta2_deg, sweep.relative(motion), label=motion)
    ax.axvline(180, color="0.5", ls=":")
    ax.set_xlabel(r"angle of the second insert $\theta_2$ (deg)")
    ax.set_ylabel(r"$E_{\mathrm{rms}}(\theta_2)\,/\,E_{\mathrm{rms}}(180°)$ (–)")
    ax.legend(fontsize=7)
    ax.set_title(f"two inserts at {sweep.rpm:g} rpm")
    return fig


def sdof_figure(check):
    """Impulse response of an SDOF system by eq. 3-10 (line) and by modal superposition (circles).

    Parameters
    ----------
    check : bitlab.vibration.impulse_checks.SDOFCheck
        The check to draw.

    Returns
    -------
    matplotlib.figure.Figure
        Time in ms against displacement in nm per N s; every 25th modal sample is marked
        (cf. thesis Fig. 3-2).
    """
    fig, ax = plt.subplots(figsize=(6, 2.8))
    ax.plot(check.t_s * 1e3, check.x_sdof * 1e9, label="eq. 3-10")
    ax.plot(check.t_s[::25] * 1e3, check.x_modal[::25] * 1e9, "o", ms=3, label="bitlab modal")
    ax.set_xlabel(r"time $t$ (ms)")
    ax.set_ylabel(r"displacement $x$ (nm per N s)")
    ax.legend()
    ax.set_title(rf"SDOF impulse response, $\zeta$ = {100 * check.damping_ratio:g} %")
    return fig


def row_comparison_figure(energy_model, rows: dict, rpm: float, seconds: float = 5.0,
                          cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, title: str = "",
                          point_impulse: bool = True):
    """(a) RMS of the total energy per cone revolution from rest for each row; (b) the rows around the cone.

    Parameters
    ----------
    energy_model : bitlab.vibration.steady.SteadyEnergy
        The closed-form model of one motion (:func:`bitlab.vibration.energy.energy_model`).
    rows : dict
        Label -> insert angles (deg); the first row is drawn grey inside the others on the polar axis.
    rpm : float
        Bit speed (rpm) of the build-up.
    seconds : float
        Time from rest (s).
    cone_to_bit_ratio : float
        Cone revolutions per bit revolution.
    title : str
        Title of panel (a).
    point_impulse : bool
        False for a contact-pulse model: the build-up from rest is computed for point impulses only, so
        panel (a) says so instead.

    Returns
    -------
    matplotlib.figure.Figure
        Panel (a): time (s) against E_rms (J), legends with the steady values (cf. thesis Figs. 5-4 to 5-9,
        6-1 to 6-6); panel (b): polar axis of the insert angles.
    """
    fig = plt.figure(figsize=(10, 3.6))
    ax1 = fig.add_subplot(1, 2, 1)
    if point_impulse:
        plot_build_up(ax1, energy_model, rows, rpm, seconds=seconds, cone_to_bit_ratio=cone_to_bit_ratio)
    else:
        ax1.text(0.5, 0.5, "build-up from rest: point impulses only", ha="center", transform=ax1.transAxes)
    ax1.set_title(title)
    ax2 = fig.add_subplot(1, 2, 2, projection="polar")
    for i, (label, angles) in enumerate(rows.items()):
        if i == 0:
            polar_row(ax2, angles, label, color="0.6", radius=0.8)
        else:
            polar_row(ax2, angles, label, color="tab:red" if i == 1 else f"C{i}")
    ax2.legend(fontsize=7, loc="lower right")
    panel_letters([ax1, ax2])
    return fig
