"""bitlab benchmarks: each figure an issue asks for, as a ratio against a baseline measured in the same run.

    python benchmarks/run.py            # all
    python benchmarks/run.py energy     # one section

Sections: ``energy``, ``pulse``, ``reduced`` (one evaluation); ``grid`` and ``grid512`` (the physical model's
evaluation on speeds 40-200 rpm x contact durations 3-40 ms x motions, ratio to the thesis model, modes kept,
error, memory; about 15 and 40 minutes); ``chapter6`` (the 24 optimisations); ``physical`` (the same 24 on the
physical model against the thesis model, one run); ``converged``; ``sweep``, ``sweep-overhead`` (notebook 05a's
papermill runs against their own computation); ``explore``; ``long-workers`` (the long search in one
process and in two).

Timings are wall-clock on this machine; medians over repeats.
"""
from __future__ import annotations

import os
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
    print(f"SteadyEnergy.rms_batch, one row         median {t_core * 1e3:8.3f} ms")
    print(f"SteadyEnergy.rms_batch, 1000-row batch         {t_batch * 1e3:8.4f} ms per row")
    print(f"lsim baseline: dt = {dt:.3g} s, {revs} revolutions ({revs * 0.2:.0f} s simulated) to reach 0.1 %: "
          f"{t_lsim:.2f} s, RMS error {err:.2e}")
    print(f"speed-up closed form vs lsim: {t_lsim / t_single:,.0f} x (public call), "
          f"{t_lsim / t_core:,.0f} x (core)   (target >= 10,000 x)")


def bench_chapter6(budget: str = "auto"):
    """Issue 4: all 24 chapter-6 optimisations with the default method and budget, against the thesis-method
    estimate."""
    from bitlab.thesis import chapter6 as c6
    from bitlab.patterns.ga import GaOptions

    cases = c6.cases()
    t0 = time.perf_counter()
    optima = c6.optimise_cases(cases, method="best", seed=0, workers=2, budget=budget)
    wall = time.perf_counter() - t0
    evals = sum(r.evaluations for r in optima.values())
    string = bitlab.thesis_drillstring()
    o = GaOptions()
    ga_evals = o.population_size + o.generations * (o.population_size - o.elite_count)
    cost = {}
    for mode in ("lateral", "torsional", "axial"):
        cost[mode] = lsim_steady_state_cost(string, mode, even_row(20), 90.0)[0]
    thesis_estimate = sum(ga_evals * cost[c.motion] * len(c.rpms) for c in cases)
    print(f"== chapter 6 (issue 4): 24 optimisations, method='best', budget={budget!r}, seed 0, 2 worker processes")
    print(f"wall time {wall:.1f} s (target <= 120 s); {evals:,} objective evaluations in all")
    print("one time-stepped (lsim) evaluation to 0.1 % at 90 rpm, 20 inserts: " +
          ", ".join(f"{m} {t:.2f} s" for m, t in cost.items()))
    print(f"thesis-method estimate: {ga_evals} GA evaluations x that cost per speed, summed over the 24 cases = "
          f"{thesis_estimate / 3600:.1f} h; ratio to bitlab: {thesis_estimate / wall:,.0f} x")
    return wall


def bench_physical():
    """The 24 chapter-6 optimisations on the physical model against the same on the thesis model, one run.

    Both with the default method and budget, seed 0, two worker processes; the physical model is
    :func:`bitlab.physical_model` (its meshes, the bit body, the arc duration at each speed, the row's mean
    force, the vibration part, its reduced evaluation at ``PHYSICAL_TOLERANCE``). Target: <= 2 x.
    """
    from bitlab.thesis import physical_study as ps

    wall_thesis = bench_chapter6()
    t0 = time.perf_counter()
    runs = ps.physical_runs(seeds=(0,), workers=2)
    wall = time.perf_counter() - t0
    stored = ps.default_search_runs()
    stored = stored[stored["seed"] == 0].set_index(["motion", "inserts", "speeds"])["reduction_pct"]
    moved = max(abs(r.reduction_pct - stored[(r.motion, r.inserts, r.speeds)]) for r in runs.itertuples())
    print(f"== physical model: the same 24 optimisations on bitlab.physical_model(), seed 0, 2 worker processes")
    print(f"wall time {wall:.1f} s, {runs['evaluations'].sum():,} evaluations; x {wall / wall_thesis:.2f} the thesis "
          f"model's {wall_thesis:.1f} s in this run (target <= 2 x); slowest case {runs['seconds'].max():.1f} s; "
          f"reductions within {moved:.1e} pp of the stored seed-0 runs of the default search")


