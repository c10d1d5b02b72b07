#!/usr/bin/env bash
# Longer robustness runs: the libFuzzer target fuzz/fuzz_kinematics.cpp, built with Debian's clang
# (installed here if missing) with AddressSanitizer and UndefinedBehaviorSanitizer: every kind, the
# routed arm and batch rows beside poisoned ones.
#   bash scripts/fuzz.sh [seconds=60]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
for p in clang libclang-rt-14-dev libeigen3-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi
mkdir -p build/fuzz/corpus
clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Iinclude \
  -isystem /usr/include/eigen3 fuzz/fuzz_kinematics.cpp -o build/fuzz/fuzz_kinematics
build/fuzz/fuzz_kinematics -max_total_time="$seconds" -max_len=161 build/fuzz/corpus
