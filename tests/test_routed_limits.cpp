// A routed arm's limits (RoutedLimits), judged from outside: each section's own pulls are measured
// from the frames the arm puts along the section (a constant-curvature section turns by theta about an
// axis (-sin phi, cos phi, 0) of its base frame, and its tendon pairs are shortened by
// r theta cos phi and r theta sin phi), never from the motor map. With motor_travel limits a distal
// section bends past its own max_pull inside the motor box (the newcomer's finding); with
// section_pulls, within_limits says what the frames say, project_to_limits lands in the set, and the
// position, pose and least-effort IK answer inside it, on the target by forward kinematics.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "modalkin/analysis/model_accuracy.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/effort/least_effort.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/modalkin.hpp"

namespace mk = modalkin;

namespace {

using Chain = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
using Routed = mk::RoutedArm<Chain>;
using Joints = Chain::Joints;

constexpr double kRadius = 0.012, kMaxPull = 0.015;

// arms/ceiling_tendon_arm.json's arm: 150, 120 and 100 mm, tendons at 12 mm, max_pull 15 mm, 500 mm up.
Chain ceiling_chain() {
  Chain::SectionList s;
  const double lengths[3] = {0.15, 0.12, 0.10};
  for (int k = 0; k < 3; ++k) {
    s[k] = mk::TendonPairsParametersd{}.with_length(lengths[k]).with_radius(kRadius).with_max_pull(kMaxPull);
  }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(0, 0, 0.5)).rotate(Eigen::AngleAxisd(EIGEN_PI, Eigen::Vector3d::UnitX()));
  Chain::OffsetList offsets;
  offsets.fill(Eigen::Isometry3d::Identity());
  return Chain(s, offsets, base);
}

// The largest |pull| of section k's two tendon pairs, from the turns between frames along it: eight
// equal pieces of its arc, each turning by theta / 8 about the same axis, so that bends beyond pi
// (outside the limits) are measured too.
double measured_pull(const Routed& arm, const Joints& mu, int k) {
  constexpr int kPieces = 8;
  double theta = 0;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (int i = 0; i < kPieces; ++i) {
    const Eigen::Isometry3d from = mk::pose(arm, mu, k + double(i) / kPieces),
                            to = mk::pose(arm, mu, k + double(i + 1) / kPieces);
    const Eigen::AngleAxisd turn(from.linear().transpose() * to.linear());
    EXPECT_LT(std::abs(turn.axis().z()) * turn.angle(), 1e-9);  // a bend, no twist
    theta += turn.angle();
    if (i == 0) axis = turn.axis();
  }
  return kRadius * theta * std::max(std::abs(axis.x()), std::abs(axis.y()));
}

double most_measured_pull(const Routed& arm, const Joints& mu) {
  double most = 0;
  for (int k = 0; k < 3; ++k) most = std::max(most, measured_pull(arm, mu, k));
  return most;
}

Joints random_motors(std::mt19937_64& rng, double half_width) {
  std::uniform_real_distribution<double> u(-half_width, half_width);
  Joints mu;
  for (int j = 0; j < 6; ++j) mu[j] = u(rng);
  return mu;
}

// Section pulls drawn in each section's own box, and where they put the tip: a target the chain
// reaches within the section limits, made without the routing.
Eigen::Isometry3d reachable_pose(const Chain& chain, std::mt19937_64& rng) {
  return mk::pose(chain, random_motors(rng, 0.9 * kMaxPull), 3.0);
}

}  // namespace

TEST(RoutedLimits, MotorTravelLetsADistalSectionBendPastItsOwnPull) {
  const Routed arm(ceiling_chain());
  EXPECT_EQ(arm.limits(), mk::RoutedLimits::motor_travel);
  EXPECT_TRUE(mk::box_limits(arm));
  std::mt19937_64 rng(8);
  int past = 0;
  for (int i = 0; i < 200; ++i) {
    const Joints mu = random_motors(rng, kMaxPull);
    ASSERT_TRUE(mk::within_limits(arm, mu));
    if (measured_pull(arm, mu, 2) > 1.05 * kMaxPull) ++past;
  }
  EXPECT_GT(past, 20) << "of 200 motor commands in the box";
}

TEST(RoutedLimits, SectionPullsAreWhatTheFramesMeasure) {
  const Routed arm(ceiling_chain(), mk::RoutedLimits::section_pulls);
  EXPECT_FALSE(mk::box_limits(arm));
  const Joints lower = mk::lower_limits(arm), upper = mk::upper_limits(arm);
  std::mt19937_64 rng(9);
  int inside = 0, outside = 0;
  for (int i = 0; i < 6000; ++i) {
    Joints mu;
    for (int j = 0; j < 6; ++j) mu[j] = std::uniform_real_distribution<double>(lower[j], upper[j])(rng);
    const double most = most_measured_pull(arm, mu);
    if (std::abs(most - kMaxPull) < 1e-9) continue;  // on the boundary: either answer is right
    const bool feasible = most < kMaxPull;
    EXPECT_EQ(mk::within_limits(arm, mu), feasible) << "largest measured pull " << most;
    (feasible ? inside : outside) += 1;
    if (!feasible) {
      Joints projected = mu;
      mk::project_to_limits(arm, projected);
      EXPECT_TRUE(mk::within_limits(arm, projected));
      EXPECT_LT(most_measured_pull(arm, projected), kMaxPull + 1e-12);
      EXPECT_TRUE((projected.array() >= lower.array() - 1e-15).all() &&
                  (projected.array() <= upper.array() + 1e-15).all());
    } else {
      Joints kept = mu;
      mk::project_to_limits(arm, kept);
      EXPECT_TRUE(kept == mu) << "a feasible point projects onto itself, to the bit";
    }
  }
  EXPECT_GT(inside, 100);  // the set is 1/36 of its bounding box here: both in numbers
  EXPECT_GT(outside, 100);
}

