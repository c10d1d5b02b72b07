#!/usr/bin/env python3
"""Run the benchmark suite once and print the paper's timing comparison beside its values.

    python3 bench/report.py --build build/release --out out

Writes out/benchmarks.json (raw Google Benchmark), out/fig18_spiral_times.csv (per-point solve
times) and out/report.md (the tables below). Every ratio is normalised to section_htm/cp measured in
the same run, as the paper normalises to its CP transform time (25.2 us in MATLAB). The examples'
output in the same folder, when present, adds Table 3 and section 4.2 (error_accumulation), Figure
19's frames (figure19_frames) and Figure 15 (computed here from eq. 2).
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


def benchmark_flags(build: pathlib.Path) -> str:
    """The compile line of the benchmarks as the build runs it (Ninja), warnings left out."""
    try:
        lines = (build / "build.ninja").read_text().splitlines()
    except OSError:
        return ""
    for i, line in enumerate(lines):
        if line.startswith("build bench/CMakeFiles/modalkin_benchmarks.dir/bench_kinematics.cpp.o"):
            for follow in lines[i + 1:i + 12]:
                if follow.strip().startswith("FLAGS ="):
                    return " ".join(f for f in follow.split("=", 1)[1].split() if not f.startswith("-W"))
    return ""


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
    flags = benchmark_flags(build) or " ".join(
        f for f in (cache.get("CMAKE_CXX_FLAGS", ""), cache.get("CMAKE_CXX_FLAGS_RELEASE", ""),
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


PAPER_FIG15 = {1: ([0.025, 0.0, 0.0], 84.22, 77.1), 2: ([0.0, 0.036, 0.0], 55.51, 109.8)}  # q, lambda mm, phi deg


def figure15() -> list[str]:
    """Eq. (2) for the joint values of Figure 15, beside the printed curve parameters."""
    L0, r = 0.15, 0.0125
    rows = []
    for section, (q, lam_paper, phi_paper) in PAPER_FIG15.items():
        l1, l2, l3 = q
        u = (l1 * l1 + l2 * l2 + l3 * l3 - l1 * l2 - l1 * l3 - l2 * l3) ** 0.5
        lam = (3 * L0 + l1 + l2 + l3) * r / (2 * u)
        phi = 2 * u / (3 * r)
        arc_paper = lam_paper * 1e-3 * phi_paper * 3.141592653589793 / 180
        rows.append([str(section), str(q), f"{lam * 1e3:.2f}", f"{phi * 180 / 3.141592653589793:.1f}",
                     f"{lam_paper:.2f}", f"{phi_paper:.1f}", f"{(L0 + (l1 + l2 + l3) / 3) * 1e3:.1f}",
                     f"{arc_paper * 1e3:.1f}"])
    lines = ["## Figure 15: curve parameters by eq. (2), ours and as printed", ""]
    lines += table(["section", "q (m)", "lambda (mm)", "phi (deg)", "paper lambda", "paper phi",
                    "arc = lambda phi (mm)", "paper's lambda phi (mm)"], rows)
    lines += ["", "Section 2's printed phi (109.8 deg) matches eq. (2) within 0.2 deg. Both printed lambda "
              "values are off, and no extending actuator can give them: lambda * phi is the arc length, at "
              "least L0 = 150 mm here, but the printed pairs give 113 and 106 mm. The printed section-1 "
              "lambda (84.22 mm) is within 0.2 % of eq. (2)'s section-2 value (84.38 mm): the labels look "
              "shifted.", ""]
    return lines


def example_rows(path: pathlib.Path) -> list[dict]:
    """An example's CSV output, or no rows when that example has not been run."""
    if not path.exists():
        return []
    with path.open() as f:
        return list(csv.DictReader(f))


