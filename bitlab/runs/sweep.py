"""Parameter sweeps: notebooks through papermill, or pure-Python tasks, on worker processes or dask.

Notebook sweeps (:func:`sweep_notebook`, ``bitlab sweep``) run the Cartesian product of a parameter
grid, each run in ``OUT/<notebook>/<param-slug>/`` with the executed notebook, the notebook's own
result files (the run's folder is passed as its ``result_dir`` parameter) and ``provenance.json``
(see :mod:`bitlab.runs.store`). Pure-Python sweeps (:func:`sweep`) map a task (``"optimise"``,
``"energy"`` or a picklable callable) over a grid, in memory or stored the same way under ``out``.

Faults cost only what they hit:

* every run is isolated in a worker process (:mod:`bitlab.runs.executors`); a worker that dies
  costs its own run only, recorded failed with the reason, and is replaced; workers die with the
  sweep;
* the sweep folder is locked: a second sweep into it refuses, naming the folder and the PID;
* a finished run is reused only if its record and every result file verify (SHA-256) and the
  rerun policy (``rerun``: never, failed, stale, all) allows it; a redone run says why;
* the table (``sweep.csv``, ``sweep.parquet`` with pyarrow) lists this grid's runs only and is
  written atomically after the last run ended. A first SIGINT lets the runs in flight finish, a
  second one stops them; the table is written after either.

Every notebook run gets a fresh kernel, started (with the notebook's imports done in it) while the
worker's run before executes (:mod:`bitlab.runs.warm_kernels`; forked from a process that did those imports
once where the system can fork, :mod:`bitlab.runs.fork_kernels`; ``warm=False`` starts each cold); each
run's ``timing`` (wall time, time in the cells, the rest) is in its record, the table (``overhead_s``,
``kernel``) and :attr:`SweepSummary.timings`, and no kernel or connection file outlives the sweep.

Parameters are validated before any folder or kernel is made.
"""
from __future__ import annotations

import datetime as _dt
import itertools
import json
import os
import pickle
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .. import paths, provenance
from ..checks import BadTypeError, check_choice, check_int, type_phrase
from . import store, warm_kernels
from .engine import SweepSummary, run_grid, warn_redo_failed
from .execution import kernel_dir, kernel_manager, remove_stale_kernel_dirs, run_papermill
from .parameters import closest_name, optimisation_parameters, slug

__all__ = ["PROVENANCE_FILE", "TASKS", "TASK_CHECKS", "check_grid", "check_task_runs", "parse_grid", "grid_product", "resolve_notebook", "notebook_parameters",
           "validate_runs", "RunSpec", "run_notebook", "sweep_notebook", "sweep"]

PROVENANCE_FILE = store.PROVENANCE_FILE


# ---------------------------------------------------------------------- grids
def _typed(text: str):
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    for kind in (int, float):
        try:
            return kind(t)
        except ValueError:
            pass
    return t


def parse_grid(items, argument: str = "--grid") -> dict:
    """``["rpm=60,75,90", "motion=lateral,axial"]`` -> ``{"rpm": [60, 75, 90], "motion": ["lateral", "axial"]}``.

    Parameters
    ----------
    items : list of str, optional
        ``NAME=V1,V2,...`` items; values are typed (int, float, bool, str).
    argument : str, default "--grid"
        Name of the command-line argument, used in the messages.
    """
    grid = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"{argument} item {item!r} is not NAME=V1,V2,... (write NAME=VALUE, e.g. rpm=90)")
        name, values = item.split("=", 1)
        name = name.strip()
        if not name.isidentifier():
            raise ValueError(f"{argument} item {item!r}: {name!r} is not a parameter name")
        vals = [_typed(v) for v in values.split(",") if v.strip() != ""]
        if not vals:
            raise ValueError(f"{argument} item {item!r} has no values")
        if name in grid:
            raise ValueError(f"{argument} names {name!r} twice")
        grid[name] = vals
    return grid


