"""The prototype tracking the paper's spiral (section 5.3, Figure 17) by position IK, warm-started from
point to point, drawn with modalkin.plot: the arm's backbone every few points, the target and the tip.

    .venv/bin/python3 python/examples/spiral_tracking.py out/python_spiral.png
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk
from modalkin import paper, plot


def main(path):
    arm = mk.prototype_arm(model="msf11")
    targets = paper.spiral(100)
    q = np.random.default_rng(18).uniform(arm.lower_limits, arm.upper_limits)
    solved, times, converged = [], [], 0
    for target in targets:
        started = time.perf_counter()
        r = mk.solve_position(arm, target, q)  # warm start: the previous point's answer
        times.append(time.perf_counter() - started)
        q = r.q
        converged += r.ok
        solved.append(q)
    tips = arm.pose(np.array(solved))[:, :3, 3]

    fig = plt.figure(figsize=(7, 6))
    ax = plot.solve_path(arm, np.array(solved), targets=targets, ax=fig.add_subplot(projection="3d"), shapes=10)
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)", title="The prototype tracking the spiral (msf11 position IK)")
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    error = np.linalg.norm(tips - targets, axis=1).max()
    print(f"{converged}/{len(targets)} converged, largest error {error:.1e} m, "
          f"median solve {1e6 * np.median(times):.1f} us (Python call included) -> {path}")
    return 0 if converged == len(targets) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "python_spiral.png"))
