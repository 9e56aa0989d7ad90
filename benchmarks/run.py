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
from bitlab.energy import energy_model
from bitlab.excitation import even_row
from bitlab.reference import rms_lsim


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
    exact = model.rms(row, rpm)
    build = model.build_up(row, rpm, revolutions=3000)
    revs = build.revolutions_to_within(1e-3)
    # the largest time step whose discretisation error is below 0.05 % (half the budget)
    probe = 30
    dt = 2e-4
    while True:
        _, per = rms_lsim(string.modal("lateral"), row, rpm, dt=dt, revolutions=probe)
        if abs(per[-1] / build.rms[probe - 1] - 1) < 5e-4:
            break
        dt /= 2
    t0 = time.perf_counter()
    lsim_rms, _ = rms_lsim(string.modal("lateral"), row, rpm, dt=dt, revolutions=revs)
    t_lsim = time.perf_counter() - t0
    print("== energy (issue 3): lateral thesis model, 30 modes, 20-insert even row, 150 rpm")
    print(f"energy_rms (public call, validated)     median {t_single * 1e3:8.3f} ms   (target <= 0.5 ms)")
    print(f"PeriodicEnergy.rms_batch, one row       median {t_core * 1e3:8.3f} ms")
    print(f"PeriodicEnergy.rms_batch, 1000-row batch       {t_batch * 1e3:8.4f} ms per row")
    print(f"lsim baseline: dt = {dt:.3g} s, {revs} revolutions ({revs * 0.2:.0f} s simulated) to reach 0.1 %: "
          f"{t_lsim:.2f} s, RMS error {abs(lsim_rms / exact - 1):.2e}")
    print(f"speed-up closed form vs lsim: {t_lsim / t_single:,.0f} x (public call), "
          f"{t_lsim / t_core:,.0f} x (core)   (target >= 10,000 x)")


SECTIONS = {"energy": bench_energy}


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
