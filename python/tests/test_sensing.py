"""Shape sensing from Python (docs/sensing.md): tracker frames and markers in the world or a tracker's
frame read back as each kind's joints; bends through 270 degrees along a time series at the noise the
estimate reports; a fit the model cannot explain raises (or warns) with the estimate; bad input is a
ValueError naming the argument. The synthetic tracker data are made here, from the arm's poses."""

import math
import warnings

import numpy as np
import pytest

import modalkin as mk
from modalkin.transforms import rigid, rotation
from conftest import base_mount, kind_arms, random_joints

SIGMA_P, SIGMA_R = 2e-4, math.radians(0.2)


def tip_frames(arm, q, rng=None):
    """The frame at each section's tip (before its joint offset), with tracker noise when rng is given."""
    frames = np.array([arm.pose(q, float(k), mk.JointFrame.before_offset) for k in range(1, arm.num_sections + 1)])
    if rng is not None:
        for T in frames:
            T[:3, 3] += rng.normal(scale=SIGMA_P, size=3)
            T[:3, :3] = T[:3, :3] @ rotation(rng.normal(scale=SIGMA_R, size=3))
    return frames


def ring_markers(arm, q, rng):
    """Three markers on a 15 mm ring on each tip disc: positions, where they sit, their offsets."""
    angles = 0.3 + 2 * math.pi * np.arange(3) / 3
    ring = np.stack([0.015 * np.cos(angles), 0.015 * np.sin(angles), np.zeros(3)], axis=1)
    points, xi, offsets = [], [], []
    for k in range(1, arm.num_sections + 1):
        T = arm.pose(q, float(k), mk.JointFrame.before_offset)
        for offset in ring:
            points.append(T[:3, :3] @ offset + T[:3, 3] + rng.normal(scale=SIGMA_P, size=3))
            xi.append(float(k))
            offsets.append(offset)
    return np.array(points), np.array(xi), np.array(offsets)


@pytest.mark.parametrize("kind", ["extensors", "extensible_bending", "inextensible_bending", "tendon_pairs"])
def test_exact_world_frames_read_back_every_kind(kind):
    arm = kind_arms("exact")[kind]
    for q in random_joints(arm, 10, seed=4):
        est = arm.estimate_shape(tip_frames(arm, q))
        assert est.status == mk.SensingStatus.ok and est.ok
        np.testing.assert_allclose(est.q, q, atol=1e-9)
        assert est.max_position_error < 1e-12


def hanging_tendon_arm():
    """The user's rig: a routed two-section tendon arm hanging from the ceiling, exact model."""
    section = mk.TendonPairsParameters(length=0.18, radius=0.008, max_pull=0.04)
    offset = np.eye(4)
    offset[:2, :2] = [[math.cos(0.5), -math.sin(0.5)], [math.sin(0.5), math.cos(0.5)]]
    base = np.eye(4)
    base[:3, :3] = rotation(np.array([math.pi, 0, 0]))  # z pointing down
    base[:3, 3] = [0.4, -0.1, 2.2]
    return mk.Arm([section] * 2, [offset, np.eye(4)], base, model="exact", routed=True)


def test_the_users_world_frame_tip_is_read_as_the_section_it_is():
    arm = hanging_tendon_arm()
    mu = arm.motor_joints(np.array([0.01, -0.02, 0.015, 0.005]))
    frames = tip_frames(arm, mu)
    naive = mk.section_configuration(frames[0])  # a world-frame pose taken as section-local: nonsense
    assert abs(naive.s - 0.18) > 0.1
    est = arm.estimate_shape(frames)
    np.testing.assert_allclose(est.q, mu, atol=1e-10)
    np.testing.assert_allclose(est.s, [0.18, 0.18], rtol=0, atol=0)  # lengths held
    np.testing.assert_array_equal(est.s_sigma, [0.0, 0.0])


