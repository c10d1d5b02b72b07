"""Calibration: a routed two-section tendon arm hung from the ceiling is built a little off its drawing
(lengths +3 % and -2 %, radii -4 % and +3 %, the base 3 mm and 2 degrees off, the joint offset 2 mm and
1.5 degrees, motor zeros of 1-1.5 mm). 200 random commands are sent to it and a motion tracker records
both tip frames (0.2 mm and 0.2 degrees of noise; 10 % of the second tip's frames are reflections,
5-30 mm off). Arm.calibrate fits the drawing's 16 parameters to the recording. Left: the tip error on
100 fresh commands, before and after. Right: each parameter's error in the standard errors the fit
reports, against the +-3 band.

    .venv/bin/python3 python/examples/calibrate_arm.py out/python_calibration.png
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


CEILING = rigid([math.pi, 0, 0], [0.1, -0.2, 1.5])
BASE_ERROR = (math.radians(2) * np.array([1, -1, 0.5]) / np.linalg.norm([1, -1, 0.5]), [0.003, -0.002, 0.001])
ZEROS = np.array([0.0015, -0.001, 0.0008, 0.0012])


def tendon_arm(truth):
    f = 1.0 if truth else 0.0
    sections = [
        mk.TendonPairsParameters(length=0.18 * (1 + 0.03 * f), radius=0.010 * (1 - 0.04 * f), max_pull=0.012),
        mk.TendonPairsParameters(length=0.16 * (1 - 0.02 * f), radius=0.008 * (1 + 0.03 * f), max_pull=0.008),
    ]
    offset = rigid([0, 0, math.pi / 6 + f * math.radians(1.5)], [0, 0, 0.01 + 0.002 * f])
    base = CEILING @ rigid(*BASE_ERROR) if truth else CEILING
    return mk.Arm(sections, [offset, np.eye(4)], base, model="exact", routed=True)


def true_values(truth):
    t = {"base." + a: v for a, v in zip("xyz", BASE_ERROR[1])}
    t.update({"base.r" + a: v for a, v in zip("xyz", BASE_ERROR[0])})
    for k, s in enumerate(truth.sections):
        t[f"section{k + 1}.length"], t[f"section{k + 1}.radius"] = s.length, s.radius
    t["offset1.z"], t["offset1.rz"] = 0.002, math.radians(1.5)
    t.update({f"zero.q{j + 1}": z for j, z in enumerate(ZEROS)})
    return t


def feasible(arm, count, rng):
    return arm.lower_limits + (arm.upper_limits - arm.lower_limits) * rng.random((count, arm.num_joints))


def main(path):
    nominal, truth = tendon_arm(False), tendon_arm(True)
    rng = np.random.default_rng(11)
    sigma_p, sigma_r = 2e-4, math.radians(0.2)
    Q = feasible(truth, 200, rng)
    frames = np.empty((len(Q), 2, 4, 4))
    for i, q in enumerate(Q):
        for k in range(2):
            T = truth.pose(q, float(k + 1), mk.JointFrame.before_offset)
            T[:3, 3] += rng.normal(scale=sigma_p, size=3)
            T[:3, :3] = T[:3, :3] @ rotation(rng.normal(scale=sigma_r, size=3))
            if k == 1 and i % 5 == 0:  # a reflection
                T[:3, 3] += rng.uniform(0.005, 0.03) * rotation(rng.normal(size=3))[:, 0]
            frames[i, k] = T
    commands = Q - ZEROS

    start = time.perf_counter()
    cal = nominal.calibrate(commands, frames)
    seconds = time.perf_counter() - start

    fresh = feasible(truth, 100, rng)
    true_tips = truth.pose(fresh)[:, :3, 3]
    before = np.linalg.norm(nominal.pose(fresh - ZEROS)[:, :3, 3] - true_tips, axis=1)
    after = np.linalg.norm(cal.arm.pose(cal.joints(fresh - ZEROS))[:, :3, 3] - true_tips, axis=1)
    table = true_values(truth)
    z = (cal.estimate - np.array([table[n] for n in cal.names])) / cal.standard_error

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5), layout="constrained")
    bins = np.logspace(-6, -1.3, 40)
    ax.hist(before, bins=bins, alpha=0.7, label=f"the drawing: RMS {1e3 * np.sqrt(np.mean(before**2)):.1f} mm")
    ax.hist(after, bins=bins, alpha=0.7, label=f"calibrated: RMS {1e3 * np.sqrt(np.mean(after**2)):.3f} mm")
    ax.axvline(sigma_p, color="k", linestyle=":", label="the tracker's noise, 0.2 mm")
    ax.set_xscale("log")
    ax.set_xlabel("tip position error on 100 fresh commands, m")
    ax.set_ylabel("commands")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{len(cal.outliers)} reflections set aside of {2 * len(Q)} frames")
    bx.axhspan(-3, 3, color="0.9", zorder=0)
    bx.bar(range(len(z)), z, color=["C0" if i else "C3" for i in cal.identifiable])
    bx.set_xticks(range(len(z)), cal.names, rotation=70, fontsize=7)
    bx.set_ylabel("(estimate - truth) / its standard error")
    bx.set_ylim(-4, 4)
    bx.set_title(f"16 parameters: worst {np.max(np.abs(z)):.2f} standard errors")
    fractions = [plot.drawn_fraction(ax), plot.drawn_fraction(bx)]
    fig.savefig(path, dpi=100)
    print(f"calibration {cal.status.name}: {len(cal.names)} parameters, worst error {np.max(np.abs(z)):.2f} "
          f"standard errors; tip error RMS {1e3 * np.sqrt(np.mean(before**2)):.2f} mm -> "
          f"{1e3 * np.sqrt(np.mean(after**2)):.4f} mm; {len(cal.outliers)} outliers set aside; "
          f"{1e3 * seconds:.0f} ms -> {path}")
    return 0 if cal.ok and np.max(np.abs(z)) < 3 and min(fractions) > 0.01 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "python_calibration.png"))
