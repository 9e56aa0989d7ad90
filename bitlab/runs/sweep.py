"""Parameter sweeps: notebooks through papermill, or pure-Python tasks, on local processes or dask.

Notebook sweeps (:func:`sweep_notebook`, ``bitlab sweep``) run the Cartesian product of a
parameter grid, each run in ``OUT/<notebook>/<param-slug>/`` with

* the executed notebook (``<notebook>.ipynb``),
* the notebook's own result file (the run's folder is passed as its ``result_dir`` parameter
  when the notebook has one),
* ``provenance.json``: parameters, status, error, bitlab version, git revision, package
  versions, start and end time.

Safe by construction: every file is written to a temporary name and renamed; a run whose
``provenance.json`` says ``"ok"`` is skipped on a rerun, a failed one is retried; one failing
run does not stop the others (its error is recorded); an interrupted sweep keeps every
finished run. At the end one tidy table, ``OUT/<notebook>/sweep.csv`` (and ``sweep.parquet``
when pyarrow is installed), collects every run's parameters and results. Parameters are
validated before any kernel starts.

Pure-Python sweeps (:func:`sweep`) map a task (``"optimise"``, ``"energy"`` or any picklable
callable) over a grid without notebooks or kernels, for large grids.
"""
from __future__ import annotations

import datetime as _dt
import itertools
import json
import os
import shutil
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .. import paths, provenance
from .parameters import optimisation_parameters, slug
from .records import result_fields

__all__ = ["collect_table", "grid_product", "make_executor", "notebook_parameters", "parse_grid",
           "PROVENANCE_FILE", "resolve_notebook", "run_notebook", "run_status", "RunSpec", "sweep",
           "sweep_notebook", "SweepSummary", "TASKS", "validate_runs", "write_table"]

PROVENANCE_FILE = "provenance.json"


def _typed(text: str):
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def parse_grid(items, argument: str = "--grid") -> dict:
    """``["rpm=60,75,90", "mode=lateral,axial"]`` -> ``{"rpm": [60, 75, 90], "mode": ["lateral", "axial"]}``."""
    grid = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"{argument} item {item!r} is not NAME=V1,V2,...")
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
    """Every combination of the grid's values, in a fixed order (first key slowest)."""
    keys = list(grid)
    return [dict(zip(keys, combo)) for combo in itertools.product(*(grid[k] for k in keys))]


def resolve_notebook(name) -> Path:
    """A notebook by path, by file name in ``notebooks/``, or by its number (``"05"``)."""
    p = Path(name)
    if p.suffix == ".ipynb" and p.exists():
        return p.resolve()
    for cand in sorted(paths.NOTEBOOKS.glob("*.ipynb")):
        if cand.name == str(name) or cand.stem == str(name) or cand.name.startswith(f"{name}-"):
            return cand
    raise ValueError(f"NOTEBOOK {name!r} is neither a notebook file nor a notebook of {paths.NOTEBOOKS} "
                     "(give a path, a file name or a number such as 05)")


def notebook_parameters(notebook: Path) -> dict:
    """Names and defaults of the notebook's ``parameters`` cell (via papermill)."""
    import papermill

    return {k: v["default"] for k, v in papermill.inspect_notebook(str(notebook)).items()}


def _validator(notebook: Path):
    if notebook.name.startswith("05-"):
        def check(params, defaults):
            keys = ("mode", "n_inserts", "rpm", "method", "seed", "min_gap_deg", "cone_to_bit_ratio",
                    "damping_ratio", "budget")
            merged = {k: params.get(k, _typed(str(defaults[k]).strip("'\""))) for k in keys}
            optimisation_parameters(**merged)
        return check
    return None


def validate_runs(notebook: Path, runs: list) -> None:
    """Check every run's parameter names (and, for known notebooks, values) before any kernel starts."""
    defaults = notebook_parameters(notebook)
    if not defaults:
        raise ValueError(f"NOTEBOOK {notebook.name} has no cell tagged 'parameters'; papermill cannot set it")
    check = _validator(notebook)
    for params in runs:
        unknown = sorted(set(params) - set(defaults))
        if unknown:
            raise ValueError(f"parameter {unknown[0]!r} is not in {notebook.name}'s parameters cell; "
                             f"allowed: {sorted(defaults)}")
        if check is not None:
            try:
                check(params, defaults)
            except ValueError as err:
                raise ValueError(f"run {params}: {err}") from None


@dataclass(frozen=True)
class RunSpec:
    notebook: str
    params: dict
    run_dir: str
    pass_result_dir: bool


def run_status(run_dir) -> str | None:
    """The ``status`` of a run folder's provenance file, or None if it has none or cannot be read."""
    f = Path(run_dir) / PROVENANCE_FILE
    if not f.exists():
        return None
    try:
        return json.loads(f.read_text()).get("status")
    except (OSError, json.JSONDecodeError):
        return None


