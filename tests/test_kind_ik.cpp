// Inverse kinematics on the configuration-space kinds: cold-start success on 1000 seeded random
// reachable targets for 2- and 3-section arms, extensible and inextensible, bending up to 90 degrees
// per section; every returned q inside the kind's feasible set (a disk of bending, not a box), judged
// here from the section parameters. Success is judged by the forward kinematics at the returned q.
// The times printed are for the record (docs, issue notes), never asserted; the solvers run with
// no wall-time limit, so the counts do not depend on the machine's load.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "modalkin/ik/pose.hpp"
#include "test_support.hpp"
#include "untimed.hpp"

namespace mk = modalkin;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTargets = 1000;

template <class Arm>
Arm bending_arm(const typename Arm::Section& section) {
  typename Arm::SectionList sections;
  typename Arm::OffsetList offsets;
  for (int k = 0; k < Arm::kSections; ++k) {
    sections[k] = section;
    offsets[k] = Eigen::Isometry3d::Identity();
    offsets[k].linear() = Eigen::AngleAxisd(kPi / 3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return Arm(sections, offsets);
}

struct Tally {
  int solved = 0;
  double total_us = 0, worst_us = 0;
  void add(bool ok, double us) {
    solved += ok;
    total_us += us;
    worst_us = std::max(worst_us, us);
  }
};

// The feasible set of a configuration-space section, from its parameters (not the arm's within_limits):
// |b| <= max_bend and s within [min_length, max_length] for each section (q = bx, by[, s]).
template <class Arm>
bool feasible(const Arm& arm, const typename Arm::Joints& q, double max_bend, double min_length, double max_length) {
  const int per = arm.num_joints() / arm.num_sections();
  for (int k = 0; k < arm.num_sections(); ++k) {
    const double bx = q[per * k], by = q[per * k + 1];
    if (!(std::hypot(bx, by) <= max_bend * (1 + 1e-12))) return false;
    if (per == 3 && !(q[per * k + 2] >= min_length && q[per * k + 2] <= max_length)) return false;
  }
  return true;
}

template <class Arm>
void expect_solves(const Arm& arm, const char* name, double max_bend, double min_length, double max_length) {
  std::mt19937_64 rng(2024 + Arm::kSections);
  Tally position, pose;
  for (int n = 0; n < kTargets; ++n) {
    const typename Arm::Joints q_true = mk::test::random_feasible(arm, rng);
    const auto target = mk::tip_pose(arm, q_true);
    const auto started = std::chrono::steady_clock::now();
    const Eigen::Vector3d p_target = target.translation();
    const Eigen::Matrix3d R_target = target.linear();
    const auto p = mk::solve_position(arm, p_target, arm.zero_joints());
    const auto middle = std::chrono::steady_clock::now();
    const auto r = mk::solve_pose(arm, target, arm.zero_joints(), mk::test::untimed());
    const auto done = std::chrono::steady_clock::now();
    ASSERT_TRUE(feasible(arm, p.q, max_bend, min_length, max_length)) << name << " position q = " << p.q.transpose();
    ASSERT_TRUE(feasible(arm, r.q, max_bend, min_length, max_length)) << name << " pose q = " << r.q.transpose();
    mk::test::expect_converged_is_true(arm, r, p_target, R_target);
    if (p.ok()) {
      EXPECT_LE(mk::test::miss(arm, p.q, p_target, R_target).position, 1e-9 * (1 + 1e-9));
    }
    position.add(mk::test::reached_position(arm, p, p_target, 1e-6),
                 std::chrono::duration<double, std::micro>(middle - started).count());
    pose.add(mk::test::reached(arm, r, p_target, R_target, 1e-6, 1e-5),
             std::chrono::duration<double, std::micro>(done - middle).count());
  }
  std::printf("%-34s position %4d/%d (mean %6.1f us, worst %7.1f us)  pose %4d/%d (mean %6.1f us, worst %7.1f us)\n",
              name, position.solved, kTargets, position.total_us / kTargets, position.worst_us, pose.solved, kTargets,
              pose.total_us / kTargets, pose.worst_us);
  EXPECT_GE(position.solved, 995) << name;
  EXPECT_GE(pose.solved, 990) << name;
}

const auto kExtensible = mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.10, 0.14);
const auto kInextensible = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);

TEST(KindIk, ExtensibleBendingTwoSections) {
  expect_solves(bending_arm<mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>>(kExtensible),
                "extensible_bending x2 / msf11", kPi / 2, 0.10, 0.14);
}
TEST(KindIk, ExtensibleBendingThreeSections) {
  expect_solves(bending_arm<mk::Arm<double, 3, mk::Modal<11>, mk::ExtensibleBending>>(kExtensible),
                "extensible_bending x3 / msf11", kPi / 2, 0.10, 0.14);
}
TEST(KindIk, InextensibleBendingTwoSections) {
  expect_solves(bending_arm<mk::Arm<double, 2, mk::Modal<11>, mk::InextensibleBending>>(kInextensible),
                "inextensible_bending x2 / msf11", kPi / 2, 0.12, 0.12);
}
TEST(KindIk, InextensibleBendingThreeSections) {
  expect_solves(bending_arm<mk::Arm<double, 3, mk::Modal<11>, mk::InextensibleBending>>(kInextensible),
                "inextensible_bending x3 / msf11", kPi / 2, 0.12, 0.12);
}

