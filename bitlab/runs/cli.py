"""The ``bitlab`` command line.

* ``bitlab reproduce`` executes every numbered notebook in order with papermill, in place,
  regenerating ``figures/`` and ``results/``; a notebook is replaced only once it ran to its end, so a
  Ctrl-C (exit status 130, one line) or a failing cell leaves it as it was;
* ``bitlab sweep NOTEBOOK --grid rpm=60,75,90 n_inserts=6,20`` runs a parameter grid through
  papermill (see :mod:`bitlab.runs.sweep`);
* ``bitlab optimise --motion lateral --inserts 20 --rpm 150`` optimises one insert row.

Bad arguments exit with status 2 and a message naming the argument; an option that does not exist is named
before anything else is checked, with the nearest real option (``unrecognised option --speed; did you mean
--rpm?``). ``bitlab --version`` prints the version.
"""
from __future__ import annotations

import argparse
import difflib
import json
import re
import sys
import time
import warnings

from .. import paths
from ..defaults import DEFAULT_CONE_TO_BIT_RATIO, DEFAULT_DAMPING_RATIO, DEFAULT_MIN_GAP_DEG, MOTIONS
from ..provenance import pin_blas_threads
from ..thesis.converged import CONVERGED_ELEMENTS
from ..vibration.damping import DAMPING_RATIO_RANGE
from ..version import __version__

__all__ = ["BitlabParser", "FLAG_HINTS", "build_parser", "main", "numbered_notebooks", "OPTIMISE_FLAGS", "in_flags", "refined_thesis_drillstring",
           "excitation_lines", "mesh_warning"]


def numbered_notebooks():
    """The notebooks ``notebooks/NN-*.ipynb`` (and ``NNa-*``) in the order ``bitlab reproduce`` runs them.

    Chapter order, except that the front door ``00-summary`` runs last: it summarises the chapters'
    results (``results/chapter6_reductions.csv``, the runtimes) and must see the fresh ones.
    """
    books = sorted(p for p in paths.NOTEBOOKS.glob("[0-9][0-9]*-*.ipynb") if p.name[:2].isdigit())
    return [b for b in books if not b.name.startswith("00")] + [b for b in books if b.name.startswith("00")]


def cmd_reproduce(args, parser) -> int:
    import os

    import papermill

    from .. import provenance
    from . import execution

    pin_blas_threads()
    os.environ.setdefault(paths.OUTPUT_ENV, str(paths.ROOT))   # only reproduce refreshes figures/ and results/
    # the revision is taken before any file is written, so every notebook records the clean checkout
    os.environ[provenance.REVISION_VARIABLE] = provenance.git_revision()
    books = numbered_notebooks()
    if args.only:
        books = [b for b in books if any(b.name.startswith(o) for o in args.only)]
        if not books:
            parser.error(f"--only {' '.join(args.only)} matches no notebook in {paths.NOTEBOOKS}")
    total = time.perf_counter()
    runtimes = {}
    for i, nb in enumerate(books, 1):
        start = time.perf_counter()
        print(f"[{i}/{len(books)}] {nb.name} ...", flush=True)
        try:
            execution.execute_notebook(nb, nb, cwd=paths.NOTEBOOKS, kernel_name=args.kernel)
        except KeyboardInterrupt:
            print(f"bitlab reproduce: interrupted during {nb.name}; it is left as it was "
                  f"({i - 1} of {len(books)} notebooks reproduced)", file=sys.stderr)
            return 130
        except papermill.PapermillExecutionError as exc:
            print(f"bitlab reproduce: {nb.name} failed in cell {exc.exec_count}: {exc.ename}: {exc.evalue}",
                  file=sys.stderr)
            return 1
        runtimes[nb.stem] = time.perf_counter() - start
        print(f"[{i}/{len(books)}] {nb.name} done in {runtimes[nb.stem]:.1f} s", flush=True)
    if args.record_runtimes:   # off by default: timings vary with the machine's load, results do not
        execution.update_runtimes(runtimes)
    if not args.only:          # the figure list is made from every notebook's caption cells
        from .book import write_figures_readme
        write_figures_readme()
    print(f"reproduced {len(books)} notebooks in {time.perf_counter() - total:.1f} s; "
          f"figures in {paths.output_dir() / 'figures'}, tables in {paths.output_dir() / 'results'}")
    return 0


