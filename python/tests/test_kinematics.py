"""Poses, Jacobians and backbones against the independent numpy constant-curvature arm."""

import warnings

import numpy as np
import pytest

import modalkin as mk

from conftest import kind_arms, kind_designs, prototype_design, random_joints
import constant_curvature as cc

CONFIGURATION = {
    "extensors": cc.extensor_configuration,
    "extensible_bending": cc.extensible_configuration,
    "inextensible_bending": cc.inextensible_configuration,
    "tendon_pairs": cc.tendon_configuration,
}


def xis(arm):
    N = arm.num_sections
    return [0.0, 0.3, 1.0, 1.0 + 1e-9, N - 0.5, float(N)]


@pytest.mark.parametrize("model", ["exact", "msf38"])
@pytest.mark.parametrize("kind", sorted(CONFIGURATION))
def test_pose_is_the_constant_curvature_arm(kind, model):
    arm, design = kind_arms(model)[kind], kind_designs()[kind]
    assert arm.kind == kind and arm.model == model
    for q in random_joints(arm, 20, seed=1):
        for xi in xis(arm):
            expected = cc.pose_of(design, q, xi, CONFIGURATION[kind])
            np.testing.assert_allclose(arm.pose(q, xi), expected, rtol=0, atol=1e-12)


# A regression pin, not a reference: the largest msf11 tip error of the 50 seeded configurations below,
# as this code computed it (numpy's PCG64 draws the same numbers on every machine). It catches a change
# in the truncation; the reference is the paper's bound of 1e-4 m, asserted beside it.
WORST_MSF11_TIP_PIN = 3.414e-5


def test_prototype_is_the_constant_curvature_arm_to_its_truncation(prototype):
    # msf11 is the paper's truncation: within 1e-4 m of the exact shape over the prototype's range
    # (the paper's Figure 12 bound; the largest seen here is pinned), and exact at the straight pose.
    exact = mk.prototype_arm(model="exact")
    worst = 0.0
    for q in random_joints(prototype, 50, seed=2):
        np.testing.assert_allclose(exact.pose(q), cc.pose_of(prototype_design(), q, 3.0, cc.extensor_configuration),
                                   atol=1e-12)
        worst = max(worst, np.abs(prototype.pose(q)[:3, 3] - exact.pose(q)[:3, 3]).max())
    assert worst < 1e-4, worst  # the paper's Figure 12 bound
    assert WORST_MSF11_TIP_PIN * 0.99 < worst < WORST_MSF11_TIP_PIN * 1.01, worst  # the regression pin
    np.testing.assert_allclose(prototype.pose(np.zeros(9))[:3, 3], [0, 0, 0.45], rtol=0, atol=1e-15)


def test_frames_at_a_joint():
    offsets = kind_arms("exact")["extensors"].joint_offsets
    arm = mk.Arm([mk.SectionParameters(0.15, 0.0125, 0.0, 0.06)] * 3, offsets, model="exact")
    q = np.full(9, 0.01)
    before = arm.pose(q, 1.0, mk.JointFrame.before_offset)
    after = arm.pose(q, 1.0, mk.JointFrame.after_offset)
    np.testing.assert_allclose(after, before @ offsets[0], atol=1e-15)


def numeric_jacobian(arm, q, xi, h=1e-7):
    """Central differences of the numpy arm: linear velocity dp/dq, angular vee(dR/dq R^T)."""
    J = np.zeros((6, arm.num_joints))
    design = kind_designs()[arm.kind]
    pose = lambda x: cc.pose_of(design, x, xi, CONFIGURATION[arm.kind])
    R = pose(q)[:3, :3]
    for j in range(arm.num_joints):
        dq = np.zeros(arm.num_joints)
        dq[j] = h
        dT = (pose(q + dq) - pose(q - dq)) / (2 * h)
        W = dT[:3, :3] @ R.T
        J[:3, j] = dT[:3, 3]
        J[3:, j] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


@pytest.mark.parametrize("kind", sorted(CONFIGURATION))
def test_jacobian_is_the_derivative_of_the_constant_curvature_arm(kind):
    arm = kind_arms("exact")[kind]
    for q in random_joints(arm, 5, seed=3):
        for xi in [0.4, 1.5, float(arm.num_sections)]:
            J = arm.jacobian(q, xi)
            assert J.shape == (6, arm.num_joints)
            scale = max(1.0, np.abs(J).max())
            np.testing.assert_allclose(J, numeric_jacobian(arm, q, xi), rtol=0, atol=1e-6 * scale)
            # Columns of sections beyond xi are exactly zero.
            beyond = arm.dof * int(np.ceil(xi))
            assert not J[:, beyond:].any()


def test_jacobian_with_pose(prototype):
    q = np.full(9, 0.03)
    J, T = prototype.jacobian(q, 2.5, with_pose=True)
    np.testing.assert_array_equal(J, prototype.jacobian(q, 2.5))
    np.testing.assert_array_equal(T, prototype.pose(q, 2.5))


def test_backbone_is_poses_along_the_arm(prototype):
    q = random_joints(prototype, 1, seed=4)[0]
    frames = prototype.backbone(q, 13)
    assert frames.shape == (13, 4, 4)
    for i, xi in enumerate(np.linspace(0.0, 3.0, 13)):
        np.testing.assert_allclose(frames[i], prototype.pose(q, xi), atol=1e-15)


