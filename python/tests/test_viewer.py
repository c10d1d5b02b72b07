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


def section_centroid(png):
    """The mean pixel position (row, column) of the sections' colours."""
    import matplotlib.image

    image = (matplotlib.image.imread(png)[:, :, :3] * 255).astype(int)
    norm = np.linalg.norm(image, axis=2) + 1e-9
    mask = np.zeros(image.shape[:2], dtype=bool)
    for colour in COLORS[:3]:
        c = np.array(colour)
        mask |= ((image @ c) / (norm * np.linalg.norm(c)) > 0.995) & (norm > 80)
    return np.argwhere(mask).mean(axis=0)


def port_open(port):
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def test_viewer_in_a_browser(tmp_path):
    with Viewer(port=0) as viewer:
        viewer.pose_options["max_time"] = float("inf")  # outcomes that do not hang on the machine's load
        port = viewer.port
        q0, tip0 = viewer.q.copy(), viewer.tip_pose()

        first = browser.screenshot(viewer.url, tmp_path / "first.png")
        drawn = section_pixels(first)
        assert drawn > 800, f"the arm is not on the page ({drawn} pixels of its colours)"

        # A slider, as the panel moves it: forward kinematics follows, and the drawn tip frame with it (the
        # joints the test expects, not the viewer's own q; the tube: test_the_tube_is_drawn_around...).
        viewer.sliders[1].value = 0.05
        expected = q0.copy()
        expected[1] = 0.05
        np.testing.assert_array_equal(viewer.q, expected)
        T = viewer.arm.pose(expected)
        np.testing.assert_allclose(viewer._tip.position, T[:3, 3], rtol=0, atol=1e-6)
        assert np.linalg.norm(viewer.tip_pose()[:3, 3] - tip0[:3, 3]) > 0.05

        second = browser.screenshot(viewer.url, tmp_path / "second.png")
        assert section_pixels(second) > 800
        import matplotlib.image
        assert np.abs(matplotlib.image.imread(first) - matplotlib.image.imread(second)).max() > 0.2  # it moved
        # ... and the change is the arm's: its pixels' centroid moved, not only the panel's readout.
        assert np.linalg.norm(section_centroid(first) - section_centroid(second)) > 3.0

        # The target: a reachable point is solved, an unreachable one gives the closest shape.
        s = viewer.move_target([0.1, 0.05, 0.4])
        assert s.result.ok and viewer.last_solve is s
        assert np.linalg.norm(viewer.tip_pose()[:3, 3] - [0.1, 0.05, 0.4]) <= 1e-9
        assert "converged" in viewer.status.content and "solved in" in viewer.status.content
        if os.environ.get("MODALKIN_VIEWER_SCREENSHOT"):  # the README's screenshot, by this same path
            viewer.move_target([0.15, -0.1, 0.38])
            with browser.Page(viewer.url, size=(1400, 1000)) as page:  # once the panel is on the page
                page.screenshot(Path(os.environ["MODALKIN_VIEWER_SCREENSHOT"]), showing="Target (inverse kinematics)")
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
        assert len(viewer.scenario_solves) == 100
        for step, solve in viewer.scenario_solves:  # the report's count, judged by the arm's own pose
            reached = viewer.arm.pose(solve.result.q, step.xi if step.xi is not None else viewer.arm.num_sections)[:3, 3]
            assert np.linalg.norm(reached - step.position) <= 1e-9 * (1 + 1e-9), step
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


