"""modalkin.transforms against the C++ arm file reader's axis-angle rotations (an independent
implementation), its inverse over the whole range of angles, and bad input."""

import math

import numpy as np
import pytest

import modalkin as mk
from modalkin.transforms import axis_angle, rigid, rotation


def test_rigid_is_the_arm_files_axis_angle_transform():
    rng = np.random.default_rng(7)
    section = {"length": 0.15, "radius": 0.01, "max_pull": 0.01}
    for _ in range(50):
        axis, angle = rng.normal(size=3), rng.uniform(-2 * math.pi, 2 * math.pi)
        t = rng.uniform(-1, 1, 3)
        base = {"translation": t.tolist(), "rotation": {"axis": axis.tolist(), "angle": angle}}
        arm = mk.Arm.from_dict({"modalkin_arm": 1, "kind": "tendon_pairs", "base": base, "sections": [section]})
        np.testing.assert_allclose(rigid(angle * axis / np.linalg.norm(axis), t), arm.base, rtol=0, atol=2e-15)


def test_axis_angle_inverts_rotation_up_to_pi():
    rng = np.random.default_rng(8)
    for n in range(3000):
        k = rng.normal(size=3)
        k /= np.linalg.norm(k)
        # Uniform angles, and angles within 1e-16 ... 1e-1 of 0 and of pi, where one formula alone loses digits.
        a = [rng.uniform(0, math.pi), 10 ** rng.uniform(-16, -1), math.pi - 10 ** rng.uniform(-16, -1)][n % 3]
        R = rotation(a * k)
        assert np.abs(R.T @ R - np.eye(3)).max() < 4e-15 and abs(np.linalg.det(R) - 1) < 4e-15
        w = axis_angle(R)
        assert np.abs(rotation(w) - R).max() < 4e-15
        if math.pi - a > 1e-7:  # at pi itself k and -k are the same rotation
            assert np.abs(w - a * k).max() < 4e-15, (a, w - a * k)
    assert np.array_equal(axis_angle(np.eye(3)), np.zeros(3)) and np.array_equal(rotation([0, 0, 0]), np.eye(3))


def test_bad_input_raises():
    for bad in ([1.0, 2.0], [0.0, np.nan, 0.0], "xyz"):
        with pytest.raises(ValueError):
            rotation(bad)
    with pytest.raises(ValueError, match="translation"):
        rigid([0, 0, 0], [0, 0, np.inf])
    with pytest.raises(ValueError, match="not a rotation"):
        axis_angle(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="3, 3"):
        axis_angle(np.eye(4))