def run_notebook(spec: RunSpec) -> dict:
    """Execute one run (in a worker). Never raises for a notebook error: the error is recorded."""
    import papermill

    run_dir = Path(spec.run_dir)
    if run_status(run_dir) == "ok":
        rec = json.loads((run_dir / PROVENANCE_FILE).read_text())
        rec["skipped"] = True
        return rec
    run_dir.mkdir(parents=True, exist_ok=True)
    provenance.pin_blas_threads()
    nb = Path(spec.notebook)
    params = dict(spec.params)
    if spec.pass_result_dir:
        params["result_dir"] = str(run_dir)
    start = _dt.datetime.now(_dt.timezone.utc)
    tmp_nb = run_dir / f".{nb.stem}.running.ipynb"
    status, error = "ok", None
    try:
        papermill.execute_notebook(str(nb), str(tmp_nb), parameters=params, cwd=str(paths.NOTEBOOKS),
                                   kernel_name="python3", progress_bar=False, log_output=False)
    except papermill.PapermillExecutionError as exc:
        status, error = "failed", {"cell": exc.exec_count, "ename": exc.ename, "evalue": exc.evalue}
    except Exception as exc:  # kernel died, bad parameter injection, ...
        status, error = "failed", {"cell": None, "ename": type(exc).__name__, "evalue": str(exc)}
    if tmp_nb.exists():
        os.replace(tmp_nb, run_dir / nb.name)
    end = _dt.datetime.now(_dt.timezone.utc)
    results = sorted(p.name for p in run_dir.glob("*.json") if p.name != PROVENANCE_FILE)
    record = {"notebook": nb.name, "parameters": spec.params, "status": status, "error": error,
              "result_files": results, "start": start.isoformat(), "end": end.isoformat(),
              "seconds": (end - start).total_seconds(), **provenance.stamp()}
    provenance.write_json_atomic(run_dir / PROVENANCE_FILE, record)
    record["skipped"] = False
    return record


class _LocalExecutor:
    def __init__(self, workers: int):
        self.pool = ProcessPoolExecutor(max_workers=workers)

    def submit(self, fn, arg):
        return self.pool.submit(fn, arg)

    def as_completed(self, futures):
        return as_completed(futures)

    def shutdown(self, cancel: bool = False):
        self.pool.shutdown(wait=not cancel, cancel_futures=cancel)


class _DaskExecutor:
    def __init__(self, scheduler: str, workers: int):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ValueError("--scheduler needs the optional extra: pip install 'bitlab[dask]'") from exc
        if scheduler == "local":
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None)
            self.client = Client(self.cluster)
        else:
            self.cluster = None
            self.client = Client(scheduler)
        from dask.distributed import as_completed as dask_as_completed
        self._as_completed = dask_as_completed

    def submit(self, fn, arg):
        return self.client.submit(fn, arg, pure=False)

    def as_completed(self, futures):
        return self._as_completed(futures)

    def shutdown(self, cancel: bool = False):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def make_executor(workers: int = 1, scheduler: str | None = None):
    """A local process pool of ``workers`` (>= 1), or a dask client of ``scheduler`` if given."""
    if workers < 1:
        raise ValueError(f"workers = {workers}; allowed: >= 1")
    return _DaskExecutor(scheduler, workers) if scheduler else _LocalExecutor(workers)


@dataclass
class SweepSummary:
    out_dir: Path
    table: pd.DataFrame
    ok: int
    failed: int
    skipped: int
    interrupted: bool = False


def collect_table(sweep_dir) -> pd.DataFrame:
    """One row per run folder: parameters, status, time and the notebook's result fields."""
    rows = []
    for prov in sorted(Path(sweep_dir).glob(f"*/{PROVENANCE_FILE}")):
        rec = json.loads(prov.read_text())
        row = {"run": prov.parent.name, "status": rec.get("status"), "seconds": rec.get("seconds"),
               "git_revision": rec.get("git_revision"), "error": (rec.get("error") or {}).get("evalue")}
        row.update({f"param.{k}": (json.dumps(v) if isinstance(v, (list, dict)) else v)
                    for k, v in rec.get("parameters", {}).items()})
        for name in rec.get("result_files", []):
            try:
                flat = result_fields(prov.parent / name)
            except (OSError, ValueError, TypeError):
                continue
            for k, v in flat.items():
                row[f"result.{k}"] = json.dumps(v) if isinstance(v, (list, dict)) else v
        rows.append(row)
    return pd.DataFrame(rows)


def write_table(df: pd.DataFrame, sweep_dir) -> list:
    """Write the sweep table as ``sweep.csv`` (and ``sweep.parquet`` with pyarrow) in ``sweep_dir``; returns the paths."""
    sweep_dir = Path(sweep_dir)
    written = [provenance.write_text_atomic(sweep_dir / "sweep.csv", df.to_csv(index=False))]
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return written
    tmp = sweep_dir / ".sweep.parquet.tmp"
    df.to_parquet(tmp, index=False)
    os.replace(tmp, sweep_dir / "sweep.parquet")
    written.append(sweep_dir / "sweep.parquet")
    return written