def serve_from_command_line(*args):
    """python -m modalkin.view on a free port, and its URL once it serves."""
    import subprocess
    import sys

    process = subprocess.Popen([sys.executable, "-m", "modalkin.view", "--port", "0", *args], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
    line = ""
    while "modalkin viewer on" not in line:
        line = process.stdout.readline()
        if not line:
            process.kill()
            raise AssertionError("the viewer exited before serving")
    return process, line.split(" on ")[1].split()[0]


def test_command_line():
    """python -m modalkin.view serves the page and stops on Ctrl-C."""
    import signal
    import urllib.request

    process, url = serve_from_command_line()
    try:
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
        # The panel says which arm it shows: one's own, in its own model.
        label = "your arm: inextensible_bending: 2 sections"
        assert viewer.kind_dropdown.value == label and viewer.kind_dropdown.options[-1] == label
        assert viewer.model_dropdown.value == "exact"
        viewer.model_dropdown.value = "msf4"  # one's own arm, in the model chosen
        assert viewer.arm.model == "msf4" and viewer.arm.sections == arm.sections
        assert viewer.kind_dropdown.value == label
        viewer.kind_dropdown.value = "prototype: 3 extensor sections"
        viewer.kind_dropdown.value = label  # and back to it
        assert viewer.arm.kind == "inextensible_bending" and viewer.arm.model == "msf4"
        viewer.play("Arc", wait=True, fps=1000)
        assert viewer.arm.kind == "extensors" and viewer.arm.num_sections == 3
        assert viewer.kind_dropdown.value == "prototype: 3 extensor sections"
        assert viewer.scenario_report.startswith("Arc: 100/100")
        viewer.model_dropdown.value = "msf5"  # the prototype again, with a model its bends outrun: said in the panel
        assert "**Warning:**" in viewer._arm_note.content and "beyond its accuracy" in viewer._arm_note.content


def colour_pixels(png, colours, threshold=0.995):
    """Pixels within a band of any of the hex colours' directions (the energy plot's lines)."""
    import matplotlib.image

    image = (matplotlib.image.imread(png)[:, :, :3] * 255).astype(int)
    norm = np.linalg.norm(image, axis=2) + 1e-9
    found = 0
    for colour in colours:
        c = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])
        found += int((((image @ c) / (norm * np.linalg.norm(c)) > threshold) & (norm > 80)).sum())
    return found


def wait_simulated(live, until, wall_limit=600.0):
    """Until the simulation's clock reads `until` s (a safety stop after wall_limit s of wall time):
    what a test waits for is simulated time, at whatever pace the machine runs it."""
    import time

    deadline = time.perf_counter() + wall_limit
    while live.time < until and time.perf_counter() < deadline:
        time.sleep(0.05)


