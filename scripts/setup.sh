#!/usr/bin/env bash
# Everything modalkin needs, on Debian 12 as root: the toolchain and libraries from Debian's packages,
# a virtual environment (.venv) with the pinned Python packages of the generator, the figures, the
# Python package's build, tests and viewer (viser; Chromium from Debian for its browser test), and the
# Python package itself (pip install . into .venv).
# Idempotent: installs only what is missing; the package rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build libeigen3-dev libnlopt-dev libnlopt-cxx-dev libgtest-dev
          libbenchmark-dev nlohmann-json3-dev python3 python3-venv python3-dev chromium clang-format)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python3 ]; then
  python3 -m venv .venv
fi
stamp=.venv/.requirements
requirements=(codegen/requirements.txt scripts/requirements-figures.txt python/requirements-build.txt
              python/requirements-test.txt python/requirements-view.txt python/requirements-ray.txt)
wanted=$(cat "${requirements[@]}")
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
  .venv/bin/python3 -m pip install -q --disable-pip-version-check "${requirements[@]/#/-r}"
  printf '%s' "$wanted" > "$stamp"
fi

# The Python package, as `pip install .` builds it, in build/python and for this machine's CPU like the
# benchmarks' release build (a plain `pip install .` builds a portable module). The first build is a
# user's, with build isolation (pyproject.toml's pinned build requirements, fetched: CI checks them so);
# later ones reuse build/python without isolation, against the same pins in .venv, and rebuild only
# what changed (the first of them everything once: nanobind's headers are now .venv's).
isolation=--no-build-isolation
[ -d build/python ] || isolation=
.venv/bin/python3 -m pip install -q --disable-pip-version-check $isolation \
  --config-settings=build-dir=build/python --config-settings=cmake.define.MODALKIN_NATIVE=ON .