def bench_converged(cases, wall_thesis: float):
    """Issue 15: the same 24 optimisations under the contact pulse, on 16 elements and on the converged model
    (the reduced evaluation chosen automatically), at the default tolerance and at a looser search tolerance."""
    from bitlab.thesis import chapter6 as c6
    from bitlab.thesis.converged import CONVERGED_ELEMENTS

    d = bitlab.DEFAULT_PULSE_S
    runs = {}
    for label, ne, tol in (("16 elements, pulse", 16, 1e-6), (f"{CONVERGED_ELEMENTS} elements, tolerance 1e-6",
                           CONVERGED_ELEMENTS, 1e-6), (f"{CONVERGED_ELEMENTS} elements, tolerance 1e-4",
                           CONVERGED_ELEMENTS, 1e-4)):
        t0 = time.perf_counter()
        optima = c6.optimise_cases(cases, method="best", seed=0, workers=2, elements=ne, pulse_s=d, tolerance=tol,
                                   budget="auto")
        runs[label] = (time.perf_counter() - t0, optima)
    print(f"== converged model (issue 15): the same 24 optimisations under the {d * 1e3:.1f} ms pulse, seed 0, "
          f"2 workers (thesis model, point impulse: {wall_thesis:.1f} s)")
    base = runs["16 elements, pulse"][0]
    for label, (wall, optima) in runs.items():
        evals = sum(r.evaluations for r in optima.values())
        print(f"{label:32s} wall {wall:6.1f} s, {evals:,} evaluations; x {wall / wall_thesis:.2f} the thesis model, "
              f"x {wall / base:.2f} the 16-element pulse model")
    strict, loose = (runs[k][1] for k in list(runs)[1:])
    from bitlab.patterns.objective import RowObjective
    s = bitlab.thesis_drillstring(CONVERGED_ELEMENTS)
    gap = 0.0
    for c in cases:
        obj = RowObjective(s, c.motion, c.n_inserts, list(c.rpms), pulse_s=d, tolerance=1e-6)
        exact = 100.0 * (1.0 - obj(loose[c].angles_deg[None, :], count=False)[0] / obj.even_value)
        gap = max(gap, abs(exact - loose[c].reduction_pct))
    print(f"rows found at tolerance 1e-4, re-evaluated at 1e-6: reductions move by at most {gap:.1e} pp; "
          f"target: converged <= 3 x its 16-element time")


def bench_sweep():
    """Issue 7: papermill per-run overhead against the notebook's own compute; 16-run sweep, 2 workers vs 1."""
    import json
    import tempfile
    from pathlib import Path

    from bitlab.runs import sweep

    grid = {"motion": ["lateral", "axial", "torsional", "lateral"][:2], "n_inserts": [6, 20], "rpm": [60, 90, 120, 150]}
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


def bench_explore():
    """Issue 13: one redraw of the design explorers per widget change (no optimisation), target < 200 ms.

    Each change is timed from setting the widget's value in Python to the end of the observer's redraw
    (numbers, figures rendered to PNG, HTML): what the kernel spends before the browser gets the update.
    """
    import os

    from bitlab.vibration.excitation import cyclic_gaps_deg
    from bitlab.explore import BearingCalculator, RowExplorer

    string = bitlab.thesis_drillstring()
    ex = RowExplorer(string, motion="axial", n_inserts=20, rpm=150.0, row="thesis", case="150 rpm")
    rng = np.random.default_rng(0)

    def timed(field, values, widget=ex):
        ts = []
        for v in values:
            t0, c0 = time.perf_counter(), time.process_time()
            widget.fields[field].value = v
            ts.append((time.perf_counter() - t0, time.process_time() - c0))
            if getattr(widget, "shown", None) == {}:
                raise RuntimeError(f"{field} = {v!r} was refused")
        return np.array(ts)

    def rows(n, k):
        out = []
        while len(out) < k:
            a = np.sort(np.r_[0.0, rng.uniform(0, 360, n - 1)])
            if cyclic_gaps_deg(a).min() >= 9.0:
                out.append(", ".join(f"{x:.1f}" for x in a))
        return out

    results = {
        "bit speed slider, 0.5 rpm steps (axial, 20 inserts)": timed("rpm", list(np.arange(140.5, 160.5, 0.5))),
        "typed row, 8 inserts": timed("angles_deg", rows(8, 15)),
        "damping ratio": timed("damping_ratio", [0.011, 0.012, 0.015, 0.02, 0.03, 0.01] * 2),
        "inserts (even row)": None,
        "motion (lateral / torsional / axial)": None,
    }
    ex.fields["row"].value = "even"
    results["inserts (even row)"] = timed("n_inserts", [6, 10, 14, 20, 12, 8])
    results["motion (lateral / torsional / axial)"] = timed("motion", ["lateral", "torsional", "axial"] * 3)
    ex.fields["motion"].value = "lateral"
    results["bit speed slider, lateral (30 modes)"] = timed("rpm", list(np.arange(100.5, 110.5, 0.5)))
    calc = BearingCalculator("front")
    results["bearing: roller length"] = timed("roller_length_in", list(np.linspace(1.0, 1.3, 12)), calc)
    results["bearing: weight on bit"] = timed("wob_lbf", list(np.linspace(40000, 60000, 12)), calc)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"== explore (issue 13): one redraw per widget change (target < 200 ms); wall clock, and the process's "
          f"CPU time (what the redraw costs without other users; load average {load:.1f} on {os.cpu_count()} cores)")
    for name, ts in results.items():
        print(f"{name:52s} wall median {np.median(ts[:, 0]) * 1e3:6.1f} max {ts[:, 0].max() * 1e3:6.1f} ms | "
              f"CPU median {np.median(ts[:, 1]) * 1e3:6.1f} max {ts[:, 1].max() * 1e3:6.1f} ms  ({len(ts)} changes)")