def cmd_sweep(args, parser) -> int:
    from .engine import RedoFailedWarning
    from .sweep import parse_grid, resolve_notebook, sweep_notebook
    from .warm_kernels import overhead_line

    try:
        nb = resolve_notebook(args.notebook)
        grid = parse_grid(args.grid, "--grid")
        fixed = {k: v[0] if len(v) == 1 else v for k, v in parse_grid(args.param, "--param").items()}
    except ValueError as err:
        parser.error(str(err))
    if args.workers < 1:
        parser.error(f"--workers {args.workers}: allowed >= 1")
    try:
        with warnings.catch_warnings():           # a failed redo is printed below, with the kept runs
            warnings.simplefilter("ignore", RedoFailedWarning)
            summary = sweep_notebook(nb, grid, fixed, workers=args.workers, out=args.out, scheduler=args.scheduler,
                                     progress=not args.no_progress, rerun=args.rerun, warm=not args.cold_kernels)
    except ValueError as err:
        parser.error(str(err))
    print(f"sweep of {nb.name}: {summary.ok} ran, {summary.skipped} already done, {summary.failed} failed"
          + (" (interrupted: finished runs kept; rerun to continue)" if summary.interrupted else ""))
    print(f"table: {summary.out_dir / 'sweep.csv'}")
    line = overhead_line(summary.timings)
    if line:
        print(line)
    for run, why in summary.redone:
        print(f"  {run}: {why}", file=sys.stderr)
    for warning in summary.warnings:
        print(f"  warning: {warning}", file=sys.stderr)
    for row in summary.table.to_dict("records"):
        if row.get("action") == "kept":
            print(f"  kept: {row.get('run')}: {row.get('note')}", file=sys.stderr)
        if row.get("status") == "failed":
            print(f"  failed: {row.get('run')}: {row.get('error')}", file=sys.stderr)
    return 130 if summary.interrupted else (1 if summary.failed else 0)


#: ``bitlab optimise`` flags by the library keyword they set, for messages in the user's words.
OPTIMISE_FLAGS = {"motion": "--motion", "n_inserts": "--inserts", "rpm": "--rpm",
                  "method": "--method", "seed": "--seed", "min_gap_deg": "--min-gap", "damping_ratio": "--damping",
                  "cone_to_bit_ratio": "--cone-ratio", "budget": "--budget", "pulse_s": "--pulse-s", "part": "--part",
                  "pulse_shape": "--pulse-shape", "workers": "--workers"}


def in_flags(message: str) -> str:
    """``"n_inserts = 50 ..."`` -> ``"--inserts = 50 ..."``: library keywords followed by an operator.

    Parameters
    ----------
    message : str
        An error message of bitlab that names library keywords.
    """
    return re.sub(r"\b(" + "|".join(OPTIMISE_FLAGS) + r")\b(?= [=*<>])", lambda m: OPTIMISE_FLAGS[m.group(1)], message)


def refined_thesis_drillstring(elements=None):
    """The thesis drillstring (:func:`bitlab.thesis_drillstring`) with ``elements`` elements, for ``--elements``.

    Parameters
    ----------
    elements : int or None
        Finite elements: a multiple of 16, at most 1024 (2.4 m / 64 = 3.75 cm elements); None means 16.

    Returns
    -------
    Drillstring
        The thesis's model, re-meshed.
    """
    from ..checks import check_int
    from ..fe.models import thesis_drillstring
    if elements is None:
        return thesis_drillstring()
    n = check_int("--elements", elements, lo=16, hi=1024)
    try:
        return thesis_drillstring(n)
    except ValueError as err:
        raise ValueError(str(err).replace("n_elements", "--elements")) from None