TEST(RoutedLimits, TheBoundingBoxHoldsTheSetAndTouchesIt) {
  const Routed arm(ceiling_chain(), mk::RoutedLimits::section_pulls);
  const Joints upper = mk::upper_limits(arm), lower = mk::lower_limits(arm);
  std::mt19937_64 rng(10);
  for (int i = 0; i < 4000; ++i) {
    Joints mu = random_motors(rng, 2 * upper.maxCoeff());
    mk::project_to_limits(arm, mu);
    EXPECT_TRUE((mu.array() <= upper.array() + 1e-15).all() && (mu.array() >= lower.array() - 1e-15).all());
  }
  // Every section pulled its most the same way: each motor at its upper bound, each pull at max_pull.
  Joints far;
  far << 1, 1, 2, 2, 3, 3;
  mk::project_to_limits(arm, far);
  EXPECT_LT((far - upper).cwiseAbs().maxCoeff(), 1e-15);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(measured_pull(arm, far, k), kMaxPull, 1e-12);
  EXPECT_NEAR(upper.maxCoeff(), 3 * kMaxPull, 1e-15);  // the third section's motors travel through three sections
}

TEST(RoutedLimits, PositionAndPoseIKAnswerWithinTheSectionPulls) {
  const Chain chain = ceiling_chain();
  const Routed arm(chain, mk::RoutedLimits::section_pulls);
  std::mt19937_64 rng(11);
  int converged = 0, pose_converged = 0;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Isometry3d target = reachable_pose(chain, rng);
    const auto r = mk::solve_position(arm, Eigen::Vector3d(target.translation()), arm.zero_joints());
    EXPECT_TRUE(mk::within_limits(arm, r.q));
    EXPECT_LT(most_measured_pull(arm, r.q), kMaxPull + 1e-12);
    if (r.ok()) {
      ++converged;
      EXPECT_LT((mk::pose(arm, r.q, 3.0).translation() - target.translation()).norm(), 2e-9);
    }
    const auto p = mk::solve_pose(arm, target, arm.zero_joints());
    EXPECT_LT(most_measured_pull(arm, p.q), kMaxPull + 1e-12);
    if (p.ok()) {
      ++pose_converged;
      const Eigen::Isometry3d reached = mk::pose(arm, p.q, 3.0);
      EXPECT_LT((reached.translation() - target.translation()).norm(), 2e-7);
      EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle(), 2e-6);
    }
  }
  EXPECT_GE(converged, 39);
  EXPECT_GE(pose_converged, 38);
}

TEST(RoutedLimits, LeastEffortIKAnswersWithinTheSectionPulls) {
  const Chain chain = ceiling_chain();
  const Routed arm(chain, mk::RoutedLimits::section_pulls);
  mk::ArmDynamics<Chain>::PhysicsList physics;
  for (int k = 0; k < 3; ++k) {
    physics[k] = mk::SectionPhysics<double, 2>{}.with_mass(0.04).with_disc_inertia(0.015).with_bending_stiffness(0.02);
  }
  const mk::ArmDynamics<Chain> dyn(chain, physics);
  std::mt19937_64 rng(12);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d target = reachable_pose(chain, rng).translation();
    const auto plain = mk::solve_position(arm, target, arm.zero_joints());
    const auto least = mk::solve_position_least_effort(dyn, arm, target, arm.zero_joints());
    ASSERT_TRUE(least.ok()) << least.detail;
    EXPECT_LT(most_measured_pull(arm, least.q), kMaxPull + 1e-12);
    EXPECT_LT((mk::pose(arm, least.q, 3.0).translation() - target).norm(), 2e-9);
    if (plain.ok()) {
      EXPECT_LE(mk::holding_effort(dyn, arm, least.q), mk::holding_effort(dyn, arm, plain.q) + 1e-9);
    }
  }
}

TEST(RoutedLimits, TheModelAccuracyCheckSeesOnlyTheBendsTheLimitsAllow) {
  // Inside the motor box the third section's own pulls reach twice max_pull (its motors' travel less
  // the second section's), bends of 203 degrees; its own pulls allow sqrt(2) max_pull / r = 101.3.
  const double most = std::sqrt(2.0) * kMaxPull / kRadius * 180 / EIGEN_PI;
  const auto travel = mk::model_accuracy(Routed(ceiling_chain()), 7);
  const auto pulls = mk::model_accuracy(Routed(ceiling_chain(), mk::RoutedLimits::section_pulls), 7);
  EXPECT_GT(travel[2].max_bend_degrees, 1.9 * most);
  for (const auto& section : pulls) EXPECT_LE(section.max_bend_degrees, most + 1e-9);
  EXPECT_GT(pulls[2].max_bend_degrees, most - 1e-9);
}