def _time(fn, budget_s: float = 1.0, max_repeats: int = 50) -> float:
    """Median *CPU* time of ``fn`` (s) over as many repeats as fit in about ``budget_s`` (at least 3).

    CPU time of this process (one BLAS thread), not wall time: the machine is shared, and wall times of
    the same call were seen to vary 3-8x with the other users' load while its CPU time stays put.
    """
    t0 = time.process_time()
    fn()
    first = time.process_time() - t0
    repeats = int(max(3, min(max_repeats, budget_s / max(first, 1e-9))))
    ts = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        ts.append(time.process_time() - t0)
    return float(np.median(ts))


def bench_pulse():
    """Issue 10: the exact half-sine pulse train against the point impulse, 20 inserts, 30-mode lateral model."""
    from bitlab.vibration.contact import DEFAULT_PULSE_S
    from bitlab.vibration.steady import SteadyEnergy
    from bitlab.vibration.strikes import Excitation

    string = bitlab.thesis_drillstring()
    mod = string.modal("lateral")
    row = even_row(20)[None, :]
    rng = np.random.default_rng(0)
    batch = np.sort(rng.uniform(0, 360, (200, 20)), axis=1)
    point = energy_model(string, "lateral", 0.01)
    t_point = _time(lambda: point.rms_batch(row, 150.0, validate=False))
    t_point_g = _time(lambda: point.rms_and_gradient(row, 150.0))
    print("== pulse (issue 10): lateral thesis model, 30 modes, 20 inserts, 150 rpm (T = 0.2 s, pitch 10 ms); CPU times")
    print(f"point impulse: value {t_point * 1e3:.3f} ms, value+gradient {t_point_g * 1e3:.3f} ms (baseline)")
    for d, label in ((1e-3, "1 ms (pulses apart)"), (DEFAULT_PULSE_S, f"{DEFAULT_PULSE_S * 1e3:.1f} ms default "
                                                                       "(1-2 pulses in contact)")):
        e = SteadyEnergy(mod, 0.01, Excitation(pulse_s=d))
        t = _time(lambda: e.rms_batch(row, 150.0, validate=False))
        tg = _time(lambda: e.rms_and_gradient(row, 150.0))
        tb = _time(lambda: e.rms_batch(batch, 150.0, validate=False)) / len(batch)
        print(f"pulse {label}: value {t * 1e3:.3f} ms ({t / t_point:.1f} x point; target <= 1 ms), "
              f"value+gradient {tg * 1e3:.3f} ms ({tg / t:.2f} x value), batched {tb * 1e3:.3f} ms per row")


