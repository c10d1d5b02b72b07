"""The viewer in a real browser: served on a free localhost port, loaded in headless Chromium with
software WebGL, screenshotted; then a slider and the target moved through the viewer's Python API.
Skipped, with the reason, where viser or Chromium is missing (the set-up installs both)."""

import os
import socket
from pathlib import Path

import numpy as np
import pytest

viser = pytest.importorskip("viser", reason="viser is not installed (scripts/setup.sh installs it)")

from modalkin.view import Viewer, browser  # noqa: E402
from modalkin.view.viewer import COLORS  # noqa: E402

if browser.chromium() is None:
    pytest.skip("no Chromium (Debian's chromium package; scripts/setup.sh installs it)", allow_module_level=True)


def section_pixels(png):
    """How many pixels have a section's colour (shaded: within a band around it)."""
    import matplotlib.image

    image = (matplotlib.image.imread(png)[:, :, :3] * 255).astype(int)
    found = 0
    for colour in COLORS[:3]:
        c = np.array(colour)
        # Lit and shaded surfaces scale the colour; compare its direction, not its brightness.
        norm = np.linalg.norm(image, axis=2) + 1e-9
        cosine = (image @ c) / (norm * np.linalg.norm(c))
        found += int(((cosine > 0.995) & (norm > 80)).sum())
    return found


def port_open(port):
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def test_viewer_in_a_browser(tmp_path):
    with Viewer(port=0) as viewer:
        port = viewer.port
        q0, tip0 = viewer.q.copy(), viewer.tip_pose()

        first = browser.screenshot(viewer.url, tmp_path / "first.png")
        drawn = section_pixels(first)
        assert drawn > 800, f"the arm is not on the page ({drawn} pixels of its colours)"

        # A slider, as the panel moves it: forward kinematics follows.
        viewer.sliders[1].value = 0.05
        assert viewer.q[1] == 0.05 and np.array_equal(np.delete(viewer.q, 1), np.delete(q0, 1))
        np.testing.assert_array_equal(viewer.tip_pose(), viewer.arm.pose(viewer.q))
        assert np.linalg.norm(viewer.tip_pose()[:3, 3] - tip0[:3, 3]) > 0.05

        second = browser.screenshot(viewer.url, tmp_path / "second.png")
        assert section_pixels(second) > 800
        import matplotlib.image
        assert np.abs(matplotlib.image.imread(first) - matplotlib.image.imread(second)).max() > 0.2  # it moved

        # The target: a reachable point is solved, an unreachable one gives the closest shape.
        s = viewer.move_target([0.1, 0.05, 0.4])
        assert s.result.ok and viewer.last_solve is s
        assert np.linalg.norm(viewer.tip_pose()[:3, 3] - [0.1, 0.05, 0.4]) <= 1e-9
        assert "converged" in viewer.status.content and "solved in" in viewer.status.content
        if os.environ.get("MODALKIN_VIEWER_SCREENSHOT"):  # the README's screenshot, by this same path
            viewer.move_target([0.15, -0.1, 0.38])
            browser.screenshot(viewer.url, Path(os.environ["MODALKIN_VIEWER_SCREENSHOT"]), size=(1400, 1000))
        s = viewer.move_target([0.0, 0.0, 1.5])
        assert s.result.status.name == "unreachable" and viewer.arm.within_limits(viewer.q)
        assert "closest realizable shape" in viewer.status.content
        viewer.set_mode("pose")
        T = viewer.arm.pose(np.full(9, 0.03))
        s = viewer.move_target(T[:3, 3], viser.transforms.SO3.from_matrix(T[:3, :3]).wxyz)
        assert s.mode == "pose" and s.result.ok
        viewer.set_mode("aim")
        assert viewer.last_solve.mode == "aim"
        assert viewer.solve_times and all(t > 0 for t in viewer.solve_times)

        viewer.play("Spiral", wait=True, fps=1000)
        assert viewer.scenario_report.startswith("Spiral: 100/100 targets reached")
        viewer.play("Whole arm", wait=True, fps=1000)  # switches to the 4-section prototype
        assert viewer.arm.num_sections == 4 and viewer.scenario_report.startswith("Whole arm: 30/30")

        # The panel's kind and model choice rebuild the arm and its sliders.
        viewer.kind_dropdown.value = "extensible bending: 3 sections"
        viewer.model_dropdown.value = "exact"
        assert (viewer.arm.kind, viewer.arm.model, len(viewer.sliders)) == ("extensible_bending", "exact", 9)
        assert viewer.move_target(viewer.arm.pose(viewer.arm.upper_limits * 0.5)[:3, 3]).result.ok
        viewer.show_workspace(5000)
        viewer.kind_dropdown.value = "prototype: 3 extensor sections"
        assert sorted(viewer._arm_nodes) == sorted([f"section{k}" for k in (1, 2, 3)] + [f"joint{k}" for k in (1, 2, 3)])

    assert not port_open(port), "the server is still running"


def test_command_line():
    """python -m modalkin.view serves the page and stops on Ctrl-C."""
    import signal
    import subprocess
    import sys
    import urllib.request

    process = subprocess.Popen([sys.executable, "-m", "modalkin.view", "--port", "0"], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
    try:
        line = ""
        while "modalkin viewer on" not in line:
            line = process.stdout.readline()
            assert line, "the viewer exited before serving"
        url = line.split(" on ")[1].split()[0]
        with urllib.request.urlopen(url, timeout=30) as page:
            assert page.status == 200 and b"<html" in page.read(2000).lower()
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 0
    finally:
        process.kill()


def test_an_arm_of_ones_own():
    """view(arm) shows any arm the package builds; a scenario for the prototype switches to it."""
    import modalkin as mk

    arm = mk.Arm([mk.InextensibleBendingParameters(length=0.2, max_bend=2.0)] * 2, model="exact")
    with Viewer(arm, port=0) as viewer:
        assert viewer.arm is arm and len(viewer.sliders) == 4
        viewer.model_dropdown.value = "msf4"  # no factory for a given arm: it stays
        assert viewer.arm is arm
        viewer.play("Arc", wait=True, fps=1000)
        assert viewer.arm.kind == "extensors" and viewer.arm.num_sections == 3
        assert viewer.scenario_report.startswith("Arc: 100/100")
        viewer.model_dropdown.value = "msf5"  # the prototype again, with a model its bends outrun: said in the panel
        assert "**Warning:**" in viewer._arm_note.content and "beyond its accuracy" in viewer._arm_note.content