def table3(out: pathlib.Path) -> list[str]:
    records = example_rows(out / "table3.csv")
    if not records:
        return []
    lines = ["## Table 3: normalised maximum % errors of the tip HTM (three sections, xi = 3, eq. 22)", "",
             "Global maximum over the 9-dimensional actuator box (analysis::maximize_over_box: a 5^9 grid, "
             "1 953 125 points with the corners, then BOBYQA from the 16 best mutually non-adjacent grid "
             "points of each objective), normalised by each element's range over the box (found the same "
             "way on the exact model). The paper's order 11 is rotation degree <= 10 and position <= 9 "
             "(ModalMixed<10, 9>, as it reproduces Table 1).", ""]
    rows = [[r["element"], r["paper"], r["paper_order_11"], r["modal_11"], r["q_at_max_paper_order_11"]]
            for r in records if r["element"] != "tip_error_m"]
    lines += table(["element", "paper", "ours, paper's order 11", "ours, Modal<11>", "q at the maximum (paper's order)"],
                   rows)
    tip = next(r for r in records if r["element"] == "tip_error_m")
    elements = [r for r in records if r["element"] != "tip_error_m"]
    gap = {r["element"]: float(r["paper_order_11"]) - float(r["paper"]) for r in elements}
    match = [e for e, g in gap.items() if abs(g) <= 0.0105]
    larger = [f"{e} ({float(r['paper_order_11']):.2f} against {r['paper']})" for r in elements
              for e in [r["element"]] if gap[e] > 0.0105]
    smaller = [e for e, g in gap.items() if g < -0.0105]
    lines += ["", f"Maximum tip position error (section 4.2): paper 4.3 mm; ours {1e3 * float(tip['paper_order_11']):.2f} mm "
              f"with the paper's order 11 at q = ({tip['q_at_max_paper_order_11']}), "
              f"{1e3 * float(tip['modal_11']):.2f} mm with Modal<11>. Within 0.01 (percentage points) of the printed "
              f"value: {', '.join(match) or 'none'}; larger than printed: {', '.join(larger) or 'none'} (maxima "
              "the paper's search did not reach); smaller: " + (', '.join(smaller) or 'none') + ". The search "
              "is never beaten by 200 000 random samples (error_accumulation checks it).", ""]
    orders = example_rows(out / "tip_error_vs_order.csv")
    if orders:
        lines += ["### Maximum tip position error against order (figure: fig_error_accumulation.png)", ""]
        lines += table(["model", "order", "one section (m)", "three sections (m)"],
                       [[r["model"], r["order"], f"{float(r['one_section_m']):.3g}", f"{float(r['three_sections_m']):.3g}"]
                        for r in orders])
        lines += [""]
    return lines


def frames_study(out: pathlib.Path) -> list[str]:
    records = example_rows(out / "figure19_frames.csv")
    if not records:
        return []
    by_reading: dict[str, dict[tuple[str, str], dict]] = {}
    for r in records:
        by_reading.setdefault(r["reading"], {})[(r["model"], r["line"])] = r
    lines = ["## Figure 19's frames: points reached under each reading (of 20 per line)", "",
             "Reached: within 1e-6 m and 1e-5 rad, tracked warm-started with the pose solver, with Modal<11> "
             "and, where it differs, the exact model in brackets. Every point not reached was confirmed by an "
             "independent multistart (SLSQP from 40 seeded uniform starts) to have no better realizable pose: "
             "the last column counts those confirmations, both models together.", ""]
    rows = []
    for name, cells_of in by_reading.items():
        cells = []
        for c in "abcd":
            msf, exact = cells_of[("msf11", c)], cells_of.get(("exact", c))
            cell = f"{msf['reached']}/{msf['points']}"
            if exact is not None and exact["reached"] != msf["reached"]:
                cell += f" [{exact['reached']}]"
            cells.append(cell)
        unreached = sum(int(r["points"]) - int(r["reached"]) for r in cells_of.values())
        confirmed = sum(int(r["confirmed"]) for r in cells_of.values())
        rows.append([name] + cells + [f"{confirmed}/{unreached}"])
    lines += table(["reading", "(a)", "(b)", "(c)", "(d)", "unreached confirmed"], rows)
    lines += ["", "No reading makes all four reachable. With eq. 22's pi/3 offsets, (a) and (c) are "
              "unreachable along their whole length and (d) is reached throughout. Without offsets (as "
              "the authors' public multisection code chains sections), (a) is reached throughout, "
              "which fits the paper's 98 % for IK2, but (d) mostly is not. eq. 22 stays the default; "
              "`--reading N` runs any other reading in the examples (orientation_tracking, figure19_frames).", ""]
    return lines


