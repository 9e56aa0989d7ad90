"""The ``bitlab`` command line.

* ``bitlab reproduce`` executes every numbered notebook in order with papermill, in place,
  regenerating ``figures/`` and ``results/``;
* ``bitlab sweep NOTEBOOK --grid rpm=60,75,90 n_inserts=6,20`` runs a parameter grid through
  papermill (see :mod:`bitlab.sweep`);
* ``bitlab optimise --mode lateral --inserts 20 --rpm 150`` optimises one insert row.

Bad arguments exit with status 2 and a message naming the argument.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from . import paths


def numbered_notebooks():
    """The chapter notebooks ``notebooks/NN-*.ipynb`` in chapter order."""
    return sorted(p for p in paths.NOTEBOOKS.glob("[0-9][0-9]-*.ipynb"))


BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pin_blas_threads() -> None:
    """One BLAS thread for the kernels we start (the stored notebook outputs were made that way)."""
    import os
    for var in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(var, "1")


def cmd_reproduce(args, parser) -> int:
    import papermill

    pin_blas_threads()
    books = numbered_notebooks()
    if args.only:
        books = [b for b in books if any(b.name.startswith(o) for o in args.only)]
        if not books:
            parser.error(f"--only {' '.join(args.only)} matches no notebook in {paths.NOTEBOOKS}")
    total = time.perf_counter()
    for i, nb in enumerate(books, 1):
        start = time.perf_counter()
        print(f"[{i}/{len(books)}] {nb.name} ...", flush=True)
        try:
            papermill.execute_notebook(str(nb), str(nb), cwd=str(paths.NOTEBOOKS), kernel_name=args.kernel,
                                       progress_bar=False, log_output=False)
        except papermill.PapermillExecutionError as exc:
            print(f"bitlab reproduce: {nb.name} failed in cell {exc.exec_count}: {exc.ename}: {exc.evalue}",
                  file=sys.stderr)
            return 1
        print(f"[{i}/{len(books)}] {nb.name} done in {time.perf_counter() - start:.1f} s", flush=True)
    print(f"reproduced {len(books)} notebooks in {time.perf_counter() - total:.1f} s; "
          f"figures in {paths.FIGURES}, tables in {paths.RESULTS}")
    return 0


def cmd_sweep(args, parser) -> int:
    from .sweep import parse_grid, resolve_notebook, sweep_notebook

    try:
        nb = resolve_notebook(args.notebook)
        grid = parse_grid(args.grid, "--grid")
        fixed = {k: v[0] if len(v) == 1 else v for k, v in parse_grid(args.param, "--param").items()}
    except ValueError as err:
        parser.error(str(err))
    if args.workers < 1:
        parser.error(f"--workers {args.workers}: allowed >= 1")
    try:
        summary = sweep_notebook(nb, grid, fixed, workers=args.workers, out=args.out, scheduler=args.scheduler,
                                 progress=not args.no_progress)
    except ValueError as err:
        parser.error(str(err))
    print(f"sweep of {nb.name}: {summary.ok} ran, {summary.skipped} already done, {summary.failed} failed"
          + (" (interrupted: finished runs kept; rerun to continue)" if summary.interrupted else ""))
    print(f"table: {summary.out_dir / 'sweep.csv'}")
    if summary.failed:
        for _, row in summary.table[summary.table["status"] != "ok"].iterrows():
            print(f"  failed: {row['run']}: {row['error']}", file=sys.stderr)
    return 130 if summary.interrupted else (1 if summary.failed else 0)


def cmd_optimise(args, parser) -> int:
    from .chapter6 import cross_speed_changes
    from .drillstring import thesis_drillstring
    from .optimise import optimise_row

    rpm = args.rpm[0] if len(args.rpm) == 1 else list(args.rpm)
    string = thesis_drillstring()
    try:
        res = optimise_row(string, args.mode, args.inserts, rpm, method=args.method, seed=args.seed,
                           min_gap_deg=args.min_gap, damping_ratio=args.damping, cone_to_bit_ratio=args.cone_ratio,
                           budget=args.budget)
    except ValueError as err:
        parser.error(str(err))
    speeds = sorted(set(args.cross or [60.0, 90.0, 150.0]) | set(res.rpms))
    cross = res.cross_speed(string, speeds)
    if args.json:
        print(json.dumps(res.to_dict() | {"cross_speed_change_pct": {f"{k:g}": v for k, v in cross.items()}}, indent=1))
        return 0
    print(f"{res.mode}, {res.n_inserts} inserts, {', '.join(f'{r:g}' for r in res.rpms)} rpm "
          f"(method {res.method}, seed {res.seed}, {res.evaluations} evaluations)")
    print(f"reduction against the even row: {res.reduction_pct:.2f} %  ({res.even_energy_j:.5g} J -> {res.energy_j:.5g} J)")
    print("angles (deg): " + " ".join(f"{a:.2f}" for a in res.angles_deg))
    print("change in RMS energy against the even row at other speeds:")
    for k, v in cross.items():
        print(f"  {k:7.1f} rpm  {v:+8.1f} %")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bitlab", description="bitlab: the rotary-cone drill bit thesis as software")
    sub = parser.add_subparsers(dest="command", required=True)

    rep = sub.add_parser("reproduce", help="execute every numbered notebook in order (papermill, in place)")
    rep.add_argument("--only", nargs="+", metavar="NN", help="only notebooks whose name starts with these prefixes")
    rep.add_argument("--kernel", default="python3", help="Jupyter kernel name (default: python3)")
    rep.set_defaults(func=cmd_reproduce, parser=rep)

    sw = sub.add_parser("sweep", help="run a notebook over a parameter grid with papermill",
                        description="Run NOTEBOOK (a path, a file name or a number such as 05) for every combination "
                                    "of --grid; each run goes to OUT/<notebook>/<param-slug>/.")
    sw.add_argument("notebook", metavar="NOTEBOOK")
    sw.add_argument("--grid", nargs="+", default=[], metavar="NAME=V1,V2", help="parameter values to combine")
    sw.add_argument("--param", "-p", nargs="+", default=[], metavar="NAME=VALUE", help="fixed parameters")
    sw.add_argument("--workers", type=int, default=1, help="parallel runs (default 1)")
    sw.add_argument("--out", default=None, help="output folder (default results/sweeps)")
    sw.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run on dask.distributed: 'local' for a LocalCluster or a scheduler address (needs bitlab[dask])")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep, parser=sw)

    op = sub.add_parser("optimise", help="optimise one insert row of the thesis drillstring")
    op.add_argument("--mode", required=True, choices=["lateral", "axial", "torsional"])
    op.add_argument("--inserts", required=True, type=int, help="inserts in the row")
    op.add_argument("--rpm", required=True, type=float, nargs="+", help="bit speed(s); several = mean energy")
    op.add_argument("--method", default="best", choices=["best", "mixed", "de", "ga", "polish"])
    op.add_argument("--seed", type=int, default=0)
    op.add_argument("--min-gap", type=float, default=9.0, help="minimum gap between inserts (deg)")
    op.add_argument("--damping", type=float, default=0.01, help="modal damping ratio")
    op.add_argument("--cone-ratio", type=float, default=2.0, help="cone revolutions per bit revolution")
    op.add_argument("--budget", default="normal", choices=["normal", "quick", "long"])
    op.add_argument("--cross", type=float, nargs="+", help="speeds for the cross-speed table (default 60 90 150)")
    op.add_argument("--json", action="store_true", help="machine-readable output")
    op.set_defaults(func=cmd_optimise, parser=op)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    return args.func(args, args.parser)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
