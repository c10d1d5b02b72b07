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

# The same suite under AddressSanitizer and UndefinedBehaviorSanitizer (the generator, install and
# figure checks, which run no project C++, are left out there).
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"
