"""modalkin.plot draws (not blank) for every kind and raises on what it cannot draw."""

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib", reason="matplotlib is not installed (scripts/setup.sh installs it)")
matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

import modalkin as mk  # noqa: E402
from modalkin import plot  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


ARMS = [
    mk.prototype_arm(),
    mk.Arm([mk.InextensibleBendingParameters(length=0.15, max_bend=2.0)] * 2),
    mk.Arm([mk.ExtensibleBendingParameters(max_bend=2.0, min_length=0.1, max_length=0.2)] * 2),
    mk.Arm([mk.TendonPairsParameters(length=0.15, radius=0.01, max_pull=0.01)] * 2, routed=True),
    mk.Arm([mk.SegmentedSectionParameters(0.15, 0.0125, 0.0, 0.06, 4)] * 2),
]


@pytest.mark.parametrize("arm", ARMS, ids=lambda a: a.kind)
def test_each_function_draws(arm):
    q = arm.project_to_limits(arm.lower_limits + 0.7 * (arm.upper_limits - arm.lower_limits))
    assert plot.drawn_fraction(plot.axes()) == 0.0  # the measure itself: nothing drawn, nothing counted
    assert plot.drawn_fraction(plot.backbone(arm, q, tip_frame=True)) > 0.005
    Q = arm.project_to_limits(np.stack([arm.zero_joints(), q]))
    assert plot.drawn_fraction(plot.backbone(arm, Q)) > 0.005
    assert plot.drawn_fraction(plot.workspace(arm, samples=500)) > 0.005
    assert plot.drawn_fraction(plot.solve_path(arm, np.linspace(Q[0], Q[1], 10), targets=np.zeros(3))) > 0.001
    assert plot.drawn_fraction(plot.frames(arm.pose(Q))) > 0.001


def test_axes_are_equal_and_accumulate():
    arm = mk.prototype_arm()
    ax = plot.backbone(arm, arm.zero_joints())
    spans = [np.diff(lim)[0] for lim in (ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d())]
    assert np.allclose(spans, spans[0]) and spans[0] >= 0.449  # the 0.45 m straight arm fits
    far = np.eye(4)
    far[0, 3] = 1.0
    plot.frames(far, ax=ax)
    assert ax.get_xlim3d()[0] <= 0.0 and ax.get_xlim3d()[1] >= 1.0  # widened, the arm still in view


def test_bad_input_raises():
    arm = mk.prototype_arm()
    with pytest.raises(ValueError, match="expected shape"):
        plot.backbone(arm, np.zeros(5))
    with pytest.raises(ValueError):
        plot.backbone(arm, np.full(9, np.nan))
    with pytest.raises(ValueError):
        plot.frames(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        plot.workspace(arm, samples=0)
    with pytest.raises(TypeError, match="3D Axes"):
        plot.backbone(arm, arm.zero_joints(), ax=plt.figure().add_subplot())
