"""The paper's scenarios as the viewer plays them: for each, the arm it needs and its targets.

Sections 5.3-5.5 of the paper, as modalkin.paper and the C++ examples define them: the spiral and
the arc (position IK, Figure 17), Figure 19's three lines at fixed ZXZ orientations and the sweep
(pose IK), the inspection of a sphere (aim IK, Figure 20 (a), examples/inspection.cpp) and whole-arm
manipulation with the 4-section arm (pose IK at xi = 3, Figure 20 (b), examples/whole_arm_manipulation.cpp).
"""

from dataclasses import dataclass, field

import numpy as np

import modalkin as mk
from modalkin import paper


@dataclass
class Step:
    mode: str  # "position", "pose" or "aim"
    position: np.ndarray  # (3,) m
    rotation: np.ndarray | None = None  # (3, 3) for "pose"; for "aim" column 2 is the direction
    xi: float | None = None  # None: the tip


@dataclass
class Scenario:
    name: str
    sections: int  # of the prototype the scenario is for (3, or 4 for whole-arm manipulation)
    steps: list[Step]
    start: np.ndarray | None = None  # q to start from (None: the viewer's current q)
    objects: list[tuple[np.ndarray, float]] = field(default_factory=list)  # spheres (centre, radius) to draw


def _position_path(name, points):
    return Scenario(name, 3, [Step("position", p) for p in points])


def _figure19_line(label, orientation, points):
    R = mk.rotation_from_zxz(orientation)
    return Scenario(f"Figure 19 ({label})", 3, [Step("pose", p, R) for p in points])


def inspection(n: int = 30) -> Scenario:
    """A camera at a standoff from a sphere's surface aiming at its centre (examples/inspection.cpp)."""
    centre, radius, standoff = np.array([0.3, 0.0, 0.3]), 0.05, 0.05
    steps = []
    for s in np.linspace(-0.8, 0.8, n):
        direction = np.array([-np.cos(s) * np.cos(0.5), np.sin(s), -np.cos(s) * np.sin(0.5)])
        p = centre + (radius + standoff) * direction
        aim = np.zeros((3, 3))
        aim[:, 2] = centre - p
        steps.append(Step("aim", p, aim))
    return Scenario("Inspection", 3, steps, np.full(9, 0.03), [(centre, radius)])


def whole_arm(n: int = 30) -> Scenario:
    """Section 4 curled about an object, sections 1-3 carrying it level (examples/whole_arm_manipulation.cpp)."""
    arm = mk.prototype_arm(model="msf11", sections=4)
    q = np.full(12, 0.02)
    q[9:] = [0.0, 0.06, 0.06]  # the grasping section, fully bent
    q[:9] = [0.0, 0.03, 0.03, 0.03, 0.0, 0.03, 0.02, 0.02, 0.0]
    start = arm.pose(q, 3.0)
    steps = [Step("pose", start[:3, 3] + (t - 0.5) * np.array([0.08, 0.08, -0.04]), start[:3, :3], 3.0)
             for t in np.linspace(0.0, 1.0, n)]
    return Scenario("Whole arm", 4, steps, q)


def all_scenarios() -> dict[str, Scenario]:
    lines = paper.line(30)
    orientations = paper.line_orientations()
    sweep = paper.sweep_orientations(30)
    scenarios = [
        _position_path("Spiral", paper.spiral(100)),
        _position_path("Arc", paper.arc(100)),
        *(_figure19_line(label, o, lines) for label, o in zip("abc", orientations)),
        Scenario("Figure 19 (d)", 3, [Step("pose", paper.sweep_position(), mk.rotation_from_zxz(a)) for a in sweep]),
        inspection(),
        whole_arm(),
    ]
    return {s.name: s for s in scenarios}