// Sections that differ in kind, described in configuration space (docs/kinds_and_models.md): a fixed-length section is
// an extensible one with min_length == max_length, and the solvers hold its length.
TEST(KindIk, AFixedLengthSectionAmongExtensibleOnesKeepsItsLength) {
  using Arm = mk::Arm<double, 2, mk::Modal<11>, mk::ExtensibleBending>;
  const auto fixed = mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.12, 0.12);
  const Arm arm({fixed, kExtensible});
  std::mt19937_64 rng(9);
  for (int n = 0; n < 100; ++n) {
    const Arm::Joints q = mk::test::random_feasible(arm, rng);
    ASSERT_EQ(q[2], 0.12);
    const auto target = mk::tip_pose(arm, q);
    const auto p = mk::solve_position(arm, Eigen::Vector3d(target.translation()), arm.zero_joints());
    EXPECT_TRUE(mk::test::reached_position(arm, p, target.translation(), 1e-9 * (1 + 1e-9)));
    EXPECT_EQ(p.status, mk::SolveStatus::converged);
    EXPECT_EQ(p.q[2], 0.12);
    const auto r = mk::solve_pose(arm, target, arm.zero_joints(), mk::test::untimed());
    EXPECT_TRUE(mk::test::reached(arm, r, target.translation(), target.linear(), 1e-7 * (1 + 1e-9), 1e-6 * 1.05));
    EXPECT_EQ(r.status, mk::SolveStatus::converged);
    EXPECT_EQ(r.q[2], 0.12);
  }
}

// Targets beyond the disk: the solvers return the closest point they find, on the disk, as unreachable.
TEST(KindIk, TargetsBeyondTheBendingDiskGiveAFeasibleClosestPoint) {
  const auto arm = bending_arm<mk::Arm<double, 2, mk::Exact, mk::InextensibleBending>>(kInextensible);
  const auto wide = bending_arm<mk::Arm<double, 2, mk::Exact, mk::InextensibleBending>>(
      mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi));
  std::mt19937_64 rng(5);
  int beyond = 0;
  for (int n = 0; n < 200; ++n) {
    const auto q_wide = mk::test::random_feasible(wide, rng);
    if (mk::within_limits(arm, q_wide)) continue;
    const auto target = mk::tip_pose(wide, q_wide);
    const auto p = mk::solve_position(arm, Eigen::Vector3d(target.translation()), arm.zero_joints());
    EXPECT_TRUE(feasible(arm, p.q, kPi / 2, 0.12, 0.12));
    const auto r = mk::solve_pose(arm, target, arm.zero_joints(), mk::test::untimed());
    EXPECT_TRUE(feasible(arm, r.q, kPi / 2, 0.12, 0.12));
    if (r.status != mk::SolveStatus::converged) {
      EXPECT_NE(r.status, mk::SolveStatus::invalid_input);
      ++beyond;
    }
  }
  EXPECT_GT(beyond, 20);
}

}  // namespace

namespace {

// Pose IK in motor space on a routed tendon arm (each section's tendons run through the proximal
// sections): targets from random feasible motor commands, judged by the forward kinematics there.
TEST(KindIk, RoutedTendonArmPoseIkInMotorSpace) {
  using Tendons = mk::Arm<double, 2, mk::Exact, mk::TendonPairs>;
  const auto t = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
  Tendons::OffsetList twist{};
  for (auto& T : twist) T = Eigen::Isometry3d(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const mk::RoutedArm<Tendons> routed(Tendons({t, t}, twist));
  std::mt19937_64 rng(71);
  int reached = 0, evaluations = 0;
  double pull = 0;
  for (int n = 0; n < 200; ++n) {
    const Tendons::Joints mu = mk::test::random_feasible(routed, rng);
    const auto target = mk::tip_pose(routed, mu);
    const auto r = mk::solve_pose(routed, target, routed.zero_joints(), mk::test::untimed());
    EXPECT_TRUE(mk::within_limits(routed, r.q));
    mk::test::expect_converged_is_true(routed, r, target.translation(), target.linear());
    reached += mk::test::reached(routed, r, target.translation(), target.linear(), 1e-6, 1e-5);
    pull += mu.norm();
    evaluations += r.iterations;
  }
  std::printf(
      "routed tendon arm, pose IK in motor space: %d/200 reached, mean |mu| %.4f m, %.1f evaluations per solve\n",
      reached, pull / 200, evaluations / 200.0);
  EXPECT_EQ(reached, 200);
}

}  // namespace
