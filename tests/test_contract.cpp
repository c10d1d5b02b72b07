// docs/contract.md, one test per clause.
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "modalkin/ik/pose.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

using Arm = mk::Arm<double, 3, mk::Modal<11>>;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Clause: the hot path is noexcept.
TEST(Contract, HotPathFunctionsAreNoexcept) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  Arm::Joints q = Arm::Joints::Zero();
  Arm::Transform T;
  Arm::Jacobian J;
  Arm::Transform frames[4];
  static_assert(noexcept(mk::try_pose(arm, q, 3.0, T)));
  static_assert(noexcept(mk::try_jacobian(arm, q, 3.0, J, &T)));
  static_assert(noexcept(mk::try_backbone(arm, q, frames, 4)));
  static_assert(noexcept(mk::within_limits(arm, q)));
  static_assert(noexcept(mk::project_to_limits(arm, q)));
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  static_assert(noexcept(mk::solve_position(arm, p, q)));
  static_assert(noexcept(mk::solve_pose(arm, p, R, q)));
  static_assert(noexcept(mk::solve_orientation(arm, R, q)));
  static_assert(noexcept(mk::solve_aim(arm, p, p, q)));
  mk::ElementVector<double> e;
  const auto& s = arm.sections()[0];
  static_assert(noexcept(mk::evaluate_extensor_section<mk::Modal<11>>(s, p, 1.0, e)));
  static_assert(noexcept(mk::evaluate_extensor_section<mk::Exact>(s, p, 1.0, e)));
  SUCCEED();
}

// Clause: non-finite q or xi, xi outside [0, N], wrong sizes -> invalid_input, outputs untouched.
TEST(Contract, KinematicsRejectInvalidInputAndLeaveOutputsUntouched) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  Arm::Transform T = Arm::Transform::Identity();
  Arm::Jacobian J = Arm::Jacobian::Constant(7.0);
  Arm::Transform frames[3] = {Arm::Transform::Identity(), Arm::Transform::Identity(), Arm::Transform::Identity()};
  for (double bad : {kNaN, kInf, -kInf}) {
    Arm::Joints q = Arm::Joints::Constant(0.01);
    q[5] = bad;
    EXPECT_EQ(mk::try_pose(arm, q, 3.0, T), mk::Status::invalid_input);
    EXPECT_EQ(mk::try_jacobian(arm, q, 3.0, J), mk::Status::invalid_input);
    EXPECT_EQ(mk::try_backbone(arm, q, frames, 3), mk::Status::invalid_input);
    EXPECT_EQ(mk::try_pose(arm, Arm::Joints::Zero(), bad, T), mk::Status::invalid_input);
  }
  for (double xi : {-0.1, 3.1}) EXPECT_EQ(mk::try_jacobian(arm, Arm::Joints::Zero(), xi, J), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_backbone(arm, Arm::Joints::Zero(), frames, 1), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_backbone(arm, Arm::Joints::Zero(), nullptr, 3), mk::Status::invalid_input);
  EXPECT_TRUE(T.isApprox(Arm::Transform::Identity()));
  EXPECT_EQ(J, Arm::Jacobian::Constant(7.0));
  EXPECT_TRUE(frames[0].isApprox(Arm::Transform::Identity()));
  const auto dynamic = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(3);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jd;
  EXPECT_EQ(mk::try_jacobian(dynamic, Eigen::VectorXd::Zero(10), 3.0, Jd), mk::Status::invalid_input);
}

// Clause: q outside the limits is evaluated (the model is defined there); the solvers never return it.
TEST(Contract, KinematicsEvaluateOutsideLimits) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  Arm::Transform T;
  EXPECT_EQ(mk::try_pose(arm, Arm::Joints::Constant(-0.02), 3.0, T), mk::Status::ok);
  EXPECT_NEAR(T.translation().z(), 3 * (0.15 - 0.02), 1e-12);
  EXPECT_FALSE(mk::within_limits(arm, Arm::Joints::Constant(-0.02)));
}