def grid_product(grid: dict) -> list:
    """Every combination of the grid's values, in a fixed order (first key slowest).

    Parameters
    ----------
    grid : dict
        Parameter name -> list of values.
    """
    keys = list(grid)
    return [dict(zip(keys, combo)) for combo in itertools.product(*(grid[k] for k in keys))]


def check_grid(grid, argument: str = "grid") -> dict:
    """Refuse a grid that is not ``{name: [values]}`` with at least one value per name, before any work.

    Parameters
    ----------
    grid : dict or None
        ``{name: list or tuple of values}``; None or ``{}`` is one run of the fixed parameters.
    argument : str
        How the caller named the grid, for the messages.

    Raises
    ------
    BadTypeError
        For a grid that is not a dict, a name that is not a str, or a single value where a list belongs.
    ValueError
        For a name with no values (a sweep of no runs would report success having done nothing).
    """
    if grid is None:
        return {}
    if not isinstance(grid, dict):
        raise BadTypeError(f"{argument} = {grid!r} is {type_phrase(grid)}; allowed: a dict "
                           "{name: [values]}, e.g. {'rpm': [90.0, 150.0]}")
    for name, values in grid.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise BadTypeError(f"{argument} key {name!r} is not a parameter name (a str such as 'rpm')")
        if not isinstance(values, (list, tuple, range)):
            raise BadTypeError(f"{argument}[{name!r}] = {values!r} is {type_phrase(values)}, not a list of "
                               f"values; write {{{name!r}: [{values!r}]}} for one run, or pass it in fixed=")
        if len(values) == 0:
            raise ValueError(f"{argument}[{name!r}] is empty: the grid has no runs; give at least one value")
    return grid


def _merge(grid: dict, fixed: dict | None) -> list:
    check_grid(grid)
    if fixed is not None and not isinstance(fixed, dict):
        raise BadTypeError(f"fixed = {fixed!r} is {type_phrase(fixed)}; allowed: a dict {{name: value}}")
    both = sorted(set(grid or {}) & set(fixed or {}))
    if both:
        raise ValueError(f"parameter {both[0]!r} is given both as fixed (--param) and in grid (--grid); "
                         "give it in one of them")
    combos = grid_product(grid) if grid else [{}]
    return [dict(fixed or {}, **combo) for combo in combos]


# ---------------------------------------------------------------------- notebook runs
def resolve_notebook(name) -> Path:
    """A notebook by path, by file name in ``notebooks/``, or by its number (``"05"``).

    Parameters
    ----------
    name : str or pathlib.Path
        A path, a file name in ``notebooks/`` or a notebook's number.
    """
    p = Path(name)
    if p.suffix == ".ipynb" and p.exists():
        return p.resolve()
    for cand in sorted(paths.NOTEBOOKS.glob("*.ipynb")):
        if cand.name == str(name) or cand.stem == str(name) or cand.name.startswith(f"{name}-"):
            return cand
    raise ValueError(f"NOTEBOOK {name!r} is neither a notebook file nor a notebook of {paths.NOTEBOOKS} "
                     "(give a path, a file name or a number such as 05)")


def notebook_parameters(notebook: Path) -> dict:
    """Names and defaults (as source text) of the notebook's ``parameters`` cell (via papermill).

    Parameters
    ----------
    notebook : pathlib.Path
        The notebook.
    """
    import papermill

    return {k: v["default"] for k, v in papermill.inspect_notebook(str(notebook)).items()}


def _validator(notebook: Path):
    if notebook.name.startswith(("05-", "05a-")):          # the optimisation notebooks
        def check(params, defaults):
            keys = ("motion", "n_inserts", "rpm", "method", "seed", "min_gap_deg", "cone_to_bit_ratio",
                    "damping_ratio", "budget", "pulse_s", "part", "pulse_shape")
            optimisation_parameters(**{k: params.get(k, _typed(str(defaults[k]).strip("'\""))) for k in keys
                                       if k in params or k in defaults})
        return check
    return None


