#!/usr/bin/env python3
"""Turn the examples' CSV output into the paper's figures (PNG).

    python3 examples/plot_figures.py OUT [--check]

OUT is the folder the examples wrote into (and, for Figure 12, where bench/report.py wrote
benchmarks.json). --check fails unless every figure was written and none is blank.
"""
from __future__ import annotations

import argparse
import csv
import json
import pathlib
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def rows(path: pathlib.Path) -> list[dict]:
    with path.open() as f:
        return list(csv.DictReader(f))


def frames(path: pathlib.Path) -> dict[str, np.ndarray]:
    """label -> array (points, 12): position then x, y, z axes."""
    by_label = defaultdict(list)
    for r in rows(path):
        by_label[r["label"]].append([float(r[k]) for k in ("x", "y", "z", "xx", "xy", "xz", "yx", "yy", "yz",
                                                           "zx", "zy", "zz")])
    return {k: np.array(v) for k, v in by_label.items()}


def draw_arm(ax, f: np.ndarray, color="tab:blue", axes_length=0.04, frames_at=(0, -1)) -> None:
    ax.plot(f[:, 0], f[:, 1], f[:, 2], color=color, lw=2.5, solid_capstyle="round")
    for i in frames_at:  # base and tip frames, x red, y green, z blue
        p = f[i, :3]
        for axis, c in zip(range(3), ("r", "g", "b")):
            d = f[i, 3 + 3 * axis: 6 + 3 * axis] * axes_length
            ax.plot([p[0], p[0] + d[0]], [p[1], p[1] + d[1]], [p[2], p[2] + d[2]], color=c, lw=1.2)


def style(ax, title: str) -> None:
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    centre, half = limits.mean(axis=1), (limits[:, 1] - limits[:, 0]).max() / 2
    ax.set_xlim3d(centre[0] - half, centre[0] + half)
    ax.set_ylim3d(centre[1] - half, centre[1] + half)
    ax.set_zlim3d(centre[2] - half, centre[2] + half)


def save(fig, out: pathlib.Path, name: str, made: list) -> None:
    fig.tight_layout()
    fig.savefig(out / name, dpi=110)
    plt.close(fig)
    made.append(name)


def fig04(out, made):
    data = rows(out / "workspace.csv")
    fig = plt.figure(figsize=(10, 5))
    for i, arm in enumerate(("1", "3")):
        pts = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in data if r["arm"] == arm])
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=1, c=pts[:, 2], cmap="viridis", alpha=0.5)
        style(ax, f"Figure 4: tip workspace, {'one section' if arm == '1' else 'three sections'}")
    save(fig, out, "fig04_workspace.png", made)


