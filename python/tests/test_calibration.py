"""Calibration from Python (docs/calibration.md): the issue's rig, a routed two-section tendon arm hung
from the ceiling, whose real lengths, radii, base mount, joint offset and motor zeros differ from the
drawing's, fitted from 200 recorded (command, tip frames) samples at 0.2 mm and 0.2 degrees of noise.
The judges are written here: the true arm built by hand, each parameter's error in the standard errors
the fit reports, the calibrated arm's tip error on fresh commands. Also: what the data cannot see is
named, outliers are set aside, a fit that does not fit raises with the result, bad input raises."""

import math
import warnings

import numpy as np
import pytest

import modalkin as mk
from modalkin.transforms import rigid, rotation
from conftest import random_joints

SIGMA_P, SIGMA_R = 2e-4, math.radians(0.2)


CEILING = rigid([math.pi, 0, 0], [0.1, -0.2, 1.5])
BASE_ERROR = (math.radians(2) * np.array([1, -1, 0.5]) / np.linalg.norm([1, -1, 0.5]), [0.003, -0.002, 0.001])
ZEROS = np.array([0.0015, -0.001, 0.0008, 0.0012])  # m of motor pull


def tendon_arm(truth, model="exact"):
    """Nominal: the drawing. Truth: lengths +3 % and -2 %, radii -4 % and +3 %, the base 3 mm and
    2 degrees off, the joint offset 2 mm and 1.5 degrees about z off."""
    f = 1.0 if truth else 0.0
    sections = [
        mk.TendonPairsParameters(length=0.18 * (1 + 0.03 * f), radius=0.010 * (1 - 0.04 * f), max_pull=0.012),
        mk.TendonPairsParameters(length=0.16 * (1 - 0.02 * f), radius=0.008 * (1 + 0.03 * f), max_pull=0.008),
    ]
    offset = rigid([0, 0, math.pi / 6 + f * math.radians(1.5)], [0, 0, 0.01 + 0.002 * f])
    base = CEILING @ rigid(*BASE_ERROR) if truth else CEILING
    return mk.Arm(sections, [offset, np.eye(4)], base, model=model, routed=True)


def truth_table():
    t = {"base." + a: v for a, v in zip(["x", "y", "z"], BASE_ERROR[1])}
    t.update({"base.r" + a: v for a, v in zip(["x", "y", "z"], BASE_ERROR[0])})
    truth = tendon_arm(True)
    for k, s in enumerate(truth.sections):
        t[f"section{k + 1}.length"] = s.length
        t[f"section{k + 1}.radius"] = s.radius
    t["offset1.z"], t["offset1.rz"] = 0.002, math.radians(1.5)
    t.update({f"zero.q{j + 1}": z for j, z in enumerate(ZEROS)})
    return t


def record(truth, count, seed, outlier_every=0):
    """Commands feasible for the true arm and the tracker's noisy tip frames at each."""
    rng = np.random.default_rng(seed)
    Q = random_joints(truth, count, seed=seed)
    frames = np.empty((count, 2, 4, 4))
    for i, q in enumerate(Q):
        for k in range(2):
            T = truth.pose(q, float(k + 1), mk.JointFrame.before_offset)
            T[:3, 3] += rng.normal(scale=SIGMA_P, size=3)
            T[:3, :3] = T[:3, :3] @ rotation(rng.normal(scale=SIGMA_R, size=3))
            if outlier_every and i % outlier_every == 0 and k == 1:  # a reflection: 5-30 mm, 3-20 degrees
                direction = rng.normal(size=3)
                direction /= np.linalg.norm(direction)
                T[:3, 3] += rng.uniform(0.005, 0.03) * direction
                T[:3, :3] = T[:3, :3] @ rotation(math.radians(rng.uniform(3, 20)) * direction)
            frames[i, k] = T
    return Q - ZEROS, frames


def tip_error(model, zeros, truth):
    """RMS tip position error on 100 fresh commands, noise-free, m."""
    Q = random_joints(truth, 100, seed=99)
    return float(np.sqrt(np.mean(np.sum((model.pose(Q - ZEROS + zeros)[:, :3, 3] - truth.pose(Q)[:, :3, 3]) ** 2, axis=1))))


