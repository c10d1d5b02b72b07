#!/usr/bin/env bash
# The test command: set-up, the generator check, a warnings-as-errors build and the whole ctest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

.venv/bin/python3 codegen/generate.py --check

jobs=$(nproc)
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
ctest --preset ci -j "$jobs"

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer, without what adds compile
# time and no code the rest does not reach: the examples, the reference tests (MODALKIN_REFERENCE_TESTS
# in CMakeLists.txt) and the generator, install and figure checks, which run no project C++.
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"
