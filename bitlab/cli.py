"""The ``bitlab`` command line.

``bitlab reproduce`` executes every numbered notebook in ``notebooks/`` in order with
papermill, in place, which regenerates ``figures/`` and ``results/``.
"""
from __future__ import annotations

import argparse
import sys
import time

from . import paths


def numbered_notebooks():
    """The chapter notebooks ``notebooks/NN-*.ipynb`` in chapter order."""
    return sorted(p for p in paths.NOTEBOOKS.glob("[0-9][0-9]-*.ipynb"))


def cmd_reproduce(args) -> int:
    import papermill

    books = numbered_notebooks()
    if args.only:
        books = [b for b in books if any(b.name.startswith(o) for o in args.only)]
        if not books:
            print(f"bitlab reproduce: --only {' '.join(args.only)} matches no notebook", file=sys.stderr)
            return 2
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


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bitlab", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser("reproduce", help="execute every numbered notebook in order (papermill, in place)")
    rep.add_argument("--only", nargs="+", metavar="NN", help="only notebooks whose name starts with these prefixes")
    rep.add_argument("--kernel", default="python3", help="Jupyter kernel name (default: python3)")
    rep.set_defaults(func=cmd_reproduce)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
