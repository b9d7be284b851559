"""A small Monte Carlo robustness study from Python (docs/montecarlo.md): 8 seeded trials of a
1 m line in 4 s on the cart-pole, each with a random plant mismatch, push, noise and offset, under
the four control architectures on the same trials; the survival and final-error summary per
architecture, and the final error against the push from the per-trial numpy columns.

    python examples/python/montecarlo_study.py [OUT_DIR]

With OUT_DIR, the CLI's files (summary.json, trials.csv, figures, ...) are written there, the
same bytes as `shapeplan montecarlo --scenario FILE --trials 8 --push-max 5 --out OUT_DIR`
for a scenario file holding the same problem.
"""

import sys

import numpy as np

import shapeplan

problem = {"system": "cart-pole", "trajectory": shapeplan.line([1.0], 4.0)}
out = sys.argv[1] if len(sys.argv) > 1 else None
mc = shapeplan.montecarlo(problem, trials=8, seed=1, push_max=5.0, out=out)

print(f"{'architecture':<17} {'success':>8} {'final p50 (cm)':>15} {'final p95 (cm)':>15}")
for s in mc.summary:
    q = s["metrics"]["final_error_m"]
    cm = (lambda k: f"{100 * q[k]:15.2f}") if q else (lambda k: f"{'-':>15}")
    print(f"{s['architecture']:<17} {100 * s['success_rate']:7.1f}% {cm('median')} {cm('p95')}")

fig4 = mc.columns("fig4")
strong = fig4["push_n"] > np.median(fig4["push_n"])
print(f"fig4 mean final error: {100 * fig4['final_error_m'][~strong].mean():.2f} cm for the "
      f"weaker half of the pushes, {100 * fig4['final_error_m'][strong].mean():.2f} cm for the "
      "stronger half")
