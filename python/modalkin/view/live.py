"""The viewer's dynamics mode: the arm hung from a ceiling under gravity and simulated live, at real time
(times a time scale), in the C++ step (modalkin.simulate, a frame's steps per call).

The actuation is in the kind's own terms: a force per joint (extensor and segment forces, N; tendon-pair
forces, N, with the tendon tensions that give them; bending moments, N m), starting at the forces that
hold the kinematic pose without gravity, so that switching gravity on is what moves the arm. A payload
rides on the tip. The statics answer under the same forces is drawn on demand as a ghost beside the
weightless (kinematic) one; a dragged target is followed by a computed-torque controller.

An arm of one's own (an arm file's, or one given to the viewer) is simulated where its own base puts
it, gravity along the world's -z. The panel's built-in arms stand at the origin, and standing up the
prototype's published parameters buckle under its own weight (docs/python.md): those are hung from a
ceiling first, base z down, as such arms are mounted.
"""

import math
import threading
import time

import numpy as np

import modalkin as mk

from ..tube import ring_faces, tube_vertices
from .real_time import RealTimeClock

CEILING = np.array([[1.0, 0, 0, 0], [0, -1.0, 0, 0], [0, 0, -1.0, 0.6], [0, 0, 0, 1.0]])  # 0.6 m up, z down
DT = 1e-3  # s, the step
FRAME = 1 / 30  # s between drawn frames
MAX_LAG = 0.1  # s of wall time a frame may catch up; beyond it, real time is given up and said so
HISTORY = 600  # energy samples plotted (20 s at 30 Hz)
PATH_TIME = 0.6  # s: a dragged target is reached along a minimum-jerk path of this duration
KP, KD = 400.0, 40.0  # computed torque's error dynamics e'' + KD e' + KP e = 0: critically damped
GHOST_RINGS = 16  # per section
MODELS = ("msf11", "exact")  # the models with dynamics


def simulated_arm(arm: mk.Arm, *, own_base: bool) -> mk.Arm:
    """The arm the simulation steps, in a model with dynamics (msf11 unless exact), routing dropped (the
    dynamics of a routed arm is in its sections' own joints, whose forces the sliders then set): at its
    own base, or (own_base False, the panel's built-in arms) hung from CEILING."""
    model = arm.model if arm.model in MODELS else "msf11"
    base = arm.base if own_base else CEILING @ arm.base
    return mk.Arm(arm.sections, arm.joint_offsets, base, model=model, routed=False, name=arm.name)


def physics_of(arm: mk.Arm) -> list:
    """Each section's physics: the prototype's (ROBIO 2011) for extensor kinds; for the others its mass
    and backbone stiffness, with joint damping enough to settle within seconds."""
    proto = mk.prototype_section_physics()
    out = []
    for section in arm.sections:
        radius = float(getattr(section, "radius", 0.0125))
        if arm.kind in ("extensors", "segmented_extensors"):
            out.append(mk.SectionPhysics(proto.mass, disc_radius=radius, bending_stiffness=proto.bending_stiffness,
                                         joint_stiffness=proto.joint_stiffness, joint_damping=proto.joint_damping,
                                         limit_stiffness=proto.limit_stiffness))
        else:
            tendons = arm.kind == "tendon_pairs"  # joints are pulls (m), not bends (rad)
            out.append(mk.SectionPhysics(proto.mass, disc_radius=radius, bending_stiffness=4 * proto.bending_stiffness,
                                         axial_stiffness=700.0 if arm.kind == "extensible_bending" else 0.0,
                                         joint_damping=30.0 if tendons else 0.03,
                                         limit_stiffness=1e4 if tendons else 10.0))
    return out


def force_label(name: str) -> str:
    """A joint's force slider label, in its units: bends take moments, the rest forces."""
    return f"{name} (N m)" if name.endswith((" bx", " by")) else f"{name} (N)"


def minimum_jerk(q0, q1, t, duration):
    """Position, rate and acceleration along the minimum-jerk path q0 -> q1 at times t (s), held after."""
    s = np.clip(np.asarray(t) / duration, 0.0, 1.0)[:, None]
    d = (q1 - q0)[None, :]
    p = 10 * s**3 - 15 * s**4 + 6 * s**5
    dp = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    ddp = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    return q0 + p * d, dp * d, ddp * d


