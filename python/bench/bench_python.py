"""The Python package's cost over the C++ library, measured in one run (README, "Python"):

- per call: arm.pose(q) (also into the caller's array, out=) and arm.jacobian(q) on the prototype
  against the C++ calls (Google Benchmark's arm_fk/msf11 and arm_jacobian/msf11, the same machine, the
  same minute);
- per configuration of a batch of 10^5: arm.pose(Q) against the C++ batch_pose on one thread
  (batch_arm_fk/msf11/threads:1, 10^5 rows), and a plain-numpy vectorised implementation of the
  constant-curvature FK of the same arm, which is what a user would write instead.

    .venv/bin/python3 python/bench/bench_python.py --benchmarks build/release/bench/modalkin_benchmarks --out out

Timings are ratios within this run (absolute times on a shared machine vary by 2.5 x between sessions);
each figure is the best of 3 rounds of C++ then Python.
"""

import argparse
import json
import subprocess
import sys
import timeit
from pathlib import Path

import numpy as np

import modalkin as mk

M = 100_000
ROUNDS = 3


def best_per_call(statement, names, number, repeat=7):
    """Seconds per call: the best of `repeat` timings of `number` calls (the least disturbed one)."""
    return min(timeit.repeat(statement, globals=names, number=number, repeat=repeat)) / number