def bench_reduced():
    """Issue 15: full exact against reduced evaluation, elements x motion, default pulse, 20 inserts, 150 rpm."""
    import tracemalloc

    from bitlab.vibration.contact import DEFAULT_PULSE_S
    from bitlab.vibration.steady import SteadyEnergy
    from bitlab.vibration.strikes import Excitation

    d = DEFAULT_PULSE_S
    rpm, n_ins = 150.0, 20
    rng = np.random.default_rng(1)
    batch = np.concatenate([even_row(n_ins)[None, :], np.sort(rng.uniform(0, 360, (63, n_ins)), axis=1)])
    row = batch[:1]
    print(f"== reduced evaluation (issue 15): half-sine pulse {d * 1e3:.1f} ms, {n_ins} inserts, {rpm:g} rpm, "
          "tolerance 1e-6; CPU ms per row (batch: 64 rows; full exact on 4 rows above 300 modes)")
    print(f"{'elements':>8} {'motion':>9} {'modes':>5} {'kept':>4} {'full 1':>9} {'full B':>9} {'red 1':>8} "
          f"{'red B':>8} {'grad B/val B':>12} {'check s':>7} {'max rel err':>11}")
    peak = {}
    for ne in (16, 64, 128, 256, 512):
        string = bitlab.thesis_drillstring(ne)
        for mode in ("lateral", "axial", "torsional"):
            mod = string.modal(mode)
            t0 = time.perf_counter()
            red = SteadyEnergy(mod, 0.01, Excitation(pulse_s=d), 1e-6)
            m = red.modes_kept(rpm, n_ins)
            t_check = time.perf_counter() - t0
            e_red = red.with_modes(m)
            big = mod.n_modes > 300
            tracemalloc.start()
            full = SteadyEnergy(mod, 0.01, Excitation(pulse_s=d))
            fb = batch[:4] if big else batch
            v_full = full.rms_batch(fb, rpm, validate=False)
            peak[(ne, mode)] = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            t_full1 = _time(lambda: full.rms_batch(row, rpm, validate=False), 2.0, 10)
            t_fullb = _time(lambda: full.rms_batch(fb, rpm, validate=False), 2.0, 5) / len(fb)
            t_red1 = _time(lambda: e_red.rms_batch(row, rpm, validate=False))
            t_redb = _time(lambda: e_red.rms_batch(batch, rpm, validate=False)) / len(batch)
            t_redg = _time(lambda: e_red.rms_and_gradient(batch, rpm)) / len(batch)
            err = float(np.max(np.abs(e_red.rms_batch(fb, rpm, validate=False) / v_full - 1)))
            print(f"{ne:>8} {mode:>9} {mod.n_modes:>5} {m:>4} {t_full1 * 1e3:>9.3f} {t_fullb * 1e3:>9.3f} "
                  f"{t_red1 * 1e3:>8.3f} {t_redb * 1e3:>8.3f} {t_redg / t_redb:>12.2f} {t_check:>7.2f} {err:>11.1e}")
            del full
    (ne, mode), b = max(peak.items(), key=lambda kv: kv[1])
    print(f"peak memory of the largest evaluation (full exact, {ne} elements {mode}, construction + 4 rows): "
          f"{b / 2**20:.0f} MiB (limit 2048 MiB)")
    print("targets: reduced 512-element lateral <= 1 ms per row batched at <= 1e-6; gradient <= 2 x value")


def _chapter6_cases():
    from bitlab.thesis.chapter6 import cases
    return cases()


#: The evaluation grid of the cost target: bit speeds (rpm) and contact durations (s).
GRID_RPMS = (40.0, 60.0, 90.0, 130.0, 200.0)
GRID_DURATIONS_S = (0.003, 0.005, 0.010, 0.020, 0.040)


