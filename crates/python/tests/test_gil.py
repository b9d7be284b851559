"""Every solve releases the GIL (two threads plan at once; Python keeps running while one
plans) and Ctrl-C interrupts a long call."""

import _thread
import threading
import time

import pytest

import shapeplan

# Long enough to time, short enough for CI, and below the planner's own parallel threshold
# (planner::PARALLEL_MIN_WORK: 1001 samples of the ballbot stay on one core), so that two
# threads can only overlap if the GIL is released.
HEAVY = {"system": "ballbot", "trajectory": shapeplan.line([2.0], 10.0)}
REPEAT = 100


def heavy():
    for _ in range(REPEAT):
        shapeplan.plan(HEAVY)


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def test_python_runs_while_a_solve_runs():
    # One long plan (about 50 ms; the planner may use both cores, that does not matter here).
    long = {"system": "ballbot-arms", "trajectory": shapeplan.line([2.0], 8.0),
            "planner": {"dt": 0.002}}
    one = min(timed(lambda: shapeplan.plan(long)) for _ in range(3))
    done = threading.Event()

    def work():
        shapeplan.plan(long)
        done.set()

    stamps = [time.perf_counter()]
    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
    th.join()
    # With the GIL held during the solve this loop would stop for the whole plan.
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    assert len(stamps) > 100 and max(gaps) < one / 2, (len(stamps), max(gaps), one)


def test_two_threads_finish_in_well_under_twice_one():
    heavy()  # warm up
    best, machine = None, None
    for _ in range(5):  # the machine is shared: take the best of five
        one = min(timed(heavy) for _ in range(2))
        threads = [threading.Thread(target=heavy) for _ in range(2)]

        def both():
            for t in threads:
                t.start()
            for t in threads:
                t.join()

        ratio = timed(both) / one
        best = ratio if best is None else min(best, ratio)
        # What the machine allows at this moment, without Python: twice the plans on rayon's
        # two threads against the plans one after another.
        rust = timed(lambda: shapeplan.plan_many([HEAVY] * (2 * REPEAT))) / timed(heavy)
        machine = rust if machine is None else min(machine, rust)
        if best < 1.6:
            break
    if best >= 1.6 and machine >= 1.5:
        # Other processes hold the cores (a shared machine): even Rust alone cannot run two
        # plans at once, so the timing proves nothing either way;
        # test_python_runs_while_a_solve_runs still shows the GIL released.
        pytest.skip(f"machine busy: two threads {best:.2f}x one, Rust alone {machine:.2f}x")
    assert best < 1.6, f"two concurrent plans took {best:.2f}x one (Rust alone {machine:.2f}x)"


def test_ctrl_c_interrupts_a_long_call():
    problems = [shapeplan.Problem(HEAVY)] * 5000  # seconds of planning
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        shapeplan.plan_many(problems)
    elapsed = time.perf_counter() - t
    timer.cancel()
    assert elapsed < 1.5, elapsed
    # The module is still usable afterwards.
    assert shapeplan.plan(system="cart-pole").status == "converged"
