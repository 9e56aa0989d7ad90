"""bitlab's one process pool (:mod:`bitlab.pool`, pebble): order, failures, a killed worker, SIGTERM, interrupts.

Real processes and real signals, sent by PID; every task is tiny, so the file takes seconds.
"""
import multiprocessing as mp
import os
import signal
import sys
import time
from pathlib import Path

import pebble
import pytest

from bitlab.pool import map_in_processes, process_pool
from bitlab.runs.executors import ProcessExecutor

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc, uses fork")
_STATE = {}


def square(x):
    return x * x, os.getpid()


def fail_on_three(x):
    if x == 3:
        raise ValueError("x = 3 is refused")
    return x


def set_offset(k):
    _STATE["offset"] = k


def shifted(x):
    return x + _STATE["offset"]


def hang_then_note(folder):
    """Note our PID, sleep until stopped; the finally block notes that the clean-up ran."""
    d = Path(folder)
    (d / "pid").write_text(str(os.getpid()))
    try:
        time.sleep(60)
    finally:
        (d / "cleaned").write_text("yes")


def pool_children():
    return [p for p in mp.active_children() if p.name == "pebble_pool_worker"]


def alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except OSError:
        return False


def wait_for(predicate, timeout=20.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if predicate():
            return time.monotonic() - t0
        time.sleep(0.02)
    raise AssertionError(f"condition not met within {timeout} s")


def test_map_gives_the_serial_results_in_order_from_other_processes():
    out = map_in_processes(square, range(7), workers=2)
    assert [v for v, _ in out] == [x * x for x in range(7)]
    pids = {p for _, p in out}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2
    assert map_in_processes(shifted, [1, 2], workers=2, initializer=set_offset, initargs=(10,)) == [11, 12]
    assert map_in_processes(square, [], workers=2) == [] and pool_children() == []


def test_a_failing_task_raises_its_own_error_and_stops_the_pool():
    with pytest.raises(ValueError, match="x = 3 is refused"):
        map_in_processes(fail_on_three, [1, 2, 3, 4], workers=2)
    assert pool_children() == []


@pytest.mark.parametrize("workers", [0, -1, 1.5, True])
def test_bad_worker_count_is_refused_by_name(workers):
    with pytest.raises(ValueError, match=rf"workers = {workers!r}; allowed: an integer >= 1"):
        process_pool(workers)


def test_a_killed_worker_fails_its_task_only_and_is_replaced(tmp_path):
    with process_pool(2) as pool:
        hung = pool.schedule(hang_then_note, args=(str(tmp_path),))
        wait_for(lambda: (tmp_path / "pid").exists() and (tmp_path / "pid").read_text())
        pid = int((tmp_path / "pid").read_text())
        os.kill(pid, signal.SIGKILL)
        with pytest.raises(pebble.ProcessExpired) as exc:
            hung.result(timeout=20)
        assert exc.value.pid == pid and exc.value.exitcode == -signal.SIGKILL
        later = [pool.schedule(square, args=(x,)) for x in (5, 6, 7)]
        assert [f.result(timeout=20)[0] for f in later] == [25, 36, 49]
        assert pid not in {f.result()[1] for f in later}
    assert not (tmp_path / "cleaned").exists()          # SIGKILL: no clean-up could run
    assert pool_children() == []


def test_leaving_the_block_by_an_interrupt_stops_busy_workers_and_their_clean_up_runs(tmp_path):
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        with process_pool(2) as pool:
            pool.schedule(hang_then_note, args=(str(tmp_path),))
            pool.schedule(square, args=(3,))               # a quick task beside it: not waited for either
            wait_for(lambda: (tmp_path / "pid").exists() and (tmp_path / "pid").read_text())
            raise KeyboardInterrupt                        # as Ctrl-C in the parent
    seconds = time.monotonic() - t0
    assert seconds < 10                                    # not the task's 60 s: stopped, not waited for
    assert (tmp_path / "cleaned").read_text() == "yes"     # SIGTERM ran the task's finally block
    assert not alive(int((tmp_path / "pid").read_text()))
    assert pool_children() == []


def run(arg):
    """A sweep's run function: ``("hang", folder)`` hangs, ``"bad"`` returns a lock (unpicklable), else squares."""
    if isinstance(arg, tuple):
        return hang_then_note(arg[1])
    if arg == "bad":
        import threading
        return threading.Lock()
    if arg == 13:
        raise ValueError("13 is unlucky")
    return square(arg)


def drain(ex, timeout=30.0) -> dict:
    out, t0 = {}, time.monotonic()
    while ex.busy and time.monotonic() - t0 < timeout:
        out.update({key: (ok, value) for key, ok, value in ex.poll(0.2)})
    return out


@pytest.mark.parametrize("settle", [True, False], ids=["pool-broken-before-submit", "runs-given-to-a-broken-pool"])
def test_the_sweeps_executor_reports_failures_as_data_and_survives_its_idle_workers_death(settle):
    """Idle workers all killed: pebble breaks the pool (its next ``schedule`` refuses, or the runs just given fail
    with BrokenProcessPool); the executor gives the runs to a new pool, so they succeed."""
    ex = ProcessExecutor(2, run)
    try:
        for key, arg in enumerate([3, 13]):
            ex.submit(key, arg)
        first = drain(ex)
        assert first[0][0] and first[0][1][0] == 9 and first[1] == (False, "ValueError: 13 is unlucky")
        ex.submit(2, "bad")
        bad = drain(ex)[2]
        assert not bad[0] and bad[1].startswith("the run's result could not be sent back: TypeError")
        idle = {first[0][1][1], *(p.pid for p in pool_children())}
        for pid in idle:                                     # every idle worker, as an out-of-memory killer might
            os.kill(pid, signal.SIGKILL)
        if settle:
            wait_for(lambda: not any(alive(p) for p in idle))
            time.sleep(0.3)                                  # pebble has seen it (it looks every 0.1 s)
        for key, arg in ((3, 4), (4, 5)):
            ex.submit(key, arg)
        later = drain(ex)
        assert [later[k][1][0] for k in (3, 4)] == [16, 25] and later[3][0] and later[4][0]
        assert not idle & {later[k][1][1] for k in (3, 4)}
    finally:
        ex.shutdown()
    assert pool_children() == []


def test_terminate_stops_the_runs_in_flight_after_their_clean_up(tmp_path):
    ex = ProcessExecutor(2, run)
    try:
        ex.submit("a", ("hang", str(tmp_path)))
        wait_for(lambda: (tmp_path / "pid").exists() and (tmp_path / "pid").read_text())
        t0 = time.monotonic()
        stopped = ex.terminate()
        assert time.monotonic() - t0 < 10 and ex.busy == 0
        assert stopped == [("a", False, "interrupted: the run was stopped by a second interrupt (SIGINT) to the sweep")]
        assert (tmp_path / "cleaned").read_text() == "yes" and not alive(int((tmp_path / "pid").read_text()))
        ex.submit("b", 6)                                    # the executor goes on with new workers
        assert drain(ex)["b"][1][0] == 36
    finally:
        ex.shutdown()
        ex.shutdown()                                        # twice, as the sweep's loop and its exit stack do
    assert pool_children() == []