def test_a_tracker_frame_other_than_the_world():
    arm = hanging_tendon_arm()
    mu = arm.motor_joints(np.array([0.02, 0.01, -0.01, 0.03]))
    world_from_tracker = base_mount()
    frames = np.linalg.inv(world_from_tracker) @ tip_frames(arm, mu)
    est = arm.estimate_shape(frames, world_from_tracker=world_from_tracker)
    np.testing.assert_allclose(est.q, mu, atol=1e-10)


# Frames that are not the identity, composed here by hand: a tracked body at xi with frame offset F is
# seen at tracker_from_world @ pose(xi) @ F, a marker at m at tracker_from_world @ pose(xi) @ [m, 1]. An
# offset composed on the wrong side, its inverse used for it, or the tracker frame dropped would move q
# by millimetres of joint, far beyond the 1e-9 asked here.
BODIES = [rigid([0.4, -0.8, 0.2 + 0.3 * k], [0.012, -0.02 + 0.004 * k, 0.031]) for k in range(6)]
TRACKER_IN_WORLD = rigid([0.3, -0.9, 0.5], [2.0, 1.0, -0.3])


@pytest.mark.parametrize("kind", ["extensors", "extensible_bending", "inextensible_bending", "tendon_pairs"])
def test_bodies_off_the_backbone_read_back_through_their_frame_offsets(kind):
    arm = kind_arms("exact")[kind]
    xi = np.concatenate([[0.6], np.arange(1.0, arm.num_sections + 1)])
    bodies = np.array(BODIES[:len(xi)])
    for q in random_joints(arm, 5, seed=14):
        frames = np.array([arm.pose(q, x, mk.JointFrame.before_offset) @ F for x, F in zip(xi, bodies)])
        est = arm.estimate_shape(frames, frame_xi=xi, frame_offsets=bodies)
        assert est.ok, est
        np.testing.assert_allclose(est.q, q, atol=1e-9)


def test_rings_and_a_body_in_a_tilted_tracker_frame():
    arm = hanging_tendon_arm()
    tracker_from_world = np.linalg.inv(TRACKER_IN_WORLD)
    angles = 0.3 + 2 * math.pi * np.arange(3) / 3
    ring = np.stack([0.015 * np.cos(angles), 0.015 * np.sin(angles), np.full(3, 0.004)], axis=1)
    for step in (5, 30, 55, 79):  # bends up to 270 degrees (random motor pulls may curl a section past 360)
        q = arm.motor_joints(0.008 * path(step, 80, 2).reshape(-1))
        body = tracker_from_world @ arm.pose(q, 1.0, mk.JointFrame.before_offset) @ BODIES[0]
        tip = tracker_from_world @ arm.pose(q, 2.0, mk.JointFrame.before_offset)
        points = ring @ tip[:3, :3].T + tip[:3, 3]
        seen = dict(frames=[body], frame_xi=[1.0], frame_offsets=[BODIES[0]], points=points,
                    point_xi=[2.0] * 3, point_offsets=ring)
        est = arm.estimate_shape(**seen, world_from_tracker=TRACKER_IN_WORLD)
        assert est.ok, est
        np.testing.assert_allclose(est.q, q, atol=1e-9)
        wrong = arm.estimate_shape(**seen, check="none")  # the tracker taken for the world
        assert np.abs(wrong.q - q).max() > 1e-3


def path(step, steps, sections):
    """A bend growing from 0.05 rad to 270 degrees, each section in its own plane."""
    t = step / (steps - 1)
    bend = 0.05 + t * (1.5 * math.pi - 0.05)
    phi = 0.7 + 2.1 * np.arange(sections) + 0.3 * t
    return bend * np.stack([np.cos(phi), np.sin(phi)], axis=1)