def fig10_11(out, made):
    data = rows(out / "msf_accuracy.csv")
    phis = sorted({float(r["phi_max_deg"]) for r in data})
    orders = sorted({int(r["order"]) for r in data})
    err = {(float(r["phi_max_deg"]), int(r["order"])): float(r["max_error_percent"]) for r in data}
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    paper_orders = [o for o in orders if o <= 15]
    for phi in phis[:: max(1, len(phis) // 5)]:
        a.semilogy(paper_orders, [max(err[(phi, o)], 1e-16) for o in paper_orders], marker="o", ms=3, label=f"{phi:.0f} deg")
    a.axhline(1.0, color="k", lw=0.8, ls="--")
    a.set_xlabel("order (total degree in q)")
    a.set_ylabel("worst %Err_max")
    a.set_title("Figure 10: error against order")
    a.legend(fontsize=8)
    grid = np.array([[np.log10(max(err[(phi, o)], 1e-16)) for phi in phis] for o in paper_orders])
    image = b.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                     extent=[phis[0], phis[-1], paper_orders[0] - 0.5, paper_orders[-1] + 0.5])
    fig.colorbar(image, ax=b, label="log10 worst %Err_max")
    b.set_xlabel("phi_max (deg)")
    b.set_ylabel("order")
    b.set_title("Figure 11: error over bend and order")
    save(fig, out, "fig10_11_error_vs_order.png", made)


def error_accumulation(out, made):
    """Section 4.2: the maximum tip position error over the actuator box against the order."""
    data = rows(out / "tip_error_vs_order.csv")
    uniform = [r for r in data if r["model"] == "msf"]
    orders = [int(r["order"]) for r in uniform]
    paper_rows = [r for r in data if r["model"] == "paper_order_11"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    shown = [o for o in orders if o <= 15]
    for column, label, colour in (("one_section_m", "one section", "tab:blue"),
                                  ("three_sections_m", "three sections (tip of eq. 22)", "tab:orange")):
        values = {int(r["order"]): max(float(r[column]), 1e-17) for r in uniform}
        ax.semilogy(shown, [values[o] for o in shown], marker="o", ms=4, color=colour, label=f"Modal<N>, {label}")
        full = max(o for o in orders)
        ax.semilogy([16.5], [values[full]], marker="*", ms=10, color=colour, ls="none")
        if paper_rows:
            ax.semilogy([11], [float(paper_rows[0][column])], marker="s", ms=7, mfc="none", color=colour, ls="none")
    ax.semilogy([11], [0.0043], marker="x", ms=9, color="k", ls="none", label="paper: 0.0043 m (order 11, 3 sections)")
    ax.axhline(0.005, color="k", lw=0.8, ls="--", label="paper's acceptance, 0.005 m")
    ax.set_xticks(shown + [16.5], [str(o) for o in shown] + ["full"])
    ax.set_xlabel("order (squares: the paper's order 11, rotation <= 10 and position <= 9)")
    ax.set_ylabel("max tip position error (m)")
    ax.set_title("Error accumulation (section 4.2): global maximum over the actuator box")
    ax.legend(fontsize=8)
    save(fig, out, "fig_error_accumulation.png", made)


def fig12(out, made):
    path = out / "benchmarks.json"
    if not path.exists():
        return
    bench = {b["name"]: b["real_time"] for b in json.loads(path.read_text())["benchmarks"]}
    cp = bench["section_htm/cp"]
    names = sorted((n for n in bench if n.startswith("section_htm/msf/")), key=lambda n: int(n.rsplit("/", 1)[1]))
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.bar([n.rsplit("/", 1)[1] for n in names], [bench[n] / cp for n in names], color="tab:blue", label="MSF")
    ax.axhline(bench["section_htm/exact"] / cp, color="tab:green", ls="--", label="exact")
    ax.axhline(0.6, color="tab:red", ls=":", label="paper, MATLAB (~0.6)")
    ax.set_xlabel("order")
    ax.set_ylabel("time / CP section transform")
    ax.set_title(f"Figure 12: section transform time (CP = {cp:.1f} ns)")
    ax.legend()
    save(fig, out, "fig12_timing.png", made)


def fig16(out, made):
    f = frames(out / "forward_motions.csv")
    fig = plt.figure(figsize=(10, 5))
    for i, kind in enumerate(("straight", "bending")):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        labels = sorted((k for k in f if k.startswith(kind)), key=lambda k: int(k[len(kind):]))
        for j, k in enumerate(labels):
            draw_arm(ax, f[k], color=plt.cm.viridis(j / max(1, len(labels) - 1)))
        style(ax, "Figure 16 (a): extension and contraction" if kind == "straight" else "Figure 16 (b): 3:4:5 bending")
    save(fig, out, "fig16_forward_motions.png", made)


def fig17_18(out, made):
    data = rows(out / "tracking.csv")
    f = frames(out / "tracking_arms.csv")
    fig = plt.figure(figsize=(11, 5))
    for i, name in enumerate(("spiral", "arc")):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        pts = [r for r in data if r["trajectory"] == name]
        ax.plot([float(r["target_x"]) for r in pts], [float(r["target_y"]) for r in pts],
                [float(r["target_z"]) for r in pts], "k.", ms=3, label="targets")
        ax.plot([float(r["tip_x"]) for r in pts], [float(r["tip_y"]) for r in pts], [float(r["tip_z"]) for r in pts],
                color="tab:orange", lw=1, label="tip")
        for k in (k for k in f if k.startswith(name)):
            draw_arm(ax, f[k])
        ax.legend(fontsize=8)
        style(ax, f"Figure 17: {name} tracking")
    save(fig, out, "fig17_tracking.png", made)

    fig, ax = plt.subplots(figsize=(8, 4))
    for name in ("spiral", "arc"):
        pts = [r for r in data if r["trajectory"] == name]
        ax.semilogy([int(r["point"]) for r in pts], [float(r["us"]) for r in pts], marker="o", ms=3, label=name)
    per_point = out / "fig18_spiral_times.csv"
    if per_point.exists():  # the report's median-of-21 timings
        for model in ("msf11", "cp"):
            pts = [r for r in rows(per_point) if r["model"] == model]
            ax.semilogy([int(r["point"]) for r in pts], [float(r["microseconds"]) for r in pts], lw=1,
                        label=f"spiral, {model}, median of 21")
    ax.set_xlabel("trajectory point")
    ax.set_ylabel("solve time (us)")
    ax.set_title("Figure 18: per-point IK solve time (paper: ~1 ms in MATLAB)")
    ax.legend(fontsize=8)
    save(fig, out, "fig18_solve_times.png", made)


def fig19(out, made):
    data = rows(out / "orientation_tracking.csv")
    f = frames(out / "orientation_tracking_arms.csv")
    fig = plt.figure(figsize=(12, 10))
    titles = {"a": "(a) line, zxz = (-pi/3, -pi/6, pi/3)", "b": "(b) line, zxz = (-pi/2, pi/3, 0)",
              "c": "(c) line, zxz = (0, -pi/3, pi/3)", "d": "(d) orientation sweep at (0, -0.2, 0.3)"}
    for i, case in enumerate("abcd"):
        ax = fig.add_subplot(2, 2, i + 1, projection="3d")
        pts = [r for r in data if r["case"] == case]
        reached = sum(1 for r in pts if r["status"] == "converged")
        ax.plot([float(r["target_x"]) for r in pts], [float(r["target_y"]) for r in pts],
                [float(r["target_z"]) for r in pts], "k.", ms=4, label="targets")
        for k in (k for k in f if k[0] == case):
            draw_arm(ax, f[k])
        ax.legend(fontsize=8)
        style(ax, f"Figure 19 {titles[case]}: {reached}/{len(pts)} reached")
    save(fig, out, "fig19_orientation_tracking.png", made)


def fig20(out, made):
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    sphere = rows(out / "inspection_sphere.csv")[0]
    c = np.array([float(sphere[k]) for k in ("x", "y", "z")])
    radius = float(sphere["radius"])
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    ax.plot_surface(c[0] + radius * np.cos(u) * np.sin(v), c[1] + radius * np.sin(u) * np.sin(v),
                    c[2] + radius * np.cos(v), color="tab:gray", alpha=0.4)
    for k, arm in frames(out / "inspection_arms.csv").items():
        draw_arm(ax, arm)
        tip = arm[-1, :3]
        ax.plot(*zip(tip, c), color="tab:red", lw=0.8, ls="--")
    style(ax, "Figure 20 (a): inspection, aiming at the centre")
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    for k, arm in frames(out / "whole_arm_arms.csv").items():
        draw_arm(ax, arm, frames_at=(0, 30, -1))
    grip = rows(out / "whole_arm.csv")
    ax.plot([float(r["grip_x"]) for r in grip], [float(r["grip_y"]) for r in grip], [float(r["grip_z"]) for r in grip],
            color="tab:orange", label="grip path (xi = 3)")
    ax.legend(fontsize=8)
    style(ax, "Figure 20 (b): whole-arm manipulation, 4 sections")
    save(fig, out, "fig20_applications.png", made)


def resolved_rate(out, made):
    data = rows(out / "resolved_rate.csv")
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    a.semilogy([float(r["t"]) for r in data], [max(float(r["error"]), 1e-12) for r in data])
    a.set_xlabel("time (s)")
    a.set_ylabel("tracking error (m)")
    a.set_title("1 kHz resolved-rate loop: tracking error")
    b.hist([float(r["us"]) for r in data], bins=50, color="tab:blue")
    b.set_xlabel("time per cycle (us)")
    b.set_ylabel("cycles")
    b.set_title("time per cycle (budget 1000 us)")
    save(fig, out, "resolved_rate.png", made)


def tendon_arm(out, made):
    data = rows(out / "tendon_arm.csv")
    f = frames(out / "tendon_arm_frames.csv")
    t = [float(r["t"]) for r in data]
    fig = plt.figure(figsize=(14, 4.4))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    ax.plot([float(r["target_x"]) for r in data], [float(r["target_y"]) for r in data],
            [float(r["target_z"]) for r in data], "k--", lw=1, label="pose path (tip)")
    for i, (label, arm) in enumerate(sorted(f.items(), key=lambda kv: int(kv[0][1:]))):
        draw_arm(ax, arm, color=plt.cm.viridis(i / max(1, len(f) - 1)), axes_length=0.02)
    ax.legend(fontsize=8)
    style(ax, "two tendon-driven sections following the path")
    a = fig.add_subplot(1, 3, 2)
    for m, c in zip(range(1, 5), ("tab:blue", "tab:orange", "tab:green", "tab:red")):
        a.plot(t, [1e3 * float(r[f"mu{m}"]) for r in data], color=c, label=f"motor {m} (solved)")
        a.plot(t, [1e3 * float(r[f"true_mu{m}"]) for r in data], color=c, ls=":", lw=2)
    a.set_xlabel("path parameter t")
    a.set_ylabel("tendon pull (mm)")
    a.set_title("tendon commands from pose IK in motor space (dotted: the trajectory that traced the path)",
                fontsize=8)
    a.legend(fontsize=7)
    b = fig.add_subplot(1, 3, 3)
    b.semilogy(t, [max(float(r["position_error"]), 1e-16) for r in data], label="position (m)")
    b.semilogy(t, [max(float(r["orientation_error"]), 1e-16) for r in data], label="orientation (rad)")
    b.set_xlabel("path parameter t")
    b.set_title("pose reached by the commanded motors: error")
    b.legend(fontsize=8)
    save(fig, out, "tendon_arm.png", made)


def shape_conversion(out, made):
    data = rows(out / "shape_conversion.csv")
    f = frames(out / "shape_conversion_frames.csv")
    fig = plt.figure(figsize=(14, 4.4))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    draw_arm(ax, f["recorded"], color="0.6", axes_length=0.0)
    draw_arm(ax, f["noisy_fit"], color="tab:red", axes_length=0.02)
    shift = np.array([0.06, 0, 0])
    ax.plot(*(f["recorded"][:, :3] + shift).T, color="0.6", lw=2.5)
    ax.plot(*(f["exact_fit"][:, :3] + shift).T, color="tab:blue", lw=1.2, ls="--")
    for k in (20, 40, 60):
        ax.scatter(*f["recorded"][k, :3], color="k", s=20)
    style(ax, "recorded shape (grey, trackers black), read back\nwith tracker noise (red) and without (blue, shifted)")
    a = fig.add_subplot(1, 3, 2)
    for k, c in zip((1, 2, 3), ("tab:blue", "tab:orange", "tab:green")):
        exact = [r for r in data if r["recording"] == "exact" and int(r["section"]) == k]
        noisy = [r for r in data if r["recording"] == "noisy" and int(r["section"]) == k]
        a.plot([int(r["sample"]) for r in exact], [float(r["kappa"]) for r in exact], color=c, label=f"section {k}")
        a.plot([int(r["sample"]) for r in noisy], [float(r["kappa"]) for r in noisy], ".", color=c, ms=4)
    a.set_xlabel("sample")
    a.set_ylabel("curvature kappa (1/m)")
    a.set_title("(kappa, phi, ell) read back: kappa (dots: with tracker noise)", fontsize=9)
    a.legend(fontsize=8)
    b = fig.add_subplot(1, 3, 3)
    exact = [r for r in data if r["recording"] == "exact" and int(r["section"]) == 1]
    for m in range(1, 5):
        b.plot([int(r["sample"]) for r in exact], [1e3 * float(r[f"d{m}"]) for r in exact], label=f"tendon {m}")
    b.set_xlabel("sample")
    b.set_ylabel("displacement (mm)")
    b.set_title("section 1 as four tendons at 90 degrees", fontsize=9)
    b.legend(fontsize=8)
    save(fig, out, "shape_conversion.png", made)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--check", action="store_true", help="fail unless every figure exists and is not blank")
    args = parser.parse_args()
    made: list[str] = []
    for draw in (fig04, fig10_11, error_accumulation, fig12, fig16, fig17_18, fig19, fig20, resolved_rate, tendon_arm,
                 shape_conversion):
        draw(args.out, made)
    print("figures:", ", ".join(made))
    if args.check:
        expected = {"fig04_workspace.png", "fig10_11_error_vs_order.png", "fig16_forward_motions.png",
                    "fig17_tracking.png", "fig18_solve_times.png", "fig19_orientation_tracking.png",
                    "fig20_applications.png", "resolved_rate.png", "fig_error_accumulation.png", "tendon_arm.png",
                    "shape_conversion.png"}
        problems = [name for name in sorted(expected) if not (args.out / name).exists()]
        for name in sorted(expected - set(problems)):
            pixels = plt.imread(args.out / name)[..., :3]
            if pixels.std() < 0.02 or (pixels.min(axis=2) < 0.9).mean() < 0.01:  # flat, or almost all white
                problems.append(name + " (blank)")
        if problems:
            print("plot_figures.py --check: missing or blank: " + ", ".join(problems), file=sys.stderr)
            return 1
        print(f"plot_figures.py --check: {len(expected)} figures written, none blank")
    return 0


if __name__ == "__main__":
    sys.exit(main())