def _number_or_text(text: str):
    """A number, else the text itself: ``--budget`` (seconds of an anytime search, or a budget's name) and
    ``--pulse-s`` (s, or ``arc``); a name the library does not know is refused by name later."""
    try:
        return float(text)
    except ValueError:
        return text


def excitation_lines(params: dict) -> list:
    """What ``bitlab optimise`` says about the energy counted and the pulses of a run.

    Parameters
    ----------
    params : dict
        The run's checked parameters (:func:`bitlab.runs.parameters.optimisation_parameters`): ``part``,
        ``pulse_s`` (s or ``"arc"``), ``pulse_shape``, ``rpm`` (rev/min) and ``cone_to_bit_ratio``.

    Returns
    -------
    list of str
        One line for the energy, one for the pulses (durations in ms).
    """
    from .parameters import run_pulse_s

    part = ("vibration energy about the static deflection under the mean force (J)" if params["part"] == "vibration"
            else "total energy, KE + PE including the static deflection (J, the thesis's objective)")
    shape = params["pulse_shape"]
    if params["pulse_s"] == "arc":
        each = ", ".join(f"{run_pulse_s(params, r) * 1e3:.1f} ms at {r:g} rpm" for r in params["rpm"])
        pulse = f"{shape} contact pulses over the contact arc: {each}"
    elif params["pulse_s"] > 0:
        pulse = f"{shape} contact pulses of {params['pulse_s'] * 1e3:g} ms"
    else:
        pulse = "point impulses (the thesis's)" + (f"; --pulse-shape {shape} has no effect" if shape != "half-sine"
                                                   else "")
    return [f"energy: {part}", f"pulses: {pulse}"]


def _check_optimise_args(args, rpm, kwargs) -> tuple:
    """Every ``bitlab optimise`` argument checked before the (long) optimisation: (params, speeds, string)."""
    from ..checks import check_real
    from ..vibration.excitation import cone_period_s
    from ..vibration.pulse_shape import check_pulse_s
    from .parameters import optimisation_parameters, run_pulse_s

    params = optimisation_parameters(motion=args.motion, n_inserts=args.inserts, rpm=rpm, **kwargs)
    for v in args.cross or []:
        check_real("--cross", v, lo=0.0, lo_open=True)
    speeds = sorted(set(args.cross or [60.0, 90.0, 150.0]) | set(params["rpm"]))
    for v in speeds:                       # the cross-speed table evaluates the pulses at these speeds too
        try:
            check_pulse_s(run_pulse_s(params, v), cone_period_s(v, params["cone_to_bit_ratio"]))
        except ValueError as err:
            raise ValueError(f"at the cross speed {v:g} rpm (--cross): {err}") from None
    return params, speeds, refined_thesis_drillstring(args.elements)


def mesh_warning(params: dict, n_elements: int):
    """What ``bitlab optimise`` warns of before a refined mesh under point impulses, or None.

    A point impulse excites every mode a mesh has, so the point-impulse model has no mesh limit: its energy
    and the reduction against the even row keep changing as the elements are refined (notebook 11's mesh
    study) while the run grows slower. Only contact pulses converge.

    Parameters
    ----------
    params : dict
        The run's checked parameters (``pulse_s``: s or ``"arc"``).
    n_elements : int
        Finite elements of the thesis string.
    """
    if params["pulse_s"] != 0.0 or n_elements <= 16:
        return None
    return (f"bitlab optimise: warning: --elements {n_elements} with point impulses (--pulse-s 0): the point-impulse "
            "model has no mesh limit - a point impulse excites every mode the mesh has, so its reduction changes as "
            "the mesh is refined (notebook 11's mesh study) and is that mesh's, not the drillstring's; for a converged "
            f"model give a contact pulse (--pulse-s arc) and {CONVERGED_ELEMENTS} or more elements")


