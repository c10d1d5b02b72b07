"""The solvers from Python: round trips, unreachable targets, batches equal to single solves, statuses."""

import math

import numpy as np
import pytest

import modalkin as mk

from conftest import kind_arms, random_joints, rotation_angle


def test_position_round_trips(prototype):
    for q in random_joints(prototype, 30, seed=20):
        target = prototype.pose(q)[:3, 3]
        r = mk.solve_position(prototype, target)
        assert r.status == mk.SolveStatus.converged and r.ok and bool(r)
        assert r.position_error <= 1e-9 and r.orientation_error == 0
        assert np.linalg.norm(prototype.pose(r.q)[:3, 3] - target) <= 1e-9
        assert prototype.within_limits(r.q)


@pytest.mark.parametrize("kind", ["extensible_bending", "inextensible_bending", "tendon_pairs"])
def test_position_round_trips_of_every_kind(kind):
    arm = kind_arms("msf11")[kind]
    for q in random_joints(arm, 10, seed=21):
        target = arm.pose(q, 1.5)[:3, 3]
        r = mk.solve_position(arm, target, xi=1.5)
        assert r.ok, r
        assert np.linalg.norm(arm.pose(r.q, 1.5)[:3, 3] - target) <= 1e-9 and arm.within_limits(r.q)


def test_unreachable_target_gives_the_closest_realizable_shape(prototype):
    r = mk.solve_position(prototype, [0.0, 0.0, 2.0])  # beyond the longest arm (0.63 m)
    assert r.status == mk.SolveStatus.unreachable and not r.ok
    np.testing.assert_allclose(r.q, np.full(9, 0.06), atol=1e-9)  # all extended: the nearest point
    assert abs(r.position_error - (2.0 - 0.63)) < 1e-9
    assert "unreachable" in repr(r)


UNTIMED = {"max_time": math.inf}  # no wall-time stop: the outcome must not hang on the machine's load


def test_pose_orientation_and_aim_round_trips(prototype):
    for q in random_joints(prototype, 5, seed=22):
        T = prototype.pose(q)
        r = mk.solve_pose(prototype, T[:3, 3], T[:3, :3], **UNTIMED)
        assert r.ok and r.position_error <= 1e-7 and r.orientation_error <= 1e-6
        reached = prototype.pose(r.q)  # judged apart from the solver's own figures
        assert np.linalg.norm(reached[:3, 3] - T[:3, 3]) <= 1e-7 and rotation_angle(reached[:3, :3], T[:3, :3]) <= 2e-6
        r2 = mk.solve_pose(prototype, T, **UNTIMED)  # the (4, 4) form
        assert r2.ok and rotation_angle(prototype.pose(r2.q)[:3, :3], T[:3, :3]) <= 2e-6
        o = mk.solve_orientation(prototype, T[:3, :3], **UNTIMED)
        assert o.ok and o.position_error == 0 and rotation_angle(prototype.pose(o.q)[:3, :3], T[:3, :3]) <= 2e-6
        a = mk.solve_aim(prototype, T[:3, 3], 2.5 * T[:3, 2], **UNTIMED)
        assert a.ok
        R = prototype.pose(a.q)
        z, z_target = (v / np.linalg.norm(v) for v in (R[:3, 2], T[:3, 2]))  # msf11: unit to its truncation
        assert np.linalg.norm(R[:3, 3] - T[:3, 3]) <= 1e-7 and math.acos(min(1.0, z @ z_target)) <= 1e-6
        assert prototype.within_limits(r.q) and prototype.within_limits(o.q) and prototype.within_limits(a.q)


def test_batch_position_solve_is_the_single_solve_per_row(prototype):
    Q = random_joints(prototype, 40, seed=23)
    targets = prototype.pose(Q)[:, :3, 3]
    targets[7] = [0.0, 0.0, 2.0]  # unreachable
    targets[9] = np.nan  # invalid: a status, not an exception
    batch = mk.solve_position(prototype, targets, threads=2)
    assert isinstance(batch, mk.BatchSolveResult) and len(batch) == 40
    assert batch.q.shape == (40, 9) and batch.status.dtype == np.uint8
    for i in range(40):
        single = mk.solve_position(prototype, targets[i])
        np.testing.assert_array_equal(batch.q[i], single.q)
        assert mk.SolveStatus(int(batch.status[i])) == single.status == batch[i].status
        assert batch.iterations[i] == single.iterations and batch.restarts[i] == single.restarts
        assert batch.position_error[i] == single.position_error or (math.isinf(single.position_error))
    assert batch[7].status == mk.SolveStatus.unreachable and batch[-31].status == mk.SolveStatus.invalid_input
    assert batch.ok.sum() == 38
    assert repr(batch) == "BatchSolveResult(M=40, converged=38, unreachable=1, invalid_input=1)"


