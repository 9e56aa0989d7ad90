"""Store the physical model's chapter-6 optimisations and its duration map (results/, with provenance).

    python benchmarks/physical_study.py optima [--seeds 0 1 2] [--budget auto] [--inserts 6] [--out NAME.csv]
    python benchmarks/physical_study.py extra-seeds --seeds 3 4 5 [--cases-apart 0.5]
    python benchmarks/physical_study.py reference [--workers 2]
    python benchmarks/physical_study.py best-known
    python benchmarks/physical_study.py map [--budget quick] [--samples 32]

``extra-seeds`` re-optimises, with further seeds, the cases whose stored seeds differ by more than
``--cases-apart`` pp (results/physical_optima_extra_seeds.csv); ``reference`` runs the stronger
search of ``physical_study.REFERENCE_SEARCH`` on every case (results/physical_optima_long.csv: the long search
for 6 inserts, vnd's quick descent for 20), so that the best-known rows are not only the default search's; ``best-known`` writes, per case, the best row of those tables (results/physical_best_known.csv).

Each finished run is appended to a checkpoint in build/ first (nothing is lost if the run is stopped); the
result table and its .provenance.json are written to results/ at the end.
"""
import argparse
import pathlib
import sys

from bitlab.thesis import physical_study as ps
from bitlab.thesis.chapter6 import cases
from bitlab.thesis.search_evidence import case_key, read_result, result_path, write_result


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["optima", "extra-seeds", "reference", "best-known", "map"])
    ap.add_argument("--cases-apart", type=float, default=0.5, help="extra-seeds: spread of the stored seeds (pp)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--budget", default=None)
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--workers", type=int, default=1, help="processes, one run each")
    ap.add_argument("--motions", nargs="+", default=None, help="map only these motions (default all three)")
    ap.add_argument("--inserts", type=int, default=None, help="optima: only the cases of rows of this many inserts")
    ap.add_argument("--out", default="physical_optima.csv", help="optima: the result table's name in results/")
    a = ap.parse_args(argv)
    build = pathlib.Path("build")
    build.mkdir(exist_ok=True)
    cmd = "python benchmarks/physical_study.py " + " ".join(argv if argv is not None else sys.argv[1:])
    if a.what == "optima":
        chosen = [c for c in cases() if a.inserts is None or c.n_inserts == a.inserts]
        runs = ps.physical_runs(chosen, seeds=a.seeds, budget=a.budget or "auto",
                                checkpoint=build / (pathlib.Path(a.out).stem + ".part.csv"))
        which = "the 24 chapter-6 cases" if a.inserts is None else f"the {len(chosen)} chapter-6 cases of {a.inserts} inserts"
        write_result(runs, result_path(a.out), cmd, note=f"{which} on bitlab.physical_model()")
    elif a.what == "extra-seeds":
        stored = ps.physical_seed_agreement(best=ps.physical_best_known())
        apart = {tuple(map(str, key)) for key in stored.index[stored["spread (pp)"] > a.cases_apart]}
        apart_cases = [c for c in cases() if tuple(map(str, case_key(c))) in apart]
        runs = ps.physical_runs(apart_cases, seeds=a.seeds, budget=a.budget or "auto",
                                checkpoint=build / "physical_extra.part.csv")
        write_result(runs, result_path("physical_optima_extra_seeds.csv"), cmd,
                     note=f"further seeds on the cases whose stored seeds differ by more than {a.cases_apart:g} pp")
    elif a.what == "reference":
        runs = ps.reference_runs(workers=a.workers, checkpoint=build / "physical_long.part.csv")
        write_result(runs, result_path("physical_optima_long.csv"), cmd,
                     note=f"the stronger search of physical_study.REFERENCE_SEARCH (seed 0) on the 24 cases, "
                          f"{a.workers} run(s) at a time on this 2-core machine ('seconds' is the wall time so)")
    elif a.what == "best-known":
        names = [n for n in ps.PHYSICAL_RUN_TABLES if result_path(n).exists()]
        write_result(ps.physical_best_known(*[read_result(n) for n in names]), result_path("physical_best_known.csv"),
                     cmd, note="per case, the best row of results/" + ", ".join(names))
    else:
        kw = {"motions": tuple(a.motions)} if a.motions else {}
        table = ps.duration_map(budget=a.budget or "quick", samples=a.samples, checkpoint=build / "physical_map.part.csv",
                                **kw)
        write_result(table, result_path("physical_duration_map.csv"), cmd,
                     note="reduction against contact duration (crater depth 0.25-4 mm) at 110 rpm, scatter 0/5/10 %")


if __name__ == "__main__":
    main()