def test_recovers_the_hanging_tendon_arm_within_three_standard_errors():
    nominal, truth = tendon_arm(False), tendon_arm(True)
    commands, frames = record(truth, 200, seed=1)
    cal = nominal.calibrate(commands, frames)
    assert cal.ok and cal.status == mk.CalibrationStatus.ok
    assert len(cal.names) == 16 and cal.rank == 16 and cal.unidentifiable == []
    table = truth_table()
    errors = np.abs(cal.estimate - np.array([table[n] for n in cal.names])) / cal.standard_error
    assert all(cal.identifiable) and errors.max() < 3, dict(zip(cal.names, errors))
    assert abs(cal.residual_rms - 1) < 0.05
    assert abs(cal.position_rms / (math.sqrt(3) * SIGMA_P) - 1) < 0.1
    before, after = tip_error(nominal, np.zeros(4), truth), tip_error(cal.arm, cal.zeros, truth)
    assert before > 5e-3 and after < 0.5 * SIGMA_P, (before, after)
    np.testing.assert_allclose(cal.joints(commands[:3]), commands[:3] + cal.zeros)
    assert cal.covariance.shape == (16, 16) and "status=ok" in repr(cal)


def test_rings_and_a_body_seen_in_a_tilted_tracker_frame_give_the_true_arm():
    """Noise-free, the tracker in its own frame: a body on section 1 with a tilted frame offset and a ring
    of three markers on the tip, composed here by hand. The true arm comes back to rounding."""
    nominal, truth = tendon_arm(False), tendon_arm(True)
    world_from_tracker = rigid([0.2, -0.7, 0.3], [1.2, -0.4, 0.3])
    tracker_from_world = np.linalg.inv(world_from_tracker)
    body = rigid([0.5, -0.9, 0.35], [0.011, -0.017, 0.024])
    angles = 0.2 + 2 * math.pi * np.arange(3) / 3
    ring = np.stack([0.014 * np.cos(angles), 0.014 * np.sin(angles), np.full(3, 0.003)], axis=1)
    Q = random_joints(truth, 40, seed=12)
    frames = np.array([[tracker_from_world @ truth.pose(q, 1.0, mk.JointFrame.before_offset) @ body] for q in Q])
    tips = np.array([tracker_from_world @ truth.pose(q, 2.0, mk.JointFrame.before_offset) for q in Q])
    points = np.einsum("sij,pj->spi", tips[:, :3, :3], ring) + tips[:, None, :3, 3]
    seen = dict(frame_xi=[1.0], frame_offsets=[body], points=points, point_xi=[2.0] * 3, point_offsets=ring)
    cal = nominal.calibrate(Q - ZEROS, frames, **seen, world_from_tracker=world_from_tracker)
    assert cal.ok and cal.rank == 16 and cal.outliers == []  # noise-free: nothing set aside as an outlier
    table = truth_table()
    np.testing.assert_allclose(cal.estimate, [table[n] for n in cal.names], rtol=0, atol=1e-8)
    assert tip_error(cal.arm, cal.zeros, truth) < 1e-9
    # Read as if the tracker were the world, the base mount takes the tracker frame up: it fits the
    # same data with the base the tracker sees, inv(world_from_tracker) @ the true base.
    blind = nominal.calibrate(Q - ZEROS, frames, **seen, check="none")
    np.testing.assert_allclose(blind.arm.base, tracker_from_world @ truth.base, rtol=0, atol=1e-8)


def test_keeps_the_arms_model_and_writes_the_calibrated_arm_to_a_file(tmp_path):
    nominal, truth = tendon_arm(False, model="msf11"), tendon_arm(True)
    commands, frames = record(truth, 60, seed=2)
    cal = nominal.calibrate(commands, frames)
    assert cal.ok and cal.arm.model == "msf11" and cal.arm.routed
    path = tmp_path / "calibrated.json"
    cal.arm.save(path)
    q = cal.joints(commands[:5])
    np.testing.assert_array_equal(mk.Arm.load(path).pose(q), cal.arm.pose(q))


