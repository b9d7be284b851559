"""A plan plotted with matplotlib: desired and planned world position, and the planned lean.
matplotlib is optional (`pip install matplotlib`); without it the example prints the numbers
and says so.

    python examples/python/plot_plan.py [OUT.png]
"""

import sys

import numpy as np

import shapeplan

plan = shapeplan.plan(system="ballbot", trajectory=shapeplan.bezier43())  # Eq. 37, 10 s
print(plan)

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed (pip install matplotlib): no figure, the numbers only")
    print("peak lean (deg):", {n: round(float(v), 2) for n, v in zip(plan.shapes, plan.peak_shape_deg)})
    sys.exit(0)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
ax1.plot(plan.world_desired[:, 0], plan.world_desired[:, 1], "--", label="desired")
ax1.plot(plan.world[:, 0], plan.world[:, 1], label="planned")
ax1.set(xlabel="x (m)", ylabel="y (m)", title="world position", aspect="equal")
ax1.legend()
for i, name in enumerate(plan.shapes):
    ax2.plot(plan.t, np.degrees(plan.qs[:, i]), label=name)
ax2.set(xlabel="t (s)", ylabel="deg", title="planned lean")
ax2.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "plan.png"
fig.tight_layout()
fig.savefig(out)
print("wrote", out)
