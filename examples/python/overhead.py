"""The cost of calling the planner from Python (docs/python.md): medians of `Problem.plan()`
from Python (timeit, one call per repeat) and of the same Rust library call timed inside the
extension (`shapeplan._core._time_rust_plan`, no Python in its loop), interleaved in one run
on Table II's ballbot problem.

    python examples/python/overhead.py [ROUNDS]
"""

import statistics
import sys
import timeit

import shapeplan
from shapeplan import _core

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 20
problem = shapeplan.Problem()  # Table II: 2 m in 5 s on the ballbot (ijrr2014)
for _ in range(50):  # warm up both paths
    problem.plan()
_core._time_rust_plan(problem, 50)

py, rust = [], []
for _ in range(rounds):  # interleaved, so machine load hits both alike
    py += timeit.repeat(problem.plan, number=1, repeat=100)
    rust += _core._time_rust_plan(problem, 100)
mp, mr = statistics.median(py), statistics.median(rust)
print(f"python Problem.plan(): median {mp * 1e6:.1f} us over {len(py)} calls")
print(f"rust   Problem::plan : median {mr * 1e6:.1f} us over {len(rust)} calls")
print(f"ratio {mp / mr:.3f}")
