"""The prototype tracking the paper's spiral (section 5.3, Figure 17) by position IK, warm-started from
point to point, drawn with matplotlib: the arm's backbone every few points, the target and the tip.

    .venv/bin/python3 python/examples/spiral_tracking.py out/python_spiral.png
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk
from modalkin import paper


def main(path):
    arm = mk.prototype_arm(model="msf11")
    targets = paper.spiral(100)
    q = np.random.default_rng(18).uniform(arm.lower_limits, arm.upper_limits)
    tips, shapes, times, converged = [], [], [], 0
    for k, target in enumerate(targets):
        started = time.perf_counter()
        r = mk.solve_position(arm, target, q)  # warm start: the previous point's answer
        times.append(time.perf_counter() - started)
        q = r.q
        converged += r.ok
        tips.append(arm.pose(q)[:3, 3])
        if k % 11 == 0 or k == len(targets) - 1:
            shapes.append(arm.backbone(q, 61)[:, :3, 3])
    tips = np.array(tips)

    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for shape in shapes:
        ax.plot(*shape.T, color="0.55", lw=2)
    ax.plot(*targets.T, "k.", ms=4, label="target (paper, section 5.3)")
    ax.plot(*tips.T, "C3", lw=2, label="tip (msf11 position IK)")
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)", title="The prototype tracking the spiral")
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    error = np.linalg.norm(tips - targets, axis=1).max()
    print(f"{converged}/{len(targets)} converged, largest error {error:.1e} m, "
          f"median solve {1e6 * np.median(times):.1f} us (Python call included) -> {path}")
    return 0 if converged == len(targets) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "python_spiral.png"))