def bench_grid(elements=None):
    """Evaluation cost of the physical model on the grid speeds x durations x motions, against the thesis model.

    Per cell: 20 inserts, 64 rows batched (the even row and 63 random rows), the reduced evaluation at
    tolerance 1e-6 (the modes it keeps chosen by its own check), CPU ms per row; the ratio to the thesis model
    (16 elements, point impulses, total energy) at the same speed and motion, measured in this run; the
    gradient's cost over the value's; the largest relative error against the exact evaluation on every mode
    (4 of the rows, the even row first, whose vibration energy can be far below its static energy); the peak
    memory of one exact evaluation. Targets: <= 3 x the thesis model and <= 1 ms a
    row; the gradient <= 2 x the value.

    Parameters
    ----------
    elements : int, optional
        One mesh for every motion (default: the physical model's, ``PHYSICAL_ELEMENTS``).
    """
    import tracemalloc

    from bitlab.vibration.physical import physical_model

    rng = np.random.default_rng(1)
    batch = np.concatenate([even_row(20)[None, :], np.sort(rng.uniform(0, 360, (63, 20)), axis=1)])
    batch -= batch[:, :1]
    thesis = bitlab.thesis_drillstring()
    print(f"== evaluation grid: physical model{'' if elements is None else f' on {elements} elements'}, 20 inserts, "
          "64 rows batched, tolerance 1e-6; CPU ms per row; x = ratio to the thesis model (point impulse) in this run")
    print(f"{'motion':>9} {'elem':>4} {'rpm':>4} {'ms':>4} {'modes':>5} {'kept':>4} {'thesis':>7} {'reduced':>8} "
          f"{'x':>6} {'grad/val':>8} {'check s':>7} {'rel err':>8} {'MiB':>5}")
    cells = []
    for motion in ("lateral", "axial", "torsional"):
        base_model = energy_model(thesis, motion, 0.01)
        for rpm in GRID_RPMS:
            t_thesis = _time(lambda: base_model.rms_batch(batch, rpm, validate=False)) / len(batch)
            for d in GRID_DURATIONS_S:
                pm = physical_model(elements=elements, pulse_s=d)
                t0 = time.perf_counter()
                engine = pm.energy_model(motion, tolerance=1e-6)
                kept = engine.modes_kept(rpm, 20)
                t_check = time.perf_counter() - t0
                red = engine.with_modes(kept)
                t_red = _time(lambda: red.rms_batch(batch, rpm, validate=False)) / len(batch)
                t_grad = _time(lambda: red.rms_and_gradient(batch, rpm)) / len(batch)
                full = engine.with_modes(engine.n)
                tracemalloc.start()              # the peak of one exact evaluation, its construction included
                full.rms_batch(batch[1:2], rpm, validate=False)
                peak = tracemalloc.get_traced_memory()[1]
                tracemalloc.stop()
                exact = full.rms_batch(batch[:4], rpm, validate=False)
                err = float(np.max(np.abs(red.rms_batch(batch[:4], rpm, validate=False) / exact - 1.0)))
                cells.append((t_red / t_thesis, t_red, t_grad / t_red))
                print(f"{motion:>9} {pm.mesh(motion):>4} {rpm:>4.0f} {d * 1e3:>4.0f} {engine.n:>5} {kept:>4} "
                      f"{t_thesis * 1e3:>7.3f} {t_red * 1e3:>8.3f} {t_red / t_thesis:>6.1f} {t_grad / t_red:>8.2f} "
                      f"{t_check:>7.2f} {err:>8.1e} {peak / 2**20:>5.0f}", flush=True)
    ratio, ms, grad = (np.array(c) for c in zip(*cells))
    print(f"cells meeting <= 3 x the thesis model: {np.sum(ratio <= 3.0)} of {len(cells)}; <= 1 ms a row: "
          f"{np.sum(ms <= 1e-3)} of {len(cells)}; both: {np.sum((ratio <= 3.0) & (ms <= 1e-3))}; gradient <= 2 x the "
          f"value: {np.sum(grad <= 2.0)} of {len(cells)}")
    print(f"ratio to the thesis model: median {np.median(ratio):.1f} x, worst {ratio.max():.1f} x; ms a row: median "
          f"{np.median(ms) * 1e3:.2f}, worst {ms.max() * 1e3:.2f}")


