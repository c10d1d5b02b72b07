// A user's own arm (issue "first hour with your own arm"): the reporter's two-section arm, whose second
// section sits on a 1 cm plate turned 30 degrees. Messages name the argument and its value; integer xi
// has two frames at a translating joint; a base mount; the pose solver's statuses on a truncated model
// beyond its accurate range; the model accuracy report.
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "modalkin/ik/pose.hpp"
#include "test_support.hpp"
#include "untimed.hpp"

namespace mk = modalkin;

namespace {

template <class Model>
using Arm2 = mk::Arm<double, 2, Model>;
using Transform = Eigen::Isometry3d;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

mk::SectionParametersd section_one() {
  return mk::SectionParametersd{}.with_rest_length(0.20).with_radius(0.015).with_limits(0.0, 0.08);
}
mk::SectionParametersd section_two() {
  return mk::SectionParametersd{}.with_rest_length(0.12).with_radius(0.010).with_limits(0.0, 0.05);
}
Transform plate() {
  Transform T = Transform::Identity();
  T.translate(Eigen::Vector3d(0, 0, 0.01)).rotate(Eigen::AngleAxisd(EIGEN_PI / 6, Eigen::Vector3d::UnitZ()));
  return T;
}
template <class Model>
Arm2<Model> custom_arm(const Transform& base = Transform::Identity()) {
  return Arm2<Model>({section_one(), section_two()}, {plate(), Transform::Identity()}, base);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}
void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(CustomArm, NamedConstructionEqualsAggregateAndUnsetFieldsAreRejected) {
  const mk::SectionParametersd named = section_one(), aggregate{0.20, 0.015, 0.0, 0.08};
  EXPECT_EQ(named.rest_length, aggregate.rest_length);
  EXPECT_EQ(named.radius, aggregate.radius);
  EXPECT_EQ(named.l_min, aggregate.l_min);
  EXPECT_EQ(named.l_max, aggregate.l_max);
  const auto unset = mk::SectionParametersd{}.with_rest_length(0.2).with_limits(0, 0.08);  // radius forgotten
  const std::string m = message_of([&] { Arm2<mk::Exact>({section_one(), unset}, {plate(), Transform::Identity()}); });
  expect_contains(m, "section 2");
  expect_contains(m, "radius");
  expect_contains(m, "not set");
}

TEST(CustomArm, ParameterMessagesNameSectionFieldAndValues) {
  auto swapped = section_two();
  swapped.l_min = 0.1;
  swapped.l_max = 0.05;
  std::string m = message_of([&] { Arm2<mk::Exact>({section_one(), swapped}, {plate(), Transform::Identity()}); });
  expect_contains(m, "section 2");
  expect_contains(m, "l_min = 0.1");
  expect_contains(m, "l_max = 0.05");
  auto short_actuator = section_one();
  short_actuator.l_min = -0.3;
  m = message_of([&] { Arm2<mk::Exact>({short_actuator, section_two()}, {plate(), Transform::Identity()}); });
  expect_contains(m, "section 1");
  expect_contains(m, "l_min = -0.3");
  expect_contains(m, "-0.2");
  Transform sheared = Transform::Identity();
  sheared.linear()(0, 1) = 0.5;
  m = message_of([&] { Arm2<mk::Exact>({section_one(), section_two()}, {Transform::Identity(), sheared}); });
  expect_contains(m, "joint offset of section 2");
  m = message_of([&] { Arm2<mk::Exact>({section_one(), section_two()}, {plate(), Transform::Identity()}, sheared); });
  expect_contains(m, "base mount");
}

TEST(CustomArm, KinematicsMessagesNameTheArgumentAndItsValue) {
  const auto arm = custom_arm<mk::Modal<11>>();
  const Arm2<mk::Modal<11>>::Joints q = Arm2<mk::Modal<11>>::Joints::Constant(0.02);
  std::string m = message_of([&] { mk::backbone(arm, q, 1); });
  expect_contains(m, "count = 1");
  EXPECT_EQ(m.find("xi"), std::string::npos) << m;  // not blamed on xi or q
  m = message_of([&] { mk::pose(arm, q, 2.5); });
  expect_contains(m, "xi = 2.5");
  expect_contains(m, "[0, 2]");
  m = message_of([&] { mk::pose(arm, q, kNaN); });
  expect_contains(m, "xi = nan");
  auto bad = q;
  bad[4] = kNaN;
  m = message_of([&] { mk::jacobian(arm, bad, 1.0); });
  expect_contains(m, "q[4] (section 2, actuator 2) = nan");
  const auto dynamic = mk::paper::prototype_arm_dynamic<double, mk::Exact>(2);
  m = message_of([&] { mk::pose(dynamic, Eigen::VectorXd::Zero(5), 1.0); });
  expect_contains(m, "q has 5 entries");
  expect_contains(m, "needs 6");
  Arm2<mk::Modal<11>>::Joints huge = Arm2<mk::Modal<11>>::Joints::Constant(1e200);
  huge[1] = -1e200;
  m = message_of([&] { mk::pose(arm, huge, 2.0); });
  expect_contains(m, "overflowed");
  EXPECT_EQ(mk::diagnose(arm, q, 1.0), "");
}

// At an integer xi = k the section's tip (before_offset) and the mount of section k + 1 (after_offset,
// the default) differ by T_k^J, here a 1 cm translation and a 30 degree turn.
TEST(CustomArm, IntegerXiHasTheFrameBeforeAndAfterTheJointOffset) {
  const auto arm = custom_arm<mk::Exact>();
  std::mt19937_64 rng(11);
  for (int n = 0; n < 50; ++n) {
    const auto q = mk::test::random_joints(arm, rng);
    const Transform before = mk::pose(arm, q, 1.0, mk::JointFrame::before_offset);
    const Transform after = mk::pose(arm, q, 1.0);
    // before: section 1 alone, from its own model
    mk::ElementVector<double> e;
    mk::evaluate_extensor_section<mk::Exact>(arm.section(0), Eigen::Vector3d(q.head<3>()), 1.0, e);
    EXPECT_LT((before.linear() - mk::rotation_from_elements(e)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((before.translation() - mk::translation_from_elements(e)).norm(), 1e-15);
    EXPECT_LT((after.matrix() - (before * plate()).matrix()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR((after.translation() - before.translation()).norm(), 0.01, 1e-15);
    // xi just past 1 continues from the frame after the offset
    EXPECT_LT((mk::pose(arm, q, 1.0 + 1e-12).translation() - after.translation()).norm(), 1e-12);
    // both frames' Jacobians are the derivatives of their own poses
    for (mk::JointFrame frame : {mk::JointFrame::before_offset, mk::JointFrame::after_offset}) {
      const auto J = mk::jacobian(arm, q, 1.0, frame);
      for (int j = 0; j < 6; ++j) {
        auto qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        const Eigen::Vector3d dp =
            (mk::pose(arm, qp, 1.0, frame).translation() - mk::pose(arm, qm, 1.0, frame).translation()) / 2e-6;
        EXPECT_LT((J.col(j).head<3>() - dp).norm(), 1e-7) << to_string(frame) << " column " << j;
      }
      EXPECT_TRUE(J.rightCols<3>().isZero(0.0));  // section 2 cannot move a point on section 1
    }
  }
  // the tip: before_offset drops the last (tool) offset, identity here
  const auto q = Arm2<mk::Exact>::Joints::Constant(0.03);
  EXPECT_TRUE(mk::tip_pose(arm, q).isApprox(mk::tip_pose(arm, q, mk::JointFrame::before_offset), 1e-15));
}

TEST(CustomArm, BaseMountPlacesTheArmInTheWorld) {
  Transform mount = Transform::Identity();  // hanging from a ceiling 1 m up, turned about x by pi
  mount.translate(Eigen::Vector3d(0.3, -0.2, 1.0)).rotate(Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d::UnitX()));
  const auto base_frame = custom_arm<mk::Modal<11>>();
  const auto world = custom_arm<mk::Modal<11>>(mount);
  std::mt19937_64 rng(3);
  const auto q = mk::test::random_joints(world, rng);
  for (double xi : {0.0, 0.4, 1.0, 2.0}) {
    EXPECT_LT((mk::pose(world, q, xi).matrix() - (mount * mk::pose(base_frame, q, xi)).matrix()).cwiseAbs().maxCoeff(),
              1e-15);
    const auto J = mk::jacobian(world, q, xi), J0 = mk::jacobian(base_frame, q, xi);
    EXPECT_LT((J.topRows<3>() - mount.linear() * J0.topRows<3>()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((J.bottomRows<3>() - mount.linear() * J0.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-14);
  }
  Transform frames[5];
  ASSERT_EQ(mk::try_backbone(world, q, frames, 5), mk::Status::ok);
  EXPECT_TRUE(frames[0].isApprox(mount, 1e-15));
  // IK takes world targets
  const Eigen::Vector3d target = mk::tip_pose(world, mk::test::random_joints(world, rng)).translation();
  const auto r = mk::solve_position(world, target, Arm2<mk::Modal<11>>::Joints::Zero());
  EXPECT_TRUE(r.ok()) << to_string(r.status) << " " << r.position_error;
  EXPECT_TRUE(world.cast<float>().base().isApprox(mount.cast<float>()));
}

// dR/dq and dp/dq are the derivatives of the model's own pose, also for a truncated MSF far from
// orthonormal; for the exact model dR/dq_j = [w_j]x R with w_j the Jacobian's angular column.
TEST(CustomArm, PoseDerivativesAreExactForEveryModel) {
  const auto msf = custom_arm<mk::Modal<11>>();
  const auto exact = custom_arm<mk::Exact>();
  std::mt19937_64 rng(8);
  for (int n = 0; n < 20; ++n) {
    const auto q = mk::test::random_joints(msf, rng);
    for (double xi : {0.6, 1.0, 2.0}) {
      const auto D = mk::pose_derivatives(msf, q, xi);
      for (int j = 0; j < 6; ++j) {
        auto qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        const Eigen::Matrix4d d = (mk::pose(msf, qp, xi).matrix() - mk::pose(msf, qm, xi).matrix()) / 2e-6;
        const Eigen::Matrix3d dR = d.topLeftCorner<3, 3>();
        EXPECT_LT((D.col(j).head<9>() - Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dR.data())).norm(), 1e-6);
        EXPECT_LT((D.col(j).tail<3>() - d.topRightCorner<3, 1>()).norm(), 1e-7);
      }
      const auto De = mk::pose_derivatives(exact, q, xi);
      const auto J = mk::jacobian(exact, q, xi);
      const Eigen::Matrix3d R = mk::pose(exact, q, xi).linear();
      for (int j = 0; j < 6; ++j) {
        const Eigen::Vector3d w = J.col(j).tail<3>();
        Eigen::Matrix3d W;
        W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
        const Eigen::Matrix3d dR = W * R;
        EXPECT_LT((De.col(j).head<9>() - Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dR.data())).norm(), 1e-13);
        EXPECT_LT((De.col(j).tail<3>() - J.col(j).head<3>()).norm(), 1e-15);
      }
    }
  }
}

// Point 6: Modal<11> beyond its accurate range (bends of 204 and 191 degrees).
TEST(CustomArm, PoseSolverAcceptsTheModelsOwnPosesAndConvergesOnThem) {
  const auto arm = custom_arm<mk::Modal<11>>();
  using Joints = Arm2<mk::Modal<11>>::Joints;
  const Joints bent = (Joints() << 0.0, 0.08, 0.08, 0.0, 0.05, 0.05).finished();
  const Transform own = mk::tip_pose(arm, bent);
  const Eigen::Matrix3d R = own.linear();
  EXPECT_GT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-2);  // far from SO(3)
  const auto r = mk::solve_pose(arm, own, Joints::Zero(), mk::test::untimed());
  EXPECT_EQ(r.status, mk::SolveStatus::converged) << to_string(r.status) << " " << r.detail;
  EXPECT_TRUE(mk::test::reached(arm, r, own.translation(), own.linear(), 1e-7 * (1 + 1e-9), 1.05e-6));
  std::mt19937_64 rng(7);
  int converged = 0, reached = 0, unreachable = 0;
  const int trials = 2000;
  for (int n = 0; n < trials; ++n) {
    const Transform target = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
    const auto fit = mk::solve_pose(arm, target, Joints::Zero(), mk::test::untimed());
    mk::test::expect_converged_is_true(arm, fit, target.translation(), target.linear());
    converged += fit.status == mk::SolveStatus::converged ? 1 : 0;
    reached += mk::test::reached(arm, fit, target.translation(), target.linear(), 1e-6, 1e-5) ? 1 : 0;
    unreachable += fit.status == mk::SolveStatus::unreachable ? 1 : 0;
  }
  EXPECT_EQ(reached, trials);
  EXPECT_EQ(converged, trials);  // on the landed commit 4a484bd: 1949 of 2000, 49 near misses "unreachable"
  EXPECT_EQ(unreachable, 0);
}

TEST(CustomArm, InvalidInputNeverReadsAsAPerfectSolve) {
  const auto arm = custom_arm<mk::Modal<11>>();
  using Joints = Arm2<mk::Modal<11>>::Joints;
  const Eigen::Vector3d p(0.05, 0.0, 0.3);
  const auto not_rotation = mk::solve_pose(arm, p, Eigen::Matrix3d::Identity() * 2.0, Joints::Zero());
  EXPECT_EQ(not_rotation.status, mk::SolveStatus::invalid_input);
  EXPECT_TRUE(std::isinf(not_rotation.position_error) && std::isinf(not_rotation.orientation_error));
  expect_contains(not_rotation.detail, "not a rotation");
  Eigen::Matrix3d reflection = Eigen::Matrix3d::Identity();
  reflection(2, 2) = -1;
  EXPECT_EQ(mk::solve_pose(arm, p, reflection, Joints::Zero()).status, mk::SolveStatus::invalid_input);
  const auto bad_start = mk::solve_position(arm, p, Joints::Constant(kNaN));
  EXPECT_EQ(bad_start.status, mk::SolveStatus::invalid_input);
  EXPECT_TRUE(std::isinf(bad_start.position_error));
  expect_contains(bad_start.detail, "q0");
  mk::PositionOptions options;
  options.tolerance = -1;
  expect_contains(mk::solve_position(arm, p, Joints::Zero(), options).detail, "options.tolerance");
  EXPECT_STREQ(mk::solve_position(arm, p, Joints::Zero()).detail, "");
}

// Unreachable still means a realizable minimum: far away targets end there, stationary within the limits.
TEST(CustomArm, UnreachableIsAStationaryPointAboveTolerance) {
  const auto arm = custom_arm<mk::Exact>();
  using Joints = Arm2<mk::Exact>::Joints;
  const auto far = mk::solve_pose(arm, Eigen::Vector3d(0.0, 0.0, 0.6), Eigen::Matrix3d::Identity(), Joints::Zero(),
                                  mk::test::untimed());
  EXPECT_EQ(far.status, mk::SolveStatus::unreachable);
  // straight, every actuator at l_max, judged by the arm's pose at the returned q
  EXPECT_NEAR(mk::test::miss(arm, far.q, Eigen::Vector3d(0.0, 0.0, 0.6), Eigen::Matrix3d::Identity()).position,
              0.6 - (0.28 + 0.17 + 0.01), 1e-6);
  EXPECT_NEAR(far.position_error, 0.6 - (0.28 + 0.17 + 0.01), 1e-6);
  EXPECT_TRUE(mk::within_limits(arm, far.q));
}

TEST(CustomArm, ModelAccuracyReportsTheTruncationErrorForTheArmsOwnLimits) {
  const auto custom = mk::model_accuracy(custom_arm<mk::Modal<11>>());
  ASSERT_EQ(custom.size(), 2u);
  EXPECT_NEAR(custom[0].max_bend_degrees, 203.7, 0.1);
  EXPECT_NEAR(custom[1].max_bend_degrees, 191.0, 0.1);
  EXPECT_GT(custom[0].element_error_percent, 0.1);  // Modal<11> beyond the prototype's 184 degrees
  EXPECT_GT(custom[0].rotation_defect, 1e-2);
  const auto finer = mk::model_accuracy(custom_arm<mk::Modal<15>>());
  EXPECT_LT(finer[0].element_error_percent, custom[0].element_error_percent / 100);
  const auto full = mk::model_accuracy(custom_arm<mk::ModalFull>());
  EXPECT_LT(full[0].tip_position_error, 1e-14);
  EXPECT_LT(full[0].rotation_defect, 1e-13);
  const auto exact = mk::model_accuracy(custom_arm<mk::Exact>());
  EXPECT_EQ(exact[0].element_error_percent, 0.0);
  const auto prototype = mk::model_accuracy(mk::paper::prototype_arm<double, mk::Modal<11>>());
  EXPECT_LT(prototype[0].element_error_percent, 1.0);  // the paper's choice meets 1 % on its arm
  EXPECT_GT(prototype[0].element_error_percent, 0.01);
  EXPECT_TRUE(
      std::isinf(mk::section_accuracy<mk::CurveParametric>(section_one()).tip_position_error));  // NaN at straight
}

// model_accuracy for every kind, judged by a sweep of a one-section arm's tip (Modal<5> against the
// exact model) on a grid that holds every point of the analysis's own.
template <class Kind>
void expect_accuracy_matches_a_sweep(const typename Kind::template Parameters<double>& p) {
  using Truncated = mk::Arm<double, 1, mk::Modal<5>, Kind>;
  using Exact = mk::Arm<double, 1, mk::Exact, Kind>;
  const Truncated truncated({p});
  const Exact exact({p});
  const auto report = mk::model_accuracy(truncated, 15);
  ASSERT_EQ(report.size(), 1u);
  double swept = 0;
  const typename Exact::Joints lo = mk::lower_limits(exact), hi = mk::upper_limits(exact);
  mk::analysis::for_each_box_point(lo, hi, 29, [&](const typename Exact::Joints& q) {
    if (!mk::within_limits(exact, q)) return;
    swept = std::max(swept, (mk::tip_pose(truncated, q).translation() - mk::tip_pose(exact, q).translation()).norm());
  });
  EXPECT_LE(report[0].tip_position_error, swept * (1 + 1e-9)) << Kind::name();
  EXPECT_GE(report[0].tip_position_error, 0.9 * swept) << Kind::name();
  EXPECT_GT(report[0].element_error_percent, 0.0) << Kind::name();
}

TEST(CustomArm, ModelAccuracyOfEveryKindMatchesASweepOfTheArm) {
  expect_accuracy_matches_a_sweep<mk::Extensors>(mk::paper::prototype_section<double>());
  expect_accuracy_matches_a_sweep<mk::ExtensibleBending>(
      mk::ExtensibleBendingParametersd{}.with_max_bend(2.0).with_length_range(0.1, 0.14));
  expect_accuracy_matches_a_sweep<mk::InextensibleBending>(
      mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(2.5));
  expect_accuracy_matches_a_sweep<mk::TendonPairs>(
      mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012));
  expect_accuracy_matches_a_sweep<mk::SegmentedExtensors>(
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          4));
}

// Routing bends the distal section further than its own pulls do (each motor's tendon runs through the
// sections before): its accuracy and the order it needs are the routed arm's, over the motor box.
TEST(CustomArm, ARoutedArmsAccuracyIsOverItsMotorBox) {
  using Chain = mk::Arm<double, 2, mk::Modal<11>, mk::TendonPairs>;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const Chain chain({t, t});
  const mk::RoutedArm<Chain> routed(chain);
  const auto own = mk::model_accuracy(chain), through = mk::model_accuracy(routed);
  EXPECT_NEAR(own[1].max_bend_degrees, std::sqrt(2.0) * 0.012 / 0.008 * 180 / EIGEN_PI, 1e-9);
  EXPECT_NEAR(through[1].max_bend_degrees, 2 * own[1].max_bend_degrees, 1e-9);
  EXPECT_NEAR(through[0].max_bend_degrees, own[0].max_bend_degrees, 1e-9);
  EXPECT_EQ(mk::first_inaccurate_section(chain), -1);
  EXPECT_EQ(mk::first_inaccurate_section(routed), 1);
  const int order = mk::select_order(routed, 1.0);
  EXPECT_GT(order, mk::select_order(chain, 1.0));
  using Finer = mk::Arm<double, 2, mk::Modal<15>, mk::TendonPairs>;
  EXPECT_LE(mk::model_accuracy(mk::RoutedArm<Finer>(Finer({t, t})))[1].element_error_percent, 1.0);
  EXPECT_EQ(mk::select_order(mk::paper::prototype_arm<double, mk::Modal<11>>(), 1.0),
            mk::select_order(mk::paper::prototype_section<double>(), 1.0, 15));
}

}  // namespace
