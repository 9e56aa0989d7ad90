"""The *Optimise* panel of the row explorer: :func:`bitlab.optimise_row` in a background thread.

The search runs with the explorer's current motion, inserts, speed, damping, gap and excitation. The
budget is a name ("quick", "auto", "normal", and "long" for the methods best and vnd) or a time (:data:`BUDGET_OPTIONS`: "30 s" is ``budget=30.0``, quick
searches restarted until the time is spent). A progress bar follows the evaluation count against a rough
expected count, or the elapsed time against a budget in seconds; it stays below 100 % until the search ends. *Cancel* is cooperative: ``optimise_row``'s ``callback`` raises
:class:`OptimisationCancelled` at the next objective evaluation. A finished result becomes the
explorer's "bitlab optimum" row and can be saved as notebook 05's run record
(:func:`bitlab.runs.records.write_optimisation_record`).
"""
from __future__ import annotations

import html
import threading
import time
from pathlib import Path

import ipywidgets as w

from .. import paths
from ..checks import check_choice, check_int
from ..patterns.restarts import check_budget
from ..patterns.search import METHODS, effective_budget, optimise_row
from ..runs.parameters import optimisation_parameters
from ..runs.records import OptimisationRecord, optimisation_record, write_optimisation_record
from ..runs.single_run import cross_speed_change

__all__ = ["BUDGET_OPTIONS", "EXPECTED_EVALUATIONS", "OptimisationCancelled", "OptimisePanel", "expected_evaluations",
           "progress_fraction"]

#: evaluation counts of a search, for the progress bar only: (fixed, per free angle) per budget name, so that
#: a row of N inserts expects fixed + per (N - 1). Measured with seed 0 (axial 20 @ 150 rpm, lateral 20 @ 90,
#: torsional 6 @ 60): best 2512-2891 / 7615-15456, ga 1820, de 781-822 / 7706-8111 per free angle, polish
#: 35-36 / 89-92 per free angle; "long" (best and vnd: the same search) from the stored long searches of the 24
#: chapter-6 cases, seeds 0-2 (``results/seed_agreement.csv``): at most 260,092 (6 inserts) and 225,611 (20
#: inserts); "auto-small" (``budget="auto"`` on rows of at most 8 inserts: the descent;
#: :func:`bitlab.patterns.search.effective_budget`)
#: about 96,000 on 8 inserts and at most 94,317 on the 12 six-insert cases (seeds 0-2,
#: ``results/seed_agreement_auto.csv``). The largest is kept; a method and budget not listed here (vnd, quick or
#: normal) has no expectation, and its bar shows the evaluations only.
EXPECTED_EVALUATIONS = {"best": {"quick": (2900, 0), "normal": (15500, 0), "long": (260100, 0),
                                 "auto-small": (96100, 0)},
                        "ga": {"quick": (1820, 0), "normal": (1820, 0)},
                        "de": {"quick": (0, 822), "normal": (0, 8111)},
                        "polish": {"quick": (0, 36), "normal": (0, 92)},
                        "vnd": {"long": (260100, 0), "auto-small": (96100, 0)}}


def expected_evaluations(method: str, budget: str, n_inserts: int) -> int:
    """The evaluations a search of ``method`` and ``budget`` usually takes on a row of ``n_inserts``.

    Parameters
    ----------
    method : str
        A key of :data:`EXPECTED_EVALUATIONS`.
    budget : str
        A budget name listed for ``method`` there ("quick", "normal" or "long").
    n_inserts : int
        Inserts of the row (the search has ``n_inserts - 1`` free angles).
    """
    fixed, per = EXPECTED_EVALUATIONS[method][effective_budget(method, budget, n_inserts)]
    return int(fixed + per * (n_inserts - 1))


#: The budget dropdown, (label, value): the named budgets ("auto" is optimise_row's default; "long" for methods
#: best and vnd), and seconds of an
#: anytime search (restarted ``budget="quick"`` searches until the time is spent; :func:`bitlab.optimise_row`'s
#: ``budget`` in s).
BUDGET_OPTIONS = (("quick", "quick"), ("auto", "auto"), ("normal", "normal"), ("long", "long"), ("10 s", 10.0),
                  ("30 s", 30.0),
                  ("2 min", 120.0))


