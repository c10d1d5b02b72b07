"""Every bad input gives a Python exception (TypeError for the wrong kind of value, ValueError for a
wrong value or shape) or, for a solve's target or start, a status: never a crash, and the arm keeps
working afterwards."""

import math

import numpy as np
import pytest

import modalkin as mk

Q = np.full(9, 0.02)


@pytest.mark.parametrize("q, error, message", [
    (np.full(9, np.nan), ValueError, r"q\[0\] \(section 1, actuator 1\) = nan: q must be finite"),
    (np.r_[Q[:8], np.inf], ValueError, r"q\[8\] \(section 3, actuator 3\) = inf"),
    (np.zeros(8), ValueError, r"q: expected shape \(9,\), got \(8,\)"),
    (np.zeros((4, 10)), ValueError, r"q: expected shape \(M, 9\), got \(4, 10\)"),
    (np.zeros((2, 3, 9)), ValueError, r"expected shape \(9,\), got \(2, 3, 9\)"),
    (np.zeros(()), ValueError, r"got \(\)"),
    (np.zeros(9, dtype=np.float32), TypeError, r"expected a float64 array, got dtype float32"),
    (np.zeros(9, dtype=np.int64), TypeError, r"got dtype int64"),
    (np.zeros(9, dtype=complex), TypeError, r"got dtype complex128"),
    (np.zeros(9, dtype=bool), TypeError, r"got dtype bool"),
    (np.array(["a"] * 9), TypeError, r"got dtype <U1"),
    (np.zeros(9, dtype=object), TypeError, r"got dtype object"),
    ("abc", TypeError, r"expected a float64 array or a sequence of numbers, got str"),
    (3.0, TypeError, r"got float"),
    ({"q": 1}, TypeError, r"got dict"),
    ([0.0] * 8 + ["x"], TypeError, r"expected numbers"),
    ([[0.0] * 9, [0.0] * 8], TypeError, r"expected numbers"),  # ragged
    ([0.0] * 8, ValueError, r"expected shape \(9,\), got \(8,\)"),
])
def test_bad_joints(prototype, q, error, message):
    finite_rule = "= nan" in message or "= inf" in message
    calls = {"pose": prototype.pose, "jacobian": prototype.jacobian, "backbone": lambda x: prototype.backbone(x, 4),
             "within_limits": prototype.within_limits, "project_to_limits": prototype.project_to_limits}
    for name, call in calls.items():
        if finite_rule and name == "within_limits":
            assert not call(q)  # not finite: not within the limits, which is no error
        elif finite_rule and name == "project_to_limits":
            with pytest.raises(ValueError, match="q must be finite"):
                call(q)
        else:
            with pytest.raises(error, match=message if name in ("pose", "jacobian") else None):
                call(q)
    np.testing.assert_array_equal(prototype.pose(Q), prototype.pose(Q.copy()))  # nothing broken


def test_lists_and_views_are_accepted(prototype):
    expected = prototype.pose(Q)
    np.testing.assert_array_equal(prototype.pose(list(Q)), expected)
    np.testing.assert_array_equal(prototype.pose(tuple(int(0) for _ in range(9))), prototype.pose(np.zeros(9)))
    np.testing.assert_array_equal(prototype.pose(np.repeat(Q, 2)[::2]), expected)  # a strided view
    np.testing.assert_array_equal(prototype.pose(np.repeat(Q, 2)[::-2][::-1]), expected)
    # float64 at a stride that is not a whole number of elements: copied, not refused.
    record = np.zeros(9, dtype=[("x", "f8"), ("flag", "u1")])
    record["x"] = Q
    np.testing.assert_array_equal(prototype.pose(record["x"]), expected)
    np.testing.assert_array_equal(prototype.pose([list(Q)] * 2), np.array([expected] * 2))


