#!/usr/bin/env bash
# The test command: set-up, a warnings-as-errors build and the whole ctest suite (the generator check is
# its codegen_in_sync, which CI=true keeps from skipping: tests/with_venv.py), then the suite again under
# the sanitizers.
set -euo pipefail
cd "$(dirname "$0")/.."

# Each phase's wall time, printed as it ends and summed up at the end (CI's time goes to the builds).
phases=()
phase() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  phases+=("$(printf '%-28s %5d s' "$name" $((SECONDS - start)))")
  echo "[test.sh] $name: $((SECONDS - start)) s"
}

phase "set-up" bash scripts/setup.sh

jobs=$(nproc)
cmake --preset ci >/dev/null
phase "ci build" cmake --build --preset ci -j "$jobs"
phase "ci tests" ctest --preset ci -j "$jobs"

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer, without what adds compile
# time and no code the rest does not reach: the examples, the reference tests (MODALKIN_REFERENCE_TESTS
# in CMakeLists.txt) and the generator, install and figure checks, which run no project C++.
cmake --preset asan >/dev/null
phase "asan build" cmake --build --preset asan -j "$jobs"
phase "asan tests" ctest --preset asan -j "$jobs"

printf '[test.sh] %s\n' "${phases[@]}" "$(printf '%-28s %5d s' total $SECONDS)"
