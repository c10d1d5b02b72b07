"""Runs a test's Python command with the interpreter that has what it needs, or skips it.

ctest runs the Python-based tests (the generator check, the figures, the Python package's tests)
through this, with any python3: it takes the set-up's .venv (scripts/setup.sh) when that has the
modules, else this interpreter when it has them, else prints why and exits 77, which ctest reports
as skipped (SKIP_RETURN_CODE). So a plain `cmake -B build && ctest` on a machine without them skips
these tests and says why, rather than failing on an import. In CI (CI=true) nothing may be skipped:
a missing interpreter or module is a failure there.

A modalkin module built from other sources than the checkout's (the set-up not rerun after a change)
is a failure everywhere: its build fingerprint (modalkin._build.SOURCE_HASH, python/fingerprint.cmake)
must be the checkout's.

    python3 tests/with_venv.py --needs sympy,mpmath -- codegen/generate.py --check
"""

import argparse
import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SKIP = 77


def missing(python, modules):
    """The modules `python` cannot import (all of them when it does not run)."""
    probe = "import importlib.util, sys; print(','.join(m for m in sys.argv[1:] if importlib.util.find_spec(m) is None))"
    try:
        out = subprocess.run([python, "-c", probe, *modules], capture_output=True, text=True, timeout=60)
    except OSError:
        return list(modules)
    return [m for m in out.stdout.strip().split(",") if m] if out.returncode == 0 else list(modules)


def source_hash():
    """The checkout's fingerprint, as python/fingerprint.cmake computes it for the built package."""
    files = [p for pattern in ("include/**/*.hpp", "instances/**/*", "python/src/**/*", "python/modalkin/**/*.py")
             for p in ROOT.glob(pattern) if p.is_file()]
    names = sorted({p.relative_to(ROOT).as_posix() for p in files} | {"python/CMakeLists.txt"})
    lines = "".join(f"{n} {hashlib.sha256((ROOT / n).read_bytes()).hexdigest()}\n" for n in names)
    return hashlib.sha256(lines.encode()).hexdigest()


def built_hash(python):
    probe = "import modalkin._build as b; print(b.SOURCE_HASH)"
    out = subprocess.run([python, "-c", probe], capture_output=True, text=True, timeout=60)
    return out.stdout.strip() if out.returncode == 0 else f"none ({out.stderr.strip().splitlines()[-1:]})"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--needs", default="", help="comma-separated modules the command imports")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- then the interpreter's arguments")
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    needs = [m for m in args.needs.split(",") if m]
    candidates = [str(ROOT / ".venv" / "bin" / "python3"), sys.executable]
    reasons = []
    for python in candidates:
        if not Path(python).exists():
            reasons.append(f"{python}: not there")
            continue
        lacking = missing(python, needs)
        if not lacking:
            built, checkout = (built_hash(python), source_hash()) if "modalkin" in needs else (None, None)
            if built != checkout:
                print(f"FAILED: the modalkin module of {python} was built from other sources than this checkout's "
                      f"(fingerprint {built}, checkout {checkout}); `bash scripts/setup.sh` rebuilds it")
                return 1
            sys.stdout.flush()
            os.execv(python, [python, *command])
        reasons.append(f"{python}: no {', '.join(lacking)}")
    verdict = "FAILED (CI=true: nothing may be skipped)" if os.environ.get("CI") == "true" else "SKIPPED"
    print(f"{verdict}: no Python with {', '.join(needs)} ({'; '.join(reasons)}); "
          "`bash scripts/setup.sh` installs them in .venv")
    return 1 if os.environ.get("CI") == "true" else SKIP


if __name__ == "__main__":
    sys.exit(main())