class LiveSimulation:
    """The running simulation behind the dynamics panel; the viewer owns it (Viewer.live). Every control
    is also a method, so that tests and scripts drive what the browser does."""

    def __init__(self, viewer, kinematic_arm: mk.Arm, q_kinematic: np.ndarray, physics=None, tips=None, *,
                 own_base: bool = True):
        """physics, tips: the arm's own (an arm file's), else physics_of's and no tip bodies. own_base:
        simulated at the arm's own base, else hung from CEILING (simulated_arm)."""
        self.viewer = viewer
        self.arm = simulated_arm(kinematic_arm, own_base=own_base)
        self.physics = list(physics) if physics is not None else physics_of(self.arm)
        self.tips = list(tips) if tips is not None else [mk.TipBody()] * self.arm.num_sections
        self.weightless = mk.Dynamics(self.arm, self.physics, gravity=[0.0, 0.0, 0.0])
        # A routed arm's q are its motors; its dynamics are in its sections' own pulls, the same shape.
        self.maps_motors = kinematic_arm.routed
        self.q_kinematic = self.arm.project_to_limits(kinematic_arm.section_joints(q_kinematic))
        self.rest_forces = self.weightless.holding_forces(self.q_kinematic)  # hold it weightless
        self.tau = self.rest_forces.copy()
        self.payload = 0.0
        self.dynamics = self._dynamics()
        self.time_scale = 1.0
        self.q, self.v = self.q_kinematic.copy(), np.zeros(self.arm.num_joints)
        self.time = 0.0
        self.status = mk.StepStatus.ok
        self.clock = RealTimeClock(DT, MAX_LAG)  # the steps owed to the wall clock at each frame
        self.applied_tau = self.tau.copy()  # the forces of the last step (the controller's under control)
        self.tensions = None  # tendon pairs: the least tensions giving applied_tau, and their status
        self.energy = {"t": [], "kinetic": [], "potential": [], "total": []}
        self._path = None  # (start time, q from, q to) of the computed-torque controller
        self._lock = threading.RLock()
        self._running = threading.Event()
        self._changed = threading.Event()  # a control moved: step now rather than at the next frame
        self._alive = True
        self._clock = None  # (wall, simulated) when play started, for the real-time factor
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    # ---- controls --------------------------------------------------------------------------------
    def play(self):
        with self._lock:
            self._clock = (time.perf_counter(), self.time)
            self._running.set()

    def pause(self):
        self._running.clear()

    @property
    def playing(self) -> bool:
        return self._running.is_set()

    def reset(self):
        """Back to the kinematic pose at rest, at the forces that hold it weightless, no controller."""
        with self._lock:
            self.q, self.v = self.q_kinematic.copy(), np.zeros(self.arm.num_joints)
            self.tau, self._path, self.time, self.status = self.rest_forces.copy(), None, 0.0, mk.StepStatus.ok
            for key in self.energy:
                self.energy[key].clear()
            self._clock = (time.perf_counter(), self.time)
            self._changed.clear()  # the start is where it was set: a wake-up owed to the moves before is dropped

    def set_forces(self, tau):
        """The joints' forces (N, N m); releases the computed-torque controller."""
        tau = np.asarray(tau, dtype=float)
        if tau.shape != (self.arm.num_joints,) or not np.all(np.isfinite(tau)):
            raise ValueError(f"forces: expected {self.arm.num_joints} finite values, got shape {tau.shape}")
        with self._lock:
            self.tau, self._path = tau.copy(), None
        self._changed.set()

    def set_payload(self, mass: float):
        """A point mass (kg) at the tip; the state carries on."""
        if not (math.isfinite(mass) and mass >= 0):
            raise ValueError(f"payload: {mass} kg must be finite and >= 0")
        with self._lock:
            self.payload = float(mass)
            self.dynamics = self._dynamics()
        self._changed.set()

    def set_time_scale(self, scale: float):
        if not (math.isfinite(scale) and scale > 0):
            raise ValueError(f"time scale {scale} must be > 0")
        with self._lock:
            self.time_scale = float(scale)
            self._clock = (time.perf_counter(), self.time)

    def follow(self, position):
        """Position IK on the hanging arm for the target, then computed torque along a minimum-jerk path
        to it: returns the IK's result (its closest shape when the target is unreachable)."""
        with self._lock:
            r = mk.solve_position(self.arm, np.asarray(position, dtype=float), self.q, restarts=2)
            self._path = (self.time, self.q.copy(), r.q.copy())
        self._changed.set()
        return r

    def statics(self):
        """The equilibrium under the current forces with gravity and payload, from the current state:
        (q, StaticsStatus)."""
        with self._lock:
            q, status, _, _ = self.dynamics.equilibrium(self.tau, self.q)
        return q, status

    def kinematic_pose(self):
        """Where the current forces hold the arm without gravity (the kinematic pose of these forces)."""
        with self._lock:
            q, status, _, _ = self.weightless.equilibrium(self.tau, self.q_kinematic)
        return q, status

    def real_time_factor(self) -> float:
        """Simulated time over wall time since play (or the last change of scale), over the time scale."""
        with self._lock:
            if self._clock is None:
                return float("nan")
            wall = time.perf_counter() - self._clock[0]
            return (self.time - self._clock[1]) / (wall * self.time_scale) if wall > 0 else float("nan")

    def close(self):
        self._alive = False
        self._running.set()  # wakes the loop to end
        self._changed.set()
        self._thread.join()

    # ---- the loop ----------------------------------------------------------------------------------
    def _dynamics(self):
        last = self.tips[-1]  # the payload joins the last section's tip body
        tips = self.tips[:-1] + [mk.TipBody(last.mass + self.payload, last.center, last.inertia)]
        return mk.Dynamics(self.arm, self.physics, tips)

    @property
    def lagging(self) -> int:
        """Frames that could not keep real time (their debt dropped: real_time.RealTimeClock)."""
        return self.clock.lagging

    def _loop(self):
        while self._alive:
            if not self._running.is_set():
                self._running.wait()
                self.clock.restart()
                continue
            now = time.perf_counter()
            with self._lock:
                prompt = self._changed.is_set()
                self._changed.clear()
                steps = self.clock.steps(self.time_scale, prompt)  # a moved control: its forces in a step now
                if steps > 0:
                    self._advance(steps)
                state = (self.q.copy(), self.status)
            self.viewer._draw_live(*state)
            self._changed.wait(max(0.0, FRAME - (time.perf_counter() - now)))

    def _advance(self, steps):
        dyn = self.dynamics
        if self._path is not None:
            start, q_from, q_to = self._path
            t = self.time + DT * np.arange(steps) - start
            qd, vd, ad = minimum_jerk(q_from, q_to, t, PATH_TIME)
            forces = mk.ComputedTorque(qd, vd, ad, KP, KD)
        else:
            forces = self.tau
        run = dyn.simulate(self.q, self.v, forces, duration=steps * DT, dt=DT, record_every=steps)
        self.status = run.status
        if run.status not in (mk.StepStatus.ok, mk.StepStatus.beyond_limits):
            self._running.clear()  # diverged or invalid: stopped where it was last finite, and said so
        self.q, self.v = run.q_final, run.v_final
        self.time += steps * DT
        if self._path is not None:  # what the controller applies at the new state
            t = np.array([self.time - self._path[0]])
            qd, vd, ad = minimum_jerk(self._path[1], self._path[2], t, PATH_TIME)
            a = ad[0] + KP * (qd[0] - self.q) + KD * (vd[0] - self.v)
            self.applied_tau = dyn.inverse_dynamics(self.q, self.v, a)
        else:
            self.applied_tau = self.tau.copy()
        if self.arm.kind == "tendon_pairs":
            try:
                self.tensions = dyn.least_tensions(self.applied_tau)
            except ValueError:  # forces no tendon set gives (not finite)
                self.tensions = None
        e = dyn.energies(self.q, self.v)
        work = float(self.applied_tau @ self.q)  # constant forces' potential: -tau q
        for key, value in (("t", self.time), ("kinetic", e.kinetic), ("potential", e.gravity + e.elastic - work),
                           ("total", e.total - work)):
            self.energy[key].append(value)
            del self.energy[key][:-HISTORY]


def ghost_mesh(scene, name, arm, q, radius, sides, color, opacity):
    """The whole arm at q as one translucent tube."""
    rings = GHOST_RINGS * arm.num_sections + 1
    frames = arm.backbone(q, rings)
    return scene.add_mesh_simple(name, tube_vertices(frames, radius, sides), ring_faces(rings, sides), color=color,
                                 opacity=opacity, cast_shadow=False, receive_shadow=False)