@pytest.mark.parametrize("xi, error, message", [
    (3.5, ValueError, r"xi = 3.5 is outside \[0, 3\]"),
    (-0.1, ValueError, r"xi = -0.1 is outside \[0, 3\]"),
    (math.nan, ValueError, r"xi = nan: xi must be finite"),
    (math.inf, ValueError, r"xi must be finite"),
    ("tip", TypeError, r"xi must be a number"),
    (True, TypeError, r"xi must be a number"),
    ([1.0], TypeError, r"xi must be a number"),
    (np.array([1.0]), TypeError, r"xi must be a number"),
])
def test_bad_xi(prototype, xi, error, message):
    with pytest.raises(error, match=message):
        prototype.pose(Q, xi)
    with pytest.raises(error, match=message):
        prototype.jacobian(Q, xi)


def test_bad_batch_arguments(prototype):
    Qs = np.tile(Q, (5, 1))
    with pytest.raises(ValueError, match=r"xi: expected shape \(5,\), got \(4,\)"):
        prototype.pose(Qs, np.ones(4))
    with pytest.raises(TypeError, match="dtype float32"):
        prototype.pose(Qs, np.ones(5, dtype=np.float32))
    with pytest.raises(ValueError, match="invalid = 'ignore'"):
        prototype.pose(Qs, invalid="ignore")
    with pytest.raises(ValueError, match="threads = -1"):
        prototype.pose(Qs, threads=-1)
    with pytest.raises(ValueError, match="count = 1"):
        prototype.backbone(Q, 1)
    with pytest.raises(TypeError):
        prototype.pose(Qs, threads="two")


@pytest.mark.parametrize("sections, message", [
    ([mk.SectionParameters(0.15, -0.01, 0.0, 0.06)], r"section 1: radius must be > 0 \(got radius = -0.01\)"),
    ([mk.SectionParameters(0.15, 0.01, 0.0, 0.06), mk.SectionParameters(math.nan, 0.01, 0.0, 0.06)],
     r"section 2: rest_length must be finite"),
    ([mk.SectionParameters(0.15, 0.01, 0.07, 0.06)], r"l_min must be <= l_max"),
    ([mk.SectionParameters()], r"not set\?"),
    ([mk.ExtensibleBendingParameters(2.0, 0.2, 0.1)], r"section 1: min_length must be <= max_length"),
    ([mk.InextensibleBendingParameters(0.1, -1.0)], r"section 1: max_bend"),
    ([mk.TendonPairsParameters(0.1, 0.01, 0.0)], r"section 1: max_pull"),
    ([mk.SegmentedSectionParameters(0.15, 0.01, 0.0, 0.06, 0)], r"section 1: segments"),
    ([], r"at least one section"),
])
def test_invalid_parameters_are_rejected_where_the_arm_is_built(sections, message):
    with pytest.raises(ValueError, match=message):
        mk.Arm(sections)


def test_invalid_arm_arguments():
    s = [mk.SectionParameters(0.15, 0.0125, 0.0, 0.06)] * 2
    sheared = np.tile(np.eye(4), (2, 1, 1))
    sheared[1, 0, 1] = 0.5
    with pytest.raises(ValueError, match="joint offset of section 2"):
        mk.Arm(s, sheared)
    with pytest.raises(ValueError, match=r"joint_offsets: expected shape \(2, 4, 4\), got \(3, 4, 4\)"):
        mk.Arm(s, np.tile(np.eye(4), (3, 1, 1)))
    base = np.eye(4)
    base[0, 3] = np.nan
    with pytest.raises(ValueError, match="base mount"):
        mk.Arm(s, base=base)
    with pytest.raises(ValueError, match="unknown model 'msf16'"):
        mk.Arm(s, model="msf16")
    with pytest.raises(ValueError, match="unknown model"):
        mk.prototype_arm(model="MSF11")
    with pytest.raises(ValueError, match="routed=True"):
        mk.Arm(s, routed=True)
    with pytest.raises(TypeError, match=r"sections\[1\] is a TendonPairsParameters"):
        mk.Arm([s[0], mk.TendonPairsParameters(0.1, 0.01, 0.01)])
    with pytest.raises(TypeError, match="sections\\[0\\] is a float"):
        mk.Arm([0.15, 0.01])
    with pytest.raises(TypeError):
        mk.Arm(s[0])  # not a sequence
    assert mk.Arm(tuple(s)).num_sections == 2  # any sequence
    with pytest.raises(ValueError, match="sections = 0"):
        mk.prototype_arm(sections=0)
    with pytest.raises(ValueError, match="ActuatorLayout"):
        mk.ActuatorLayout([0.0, 1.0], [0.01, 0.01])
    with pytest.raises(ValueError, match="ell = 0.0"):
        mk.curvature_coordinates([0.1, 0.2], 0.0)