KINDS = ("extensors", "extensible_bending", "inextensible_bending", "tendon_pairs", "segmented_extensors")


def section_kinds(b: dict, ratio) -> list[str]:
    """The section kinds beside the paper's (bench_kinds.cpp): 3-section arms, seeded feasible inputs."""
    lines = ["## Section kinds: / section_htm/cp (issue 10)", "",
             "Each kind's map to its configuration (b, s) and the model, on seeded inputs inside the kind's "
             "feasible set; arms of 3 sections with eq. 22's offsets. Pose IK: 128 of the arm's own poses "
             "cold from the zero joints (projected), success within 1e-7 m and 1e-6 rad.", ""]
    rows = []
    for kind in KINDS:
        ik = {"extensors": "ik_pose_cold/lbfgs", "extensible_bending": "ik_pose_cold/extensible_bending",
              "inextensible_bending": "ik_pose_cold/inextensible_bending",
              "tendon_pairs": "ik_pose_cold/tendon_pairs_routed"}.get(kind)
        ik_text = f"{ratio(ik):.0f} ({100 * b[ik]['success']:.0f}%)" if ik else ""
        rows.append([kind, f"{ratio(f'section_htm/{kind}/msf/11'):.2f}", f"{ratio(f'section_htm/{kind}/msf/{FULL_ORDER}'):.2f}",
                     f"{ratio(f'section_htm/{kind}/exact'):.2f}", f"{ratio(f'arm_fk/{kind}/msf11'):.2f}",
                     f"{ratio(f'arm_jacobian/{kind}/msf11'):.2f}", ik_text])
    lines += table(["kind", "section msf 11", f"section msf {FULL_ORDER}", "section exact", "arm_fk msf11",
                    "arm_jacobian msf11", "ik_pose_cold"], rows)
    lines += ["", "tendon_pairs' pose IK is in motor space (RoutedArm: the tendons of distal sections routed "
              "through the proximal ones).", ""]
    return lines


BATCH = [  # (batch benchmark, its scalar counterpart per configuration, target per configuration / cp)
    ("batch_section_htm/msf11", "section_htm/msf/11", 0.05),
    ("batch_arm_fk/msf11", "arm_fk/msf11", 0.25),
    ("batch_arm_fk/msf11/elements", "arm_fk/msf11", 0.25),
    ("batch_arm_fk/msf38", f"arm_fk/msf{FULL_ORDER}", None),
    ("batch_arm_fk/exact", "arm_fk/exact", None),
    ("batch_arm_jacobian/msf11", "arm_jacobian/msf11", None),
    ("batch_arm_jacobian/msf11/elements", "arm_jacobian/msf11", None),
    ("batch_ik_position/msf11", "ik_position_cold/msf11", None),
]


