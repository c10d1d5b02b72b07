#!/usr/bin/env python3
"""Run the benchmark suite once and print the paper's timing comparison beside its values.

    python3 bench/report.py --build build/release --out out

Writes out/benchmarks.json (raw Google Benchmark), out/fig18_spiral_times.csv (per-point solve
times) and out/report.md (the tables below). Every ratio is normalised to section_htm/cp measured in
the same run, as the paper normalises to its CP transform time (25.2 us in MATLAB).
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import pathlib
import platform
import re
import statistics
import subprocess
import sys

FULL_ORDER = 38  # keep in step with include/modalkin/generated/msf.hpp (checked below)

PAPER_FIG12 = "about 0.6 for every order (MATLAB)"
PAPER_TABLE4 = {  # model -> (FK1, FK2, IK1, IK2) as printed
    "cp": ("Fail (3.16)", "3.14", "18.45 (55%)", "17.82 (98%)"),
    "msf": ("2.07", "2.08", "18.00 (98%)", "17.77 (98%)"),
}


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    print("+", " ".join(cmd), flush=True)
    return subprocess.run(cmd, check=True, **kw)


def machine(build: pathlib.Path) -> list[str]:
    cpu = "unknown"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    cache = {}
    for line in (build / "CMakeCache.txt").read_text().splitlines():
        m = re.match(r"([A-Za-z_]+):[A-Z]+=(.*)", line)
        if m:
            cache[m.group(1)] = m.group(2)
    compiler = cache.get("CMAKE_CXX_COMPILER", "c++")
    version = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    flags = " ".join(f for f in (cache.get("CMAKE_CXX_FLAGS", ""), cache.get("CMAKE_CXX_FLAGS_RELEASE", ""),
                                 "-march=native" if cache.get("MODALKIN_NATIVE") == "ON" else "") if f)
    return [f"CPU: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}",
            f"Compiler: {version}; flags: {flags}"]


def load(path: pathlib.Path) -> dict:
    data = json.loads(path.read_text())
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration":
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        out[b["name"]] = {"seconds": b["real_time"] * scale, **{k: v for k, v in b.items() if isinstance(v, float)}}
    return out


def table(headers: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=pathlib.Path, default=pathlib.Path("build/release"))
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out"))
    parser.add_argument("--min-time", default="0.2", help="Google Benchmark min time per benchmark, s")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    header = (pathlib.Path(__file__).resolve().parent.parent / "include/modalkin/generated/msf.hpp").read_text()
    if f"msf_full_precision_order = {FULL_ORDER};" not in header:
        print("report.py: FULL_ORDER is out of date with the generated headers", file=sys.stderr)
        return 1

    raw = args.out / "benchmarks.json"
    run([str(args.build / "bench/modalkin_benchmarks"), f"--benchmark_min_time={args.min_time}",
         f"--benchmark_out={raw}", "--benchmark_out_format=json"])
    per_point = args.out / "fig18_spiral_times.csv"
    run([str(args.build / "bench/fig18_spiral_times"), str(per_point)])
    b = load(raw)
    cp = b["section_htm/cp"]["seconds"]
    ratio = lambda name: b[name]["seconds"] / cp  # noqa: E731

    lines = ["# modalkin: the paper's timing comparison, reproduced", ""]
    lines += machine(args.build) + [f"section_htm/cp (the normalisation, the paper's T^c): {cp * 1e9:.1f} ns", ""]

    lines += ["## Figure 12: section transform time per order, / section_htm/cp", "",
              f"Paper: {PAPER_FIG12}.", ""]
    rows = [["cp", f"{cp * 1e9:.1f}", "1.00"], ["exact", f"{b['section_htm/exact']['seconds'] * 1e9:.1f}",
                                                f"{ratio('section_htm/exact'):.2f}"]]
    for order in list(range(1, 16)) + [FULL_ORDER]:
        name = f"section_htm/msf/{order}"
        rows.append([f"msf {order}", f"{b[name]['seconds'] * 1e9:.1f}", f"{ratio(name):.2f}"])
    lines += table(["model", "ns", "ratio"], rows) + [""]

    lines += ["## Table 4: / section_htm/cp (FK per step, IK per point), success rate", ""]
    rows = []
    for model in ("cp", "exact", "msf11", f"msf{FULL_ORDER}"):
        fk1 = f"fk1_straight/{model}"
        fk1_text = f"{ratio(fk1):.2f}"
        if b[fk1].get("nan_steps", 0) > 0:
            fk1_text = f"Fail ({fk1_text}, {int(b[fk1]['nan_steps'])} NaN steps)"
        ik1, ik2 = f"ik1_spiral/{model}", f"ik2_orientation/{model}"
        paper = PAPER_TABLE4["cp" if model == "cp" else "msf"] if model in ("cp", "msf11") else ("", "", "", "")
        rows.append([model, fk1_text, f"{ratio(f'fk2_bending/{model}'):.2f}",
                     f"{ratio(ik1):.1f} ({100 * b[ik1]['success']:.0f}%)",
                     f"{ratio(ik2):.1f} ({100 * b[ik2]['success']:.0f}%)", " / ".join(p for p in paper if p)])
    lines += table(["model", "FK1 straight", "FK2 bending", "IK1 spiral", "IK2 orientation", "paper (FK1/FK2/IK1/IK2)"],
                   rows)
    lines += ["", "IK2 here is all of section 5.4 (the line at the three orientations of Figure 19 a-c and the "
              "sweep d), warm-started without restarts; with our reading of the frames most of (a) and (c) lie "
              "outside the realizable workspace (tests/test_ik_pose.cpp), hence the rate.", ""]

    lines += ["## Figure 18: per-point solve time along the spiral (us, median of 21 passes)", ""]
    with per_point.open() as f:
        records = list(csv.DictReader(f))
    rows = []
    for model in ("msf11", "exact", "cp"):
        times = [float(r["microseconds"]) for r in records if r["model"] == model]
        ok = sum(int(r["converged"]) for r in records if r["model"] == model)
        ordered = sorted(times)
        p95 = ordered[int(0.95 * (len(ordered) - 1))]
        rows.append([model, f"{statistics.median(times):.2f}", f"{p95:.2f}", f"{max(times):.2f}", f"{times[0]:.2f}",
                     f"{ok}/{len(times)}"])
    lines += table(["model", "median", "95th pct", "max", "first point", "converged"], rows)
    lines += ["", "Paper (MATLAB, 2.3 GHz): about 1 ms per point, a peak at the first (random start) point.", ""]

    spiral_median = statistics.median(float(r["microseconds"]) for r in records if r["model"] == "msf11")
    ik2_per_point = b["ik2_orientation/msf11"]["seconds"] * 1e6
    lines += ["## Targets (issue 5), this run", ""]
    targets = [
        ("section_htm/msf/11 <= 0.25 x cp", ratio("section_htm/msf/11"), 0.25),
        (f"section_htm/msf/{FULL_ORDER} <= 0.35 x cp", ratio(f"section_htm/msf/{FULL_ORDER}"), 0.35),
        (f"section_htm/msf/{FULL_ORDER} / section_htm/exact < 1", b[f"section_htm/msf/{FULL_ORDER}"]["seconds"]
         / b["section_htm/exact"]["seconds"], 1.0),
        ("arm_fk/msf11 <= 1.0 x cp", ratio("arm_fk/msf11"), 1.0),
        ("arm_jacobian/msf11 <= 4 x cp", ratio("arm_jacobian/msf11"), 4.0),
        ("ik1_spiral/msf11 median per point <= 5 us", spiral_median, 5.0),
        ("ik2_orientation/msf11 mean per point <= 100 us", ik2_per_point, 100.0),
    ]
    lines += table(["target", "measured", "met"], [[t, f"{v:.3g}", "yes" if v <= limit else "MISSED"]
                                                   for t, v, limit in targets])
    lines += ["", f"ik1_spiral/msf11 success {100 * b['ik1_spiral/msf11']['success']:.0f}%, "
              f"ik2_orientation/msf11 success {100 * b['ik2_orientation/msf11']['success']:.0f}%; "
              f"pose IK cold, 128 poses: lbfgs {b['ik_pose_cold/lbfgs']['seconds'] * 1e6:.0f} us "
              f"({100 * b['ik_pose_cold/lbfgs']['success']:.0f}%), slsqp {b['ik_pose_cold/slsqp']['seconds'] * 1e6:.0f} us "
              f"({100 * b['ik_pose_cold/slsqp']['success']:.0f}%), mma {b['ik_pose_cold/mma']['seconds'] * 1e6:.0f} us "
              f"({100 * b['ik_pose_cold/mma']['success']:.0f}%)", ""]

    text = "\n".join(lines)
    (args.out / "report.md").write_text(text + "\n")
    print()
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