// Clause: no NaN from finite input on the modal and exact models; overflow is reported, not returned.
TEST(Contract, SingularityFreeModelsNeverReturnNaNForFiniteInput) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  Arm::Transform T;
  Arm::Jacobian J;
  for (double l : {0.0, 0.03, 0.06, 1e-300, 5e-324, -0.1, 10.0}) {
    const Arm::Joints q = Arm::Joints::Constant(l);
    ASSERT_EQ(mk::try_pose(arm, q, 3.0, T), mk::Status::ok) << l;
    EXPECT_TRUE(T.matrix().allFinite()) << l;
    ASSERT_EQ(mk::try_jacobian(exact, q, 3.0, J, &T), mk::Status::ok) << l;
    EXPECT_TRUE(J.allFinite() && T.matrix().allFinite()) << l;
  }
  Arm::Joints huge = Arm::Joints::Constant(1e200);
  huge[1] = -1e200;
  T.setIdentity();
  EXPECT_EQ(mk::try_pose(arm, huge, 3.0, T), mk::Status::invalid_input);  // overflowed: reported
  EXPECT_TRUE(T.isApprox(Arm::Transform::Identity()));
  EXPECT_EQ(mk::try_jacobian(exact, huge, 3.0, J), mk::Status::invalid_input);
  EXPECT_EQ(J, Arm::Jacobian::Zero());
}

// Clause: invalid parameters are rejected where the arm is built (std::invalid_argument).
TEST(Contract, InvalidParametersThrowAtConstruction) {
  auto s = mk::paper::prototype_section<double>();
  s.radius = kNaN;
  EXPECT_THROW(Arm(Arm::SectionList{s, s, s}), std::invalid_argument);
  s = mk::paper::prototype_section<double>();
  s.l_max = -1;
  EXPECT_THROW(Arm(Arm::SectionList{s, s, s}), std::invalid_argument);
}

// Clause: the throwing wrappers throw std::invalid_argument where try_* would report invalid_input.
TEST(Contract, ConvenienceWrappersThrow) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  EXPECT_THROW(mk::pose(arm, Arm::Joints::Zero(), 4.0), std::invalid_argument);
  EXPECT_THROW(mk::jacobian(arm, Arm::Joints::Constant(kNaN), 1.0), std::invalid_argument);
  EXPECT_THROW(mk::backbone(arm, Arm::Joints::Constant(kInf), 10), std::invalid_argument);
}

// Clause: every solver returns q within the limits, whatever the status, and invalid_input at once for
// non-finite targets or start points, wrong sizes or invalid options.
TEST(Contract, SolversAlwaysReturnRealizableQAndRejectInvalidInput) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const Arm::Joints outside = Arm::Joints::Constant(0.5);
  const auto within = [&](const auto& r) { return mk::within_limits(arm, r.q); };
  auto r1 = mk::solve_position(arm, Eigen::Vector3d(5, 5, 5), outside);
  EXPECT_TRUE(within(r1));
  EXPECT_EQ(r1.status, mk::SolveStatus::unreachable);
  auto r2 = mk::solve_position(arm, Eigen::Vector3d(kNaN, 0, 0), outside);
  EXPECT_EQ(r2.status, mk::SolveStatus::invalid_input);
  EXPECT_TRUE(within(r2));
  mk::PositionOptions bad;
  bad.max_iterations = 0;
  EXPECT_EQ(mk::solve_position(arm, Eigen::Vector3d(0, 0, 0.5), outside, bad).status, mk::SolveStatus::invalid_input);
  bad = {};
  bad.xi = 3.5;
  EXPECT_EQ(mk::solve_position(arm, Eigen::Vector3d(0, 0, 0.5), outside, bad).status, mk::SolveStatus::invalid_input);
  auto r3 = mk::solve_pose(arm, Eigen::Vector3d(0.2, 0, 0.3), Eigen::Matrix3d::Identity(), outside);
  EXPECT_TRUE(within(r3));
  EXPECT_NE(r3.status, mk::SolveStatus::invalid_input);
  EXPECT_EQ(mk::solve_aim(arm, Eigen::Vector3d(0.2, 0, 0.3), Eigen::Vector3d::Zero(), outside).status,
            mk::SolveStatus::invalid_input);
  mk::PoseOptions pose_bad;
  pose_bad.max_time = 0;
  EXPECT_EQ(mk::solve_pose(arm, Eigen::Vector3d(0.2, 0, 0.3), Eigen::Matrix3d::Identity(), outside, pose_bad).status,
            mk::SolveStatus::invalid_input);
}

