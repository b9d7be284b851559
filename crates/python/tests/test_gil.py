"""Every solve releases the GIL (two threads plan at once; Python keeps running while one
plans) and Ctrl-C interrupts a long call."""

import _thread
import statistics
import signal
import threading
import time

import pytest

import shapeplan
from conftest import assert_python_runs_during

# Long enough to time, short enough for CI, and below the planner's own parallel threshold
# (planner::PARALLEL_MIN_WORK: 1001 samples of the ballbot stay on one core), so that two
# threads can only overlap if the GIL is released.
HEAVY = {"system": "ballbot", "trajectory": shapeplan.line([2.0], 10.0)}
PROBLEM = shapeplan.Problem(HEAVY)
REPEAT = 100


def heavy():
    for _ in range(REPEAT):
        PROBLEM.plan()


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def test_python_runs_while_a_solve_runs():
    # One long call (ten 50 ms plans; the planner may use both cores, that does not matter).
    long = shapeplan.Problem(system="ballbot-arms", trajectory=shapeplan.line([2.0], 8.0),
                             planner={"dt": 0.002})
    assert_python_runs_during(lambda: shapeplan.plan_many([long] * 10))


def both_threads():
    threads = [threading.Thread(target=heavy) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def test_two_threads_finish_in_well_under_twice_one():
    heavy()  # warm up
    # Medians of interleaved rounds: the machine is shared and its load changes by the second.
    ones, twos, rust_ones, rust_twos = [], [], [], []
    for _ in range(7):
        ones.append(timed(heavy))
        twos.append(timed(both_threads))
        # What the machine allows at this moment, without Python: the plans on rayon's two
        # threads, twice as many against as many.
        rust_ones.append(timed(lambda: shapeplan.plan_many([PROBLEM] * REPEAT)))
        rust_twos.append(timed(lambda: shapeplan.plan_many([PROBLEM] * (2 * REPEAT))))
    ratio = statistics.median(twos) / statistics.median(ones)
    machine = statistics.median(rust_twos) / statistics.median(rust_ones)
    if ratio >= 1.6 and machine >= 1.5:
        # Other processes hold the cores: even Rust alone cannot run two plans at once, so the
        # timing proves nothing either way; test_python_runs_while_a_solve_runs still shows
        # the GIL released.
        pytest.skip(f"machine busy: two threads {ratio:.2f}x one, Rust alone {machine:.2f}x")
    assert ratio < 1.6, f"two concurrent plans took {ratio:.2f}x one (Rust alone {machine:.2f}x)"


def test_ctrl_c_interrupts_a_long_call():
    problems = [shapeplan.Problem(HEAVY)] * 5000  # seconds of planning
    # Python installs its KeyboardInterrupt handler only when SIGINT is not ignored at start,
    # and a job started in the background (`cmd &`, nohup, some CI runners) inherits it
    # ignored: install the handler a terminal session has, for this test.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        shapeplan.plan_many(problems)
    elapsed = time.perf_counter() - t
    timer.cancel()
    signal.signal(signal.SIGINT, previous)
    assert elapsed < 1.5, elapsed
    # The module is still usable afterwards.
    assert shapeplan.plan(system="cart-pole").status == "converged"
