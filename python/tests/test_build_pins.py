"""The set-up builds the package without build isolation, against python/requirements-build.txt's pins
(scripts/setup.sh says why); a plain `pip install .` builds it against pyproject.toml's. They must be
the same pins, or the package CI tests is not the one a user builds."""

import pathlib
import re
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pins(lines):
    out = {}
    for line in lines:
        line = line.split("#", 1)[0].strip()
        m = re.fullmatch(r"([A-Za-z0-9_.-]+)\s*==\s*([^\s;]+)", line)
        if m:
            out[m.group(1).lower()] = m.group(2)
    return out


def test_the_build_requirements_are_pinned_alike():
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    isolated = pins(pyproject["build-system"]["requires"])
    venv = pins((ROOT / "python" / "requirements-build.txt").read_text().splitlines())
    assert isolated, "pyproject.toml pins no build requirement"
    assert isolated == venv, f"pyproject.toml {isolated} != python/requirements-build.txt {venv}"


def test_the_pin_reader_reads_both_forms():
    assert pins(["nanobind==2.9.2", "numpy>=1.24", "# scikit-build-core==0.1", "a-b == 1.0  # why"]) == {
        "nanobind": "2.9.2",
        "a-b": "1.0",
    }
