"""Nothing silently wrong: the exact model by default, a warning for a truncated model used beyond its
accuracy (judged here by a sweep of the arm against the exact one), unit mistakes rejected, statuses
that say what happened, and zxz_from_rotation of a non-rotation raising."""

import itertools
import warnings

import numpy as np
import pytest

import modalkin as mk

TENDON = mk.TendonPairsParameters(0.12, 0.008, 0.012)


def routed_tendon_arm(model):
    return mk.Arm([TENDON, TENDON], model=model, routed=True)


def test_a_users_arm_gets_the_exact_model_and_the_paper_arm_keeps_its_own():
    assert mk.Arm([TENDON, TENDON]).model == "exact"
    assert mk.prototype_arm().model == "msf11"


def test_a_truncated_model_beyond_its_accuracy_warns_and_says_so_in_its_repr():
    with pytest.warns(UserWarning, match=r"model 'msf11' is used beyond its accuracy: section 2 bends up to 24\d"):
        arm = routed_tendon_arm("msf11")
    assert "beyond its accuracy" in repr(arm)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # none of these warns
        assert "beyond" not in repr(mk.prototype_arm())  # the paper's order on the paper's arm
        routed_tendon_arm("exact")
        routed_tendon_arm(f"msf{mk.select_order(routed_tendon_arm('exact'), 1.0)}")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UserWarning):
            routed_tendon_arm("msf11")


def tip_errors_by_sweep(sections, model, points, routed=False):
    """max |p_model - p_exact| of the tip over a grid of the arm's own joint box, by the arms' poses."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truncated = mk.Arm(sections, model=model, routed=routed)
    exact = mk.Arm(sections, model="exact", routed=routed)
    lo, hi = exact.lower_limits, exact.upper_limits
    axes = [np.linspace(a, b, points) for a, b in zip(lo, hi)]
    Q = np.array([q for q in itertools.product(*axes) if exact.within_limits(np.array(q))])
    return np.max(np.linalg.norm(truncated.pose(Q)[:, :3, 3] - exact.pose(Q)[:, :3, 3], axis=1))


@pytest.mark.parametrize(
    "section",
    [
        TENDON,
        mk.InextensibleBendingParameters(length=0.12, max_bend=2.5),
        mk.SectionParameters(rest_length=0.15, radius=0.0125, l_min=0.0, l_max=0.06),
    ],
    ids=["tendon_pairs", "inextensible_bending", "extensors"],
)
def test_model_accuracy_of_one_section_agrees_with_a_sweep_of_the_arm(section):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        arm = mk.Arm([section], model="msf5")
    (report,) = arm.model_accuracy(grid=15)
    swept = tip_errors_by_sweep([section], "msf5", 29)  # every point of the 15-point grid, and more
    assert report.tip_position_error <= swept * (1 + 1e-9)
    assert report.tip_position_error >= 0.9 * swept
    assert report.element_error_percent > 0


def test_model_accuracy_and_select_order_of_a_routed_arm_over_its_motor_box():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        report = routed_tendon_arm("msf11").model_accuracy()
    assert len(report) == 2 and report[1].max_bend_degrees > 200  # routing bends the distal section more
    assert report[1].element_error_percent > 1.0 > report[0].element_error_percent
    order = mk.select_order(routed_tendon_arm("exact"), 1.0)
    assert routed_tendon_arm(f"msf{order}").model_accuracy()[1].element_error_percent <= 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert routed_tendon_arm(f"msf{order - 1}").model_accuracy()[1].element_error_percent > 1.0
    # The whole arm's tip, swept over the motor box: the truncated model is millimetres off.
    assert tip_errors_by_sweep([TENDON, TENDON], "msf11", 9, routed=True) > 1e-4
    with pytest.raises(ValueError, match="grid"):
        routed_tendon_arm("exact").model_accuracy(grid=1)


def test_unit_mistakes_and_impossible_sections_are_rejected_naming_the_mistake():
    with pytest.raises(ValueError, match="max_pull must be shorter than the section"):
        mk.Arm([mk.TendonPairsParameters(0.1, 0.01, 0.5)])
    with pytest.raises(ValueError, match="millimetres where metres belong"):
        mk.Arm([mk.TendonPairsParameters(length=180, radius=8, max_pull=15)])
    with pytest.raises(ValueError, match="degrees"):
        mk.Arm([mk.InextensibleBendingParameters(length=0.12, max_bend=120)])
    with pytest.raises(ValueError, match="none would be left"):  # the message says why
        mk.Arm([mk.TendonPairsParameters(0.1, 0.01, 0.1)])


def test_statuses_say_what_happened():
    arm = mk.Arm([TENDON, TENDON])
    far = mk.solve_pose(arm, [0.0, 0.0, 1.0], np.eye(3))
    assert far.status == mk.SolveStatus.unreachable and "farther" in far.detail
    p = mk.solve_position(arm, [0.0, 0.0, 1.0])
    assert p.status == mk.SolveStatus.unreachable and "farther" in p.detail
    rng = np.random.default_rng(4)
    lo, hi = arm.lower_limits, arm.upper_limits
    targets = arm.pose(lo + rng.random((50, 4)) * (hi - lo))
    starved = mk.solve_pose(arm, targets, restarts=0, lm_iterations=1, max_evaluations=2, max_time=1.0)
    missed = [starved[i] for i in range(len(starved)) if not starved[i].ok]
    assert missed, "the budget was meant to be too small"
    for r in missed:
        assert r.status == mk.SolveStatus.search_exhausted and r.detail
    assert all(d == "" for d, ok in zip(starved.detail, starved.ok) if ok)
    timed = mk.solve_position(arm, [0.02, 0.02, 0.2], max_time=1e-9)
    assert timed.status in (mk.SolveStatus.time_limit, mk.SolveStatus.converged)
    assert timed.seconds >= 0 and (timed.ok or timed.detail)
    with pytest.raises(ValueError, match="max_time"):
        mk.solve_position(arm, [0.02, 0.02, 0.2], max_time=0)


def test_zxz_from_rotation_of_a_matrix_that_is_not_a_rotation_raises():
    R = mk.rotation_from_zxz([0.3, 0.5, -0.2])
    assert np.allclose(mk.zxz_from_rotation(R), [0.3, 0.5, -0.2])
    for bad in (2 * R, -R, np.full((3, 3), np.nan), np.diag([1.0, 1.0, -1.0])):
        with pytest.raises(ValueError, match="not a rotation"):
            mk.zxz_from_rotation(bad)