def validate_runs(notebook: Path, runs: list) -> None:
    """Check every run's parameter names (and, for known notebooks, values) before any kernel starts.

    Parameters
    ----------
    notebook : Path
        The notebook swept (its cell tagged ``parameters`` is read).
    runs : list of dict
        Parameter sets, one per run.

    Raises
    ------
    ValueError
        For a name the notebook's parameters cell does not declare (with the closest declared
        name), for ``result_dir`` (the sweep sets it to each run's folder) and for a bad value.
    """
    defaults = notebook_parameters(notebook)
    if not defaults:
        raise ValueError(f"NOTEBOOK {notebook.name} has no cell tagged 'parameters'; papermill cannot set it")
    check = _validator(notebook)
    for params in runs:
        unknown = sorted(set(params) - set(defaults))
        if unknown:
            near = closest_name(unknown[0], defaults)
            raise ValueError(f"parameter {unknown[0]!r} is not in {notebook.name}'s parameters cell"
                             + (f" (did you mean {near!r}?)" if near else "")
                             + f"; allowed: {sorted(set(defaults) - {'result_dir'})}")
        if "result_dir" in params:
            raise ValueError("parameter 'result_dir' is set by the sweep to each run's folder; "
                             "choose where the runs go with --out (out=)")
        if check is not None:
            try:
                check(params, defaults)
            except ValueError as err:
                raise ValueError(f"run {params}: {err}") from None


@dataclass(frozen=True)
class RunSpec:
    """One notebook run: the notebook's path, its parameters, its folder, whether to pass ``result_dir``, and
    for a warm kernel (:mod:`bitlab.runs.warm_kernels`) the notebook's imports and the sweep's kernel folder.

    Parameters
    ----------
    notebook : str
        Path of the notebook.
    params : dict
        Its parameters.
    run_dir : str
        The run's folder.
    pass_result_dir : bool
        Whether the notebook gets ``result_dir``.
    warm : tuple or None, default None
        :func:`bitlab.runs.warm_kernels.notebook_imports` of the notebook, for a kernel started and warmed
        during the run before; None: a kernel started cold for this run.
    kernel_dir : str, default ""
        The sweep's kernel folder (:func:`bitlab.runs.warm_kernels.kernel_folder`); empty: the system's
        temporary folder.
    """

    notebook: str
    params: dict
    run_dir: str
    pass_result_dir: bool
    warm: tuple | None = None
    kernel_dir: str = ""


def run_notebook(spec: RunSpec) -> dict:
    """Execute one run (in a worker); a notebook error is returned as data, never raised.

    Parameters
    ----------
    spec : RunSpec
        The notebook, its parameters and its folder.

    Returns
    -------
    dict
        ``status``, ``error`` (cell, ename, evalue or None), ``files`` (names written by this run),
        ``start``, ``end`` (ISO 8601, UTC) and ``seconds``.
    """
    import papermill

    provenance.pin_blas_threads()
    run_dir, nb = Path(spec.run_dir), Path(spec.notebook)
    run_dir.mkdir(parents=True, exist_ok=True)
    params = dict(spec.params, **({"result_dir": str(run_dir)} if spec.pass_result_dir else {}))
    start, t0, wall0 = _dt.datetime.now(_dt.timezone.utc), time.time_ns(), time.perf_counter()
    tmp_nb = run_dir / f".{nb.stem}.running.ipynb"
    status, error, done = "ok", None, None
    km, release, info, engine = _kernel_for(spec)
    try:
        # in a helper thread (run_papermill): a Ctrl-C or the sweep's SIGTERM stops the kernel, not just the wait
        done = run_papermill(km, str(nb), str(tmp_nb), parameters=params, cwd=str(paths.NOTEBOOKS),
                             kernel_name="python3", progress_bar=False, log_output=False,
                             request_save_on_cell_execute=False, **engine)
    except papermill.PapermillExecutionError as exc:
        status, error = "failed", {"cell": exc.exec_count, "ename": exc.ename, "evalue": exc.evalue}
    except Exception as exc:  # noqa: BLE001 - kernel died, bad parameter injection, ...
        status, error = "failed", {"cell": None, "ename": type(exc).__name__, "evalue": str(exc)}
    finally:                      # also on SystemExit (the sweep's SIGTERM): no kernel, no folder left
        release()                 # papermill does not own a kernel manager it was given
    if tmp_nb.exists():
        os.replace(tmp_nb, run_dir / nb.name)
    end = _dt.datetime.now(_dt.timezone.utc)
    files = sorted(p.name for p in run_dir.iterdir() if p.is_file() and not p.name.startswith(".")
                   and p.name != PROVENANCE_FILE and p.stat().st_mtime_ns >= t0 - 10**7)
    return {"status": status, "error": error, "files": files, "start": start.isoformat(), "end": end.isoformat(),
            "seconds": (end - start).total_seconds(),
            "timing": warm_kernels.run_timing(time.perf_counter() - wall0, done, info)}