def test_solver_inputs(prototype):
    with pytest.raises(ValueError, match=r"target: expected shape \(3,\), got \(2,\)"):
        mk.solve_position(prototype, [0.1, 0.2])
    with pytest.raises(ValueError, match=r"q0: expected shape \(9,\), got \(8,\)"):
        mk.solve_position(prototype, [0.1, 0.2, 0.4], np.zeros(8))
    with pytest.raises(ValueError, match=r"q0: expected shape \(4, 9\)"):
        mk.solve_position(prototype, np.zeros((4, 3)), np.zeros((3, 9)))
    with pytest.raises(ValueError, match="options.tolerance must be finite and > 0"):
        mk.solve_position(prototype, [0.1, 0.2, 0.4], tolerance=-1.0)
    with pytest.raises(ValueError, match="options.max_time must be > 0"):
        mk.solve_pose(prototype, np.eye(4), max_time=0.0)
    with pytest.raises(ValueError, match="xi must be <= the section count"):
        mk.solve_position(prototype, [0.1, 0.2, 0.4], xi=4.0)
    with pytest.raises(ValueError, match="xi = -1"):
        mk.solve_aim(prototype, [0.1, 0.2, 0.4], [0, 0, 1], xi=-1.0)
    with pytest.raises(ValueError, match=r"rotation: expected shape \(3, 3\)"):
        mk.solve_orientation(prototype, np.eye(4))
    with pytest.raises(ValueError, match=r"rotation: expected shape \(5, 3, 3\)"):
        mk.solve_pose(prototype, np.zeros((5, 3)), np.zeros((4, 3, 3)))
    with pytest.raises(TypeError, match="dtype int64"):
        mk.solve_position(prototype, np.array([0, 0, 1]))
    with pytest.raises(TypeError):
        mk.solve_position("arm", [0.1, 0.2, 0.4])
    # Not finite: a status, the best point within the limits.
    r = mk.solve_pose(prototype, [0.1, math.inf, 0.4], np.eye(3))
    assert r.status == mk.SolveStatus.invalid_input and prototype.within_limits(r.q)


def test_bad_out_arrays(prototype):
    read_only = np.empty((4, 4))
    read_only.flags.writeable = False
    for out, error, message in [
        (np.empty((4, 4), dtype=np.float32), TypeError, "out: expected a float64 array"),
        (np.empty((4, 5)), ValueError, r"out: expected a C-contiguous array of shape \(4, 4\)"),
        (np.empty((4, 4), order="F"), ValueError, "C-contiguous"),
        (np.empty((8, 8))[::2, ::2], ValueError, "C-contiguous"),
        (read_only, TypeError, "writable"),
        ([0.0] * 16, TypeError, "got list"),
    ]:
        with pytest.raises(error, match=message):
            prototype.pose(Q, out=out)
    with pytest.raises(ValueError, match=r"shape \(3, 4, 4\)"):
        prototype.pose(np.tile(Q, (3, 1)), out=np.empty((4, 4)))
    with pytest.raises(ValueError, match=r"shape \(6, 9\)"):
        prototype.jacobian(Q, out=np.empty((4, 4)))