// Clause: the pose solver stops at its time budget (time_limit with the best point so far). With a
// million restarts on an unreachable target only the clock can end it; how far past the budget it
// ends is measured by the benchmarks (bench_ik), never asserted here.
TEST(Contract, PoseSolverStopsAtItsTimeBudget) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  mk::PoseOptions options;
  options.max_time = 0.002;
  options.restarts = 1000000;
  const auto r =
      mk::solve_pose(arm, Eigen::Vector3d(0, 0, 0.63),
                     Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitX()).toRotationMatrix(), Arm::Joints::Zero(), options);
  EXPECT_EQ(r.status, mk::SolveStatus::time_limit);
  EXPECT_LT(r.restarts, 1000000);
  EXPECT_TRUE(mk::within_limits(arm, r.q));
}

// Clause: every invalid option of either solver is invalid_input, naming the option.
TEST(Contract, EveryInvalidSolverOptionIsRejectedByName) {
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const Eigen::Vector3d p(0.1, 0.0, 0.4);
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Arm::Joints q0 = Arm::Joints::Constant(0.02);
  const auto expect_position = [&](const char* name, auto spoil) {
    for (double bad : {0.0, -1.0, kNaN, kInf}) {
      mk::PositionOptions o;
      if (!spoil(o, bad)) continue;
      const auto r = mk::solve_position(arm, p, q0, o);
      EXPECT_EQ(r.status, mk::SolveStatus::invalid_input) << name << " = " << bad;
      EXPECT_NE(std::string(r.detail).find(name), std::string::npos) << r.detail;
      EXPECT_TRUE(std::isinf(r.position_error));
      EXPECT_EQ(r.q, q0);  // the (feasible) start, untouched
    }
  };
  // spoil() sets the option to `bad` where that value is invalid for it, and says whether it did.
  expect_position("options.tolerance", [](mk::PositionOptions& o, double v) { return o.tolerance = v, true; });
  expect_position("options.gain", [](mk::PositionOptions& o, double v) { return o.gain = v, true; });
  expect_position("options.max_step", [](mk::PositionOptions& o, double v) { return o.max_step = v, !(v > 0); });
  expect_position("options.max_iterations", [](mk::PositionOptions& o, double v) {
    return o.max_iterations = int(v == v && std::abs(v) < 2 ? v : 0), true;
  });
  expect_position("options.restarts", [](mk::PositionOptions& o, double v) { return o.restarts = -1, v == 0.0; });
  expect_position("options.xi", [](mk::PositionOptions& o, double v) { return o.xi = v, !std::isfinite(v); });

  const auto expect_pose = [&](const char* name, auto spoil) {
    for (double bad : {0.0, -1.0, kNaN, kInf}) {
      mk::PoseOptions o;
      if (!spoil(o, bad)) continue;
      for (const auto& r : {mk::solve_pose(arm, p, R, q0, o), mk::solve_orientation(arm, R, q0, o),
                            mk::solve_aim(arm, p, Eigen::Vector3d::UnitZ(), q0, o)}) {
        EXPECT_EQ(r.status, mk::SolveStatus::invalid_input) << name << " = " << bad;
        EXPECT_NE(std::string(r.detail).find(name), std::string::npos) << r.detail;
        EXPECT_TRUE(std::isinf(r.position_error) && std::isinf(r.orientation_error));
        EXPECT_EQ(r.q, q0);
      }
    }
  };
  expect_pose("options.position_tolerance",
              [](mk::PoseOptions& o, double v) { return o.position_tolerance = v, !(v > 0); });
  expect_pose("options.orientation_tolerance",
              [](mk::PoseOptions& o, double v) { return o.orientation_tolerance = v, !(v > 0); });
  expect_pose("options.orientation_weight",
              [](mk::PoseOptions& o, double v) { return o.orientation_weight = v, true; });
  expect_pose("options.max_evaluations", [](mk::PoseOptions& o, double v) {
    return o.max_evaluations = v == 0.0 ? 0 : -1, v == 0.0 || v == -1.0;
  });
  expect_pose("options.max_time", [](mk::PoseOptions& o, double v) { return o.max_time = v, !(v > 0); });
  expect_pose("options.restarts", [](mk::PoseOptions& o, double v) { return o.restarts = -1, v == 0.0; });
  expect_pose("options.xi", [](mk::PoseOptions& o, double v) { return o.xi = v, !std::isfinite(v); });
}