def test_dynamics_mode_in_a_browser(tmp_path):
    """The dynamics mode: the bent prototype hung under gravity swings down between two screenshots with
    the force sliders at rest, draws its energy, applies a slider's force, comes to rest at the statics
    answer, sags further with a payload, follows a dragged target by computed torque, and gives tendon
    tensions for a tendon arm. Forces typed into the page reach the simulation. Nothing here is timed:
    the delays are printed, and bench_viewer.py measures them."""
    import time

    import matplotlib.image

    import modalkin as mk
    from modalkin.view.live import MAX_LAG
    from modalkin.view.viewer import ENERGY_COLORS

    with Viewer(port=0) as viewer:
        viewer.set_joint(1, 0.05)
        upright = viewer.arm
        live = viewer.start_dynamics(play=False)
        rest_tip = viewer.arm.pose(live.q)[:3, 3]
        first = browser.screenshot(viewer.url, tmp_path / "at_rest.png", size=(1280, 1000))
        assert section_pixels(first) > 800 and live.time == 0.0

        live.play()
        started, simulated0 = time.perf_counter(), live.time
        while live.time - simulated0 < 5.0 and time.perf_counter() - started < 600.0:  # 5 s simulated, at any pace
            time.sleep(0.05)
        wall, simulated = time.perf_counter() - started, live.time - simulated0
        # How fast it runs is the machine's (python/bench/bench_viewer.py measures it); that it runs is the
        # code's. Its pace against the wall clock: test_real_time_clock_keeps_the_wall_clocks_pace.
        print(f"{simulated:.3f} s simulated in {wall:.3f} s of wall time, {live.lagging} frame(s) behind")
        assert simulated >= 5.0, "the simulation did not advance"
        assert live.status == mk.StepStatus.ok and np.array_equal(live.tau, live.rest_forces)
        assert np.linalg.norm(viewer.arm.pose(live.q)[:3, 3] - rest_tip) > 0.05, "it did not move under gravity"
        second = browser.screenshot(viewer.url, tmp_path / "under_gravity.png", size=(1280, 1000))
        assert np.abs(matplotlib.image.imread(first) - matplotlib.image.imread(second)).max() > 0.2
        t, kinetic, potential, total = viewer.energy_plot.data
        assert len(t) > 100 and np.all(np.diff(t) > 0) and np.all(np.isfinite(total)) and kinetic.max() > 0
        assert colour_pixels(second, ENERGY_COLORS) > 150, "the energy plot is not on the page"
        assert "simulated / wall time" in viewer._dynamics_note.content

        # A force slider as the panel moves it: in the simulation's applied forces (how soon is
        # bench_viewer.py's figure; a step is taken as soon as a control moves, real_time.py).
        delays = []
        for j, push in ((0, 1.0), (4, -1.0), (8, 0.5)):
            value = float(live.rest_forces[j] + push)
            moved = time.perf_counter()
            viewer.set_force(j, value)
            while live.applied_tau[j] != value and time.perf_counter() - moved < 60.0:
                time.sleep(0.001)
            delays.append(time.perf_counter() - moved)
            assert live.applied_tau[j] == value, f"force {j} not applied"
        print("slider moves applied after (ms):", [round(1000 * d, 1) for d in delays])

        # The same typed into the page (its slider's number box), while it draws the live arm, once the
        # page has settled: its first draws compile shaders, seconds of main-thread work in software WebGL.
        from modalkin.view import responsiveness

        with browser.Page(viewer.url) as page:
            waited, busy = responsiveness.wait_until_ready(page, viewer)
            print(f"the page settled {waited:.2f} s after its panel appeared ({busy:.2f} s of long tasks)")
            page_delays = []
            for k, j in enumerate((0, 4, 8, 1, 5, 2, 6, 3, 7, 0)):
                value = float(round(live.rest_forces[j]) + 1 + 0.5 * k)
                page_delays.append(responsiveness.type_force(page, viewer, j, value))
                time.sleep(0.05)
            print("typed in the page, applied after (ms):", [round(1000 * d, 1) for d in page_delays])
            # type_force raises unless the simulation applied each value: that it arrives is the test's.
            assert len(page_delays) == 10
        time.sleep(0.5)  # the page's last update in flight lands first (viser resends a control's value 50 ms on)
        viewer._on_run("Reset")  # the panel's Reset: the start pose at rest, the sliders at rest
        # Still playing: the loop may have taken a frame's steps since (at most MAX_LAG of them).
        assert live.time <= MAX_LAG + 1e-9 and all(s.value == f for s, f in zip(viewer._force_sliders, live.rest_forces))

        # At rest, where the statics says (the time scale only speeds the wait).
        viewer.set_time_scale(4.0)  # at rest after about 20 s simulated, 5 s of wall time
        deadline = time.perf_counter() + 600.0  # a safety stop only: the wait is in simulated time
        while time.perf_counter() < deadline and live.time < 160.0:
            q_statics, status = live.statics()
            if np.abs(live.v).max() < 1e-3 and np.abs(live.q - q_statics).max() < 1e-4:
                break
            time.sleep(0.25)
        q_statics, status = viewer.show_statics()
        assert status == mk.StaticsStatus.converged
        assert np.abs(live.q - q_statics).max() < 1e-4 and np.abs(live.v).max() < 1e-3, \
            (live.time, live.q - q_statics, live.v, live.tau - live.rest_forces)
        assert len(viewer._ghosts) == 2
        tip = viewer.arm.pose(q_statics)[:3, 3]
        viewer.set_payload(50.0)  # g
        assert live.payload == 0.05
        assert viewer.arm.pose(live.statics()[0])[2, 3] < tip[2] - 1e-3  # hanging lower with 50 g
        if os.environ.get("MODALKIN_VIEWER_SCREENSHOT"):  # docs/viewer.md's, by this same path
            time.sleep(1.5)
            viewer.show_statics()
            path = Path(os.environ["MODALKIN_VIEWER_SCREENSHOT"]).with_name("viewer_dynamics.png")
            with browser.Page(viewer.url, size=(1400, 1000)) as page:  # once the panel shows the simulation
                page.screenshot(path, showing="simulated / wall time")

        # A dragged target, followed by computed torque.
        goal = viewer.arm.pose(live.q)[:3, 3] + [0.03, 0.02, 0.0]
        s = viewer.move_target(goal)
        assert s.mode == "computed torque" and s.result.ok
        wait_simulated(live, live.time + 3.0)  # the path takes 0.6 s
        assert np.linalg.norm(viewer.arm.pose(live.q)[:3, 3] - goal) < 1e-4
        assert "computed torque follows the target" in viewer._dynamics_note.content

        viewer.stop_dynamics()
        assert viewer.live is None and viewer.arm is upright and not viewer._ghosts
        assert viewer._joints_folder.visible and viewer.q[1] == 0.05

        viewer.kind_dropdown.value = "tendon pairs, routed motors: 3 sections"
        motors = viewer.q.copy()
        live = viewer.start_dynamics(play=False)  # from the pose on screen, its motors mapped to the sections
        from modalkin.view.live import CEILING
        np.testing.assert_allclose(viewer.arm.pose(live.q), CEILING @ viewer._kinematic_state[0].pose(motors),
                                   atol=1e-12)
        live.play()
        wait_simulated(live, 0.5)
        assert live.status == mk.StepStatus.ok and live.time >= 0.5
        tensions, tension_status = live.tensions
        assert tensions.shape == (12,) and np.all(tensions >= 0) and tension_status == mk.TensionStatus.ok
        assert "tendon tensions (N)" in viewer._dynamics_note.content
        assert "its motors mapped" in viewer._dynamics_note.content


