"""modalkin.Dynamics' cost over the C++ library, measured in one run (docs/python.md, "Dynamics"):

- dyn.forward_dynamics(q, v, tau) on the prototype (a runtime-sized arm, as Python's are) against the
  C++ call on the same arm type (forward_dynamics/extensors/msf11/dynamic/3);
- modalkin.simulate of one rollout, 1000 steps of 1 ms, per step, against the C++ loop of try_step
  (step/semi_implicit_euler/extensors/msf11/dynamic/3);
- 10^3 rollouts of 100 steps in one call, on 1 and on 2 threads.

    .venv/bin/python3 python/bench/bench_dynamics.py --benchmarks build/release/bench/modalkin_benchmarks --out out

Timings are ratios within this run; each figure is the best of 3 rounds of C++ then Python.
"""

import argparse
import json
import subprocess
import sys
import timeit
from pathlib import Path

import numpy as np

import modalkin as mk

ROUNDS = 3
CPP = ["section_htm/cp", "forward_dynamics/extensors/msf11/dynamic/3", "step/semi_implicit_euler/extensors/msf11/dynamic/3"]


def best(statement, names, number, repeat):
    return min(timeit.repeat(statement, globals=names, number=number, repeat=repeat)) / number


def cpp_times(benchmarks):
    pattern = "^(" + "|".join(CPP) + ")$"
    out = subprocess.run([benchmarks, f"--benchmark_filter={pattern}", "--benchmark_format=json",
                          "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                          "--benchmark_min_time=0.2"], check=True, capture_output=True, text=True).stdout
    times = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            times[b["run_name"]] = b["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3}[b["time_unit"]]
    missing = set(CPP) - set(times)
    if missing:
        sys.exit(f"bench_dynamics: {benchmarks} did not run {sorted(missing)}")
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--benchmarks", required=True, help="the C++ Google Benchmark binary (release build)")
    parser.add_argument("--out", default="out", help="where python_dynamics_bench.md and .json go")
    args = parser.parse_args()

    dyn = mk.prototype_dynamics(mk.prototype_arm("msf11"))
    rng = np.random.default_rng(4)
    q = rng.uniform(0.0, 0.06, 9)
    v = np.zeros(9)
    tau = np.full(9, 21.0)  # as the C++ benchmarks: about the force that holds the arm
    Q0 = rng.uniform(0.0, 0.06, (1000, 9))
    g = {"mk": mk, "dyn": dyn, "q": q, "v": v, "tau": tau, "Q0": Q0}
    cpp, py = {}, {}
    for _ in range(ROUNDS):
        for k, t in cpp_times(args.benchmarks).items():
            cpp[k] = min(cpp.get(k, t), t)
        for k, t in {
            "forward_dynamics": best("dyn.forward_dynamics(q, v, tau)", g, 5000, 7),
            "simulate_step": best("mk.simulate(dyn, q, v, tau, duration=1.0, dt=1e-3)", g, 3, 5) / 1000,
            "rollouts_1": best("mk.simulate(dyn, Q0, None, tau, duration=0.1, record_every=100, threads=1)", g, 1, 3),
            "rollouts_2": best("mk.simulate(dyn, Q0, None, tau, duration=0.1, record_every=100, threads=2)", g, 1, 3),
        }.items():
            py[k] = min(py.get(k, t), t)

    fd, step = cpp["forward_dynamics/extensors/msf11/dynamic/3"], cpp["step/semi_implicit_euler/extensors/msf11/dynamic/3"]
    lines = [
        "| | Python | C++ | Python - C++ | Python / C++ |",
        "|---|---|---|---|---|",
        f"| forward_dynamics(q, v, tau), prototype msf11 | {py['forward_dynamics'] * 1e9:.0f} ns | {fd * 1e9:.0f} ns "
        f"| {(py['forward_dynamics'] - fd) * 1e9:.0f} ns | {py['forward_dynamics'] / fd:.3f} |",
        f"| simulate, one rollout of 1000 steps: per step | {py['simulate_step'] * 1e9:.0f} ns | {step * 1e9:.0f} ns "
        f"| {(py['simulate_step'] - step) * 1e9:.0f} ns | {py['simulate_step'] / step:.3f} |",
        "",
        f"10^3 rollouts of 100 steps in one simulate call: {py['rollouts_1'] * 1e3:.0f} ms on 1 thread, "
        f"{py['rollouts_2'] * 1e3:.0f} ms on 2: {py['rollouts_1'] / py['rollouts_2']:.2f} x.",
        f"section_htm/cp in the same run: {cpp['section_htm/cp'] * 1e9:.1f} ns.",
    ]
    text = "\n".join(lines)
    print(text)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "python_dynamics_bench.md").write_text(
        "# modalkin.Dynamics against C++ (python/bench/bench_dynamics.py)\n\n" + text + "\n")
    (out / "python_dynamics_bench.json").write_text(json.dumps({"python_s": py, "cpp_s": cpp}, indent=1) + "\n")
    met = (py["forward_dynamics"] - fd <= 1e-6 and py["simulate_step"] <= 1.2 * step
           and py["rollouts_1"] / py["rollouts_2"] >= 1.8)
    print("targets (forward_dynamics <= 1 us over C++, simulate within 1.2 x, 2 threads >= 1.8 x):",
          "met" if met else "MISSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
