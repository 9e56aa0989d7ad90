"""bitlab benchmarks: each figure an issue asks for, as a ratio against a baseline measured in the same run.

    python benchmarks/run.py            # all
    python benchmarks/run.py energy     # one section

Timings are wall-clock on this machine; medians over repeats.
"""
from __future__ import annotations

import sys
import time

import numpy as np

import bitlab
from bitlab.vibration.energy import energy_model
from bitlab.vibration.excitation import even_row
from bitlab.vibration.time_domain import lsim_steady_state_cost


def median_time(fn, repeats: int = 200, warmup: int = 5) -> float:
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def bench_energy():
    """Issue 3: one objective evaluation (20 inserts, lateral, all 30 modes) vs lsim to steady state at 0.1 %."""
    string = bitlab.thesis_drillstring()
    model = energy_model(string, "lateral", 0.01)
    row = even_row(20)
    rpm = 150.0
    t_single = median_time(lambda: bitlab.energy_rms(string, "lateral", row, rpm))
    t_core = median_time(lambda: model.rms_batch(row[None, :], rpm, validate=False))
    batch = np.sort(np.random.default_rng(0).uniform(0, 360, (1000, 20)), axis=1)
    t_batch = median_time(lambda: model.rms_batch(batch, rpm, validate=False), repeats=10, warmup=1) / len(batch)
    t_lsim, dt, revs, err = lsim_steady_state_cost(string, "lateral", row, rpm)
    print("== energy (issue 3): lateral thesis model, 30 modes, 20-insert even row, 150 rpm")
    print(f"energy_rms (public call, validated)     median {t_single * 1e3:8.3f} ms   (target <= 0.5 ms)")
    print(f"PeriodicEnergy.rms_batch, one row       median {t_core * 1e3:8.3f} ms")
    print(f"PeriodicEnergy.rms_batch, 1000-row batch       {t_batch * 1e3:8.4f} ms per row")
    print(f"lsim baseline: dt = {dt:.3g} s, {revs} revolutions ({revs * 0.2:.0f} s simulated) to reach 0.1 %: "
          f"{t_lsim:.2f} s, RMS error {err:.2e}")
    print(f"speed-up closed form vs lsim: {t_lsim / t_single:,.0f} x (public call), "
          f"{t_lsim / t_core:,.0f} x (core)   (target >= 10,000 x)")


def bench_chapter6():
    """Issue 4: all 24 chapter-6 optimisations with the default method, against the thesis-method estimate."""
    from bitlab.thesis import chapter6 as c6
    from bitlab.patterns.ga import GaOptions

    cases = c6.cases()
    t0 = time.perf_counter()
    optima = c6.optimise_cases(cases, method="best", seed=0, workers=2)
    wall = time.perf_counter() - t0
    evals = sum(r.evaluations for r in optima.values())
    string = bitlab.thesis_drillstring()
    o = GaOptions()
    ga_evals = o.population_size + o.generations * (o.population_size - o.elite_count)
    cost = {}
    for mode in ("lateral", "torsional", "axial"):
        cost[mode] = lsim_steady_state_cost(string, mode, even_row(20), 90.0)[0]
    thesis_estimate = sum(ga_evals * cost[c.mode] * len(c.rpms) for c in cases)
    print("== chapter 6 (issue 4): 24 optimisations, method='best', seed 0, 2 worker processes")
    print(f"wall time {wall:.1f} s (target <= 120 s); {evals:,} objective evaluations in all")
    print("one time-stepped (lsim) evaluation to 0.1 % at 90 rpm, 20 inserts: " +
          ", ".join(f"{m} {t:.2f} s" for m, t in cost.items()))
    print(f"thesis-method estimate: {ga_evals} GA evaluations x that cost per speed, summed over the 24 cases = "
          f"{thesis_estimate / 3600:.1f} h; ratio to bitlab: {thesis_estimate / wall:,.0f} x")


def bench_sweep():
    """Issue 7: papermill per-run overhead against the notebook's own compute; 16-run sweep, 2 workers vs 1."""
    import json
    import tempfile
    from pathlib import Path

    from bitlab.runs import sweep

    grid = {"mode": ["lateral", "axial", "torsional", "lateral"][:2], "n_inserts": [6, 20], "rpm": [60, 90, 120, 150]}
    fixed = {"method": "ga", "budget": "quick"}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        one = sweep.sweep_notebook("05", {"rpm": [75]}, fixed, workers=1, out=Path(tmp) / "single", progress=False)
        t_single = time.perf_counter() - t0
        run_dir = next(p for p in (one.out_dir).iterdir() if p.is_dir())
        nbjson = json.loads(next(run_dir.glob("05-*.ipynb")).read_text())
        compute = sum(c.get("metadata", {}).get("papermill", {}).get("duration") or 0.0 for c in nbjson["cells"])
        print("== sweep (issue 7): notebook 05, method ga, quick budget")
        print(f"one papermill run: {t_single:.1f} s wall, of which cells {compute:.1f} s; "
              f"overhead {t_single - compute:.1f} s ({100 * (t_single - compute) / t_single:.0f} % of the run)")
        times = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            s = sweep.sweep_notebook("05", grid, fixed, workers=workers, out=Path(tmp) / f"w{workers}", progress=False)
            times[workers] = time.perf_counter() - t0
            assert s.ok == 16, (s.ok, s.failed)
        print(f"16-run sweep: 1 worker {times[1]:.1f} s, 2 workers {times[2]:.1f} s; speed-up "
              f"{times[1] / times[2]:.2f} x (target >= 1.7 x)")


SECTIONS = {"energy": bench_energy, "chapter6": bench_chapter6, "sweep": bench_sweep}


def main(argv):
    names = argv or list(SECTIONS)
    for name in names:
        if name not in SECTIONS:
            print(f"unknown section {name!r}; allowed: {sorted(SECTIONS)}", file=sys.stderr)
            return 2
        SECTIONS[name]()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