def batch(b: dict, cp: float) -> list[str]:
    """Batch evaluation (bench_batch.cpp): per configuration, against the scalar call and section_htm/cp."""
    per = lambda name: b[name]["seconds"] / b[name]["configurations"]  # noqa: E731
    lines = ["## Batch evaluation (issue 11): per configuration", "",
             "One benchmark iteration is a batch (4000 configurations; 256 cold IK targets); C-order storage "
             "unless `/elements` (element-major: whole-register loads and stores). Speed-up: the scalar "
             "call's time over the batch's per configuration.", ""]
    rows = []
    for name, scalar, target in BATCH:
        ratio = per(name) / cp
        met = "" if target is None else (f"<= {target}: " + ("yes" if ratio <= target else "MISSED"))
        rows.append([name, f"{per(name) * 1e9:.1f}", f"{ratio:.3f}", f"{b[scalar]['seconds'] / per(name):.2f}", met])
    lines += table(["batch", "ns per configuration", "/ cp", "speed-up over the scalar call", "target"], rows)
    rows = []
    for name in ("batch_arm_fk/msf11", "batch_arm_jacobian/msf11", "batch_ik_position/msf11"):
        one, two = b[f"{name}/threads:1/real_time"]["seconds"], b[f"{name}/threads:2/real_time"]["seconds"]
        rows.append([name, f"{int(b[f'{name}/threads:1/real_time']['configurations'])}", f"{one * 1e3:.2f}", f"{two * 1e3:.2f}",
                     f"{one / two:.2f}", "yes" if one / two >= 1.8 else "MISSED"])
    lines += ["", "Threads (Workers, wall time per batch):", ""]
    lines += table(["batch", "rows", "1 thread (ms)", "2 threads (ms)", "scaling", ">= 1.8"], rows)
    lines += [""]
    return lines


def dynamics(b: dict, cp: float) -> list[str]:
    """The modal dynamics (bench_dynamics.cpp, docs/dynamics.md): / section_htm/cp, slopes, real time, threads."""
    us = lambda name: b[name]["seconds"] * 1e6  # noqa: E731
    lines = ["## Dynamics (issue 22): / section_htm/cp", "",
             "The prototype's extensors (9 coordinates at 3 sections), seeded states inside the limits; "
             "`dynamic/N`: a runtime section count, for the slope in N.", ""]
    rows = []
    for call in ("mass_matrix", "bias_forces", "forward_dynamics", "inverse_dynamics"):
        three, exact = f"{call}/extensors/msf11/3", f"{call}/extensors/exact/3"
        d3, d6, d12 = (f"{call}/extensors/msf11/dynamic/{n}" for n in (3, 6, 12))
        rows.append([call, f"{us(three):.2f}", f"{b[three]['seconds'] / cp:.0f}", f"{b[exact]['seconds'] / cp:.0f}",
                     f"{us(d3):.2f} / {us(d6):.2f} / {us(d12):.2f}",
                     f"{b[d6]['seconds'] / b[d3]['seconds']:.2f}, {b[d12]['seconds'] / b[d6]['seconds']:.2f}"])
    lines += table(["call", "msf11, 3 sections (us)", "/ cp", "exact / cp", "runtime N = 3 / 6 / 12 (us)",
                    "x per doubling of N"], rows)
    rows = [[kind, f"{us(f'forward_dynamics/{kind}/msf11/3'):.2f}",
             f"{b[f'forward_dynamics/{kind}/msf11/3']['seconds'] / cp:.0f}"]
            for kind in ("extensors", "tendon_pairs", "extensible_bending", "inextensible_bending", "segmented_extensors")]
    lines += ["", "Forward dynamics of every kind, 3 sections, msf11:", ""]
    lines += table(["kind", "us", "/ cp"], rows)
    second = b["simulated_second/semi_implicit_euler/extensors/msf11/3"]["seconds"]
    midpoint = b["simulated_second/implicit_midpoint/extensors/msf11/3"]["seconds"]
    one = b["rollouts/extensors/msf11/3/real_time/threads:1"]["seconds"]
    two = b["rollouts/extensors/msf11/3/real_time/threads:2"]["seconds"]
    fd = b["forward_dynamics/extensors/msf11/3"]["seconds"] / cp
    slope = b["inverse_dynamics/extensors/msf11/dynamic/12"]["seconds"] / b["inverse_dynamics/extensors/msf11/dynamic/6"]["seconds"]
    lines += ["", f"A step: semi-implicit Euler {us('step/semi_implicit_euler/extensors/msf11/3'):.1f} us, "
              f"RK4 {us('step/rk4/extensors/msf11/3'):.1f} us, implicit midpoint "
              f"{us('step/implicit_midpoint/extensors/msf11/3'):.1f} us. A simulated second (1000 steps of 1 ms): "
              f"semi-implicit Euler {second * 1e3:.1f} ms, {1 / second:.0f} x faster than real time; implicit midpoint "
              f"{midpoint * 1e3:.1f} ms, {1 / midpoint:.0f} x. Independent rollouts, wall "
              f"time per simulated second: 1 thread {one * 1e3:.1f} ms, 2 threads {two * 1e3:.1f} ms.", ""]
    targets = [("forward_dynamics/extensors/msf11/3 <= 150 x cp", fd, fd <= 150),
               ("a simulated second at 1 ms >= 50 x faster than real time", 1 / second, 1 / second >= 50),
               ("the same with the implicit midpoint rule", 1 / midpoint, 1 / midpoint >= 50),
               ("inverse dynamics O(N): x per doubling 6 -> 12 sections <= 2.2", slope, slope <= 2.2),
               ("2 threads of rollouts >= 1.8 x one", one / two, one / two >= 1.8)]
    lines += table(["target", "measured", "met"], [[t, f"{v:.3g}", "yes" if ok else "MISSED"] for t, v, ok in targets])
    return lines + [""]


