"""Shape sensing: a routed two-section tendon arm hanging from the ceiling, watched by a motion tracker
at 100 Hz (0.2 mm and 0.2 degrees of noise, in the tracker's own frame) while it bends through 270
degrees. Each frame is read back as the arm's motor pulls with Arm.estimate_shape, the last estimate
starting the next. Left: the arm as it was and as it was read, at five instants. Right: each bending
vector's error in the standard deviations the estimate reports, against the +-3 sigma band.

    .venv/bin/python3 python/examples/shape_sensing.py out/python_sensing.png
"""

import math
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk
from modalkin import plot
from modalkin.transforms import rigid, rotation


def main(path):
    section = mk.TendonPairsParameters(length=0.18, radius=0.008, max_pull=0.04)
    base = rigid([math.pi, 0, 0], [0.4, -0.1, 2.2])  # hung from the ceiling, z down
    arm = mk.Arm([section] * 2, [rigid([0, 0, 0.5], [0, 0, 0]), np.eye(4)], base, model="exact", routed=True)
    world_from_tracker = rigid([0.1, -0.2, 1.9], [1.5, 0.8, 0.0])  # the tracker's frame, calibrated
    tracker_from_world = np.linalg.inv(world_from_tracker)

    rng = np.random.default_rng(7)
    steps, sigma_p, sigma_r = 150, 2e-4, math.radians(0.2)
    truth_q, read_q, z = [], [], []
    estimate, seconds = None, []
    for step in range(steps):
        t = step / (steps - 1)
        bend = 0.05 + t * (1.5 * math.pi - 0.05)
        phi = np.array([0.7, 2.8]) + 0.3 * t
        b = bend * np.stack([np.cos(phi), np.sin(phi)], axis=1)
        mu = arm.motor_joints(section.radius * b.reshape(-1))
        frames = []
        for k in (1, 2):  # what the tracker reports: each tip's frame, with noise, in its own frame
            T = tracker_from_world @ arm.pose(mu, float(k), mk.JointFrame.before_offset)
            T[:3, 3] += rng.normal(scale=sigma_p, size=3)
            T[:3, :3] = T[:3, :3] @ rotation(rng.normal(scale=sigma_r, size=3))
            frames.append(T)
        start = time.perf_counter()
        estimate = arm.estimate_shape(np.array(frames), world_from_tracker=world_from_tracker, previous=estimate)
        seconds.append(time.perf_counter() - start)
        truth_q.append(mu)
        read_q.append(estimate.q)
        z.append((estimate.b - b) / estimate.b_sigma)
    z = np.array(z)

    fig = plt.figure(figsize=(12, 5.5), layout="constrained")
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    shown = np.linspace(0, steps - 1, 5).astype(int)
    plot.backbone(arm, np.array(truth_q)[shown], ax=ax3d, colors=["0.6"], alpha=0.35)
    plot.backbone(arm, np.array(read_q)[shown], ax=ax3d, radius=0.003, alpha=0.9, tip_frame=True)
    ax3d.set_title("grey: the arm; coloured: as read from the tracker (5 of 150 frames)")
    ax = fig.add_subplot(1, 2, 2)
    degrees = np.degrees(np.linspace(0.05, 1.5 * math.pi, steps))
    for k in range(2):
        for c, name in enumerate(("bx", "by")):
            ax.plot(degrees, z[:, k, c], ".", markersize=3, label=f"section {k + 1} {name}")
    ax.axhspan(-3, 3, color="0.9", zorder=0)
    ax.set_xlabel("bend of each section, degrees")
    ax.set_ylabel("error of b / its reported sigma")
    ax.set_ylim(-6, 6)
    ax.legend(loc="upper left", ncol=2, fontsize=8)
    rms = math.sqrt(float(np.mean(z**2)))
    ax.set_title(f"b errors: RMS {rms:.2f} sigma, worst {np.max(np.abs(z)):.2f} sigma")
    fractions = [plot.drawn_fraction(ax3d), plot.drawn_fraction(ax)]
    fig.savefig(path, dpi=100)
    print(f"{steps}/{steps} frames read ok; b error RMS {rms:.3f} sigma, worst {np.max(np.abs(z)):.2f} sigma, "
          f"{np.mean(np.abs(z) > 3):.1%} beyond 3 sigma; median {1e6 * np.median(seconds):.0f} us per estimate -> "
          f"{path}")
    return 0 if min(fractions) > 0.01 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "python_sensing.png"))
