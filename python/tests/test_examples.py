"""The Python examples run and draw their figures (the workspace with fewer configurations)."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(*args):
    return subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=600)


def test_quickstart():
    out = run(EXAMPLES / "quickstart.py")
    assert out.returncode == 0, out.stderr
    assert "SolveResult(status=converged" in out.stdout


@pytest.mark.parametrize("script, extra", [("spiral_tracking.py", []), ("workspace_cloud.py", ["20000"]),
                                           ("payload_sag.py", []), ("holding_tensions.py", []),
                                           ("step_ringing.py", []), ("randomised_rollouts.py", ["200"]),
                                           ("plot_gallery.py", []), ("shape_sensing.py", []),
                                           ("calibrate_arm.py", [])])
def test_figure_examples(tmp_path, script, extra):
    pytest.importorskip("matplotlib")
    png = tmp_path / (script[:-3] + ".png")
    out = run(EXAMPLES / script, png, *extra)
    assert out.returncode == 0, out.stdout + out.stderr
    assert png.stat().st_size > 20_000  # drawn, not a blank canvas
    if script == "spiral_tracking.py":
        assert out.stdout.startswith("100/100 converged")
    if script in ("payload_sag.py", "step_ringing.py"):
        assert "converged" in out.stdout, out.stdout
    if script == "shape_sensing.py":
        assert out.stdout.startswith("150/150 frames read ok"), out.stdout
    if script == "calibrate_arm.py":
        assert out.stdout.startswith("calibration ok: 16 parameters"), out.stdout
    if script == "holding_tensions.py":
        assert out.stdout.rstrip().endswith("(ok)"), out.stdout
