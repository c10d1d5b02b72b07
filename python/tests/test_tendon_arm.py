"""A lab's tendon arm as a new user meets it (modalkin.TENDON_ARM_FILE, arms/ceiling_tendon_arm.json:
three routed tendon-pair sections hung 500 mm up, base turned 180 degrees about x, a 30 g gripper):
one set of coordinates per Dynamics, the tendons' forces and tensions against the tendons' own
geometry, poses outside the limits flagged, and statics, tensions and a simulation end to end."""

import json
import pickle
import pydoc
import warnings

import numpy as np
import pytest

import modalkin as mk

MOTORS = np.array([0.006, -0.003, 0.009, -0.001, 0.011, 0.004])  # m, inside the motors' box


@pytest.fixture(scope="module")
def dyn():
    return mk.Dynamics.load(mk.TENDON_ARM_FILE)


def chain_by_hand(dyn):
    """The arm of the sections' own pulls, built from the file's parts without routing."""
    routed = dyn.routed_arm
    return mk.Arm(routed.sections, routed.joint_offsets, routed.base, model=routed.model)


def tendon_lengths(dyn, q, per_section):
    """Each tendon's length from the base to its anchor, tendon 4k + c at c * 90 degrees and its
    section's radius in the backbone's frames: chords between dense frames of the backbone."""
    N = dyn.num_sections
    frames = dyn.backbone(q, N * per_section + 1)
    out = []
    for k, section in enumerate(dyn.arm.sections):
        for c in range(4):
            a = c * np.pi / 2
            points = frames[:(k + 1) * per_section + 1] @ [section.radius * np.cos(a), section.radius * np.sin(a), 0, 1]
            out.append(np.linalg.norm(np.diff(points[:, :3], axis=0), axis=1).sum())
    return np.array(out)


def tendon_pulls(dyn, q):
    """How far each tendon is drawn in at q, from its length at the straight arm: chord sums at two
    densities, Richardson-extrapolated (their error is the square of the chord's angle)."""
    def length(x):
        return (4 * tendon_lengths(dyn, x, 400) - tendon_lengths(dyn, x, 200)) / 3
    return length(np.zeros(dyn.num_joints)) - length(q)


def test_dynamics_and_its_arm_share_one_set_of_coordinates(dyn):
    q = dyn.routed_arm.section_joints(MOTORS)  # the dynamics' state: the sections' own pulls
    assert not dyn.arm.routed and dyn.routed_arm.routed
    by_hand = chain_by_hand(dyn)
    np.testing.assert_array_equal(dyn.arm.tip_pose(q), by_hand.tip_pose(q))
    np.testing.assert_array_equal(dyn.tip_pose(q), by_hand.tip_pose(q))
    np.testing.assert_array_equal(dyn.backbone(q, 7), by_hand.backbone(q, 7))
    # The motor-space arm at the motors is the same shape.
    np.testing.assert_allclose(dyn.routed_arm.tip_pose(MOTORS), dyn.tip_pose(q), rtol=0, atol=1e-15)
    # The limits the dynamics penalise are those of its arm.
    np.testing.assert_array_equal(dyn.lower_limits, dyn.arm.lower_limits)
    # A Dynamics of an arm that is not routed has no routed arm, and its arm is the one given.
    plain = mk.Dynamics(by_hand, dyn.physics, dyn.tips)
    assert plain.routed_arm is None and plain.arm is by_hand


def test_joint_forces_are_the_virtual_work_of_the_tendons_pulls(dyn):
    q = dyn.routed_arm.section_joints(MOTORS)
    np.testing.assert_allclose(tendon_pulls(dyn, q), np.repeat(MOTORS.reshape(3, 2), 2, axis=0).ravel() *
                               np.tile([1, 1, -1, -1], 3), rtol=0, atol=1e-10)
    h = 1e-6
    W = np.array([(tendon_pulls(dyn, q + h * e) - tendon_pulls(dyn, q - h * e)) / (2 * h)
                  for e in np.eye(dyn.num_joints)]).T  # d pull / d q, (12, 6)
    t = np.abs(np.random.default_rng(46).normal(size=12))
    tau = dyn.joint_forces(t)
    assert np.abs(tau - W.T @ t).max() < 1e-8 * np.abs(tau).max()


def test_elastic_tensions_are_each_tendons_stretch(dyn):
    q = dyn.routed_arm.section_joints(MOTORS)
    pulls = tendon_pulls(dyn, q)
    motors = pulls + np.where(np.arange(12) % 3 == 0, -0.002, 0.003)  # some tendons slack
    t = dyn.tensions(motors, q, stiffness=2000.0)
    np.testing.assert_allclose(t, 2000.0 * np.maximum(0.0, motors - pulls), rtol=0, atol=1e-6)
    assert np.count_nonzero(t == 0.0) == 4
    with pytest.raises(ValueError, match="stiffness"):
        dyn.tensions(motors, q, stiffness=0.0)
    with pytest.raises(ValueError, match=">= 0"):
        dyn.joint_forces(-t)
    with pytest.raises(ValueError, match="tendon_pairs"):
        mk.prototype_dynamics(mk.prototype_arm(model="msf11")).joint_forces(np.zeros(12))