def cpp_times(benchmarks):
    names = ["section_htm/cp", "arm_fk/msf11", "arm_jacobian/msf11", "batch_arm_fk/msf11/threads:1",
             "batch_arm_fk/exact"]
    pattern = "^(" + "|".join(names) + ")(/real_time)?$"
    out = subprocess.run([benchmarks, f"--benchmark_filter={pattern}", "--benchmark_format=json",
                          "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                          "--benchmark_min_time=0.2"], check=True, capture_output=True, text=True).stdout
    times = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"].removesuffix("/real_time")
        seconds = b["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3}[b["time_unit"]]
        times[name] = seconds / b.get("configurations", 1)
    missing = set(names) - set(times)
    if missing:
        sys.exit(f"bench_python: {benchmarks} did not run {sorted(missing)}")
    return times


def numpy_fk(arm_sections, offsets, Q):
    """The prototype's tip by the constant-curvature closed form, vectorised over the rows of Q (M, 9):
    the arm as a numpy user writes it (extensor map of appendix A, Webster-Jones transform)."""
    count = len(Q)
    T = np.broadcast_to(np.eye(4), (count, 4, 4)).copy()
    for k, section in enumerate(arm_sections):
        l1, l2, l3 = Q[:, 3 * k], Q[:, 3 * k + 1], Q[:, 3 * k + 2]
        bx = (l2 + l3 - 2 * l1) / (3 * section.radius)
        by = np.sqrt(3) * (l3 - l2) / (3 * section.radius)
        s = section.rest_length + (l1 + l2 + l3) / 3
        theta = np.hypot(bx, by)
        phi = np.arctan2(by, bx)
        c, sn, C, S = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta)
        safe = np.where(theta > 1e-12, theta, 1.0)
        reach = np.where(theta > 1e-12, s / safe, 0.0)
        A = np.empty((count, 4, 4))
        A[:, 0, 0] = c * c * C + sn * sn
        A[:, 0, 1] = A[:, 1, 0] = c * sn * (C - 1)
        A[:, 1, 1] = sn * sn * C + c * c
        A[:, 0, 2], A[:, 1, 2] = c * S, sn * S
        A[:, 2, 0], A[:, 2, 1], A[:, 2, 2] = -c * S, -sn * S, C
        A[:, 0, 3] = np.where(theta > 1e-12, reach * (1 - C) * c, s * bx / 2)
        A[:, 1, 3] = np.where(theta > 1e-12, reach * (1 - C) * sn, s * by / 2)
        A[:, 2, 3] = np.where(theta > 1e-12, reach * S, s)
        A[:, 3, :3], A[:, 3, 3] = 0.0, 1.0
        T = T @ A @ offsets[k]
    return T


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--benchmarks", required=True, help="the C++ Google Benchmark binary (release build)")
    parser.add_argument("--out", default="out", help="where python_bench.md and .json go")
    args = parser.parse_args()

    arm = mk.prototype_arm(model="msf11")
    exact = mk.prototype_arm(model="exact")
    rng = np.random.default_rng(3)
    q = rng.uniform(0.0, 0.06, 9)
    Q = rng.uniform(0.0, 0.06, (M, 9))

    # The numpy FK is the same arm: the exact model's poses to 1e-12 (checked before it is timed).
    assert np.abs(numpy_fk(exact.sections, exact.joint_offsets, Q[:1000]) - exact.pose(Q[:1000])).max() < 1e-12

    g = {"arm": arm, "exact": exact, "q": q, "Q": Q, "T": np.empty((4, 4)), "np": np, "numpy_fk": numpy_fk}
    # Rounds of C++ then Python, each figure the least disturbed of its rounds: the machine's load
    # changes within a minute, and a ratio of two timings taken at different loads would measure it.
    cpp, py = {}, {}
    for _ in range(ROUNDS):
        for k, v in cpp_times(args.benchmarks).items():
            cpp[k] = min(cpp.get(k, v), v)
        for k, v in {
            "pose": best_per_call("arm.pose(q)", g, 20000, 9),
            "pose_out": best_per_call("arm.pose(q, out=T)", g, 20000, 9),
            "jacobian": best_per_call("arm.jacobian(q)", g, 20000, 9),
            "batch": best_per_call("arm.pose(Q)", g, 3) / M,
            "batch_exact": best_per_call("exact.pose(Q)", g, 2, 5) / M,
            "numpy": best_per_call("numpy_fk(exact.sections, exact.joint_offsets, Q)", g, 1, 5) / M,
        }.items():
            py[k] = min(py.get(k, v), v)

    rows = [
        ("pose(q), prototype msf11: per call", py["pose"], cpp["arm_fk/msf11"]),
        ("pose(q, out=T), the same into an array of the caller's", py["pose_out"], cpp["arm_fk/msf11"]),
        ("jacobian(q), prototype msf11: per call", py["jacobian"], cpp["arm_jacobian/msf11"]),
        ("pose(Q), 10^5 x 9, msf11: per configuration", py["batch"], cpp["batch_arm_fk/msf11/threads:1"]),
        ("pose(Q), 10^5 x 9, exact: per configuration", py["batch_exact"], cpp["batch_arm_fk/exact"]),
    ]
    lines = [
        "| | Python | C++ | Python - C++ | Python / C++ |",
        "|---|---|---|---|---|",
    ]
    for name, p, c in rows:
        lines.append(f"| {name} | {p * 1e9:.0f} ns | {c * 1e9:.1f} ns | {(p - c) * 1e9:.0f} ns | {p / c:.2f} |")
    lines += [
        "",
        f"Plain numpy, the same FK vectorised over the 10^5 rows (constant-curvature closed form): "
        f"{py['numpy'] * 1e9:.0f} ns per configuration, {py['numpy'] / py['batch']:.1f} x modalkin's msf11 batch "
        f"and {py['numpy'] / py['batch_exact']:.1f} x its exact batch.",
        f"section_htm/cp in the same run: {cpp['section_htm/cp'] * 1e9:.1f} ns.",
    ]
    text = "\n".join(lines)
    print(text)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "python_bench.md").write_text("# The Python package against C++ (python/bench/bench_python.py)\n\n" + text + "\n")
    (out / "python_bench.json").write_text(json.dumps({"python_s": py, "cpp_s": cpp}, indent=1) + "\n")
    targets_met = py["pose"] - cpp["arm_fk/msf11"] <= 1e-6 and py["batch"] <= 1.3 * cpp["batch_arm_fk/msf11/threads:1"]
    print("targets (per-call overhead <= 1 us, batch within 1.3 x):", "met" if targets_met else "MISSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
