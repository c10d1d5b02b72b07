#!/usr/bin/env python3
"""The dynamics example's figures (examples/dynamics.cpp's CSV in OUT, PNG into OUT).

    python3 examples/plot_dynamics.py OUT [--check]

--check fails unless every figure was written and none is blank.
"""
from __future__ import annotations

import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def table(path: pathlib.Path) -> dict[str, np.ndarray]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "label"} | (
        {"label": np.array([r["label"] for r in rows])} if "label" in rows[0] else {})


def release(out: pathlib.Path, ax_path, ax_energy) -> None:
    d = table(out / "dynamics_release.csv")
    ax_path.plot(d["x"], d["z"], lw=1.2)
    ax_path.plot(d["x"][0], d["z"][0], "o", color="tab:green", label="released")
    ax_path.plot(d["x"][-1], d["z"][-1], "s", color="tab:red", label="after 3 s")
    ax_path.set(title="Released from a bent pose: tip path", xlabel="x (m)", ylabel="z (m)")
    ax_path.axis("equal")
    ax_path.legend(fontsize=8)
    total = d["kinetic"] + d["gravity"] + d["elastic"]
    for key, label in (("kinetic", "kinetic"), ("gravity", "gravity"), ("elastic", "elastic")):
        ax_energy.plot(d["t"], d[key] - d[key][-1], label=label)
    ax_energy.plot(d["t"], total - total[-1], "k", lw=1.5, label="total (damping removes it)")
    ax_energy.set(title="Energies (minus their final values)", xlabel="t (s)", ylabel="J")
    ax_energy.legend(fontsize=8)


def step(out: pathlib.Path, ax) -> None:
    d = table(out / "dynamics_step.csv")
    for key in ("l1", "l2", "l3"):
        ax.plot(d["t"], 1e3 * d[key], label=key)
    ax.axvline(0.2, color="0.6", ls=":")
    ax.set(title="25 N step on actuator 1 (section 1) at 0.2 s", xlabel="t (s)",
           ylabel="actuator length change (mm)")
    ax.legend(fontsize=8)


def tendon(out: pathlib.Path, ax) -> None:
    d = table(out / "dynamics_tendon_sag.csv")
    for label, style in (("kinematic", "--"), ("sagged", "-")):
        m = d["label"] == label
        ax.plot(d["x"][m], d["z"][m], style, lw=2, label=label)
    ax.plot([-0.05, 0.05], [0, 0], "k", lw=3)
    ax.set(title="Tendon arm with 50 g: planned and sagged", xlabel="x (m)", ylabel="z (m)")
    ax.axis("equal")
    ax.legend(fontsize=8)


def tracking(out: pathlib.Path, ax_path, ax_error) -> None:
    d = table(out / "dynamics_tracking.csv")
    ax_path.plot(d["x_ref"], d["y_ref"], "k--", lw=1, label="spiral")
    ax_path.plot(d["x"], d["y"], lw=1.2, label="simulated tip")
    ax_path.set(title="Computed torque, 1 kHz, spiral (top view)", xlabel="x (m)", ylabel="y (m)")
    ax_path.axis("equal")
    ax_path.legend(fontsize=8)
    ax_error.semilogy(d["t"], 1e3 * d["error"])
    ax_error.set(title="Tip error", xlabel="t (s)", ylabel="mm")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    made = []
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    release(args.out, axes[0, 0], axes[0, 1])
    step(args.out, axes[0, 2])
    tendon(args.out, axes[1, 0])
    tracking(args.out, axes[1, 1], axes[1, 2])
    fig.tight_layout()
    path = args.out / "dynamics.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    made.append(path)
    if args.check:
        for p in made:
            pixels = plt.imread(p)
            if not p.exists() or pixels.std() < 0.01:
                print(f"plot_dynamics: {p} is missing or blank", file=sys.stderr)
                return 1
    print("plot_dynamics: " + ", ".join(str(p) for p in made))
    return 0


if __name__ == "__main__":
    sys.exit(main())
