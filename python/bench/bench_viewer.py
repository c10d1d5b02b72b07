"""How long the viewer's solve takes on each move of the target (README, "The viewer"): drags through
the workspace and beyond it, in each mode, as the viewer runs them (warm-started, its drag options),
without a browser. Prints the median and slowest solve against a 60 Hz frame.

Then the dynamics mode's page in headless Chromium (software WebGL), where Chromium is installed: how
long the page takes to settle after its panel appears, and how long a force typed into a slider's box
takes to reach the simulation's applied forces while the live arm is drawn (docs/viewer.md).

    .venv/bin/python3 python/bench/bench_viewer.py [--out out] [--typed 50]
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from modalkin.view import Viewer, browser, responsiveness
from modalkin.view.viewer import FRAME


def drag(viewer, mode, points, rotations):
    viewer.set_mode(mode)
    start = len(viewer.solve_times)
    statuses = []
    for p, R in zip(points, rotations):
        viewer.target.wxyz = tuple(viewer_wxyz(R))
        statuses.append(viewer.move_target(p).result.status.name)
    return np.array(viewer.solve_times[start:]), statuses


def viewer_wxyz(R):
    from viser import transforms

    return transforms.SO3.from_matrix(R).wxyz


def page_latency(count):
    """The dynamics mode's page: (seconds to settle, seconds of long tasks meanwhile, typed-to-applied
    delays in seconds)."""
    import time

    with Viewer(port=0) as viewer:
        viewer.set_joint(1, 0.05)
        live = viewer.start_dynamics()
        with browser.Page(viewer.url) as page:
            waited, busy = responsiveness.wait_until_ready(page, viewer)
            delays = []
            for k in range(count):
                j = k % live.arm.num_joints
                value = float(round(live.rest_forces[j]) + 1 + 0.5 * (k // live.arm.num_joints % 4))
                delays.append(responsiveness.type_force(page, viewer, j, value))
                time.sleep(0.05)
    return waited, busy, np.array(delays)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=None, help="also write viewer_solves.md there")
    parser.add_argument("--typed", type=int, default=50, help="forces typed into the page (0: no page)")
    args = parser.parse_args()
    rows = ["| mode | moves | reached | median solve | slowest | slowest / 60 Hz frame |", "|---|---|---|---|---|---|"]
    with Viewer(port=0) as viewer:
        arm = viewer.arm
        # A drag: 300 small moves along a loop that leaves the workspace (0.63 m) and comes back.
        t = np.linspace(0.0, 2.0 * np.pi, 300)
        points = np.stack([0.25 * np.cos(t), 0.25 * np.sin(t), 0.45 + 0.3 * np.sin(2 * t)], axis=1)
        q = np.random.default_rng(5).uniform(arm.lower_limits, arm.upper_limits, (300, arm.num_joints))
        rotations = arm.pose(np.sort(q, axis=0))[:, :3, :3]  # orientations the arm has somewhere
        for mode in ("position", "pose", "aim"):
            viewer.set_joints(arm.lower_limits + 0.3 * (arm.upper_limits - arm.lower_limits))
            times, statuses = drag(viewer, mode, points, rotations)
            reached = statuses.count("converged")
            rows.append(f"| {mode} | {len(times)} | {reached} | {np.median(times) * 1e6:.0f} us | "
                        f"{times.max() * 1e3:.2f} ms | {times.max() / FRAME:.0%} |")
    text = "\n".join(rows)
    if args.typed > 0 and browser.chromium() is not None:
        waited, busy, delays = page_latency(args.typed)
        ms = delays * 1e3
        text += ("\n\nThe dynamics mode's page (headless Chromium, software WebGL): settled "
                 f"{waited:.2f} s after its panel appeared ({busy:.2f} s of long tasks: its first draws). "
                 f"{len(ms)} forces typed into its slider boxes reached the simulation in {np.median(ms):.1f} ms "
                 f"(median), {np.percentile(ms, 90):.1f} ms (90 %), {ms.max():.1f} ms (slowest); "
                 f"{int((ms >= 100).sum())} took 100 ms or more.")
    print(text)
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / "viewer_solves.md").write_text(
            "# The viewer's solve per move of the target (python/bench/bench_viewer.py)\n\n" + text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
