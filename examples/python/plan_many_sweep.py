"""A grid of problems, two ways: `shapeplan.sweep` (the CLI's `shapeplan sweep`, its rows as
numpy columns) over the body mass and the duration of the ballbot's 2 m line, and `plan_many`
(any list of problems, planned in parallel on the Rust side) for a grid a sweep's settings do
not cover, here two lines of different directions.

    python examples/python/plan_many_sweep.py [OUT_DIR]

With OUT_DIR, the sweep's sweep.csv and sweep.svg are written there: the bytes of
`shapeplan sweep --vary m_b=40,51.66,60 --vary duration=4,5,6,8,10 --out OUT_DIR` (but the
measured planning times).
"""

import sys

import numpy as np

import shapeplan

out = sys.argv[1] if len(sys.argv) > 1 else None
sw = shapeplan.sweep(vary=["m_b=40,51.66,60", "duration=4,5,6,8,10"], out=out)
c = sw.columns()
print(f"{'m_b (kg)':>9} {'T (s)':>6} {'RMSE (m)':>9} {'peak lean (deg)':>16} feasible")
for m, d, e, lean, ok in zip(c["vary_m_b"], c["vary_duration"], c["rmse_world_m"],
                             c["peak_lean_deg"], c["feasible"]):
    print(f"{m:9.2f} {d:6.1f} {e:9.4f} {lean:16.2f} {ok}")
refused = c["status"] == "error"
print(f"{refused.sum()} of {len(sw)} points not planned; the shortest planned duration: "
      f"{np.nanmin(np.where(refused, np.nan, c['vary_duration']))} s")

plans = shapeplan.plan_many([{"trajectory": shapeplan.line(to, 6.0)}
                             for to in ([2.0, 0.0], [0.0, 2.0], [1.414, 1.414])])
print("2 m in 6 s along x, y and the diagonal: RMSE",
      ", ".join(f"{p.rmse_world:.4f}" for p in plans), "m")