def progress_fraction(evaluations: int, elapsed_s: float, budget, expected: int | None) -> float:
    """What the progress bar shows while a search runs, in [0, 0.99] (1 only when it has ended).

    Parameters
    ----------
    evaluations : int
        Objective evaluations so far.
    elapsed_s : float
        Time since the search started, s.
    budget : str or float
        The search's budget: a name, or seconds (then the fraction is ``elapsed_s / budget``).
    expected : int or None
        The usual evaluation count of a named budget (:func:`expected_evaluations`); None: not known (0).
    """
    if not isinstance(budget, str):
        return min(0.99, max(0.0, elapsed_s / budget))
    return min(0.99, evaluations / expected) if expected else 0.0



class OptimisationCancelled(Exception):
    """Raised from the optimisation callback when *Cancel* was pressed."""


def _red(text: str) -> str:
    return f'<span style="color:#b00020">{html.escape(text)}</span>'


def _shown_folder(results_dir) -> str:
    """The Save folder as the field shows it: relative to the repository when inside it (no machine paths
    in a stored notebook); a relative folder is taken from the repository root."""
    folder = Path(results_dir) if results_dir else paths.output_dir() / "results" / "explorer"
    return str(folder.relative_to(paths.ROOT)) if folder.is_absolute() and folder.is_relative_to(paths.ROOT) \
        else str(folder)


