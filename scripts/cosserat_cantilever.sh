#!/usr/bin/env bash
# The modal model beside a Cosserat rod (docs/dynamics.md, "What the model neglects"): builds and runs
# examples/cantilever.cpp, installs the pinned PyElastica into the set-up's .venv (the first time) and
# runs scripts/cosserat_cantilever.py on the same section. Optional: about five minutes, after
# `bash scripts/setup.sh`.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python3 ] || bash scripts/setup.sh
.venv/bin/python3 -m pip install -q --disable-pip-version-check -r scripts/requirements-cosserat.txt
cmake --preset release >/dev/null
cmake --build --preset release --target cantilever
out=build/release/cosserat
mkdir -p "$out"
build/release/examples/cantilever "$out"
.venv/bin/python3 scripts/cosserat_cantilever.py "$out/cantilever.csv"
