"""The viewer: a viser server drawing a modalkin arm, with a slider per joint variable, a draggable
target solved by modalkin's IK on every move, the paper's scenarios, a workspace cloud, and a dynamics
mode (live.py): the arm hanging under gravity, simulated at real time.

Everything the panel does is also a method (set_joint, set_joints, move_target, play, show_workspace,
select_arm, start_dynamics, show_statics, ...), so scripts, notebooks and tests drive the same code the
browser does.
"""

import atexit
import json
import math
import os
import socket
import threading
import time
import warnings
import weakref
from dataclasses import dataclass

import numpy as np
import viser
from viser import transforms
from viser import uplot

import modalkin as mk

from . import live as live_mode
from . import scenarios as paper_scenarios
from ..tube import ring_faces, tube_vertices

MODES = ("position", "pose", "aim")
FRAME = 1 / 60  # s: what "responsive" is measured against
# On a drag the solve is warm-started from the shape before; far fewer restarts than a cold solve need,
# and a wall-time cap for the pose solvers, keep an unreachable target's solve within a frame.
POSITION_OPTIONS = dict(restarts=2)
POSE_OPTIONS = dict(restarts=4, max_time=0.008)
SIDES = 16  # vertices around the tube
POINTS_PER_SECTION = 24  # backbone frames per section
COLORS = [(232, 121, 44), (62, 140, 200), (95, 180, 110), (170, 110, 190)]  # sections, cycled
UNREACHED = (200, 60, 60)
STATICS_GHOST, KINEMATIC_GHOST = (120, 120, 120), (110, 170, 230)
ENERGY_COLORS = ("#d9534f", "#5b8def", "#333333")  # kinetic, potential, total


def _rz(angle):
    T = np.eye(4)
    T[:2, :2] = [[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]]
    return T


def _offsets(n):
    return np.array([_rz(math.pi / 3)] * n)  # the prototype's eq. 22 offsets, for every kind's demo arm


# The arms of the panel's kind choice: the prototype and one arm of every other section kind.
ARMS = {
    "prototype: 3 extensor sections": lambda model: mk.prototype_arm(model=model),
    "prototype: 4 sections (whole-arm)": lambda model: mk.prototype_arm(model=model, sections=4),
    "extensible bending: 3 sections": lambda model: mk.Arm(
        [mk.ExtensibleBendingParameters(max_bend=2.0, min_length=0.12, max_length=0.2)] * 3, _offsets(3), model=model),
    "inextensible bending: 3 sections": lambda model: mk.Arm(
        [mk.InextensibleBendingParameters(length=0.15, max_bend=2.0)] * 3, _offsets(3), model=model),
    "tendon pairs, routed motors: 3 sections": lambda model: mk.Arm(
        [mk.TendonPairsParameters(length=0.15, radius=0.0125, max_pull=0.015)] * 3, _offsets(3), model=model,
        routed=True),
    "segmented extensors: 3 x 6 links": lambda model: mk.Arm(
        [mk.SegmentedSectionParameters(0.15, 0.0125, 0.0, 0.06, 6)] * 3, _offsets(3), model=model),
}
DEFAULT_ARM = "prototype: 3 extensor sections"


def _own_label(arm: mk.Arm) -> str:
    """The Kind box's entry for an arm given to the viewer."""
    name = arm.name or f"{arm.kind}{', routed' if arm.routed else ''}: {arm.num_sections} sections"
    return f"your arm: {name}"


def _accuracy_warnings(arm: mk.Arm) -> list[str]:
    """The model's accuracy warnings for an arm built elsewhere (Arm() warned its caller): built again
    to hear them."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mk.Arm(arm.sections, arm.joint_offsets, arm.base, model=arm.model, routed=arm.routed)
    return [str(w.message) for w in caught if issubclass(w.category, UserWarning)]


def _has_physics(path) -> bool:
    """Whether an arm file (read by Arm.load already) gives its sections' physics."""
    with open(path, encoding="utf-8") as f:
        return all("physics" in section for section in json.load(f)["sections"])


@dataclass
class Solve:
    """The last solve: what was asked, the solver's result and how long the C++ call took."""

    mode: str
    result: mk.SolveResult
    seconds: float


def _tube_radius(arm):
    section = arm.sections[0]
    return float(getattr(section, "radius", 0.0125))


