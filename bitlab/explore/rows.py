"""Insert-row explorer: one cone row's steady vibratory energy, live, as widgets (chapters 4-6).

Inputs: motion (lateral, axial, torsional), number of inserts, bit speed, modal damping ratio,
excitation (the point impulse of section 4.5, or a finite contact pulse when bitlab's
:func:`bitlab.energy_rms` takes ``pulse_s``), minimum gap (section 5.4) and the row: evenly spaced,
the thesis's published row for a chapter-6 case (Tables 6-2..6-11, through
:func:`bitlab.thesis.chapter6.thesis_pattern`), bitlab's optimum (the last *Optimise* run, else the stored
chapter-6 optimum of notebook 06), or angles typed in.

Shown: the steady RMS of total energy (J, eqs. 3-20..3-22, :func:`bitlab.energy_rms`) and its reduction
against the even row, the row on a polar plot with the minimum-gap wedges, the energy over a speed
range with the insert-passing resonances of the natural frequencies (:func:`bitlab.vibration.excitation.resonance_rpm`)
marked, and the build-up from rest (:meth:`bitlab.SteadyEnergy.build_up`). *Optimise* runs
:func:`bitlab.optimise_row` in a background thread with a progress bar and a cooperative *Cancel*; the
result is saved as the JSON record notebook 05 (and so every sweep) writes.
"""
from __future__ import annotations

import html
import threading
import time

import ipywidgets as w
import numpy as np
from matplotlib.ticker import NullLocator

from ..checks import check_choice, check_int, check_positive, check_real
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..fe.models import thesis_drillstring
from ..vibration.damping import check_damping_ratio
from ..thesis import chapter6
from ..vibration.energy import energy_model, energy_rms, energy_rms_batch
from ..vibration.reduction import reduction_pct
from ..vibration.excitation import (cone_period_s, cyclic_gaps_deg, even_row, insert_passing_frequency_hz, resonance_rpm,
                                   validate_row)
from ..plotting import polar_row
from ..vibration.figures import plot_build_up
from ..vibration.contact import contact_duration_s
from .common import Field, Panel, error_argument, nice_ceil, number_box, number_span, parse_angles, parse_number
from .search import OptimisePanel
from .sources import (PrecomputedBuildUps, check_n_inserts, check_speed_range, stored_optimum,
                      thesis_case)

__all__ = ["RowExplorer", "IMPULSE", "PULSE", "ROWS", "CASES"]

IMPULSE, PULSE = "point impulse", "contact pulse"
ROWS = ("even", "thesis", "bitlab optimum", "typed")
CASES = {"60 rpm": "60", "90 rpm": "90", "150 rpm": "150", "60/75/90 rpm": "60-75-90"}


def _pulse_s(text):
    """The contact-pulse box -> ``pulse_s``: "arc" (the contact arc's duration at each speed, the
    compendium's default, :func:`bitlab.vibration.contact.contact_duration_s`) or a duration typed in ms."""
    if str(text).strip().lower() == "arc":
        return "arc"
    return check_positive("pulse_ms", parse_number(text, "pulse_ms")) / 1e3


def _pulse_ms_text(pulse_s, rpm: float) -> str:
    """"12.0 ms (contact arc)" or "4 ms": the pulse the summary states."""
    if pulse_s == "arc":
        return f"{contact_duration_s(rpm) * 1e3:.1f} ms (contact arc)"
    return f"{pulse_s * 1e3:g} ms"


