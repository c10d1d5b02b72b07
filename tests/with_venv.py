"""Runs a test's Python command with the interpreter that has what it needs, or skips it.

ctest runs the Python-based tests (the generator check, the figures, the Python package's tests)
through this, with any python3: it takes the set-up's .venv (scripts/setup.sh) when that has the
modules, else this interpreter when it has them, else prints why and exits 77, which ctest reports
as skipped (SKIP_RETURN_CODE). So a plain `cmake -B build && ctest` on a machine without them skips
these tests and says why, rather than failing on an import.

    python3 tests/with_venv.py --needs sympy,mpmath -- codegen/generate.py --check
"""

import argparse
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
            sys.stdout.flush()
            os.execv(python, [python, *command])
        reasons.append(f"{python}: no {', '.join(lacking)}")
    print(f"SKIPPED: no Python with {', '.join(needs)} ({'; '.join(reasons)}); "
          "`bash scripts/setup.sh` installs them in .venv")
    return SKIP


if __name__ == "__main__":
    sys.exit(main())
