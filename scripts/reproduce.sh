#!/usr/bin/env bash
# The main job: set-up, a Release build, the benchmark report (Figure 12, Table 4, Figure 18 beside the
# paper), the paper's examples and every figure, all into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

out=${1:-out}
mkdir -p "$out"
cmake --preset release -DMODALKIN_BUILD_TESTS=OFF >/dev/null
cmake --build --preset release -j "$(nproc)"

.venv/bin/python3 bench/report.py --build build/release --out "$out"
for example in msf_accuracy quickstart forward_motions tracking orientation_tracking inspection \
               whole_arm_manipulation workspace resolved_rate; do
  "build/release/examples/$example" "$out"
done
.venv/bin/python3 examples/plot_figures.py "$out" --check
echo "reproduce: report in $out/report.md, figures in $out/*.png"
