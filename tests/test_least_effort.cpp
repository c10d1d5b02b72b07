// Position IK with the least holding effort (effort/least_effort.hpp), judged from outside: on 100
// seeded reachable targets of a routed three-section tendon arm hanging from a ceiling, the norm of
// the least tendon tensions that hold its answer (TendonDrive's, not the solver's objective) is at
// most the least of 20 random-start solves of the plain position IK, and every answer is within the
// motors' limits and on the target by forward kinematics. Then a chain of extensors, and bad input.

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/tendon_drive.hpp"
#include "modalkin/effort/least_effort.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace mk = modalkin;

namespace {

using Chain = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
using Routed = mk::RoutedArm<Chain>;

// arms/ceiling_tendon_arm.json's arm, built by hand: 150, 120 and 100 mm, tendons at 12 mm, 500 mm up.
Chain ceiling_chain() {
  Chain::SectionList s;
  const double lengths[3] = {0.15, 0.12, 0.10};
  for (int k = 0; k < 3; ++k)
    s[k] = mk::TendonPairsParametersd{}.with_length(lengths[k]).with_radius(0.012).with_max_pull(0.015);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(0, 0, 0.5)).rotate(Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d::UnitX()));
  Chain::OffsetList offsets;
  offsets.fill(Eigen::Isometry3d::Identity());
  return Chain(s, offsets, base);
}

mk::ArmDynamics<Chain> ceiling_dynamics(const Chain& chain) {
  mk::ArmDynamics<Chain>::PhysicsList physics;
  const double masses[3] = {0.045, 0.036, 0.03}, stiffness[3] = {0.02, 0.016, 0.012};
  for (int k = 0; k < 3; ++k) {
    physics[k] = mk::SectionPhysics<double, 2>{}.with_mass(masses[k]).with_disc_inertia(0.015).with_bending_stiffness(
        stiffness[k]);
  }
  mk::ArmDynamics<Chain>::BodyList tips;
  tips[2] = mk::TipBody<double>::point_mass(0.03, Eigen::Vector3d(0, 0, 0.02));
  return mk::ArmDynamics<Chain>(chain, physics, tips);
}

// The norm of the least tendon tensions that hold motors x: inverse statics, then the tendons.
double tension_norm(const mk::ArmDynamics<Chain>& dyn, mk::TendonDrive<Chain>& drive, const Routed& arm,
                    const Chain::Joints& x) {
  mk::DynamicsWorkspace<Chain> ws(dyn);
  Chain::Joints hold;
  EXPECT_EQ(mk::try_holding_forces(dyn, ws, arm.section_joints(x), hold), mk::Status::ok);
  mk::TendonDrive<Chain>::Tensions t;
  EXPECT_NE(drive.try_least_tensions(hold, t), mk::TensionStatus::invalid_input);
  return t.norm();
}

}  // namespace

TEST(LeastEffort, HoldsEachTargetWithNoMoreTensionThanTwentyRandomStartsOfThePlainIK) {
  const Chain chain = ceiling_chain();
  const Routed arm(chain);
  const auto dyn = ceiling_dynamics(chain);
  mk::TendonDrive<Chain> drive(chain);
  std::mt19937_64 rng(46);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto random_motors = [&] {
    Chain::Joints x;
    for (int j = 0; j < 6; ++j) x[j] = 0.015 * u(rng);
    return x;
  };
  double saved = 0, spent = 0;
  int lower = 0;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d target = mk::tip_pose(arm, random_motors()).translation();
    double least_random = std::numeric_limits<double>::infinity();
    for (int start = 0; start < 20; ++start) {
      const auto r = mk::solve_position(arm, target, random_motors());
      if (r.ok()) least_random = std::min(least_random, tension_norm(dyn, drive, arm, r.q));
    }
    ASSERT_LT(least_random, std::numeric_limits<double>::infinity()) << "target " << i;
    const auto best = mk::solve_position_least_effort(dyn, arm, target, Chain::Joints::Zero().eval());
    ASSERT_TRUE(best.ok()) << "target " << i << ": " << mk::to_string(best.status) << " " << best.detail;
    EXPECT_TRUE(mk::within_limits(arm, best.q));
    EXPECT_LE((mk::tip_pose(arm, best.q).translation() - target).norm(), 1e-9);
    const double effort = tension_norm(dyn, drive, arm, best.q);
    EXPECT_LE(effort, least_random * (1 + 1e-9)) << "target " << i;
    EXPECT_NEAR(mk::holding_effort(dyn, arm, best.q), effort, 1e-9 * effort);  // the objective is that norm
    saved += least_random - effort;
    spent += least_random;
    lower += effort < least_random * (1 - 1e-3);
  }
  std::printf(
      "least effort: %d of 100 targets held with less tension than the best of 20 plain solves; "
      "%.1f %% less in all\n",
      lower, 100 * saved / spent);
}

TEST(LeastEffort, AChainOfExtensorsIsHeldWithItsLeastActuatorForces) {
  const auto arm = mk::paper::prototype_arm<double, mk::Exact>();
  const auto dyn = mk::paper::prototype_dynamics(arm);
  mk::DynamicsWorkspace<std::decay_t<decltype(arm)>> ws(dyn);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.06);
  for (int i = 0; i < 5; ++i) {
    decltype(arm)::Joints q;
    for (int j = 0; j < 9; ++j) q[j] = u(rng);
    const Eigen::Vector3d target = mk::tip_pose(arm, q).translation();
    const auto best = mk::solve_position_least_effort(dyn, arm, target, decltype(arm)::Joints::Zero().eval());
    ASSERT_TRUE(best.ok()) << best.detail;
    EXPECT_TRUE(mk::within_limits(arm, best.q));
    decltype(arm)::Joints at_start, at_best;
    ASSERT_EQ(mk::try_holding_forces(dyn, ws, q, at_start), mk::Status::ok);
    ASSERT_EQ(mk::try_holding_forces(dyn, ws, best.q, at_best), mk::Status::ok);
    EXPECT_LE(at_best.norm(), at_start.norm() * (1 + 1e-9));  // the pose the target came from reaches it too
  }
}

TEST(LeastEffort, BadInputIsRefusedWithTheStartKept) {
  const Chain chain = ceiling_chain();
  const Routed arm(chain);
  const auto dyn = ceiling_dynamics(chain);
  const Chain::Joints q0 = Chain::Joints::Constant(0.004);
  auto r = mk::solve_position_least_effort(dyn, arm, Eigen::Vector3d(NAN, 0, 0), q0);
  EXPECT_EQ(r.status, mk::SolveStatus::invalid_input);
  EXPECT_EQ(r.q, q0);
  mk::LeastEffortOptions none;
  none.starts = 0;
  r = mk::solve_position_least_effort(dyn, arm, Eigen::Vector3d(0, 0, 0.2), q0, none);
  EXPECT_EQ(r.status, mk::SolveStatus::invalid_input);
  EXPECT_NE(std::string(r.detail).find("starts"), std::string::npos);
  // Beyond reach: the position IK's closest shape, and its status.
  r = mk::solve_position_least_effort(dyn, arm, Eigen::Vector3d(0, 0, 2.0), q0);
  EXPECT_EQ(r.status, mk::SolveStatus::unreachable);
  EXPECT_TRUE(mk::within_limits(arm, r.q));
}