// Clause: ZXZ angles of any rotation are finite, including the straight arm.
TEST(Contract, EulerAnglesNeverNaN) {
  for (const Eigen::Matrix3d& R :
       {Eigen::Matrix3d(Eigen::Matrix3d::Identity()),
        Eigen::Matrix3d(Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d::UnitX()).toRotationMatrix()),
        Eigen::Matrix3d(Eigen::AngleAxisd(1e-300, Eigen::Vector3d::UnitY()).toRotationMatrix())}) {
    EXPECT_TRUE(mk::zxz_from_rotation(R).allFinite());
  }
}

}  // namespace

// A workspace is sized for one arm: given a runtime-sized arm larger than the one it was made for,
// every function that takes it returns invalid_input and writes nothing out of its storage.
TEST(Contract, AWorkspaceMadeForASmallerArmIsRejected) {
  using Arm = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>>;
  const Arm small = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(2);
  const Arm large = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(4);
  mk::Workspace<Arm> ws(small);
  mk::PositionWorkspace<Arm> solver(small);
  EXPECT_TRUE(ws.fits(small));
  EXPECT_FALSE(ws.fits(large));
  const Arm::Joints q = Arm::Joints::Constant(large.num_joints(), 0.02);
  Arm::Jacobian J(6, large.num_joints());
  Arm::PositionJacobian Jp(3, large.num_joints());
  Arm::PoseDerivatives D(12, large.num_joints());
  Arm::Transform T;
  EXPECT_EQ(mk::try_jacobian(large, ws, q, 4.0, J), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_position_jacobian(large, ws, q, 4.0, Jp), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_pose_derivatives(large, ws, q, 4.0, D), mk::Status::invalid_input);
  EXPECT_EQ(mk::try_pose(large, ws, q, 4.0, T), mk::Status::ok);  // the pose needs no scratch
  const auto& r = mk::solve_position(large, solver, Eigen::Vector3d(0.1, 0.05, 0.5), q);
  EXPECT_EQ(r.status, mk::SolveStatus::invalid_input);
  EXPECT_STRNE(r.detail, "");
  // A workspace made for the larger arm serves the smaller one.
  mk::Workspace<Arm> big(large);
  Arm::Jacobian Js(6, small.num_joints());
  EXPECT_EQ(mk::try_jacobian(small, big, Arm::Joints::Constant(small.num_joints(), 0.02), 2.0, Js), mk::Status::ok);
  // The routed arm's workspace holds its chain's.
  using Pairs = mk::Arm<double, Eigen::Dynamic, mk::Modal<11>, mk::TendonPairs>;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  const mk::RoutedArm<Pairs> routed2(Pairs(Pairs::SectionList{t, t})), routed3(Pairs(Pairs::SectionList{t, t, t}));
  mk::Workspace<mk::RoutedArm<Pairs>> routed_ws(routed2);
  Pairs::Jacobian Jr(6, routed3.num_joints());
  EXPECT_EQ(mk::try_jacobian(routed3, routed_ws, Pairs::Joints::Zero(routed3.num_joints()), 3.0, Jr),
            mk::Status::invalid_input);
}