@pytest.mark.parametrize("markers", ["frames", "rings"])
def test_a_time_series_through_270_degrees_at_the_noise(markers):
    arm = hanging_tendon_arm()
    rng = np.random.default_rng(2026)
    z_b, z_q = [], []
    est = None
    for step in range(80):
        b = path(step, 80, 2)
        mu = arm.motor_joints(0.008 * b.reshape(-1))  # d = r b
        if markers == "frames":
            est = arm.estimate_shape(tip_frames(arm, mu, rng), previous=est)
        else:
            points, xi, offsets = ring_markers(arm, mu, rng)
            est = arm.estimate_shape(points=points, point_xi=xi, point_offsets=offsets, previous=est)
        assert est.ok, est
        z_b.append((est.b - b) / est.b_sigma)
        z_q.append((est.q - mu) / est.joint_sigma)
    for z in (np.array(z_b), np.array(z_q)):
        assert 0.8 < np.sqrt(np.mean(z**2)) < 1.2  # the reported sigma is the spread
        assert np.mean(np.abs(z) > 3) <= 0.02
        assert np.max(np.abs(z)) < 5  # no wrong branch


def twisted(arm, q):
    frames = tip_frames(arm, q)
    frames[-1, :3, :3] = frames[-1, :3, :3] @ rotation(np.array([0, 0, 0.1]))
    return frames


def test_a_fit_the_model_cannot_explain_raises_warns_or_is_returned():
    arm = kind_arms("exact")["extensors"]
    q = random_joints(arm, 1, seed=1)[0]
    with pytest.raises(mk.ShapeFitError, match="poor_fit") as caught:
        arm.estimate_shape(twisted(arm, q))
    assert isinstance(caught.value, ValueError)
    assert caught.value.estimate.status == mk.SensingStatus.poor_fit
    assert caught.value.estimate.residual_rms > 3
    with pytest.warns(RuntimeWarning, match="poor_fit"):
        est = arm.estimate_shape(twisted(arm, q), check="warn")
    assert est.status == mk.SensingStatus.poor_fit
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert arm.estimate_shape(twisted(arm, q), check="none").status == mk.SensingStatus.poor_fit


def test_markers_that_cannot_see_every_joint_say_so():
    arm = kind_arms("exact")["extensors"]
    q = random_joints(arm, 1, seed=2)[0]
    tip = arm.pose(q, 3.0, mk.JointFrame.before_offset)[:3, 3]
    with pytest.raises(mk.ShapeFitError, match="unobservable"):
        arm.estimate_shape(points=[tip], point_xi=[3.0], previous=q)
    est = arm.estimate_shape(points=[tip], point_xi=[3.0], previous=q, check="none")
    assert est.rank == 3 and np.isinf(est.joint_sigma).any()


def test_bad_input_raises_naming_the_argument():
    arm = kind_arms("exact")["extensors"]
    frames = tip_frames(arm, np.zeros(9))
    with pytest.raises(ValueError, match="frame_xi"):
        arm.estimate_shape(frames[:2])
    with pytest.raises(ValueError, match="frame_xi"):
        arm.estimate_shape(frames, frame_xi=[1, 2, 3.5])
    scaled = frames.copy()
    scaled[1, :3, :3] *= 1.01
    with pytest.raises(ValueError, match=r"frames\[1\]: not a finite rigid"):
        arm.estimate_shape(scaled)
    with pytest.raises(ValueError, match="point_xi"):
        arm.estimate_shape(points=np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"points\[0\]"):
        arm.estimate_shape(points=[[np.nan, 0, 0]], point_xi=[1.0])
    with pytest.raises(ValueError, match="no observations"):
        arm.estimate_shape()
    with pytest.raises(ValueError, match="previous"):
        arm.estimate_shape(frames, previous=np.zeros(4))
    with pytest.raises(ValueError, match="position_sigma"):
        arm.estimate_shape(frames, position_sigma=0.0)
    with pytest.raises(ValueError, match="check"):
        arm.estimate_shape(frames, check="loud")
    assert arm.estimate_shape(frames).ok  # nothing broken


def test_section_configuration_reads_bends_beyond_180_degrees():
    """The case a user met: b = (-3.54, 0) read back as (2.74, 0) before."""
    arm = mk.Arm([mk.ExtensibleBendingParameters(max_bend=5.0, min_length=0.1, max_length=0.3)], model="exact")
    fit = mk.section_configuration(arm.tip_pose([-3.54, 0.0, 0.18]))
    np.testing.assert_allclose(fit.b, [-3.54, 0.0], atol=1e-12)
    assert abs(fit.s - 0.18) < 1e-12