def compile_time(build: pathlib.Path) -> list[str]:
    """The README example at -O2 against a minimal Eigen/Geometry program (median of 3 compiles each)."""
    root = pathlib.Path(__file__).resolve().parent.parent
    readme = (root / "README.md").read_text()
    m = re.search(r"<!-- readme-example:begin -->\n```cpp\n(.*?)```\n<!-- readme-example:end -->", readme, re.S)
    if m is None:
        return []
    work = build / "compile_time"
    work.mkdir(exist_ok=True)
    (work / "readme_example.cpp").write_text(m.group(1))
    (work / "eigen_minimal.cpp").write_text(
        "#include <iostream>\n#include <Eigen/Geometry>\nint main() {\n"
        "  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();\n"
        "  T.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));\n  T.translate(Eigen::Vector3d(0.1, 0, 0));\n"
        "  std::cout << (T * T).matrix() << std::endl;\n}\n")
    import time
    def seconds(source: str) -> float:
        times = []
        for _ in range(3):
            start = time.perf_counter()
            subprocess.run(["c++", "-std=c++17", "-O2", f"-I{root / 'include'}", "-I/usr/include/eigen3", "-c",
                            str(work / source), "-o", str(work / (source + ".o"))], check=True)
            times.append(time.perf_counter() - start)
        return statistics.median(times)
    example, minimal = seconds("readme_example.cpp"), seconds("eigen_minimal.cpp")
    return ["## Compile time (issue 11): the README example at -O2", "",
            f"README example {example:.2f} s, a minimal Eigen/Geometry program {minimal:.2f} s: "
            f"{example / minimal:.2f} x (target <= 1.3: {'yes' if example / minimal <= 1.3 else 'MISSED'}).", ""]