class OptimisePanel:
    """Method, budget, seed, *Optimise*, *Cancel*, progress bar, result folder and *Save* (``.widget``).

    ``explorer`` is a :class:`bitlab.explore.RowExplorer`; its ``inputs()`` give the problem and its
    ``set_optimum(opt, params)`` receives the result.

    Parameters
    ----------
    explorer : bitlab.explore.RowExplorer
        The explorer: its ``inputs()`` give the problem, its ``set_optimum(opt, params)`` receives the result.
    results_dir : str or pathlib.Path, optional
        The initial result folder.
    """

    def __init__(self, explorer, results_dir=None):
        self.explorer = explorer
        self.method = w.Dropdown(options=METHODS, value="best", description="method", layout=w.Layout(width="180px"))
        self.budget = w.Dropdown(options=BUDGET_OPTIONS, value="quick", description="budget",
                                 layout=w.Layout(width="180px"))
        self.seed = w.IntText(value=0, description="seed", layout=w.Layout(width="140px"))
        self.optimise_button = w.Button(description="Optimise", button_style="primary", icon="play")
        self.cancel_button = w.Button(description="Cancel", icon="stop", disabled=True)
        self.progress = w.FloatProgress(value=0.0, min=0.0, max=1.0, layout=w.Layout(width="200px"))
        self.status = w.HTML()
        self.status.add_class("bitlab-optimise-status")
        self.folder = w.Text(value=_shown_folder(results_dir), description="folder",
                             layout=w.Layout(width="420px"))
        self.save_button = w.Button(description="Save result", icon="save", disabled=True)
        self.saved = w.HTML()
        self.optimise_button.on_click(lambda _: self.start())
        self.cancel_button.on_click(lambda _: self.cancel())
        self.save_button.on_click(lambda _: self._save_clicked())
        self.result = None           # (RowOptimum, parameters) of the last finished search
        self._thread = None
        self._cancel = threading.Event()
        self.widget = w.VBox([w.HBox([self.method, self.budget, self.seed, self.optimise_button, self.cancel_button,
                                      self.progress, self.status]),
                              w.HBox([self.folder, self.save_button, self.saved])])

    @property
    def running(self) -> bool:
        """Whether an optimisation is running in the background."""
        return self._thread is not None and self._thread.is_alive()

    def start(self, wait: bool = False):
        """Start the search (nothing if one is running); returns the thread, or None if an input is refused.

        Parameters
        ----------
        wait : bool, default False
            Block until the search ends (True) or return at once while it runs in the background.
        """
        if self.running:
            return self._thread
        try:
            v = self.explorer.inputs()
            method = check_choice("method", self.method.value, METHODS)
            seed = check_int("seed", self.seed.value, lo=0)
            budget = check_budget(self.budget.value, method)
            kw = {} if v["pulse_s"] is None else {"pulse_s": v["pulse_s"]}
        except (ValueError, TypeError) as exc:
            self.status.value = _red(str(exc))
            return None
        self._cancel.clear()
        self.progress.value, self.progress.bar_style = 0.0, ""
        self.status.value = "running ..."
        self.optimise_button.disabled, self.cancel_button.disabled = True, False
        callback = self._callback(method, budget, v["n_inserts"])
        params = {"motion": v["motion"], "n_inserts": v["n_inserts"], "rpm": [v["rpm"]], "method": method, "seed": seed,
                  "min_gap_deg": v["min_gap_deg"], "cone_to_bit_ratio": self.explorer.ratio,
                  "damping_ratio": v["damping_ratio"], "budget": budget, **kw}

        self._thread = threading.Thread(target=self._run, args=(v, params, callback), name="bitlab-optimise",
                                        daemon=True)
        self._thread.start()
        if wait:
            self._thread.join()
        return self._thread

    def _callback(self, method: str, budget, n_inserts: int):
        """The search's callback: raises at *Cancel*, moves the progress bar at most 10 times a second."""
        known = isinstance(budget, str) and effective_budget(method, budget, n_inserts) in EXPECTED_EVALUATIONS.get(
            method, {})
        expected = expected_evaluations(method, budget, n_inserts) if known else None
        t0, last = time.perf_counter(), [0.0]

        def callback(evaluations, best):
            if self._cancel.is_set():
                raise OptimisationCancelled(f"cancelled after {evaluations} evaluations")
            now = time.perf_counter()
            if now - last[0] > 0.1:
                last[0] = now
                self.progress.value = progress_fraction(evaluations, now - t0, budget, expected)
                if not isinstance(budget, str):
                    more = f", {now - t0:.0f} of {budget:g} s"
                else:
                    more = "" if not expected or evaluations <= expected else \
                        f", more than the usual {expected}; still searching"
                self.status.value = f"running: {evaluations} evaluations{more} ..."
        return callback

    def _run(self, v, params, callback):
        """The search itself (in the worker thread): result, cancellation or error go to the panel, never raise."""
        t0 = time.perf_counter()
        kw = {"pulse_s": params["pulse_s"]} if "pulse_s" in params else {}
        try:
            opt = optimise_row(self.explorer.string, v["motion"], v["n_inserts"], v["rpm"], method=params["method"],
                               seed=params["seed"], min_gap_deg=v["min_gap_deg"], damping_ratio=v["damping_ratio"],
                               cone_to_bit_ratio=self.explorer.ratio, budget=params["budget"], callback=callback, **kw)
        except OptimisationCancelled as exc:
            self.progress.bar_style = "warning"
            self.status.value = html.escape(str(exc))
        except Exception as exc:  # shown, never raised into the kernel
            self.progress.bar_style = "danger"
            self.status.value = _red(f"{type(exc).__name__}: {exc}")
        else:
            self.result = (opt, params)
            self.progress.value, self.progress.bar_style = 1.0, "success"
            self.status.value = (f"reduction {opt.reduction_pct:.2f} % in {opt.evaluations} evaluations, "
                                 f"{time.perf_counter() - t0:.1f} s")
            self.save_button.disabled = False
            try:
                self.explorer.set_optimum(opt, params)
            except Exception as exc:  # pragma: no cover - the explorer shows its own errors
                self.status.value += " " + _red(f"{type(exc).__name__}: {exc}")
        finally:
            self.optimise_button.disabled, self.cancel_button.disabled = False, True

    def cancel(self) -> None:
        """Ask the running search to stop at its next objective evaluation."""
        self._cancel.set()

    def wait(self, timeout: float | None = None) -> None:
        """Block until the running search (if any) ends.

        Parameters
        ----------
        timeout : float, optional
            Longest wait, s (default: as long as the search runs).
        """
        if self._thread is not None:
            self._thread.join(timeout)

    def _run_record(self):
        """(parameters, optimum, cross-speed changes) of the last search; ValueError before one has finished."""
        if self.result is None:
            raise ValueError("result = None: no optimisation has finished; press Optimise first")
        opt, params = self.result
        p = optimisation_parameters(**params)
        return p, opt, cross_speed_change(self.explorer.string, p, opt)

    def record(self) -> OptimisationRecord:
        """The last search as notebook 05's run record (:func:`bitlab.runs.records.optimisation_record`)."""
        return optimisation_record(*self._run_record())

    def save(self, folder=None) -> Path:
        """Write :meth:`record` into ``folder`` (default: the folder field); returns the file.

        Parameters
        ----------
        folder : str or pathlib.Path, optional
            Where to write the record (default: the panel's folder field); an empty one is refused.
        """
        folder = self.folder.value if folder is None else folder
        if not str(folder).strip():         # Path("") is ".", which would put the file at the repository root
            raise ValueError("folder = '' is empty; allowed: a folder path for the result file")
        folder = Path(folder)
        return write_optimisation_record(folder if folder.is_absolute() else paths.ROOT / folder, *self._run_record())

    def _save_clicked(self):
        try:
            path = self.save()
        except (ValueError, OSError) as exc:
            self.saved.value = _red(str(exc))
        else:
            self.saved.value = f"saved {html.escape(str(path))}"