def _kernel_for(spec: RunSpec):
    """The run's kernel manager (kernel started), its release, how it was had, the papermill engine options."""
    if spec.warm is not None:
        pool = warm_kernels.worker_pool(spec.kernel_dir)
        try:
            km, info = pool.take("python3", str(paths.NOTEBOOKS), spec.warm)
        except Exception:  # noqa: BLE001 - no kernel could be started here: papermill starts one (and reports)
            return _kernel_for(RunSpec(spec.notebook, spec.params, spec.run_dir, spec.pass_result_dir))
        pool.prepare("python3", str(paths.NOTEBOOKS), spec.warm)     # the next runs' kernels, while this one runs
        return km, lambda: pool.retire(km, info), info, {"engine_name": warm_kernels.ENGINE_NAME}
    ipc_dir = kernel_dir()        # Unix sockets and the connection file: no TCP port race between workers
    km = kernel_manager("python3", ipc_dir=ipc_dir)          # cold: papermill starts the kernel for this run

    def release():
        if km.has_kernel:
            km.shutdown_kernel(now=False)
        shutil.rmtree(ipc_dir, ignore_errors=True)
    return km, release, {"kernel": "cold"}, {}


# ---------------------------------------------------------------------- notebook sweeps
def sweep_notebook(notebook, grid: dict, fixed: dict | None = None, workers: int = 1, out=None,
                   scheduler: str | None = None, progress: bool = True, rerun: str = "failed",
                   warm: bool = True) -> SweepSummary:
    """Run ``notebook`` over the Cartesian product of ``grid`` plus the ``fixed`` parameters.

    Parameters
    ----------
    notebook : str or Path
        A path, a file name in ``notebooks/`` or a number (``"05"``).
    grid, fixed : dict
        ``{name: [values]}`` to combine and ``{name: value}`` for every run (disjoint).
    workers : int
        Parallel runs (worker processes, or dask workers with ``scheduler="local"``).
    out : path-like, optional
        Output folder (default ``<output_dir>/results/sweeps``, see :func:`bitlab.paths.output_dir`);
        runs go to ``out/<notebook>/<slug>/``.
    scheduler : str, optional
        dask scheduler: ``"local"`` or an address.
    progress : bool
        Show a progress bar.
    rerun : {"never", "failed", "stale", "all"}
        Which finished runs to do again (see :data:`bitlab.runs.store.RERUN_POLICIES`).
    warm : bool, default True
        Start each run's (fresh) kernel, with the notebook's imports, during the run before
        (:mod:`bitlab.runs.warm_kernels`); False: every kernel started cold when its run starts.
    """
    if not isinstance(warm, bool):
        raise TypeError(f"warm = {warm!r}; allowed: True or False")
    nb = resolve_notebook(notebook)
    runs = _merge(grid, fixed)
    validate_runs(nb, runs)
    pass_result_dir = "result_dir" in notebook_parameters(nb)
    sweep_dir = store.check_out_dir(Path(out) if out else paths.output_dir() / "results" / "sweeps") / nb.stem
    remove_stale_kernel_dirs()            # left by runs killed before their own clean-up

    imports = warm_kernels.notebook_imports(nb) if warm else None
    with warm_kernels.kernel_folder() as kernel_dir:      # no kernel and no connection file outlives the sweep
        def make_arg(name, params):
            return RunSpec(str(nb), params, str(sweep_dir / name), pass_result_dir, imports, kernel_dir)

        summary = run_grid([(slug(r), r) for r in runs], sweep_dir, run_notebook, make_arg, workers=workers,
                           scheduler=scheduler, rerun=rerun, progress=progress, label=nb.stem, flat=False)
    warn_redo_failed(summary, nb.stem)
    return summary