def ik_suites(build: pathlib.Path, out: pathlib.Path) -> list[str]:
    """Cold-start IK on every kind's seeded suites and the position budget study (bench/ik_suites.cpp)."""
    done = subprocess.run([str(build / "bench/ik_suites"), "--targets", "1000", "--csv", str(out / "ik_suites.csv")],
                          capture_output=True, text=True)
    print(done.stdout, flush=True)
    lines = ["## Inverse kinematics on every kind: cold starts, default options (issue 24)", "",
             "1000 seeded reachable targets per suite (the tip pose of a random q in the feasible set), solved from "
             "q = 0 with default options; reached: within 1e-6 m and 1e-5 rad (pose) or 1e-6 m (position), judged "
             "by the forward kinematics. Times also as multiples of section_htm/cp timed by the same program.", ""]
    lines += done.stdout.strip().splitlines()
    lines += ["", "ik_suites: every target reached" if done.returncode == 0 else
              f"ik_suites: NOT every target reached (exit {done.returncode})", ""]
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
        ik1, ik2 = f"ik1_spiral/{model}", f"ik2_line_a/{model}"
        paper = PAPER_TABLE4["cp" if model == "cp" else "msf"] if model in ("cp", "msf11") else ("", "", "", "")
        rows.append([model, fk1_text, f"{ratio(f'fk2_bending/{model}'):.2f}",
                     f"{ratio(ik1):.1f} ({100 * b[ik1]['success']:.0f}%)",
                     f"{ratio(ik2):.1f} ({100 * b[ik2]['success']:.0f}%)", " / ".join(p for p in paper if p)])
    lines += table(["model", "FK1 straight", "FK2 bending", "IK1 spiral", "IK2 line (a)", "paper (FK1/FK2/IK1/IK2)"],
                   rows)
    lines += ["", "IK2 is, as section 5.1 defines it, the tracking of Figure 19 (a): the line at "
              "zxz = (-pi/3, -pi/6, pi/3), 25 points warm-started from a seeded random start, with the pose "
              "solver's default restarts. With eq. 22's offsets line (a) is unreachable (Figure 19's frames, "
              "below), hence 0 % and every restart spent. The same without joint offsets, and all of section "
              "5.4 (lines a-c and the sweep d, the tracking setting: no restarts, 10 ms) with eq. 22:", ""]
    rows = []
    for model in ("cp", "exact", "msf11", f"msf{FULL_ORDER}"):
        a0, all54 = f"ik2_line_a_no_offset/{model}", f"ik2_orientation/{model}"
        rows.append([model, f"{ratio(a0):.1f} ({100 * b[a0]['success']:.0f}%)",
                     f"{b[a0]['seconds'] * 1e6:.1f}", f"{ratio(all54):.1f} ({100 * b[all54]['success']:.0f}%)"])
    lines += table(["model", "IK2 line (a), no offsets", "us per point", "section 5.4 all, eq. 22"], rows) + [""]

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

    spiral = [float(r["microseconds"]) for r in records if r["model"] == "msf11"]
    lines += ["## Targets (issue 11), this run: / section_htm/cp", ""]
    targets = [
        ("arm_jacobian/msf11 <= 3.0", ratio("arm_jacobian/msf11"), 3.0),
        ("arm_jacobian/exact <= 3.0", ratio("arm_jacobian/exact"), 3.0),
        (f"arm_jacobian/msf{FULL_ORDER} <= 3.0", ratio(f"arm_jacobian/msf{FULL_ORDER}"), 3.0),
        ("arm_fk/msf11 <= 0.8", ratio("arm_fk/msf11"), 0.8),
        ("ik1_spiral/msf11 median per point <= 30 (100 % success)", statistics.median(spiral) * 1e-6 / cp, 30.0),
        ("ik_position_cold/msf11 <= 150", ratio("ik_position_cold/msf11"), 150.0),
        ("ik_pose_cold/lbfgs <= 800 (100 % success)", ratio("ik_pose_cold/lbfgs"), 800.0),
    ]
    lines += table(["target", "measured", "met"], [[t, f"{v:.3g}", "yes" if v <= limit else "MISSED"]
                                                   for t, v, limit in targets])
    lines += ["", f"Worst cases: ik1_spiral/msf11 slowest point {max(spiral) * 1e-6 / cp:.0f} x cp "
              f"({max(spiral):.1f} us), success {100 * b['ik1_spiral/msf11']['success']:.0f}%; "
              f"ik_pose_cold/lbfgs success {100 * b['ik_pose_cold/lbfgs']['success']:.0f}%.", ""]
    lines += batch(b, cp) + dynamics(b, cp) + compile_time(args.build)

    lines += section_kinds(b, ratio) + ik_suites(args.build, args.out)
    lines += table3(args.out) + frames_study(args.out) + figure15()
    text = "\n".join(lines)
    (args.out / "report.md").write_text(text + "\n")
    print()
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
