"""Store the physical model's chapter-6 optimisations and its duration map (results/, with provenance).

    python benchmarks/physical_study.py optima [--seeds 0 1 2] [--budget normal]
    python benchmarks/physical_study.py map [--budget quick] [--samples 32]

Each finished run is appended to a checkpoint in build/ first (nothing is lost if the run is stopped); the
result table and its .provenance.json are written to results/ at the end.
"""
import argparse
import pathlib
import sys

from bitlab.thesis import physical_study as ps
from bitlab.thesis.search_evidence import result_path, write_result


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["optima", "map"])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--budget", default=None)
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--motions", nargs="+", default=None, help="map only these motions (default all three)")
    a = ap.parse_args(argv)
    build = pathlib.Path("build")
    build.mkdir(exist_ok=True)
    cmd = "python benchmarks/physical_study.py " + " ".join(argv if argv is not None else sys.argv[1:])
    if a.what == "optima":
        runs = ps.physical_runs(seeds=a.seeds, budget=a.budget or "normal", checkpoint=build / "physical_optima.part.csv")
        write_result(runs, result_path("physical_optima.csv"), cmd, note="the 24 chapter-6 cases on bitlab.physical_model()")
    else:
        kw = {"motions": tuple(a.motions)} if a.motions else {}
        table = ps.duration_map(budget=a.budget or "quick", samples=a.samples, checkpoint=build / "physical_map.part.csv",
                                **kw)
        write_result(table, result_path("physical_duration_map.csv"), cmd,
                     note="reduction against contact duration (crater depth 0.25-4 mm) at 110 rpm, scatter 0/5/10 %")


if __name__ == "__main__":
    main()