def test_holding_forces_outside_the_limits_are_flagged(dyn):
    inside = dyn.routed_arm.section_joints(MOTORS)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dyn.holding_forces(inside)  # within the limits: no word
    outside = inside.copy()
    outside[4] = 1.5 * dyn.upper_limits[4]
    with pytest.warns(mk.BeyondLimitsWarning, match=r"q\[4\]"):
        tau = dyn.holding_forces(outside)
    assert np.all(np.isfinite(tau))
    with warnings.catch_warnings():
        warnings.simplefilter("error", mk.BeyondLimitsWarning)
        with pytest.raises(mk.BeyondLimitsWarning):
            dyn.holding_forces(outside)


def test_the_ceiling_arm_hangs_holds_a_pose_by_tendons_and_settles_there(dyn):
    # Straight under gravity, from its own base: 370 mm of arm below the mount at 500 mm.
    q, status, _, _ = dyn.equilibrium()
    assert status == mk.StaticsStatus.converged and np.abs(q).max() < 1e-12
    np.testing.assert_allclose(dyn.tip_pose(q)[:3, 3], [0, 0, 0.5 - 0.37], rtol=0, atol=1e-12)
    # A bent pose's holding forces as the least tendon tensions, and back to that pose.
    target = dyn.routed_arm.section_joints(MOTORS)
    hold = dyn.holding_forces(target)
    t, tension_status = dyn.least_tensions(hold)
    assert tension_status == mk.TensionStatus.ok and t.min() >= 0
    np.testing.assert_allclose(dyn.joint_forces(t), hold, rtol=0, atol=1e-12 * np.abs(hold).max())
    q, status, _, _ = dyn.equilibrium(dyn.joint_forces(t))
    assert status == mk.StaticsStatus.converged and np.abs(q - target).max() < 1e-9
    # Stepped to it from straight in 3 s (the file's joint damping settles it).
    run = mk.simulate(dyn, np.zeros(6), forces=dyn.joint_forces(t), duration=3.0)
    assert run.status == mk.StepStatus.ok
    assert np.abs(run.q_final - target).max() < 1e-5 and np.abs(run.v_final).max() < 1e-4


def test_the_least_effort_ik_holds_a_target_with_less_tension_than_random_starts(dyn):
    """The file's arm, 10 seeded reachable targets: the least tendon tensions that hold the answer
    (by least_tensions, not the solver's objective) have a norm at most the least of 20 random-start
    solves of solve_position; each answer within the motors' box and on the target. Its q is in the
    routed arm's motors, as solve_position's."""
    arm = dyn.routed_arm
    rng = np.random.default_rng(46)

    def tension_norm(motors):
        with warnings.catch_warnings():  # a motor box lets a section past its own limits (warned)
            warnings.simplefilter("ignore", mk.BeyondLimitsWarning)
            t, _ = dyn.least_tensions(dyn.holding_forces(arm.section_joints(motors)))
        return np.linalg.norm(t)

    for _ in range(10):
        target = arm.tip_pose(rng.uniform(arm.lower_limits, arm.upper_limits))[:3, 3]
        solves = [mk.solve_position(arm, target, rng.uniform(arm.lower_limits, arm.upper_limits)) for _ in range(20)]
        least_random = min(tension_norm(r.q) for r in solves if r.ok)
        best = mk.solve_position_least_effort(dyn, target)
        assert best.ok and arm.within_limits(best.q)
        assert np.linalg.norm(arm.tip_pose(best.q)[:3, 3] - target) <= 1e-9
        assert tension_norm(best.q) <= least_random * (1 + 1e-9)
    with pytest.raises(ValueError, match="box-limited"):
        bending = mk.Arm([mk.InextensibleBendingParameters(length=0.15, max_bend=2.0)] * 2, model="exact")
        mk.solve_position_least_effort(mk.Dynamics(bending, [mk.SectionPhysics(0.05, disc_radius=0.01)] * 2),
                                       [0, 0, 0.25])


def test_a_section_split_into_short_pieces_is_the_same_arc():
    """150 mm with 12 mm tendons as 20 pieces of 7.5 mm (each narrower than its radius): at a twentieth
    of the pull each, the pieces make the whole section's arc."""
    whole = mk.Arm([mk.TendonPairsParameters(length=0.15, radius=0.012, max_pull=0.015)], model="exact")
    pieces = mk.Arm([mk.TendonPairsParameters(length=0.0075, radius=0.012, max_pull=0.015 / 20)] * 20, model="exact")
    d = np.array([0.011, -0.006])
    np.testing.assert_allclose(pieces.tip_pose(np.tile(d / 20, 20)), whole.tip_pose(d), rtol=0, atol=1e-14)


