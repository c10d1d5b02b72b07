"""The prototype's workspace: 10^6 random actuator configurations through the batch pose, drawn as a
point cloud (side and top views), coloured by the bend of the tip.

    .venv/bin/python3 python/examples/workspace_cloud.py out/python_workspace.png [count]
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk


def main(path, count):
    arm = mk.prototype_arm(model="msf11")
    Q = np.random.default_rng(7).uniform(arm.lower_limits, arm.upper_limits, size=(count, arm.num_joints))
    started = time.perf_counter()
    T = arm.pose(Q, threads=0)  # (count, 4, 4), C++ batch on every core, the GIL released
    seconds = time.perf_counter() - started
    p, tilt = T[:, :3, 3], np.degrees(np.arccos(np.clip(T[:, 2, 2], -1, 1)))

    fig, (side, top) = plt.subplots(1, 2, figsize=(11, 5), layout="constrained")
    for ax, (i, j), name in ((side, (0, 2), "side (x-z)"), (top, (0, 1), "top (x-y)")):
        shown = ax.scatter(p[:, i], p[:, j], c=tilt, s=0.05, cmap="viridis", rasterized=True)
        ax.set(xlabel="xyz"[i] + " (m)", ylabel="xyz"[j] + " (m)", title=f"{name}, {count:,} configurations",
               aspect="equal")
    fig.colorbar(shown, ax=(side, top), label="tip tilt (degrees)")
    fig.savefig(path, dpi=110)
    print(f"{count:,} poses in {seconds * 1e3:.0f} ms ({seconds / count * 1e9:.0f} ns per configuration) -> {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "python_workspace.png",
                  int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000))
