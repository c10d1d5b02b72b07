#!/usr/bin/env bash
# Everything modalkin needs, on Debian 12 as root: the toolchain and libraries from Debian's packages,
# a virtual environment (.venv) with the pinned Python packages of the generator, the figures, the
# Python package's build, tests and viewer (viser; Chromium from Debian for its browser test), and the
# Python package itself (pip install . into .venv), compiled through ccache.
# Idempotent: installs only what is missing; the package rebuilds only what changed. Each step says
# what it does and how long it took: the first run's time is the Python module's compile (about 9 of
# its 11 minutes on the 2-core machine: docs/build_times.md).
set -euo pipefail
cd "$(dirname "$0")/.."
step() { echo "setup: $*"; }
took() { echo "setup:   done in $((SECONDS - $1)) s"; }

packages=(build-essential cmake ninja-build libeigen3-dev libnlopt-dev libnlopt-cxx-dev libgtest-dev
          libbenchmark-dev nlohmann-json3-dev python3 python3-venv python3-dev chromium clang-format ccache)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  start=$SECONDS
  step "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  took $start
fi

if [ ! -x .venv/bin/python3 ]; then
  python3 -m venv .venv
fi
stamp=.venv/.requirements
requirements=(codegen/requirements.txt scripts/requirements-figures.txt python/requirements-build.txt
              python/requirements-test.txt python/requirements-view.txt python/requirements-ray.txt)
wanted=$(cat "${requirements[@]}")
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
  start=$SECONDS
  step "installing the pinned Python packages into .venv (${requirements[*]})"
  .venv/bin/python3 -m pip install -q --disable-pip-version-check "${requirements[@]/#/-r}"
  printf '%s' "$wanted" > "$stamp"
  took $start
fi

# The Python package, as `pip install .` builds it, in build/python and for this machine's CPU like the
# benchmarks' release build (a plain `pip install .` builds a portable module). Always without build
# isolation, against .venv's pins of the same build requirements (python/requirements-build.txt, which
# python/tests/test_build_pins.py holds equal to pyproject.toml's): an isolated first build would put
# nanobind's headers in a temporary folder, and the next build, seeing them in .venv, would compile
# the whole module again. So the README's two commands in a row compile it once.
start=$SECONDS
step "building the Python package (build/python; the first time compiles the module, about 10 min on 2 cores)"
# pip is quiet while ninja compiles: a line a minute says how far it is (object files written since
# the build began, of all the module's).
stamp=$(mktemp)
progress() {
  while sleep 60; do
    local done_units all
    done_units=$(find build/python -name '*.o' -newer "$stamp" 2>/dev/null | wc -l)
    all=$( [ -f build/python/build.ninja ] && grep -c '^build [^:]*\.o:' build/python/build.ninja || echo '?')
    echo "setup:   $((SECONDS - start)) s: $done_units units compiled (the module has $all)"
  done
}
progress &
reporter=$!
trap 'kill $reporter 2>/dev/null || true; rm -f "$stamp"' EXIT
.venv/bin/python3 -m pip install -q --disable-pip-version-check --no-build-isolation \
  --config-settings=build-dir=build/python --config-settings=cmake.define.MODALKIN_NATIVE=ON .
kill $reporter 2>/dev/null || true
rm -f "$stamp"
took $start
