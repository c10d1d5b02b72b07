"""modalkin.plot's figures: a tendon arm's backbone in several configurations with its tip frames, the
prototype's workspace, the spiral tracked by position IK, and a section bent through 270 degrees. Each
panel is checked to have drawn (not blank) before the figure is written.

    .venv/bin/python3 python/examples/plot_gallery.py out/python_plot.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import modalkin as mk
from modalkin import paper, plot


def main(path):
    fig = plt.figure(figsize=(11, 10), layout="constrained")
    panels = [fig.add_subplot(2, 2, k + 1, projection="3d") for k in range(4)]

    tendons = mk.Arm([mk.TendonPairsParameters(length=0.15, radius=0.0125, max_pull=0.015)] * 3, model="exact",
                     routed=True)
    Q = np.linspace(tendons.zero_joints(), 0.6 * tendons.upper_limits * np.tile([1.0, -0.5], 3), 4)
    plot.backbone(tendons, Q, ax=panels[0], tip_frame=True)
    panels[0].set_title("plot.backbone: a routed tendon arm, 4 configurations")

    prototype = mk.prototype_arm(model="msf11")
    plot.workspace(prototype, ax=panels[1], samples=20000)
    plot.backbone(prototype, np.full(9, 0.03), ax=panels[1])
    panels[1].set_title("plot.workspace: the prototype's tip, 20 000 configurations")

    targets = paper.spiral(60)
    q, path_q = prototype.zero_joints(), []
    for target in targets:
        q = mk.solve_position(prototype, target, q).q  # warm-started from the point before
        path_q.append(q)
    plot.solve_path(prototype, np.array(path_q), targets=targets, ax=panels[2])
    panels[2].set_title("plot.solve_path: the spiral of section 5.3 by position IK")

    bend = mk.Arm([mk.InextensibleBendingParameters(length=0.2, max_bend=np.radians(300))], model="exact")
    sweep = np.radians([[0, 0], [90, 0], [180, 0], [270, 0]])
    plot.backbone(bend, sweep, ax=panels[3], alpha=0.8)
    plot.frames(bend.pose(sweep), ax=panels[3], length=0.03)
    panels[3].set_title("an inextensible section bent to 0, 90, 180, 270 degrees")

    fractions = [plot.drawn_fraction(ax) for ax in panels]
    fig.savefig(path, dpi=100)
    print("drawn share of each panel:", ", ".join(f"{f:.3f}" for f in fractions), "->", path)
    blank = [k for k, f in enumerate(fractions) if f < 0.01]
    if blank:
        print(f"panels {blank} are blank", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "python_plot.png"))