# ---------------------------------------------------------------------- pure-Python sweeps
def _task_optimise(params: dict) -> dict:
    from ..fe.models import thesis_drillstring
    from ..patterns.search import optimise_row

    p = optimisation_parameters(**{k: v for k, v in params.items() if k != "string"})
    r = optimise_row(thesis_drillstring(), p["motion"], p["n_inserts"], p["rpm"], method=p["method"], seed=p["seed"],
                     min_gap_deg=p["min_gap_deg"], damping_ratio=p["damping_ratio"],
                     cone_to_bit_ratio=p["cone_to_bit_ratio"], budget=p["budget"], pulse_s=p["pulse_s"],
                     part=p["part"], pulse_shape=p["pulse_shape"])
    return {"reduction_pct": r.reduction_pct, "energy_j": r.energy_j, "even_energy_j": r.even_energy_j,
            "angles_deg": json.dumps([round(float(a), 6) for a in r.angles_deg]), "evaluations": r.evaluations}


def _task_energy(params: dict) -> dict:
    from ..fe.models import thesis_drillstring
    from ..vibration.energy import energy_rms
    from ..vibration.excitation import even_row

    p = dict(params)
    angles = p.pop("angles_deg", None)
    if angles is None:
        angles = even_row(int(p.pop("n_inserts", 20)))
    else:
        p.pop("n_inserts", None)
    if isinstance(angles, str):
        angles = json.loads(angles)
    n_el = int(p.pop("n_elements", 16))
    return {"energy_rms_j": energy_rms(thesis_drillstring(n_el), p.pop("motion", "lateral"), angles, float(p.pop("rpm")),
                                       **p)}


#: Registered pure-Python tasks: name -> ``fn(params) -> dict of results``.
TASKS = {"optimise": _task_optimise, "energy": _task_energy}

_ENERGY_KEYS = ("rpm", "angles_deg", "n_inserts", "n_elements", "motion", "damping_ratio", "cone_to_bit_ratio",
                "min_gap_deg", "pulse_s", "tolerance", "impulse", "pulse_shape", "part", "excitation")


def _unknown(task: str, params: dict, allowed) -> None:
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        near = closest_name(unknown[0], allowed)
        raise ValueError(f"parameter {unknown[0]!r} is not a parameter of task {task!r}"
                         + (f" (did you mean {near!r}?)" if near else "") + f"; allowed: {sorted(allowed)}")


def _check_optimise(params: dict) -> None:
    import inspect

    allowed = set(inspect.signature(optimisation_parameters).parameters)
    _unknown("optimise", params, allowed)
    optimisation_parameters(**{k: v for k, v in params.items() if k != "string"})


def _check_energy(params: dict) -> None:
    from ..defaults import MOTIONS
    from ..vibration.damping import check_damping_ratio
    from ..vibration.excitation import check_cone_to_bit_ratio, check_rpm, validate_row

    _unknown("energy", params, _ENERGY_KEYS)
    if "rpm" not in params:
        raise ValueError("task 'energy' needs 'rpm' (the bit speed, rev/min) in the grid or in fixed")
    check_rpm(params["rpm"])
    check_choice("motion", params.get("motion", "lateral"), MOTIONS)
    n_el = check_int("n_elements", params.get("n_elements", 16), lo=16)
    if n_el % 16:
        raise ValueError(f"n_elements = {n_el}; allowed: a multiple of 16 (the thesis string's stabilisers sit on nodes)")
    if "angles_deg" in params:
        angles = params["angles_deg"]
        validate_row(json.loads(angles) if isinstance(angles, str) else angles, params.get("min_gap_deg", 0.0))
    else:
        check_int("n_inserts", params.get("n_inserts", 20), lo=2)
    if isinstance(params.get("damping_ratio"), (int, float)):      # else a damping model, checked by the run
        check_damping_ratio("damping_ratio", params["damping_ratio"])
    if "cone_to_bit_ratio" in params:
        check_cone_to_bit_ratio(params["cone_to_bit_ratio"])