def cmd_optimise(args, parser) -> int:
    from ..patterns.search import optimise_row

    rpm = args.rpm[0] if len(args.rpm) == 1 else list(args.rpm)
    kwargs = dict(method=args.method, seed=args.seed, min_gap_deg=args.min_gap, damping_ratio=args.damping,
                  cone_to_bit_ratio=args.cone_ratio, budget=args.budget, pulse_s=args.pulse_s, part=args.part,
                  pulse_shape=args.pulse_shape)
    try:                                   # every argument checked before the (long) optimisation
        params, speeds, string = _check_optimise_args(args, rpm, kwargs)
    except ValueError as err:
        parser.error(in_flags(str(err)))
    warning = mesh_warning(params, string.n_elements)
    if warning:
        print(warning, file=sys.stderr, flush=True)
    try:
        res = optimise_row(string, args.motion, args.inserts, rpm, progress=not args.json, workers=args.workers,
                           **kwargs)
    except ValueError as err:
        parser.error(in_flags(str(err)))
    cross = res.cross_speed(string, speeds)
    if args.json:
        print(json.dumps(res.to_dict() | {"elements": string.n_elements,
                                          "cross_speed_change_pct": {f"{k:g}": v for k, v in cross.items()}}, indent=1))
        return 0
    print(f"{res.motion}, {res.n_inserts} inserts, {', '.join(f'{r:g}' for r in res.rpms)} rpm "
          f"(method {res.method}, seed {res.seed}, {res.evaluations} evaluations, {string.n_elements} elements)")
    for line in excitation_lines(params):
        print(line)
    print(f"reduction against the even row: {res.reduction_pct:.2f} %  ({res.even_energy_j:.5g} J -> {res.energy_j:.5g} J)")
    print("angles (deg): " + " ".join(f"{a:.2f}" for a in res.angles_deg))
    for line in res.search_lines():
        print(line)
    print("change in RMS energy against the even row at other speeds:")
    for k, v in cross.items():
        print(f"  {k:7.1f} rpm  {v:+8.1f} %")
    return 0


#: Words a user may type for an option, and the option they mean (checked before the spelling's nearest match).
FLAG_HINTS = {"mode": "--motion", "speed": "--rpm", "speeds": "--rpm", "rpms": "--rpm", "n-inserts": "--inserts",
              "n": "--inserts", "gap": "--min-gap", "pulse": "--pulse-s", "duration": "--pulse-s", "zeta": "--damping",
              "ratio": "--cone-ratio", "shape": "--pulse-shape", "energy": "--part"}


class BitlabParser(argparse.ArgumentParser):
    """An argument parser that names an unknown option first, with the option the user probably meant.

    Plain argparse reports a missing required option before an unknown one, so ``--speed 90`` reads as "the
    following arguments are required: --rpm"; this parser checks the spelling of every ``--flag`` of a
    subcommand before parsing it.

    Parameters
    ----------
    prog, usage, description, epilog, parents, formatter_class, prefix_chars, fromfile_prefix_chars
        As for :class:`argparse.ArgumentParser`.
    argument_default, conflict_handler, add_help, allow_abbrev, exit_on_error
        As for :class:`argparse.ArgumentParser`.
    """

    def parse_known_args(self, args=None, namespace=None):
        """:meth:`argparse.ArgumentParser.parse_known_args`, after the spelling of every ``--flag`` is checked.

        Parameters
        ----------
        args : list of str, optional
            The arguments (default ``sys.argv[1:]``).
        namespace : argparse.Namespace, optional
            Where to put the values.
        """
        args = list(sys.argv[1:] if args is None else args)
        if self._subparsers is None:                  # a leaf: its own flags are all it accepts
            self._check_flags(args)
        return super().parse_known_args(args, namespace)

    def _check_flags(self, args) -> None:
        known = [o for o in self._option_string_actions if o.startswith("--")]
        for token in args:
            if token == "--":
                break
            if not token.startswith("--"):
                continue
            flag = token.split("=", 1)[0]
            if flag in known or sum(k.startswith(flag) for k in known) == 1:     # argparse takes unique prefixes
                continue
            hint = FLAG_HINTS.get(flag[2:].lower())
            hint = hint if hint in known else next(iter(difflib.get_close_matches(flag, known, n=1, cutoff=0.7)), None)
            self.error(f"unrecognised option {flag}" + (f"; did you mean {hint}?" if hint else
                                                        f"; the options are {', '.join(sorted(known))}"))


