"""Regenerate the stored chapter-6 search evidence of issue 10 (read by notebook 06 through
``bitlab.thesis.search_evidence``). Each command writes a CSV and a ``.provenance.json`` beside it.

Run from the repository root, one BLAS thread, one core per command (the study is minutes to an hour):

    # seeds 0-9 of the default method's normal budget (method "best", budget "normal") on the thesis model,
    # all 24 cases (~10 min):
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py seeds --method best \\
        --seeds 0 1 2 3 4 5 6 7 8 9 --out results/seed_agreement_best.csv
    # the same for the screened variable-neighbourhood descent (25-40 s a run: ~2.5 h for seeds 0-9;
    # the stored table has seeds 0-9 for cases 0-2 and 0-2 for the rest):
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py seeds --method vnd --seeds 0 1 2 \\
        --out results/seed_agreement_vnd.csv
    # the long search (budget "long" of the default method: vnd's descent with symmetric starts), seeds 0-2,
    # as two processes (about 45 min each on this machine; the 60-75-90 cases are the slow ones):
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py seeds --method best --budget long \\
        --seeds 0 1 2 --cases 0 18 --out results/seed_agreement_long_0.csv
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py seeds --method best --budget long \\
        --seeds 0 1 2 --cases 18 24 --out results/seed_agreement_long_18.csv
    .venv/bin/python benchmarks/chapter6_search.py merge results/seed_agreement_long_0.csv \\
        results/seed_agreement_long_18.csv --out results/seed_agreement_long.csv
    # the default search of rows of at most 8 inserts (budget "auto": vnd's descent with the symmetric screen),
    # seeds 0-2 on the 12 six-insert cases (about 5 min):
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py seeds --method best --budget auto \\
        --inserts 6 --seeds 0 1 2 --out results/seed_agreement_auto.csv
    # one table of all seed runs:
    .venv/bin/python benchmarks/chapter6_search.py merge results/seed_agreement_best.csv \\
        results/seed_agreement_vnd.csv results/seed_agreement_long.csv results/seed_agreement_auto.csv \\
        --out results/seed_agreement.csv
    # best-known rows: the best row per case over all tables given (any method, seed, budget):
    .venv/bin/python benchmarks/chapter6_search.py best-known results/seed_agreement.csv \\
        --out results/best_known_rows.csv
    # the converged model: seeds 0-2 of the normal budget of the default method on the 256-element model under the default
    # contact pulse, each run beside the same seed on the thesis model (16 elements, point impulse), timed:
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py converged --seeds 0 1 2 \\
        --out results/chapter6_converged_optima.csv
    # optimiser comparison (best reduction against evaluations, methods ga, de, polish, best, vnd):
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/chapter6_search.py compare --cases 0 10 \\
        --seeds 0 1 2 --out results/optimiser_comparison.csv

``--inserts N`` keeps only the cases of N-insert rows (after ``--cases``); ``--cases FIRST LAST`` (0-based,
chapter-6 order) limits ``seeds`` and ``converged`` to a slice (the stored
converged table was run as two slices, 0-12 and 12-24, in two processes, then merged); ``--checkpoint FILE``
appends every finished run to FILE, seed by seed over the cases, so an interrupted study keeps complete seeds.
"""
from __future__ import annotations

import argparse
import shlex
import sys

import pandas as pd

from bitlab.thesis import chapter6 as c6
from bitlab.thesis import converged as cv
from bitlab.thesis import method_comparison as mc
from bitlab.thesis import search_evidence as se


def _parser():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    for name in ("seeds", "converged"):
        s = sub.add_parser(name)
        s.add_argument("--cases", type=int, nargs=2, default=[0, 24], metavar=("FIRST", "LAST"))
        s.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
        s.add_argument("--method", default="best")
        s.add_argument("--budget", default="normal")
        s.add_argument("--out", required=True)
        s.add_argument("--checkpoint", default=None, help="CSV each finished run is appended to")
        s.add_argument("--inserts", type=int, default=None, help="only the cases of rows of this many inserts")
    sub.choices["converged"].add_argument("--elements", type=int, default=cv.CONVERGED_ELEMENTS)
    m = sub.add_parser("merge")
    m.add_argument("parts", nargs="+")
    m.add_argument("--out", required=True)
    b = sub.add_parser("best-known")
    b.add_argument("tables", nargs="+")
    b.add_argument("--out", required=True)
    c = sub.add_parser("compare")
    c.add_argument("--cases", type=int, nargs="+", default=[0, 10])
    c.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    c.add_argument("--methods", nargs="+", default=["ga", "de", "polish", "best", "vnd"])
    c.add_argument("--out", required=True)
    return p


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    command = "python benchmarks/chapter6_search.py " + " ".join(shlex.quote(a) for a in argv)
    a = _parser().parse_args(argv)
    cases = c6.cases()
    extra = {}
    if getattr(a, "inserts", None) is not None:
        # the slice first (chapter-6 order), then the insert count: --cases 0 24 --inserts 6 is the 12 six-insert cases
        cases = [c for c in cases[a.cases[0]:a.cases[1]] if c.n_inserts == a.inserts]
        a.cases = [0, len(cases)]
    if a.cmd == "seeds":
        t = se.seed_runs(cases[a.cases[0]:a.cases[1]], a.seeds, a.method, a.budget, checkpoint=a.checkpoint)
    elif a.cmd == "converged":
        t = cv.converged_runs(cases[a.cases[0]:a.cases[1]], a.seeds, a.method, a.elements, budget=a.budget,
                             checkpoint=a.checkpoint)
    elif a.cmd == "merge":
        t = pd.concat([se.read_result(x) for x in a.parts], ignore_index=True)
    elif a.cmd == "best-known":
        runs = [se.read_result(x) for x in a.tables]
        t = se.best_known(*runs)
        searches = sorted(set(se.search_labels(pd.concat(runs, ignore_index=True))))
        extra["note"] = (f"Per case the best row of every stored run ({', '.join(searches)}; all seeds), re-evaluated "
                         "on the thesis model (16 elements, point impulses); ties to 1e-9 pp go to the first row.")
    else:
        t = mc.comparison_runs([cases[i] for i in a.cases], a.methods, a.seeds)
    se.write_result(t, a.out, command, inputs=getattr(a, "parts", None) or getattr(a, "tables", None), **extra)
    print(t.drop(columns=[k for k in ("angles_deg",) if k in t]).to_string(max_rows=60))
    return 0


if __name__ == "__main__":
    sys.exit(main())