#: Checks of a registered task's parameters, run on every run of a grid before any work: name -> ``fn(params)``.
TASK_CHECKS = {"optimise": _check_optimise, "energy": _check_energy}


def check_task_runs(task, runs: list) -> None:
    """Refuse, before any run starts, a run of a registered task with a parameter it does not take or a bad value.

    Parameters
    ----------
    task : str or callable
        The task (a callable is not checked: its parameters are its own).
    runs : list of dict
        The parameters of every run.

    Raises
    ------
    ValueError
        Naming the run, the parameter, its value and the allowed range.
    """
    check = TASK_CHECKS.get(task) if isinstance(task, str) else None
    for params in runs if check is not None else []:
        try:
            check(params)
        except ValueError as err:
            raise type(err)(f"run {params}: {err}") from None


def _call(args):
    task, params = args
    fn = TASKS[task] if isinstance(task, str) else task
    try:
        return {"status": "ok", "error": None, "result": dict(fn(params))}
    except Exception as exc:  # noqa: BLE001 - the run's failure is recorded
        return {"status": "failed", "error": f"{type(exc).__name__}: {exc}", "result": {}}


def sweep(task, grid: dict, workers: int = 1, scheduler: str | None = None, progress: bool = False, out=None,
          rerun: str = "failed", fixed: dict | None = None) -> pd.DataFrame:
    """Map ``task`` over the Cartesian product of ``grid`` (plus ``fixed``); one row per run, in grid order.

    Parameters
    ----------
    task : str or callable
        A name in :data:`TASKS` or a picklable ``fn(params) -> dict``.
    grid : dict
        ``{name: [values]}`` to combine.
    workers : int
        Parallel runs. With ``workers=1``, no ``scheduler`` and no ``out`` the runs go in this process.
    scheduler : str, optional
        dask scheduler: ``"local"`` or an address.
    progress : bool
        Show a progress bar.
    out : path-like, optional
        Store every run under ``out/<task>/<slug>/`` (``result.json``, ``provenance.json``) and the table
        as ``out/<task>/sweep.csv``; finished runs are then reused by the ``rerun`` policy.
    rerun : {"never", "failed", "stale", "all"}
        Which stored runs to do again.
    fixed : dict, optional
        ``{name: value}`` for every run.

    Returns
    -------
    pandas.DataFrame
        Parameters, results, ``status`` and ``error`` (and ``run``, ``action``, ``note`` with ``out``); its
        ``attrs`` hold ``interrupted``, ``warnings`` and ``redo_failed`` (``(run, error)`` of redos that failed,
        each also warned of, whose earlier good record is kept).
    """
    if isinstance(task, str) and task not in TASKS:
        raise ValueError(f"task = {task!r}; allowed: {sorted(TASKS)} or a callable")
    if not isinstance(task, str):
        if not callable(task):
            raise TypeError(f"task = {task!r} is neither a task name nor a callable")
        try:
            pickle.dumps(task)
        except Exception as exc:  # noqa: BLE001
            raise TypeError(f"task = {task!r} cannot be sent to worker processes ({exc}); "
                            "give a module-level function") from None
    runs = _merge(grid, fixed)
    check_task_runs(task, runs)
    label = task if isinstance(task, str) else getattr(task, "__name__", "task")
    sweep_dir = store.check_out_dir(out, "out") / label if out is not None else None
    summary = run_grid([(slug(r), r) for r in runs], sweep_dir, _call, lambda name, params: (task, params),
                       workers=workers, scheduler=scheduler, rerun=rerun, progress=progress, label=label, flat=True)
    warn_redo_failed(summary, label)      # the table's row is the earlier run's: say so, not only in its note
    summary.table.attrs.update(interrupted=summary.interrupted, warnings=list(summary.warnings),
                               redo_failed=list(summary.redo_failed))
    return summary.table