def build_parser() -> argparse.ArgumentParser:
    """The ``bitlab`` command line: its subcommands and flags."""
    parser = BitlabParser(prog="bitlab", description="bitlab: the rotary-cone drill bit thesis as software")
    parser.add_argument("--version", action="version", version=f"bitlab {__version__}",
                        help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", title="commands")

    rep = sub.add_parser("reproduce", help="execute every numbered notebook in order (papermill, in place)")
    rep.add_argument("--only", nargs="+", metavar="NN", help="only notebooks whose name starts with these prefixes")
    rep.add_argument("--kernel", default="python3", help="Jupyter kernel name (default: python3)")
    rep.add_argument("--record-runtimes", action="store_true",
                     help="write the measured runtimes to notebooks/runtimes.json (the summary's reading order)")
    rep.set_defaults(func=cmd_reproduce, parser=rep)

    sw = sub.add_parser("sweep", help="run a notebook over a parameter grid with papermill",
                        description="Run NOTEBOOK (a path, a file name or a number such as 05) for every combination "
                                    "of --grid; each run goes to OUT/<notebook>/<param-slug>/.")
    sw.add_argument("notebook", metavar="NOTEBOOK",
                    help="the notebook to run: a path, a file name or its number (05a, the one-optimisation notebook)")
    sw.add_argument("--grid", nargs="+", default=[], metavar="NAME=V1,V2", help="parameter values to combine")
    sw.add_argument("--param", "-p", nargs="+", default=[], metavar="NAME=VALUE", help="fixed parameters")
    sw.add_argument("--workers", type=int, default=1, help="parallel runs, each in its own kernel (default 1)")
    sw.add_argument("--out", default=None,
                    help="output folder (default $BITLAB_OUTPUT_DIR/results/sweeps, else build/outputs/results/sweeps)")
    sw.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run on dask.distributed: 'local' for a LocalCluster or a scheduler address (needs bitlab[dask])")
    sw.add_argument("--rerun", default="failed", choices=["never", "failed", "stale", "all"],
                    help="which finished runs to do again: never; failed (default); stale = also runs made by "
                         "another bitlab version or git revision; all")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")
    sw.add_argument("--cold-kernels", action="store_true",
                    help="start every run's kernel when the run starts (default: started, with the notebook's "
                         "imports, during the run before; every run still gets a fresh kernel)")
    sw.set_defaults(func=cmd_sweep, parser=sw)

    _add_optimise(sub)
    return parser


def _add_optimise(sub) -> None:
    """The ``optimise`` subcommand and its flags."""
    op = sub.add_parser("optimise", help="optimise one insert row of the thesis drillstring")
    op.add_argument("--motion", required=True, choices=list(MOTIONS),
                    help="the motion optimised: lateral, axial or torsional")
    op.add_argument("--inserts", required=True, type=int, help="number of inserts in the row (an integer >= 2)")
    op.add_argument("--rpm", required=True, type=float, nargs="+", metavar="RPM",
                    help="bit speed(s), rev/min; several = minimise the mean energy over those speeds")
    op.add_argument("--method", default="best", choices=["best", "de", "ga", "polish", "vnd"],
                    help="the search: best (default: GA, differential evolution, then SLSQP polish), de "
                         "(differential evolution), ga (the thesis's genetic algorithm), polish (SLSQP from several "
                         "starts), vnd (variable-neighbourhood descent)")
    op.add_argument("--seed", type=int, default=0,
                    help="seed of the search's random generators (an integer >= 0, default 0); the same seed gives "
                         "the same row")
    op.add_argument("--min-gap", type=float, default=DEFAULT_MIN_GAP_DEG, metavar="DEG",
                    help=f"minimum gap between neighbouring inserts, degrees (default {DEFAULT_MIN_GAP_DEG:g})")
    op.add_argument("--damping", type=float, default=DEFAULT_DAMPING_RATIO, metavar="RATIO",
                    help=f"modal damping ratio, a fraction of critical in [{DAMPING_RATIO_RANGE[0]:g}, "
                         f"{DAMPING_RATIO_RANGE[1]:g}], where the steady energy is accurate (default "
                         f"{DEFAULT_DAMPING_RATIO:g}, i.e. 1 %%)")
    op.add_argument("--cone-ratio", type=float, default=DEFAULT_CONE_TO_BIT_RATIO, metavar="RATIO",
                    help=f"cone revolutions per bit revolution (default {DEFAULT_CONE_TO_BIT_RATIO:g})")
    op.add_argument("--elements", type=int, default=None,
                    help="finite elements of the thesis string (a multiple of its 16, up to 1024; default 16); "
                         "a converged model needs a contact pulse (--pulse-s) and 256 or more")
    op.add_argument("--budget", default="auto", type=_number_or_text, metavar="NAME|SECONDS",
                    help="search effort: auto (default: normal, but on rows of at most 8 inserts the screened "
                         "descent with symmetric starts, a few seconds on the thesis model), normal, quick (a few "
                         "seconds, for trying things out), long "
                         "(the screened descent with symmetric starts; --method best or vnd), or a time in seconds, e.g. 20: quick searches restarted with "
                         "fixed seeds until the time is spent, the best kept (at least one; the same seed gives "
                         "the same row except for how many restarts fit in the time)")
    op.add_argument("--workers", type=int, default=1,
                    help="processes for the search's independent restarts (the polish starts; the descents and "
                         "kicks of vnd, long and auto on at most 8 inserts; the quick searches of a budget in "
                         "seconds), an integer in [1, 64] "
                         "(default 1); the row is the same as with 1")
    op.add_argument("--pulse-s", type=_number_or_text, default=0.0, dest="pulse_s", metavar="SECONDS|arc",
                    help="contact duration of each insert's pulse (s, >= 0, at most one cone revolution at every "
                         "speed); 0 = the thesis's point impulse (default); arc = the contact arc's duration at "
                         "each speed (about 11 ms at 150 rpm)")
    op.add_argument("--pulse-shape", default="half-sine", choices=["half-sine", "loading"], dest="pulse_shape",
                    help="shape of each contact pulse of --pulse-s: half-sine (default, symmetric) or loading "
                         "(slow loading to bottom dead centre, quick unloading); no effect on point impulses")
    op.add_argument("--part", default="total", choices=["total", "vibration"],
                    help="energy minimised (J): total = KE + PE including the static deflection (default, the "
                         "thesis's); vibration = the motion about the static deflection under the mean force")
    op.add_argument("--cross", type=float, nargs="+", metavar="RPM",
                    help="bit speeds of the cross-speed table, rev/min (default 60 90 150)")
    op.add_argument("--json", action="store_true", help="print the result as JSON instead of text")
    op.set_defaults(func=cmd_optimise, parser=op)


def main(argv=None) -> int:
    """Run the ``bitlab`` command with ``argv`` (default ``sys.argv[1:]``); returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The command-line arguments (default ``sys.argv[1:]``).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args, args.parser)
    except KeyboardInterrupt:               # one line, no traceback; what was finished is kept
        print(f"bitlab {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
