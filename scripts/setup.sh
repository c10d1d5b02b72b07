#!/usr/bin/env bash
# Everything modalkin needs, on Debian 12 as root: the toolchain and libraries from Debian's packages,
# and a virtual environment (.venv) with the pinned Python packages of the generator and the figures.
# Idempotent: installs only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build libeigen3-dev libnlopt-dev libnlopt-cxx-dev libgtest-dev
          libbenchmark-dev python3 python3-venv)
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
wanted=$(cat codegen/requirements.txt scripts/requirements-figures.txt)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
  .venv/bin/python3 -m pip install -q --disable-pip-version-check -r codegen/requirements.txt \
    -r scripts/requirements-figures.txt
  printf '%s' "$wanted" > "$stamp"
fi