def test_an_arm_file_in_a_browser(tmp_path):
    """python -m modalkin.view --arm my_arm.json: the file's arm is on the page, its physics are the
    dynamics mode's; a file with a mistake is refused before a server starts, naming the field."""
    import signal
    import subprocess
    import sys
    import time

    import modalkin as mk

    arm = mk.Arm([mk.TendonPairsParameters(length=0.15, radius=0.0125, max_pull=0.015)] * 3, model="exact",
                 routed=True)
    physics = [mk.SectionPhysics(0.05, disc_radius=0.0125, bending_stiffness=0.015, joint_damping=30.0,
                                 limit_stiffness=1e4)] * 3
    path = tmp_path / "tendon_arm.json"
    mk.Dynamics(arm, physics).save(path)

    bad = tmp_path / "bad.json"
    bad.write_text(path.read_text().replace('"radius": 0.0125', '"radius": "12.5 mm"', 1))
    refused = subprocess.run([sys.executable, "-m", "modalkin.view", "--arm", str(bad), "--port", "0"],
                             capture_output=True, text=True, timeout=120)
    assert refused.returncode == 2 and "/sections/0/radius" in refused.stderr, refused.stderr

    with Viewer(port=0) as viewer:  # the same call the command line makes, checked from Python
        viewer.open_arm_file(path)
        assert viewer.arm.routed and viewer.arm.kind == "tendon_pairs" and viewer.arm_file == str(path)
        viewer.start_dynamics()
        assert viewer.live.physics[0].bending_stiffness == 0.015 and viewer.live.physics[2].joint_damping == 30.0
        viewer.stop_dynamics()
        viewer.select_arm("prototype: 3 extensor sections")  # the panel's arms drop the file's physics
        assert viewer.arm_file is None

    process, url = serve_from_command_line("--arm", str(path))
    try:
        with browser.Page(url) as page:
            deadline = time.perf_counter() + 60
            shown = "(document.body ? document.body.innerText : '').includes('tendon_arm.json')"
            while not page.evaluate(shown) and time.perf_counter() < deadline:
                time.sleep(0.2)
            assert page.evaluate(shown), "the arm file's name is not in the page's panel"
        shot = browser.screenshot(url, tmp_path / "arm_file.png")
        drawn = section_pixels(shot)
        assert drawn > 800, f"the file's arm is not on the page ({drawn} pixels of its colours)"
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 0
    finally:
        process.kill()


def test_an_arm_file_with_its_own_base_is_shown_and_simulated_at_that_base():
    """A file's base is the arm's base in the dynamics mode too (the tendon arm hung from its own
    ceiling mount hangs, it does not stand up on a second ceiling); the panel's Kind and Model boxes
    name the file's arm, in the page as in Python; the sliders start at the joints, within the limits."""
    import time

    import modalkin as mk

    file_arm = mk.Arm.load(mk.TENDON_ARM_FILE)
    with Viewer(port=0) as viewer:
        viewer.open_arm_file(mk.TENDON_ARM_FILE)
        label = "arm file: ceiling_tendon_arm.json"
        assert viewer.kind_dropdown.value == label and viewer.model_dropdown.value == "exact"
        lower, upper = viewer.arm.lower_limits, viewer.arm.upper_limits
        for slider, q, lo, hi in zip(viewer.sliders, viewer.q, lower, upper):
            assert slider.min == lo and slider.max == hi and slider.value == q and lo <= q <= hi
        with browser.Page(viewer.url) as page:
            inputs = "Array.from(document.querySelectorAll('input')).map(i => i.value)"
            deadline = time.perf_counter() + 60
            while label not in (page.evaluate(inputs) or []) and time.perf_counter() < deadline:
                time.sleep(0.2)
            shown = page.evaluate(inputs)
            assert label in shown and "exact" in shown, shown
            assert "prototype: 3 extensor sections" not in shown and "msf11" not in shown, shown

        live = viewer.start_dynamics(play=False)
        np.testing.assert_array_equal(live.arm.base, file_arm.base)
        np.testing.assert_allclose(viewer.arm.pose(live.q), file_arm.pose(viewer._kinematic_state[1]), rtol=0,
                                   atol=1e-12)
        live.set_forces(np.zeros(6))  # let go: it hangs straight down from the mount
        live.play()
        wait_simulated(live, 5.0)
        assert live.status == mk.StepStatus.ok, live.status
        tip, mount = viewer.arm.pose(live.q)[:3, 3], file_arm.base[:3, 3]
        assert np.linalg.norm(tip - (mount - [0, 0, 0.37])) < 1e-3, tip


