"""Python against C++: the same arms (the prototype at its compile-time size among them) give the same
poses, Jacobians and solves as the C++ library. ctest runs tests/python_reference.cpp and names it in
MODALKIN_CPP_REFERENCE; without it these tests are skipped (a failure in CI, conftest.py).

The two are different builds: the module is compiled for this CPU by the set-up (FMA, AVX-512), the
reference portably. So the comparison is to a tolerance that no contraction of a*b+c can reach
(1e-13 of the scale) and on solve outcomes that do not hang on the last bit: the status, the point
reached judged by the module's own pose, and the solution found from the same start (to 1e-9);
never the iteration counts."""

import json
import math
import os
import subprocess

import numpy as np
import pytest

import modalkin as mk

from conftest import rotation_angle

PARAMETERS = {
    "extensors": mk.SectionParameters,
    "extensible_bending": mk.ExtensibleBendingParameters,
    "inextensible_bending": mk.InextensibleBendingParameters,
    "tendon_pairs": mk.TendonPairsParameters,
    "segmented_extensors": mk.SegmentedSectionParameters,
}


def reference(*args):
    program = os.environ.get("MODALKIN_CPP_REFERENCE")
    if not program:
        pytest.skip("MODALKIN_CPP_REFERENCE is not set (ctest sets it to the python_reference program)")
    return json.loads(subprocess.run([program, *args], check=True, capture_output=True, text=True).stdout)


@pytest.fixture(scope="module")
def cases():
    return reference()


def arm_of(case):
    sections = [PARAMETERS[case["kind"]](**fields) for fields in case["sections"]]
    offsets = np.array(case["joint_offsets"], dtype=float).reshape(-1, 4, 4)
    base = np.array(case["base"], dtype=float).reshape(4, 4)
    return mk.Arm(sections, offsets, base, model=case["model"], routed=case["routed"])


def test_every_kind_is_covered(cases):
    assert {c["kind"] for c in cases} == set(PARAMETERS)
    assert any(c["routed"] for c in cases)


def test_poses_and_jacobians_are_the_cpp_ones(cases):
    for case in cases:
        arm = arm_of(case)
        assert arm.kind == case["kind"] and arm.model == case["model"]
        Q = np.array([e["q"] for e in case["evaluations"]], dtype=float)
        xi = np.array([e["xi"] for e in case["evaluations"]])
        poses = np.array([e["pose"] for e in case["evaluations"]]).reshape(-1, 4, 4)
        jacobians = np.array([e["jacobian"] for e in case["evaluations"]]).reshape(len(Q), 6, -1)
        for q, x, T, J in zip(Q, xi, poses, jacobians):
            # The same C++ code on a runtime-sized arm, another build: to rounding (1e-13 of the scale).
            np.testing.assert_allclose(arm.pose(q, x), T, rtol=0, atol=1e-13, err_msg=str(case["kind"]))
            np.testing.assert_allclose(arm.jacobian(q, x), J, rtol=0, atol=1e-13 * max(1, np.abs(J).max()))
        # And the batch calls.
        np.testing.assert_allclose(arm.pose(Q, xi), poses, rtol=0, atol=1e-13)
        np.testing.assert_allclose(arm.jacobian(Q, xi), jacobians, rtol=0, atol=1e-13 * max(1, np.abs(jacobians).max()))


def test_solves_are_the_cpp_ones(cases):
    for case in cases:
        arm = arm_of(case)
        for solve in case["solves"]:
            r = mk.solve_position(arm, solve["target"], np.zeros(arm.num_joints))
            assert r.status.name == solve["status"], case["kind"]
            reached = np.linalg.norm(arm.pose(r.q)[:3, 3] - np.asarray(solve["target"]))
            if r.status == mk.SolveStatus.converged:
                assert reached <= 1e-9 * (1 + 1e-9), (case["kind"], reached)
            np.testing.assert_allclose(r.position_error, reached, rtol=0, atol=1e-12)
            np.testing.assert_allclose(r.q, solve["q"], rtol=0, atol=1e-9)


def test_paper_scenarios_are_the_cpp_ones():
    from modalkin import paper

    expected = reference("--scenarios")
    for name in ("spiral", "arc", "line", "sweep_orientations"):
        np.testing.assert_allclose(getattr(paper, name)(7), expected[name], rtol=0, atol=1e-13, err_msg=name)
    np.testing.assert_allclose(paper.line_orientations(), expected["line_orientations"], rtol=0, atol=1e-13)
    np.testing.assert_array_equal(paper.sweep_position(), expected["sweep_position"])


def test_pose_and_orientation_solves_reach_the_cpp_targets(cases):
    """The same targets as C++'s: the same status, the pose reached judged by the arm's pose and the
    chord angle of conftest.rotation_angle (a rotation read transposed reaches R^T, about as reachable, and fails here),
    and the C++ answer reaching it too by the module's own pose. The solver stops at 1e-6 rad by its
    own measure; 2e-6 here leaves room for a truncated model's rotation, orthonormal only to its order."""
    for case in cases:
        arm = arm_of(case)
        for solve in case["pose_solves"]:
            p = np.asarray(solve["position"])
            R = np.asarray(solve["rotation"]).reshape(3, 3)
            zeros = np.zeros(arm.num_joints)
            r = mk.solve_pose(arm, p, R, zeros, max_time=math.inf)
            o = mk.solve_orientation(arm, R, zeros, max_time=math.inf)
            assert r.status.name == solve["pose_status"] and o.status.name == solve["orientation_status"], case["kind"]
            # The same solution from the same start: to 1e-9 for the pose (the builds' roundings part it by
            # 5e-12 at most), 1e-6 for the orientation alone, whose free joints drift with them (8e-9 seen).
            np.testing.assert_allclose(r.q, solve["pose_q"], rtol=0, atol=1e-9, err_msg=case["kind"])
            np.testing.assert_allclose(o.q, solve["orientation_q"], rtol=0, atol=1e-6, err_msg=case["kind"])
            for q, converged in ((r.q, r.ok), (np.asarray(solve["pose_q"]), solve["pose_status"] == "converged")):
                if converged:
                    T = arm.pose(q)
                    assert np.linalg.norm(T[:3, 3] - p) <= 1e-7 and rotation_angle(T[:3, :3], R) <= 2e-6, case["kind"]
            for q, converged in ((o.q, o.ok), (np.asarray(solve["orientation_q"]),
                                              solve["orientation_status"] == "converged")):
                if converged:
                    assert rotation_angle(arm.pose(q)[:3, :3], R) <= 2e-6, case["kind"]