def _wxyz(R):
    """A unit quaternion (w, x, y, z) of R's nearest rotation (a truncated MSF's R is orthonormal only
    to its truncation error)."""
    U, _, Vt = np.linalg.svd(R)
    nearest = U @ np.diag([1.0, 1.0, np.linalg.det(U @ Vt)]) @ Vt
    return transforms.SO3.from_matrix(nearest).wxyz


class Viewer:
    """A running viewer. `Viewer(port=0)` picks a free port; `url` is where to open it; `stop()` ends it
    (also on leaving a `with` block).

    The panel's controls are attributes (`kind_dropdown`, `model_dropdown`, `mode_dropdown`, `sliders`,
    `status`): setting a control's `.value` from Python runs the same callback a click does."""

    def __init__(self, arm: mk.Arm | None = None, *, host: str = "127.0.0.1", port: int = 8080,
                 model: str = "msf11", verbose: bool = False):
        if port == 0:  # any free port: the system's choice, handed to viser
            with socket.socket() as probe:
                probe.bind((host, 0))
                port = probe.getsockname()[1]
        self.server = viser.ViserServer(host=host, port=port, verbose=verbose)
        self.server.scene.set_up_direction("+z")  # the paper's base frame: z up the unactuated arm
        self.server.initial_camera.position = (0.75, -0.75, 0.55)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.22)
        self.server.initial_camera.up = (0.0, 0.0, 1.0)
        self._lock = threading.RLock()  # the arm, q and the scene change under it (callbacks run on threads)
        self._stop_playback = threading.Event()
        self._player: threading.Thread | None = None
        self._section_faces = ring_faces(POINTS_PER_SECTION + 1, SIDES)  # each section's tube, its own mesh
        self._syncing = False  # set while the sliders follow q, so that their callbacks leave q alone
        self.mode = "position"
        self.last_solve: Solve | None = None
        self.statics_answer = None  # (q, StaticsStatus) of the last show_statics
        self.solve_times: list[float] = []  # seconds of every solve since the start
        self.scenario_report = ""
        self.scenario_solves = []
        # The pose solvers' budget: a frame's worth, so that a drag stays live (a test sets no limit).
        self.pose_options = dict(POSE_OPTIONS)
        self.scenarios = paper_scenarios.all_scenarios()
        self._custom_arm = arm  # the arm of one's own on show (None: one of the panel's ARMS)
        self._file_physics = None  # (physics, tips) of an arm file, for the dynamics mode
        self.arm_file = None  # the path of the arm file shown, if any
        # One's own arm, while the panel offers it beside ARMS: its Kind label, arm, file physics and path.
        self._own = None if arm is None else dict(label=_own_label(arm), arm=arm, physics=None, path=None)
        self._panel_follows = False  # set while the Kind and Model boxes follow the arm shown
        self._stopped = False
        self._sliders = []
        self._workspace = None
        self._arm_nodes = {}  # name -> scene handle: the tube's sections and the joints
        self._scenario_nodes = []  # a scenario's path and objects
        self.live: live_mode.LiveSimulation | None = None  # the dynamics mode, while it runs
        self._kinematic_state = None  # (arm, q) to return to from the dynamics mode
        self._force_sliders = []
        self._ghosts = []
        self._live_frames = 0
        self._build_panel(model)
        self._build_scene()
        if arm is None:
            self.select_arm(DEFAULT_ARM, model)
        else:
            self._show_own()
        # A script that ends on an exception leaves the viewer's threads running at exit, holding the
        # arm: stopped first, so that nothing outlives the interpreter's teardown.
        viewer = weakref.ref(self)
        self._stop_at_exit = lambda: viewer() is not None and viewer().stop()
        atexit.register(self._stop_at_exit)

    # ---- what scripts and tests use --------------------------------------------------------------
    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        return f"http://{self.server.get_host()}:{self.port}"

    @property
    def sliders(self):
        """The joint sliders, one per joint variable (set .value to move one, as the panel does)."""
        return list(self._sliders)

    def tip_pose(self) -> np.ndarray:
        with self._lock:
            return self.arm.pose(self.q)

    def set_joint(self, j: int, value: float) -> None:
        """Moves slider j (forward kinematics): the arm follows, projected into its feasible set."""
        self._sliders[j].value = float(value)

    def set_joints(self, q) -> None:
        with self._lock:
            q = self.arm.project_to_limits(np.asarray(q, dtype=float))
            self.q = q
            self._sync_sliders()
            self._draw_arm(converged=True)

    def move_target(self, position, wxyz=None) -> Solve:
        """Moves the target handle (as a drag does) and solves for it in the current mode."""
        self.target.position = tuple(float(x) for x in position)
        if wxyz is not None:
            self.target.wxyz = tuple(float(x) for x in wxyz)
        return self._solve_for_target()

    def set_mode(self, mode: str) -> None:
        if mode not in MODES:
            raise ValueError(f"mode = {mode!r}: expected one of {MODES}")
        self.mode_dropdown.value = mode

    def play(self, name: str, *, wait: bool = False, fps: float = 30.0) -> None:
        """Plays a scenario of `scenarios` (its button in the panel): each target solved warm-started
        from the last, drawn at `fps`. wait=True returns when it has ended."""
        if name not in self.scenarios:
            raise ValueError(f"scenario {name!r}: expected one of {sorted(self.scenarios)}")
        self.stop_playback()
        scenario = self.scenarios[name]
        needs_start = scenario.start is not None and len(scenario.start) != self.arm.num_joints
        if scenario.sections != self.arm.num_sections or needs_start:  # the prototype it was written for
            wanted = DEFAULT_ARM if scenario.sections == 3 else "prototype: 4 sections (whole-arm)"
            self._custom_arm = None
            if self.kind_dropdown.value != wanted:
                self.kind_dropdown.value = wanted  # its callback rebuilds the arm
            else:
                self.select_arm(wanted)
        self._stop_playback.clear()
        self._player = threading.Thread(target=self._play, args=(self.scenarios[name], fps), daemon=True)
        self._player.start()
        if wait:
            self._player.join()

    def stop_playback(self) -> None:
        self._stop_playback.set()
        if self._player is not None and self._player is not threading.current_thread():
            self._player.join()
        self._player = None

    def show_workspace(self, count: int = 100_000, seed: int = 0) -> np.ndarray:
        """Samples `count` configurations in the feasible set and draws their tips (the batch pose)."""
        with self._lock:
            arm = self.arm
        rng = np.random.default_rng(seed)
        Q = arm.project_to_limits(rng.uniform(arm.lower_limits, arm.upper_limits, (count, arm.num_joints)))
        started = time.perf_counter()
        tips = arm.pose(Q, threads=0)[:, :3, 3]
        seconds = time.perf_counter() - started
        height = (tips[:, 2] - tips[:, 2].min()) / max(1e-9, np.ptp(tips[:, 2]))
        colors = np.stack([60 + 150 * height, 110 + 60 * height, 210 - 150 * height], axis=1).astype(np.uint8)
        self._hide_workspace()
        self._workspace = self.server.scene.add_point_cloud("/workspace", tips.astype(np.float32), colors,
                                                            point_size=0.004)
        self._workspace_note.content = f"{count:,} configurations: {seconds * 1e3:.0f} ms for the batch pose"
        return tips

    # ---- the dynamics mode ---------------------------------------------------------------------------
    def start_dynamics(self, *, play: bool = True) -> "live_mode.LiveSimulation":
        """Simulates the current arm live under gravity from the current pose at rest, the force sliders
        at the forces that hold that pose without gravity. An arm of one's own (a file's, or one given)
        stays at its own base; the panel's built-in arms are hung from a ceiling (live.py)."""
        self.stop_playback()
        self.stop_dynamics()
        with self._lock:
            self._kinematic_state = (self.arm, self.q.copy())
            physics, tips = self._file_physics if self._file_physics else (None, None)
            simulation = live_mode.LiveSimulation(self, self.arm, self.q, physics, tips,
                                                  own_base=self._custom_arm is not None)
            self.arm, self.q = simulation.arm, simulation.q.copy()
            self._clear_arm()
            self._draw_arm(converged=True)
            for folder in self._kinematics_folders():  # the joints are the simulation's now
                folder.visible = False
            self._build_force_sliders(simulation)
            self._payload_slider.value = 0.0
            self._time_scale_slider.value = 1.0
            self._dynamics_controls.visible = True
            self._target_to_tip()
            self.live = simulation
        if play:
            simulation.play()
        return simulation

    def stop_dynamics(self) -> None:
        """Ends the dynamics mode: the arm and pose from before it, kinematics again."""
        simulation, self.live = self.live, None
        if simulation is None:
            return
        simulation.close()
        with self._lock:
            self.arm, self.q = self._kinematic_state
            self._remove_ghosts()
            for slider in self._force_sliders:
                slider.remove()
            self._force_sliders = []
            for folder in self._kinematics_folders():
                folder.visible = True
            self._dynamics_controls.visible = False
            self._clear_arm()
            self._draw_arm(converged=True)
            self._dynamics_note.content = ""

    def set_force(self, j: int, value: float) -> None:
        """Moves force slider j (N or N m), as the panel does: the simulation takes it on its next frame."""
        self._force_sliders[j].value = float(value)

    def set_time_scale(self, scale: float) -> None:
        """Moves the time scale slider: simulated seconds per wall second."""
        self._time_scale_slider.value = float(scale)

    def set_payload(self, grams: float) -> None:
        """Moves the payload slider (g): a point mass at the tip."""
        self._payload_slider.value = float(grams)

    def show_statics(self):
        """Draws the statics answer under the current forces, gravity and payload (grey), beside the pose
        the same forces hold without gravity (blue): returns (q, StaticsStatus) of the first."""
        if self.live is None:
            raise RuntimeError("show_statics: start_dynamics() first")
        q, status = self.live.statics()
        q_kinematic, _ = self.live.kinematic_pose()
        with self._lock:
            self._remove_ghosts()
            scene = self.server.scene
            self._ghosts = [
                live_mode.ghost_mesh(scene, "/ghost/statics", self.arm, q, 1.02 * self._radius, SIDES, STATICS_GHOST, 0.35),
                live_mode.ghost_mesh(scene, "/ghost/kinematic", self.arm, q_kinematic, 1.02 * self._radius, SIDES,
                                     KINEMATIC_GHOST, 0.25)]
        self.statics_answer = (q, status)
        return q, status

    def open_arm_file(self, path) -> None:
        """Shows the arm of an arm file (docs/arm_file.md); its physics, if it has them, are the dynamics
        mode's. Raises ArmFileError naming the file, line and field of what is wrong."""
        arm = mk.Arm.load(path)
        dynamics = mk.Dynamics.load(path) if _has_physics(path) else None
        physics = (dynamics.physics, dynamics.tips) if dynamics is not None else None
        self._own = dict(label=f"arm file: {os.path.basename(os.fspath(path))}", arm=arm, physics=physics,
                         path=os.fspath(path))
        self._show_own()

    def select_arm(self, name: str | None, model: str | None = None, *, arm: mk.Arm | None = None) -> None:
        """Switches the arm: one of ARMS by name (with a model name), or any arm the package builds (then
        the panel offers it as the Kind box's last entry)."""
        if arm is not None:
            self._own = dict(label=_own_label(arm), arm=arm, physics=None, path=None)
            self._show_own()
        else:
            self._custom_arm = None
            with warnings.catch_warnings(record=True) as caught:  # shown in the panel, where the user looks
                warnings.simplefilter("always")
                built = ARMS[name](model or self.model_dropdown.value)
            self._show(built, name, [str(w.message) for w in caught if issubclass(w.category, UserWarning)])

    def _show_own(self, warned: list[str] | None = None):
        """One's own arm (self._own) on show, with its file's physics and name, and its model's warnings
        (None: heard again here)."""
        own = self._own
        self._custom_arm = own["arm"]
        self._show(own["arm"], own["label"], _accuracy_warnings(own["arm"]) if warned is None else warned)
        with self._lock:
            self._file_physics, self.arm_file = own["physics"], own["path"]
            if own["path"] is not None:
                self._arm_note.content = f"**{os.path.basename(own['path'])}**" + (
                    " (with its physics)" if own["physics"] is not None else "") + "\n\n" + self._arm_note.content

    def _show(self, arm: mk.Arm, label: str, warned: list[str]) -> None:
        """Shows arm under the Kind box's label, with the warnings its model gave (the panel's note)."""
        self._file_physics, self.arm_file = None, None
        self.stop_playback()
        self.stop_dynamics()
        with self._lock:
            self.arm = arm
            self._follow_in_panel(label)
            lower, upper = self.arm.lower_limits, self.arm.upper_limits
            self.q = self.arm.project_to_limits(lower + 0.3 * (upper - lower))
            self._radius = _tube_radius(self.arm)
            self._build_sliders()
            self._arm_note.content = f"`{self.arm!r}`" + "".join(
                f"\n\n**Warning:** {w}" for w in warned)
            self._hide_workspace()
            self._clear_arm()
            self._draw_arm(converged=True)
            T = self.arm.pose(self.q)
            self.target.position = tuple(T[:3, 3])
            self.target.wxyz = tuple(_wxyz(T[:3, :3]))
            self.last_solve = None
            self.status.content = "Drag the target: the arm follows by IK."

    def stop(self) -> None:
        if self._stopped:
            return
        self._stopped = True
        atexit.unregister(self._stop_at_exit)
        self.stop_playback()
        self.stop_dynamics()
        self.server.stop()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()

    # ---- panel -------------------------------------------------------------------------------------
    def _build_panel(self, model):
        gui = self.server.gui
        with gui.add_folder("Arm"):
            self.kind_dropdown = gui.add_dropdown("Kind", tuple(ARMS), initial_value=DEFAULT_ARM)
            self.model_dropdown = gui.add_dropdown("Model", tuple(mk.model_names()), initial_value=model)
            self._arm_note = gui.add_markdown("")
        self.kind_dropdown.on_update(lambda _: self._on_kind())
        self.model_dropdown.on_update(lambda _: self._on_model())
        self._joints_folder = gui.add_folder("Joints (forward kinematics)")
        with gui.add_folder("Dynamics (gravity on)"):
            start = gui.add_button("Simulate under gravity")
            self._dynamics_controls = gui.add_folder("Simulation", visible=False)
            with self._dynamics_controls:
                play = gui.add_button_group("Run", ("Play", "Pause", "Reset", "Statics", "Back to kinematics"))
                self._time_scale_slider = gui.add_slider("Time scale", 0.1, 4.0, 0.05, 1.0)
                self._payload_slider = gui.add_slider("Payload (g)", 0.0, 100.0, 1.0, 0.0)
                self._dynamics_note = gui.add_markdown("")
                self.energy_plot = gui.add_uplot(
                    (np.array([0.0, 1.0]), np.zeros(2), np.zeros(2), np.zeros(2)),  # x must span a range
                    (uplot.Series(label="t (s)"),
                     *(uplot.Series(label=label, stroke=color, width=2)
                       for label, color in zip(("kinetic", "potential", "total"), ENERGY_COLORS))),
                    title="Energy (J): potential = gravity + elastic - tau q", scales={"x": uplot.Scale(time=False)},
                    aspect=1.6)
                self._forces_folder = gui.add_folder("Forces (the kind's own terms)")
        start.on_click(lambda _: self.start_dynamics())
        play.on_click(lambda event: self._on_run(event.target.value))
        self._time_scale_slider.on_update(
            lambda _: self.live.set_time_scale(self._time_scale_slider.value) if self.live else None)
        self._payload_slider.on_update(
            lambda _: self.live.set_payload(self._payload_slider.value / 1000) if self.live else None)
        self._target_folder = gui.add_folder("Target (inverse kinematics)")
        with self._target_folder:
            self.mode_dropdown = gui.add_dropdown("Mode", MODES, initial_value=self.mode)
            to_tip = gui.add_button("Target to the tip")
            self.status = gui.add_markdown("")
        self.mode_dropdown.on_update(self._on_mode)
        to_tip.on_click(lambda _: self._target_to_tip())
        self._scenarios_folder = gui.add_folder("The paper's scenarios")
        with self._scenarios_folder:
            for name in self.scenarios:
                gui.add_button(name).on_click(lambda _, name=name: self.play(name))
            gui.add_button("Stop").on_click(lambda _: self._stop_playback.set())
            self._scenario_note = gui.add_markdown("")
        self._workspace_folder = gui.add_folder("Workspace")
        with self._workspace_folder:
            sample = gui.add_button("Sample 100,000 configurations")
            hide = gui.add_button("Hide")
            self._workspace_note = gui.add_markdown("")
        sample.on_click(lambda _: self.show_workspace())
        hide.on_click(lambda _: self._hide_workspace())

    def _build_force_sliders(self, simulation):
        for slider in self._force_sliders:
            slider.remove()
        self._force_sliders = []
        w = simulation.weightless
        # The range: the forces that hold every joint at its limits without gravity, and the gravity
        # load at the start, with a margin.
        at_lower, at_upper = w.holding_forces(simulation.arm.lower_limits), w.holding_forces(simulation.arm.upper_limits)
        load = np.abs(simulation.dynamics.holding_forces(simulation.q) - simulation.rest_forces)
        with self._forces_folder:
            for j, name in enumerate(simulation.arm.joint_names):
                tau0 = float(simulation.rest_forces[j])
                low = min(at_lower[j], at_upper[j], tau0 - 2 * load[j])
                high = max(at_lower[j], at_upper[j], tau0 + 2 * load[j])
                margin = 0.25 * max(high - low, 1e-3)
                low, high = math.floor(100 * (low - margin)) / 100, math.ceil(100 * (high + margin)) / 100
                slider = self.server.gui.add_slider(live_mode.force_label(name), low, high, (high - low) / 600, tau0)
                slider.on_update(lambda _: self._on_force())
                self._force_sliders.append(slider)

    def _on_force(self):
        if self.live is not None:
            self.live.set_forces([s.value for s in self._force_sliders])

    def _on_run(self, choice):
        if self.live is None:
            return
        if choice == "Play":
            self.live.play()
        elif choice == "Pause":
            self.live.pause()
        elif choice == "Reset":  # the sliders first: each move steps the simulation at once
            for slider, tau in zip(self._force_sliders, self.live.rest_forces):
                slider.value = float(tau)
            self.live.reset()
        elif choice == "Statics":
            self.show_statics()
        else:
            self.stop_dynamics()

    def _kinematics_folders(self):
        return self._joints_folder, self._target_folder, self._scenarios_folder, self._workspace_folder

    def _remove_ghosts(self):
        for ghost in self._ghosts:
            ghost.remove()
        self._ghosts = []

    def _draw_live(self, q, status):
        """A frame of the dynamics mode (the simulation's thread calls it): the arm; the status and the
        energy plot at a third of the frame rate."""
        simulation = self.live
        if simulation is None:
            return
        with self._lock:
            self.q = q
            self._draw_arm(converged=status in (mk.StepStatus.ok, mk.StepStatus.beyond_limits))
            self._live_frames += 1
            if self._live_frames % 3:
                return
            e = simulation.energy
            if len(e["t"]) >= 2:
                self.energy_plot.data = tuple(np.asarray(e[k], dtype=float) for k in ("t", "kinetic", "potential",
                                                                                     "total"))
            self._dynamics_note.content = self._live_text(simulation, status)

    @staticmethod
    def _live_text(simulation, status) -> str:
        rtf = simulation.real_time_factor()
        text = (f"**{status.name}** t = {simulation.time:.2f} s, simulated / wall time "
                f"{rtf:.3f} x the scale {simulation.time_scale:g}")
        if simulation.maps_motors:
            text += "  \na routed arm: simulated in its sections' own tendon pulls (its motors mapped)"
        if simulation.lagging:
            text += f"  \n{simulation.lagging} frame(s) could not keep real time (dropped)"
        if simulation._path is not None:
            text += "  \ncomputed torque follows the target"
        if simulation.tensions is not None:
            tensions, tension_status = simulation.tensions
            text += f"  \ntendon tensions (N): {np.array2string(tensions, precision=2)} ({tension_status.name})"
        if status not in (mk.StepStatus.ok, mk.StepStatus.beyond_limits):
            text += "  \nstopped: Reset to start again"
        return text

    def _hide_workspace(self):
        if self._workspace is not None:
            self._workspace.remove()
            self._workspace = None

    def _build_sliders(self):
        for s in self._sliders:
            s.remove()
        self._sliders = []
        lower, upper = self.arm.lower_limits, self.arm.upper_limits
        with self._joints_folder:
            for j, name in enumerate(self.arm.joint_names):
                step = (upper[j] - lower[j]) / 600
                slider = self.server.gui.add_slider(name, float(lower[j]), float(upper[j]), float(step), float(self.q[j]))
                slider.on_update(lambda _, j=j: self._on_slider(j))
                self._sliders.append(slider)

    def _sync_sliders(self):
        self._syncing = True
        try:
            for s, value in zip(self._sliders, self.q):
                s.value = float(value)
        finally:
            self._syncing = False

    # ---- scene ---------------------------------------------------------------------------------------
    def _build_scene(self):
        scene = self.server.scene
        scene.add_grid("/ground", width=1.2, height=1.2, cell_size=0.05, position=(0.0, 0.0, 0.0))
        scene.add_frame("/base", axes_length=0.06, axes_radius=0.003)
        self._tip = scene.add_frame("/tip", axes_length=0.06, axes_radius=0.004)
        self.target = scene.add_transform_controls("/target", scale=0.12, line_width=3.0)
        scene.add_icosphere("/target/marker", radius=0.008, color=(240, 200, 40))
        # A drag fires start, update per move, end (at the pose of the updates around them): solve on updates.
        self.target.on_update(lambda event: self._solve_for_target() if event.phase == "update" else None)

    def _draw_arm(self, converged):
        """The tube (a mesh per section), a sphere at each joint and the tip frame, for q. Existing nodes
        are updated in place (new ones would fade in on every move); select_arm clears them."""
        frames = self.arm.backbone(self.q, POINTS_PER_SECTION * self.arm.num_sections + 1)
        vertices = tube_vertices(frames, self._radius, SIDES)
        scene, N = self.server.scene, self.arm.num_sections
        per_section = POINTS_PER_SECTION * SIDES
        with self.server.atomic():
            for k in range(N):
                part = vertices[k * per_section:(k + 1) * per_section + SIDES]  # its rings, the joint's shared
                color = COLORS[k % len(COLORS)] if converged else UNREACHED
                mesh = self._arm_nodes.get(f"section{k + 1}")
                if mesh is None:
                    self._arm_nodes[f"section{k + 1}"] = scene.add_mesh_simple(
                        f"/arm/section{k + 1}", part, self._section_faces, color=color)
                else:
                    mesh.vertices = part
                    mesh.color = color
                p = tuple(frames[(k + 1) * POINTS_PER_SECTION, :3, 3])
                joint = self._arm_nodes.get(f"joint{k + 1}")
                if joint is None:
                    self._arm_nodes[f"joint{k + 1}"] = scene.add_icosphere(
                        f"/arm/joint{k + 1}", radius=1.25 * self._radius, color=(60, 60, 60), position=p)
                else:
                    joint.position = p
            tip = frames[-1]
            self._tip.position = tuple(tip[:3, 3])
            self._tip.wxyz = tuple(_wxyz(tip[:3, :3]))

    def _clear_arm(self):
        """Removes the arm's nodes (its tube's radius and section count change with the arm) and what a
        scenario drew."""
        for handle in [*self._arm_nodes.values(), *self._scenario_nodes]:
            handle.remove()
        self._arm_nodes, self._scenario_nodes = {}, []

    # ---- callbacks -------------------------------------------------------------------------------------
    def _on_slider(self, j):
        if self._syncing:
            return
        with self._lock:
            q = self.q.copy()
            q[j] = self._sliders[j].value
            projected = self.arm.project_to_limits(q)
            self.q = projected
            if not np.array_equal(projected, q):  # a bending disk: the box corner is not feasible
                self._sync_sliders()
            self._draw_arm(converged=True)

    def _follow_in_panel(self, label):
        """The Kind and Model boxes show the arm on screen (their callbacks stand aside meanwhile)."""
        options = tuple(ARMS) + ((self._own["label"],) if self._own is not None else ())
        self._panel_follows = True
        try:
            if tuple(self.kind_dropdown.options) != options:
                self.kind_dropdown.options = options
            self.kind_dropdown.value = label
            self.model_dropdown.value = self.arm.model
        finally:
            self._panel_follows = False

    def _on_kind(self):
        if self._panel_follows:
            return
        if self._own is not None and self.kind_dropdown.value == self._own["label"]:
            self._show_own()
        else:
            self.select_arm(self.kind_dropdown.value)

    def _on_model(self):
        """A built-in arm is built again in the model chosen; one's own too, its file's physics kept."""
        if self._panel_follows:
            return
        model = self.model_dropdown.value
        if self._custom_arm is None:
            self.select_arm(self.kind_dropdown.value, model)
            return
        a = self._own["arm"]
        with warnings.catch_warnings(record=True) as caught:  # shown in the panel, where the user looks
            warnings.simplefilter("always")
            self._own["arm"] = mk.Arm(a.sections, a.joint_offsets, a.base, model=model, routed=a.routed, name=a.name)
        self._show_own([str(w.message) for w in caught if issubclass(w.category, UserWarning)])

    def _on_mode(self, _):
        self.mode = self.mode_dropdown.value
        self._solve_for_target()

    def _target_to_tip(self):
        T = self.tip_pose()
        self.target.position = tuple(T[:3, 3])
        self.target.wxyz = tuple(_wxyz(T[:3, :3]))

    def _solve_for_target(self) -> Solve:
        p = np.array(self.target.position, dtype=float)
        if self.live is not None:  # dynamics: position IK, then computed torque along a path to it
            started = time.perf_counter()
            r = self.live.follow(p)
            self.last_solve = Solve("computed torque", r, time.perf_counter() - started)
            return self.last_solve
        R = transforms.SO3(np.array(self.target.wxyz, dtype=float)).as_matrix()
        return self._solve(self.mode, p, R, None)

    def _solve(self, mode, position, rotation, xi) -> Solve:
        with self._lock:
            started = time.perf_counter()
            if mode == "position":
                r = mk.solve_position(self.arm, position, self.q, xi=xi, **POSITION_OPTIONS)
            elif mode == "pose":
                r = mk.solve_pose(self.arm, position, rotation, self.q, xi=xi, **self.pose_options)
            else:
                r = mk.solve_aim(self.arm, position, rotation[:, 2], self.q, xi=xi, **self.pose_options)
            seconds = time.perf_counter() - started
            self.solve_times.append(seconds)
            self.q = r.q  # the best point found: the closest realizable shape when unreachable
            self.last_solve = Solve(mode, r, seconds)
            self._sync_sliders()
            self._draw_arm(converged=r.ok)
            self.status.content = self._status_text(self.last_solve, self.solve_times[-200:])
            return self.last_solve

    @staticmethod
    def _status_text(s: Solve, recent: list[float]) -> str:
        r = s.result
        errors = f"{r.position_error:.1e} m" + (f", {r.orientation_error:.1e} rad" if s.mode != "position" else "")
        verdict = f"**{r.status.name}**" if r.ok else f"**{r.status.name}**: the closest realizable shape is shown"
        return (f"{verdict}  \n{s.mode} IK: {errors}, {r.iterations} iterations, solved in {s.seconds * 1e6:.0f} us  \n"
                f"last {len(recent)} solves: median {1e6 * float(np.median(recent)):.0f} us, slowest "
                f"{1e3 * max(recent):.2f} ms ({max(recent) / FRAME:.1%} of a 60 Hz frame)")

    def _play(self, scenario, fps):
        if scenario.start is not None and len(scenario.start) == self.arm.num_joints:
            self.set_joints(scenario.start)
        scene = self.server.scene
        for handle in self._scenario_nodes:
            handle.remove()
        points = np.array([s.position for s in scenario.steps], dtype=np.float32)
        self._scenario_nodes = [scene.add_spline_catmull_rom("/scenario/path", points, thickness=0.003,
                                                             color=(30, 30, 30))]
        for i, (centre, radius) in enumerate(scenario.objects):
            self._scenario_nodes.append(scene.add_icosphere(f"/scenario/object{i}", radius=radius,
                                                            color=(150, 150, 160), position=tuple(centre)))
        reached, times = 0, []
        self.scenario_solves = []  # (step, Solve) of the last scenario played, for its report to be checked
        for step in scenario.steps:
            if self._stop_playback.is_set():
                break
            shown = time.perf_counter()
            self.target.position = tuple(float(x) for x in step.position)
            if step.rotation is not None and step.mode == "pose":
                self.target.wxyz = tuple(_wxyz(step.rotation))
            rotation = step.rotation if step.rotation is not None else np.eye(3)
            s = self._solve(step.mode, step.position, rotation, step.xi)
            self.scenario_solves.append((step, s))
            reached += s.result.ok
            times.append(s.seconds)
            time.sleep(max(0.0, 1.0 / fps - (time.perf_counter() - shown)))
        self.scenario_report = (f"{scenario.name}: {reached}/{len(times)} targets reached, median solve "
                                f"{1e6 * float(np.median(times)) if times else 0:.0f} us")
        self._scenario_note.content = self.scenario_report


def view(arm: mk.Arm | None = None, *, host: str = "127.0.0.1", port: int = 8080, model: str = "msf11") -> Viewer:
    """Starts a viewer and returns it (for notebooks and scripts): open `viewer.url`; `viewer.stop()` ends it."""
    return Viewer(arm, host=host, port=port, model=model)