def sweep_notebook(notebook, grid: dict, fixed: dict | None = None, workers: int = 1, out=None,
                   scheduler: str | None = None, progress: bool = True) -> SweepSummary:
    """Run ``notebook`` over the Cartesian product of ``grid`` (plus ``fixed`` parameters)."""
    from tqdm import tqdm

    nb = resolve_notebook(notebook)
    runs = [dict(fixed or {}, **combo) for combo in grid_product(grid)] if grid else [dict(fixed or {})]
    validate_runs(nb, runs)
    pass_result_dir = "result_dir" in notebook_parameters(nb)
    base = Path(out) if out else paths.results_dir("sweeps")
    sweep_dir = base / nb.stem
    sweep_dir.mkdir(parents=True, exist_ok=True)
    specs = [RunSpec(str(nb), r, str(sweep_dir / slug(r)), pass_result_dir) for r in runs]
    if len({s.run_dir for s in specs}) != len(specs):
        raise ValueError("two runs of the grid map to the same folder; give distinct parameter values")
    ok = failed = skipped = 0
    interrupted = False
    todo = [s for s in specs if run_status(s.run_dir) != "ok"]
    skipped = len(specs) - len(todo)
    bar = tqdm(total=len(specs), initial=skipped, disable=not progress, unit="run", desc=nb.stem[:24])
    executor = make_executor(workers, scheduler) if todo else None
    try:
        if todo:
            futures = [executor.submit(run_notebook, s) for s in todo]
            for fut in executor.as_completed(futures):
                try:
                    rec = fut.result()
                except KeyboardInterrupt:
                    raise
                except Exception:          # a killed worker: that run stays unfinished and is retried on a rerun
                    rec = {"status": "failed"}
                if rec.get("status") == "ok":
                    ok += 1
                else:
                    failed += 1
                bar.update(1)
                bar.set_postfix(done=ok + skipped, failed=failed, remaining=len(specs) - ok - failed - skipped)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
        if executor is not None:
            executor.shutdown(cancel=interrupted)
        for s in specs:  # a killed worker may leave a temporary notebook behind
            for tmp in Path(s.run_dir).glob(".*.running.ipynb") if Path(s.run_dir).exists() else []:
                tmp.unlink(missing_ok=True)
    table = collect_table(sweep_dir)
    write_table(table, sweep_dir)
    return SweepSummary(sweep_dir, table, ok, failed, skipped, interrupted)


def _task_optimise(params: dict) -> dict:
    from ..fe.models import thesis_drillstring
    from ..patterns.search import optimise_row

    p = optimisation_parameters(**{k: v for k, v in params.items() if k != "string"})
    r = optimise_row(thesis_drillstring(), p["mode"], p["n_inserts"], p["rpm"], method=p["method"], seed=p["seed"],
                     min_gap_deg=p["min_gap_deg"], damping_ratio=p["damping_ratio"],
                     cone_to_bit_ratio=p["cone_to_bit_ratio"], budget=p["budget"])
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
    return {"energy_rms_j": energy_rms(thesis_drillstring(n_el), p.pop("mode", "lateral"), angles, float(p.pop("rpm")),
                                       **p)}


TASKS = {"optimise": _task_optimise, "energy": _task_energy}


def _call(args):
    task, params = args
    fn = TASKS[task] if isinstance(task, str) else task
    try:
        return {**params, **fn(params), "status": "ok", "error": None}
    except Exception as exc:
        return {**params, "status": "failed", "error": f"{type(exc).__name__}: {exc}"}


def sweep(task, grid: dict, workers: int = 1, scheduler: str | None = None, progress: bool = False) -> pd.DataFrame:
    """Map ``task`` (``"optimise"``, ``"energy"`` or a picklable callable ``params -> dict``) over the
    Cartesian product of ``grid``; one row per combination, in grid order, with ``status`` and ``error``."""
    from tqdm import tqdm

    if isinstance(task, str) and task not in TASKS:
        raise ValueError(f"task = {task!r}; allowed: {sorted(TASKS)} or a callable")
    runs = grid_product(grid)
    jobs = [(task, r) for r in runs]
    if workers == 1 and not scheduler:
        out = [_call(j) for j in tqdm(jobs, disable=not progress)]
    else:
        ex = make_executor(workers, scheduler)
        try:
            futs = [ex.submit(_call, j) for j in jobs]
            index = {f: i for i, f in enumerate(futs)}       # concurrent and dask futures are both hashable
            out = [None] * len(jobs)
            for f in tqdm(ex.as_completed(futs), total=len(futs), disable=not progress):
                out[index[f]] = f.result()
        finally:
            ex.shutdown()
    return pd.DataFrame(out)
