"""A loop over parameters with plan_many: the ballbot's RMSE and peak lean against the
duration of the 2 m line and the body mass, every plan in parallel on the Rust side.

    python examples/python/plan_many_sweep.py
"""

import shapeplan

durations = [4.0, 5.0, 6.0, 8.0, 10.0]
masses = [40.0, 51.66, 60.0]
grid = [(d, m) for m in masses for d in durations]
problems = [{"system": "ballbot", "set": {"m_b": m}, "trajectory": shapeplan.line([2.0], d)}
            for d, m in grid]
plans = shapeplan.plan_many(problems)

print(f"{'m_b (kg)':>9} {'T (s)':>6} {'RMSE (m)':>9} {'peak lean (deg)':>16} feasible")
for (d, m), p in zip(grid, plans):
    print(f"{m:9.2f} {d:6.1f} {p.rmse_world:9.4f} {p.peak_shape_deg.max():16.2f} {p.feasible}")