def test_segmented_sections_approach_the_continuum():
    # Eq. A.12-A.13: many rigid links approach the continuum section's tip (the C++ test's claim).
    q = np.array([0.0, 0.03, 0.05])
    continuum = mk.Arm([mk.SectionParameters(0.15, 0.0125, 0.0, 0.06)], model="exact")
    few = mk.Arm([mk.SegmentedSectionParameters(0.15, 0.0125, 0.0, 0.06, 4)], model="exact")
    many = mk.Arm([mk.SegmentedSectionParameters(0.15, 0.0125, 0.0, 0.06, 400)], model="exact")
    tip = continuum.pose(q)[:3, 3]
    assert np.linalg.norm(many.pose(q)[:3, 3] - tip) < np.linalg.norm(few.pose(q)[:3, 3] - tip) / 50


def test_routed_tendons_are_the_sections_pulls_through_the_motor_map():
    sections = [mk.TendonPairsParameters(0.2, 0.01, 0.012)] * 2
    plain = mk.Arm(sections, model="exact")
    routed = mk.Arm(sections, model="exact", routed=True)
    # Section 2's tendons cross section 1 (no offset twist): motor pulls add the section-1 pulls scaled
    # by the radii (equal here), so mu = (d1, d2, d1 + d3, d2 + d4).
    d = np.array([0.002, -0.001, 0.003, 0.0015])
    mu = np.array([d[0], d[1], d[0] + d[2], d[1] + d[3]])
    np.testing.assert_allclose(routed.pose(mu), plain.pose(d), atol=1e-15)
    assert routed.routed and not plain.routed and "routed" in repr(routed)


def test_every_model_by_name(prototype):
    q = np.tile([0.0, 0.06, 0.03], 3)  # bent: msf4 is metres off, msf15 micrometres
    exact = mk.prototype_arm(model="exact").pose(q)
    names = mk.model_names()
    assert names[:3] == ["msf11", "exact", "cp"] and "msf1" in names and "msf15" in names and "msf38" in names
    errors = {}
    for name in names:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            arm = mk.prototype_arm(model=name)
        # Orders below 10 miss 1 % over the prototype's limits (its 183 degrees of bend), and say so.
        warned = any("beyond its accuracy" in str(w.message) for w in caught)
        assert warned == (name.startswith("msf") and name != "msf38" and int(name[3:]) < 10), name
        assert arm.model == name
        errors[name] = np.abs(arm.pose(q) - exact).max()
    # The truncation error falls with the order from 4 on; msf38 and cp are the exact shape to rounding.
    assert errors["msf4"] > errors["msf8"] > errors["msf12"] > errors["msf15"] > 1e-7
    assert errors["msf38"] < 1e-14 and errors["cp"] < 1e-14


def test_limits_and_repr(prototype):
    assert repr(prototype) == (
        "modalkin.Arm(kind='extensors', model='msf11' (worst element error 0.114 % over the limits), sections=3, "
        "joints=9)"
    )
    np.testing.assert_array_equal(prototype.lower_limits, np.zeros(9))
    np.testing.assert_array_equal(prototype.upper_limits, np.full(9, 0.06))
    assert prototype.within_limits(np.full(9, 0.03)) and not prototype.within_limits(np.full(9, 0.07))
    np.testing.assert_array_equal(prototype.within_limits(np.array([np.full(9, 0.03), np.full(9, -1.0)])), [True, False])
    np.testing.assert_array_equal(prototype.project_to_limits(np.full(9, 0.07)), np.full(9, 0.06))
    assert prototype.joint_names[4] == "section 2 actuator 2"
    assert prototype.sections[0] == mk.SectionParameters(0.15, 0.0125, 0.0, 0.06)
    assert repr(prototype.sections[0]) == "SectionParameters(rest_length=0.15, radius=0.0125, l_min=0.0, l_max=0.06)"
    np.testing.assert_allclose(prototype.joint_offsets[1], cc.rz(np.pi / 3), atol=1e-16)
    np.testing.assert_array_equal(prototype.base, np.eye(4))
    disk = kind_arms("exact")["inextensible_bending"]
    assert not disk.box_limits and disk.dof == 2
    # The disk: |b| <= max_bend, the box around it is not feasible at its corners.
    assert not disk.within_limits(np.full(4, 0.9 * np.pi))


def test_out_arrays_are_written_in_place(prototype):
    q = np.full(9, 0.02)
    T = np.empty((4, 4))
    assert prototype.pose(q, 1.5, out=T) is T
    np.testing.assert_array_equal(T, prototype.pose(q, 1.5))
    J = np.empty((6, 9))
    assert prototype.jacobian(q, out=J) is J
    np.testing.assert_array_equal(J, prototype.jacobian(q))
    Q = random_joints(prototype, 10, seed=30)
    P = np.empty((10, 4, 4))
    assert prototype.pose(Q, out=P) is P
    np.testing.assert_array_equal(P, prototype.pose(Q))


def test_arms_and_parameters_pickle():
    import pickle

    for kind, arm in kind_arms("exact").items():
        copy = pickle.loads(pickle.dumps(arm))
        assert repr(copy) == repr(arm) and copy.sections == arm.sections
        q = random_joints(arm, 1, seed=31)[0]
        np.testing.assert_array_equal(copy.pose(q), arm.pose(q))
    routed = mk.Arm([mk.TendonPairsParameters(0.2, 0.01, 0.012)] * 2, model="msf38", routed=True)
    assert pickle.loads(pickle.dumps(routed)).routed
    s = mk.SegmentedSectionParameters(0.15, 0.01, 0.0, 0.06, 4)
    assert pickle.loads(pickle.dumps(s)) == s