def test_help_on_a_bound_method_shows_its_documentation(dyn):
    text = pydoc.render_doc(dyn.holding_forces)
    assert "Inverse statics" in text and "holding_forces(self, q" in text


def measured_pulls(arm, motors, pieces=8):
    """Each section's largest tendon-pair pull, from the turns between frames along it (a
    constant-curvature section turns by theta about an axis in its base plane, a piece of it by
    theta / pieces, so bends past pi are measured too; its pairs shorten by r theta times the axis's
    components), never from the motor map."""
    pulls = []
    for k, section in enumerate(arm.sections):
        theta, axis = 0.0, None
        for i in range(pieces):
            turn = arm.pose(motors, k + i / pieces)[:3, :3].T @ arm.pose(motors, k + (i + 1) / pieces)[:3, :3]
            theta += np.arccos(np.clip((np.trace(turn) - 1) / 2, -1, 1))
            if axis is None:
                axis = np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]])
                axis = axis / np.linalg.norm(axis) if np.linalg.norm(axis) > 0 else axis
        pulls.append(section.radius * theta * np.abs(axis[:2]).max())
    return np.array(pulls)


def test_section_pulls_bound_each_sections_own_bend(dyn, tmp_path):
    """limits='section_pulls': max_pull bounds each section's own pulls (its bend), not its motors'
    travel; the file, the arm, pickling, calibration and the least-effort IK keep it, and the frames
    agree."""
    travel = dyn.routed_arm
    assert travel.limits == "motor_travel" and travel.box_limits and dyn.arm.limits is None
    pulls = mk.Arm(travel.sections, travel.joint_offsets, travel.base, model=travel.model, routed=True,
                   limits="section_pulls")
    assert pulls.limits == "section_pulls" and not pulls.box_limits and "limits='section_pulls'" in repr(pulls)
    max_pull = travel.sections[0].max_pull
    # In the motors' box a distal section bends past its own max_pull.
    rng = np.random.default_rng(8)
    in_box = rng.uniform(travel.lower_limits, travel.upper_limits, (300, 6))
    assert travel.within_limits(in_box).all()
    assert sum(measured_pulls(travel, m)[2] > 1.05 * max_pull for m in in_box) > 30
    # Section pulls: within_limits is what the frames measure, and projection lands in the set.
    motors = rng.uniform(pulls.lower_limits, pulls.upper_limits, (600, 6))
    inside = pulls.within_limits(motors)
    for m, ok in zip(motors, inside):
        most = measured_pulls(pulls, m).max()
        if abs(most - max_pull) > 1e-9:
            assert ok == (most < max_pull)
    assert 20 < inside.sum() < 580
    projected = pulls.project_to_limits(motors)
    assert pulls.within_limits(projected).all()
    assert max(measured_pulls(pulls, m).max() for m in projected) < max_pull + 1e-12
    np.testing.assert_array_equal(projected[inside], motors[inside])
    # Kept by pickling, to_dict and the arm file; refused where it means nothing.
    assert pickle.loads(pickle.dumps(pulls)).limits == "section_pulls"
    assert mk.Arm.from_dict(pulls.to_dict()).limits == "section_pulls"
    pulls.save(tmp_path / "pulls.json")
    assert mk.Arm.load(tmp_path / "pulls.json").limits == "section_pulls"
    commands = pulls.project_to_limits(rng.uniform(pulls.lower_limits, pulls.upper_limits, (40, 6)))
    frames = np.array([[pulls.pose(m, float(k + 1), mk.JointFrame.before_offset) for k in range(3)] for m in commands])
    assert pulls.calibrate(commands, frames, check="none").arm.limits == "section_pulls"
    with pytest.raises(ValueError, match="routed"):
        mk.Arm(travel.sections, model=travel.model, limits="section_pulls")
    with pytest.raises(ValueError, match="motor_travel"):
        mk.Arm(travel.sections, model=travel.model, routed=True, limits="bends")
    # The file's own arm with section pulls: its Dynamics' least-effort IK answers inside them.
    description = json.loads(mk.TENDON_ARM_FILE.read_text())
    description["limits"] = "section_pulls"
    (tmp_path / "ceiling.json").write_text(json.dumps(description))
    within = mk.Dynamics.load(tmp_path / "ceiling.json")
    assert within.routed_arm.limits == "section_pulls"
    for _ in range(5):
        target = pulls.tip_pose(pulls.project_to_limits(rng.uniform(pulls.lower_limits, pulls.upper_limits)))[:3, 3]
        best = mk.solve_position_least_effort(within, target)
        assert best.ok and pulls.within_limits(best.q)
        assert measured_pulls(pulls, best.q).max() < max_pull + 1e-12
        assert np.linalg.norm(pulls.tip_pose(best.q)[:3, 3] - target) <= 1e-9
