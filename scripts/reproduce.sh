#!/usr/bin/env bash
# The main job: set-up, a Release build, the paper's examples, the report (Figure 12, Table 4, Figure 18,
# Table 3 and section 4.2, Figure 19's frames, Figure 15 beside the paper) and every figure, and the
# Python package's figures and cost over C++ (out/python_bench.md), and the dynamics example's figure,
# into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

out=${1:-out}
mkdir -p "$out"
cmake --preset release -DMODALKIN_BUILD_TESTS=OFF >/dev/null
cmake --build --preset release -j "$(nproc)"

for example in quickstart resolved_rate tendon_arm shape_conversion batch dynamics cantilever; do
  "build/release/examples/$example" "$out"
done
for example in msf_accuracy forward_motions tracking orientation_tracking inspection \
               whole_arm_manipulation workspace error_accumulation figure19_frames; do
  "build/release/examples/paper/$example" "$out"
done
.venv/bin/python3 bench/report.py --build build/release --out "$out"  # reads the examples' CSV too
.venv/bin/python3 examples/paper/plot_figures.py "$out" --check
.venv/bin/python3 examples/plot_dynamics.py "$out" --check
# The Python package (the set-up built it for this machine): its figures and its cost over C++.
.venv/bin/python3 python/examples/spiral_tracking.py "$out/python_spiral.png"
.venv/bin/python3 python/examples/workspace_cloud.py "$out/python_workspace.png"
.venv/bin/python3 python/examples/plot_gallery.py "$out/python_plot.png"  # modalkin.plot, each panel checked not blank
.venv/bin/python3 python/examples/shape_sensing.py "$out/python_sensing.png"  # a tracker recording read back through 270 degrees
.venv/bin/python3 python/examples/calibrate_arm.py "$out/python_calibration.png"  # the real arm's parameters fitted to a recording
for example in payload_sag holding_tensions step_ringing randomised_rollouts; do  # the dynamics' first questions
  .venv/bin/python3 python/examples/$example.py "$out/python_$example.png"
done
.venv/bin/python3 python/examples/ray_rollouts.py "$out/python_ray_rollouts.png"  # a local Ray cluster, 1 and 2 workers
.venv/bin/python3 python/bench/bench_python.py --benchmarks build/release/bench/modalkin_benchmarks --out "$out"
.venv/bin/python3 python/bench/bench_dynamics.py --benchmarks build/release/bench/modalkin_benchmarks --out "$out"
.venv/bin/python3 python/bench/bench_viewer.py --out "$out"  # the viewer's solve per move of the target
# The viewer's screenshots (kinematics, and viewer_dynamics.png), by its browser test's own path (headless Chromium).
MODALKIN_VIEWER_SCREENSHOT="$out/viewer.png" .venv/bin/python3 -m pytest -q -p no:cacheprovider \
  python/tests/test_viewer.py
echo "reproduce: report in $out/report.md, figures in $out/*.png"
