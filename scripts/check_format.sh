#!/usr/bin/env bash
# The C++ sources follow .clang-format (clang-format 14, Debian 12's): exits 1 naming each file that
# does not. `--fix` rewrites them. The generated headers are the generator's business (codegen_in_sync).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.hpp' '*.cpp' | grep -v '^include/modalkin/generated/')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "check_format: $f does not follow .clang-format (bash scripts/check_format.sh --fix)"
    bad=1
  fi
done
exit $bad