def test_names_what_the_data_cannot_see():
    # An extensor section's rest length and the mean of its three zeros move its length alike.
    nominal = mk.prototype_arm(model="exact")
    Q = random_joints(nominal, 80, seed=3)
    frames = np.stack([[nominal.pose(q, float(k), mk.JointFrame.before_offset) for k in (1, 2, 3)] for q in Q])
    cal = nominal.calibrate(Q, frames, check="none")
    assert cal.unidentifiable == [f"section{k}.rest_length - zero.q{3 * k - 2} - zero.q{3 * k - 1} - zero.q{3 * k}"
                                  for k in (1, 2, 3)]
    names = cal.names
    assert not cal.identifiable[names.index("section2.rest_length")]
    assert math.isinf(cal.standard_error[names.index("zero.q4")])
    assert cal.identifiable[names.index("section2.radius")]
    held = nominal.calibrate(Q, frames, fixed=["section1.rest_length", "section2.rest_length", "section3.rest_length"])
    assert held.unidentifiable == [] and held.rank == len(held.names)


def test_ten_percent_outliers_are_set_aside():
    nominal, truth = tendon_arm(False), tendon_arm(True)
    commands, frames = record(truth, 200, seed=4, outlier_every=5)
    cal = nominal.calibrate(commands, frames)
    assert cal.ok
    assert sorted((s, o) for s, o, _ in cal.outliers) == [(s, 1) for s in range(0, 200, 5)]
    table = truth_table()
    errors = np.abs(cal.estimate - np.array([table[n] for n in cal.names])) / cal.standard_error
    assert errors.max() < 3
    assert tip_error(cal.arm, cal.zeros, truth) < 0.5 * SIGMA_P
    plain = nominal.calibrate(commands, frames, huber=0, reject_outliers=False, check="none")
    assert plain.status == mk.CalibrationStatus.poor_fit


def test_frames_not_seen_are_nan():
    nominal, truth = tendon_arm(False), tendon_arm(True)
    commands, frames = record(truth, 100, seed=5)
    frames[::3, 1] = np.nan  # the second tip occluded in a third of the samples
    cal = nominal.calibrate(commands, frames)
    assert cal.ok and tip_error(cal.arm, cal.zeros, truth) < SIGMA_P


def test_a_fit_that_does_not_fit_raises_with_the_result():
    nominal, truth = tendon_arm(False), tendon_arm(True)
    commands, frames = record(truth, 50, seed=6)
    with pytest.raises(mk.CalibrationError, match="poor_fit") as caught:
        nominal.calibrate(commands, frames, fit=["actuator_zeros"])  # the base and lengths left as drawn
    assert isinstance(caught.value, ValueError)
    assert caught.value.calibration.status == mk.CalibrationStatus.poor_fit
    assert caught.value.calibration.residual_rms > 1.5
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        nominal.calibrate(commands, frames, fit=["actuator_zeros"], check="warn")
    assert any("poor_fit" in str(w.message) for w in seen)
    assert not nominal.calibrate(commands, frames, fit=["actuator_zeros"], check="none").ok


def test_bad_input_raises_naming_it():
    nominal = tendon_arm(False)
    commands, frames = record(tendon_arm(True), 5, seed=7)
    with pytest.raises(ValueError, match="commands"):
        nominal.calibrate(commands[:, :3], frames)
    with pytest.raises(ValueError, match="frames"):
        nominal.calibrate(commands, frames[:4])
    with pytest.raises(ValueError, match="frame_xi"):
        nominal.calibrate(commands, frames, frame_xi=[1.0, 2.5])
    with pytest.raises(ValueError, match="'elasticity' is no parameter group"):
        nominal.calibrate(commands, frames, fit=["elasticity"])
    with pytest.raises(ValueError, match="'section1.rest_length'"):
        nominal.calibrate(commands, frames, fixed=["section1.rest_length"])
    with pytest.raises(TypeError, match="fixed"):
        nominal.calibrate(commands, frames, fixed="base.x")
    with pytest.raises(ValueError, match="position_sigma"):
        nominal.calibrate(commands, frames, position_sigma=0)
    with pytest.raises(ValueError, match="no observations"):
        nominal.calibrate(commands)
    bent = frames.copy()
    bent[2, 0, :3, :3] *= 1.1
    with pytest.raises(ValueError, match=r"frames\[2, 0\]"):
        nominal.calibrate(commands, bent)
