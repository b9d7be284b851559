#!/usr/bin/env python3
"""Writes corridor.pgm, the occupancy image of corridor.yaml (a ROS map_server map): a
10 m x 3 m corridor at 5 cm with a doorway pillar on each side halfway. Run from this folder:
    python3 corridor.py
"""

W, H, R = 200, 60, 0.05  # cells, m per cell

def occupied(i, j):
    x, y = (i + 0.5) * R, (H - j - 0.5) * R  # image rows from the top
    if y < 0.1 or y > 2.9:  # the corridor's walls
        return True
    # Two pillars halfway narrow the corridor to 1.2 m.
    return 4.8 <= x <= 5.2 and (y < 0.9 or y > 2.1)

rows = [" ".join("0" if occupied(i, j) else "254" for i in range(W)) for j in range(H)]
with open("corridor.pgm", "w") as f:
    f.write(f"P2\n# corridor.py\n{W} {H}\n255\n" + "\n".join(rows) + "\n")