def bench_sweep_overhead():
    """A papermill sweep of notebook 05a (quick differential evolution, 6 speeds, one worker) against the same
    six runs' own computation in this process: what a run costs beyond its computation, fresh kernels kept."""
    import tempfile
    from pathlib import Path

    import matplotlib
    matplotlib.use("agg")
    import matplotlib.pyplot as plt

    from bitlab.runs import single_run, sweep
    from bitlab.runs.parameters import optimisation_parameters
    from bitlab.tables import show

    rpms = [60, 75, 90, 110, 130, 150]
    fixed = {"method": "de", "budget": "quick"}
    string = bitlab.thesis_drillstring()

    from IPython.core.pylabtools import print_figure

    def direct(rpm, outputs: bool, folder):
        """Notebook 05a's cells at ``rpm``; with ``outputs``, their outputs rendered as the kernel renders them
        (each table's HTML and text, the figure's PNG as the inline backend draws it, the run's record)."""
        params = optimisation_parameters(motion="axial", n_inserts=20, rpm=rpm, **fixed)
        opt = single_run.optimise(string, params)
        cross = single_run.cross_speed_change(string, params, opt)
        tables = [show(single_run.optimum_table(params, opt)), show(single_run.cross_speed_table(params, cross))]
        fig = single_run.run_figure(string, params, opt)
        if outputs:
            print_figure(fig, "png", bbox_inches="tight")
            single_run.save_run(str(folder), params, opt, cross, time.time())
            tables.append(show(single_run.run_table(params), formats={"value": "raw"}))
            for table in tables:
                table._repr_html_(), repr(table)
        else:
            fig.canvas.draw()
        plt.close(fig)

    def computation(outputs: bool) -> float:
        with tempfile.TemporaryDirectory() as folder:
            direct(rpms[0], outputs, folder)           # imports and caches, as a warm kernel has them
            t0 = time.perf_counter()
            for rpm in rpms:
                direct(rpm, outputs, folder)
            return (time.perf_counter() - t0) / len(rpms)

    bare, own = computation(False), computation(True)
    from bitlab.runs.warm_kernels import overhead_line

    def swept(fork: str):
        """Seconds a run of the sweep, and its report, with warm kernels forked ("1") or started ("0")."""
        old = os.environ.get("BITLAB_SWEEP_FORK")
        os.environ["BITLAB_SWEEP_FORK"] = fork
        try:
            with tempfile.TemporaryDirectory() as tmp:
                t0 = time.perf_counter()
                s = sweep.sweep_notebook("05a", {"rpm": rpms}, fixed, workers=1, out=Path(tmp), progress=False)
                wall = (time.perf_counter() - t0) / len(rpms)
        finally:
            if old is None:
                del os.environ["BITLAB_SWEEP_FORK"]
            else:
                os.environ["BITLAB_SWEEP_FORK"] = old
        assert s.ok == len(rpms), (s.ok, s.failed)
        return wall, overhead_line(s.timings)

    started, started_line = swept("0")
    wall, line = swept("1")
    print("== sweep overhead: notebook 05a, method de, budget quick, axial 20 inserts, 6 speeds, 1 worker")
    print(f"the runs' own computation in this process {own:.2f} s a run (the cells with their outputs rendered; "
          f"{bare:.2f} s without the figure's PNG, the tables' HTML and the record); the sweep {wall:.2f} s a run; "
          f"beyond the computation {wall - own:.2f} s a run (target <= 1 s, fresh kernels kept)")
    print(f"the sweep's own report: {line}")
    print(f"baseline, warm kernels started, not forked (BITLAB_SWEEP_FORK=0): {started:.2f} s a run, beyond the "
          f"computation {started - own:.2f} s; forked/started {wall / started:.2f}")
    print(f"its report: {started_line}")


def bench_long_workers():
    """Issue 23: the long search (budget "long") in one process and in two (its descents and kicks), on the
    thesis model: wall time, the ratio, and whether the two give the same row, energy and evaluation count."""
    from bitlab.thesis.chapter6 import cases as chapter6_cases
    string = bitlab.thesis_drillstring()
    named = [("lateral", 6, (75.0,), "lateral 6 @ 75 (issue 23's named case)")]
    slowest = [c for c in chapter6_cases() if c.motion == "lateral" and c.n_inserts == 20 and len(c.rpms) > 1]
    named += [(c.motion, c.n_inserts, tuple(c.rpms), f"{c.label} (the slowest stored long search)") for c in slowest]
    named += [("axial", 20, (90.0,), "axial 20 @ 90")]
    print("== long search, seed 0, workers 1 against 2 (thesis model)")
    for motion, n, rpms, label in named:
        runs = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            r = bitlab.optimise_row(string, motion, n, list(rpms), budget="long", workers=workers, announce_cost=False)
            runs[workers] = (r, time.perf_counter() - t0)
        (a, t1), (b, t2) = runs[1], runs[2]
        same = bool(np.array_equal(a.angles_deg, b.angles_deg) and a.energy_j == b.energy_j
                    and a.evaluations == b.evaluations)
        print(f"{label}: {a.reduction_pct:.3f} %, {t1:.1f} s in one process, {t2:.1f} s in two, "
              f"{t1 / t2:.2f}x; same row, energy and evaluations: {same}")


SECTIONS = {"energy": bench_energy, "pulse": bench_pulse, "reduced": bench_reduced, "grid": bench_grid,
            "grid512": lambda: bench_grid(512), "physical": bench_physical,
            "converged": lambda: bench_converged(_chapter6_cases(), bench_chapter6()),
            "sweep": bench_sweep, "sweep-overhead": bench_sweep_overhead, "explore": bench_explore,
            "long-workers": bench_long_workers}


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