class RowExplorer:
    """The insert-row explorer; display ``.widget``. Every value can be set from Python (``.fields[name].value``).

    Parameters are the initial values; ``drillstring`` defaults to
    :func:`bitlab.thesis_drillstring`;
    ``results_dir`` is where *Save* writes (default ``results/explorer``).

    Parameters
    ----------
    drillstring : Drillstring, optional
        The FE model (default :func:`bitlab.thesis_drillstring`).
    motion : {"axial", "lateral", "torsional"}, default "axial"
        The motion.
    n_inserts : int, default 20
        Inserts in the row.
    rpm : float, default 150
        Bit speed, rpm, in the slider's range [10, 300] (beyond it the speed is refused beside the slider).
    damping_ratio : float, default 0.01
        Modal damping ratio.
    row : {"even", "thesis", "bitlab optimum", "typed"}, default "thesis"
        Which row is shown first.
    case : str, default "150 rpm"
        The chapter-6 case of the thesis's row.
    angles : str, default ""
        A typed row, degrees separated by commas.
    min_gap_deg : float, default 9
        Smallest gap between neighbouring inserts, degrees.
    speed_range : tuple of float, default (30, 250)
        Bit speeds of the speed map, rpm, within the slider's range [5, 400].
    results_dir : str or pathlib.Path, optional
        Where *Save* writes (default ``results/explorer``).
    cone_to_bit_ratio : float, default 2
        Cone speed / bit speed (eq. 4-1).
    speeds : int, default 160
        Points of the speed map.
    """

    def __init__(self, drillstring=None, *, motion: str = "axial", n_inserts: int = 20, rpm: float = 150.0,
                 damping_ratio: float = DEFAULT_DAMPING_RATIO, row: str = "thesis", case: str = "150 rpm", angles: str = "",
                 min_gap_deg: float = DEFAULT_MIN_GAP_DEG, speed_range=(30.0, 250.0), results_dir=None,
                 cone_to_bit_ratio: float = DEFAULT_CONE_TO_BIT_RATIO, speeds: int = 160):
        self.string = drillstring if drillstring is not None else thesis_drillstring()
        self.ratio = check_positive("cone_to_bit_ratio", cone_to_bit_ratio)
        self.n_speeds = check_int("speeds", speeds, lo=10, hi=2000)
        lay = w.Layout(width="220px")
        f = [Field("motion", "motion", w.Dropdown(options=MOTIONS, value=motion, layout=lay)),
             Field("n_inserts", "inserts", number_box(n_inserts, lay), number=int),
             Field("rpm", "bit speed", w.FloatSlider(value=rpm, min=10.0, max=300.0, step=0.5, continuous_update=False,
                                                     layout=w.Layout(width="250px")), unit="rpm"),
             Field("damping_ratio", "damping ratio", number_box(damping_ratio, lay), number=float),
             Field("excitation", "excitation", w.Dropdown(options=[IMPULSE, PULSE], value=IMPULSE,
                                                          layout=lay)),
             Field("pulse_ms", "contact pulse", w.Text(value="arc", continuous_update=False, layout=lay),
                   aliases=("pulse_s",), unit="ms, or arc: the contact arc's duration at the speed"),
             Field("row", "row", w.Dropdown(options=ROWS, value=row, layout=lay)),
             Field("case", "thesis case", w.Dropdown(options=list(CASES), value=case, layout=lay)),
             Field("angles_deg", "typed angles", w.Text(value=angles, placeholder="0, 18, 40, ... (deg)",
                                                        continuous_update=False, layout=w.Layout(width="320px")),
                   aliases=("angles",)),
             Field("min_gap_deg", "minimum gap", number_box(min_gap_deg, lay), unit="deg", number=float),
             Field("speed_range", "speed range", w.FloatRangeSlider(value=tuple(speed_range), min=5.0, max=400.0,
                                                                    step=5.0, continuous_update=False,
                                                                    layout=w.Layout(width="210px")), unit="rpm")]
        self.fields = {x.name: x for x in f}
        for name, value in (("rpm", rpm), ("speed_range", speed_range)):   # a slider would clamp what it is given
            self.fields[name].value = value
        self.summary = w.HTML()
        self.summary.add_class("bitlab-row-summary")
        self.status = w.HTML()
        self.panels = {"polar": Panel((3.2, 3.6), polar=True, left=0.1, right=0.9, bottom=0.14, top=0.8),
                       "speed": Panel((4.2, 3.6), left=0.17, right=0.97, bottom=0.14, top=0.9),
                       "build": Panel((4.2, 3.6), left=0.17, right=0.97, bottom=0.14, top=0.9)}
        ax = self.panels["speed"].ax
        ax.set_yscale("log")
        ax.yaxis.set_minor_locator(NullLocator())
        ax.set_xlabel("bit speed (rpm); blue: N x passing = f_k (dotted: 2nd)", fontsize=7)
        ax.set_ylabel("steady RMS energy (J)")
        ax.set_title("steady energy over the speed range", fontsize=8, y=1.0)
        self.search = OptimisePanel(self, results_dir)
        self.optimum = None          # (RowOptimum, parameters dict) of the last Optimise run
        self.shown = {}              # the numbers on display, for tests and the benchmark
        self.last_update_s = float("nan")
        self._curves = {}
        self._limits = {}
        self._lock = threading.RLock()
        self._syncing = False
        for x in f:
            x.observe(self._on_change)
        self.widget = w.VBox([w.HTML("<b>Insert-row explorer</b>"), w.HBox([w.VBox([x.box for x in f[:6]]),
                                                                             w.VBox([x.box for x in f[6:]])]),
                              self.summary, w.HBox([p.image for p in self.panels.values()], layout=w.Layout(flex_flow="row wrap")), self.search.widget, self.status])
        self.update()

    # ------------------------------------------------------------------ inputs
    def _on_change(self, change):
        if self._syncing:
            return
        owner = change["owner"]
        if owner is self.fields["angles_deg"].widget and self.fields["row"].value != "typed":
            self._sync(lambda: setattr(self.fields["row"], "value", "typed"))
        elif owner is self.fields["n_inserts"].widget and self.fields["row"].value == "typed":
            self._sync(lambda: setattr(self.fields["row"], "value", "even"))
        self.update()

    def _sync(self, fn):
        self._syncing = True
        try:
            fn()
        finally:
            self._syncing = False

    def _row(self, motion, n, gap):
        """(sorted angles, label) of the chosen row; ValueError naming the field otherwise."""
        choice = check_choice("row", self.fields["row"].value, ROWS)
        pattern = CASES[self.fields["case"].value]
        if choice == "even":
            return even_row(n), f"even, {n} inserts"
        if choice == "thesis":
            case = thesis_case(motion, n, pattern)
            # a refused thesis row is the row's (and the gap's) matter, not the typed-angles box's
            return (validate_row(chapter6.thesis_pattern(case), gap, name=f"row = 'thesis' (Table {case.table})"),
                    f"thesis, Table {case.table}")
        if choice == "bitlab optimum":
            if self.optimum is not None and (self.optimum[0].motion, self.optimum[0].n_inserts) == (motion, n):
                opt = self.optimum[0]
                return opt.angles_deg, f"bitlab optimum ({opt.method}, {', '.join(f'{r:g}' for r in opt.rpms)} rpm)"
            a = stored_optimum(motion, n, pattern)
            if a is None:
                raise ValueError(f"row = 'bitlab optimum': none for {motion}, {n} inserts, {pattern} rpm yet; "
                                 "allowed: press Optimise, or a chapter-6 case (6 or 20 inserts)")
            return (validate_row(a, gap - 1e-7, name="row = 'bitlab optimum'"),
                    f"bitlab optimum (notebook 06, {pattern} rpm)")
        text = self.fields["angles_deg"].value
        if not str(text).strip():
            raise ValueError("angles_deg = '' is empty; allowed: angles in degrees separated by commas")
        a = validate_row(parse_angles(text), gap, name="angles_deg")
        if a.size < 2:
            raise ValueError(f"angles_deg = {text!r} has one angle; allowed: at least 2 inserts")
        if self.fields["n_inserts"].value != a.size:
            self._sync(lambda: setattr(self.fields["n_inserts"], "value", int(a.size)))
        return a, f"typed, {a.size} inserts"

    def inputs(self) -> dict:
        """The checked inputs: motion, n_inserts, rpm, damping_ratio, pulse_s (None: point impulse), angles_deg,
        row_label, min_gap_deg, speed_range. Raises ValueError (all field messages joined) if any is refused."""
        errors, v = {}, {}

        def take(key, fn):
            try:
                v[key] = fn()
            except (ValueError, TypeError) as exc:
                errors.setdefault(self._route(str(exc)) or key, str(exc))

        fv = {}
        for k, x in self.fields.items():          # a box that holds no number of its kind is refused first
            take(k, lambda x=x: x.value)
            if k in v:
                fv[k] = v.pop(k)
        if errors:
            self._show_errors(errors)
            raise ValueError("; ".join(errors.values()))
        take("motion", lambda: check_choice("motion", fv["motion"], MOTIONS))
        take("min_gap_deg", lambda: check_real("min_gap_deg", fv["min_gap_deg"], lo=0.0, hi=180.0))
        take("rpm", lambda: check_positive("rpm", fv["rpm"]))
        take("damping_ratio", lambda: check_damping_ratio("damping_ratio", fv["damping_ratio"]))
        take("pulse_s", lambda: None if fv["excitation"] == IMPULSE else _pulse_s(fv["pulse_ms"]))
        take("speed_range", lambda: check_speed_range(fv["speed_range"]))
        if "min_gap_deg" in v and "motion" in v:
            take("n_inserts", lambda: check_n_inserts(fv["n_inserts"], v["min_gap_deg"]))
            if "n_inserts" in v:
                take("row", lambda: self._row(v["motion"], v["n_inserts"], v["min_gap_deg"]))
        if errors:
            self._show_errors(errors)
            raise ValueError("; ".join(errors.values()))
        v["angles_deg"], v["row_label"] = v.pop("row")
        v["n_inserts"] = int(v["angles_deg"].size)
        return v

    def _route(self, message):
        names = {a: k for k, x in self.fields.items() for a in (k,) + x.aliases}
        hit = error_argument(message, names)
        return names[hit] if hit else None

    def _show_errors(self, errors: dict):
        for key, msg in errors.items():
            (self.fields[key].show_error if key in self.fields else self._set_status)(msg)

    def _set_status(self, msg):
        self.status.value = f'<span style="color:#b00020">{html.escape(msg)}</span>'

    # ------------------------------------------------------------------ numbers and drawing
    def numbers(self, v: dict) -> dict:
        """Steady RMS energy of the row and of the even row (J) and the reduction (%), via bitlab.energy_rms.

        Parameters
        ----------
        v : dict
            The explorer's checked inputs (:meth:`inputs`): motion, angles_deg, n_inserts, rpm, damping_ratio,
            min_gap_deg and pulse_s.
        """
        kw = {} if v["pulse_s"] is None else {"pulse_s": v["pulse_s"]}
        args = (v["rpm"], v["damping_ratio"], self.ratio)
        e = energy_rms(self.string, v["motion"], v["angles_deg"], *args, min_gap_deg=v["min_gap_deg"] - 1e-7, **kw)
        e0 = energy_rms(self.string, v["motion"], even_row(v["n_inserts"]), *args, **kw)
        return {"energy_j": e, "even_energy_j": e0, "reduction_pct": reduction_pct(e, e0)}

    def speed_curve(self, v: dict):
        """(speeds, energy of the row, energy of the even row) over the speed range (each row's curve cached).

        Parameters
        ----------
        v : dict
            The explorer's checked inputs (:meth:`inputs`), with the speed range (rpm).
        """
        speeds = np.linspace(*v["speed_range"], self.n_speeds)
        return (speeds, self._curve(v, speeds, v["angles_deg"]), self._curve(v, speeds, even_row(v["n_inserts"])))

    def _curve(self, v, speeds, angles):
        key = (v["motion"], tuple(angles), v["damping_ratio"], v["pulse_s"], v["speed_range"], speeds.size)
        if key not in self._curves:
            args = (v["damping_ratio"], self.ratio)
            kw = {} if v["pulse_s"] is None else {"pulse_s": v["pulse_s"]}
            e = [energy_rms_batch(self.string, v["motion"], angles[None, :], r, *args, **kw)[0] for r in speeds]
            if len(self._curves) > 64:
                self._curves.clear()
            self._curves[key] = np.array(e)
        return self._curves[key]

    def _draw(self, v, nums):
        self._draw_polar(v)
        self._draw_speed(v, nums)
        self._draw_build(v)

    def _draw_polar(self, v):
        """The row and the even row on a polar axis, one minimum-gap wedge per insert."""
        a, n, gap = v["angles_deg"], v["n_inserts"], v["min_gap_deg"]
        rad = np.deg2rad(a)
        width = np.deg2rad(max(gap, 0.5))
        title = f"{v['row_label']}\nsmallest gap {cyclic_gaps_deg(a).min():.1f} deg (rule >= {gap:g})"

        def polar_frame(ax):
            bars = ax.bar(rad, 0.3, width=width, bottom=0.85, color="tab:red", alpha=0.18,
                          label=f"{gap:g} deg wedge per insert")
            polar_row(ax, even_row(n), "even", color="0.6", radius=0.7)
            polar_row(ax, a, "row", color="tab:red")
            ax.set_thetagrids(range(0, 360, 90))
            ax.set_title(title, fontsize=8, y=1.1)
            ax.legend(fontsize=6, loc="lower left", bbox_to_anchor=(-0.2, -0.2))
            return list(bars.patches) + ax.lines[-2:] + [ax.title]

        def polar_update(artists):
            for p, th in zip(artists[:n], rad):
                p.set_x(th - width / 2)
            artists[n].set_data(np.r_[rad, rad[:1]], np.ones(n + 1))
            artists[n + 1].set_data(rad, np.ones(n))
            artists[n + 2].set_text(title)

        self.panels["polar"].show((n, gap), polar_frame, polar_update, state=(tuple(a), title))

    def _draw_speed(self, v, nums):
        """Steady energy of the row and the even row over the speed range, resonances and the chosen speed."""
        n, motion, rpm = v["n_inserts"], v["motion"], v["rpm"]
        speeds, e_row, e_even = self.speed_curve(v)
        both = np.r_[e_row, e_even]
        decades = (np.floor(np.log10(both.min())), np.ceil(np.log10(both.max())))

        def speed_frame(ax):
            even, = ax.plot(speeds, e_even, color="0.55", lw=1, label="even row")
            line, = ax.plot(speeds, e_row, color="tab:red", lw=1.2, label="this row")
            fn = self.string.natural_frequencies(motion)
            top = ax.get_xaxis_transform()
            for h, ls in ((1, ":"), (2, (0, (1, 4)))):
                r = resonance_rpm(n, fn, self.ratio, harmonic=h)
                k = np.flatnonzero((r >= speeds[0]) & (r <= speeds[-1]))
                ax.vlines(r[k], 0.0, 1.0, transform=top, color="tab:blue", lw=0.8, linestyles=[ls])
                for j in k[:8] if h == 1 else ():          # label the first few modes only: text is slow
                    ax.text(r[j], 1.0, f" f{j + 1}", transform=top, fontsize=6, va="top")
            ax.set_xlim(speeds[0], speeds[-1])
            ax.set_ylim(10.0 ** decades[0], 10.0 ** decades[1])
            ax.legend(fontsize=6, loc="lower right")
            return [line, even, ax.axvline(rpm, color="k", lw=0.8), ax.plot([rpm], [nums["energy_j"]], "o", color="tab:red",
                                                                      ms=4)[0]]

        def speed_update(artists):
            artists[0].set_ydata(e_row)
            artists[1].set_ydata(e_even)
            artists[2].set_xdata([rpm, rpm])
            artists[3].set_data([rpm], [nums["energy_j"]])

        self.panels["speed"].show((motion, n, v["speed_range"], decades), speed_frame, speed_update)

    def _draw_build(self, v):
        """Per-revolution RMS energy from rest (plot_build_up) over about five decay times of the slowest mode."""
        a, n, motion, rpm = v["angles_deg"], v["n_inserts"], v["motion"], v["rpm"]
        model = energy_model(self.string, motion, v["damping_ratio"], **self._model_kw(v["pulse_s"]))
        period = cone_period_s(rpm, self.ratio)
        seconds = max(min(5.0 / float(model.sigma.min()), 300 * period), 5 * period)
        revs = max(2, int(seconds / period))                       # as plot_build_up counts them
        rows = {"even": even_row(n), "row": a}
        builds = {k: model.build_up(r, rpm, self.ratio, revolutions=revs) for k, r in rows.items()}
        limits = (self._sticky("t", revs * period), self._sticky("e", max(float(b.rms.max()) for b in builds.values())))
        note = "" if v["pulse_s"] is None or self._model_kw(v["pulse_s"]) else " (point impulse)"

        def build_frame(ax):
            ax.set_prop_cycle(color=["0.55", "tab:red"])
            plot_build_up(ax, PrecomputedBuildUps(builds, rows), rows, rpm, seconds=seconds, cone_to_bit_ratio=self.ratio)
            ax.set_xlim(0, limits[0])
            ax.set_ylim(0, limits[1])
            ax.set_title("build-up", fontsize=8, y=1.0)
            return ax.lines[-2:] + [ax.get_legend(), ax.title]

        def build_update(artists):
            for line, text, (k, b) in zip(artists[:2], artists[2].get_texts(), builds.items()):
                line.set_data(b.t_end, b.rms)
                text.set_text(f"{k}: {b.steady_rms:.3g} J")
            artists[3].set_text(f"build-up from rest at {rpm:g} rpm{note}")

        self.panels["build"].show(limits, build_frame, build_update)

    def _sticky(self, name, value):
        """An axis limit that stays while the data fill 30-100 % of it (fewer full redraws)."""
        cur = self._limits.get(name)
        if cur is None or value > cur or value < 0.3 * cur:
            cur = self._limits[name] = nice_ceil(1.05 * value)
        return cur

    @staticmethod
    def _model_kw(pulse_s):
        # the build-up from rest under the same excitation as the summary
        return {"pulse_s": pulse_s} if pulse_s is not None else {}

    def update(self, *_):
        """Recompute and redraw from the widgets' values; refused values are shown beside their widget.

        Parameters
        ----------
        *_
            Ignored: the change events of ipywidgets' ``observe``.
        """
        with self._lock:
            t0 = time.perf_counter()
            for x in self.fields.values():
                x.clear()
            self.status.value = ""
            try:
                v = self.inputs()
                nums = self.numbers(v)
                self._draw(v, nums)
            except (ValueError, TypeError) as exc:
                key = self._route(str(exc))
                if key and not self.fields[key].message:
                    self.fields[key].show_error(str(exc))
                elif not any(x.message for x in self.fields.values()):
                    self._set_status(str(exc))
                self.shown = {}
                self.summary.value = '<span class="bitlab-invalid">Fix the value marked in red.</span>'
                return
            except Exception as exc:  # never let an unexpected error escape into the kernel's event loop
                self.shown = {}
                self._set_status(f"{type(exc).__name__}: {exc}")
                return
            self.shown = dict(nums, inputs=v)
            f_exc = float(insert_passing_frequency_hz(v["n_inserts"], v["rpm"], self.ratio))
            fn = self.string.natural_frequencies(v["motion"])
            k = int(np.argmin(np.abs(fn - f_exc)))
            exc_text = IMPULSE if v["pulse_s"] is None else f"{PULSE} of {_pulse_ms_text(v['pulse_s'], v['rpm'])}"
            self.last_update_s = time.perf_counter() - t0
            e, e0, red = nums["energy_j"], nums["even_energy_j"], nums["reduction_pct"]
            self.summary.value = (
                f"<b>{html.escape(v['motion'])}, {v['n_inserts']} inserts, {v['rpm']:g} rpm, {exc_text}:</b> "
                f"steady RMS energy {number_span('energy', e, f'{e:.6g}')} J, even row "
                f"{number_span('even-energy', e0, f'{e0:.6g}')} J, reduction {number_span('reduction', red, f'{red:.2f}')} %"
                f"<br><small>even-row passing frequency {f_exc:.2f} Hz, nearest natural frequency f{k + 1} = "
                f"{fn[k]:.2f} Hz; redrawn in {self.last_update_s * 1e3:.0f} ms</small>")

    # ------------------------------------------------------------------ optimisation (see .search)
    def set_optimum(self, opt, params: dict) -> None:
        """Make ``opt`` the "bitlab optimum" row and show it.

        Parameters
        ----------
        opt, params : RowOptimum, dict
            The optimum (angles in degrees) and the parameters of the Optimise run that found it (kept with it).
        """
        self.optimum = (opt, params)
        if self.fields["row"].value == "bitlab optimum":
            self.update()
        else:
            self.fields["row"].value = "bitlab optimum"

    def optimise(self, wait: bool = False):
        """Press *Optimise* (see :class:`bitlab.explore.search.OptimisePanel`).

        Parameters
        ----------
        wait : bool, default False
            Block until the search ends (True) or return at once while it runs in the background.
        """
        return self.search.start(wait)

    def cancel(self) -> None:
        """Ask a running optimisation to stop (cooperative: it stops at its next evaluation)."""
        self.search.cancel()

    def save(self, folder=None):
        """Save the last optimisation as notebook 05's JSON record; returns the file.

        Parameters
        ----------
        folder : str or pathlib.Path, optional
            Where to write the record (default: the panel's folder field).
        """
        return self.search.save(folder)