def test_batch_starts_per_row_and_shared(prototype):
    Q = random_joints(prototype, 8, seed=24)
    targets = prototype.pose(Q)[:, :3, 3]
    per_row = mk.solve_position(prototype, targets, Q)  # started at the answer: no iteration needed
    assert per_row.ok.all() and (per_row.iterations <= 1).all()
    shared = mk.solve_position(prototype, targets, Q[0])
    np.testing.assert_array_equal(shared.q[0], per_row.q[0])


def test_batch_pose_solves(prototype):
    Q = random_joints(prototype, 6, seed=25)
    T = prototype.pose(Q)
    t = UNTIMED
    for batch in (mk.solve_pose(prototype, T, threads=2, **t), mk.solve_pose(prototype, T[:, :3, 3], T[:, :3, :3], **t),
                  mk.solve_orientation(prototype, T[:, :3, :3], **t),
                  mk.solve_aim(prototype, T[:, :3, 3], T[:, :3, 2], **t)):
        assert batch.ok.all(), batch
        assert batch.q.shape == (6, 9)


def test_batch_pose_rows_reach_their_own_targets(prototype):
    """Each row of an (M, 4, 4) or (M, 3) + (M, 3, 3) batch judged by the arm's pose against its own target
    with the chord angle: a wrong stride or a transposed rotation gives another row's (or R^T's) shape."""
    Q = random_joints(prototype, 6, seed=26)
    T = prototype.pose(Q)
    assert min(rotation_angle(T[i, :3, :3], T[i, :3, :3].T) for i in range(6)) > 0.05  # R^T is another target
    for batch in (mk.solve_pose(prototype, T, **UNTIMED), mk.solve_pose(prototype, T[:, :3, 3], T[:, :3, :3], **UNTIMED)):
        reached = prototype.pose(batch.q)
        for i in range(6):
            assert np.linalg.norm(reached[i, :3, 3] - T[i, :3, 3]) <= 1e-7, i
            assert rotation_angle(reached[i, :3, :3], T[i, :3, :3]) <= 2e-6, i
    o = mk.solve_orientation(prototype, T[:, :3, :3], **UNTIMED)
    for i, R in enumerate(prototype.pose(o.q)[:, :3, :3]):
        assert rotation_angle(R, T[i, :3, :3]) <= 2e-6, i


def test_paper_solver_and_options(prototype):
    q = np.full(9, 0.03)
    target = prototype.pose(q, 2.0)[:3, 3]
    r = mk.solve_position(prototype, target, np.full(9, 0.029), method=mk.PositionMethod.pseudo_inverse, xi=2.0,
                          tolerance=1e-10, max_iterations=50, restarts=0)
    assert r.ok and r.position_error <= 1e-10
    r = mk.solve_position(prototype, [0.1, 0.05, 0.4], max_iterations=1, restarts=0)
    assert r.status == mk.SolveStatus.iteration_limit and prototype.within_limits(r.q)
    r = mk.solve_pose(prototype, prototype.pose(q), algorithm=mk.PoseAlgorithm.slsqp, **UNTIMED)
    assert r.ok


def test_invalid_targets_and_starts_are_statuses(prototype):
    r = mk.solve_position(prototype, [np.nan, 0, 0.4])
    assert r.status == mk.SolveStatus.invalid_input and r.detail == "target must be finite"
    assert prototype.within_limits(r.q) and math.isinf(r.position_error)
    r = mk.solve_position(prototype, [0.1, 0, 0.4], np.full(9, np.inf))
    assert r.status == mk.SolveStatus.invalid_input and "q0" in r.detail
    r = mk.solve_pose(prototype, [0.1, 0, 0.4], np.zeros((3, 3)))
    assert r.status == mk.SolveStatus.invalid_input
    r = mk.solve_aim(prototype, [0.1, 0, 0.4], [0, 0, 0])
    assert r.status == mk.SolveStatus.invalid_input
