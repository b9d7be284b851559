"""Table II's planner column (docs/results/table2.md) in a few lines: the 2 m line in 5 s
planned on each system of the table, with the time (median of 5) and the RMSE next to the
paper's.

    python examples/python/table2_planner.py
"""

import statistics
import time

import shapeplan

# The paper's planner columns (Table II): time (s), RMSE (m).
PAPER = {"cart-pole": (0.482, 0.0211), "planar-ballbot": (0.485, 0.0391),
         "ballbot": (0.991, 0.0478), "ballbot-arms": (13.318, 0.0462)}

print(f"{'system':16} {'planner (s)':>12} {'RMSE (m)':>9} {'paper (s)':>10} {'paper RMSE':>11}")
for name, (paper_s, paper_rmse) in PAPER.items():
    problem = shapeplan.Problem(system=name)  # Table II's problem on this system
    times = []
    for _ in range(5):
        t = time.perf_counter()
        plan = problem.plan()
        times.append(time.perf_counter() - t)
    print(f"{name:16} {statistics.median(times):12.5f} {plan.rmse_world:9.4f} "
          f"{paper_s:10.3f} {paper_rmse:11.4f}")
