"""Seed-agreement table, best-known rows and the optimiser comparison of issue 10 (chapter-6 cases).

Commands (run from the repository root; each writes a CSV and a .provenance.json beside it):

    # seeds 0-9 of the default search (method "best", budget "normal") for cases FIRST..LAST-1
    # (0-based, chapter-6 order), one core, about 10-15 min per 8 cases on this machine:
    OPENBLAS_NUM_THREADS=1 taskset -c 1 .venv/bin/python benchmarks/search_tables.py seeds --cases 0 8 \
        --out results/seed_agreement_part0.csv
    # merge the parts into results/seed_agreement.csv:
    .venv/bin/python benchmarks/search_tables.py merge results/seed_agreement_part*.csv
    # the longer search (budget "long") for some cases and seeds:
    OPENBLAS_NUM_THREADS=1 taskset -c 1 .venv/bin/python benchmarks/search_tables.py seeds --cases 0 24 \
        --seeds 100 --budget long --out results/search_long.csv
    # best-known rows: the best row per case over every table given (any method, seed, budget):
    .venv/bin/python benchmarks/search_tables.py best-known results/seed_agreement.csv results/search_long.csv \
        results/chapter6_optima.json
    # optimiser comparison (best reduction against evaluations; methods ga, de, msl, mixed, best):
    OPENBLAS_NUM_THREADS=1 taskset -c 1 .venv/bin/python benchmarks/search_tables.py compare --cases 2 13 22 \
        --seeds 0 1 2 --out results/optimiser_comparison.csv
"""
from __future__ import annotations

import argparse
import shlex
import sys

import pandas as pd

import bitlab.chapter6 as c6
from bitlab import optimise_compare as oc
from bitlab import search_tables as st
from bitlab.drillstring import thesis_drillstring


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    command = "python benchmarks/search_tables.py " + " ".join(shlex.quote(a) for a in argv)
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("seeds")
    s.add_argument("--cases", type=int, nargs=2, default=[0, 24], metavar=("FIRST", "LAST"))
    s.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    s.add_argument("--budget", default="normal", choices=["quick", "normal", "long"])
    s.add_argument("--method", default="best")
    s.add_argument("--out", required=True)
    m = sub.add_parser("merge")
    m.add_argument("parts", nargs="+")
    m.add_argument("--out", default=str(st.seed_agreement_path()))
    b = sub.add_parser("best-known")
    b.add_argument("tables", nargs="+")
    b.add_argument("--out", default=str(st.best_known_path()))
    c = sub.add_parser("compare")
    c.add_argument("--cases", type=int, nargs="+", default=[2, 13, 22])
    c.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    c.add_argument("--methods", nargs="+", default=list(oc.COMPARE_METHODS))
    c.add_argument("--out", default="results/optimiser_comparison.csv")
    a = p.parse_args(argv)
    cases = c6.cases()
    if a.cmd == "seeds":
        runs = st.seed_runs(cases[a.cases[0]:a.cases[1]], a.seeds, a.method, a.budget)
        st.write_table(runs, a.out, command)
        print(runs.groupby(["table", "mode", "inserts", "speeds"], sort=False)["reduction_pct"].agg(["min", "max"]))
    elif a.cmd == "merge":
        runs = pd.concat([st.read_table(x) for x in a.parts], ignore_index=True)
        st.write_table(runs, a.out, command, parts=a.parts)
        print(f"{len(runs)} runs -> {a.out}")
    elif a.cmd == "best-known":
        best = st.best_known(*a.tables)
        st.write_table(best, a.out, command, inputs=a.tables)
        print(best.drop(columns="angles_deg").to_string())
    else:
        string = thesis_drillstring()
        frames = []
        for i in a.cases:
            case = cases[i]
            frames.append(oc.compare_methods(string, case.mode, case.n_inserts, list(case.rpms), a.methods, a.seeds,
                                             label=case.label))
            print(oc.final_values(frames[-1]).to_string(), flush=True)
        st.write_table(pd.concat(frames, ignore_index=True), a.out, command)
    return 0


if __name__ == "__main__":
    sys.exit(main())