def test_a_script_that_fails_with_the_viewer_running_exits_cleanly(tmp_path):
    """An exception in a user's script while the viewer simulates: the traceback, and no word from
    nanobind about leaked objects (the viewer stops itself at exit)."""
    import subprocess
    import sys

    script = tmp_path / "fails.py"
    script.write_text("from modalkin.view import Viewer\nviewer = Viewer(port=0)\nviewer.start_dynamics()\n"
                      "raise RuntimeError('a mistake in the script')\n")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 1 and "RuntimeError: a mistake in the script" in done.stderr, done.stderr
    assert "leaked" not in done.stderr and "reference counting" not in done.stderr, done.stderr


class FakeClock:
    """A wall clock the test advances by hand."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_real_time_clock_keeps_the_wall_clocks_pace():
    """The live simulation's scheduler driven by a clock of the test's: frames of every length, a
    machine that stalls (frames beyond the lag it may catch up) and a time scale. Its steps add up
    to the wall time times the scale, less what it says it dropped, to within one step; it drops
    nothing while it keeps up, and counts each stalled frame."""
    from modalkin.view.real_time import RealTimeClock

    clock = FakeClock()
    dt, max_lag = 1e-3, 0.1
    rt = RealTimeClock(dt, max_lag, clock)
    rng = np.random.default_rng(5)
    steps = wall = 0.0
    for frame in range(3000):  # frames of 1 to 60 ms: it keeps up
        gap = rng.uniform(0.001, 0.06)
        clock.now += gap
        wall += gap
        steps += rt.steps(1.0, prompt=frame % 7 == 0)
    assert rt.lagging == 0 and rt.dropped == 0.0
    assert abs(steps * dt - wall) <= 2 * dt, (steps * dt, wall)

    stalls = [0.35, 1.2, 0.101]
    for stall in stalls:  # the machine stops for longer than a frame may catch up
        clock.now += stall
        wall += stall
        steps += rt.steps(1.0)
    assert rt.lagging == 3
    assert abs(rt.dropped - sum(s - max_lag for s in stalls)) <= 2 * dt
    assert abs(steps * dt + rt.dropped - wall) <= 2 * dt

    rt.restart()  # a pause: the time paused is owed nothing
    clock.now += 50.0
    rt.restart()
    scaled = 0.0
    for _ in range(500):  # at four times real time
        clock.now += 0.02
        scaled += 4 * 0.02
        steps += rt.steps(4.0)
    assert abs(steps * dt + rt.dropped - wall - scaled) <= 3 * dt and rt.lagging == 3


def test_the_tube_is_drawn_around_the_backbone_of_the_current_joints():
    """The mesh the page gets, judged against the arm's own poses: each ring's centre on the backbone
    at the ring's xi, every vertex at the tube's radius from it, the ring square to the backbone's
    tangent (from finite differences of positions, not from the frames that drew it), all at the q
    the sliders set."""
    from modalkin.view.viewer import POINTS_PER_SECTION, SIDES

    with Viewer(port=0) as viewer:
        expected = np.array(viewer.q, dtype=float)
        for j, value in ((1, 0.05), (4, 0.02), (7, 0.045)):
            viewer.set_joint(j, value)
            expected[j] = value
        np.testing.assert_array_equal(viewer.q, expected)
        arm, radius = viewer.arm, viewer._radius
        tip = viewer._tip
        np.testing.assert_allclose(tip.position, arm.pose(expected)[:3, 3], atol=1e-6)
        for k in range(arm.num_sections):
            vertices = np.asarray(viewer._arm_nodes[f"section{k + 1}"].vertices, dtype=float)
            rings = vertices.reshape(POINTS_PER_SECTION + 1, SIDES, 3)
            for i, ring in enumerate(rings):
                xi = k + i / POINTS_PER_SECTION
                centre = arm.pose(expected, xi)[:3, 3]
                h = 1e-5
                ahead, behind = (arm.pose(expected, min(xi + h, 3.0))[:3, 3], arm.pose(expected, max(xi - h, 0.0))[:3, 3])
                tangent = (ahead - behind) / np.linalg.norm(ahead - behind)
                np.testing.assert_allclose(ring.mean(axis=0), centre, rtol=0, atol=2e-6, err_msg=f"section {k + 1}, ring {i}")
                spokes = ring - centre
                np.testing.assert_allclose(np.linalg.norm(spokes, axis=1), radius, rtol=0, atol=2e-6)
                assert np.abs(spokes @ tangent).max() <= 1e-4 * radius, (k, i, np.abs(spokes @ tangent).max())
