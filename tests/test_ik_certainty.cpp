// What the solvers say when they do not converge. `unreachable` only where it is shown (a target
// beyond the arm's reach or bend, arm/reach.hpp), never for a reachable target the search missed;
// every unconverged solve has a detail; position IK keeps to its time budget. The reach bound itself
// is judged against a brute-force sweep of the exact model over the feasible set.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "modalkin/ik/pose.hpp"
#include "test_support.hpp"
#include "untimed.hpp"

namespace mk = modalkin;

namespace {

constexpr double kPi = 3.14159265358979323846;

template <class Arm>
Arm turned_arm(const typename Arm::Section& section, double turn = kPi / 3) {
  typename Arm::SectionList sections;
  typename Arm::OffsetList offsets;
  for (int k = 0; k < Arm::kSections; ++k) {
    sections[k] = section;
    offsets[k] = Eigen::Isometry3d::Identity();
    offsets[k].linear() = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    offsets[k].translation() << 0.0, 0.0, 0.005;
  }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  base.translation() << 0.1, -0.05, 0.2;
  return Arm(sections, offsets, base);
}

const auto kTendon = mk::TendonPairsParametersd{}.with_length(0.12).with_radius(0.008).with_max_pull(0.012);
const auto kInextensible = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(kPi / 2);
const auto kExtensible = mk::ExtensibleBendingParametersd{}.with_max_bend(kPi / 2).with_length_range(0.10, 0.14);

// No frame of the exact model, anywhere along the arm, is farther or more turned than the bound.
template <class Arm>
void expect_bound_holds(const Arm& arm, const char* name) {
  const mk::ReachBound bound = mk::reach_bound(arm);
  ASSERT_TRUE(bound.known) << name;
  std::mt19937_64 rng(3);
  double farthest = 0, most_turned = 0;
  const auto& base = mk::chain_of(arm).base();
  for (int n = 0; n < 20000; ++n) {
    const typename Arm::Joints q = mk::test::random_feasible(arm, rng);
    const double xi = mk::test::uniform(rng, 0.0, double(arm.num_sections()));
    const auto T = mk::pose(arm, q, xi);
    farthest = std::max(farthest, (T.translation() - base.translation()).norm());
    most_turned = std::max(most_turned, mk::rotation_angle_between<double>(base.linear(), T.linear()));
  }
  EXPECT_LE(farthest, bound.distance) << name;
  EXPECT_LE(most_turned, bound.angle) << name;
  // The farthest of 20000 samples came to 0.85-0.97 of the bound (the extensors' lowest: the straight,
  // fully extended arm is rarely drawn); 0.8 leaves room for the sampling, not for a loose bound.
  EXPECT_GT(farthest, 0.8 * bound.distance) << name << ": a bound this loose shows nothing";
  std::printf("%-28s reach bound %.4f m (farthest sampled %.4f), bend bound %.3f rad (most turned %.3f)\n", name,
              bound.distance, farthest, bound.angle, most_turned);
}

TEST(ReachBound, HoldsForEveryLinearKindAndTheRoutedArm) {
  using Tendon = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
  expect_bound_holds(turned_arm<mk::Arm<double, 3, mk::Exact, mk::Extensors>>(mk::paper::prototype_section<double>()),
                     "extensors x3");
  expect_bound_holds(turned_arm<mk::Arm<double, 2, mk::Exact, mk::ExtensibleBending>>(kExtensible), "extensible x2");
  expect_bound_holds(turned_arm<mk::Arm<double, 3, mk::Exact, mk::InextensibleBending>>(kInextensible),
                     "inextensible x3");
  expect_bound_holds(turned_arm<Tendon>(kTendon), "tendon_pairs x3");
  expect_bound_holds(mk::RoutedArm<Tendon>(turned_arm<Tendon>(kTendon)), "tendon_pairs x3 routed");
}

TEST(ReachBound, IsUnknownForAKindWhoseMapIsNotLinear) {
  using Arm = mk::Arm<double, 2, mk::Exact, mk::SegmentedExtensors>;
  const auto s =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  EXPECT_FALSE(mk::reach_bound(Arm({s, s})).known);
}

// Targets beyond the reach and beyond the bend get `unreachable` with the reason, from every solver.
template <class Arm>
void expect_shown_unreachable(const Arm& arm, const char* name) {
  const mk::ReachBound bound = mk::reach_bound(arm);
  const auto& base = mk::chain_of(arm).base();
  const Eigen::Vector3d far = base * Eigen::Vector3d(0.0, 0.0, bound.distance * 1.1);
  const auto r = mk::solve_pose(arm, far, Eigen::Matrix3d(base.linear()), arm.zero_joints(), mk::test::untimed());
  EXPECT_EQ(r.status, mk::SolveStatus::unreachable) << name;
  EXPECT_NE(std::string(r.detail).find("farther"), std::string::npos) << name << ": " << r.detail;
  EXPECT_TRUE(mk::within_limits(arm, r.q)) << name;
  const auto p = mk::solve_position(arm, far, arm.zero_joints());
  EXPECT_EQ(p.status, mk::SolveStatus::unreachable) << name;
  EXPECT_NE(std::string(p.detail).find("farther"), std::string::npos) << name << ": " << p.detail;
  const auto a = mk::solve_aim(arm, far, Eigen::Vector3d::UnitZ(), arm.zero_joints(), mk::test::untimed());
  EXPECT_EQ(a.status, mk::SolveStatus::unreachable) << name;
}

TEST(Unreachable, BeyondTheReachOfEveryKind) {
  expect_shown_unreachable(
      turned_arm<mk::Arm<double, 3, mk::Modal<11>, mk::Extensors>>(mk::paper::prototype_section<double>()),
      "extensors x3 / msf11");
  expect_shown_unreachable(turned_arm<mk::Arm<double, 2, mk::Exact, mk::ExtensibleBending>>(kExtensible),
                           "extensible x2 / exact");
  expect_shown_unreachable(turned_arm<mk::Arm<double, 3, mk::Exact, mk::InextensibleBending>>(kInextensible),
                           "inextensible x3 / exact");
  using Tendon = mk::Arm<double, 2, mk::Exact, mk::TendonPairs>;
  expect_shown_unreachable(turned_arm<Tendon>(kTendon), "tendon_pairs x2 / exact");
  expect_shown_unreachable(mk::RoutedArm<Tendon>(turned_arm<Tendon>(kTendon)), "tendon_pairs x2 routed");
  expect_shown_unreachable(mk::paper::prototype_arm<double, mk::Modal<11>>(), "paper prototype");
}

// Two sections that bend at most 0.3 rad each, mounted without a turn: no feasible q turns the tip by
// 2.5 rad, wherever the target position is.
TEST(Unreachable, AnOrientationNoFeasibleQGives) {
  using Arm = mk::Arm<double, 2, mk::Exact, mk::InextensibleBending>;
  const auto stiff = mk::InextensibleBendingParametersd{}.with_length(0.12).with_max_bend(0.3);
  const Arm arm = turned_arm<Arm>(stiff, 0.0);
  const Eigen::Matrix3d R =
      Eigen::Matrix3d(arm.base().linear()) * Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d p = mk::tip_pose(arm, arm.zero_joints()).translation();
  for (const auto& r : {mk::solve_pose(arm, p, R, arm.zero_joints(), mk::test::untimed()),
                        mk::solve_orientation(arm, R, arm.zero_joints(), mk::test::untimed())}) {
    EXPECT_EQ(r.status, mk::SolveStatus::unreachable);
    EXPECT_NE(std::string(r.detail).find("bend"), std::string::npos) << r.detail;
    EXPECT_TRUE(mk::within_limits(arm, r.q));
  }
  const auto aim = mk::solve_aim(arm, p, Eigen::Vector3d(R.col(2)), arm.zero_joints(), mk::test::untimed());
  EXPECT_EQ(aim.status, mk::SolveStatus::unreachable) << aim.detail;
}

// Reachable targets with budgets too small to find them: the search says it ended, never that the
// target is unreachable, and always says why.
template <class Arm>
void expect_truthful_misses(const Arm& arm, const char* name) {
  std::mt19937_64 rng(17);
  mk::PoseOptions starved = mk::test::untimed();
  starved.restarts = 0;
  starved.lm_iterations = 2;
  starved.max_evaluations = 3;
  mk::PositionOptions hurried;
  hurried.restarts = 0;
  hurried.max_iterations = 2;
  int missed = 0;
  for (int n = 0; n < 200; ++n) {
    const auto target = mk::tip_pose(arm, mk::test::random_feasible(arm, rng));
    const auto r = mk::solve_pose(arm, target, arm.zero_joints(), starved);
    const auto p = mk::solve_position(arm, Eigen::Vector3d(target.translation()), arm.zero_joints(), hurried);
    for (const auto* s : {&r, &p}) {
      if (s->ok()) continue;
      ++missed;
      EXPECT_NE(s->status, mk::SolveStatus::unreachable) << name << ": " << s->detail;
      EXPECT_NE(s->status, mk::SolveStatus::invalid_input) << name;
      EXPECT_STRNE(s->detail, "") << name << " " << mk::to_string(s->status);
    }
  }
  EXPECT_GT(missed, 50) << name << ": the budgets were meant to be too small";
}

TEST(Unreachable, NeverSaidOfAReachableTargetTheSearchMissed) {
  using Tendon = mk::Arm<double, 3, mk::Exact, mk::TendonPairs>;
  expect_truthful_misses(mk::paper::prototype_arm<double, mk::Modal<11>>(), "paper prototype");
  expect_truthful_misses(turned_arm<mk::Arm<double, 3, mk::Exact, mk::InextensibleBending>>(kInextensible),
                         "inextensible x3");
  expect_truthful_misses(turned_arm<Tendon>(kTendon), "tendon_pairs x3");
  expect_truthful_misses(mk::RoutedArm<Tendon>(turned_arm<Tendon>(kTendon)), "tendon_pairs x3 routed");
  using Segmented = mk::Arm<double, 3, mk::Exact, mk::SegmentedExtensors>;
  const auto s =
      mk::SegmentedSectionParametersd{}.with_rest_length(0.15).with_radius(0.0125).with_limits(0, 0.06).with_segments(
          3);
  expect_truthful_misses(turned_arm<Segmented>(s), "segmented x3");
}

// A budget the solve cannot meet ends it with time_limit, the best point and a detail; without one
// the same solve runs to its end.
TEST(PositionBudget, EndsTheSolveWithTimeLimit) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  mk::PositionOptions options;
  // The first seeded point inside the reach ball that no start reaches: the slowest kind of solve.
  std::mt19937_64 rng(5);
  const double reach = mk::reach_bound(arm).distance;
  Eigen::Vector3d hard;
  mk::SolveResult<decltype(arm.zero_joints()), double> unbounded;
  do {
    hard = Eigen::Vector3d(mk::test::uniform(rng, -1, 1), mk::test::uniform(rng, -1, 1), mk::test::uniform(rng, -1, 1));
    hard *= 0.9 * reach / std::max(1.0, hard.norm());
    unbounded = mk::solve_position(arm, hard, arm.zero_joints(), options);
  } while (unbounded.ok());
  EXPECT_EQ(unbounded.status, mk::SolveStatus::search_exhausted) << unbounded.detail;
  EXPECT_STRNE(unbounded.detail, "");
  options.max_time = 1e-9;
  const auto bounded = mk::solve_position(arm, hard, arm.zero_joints(), options);
  EXPECT_EQ(bounded.status, mk::SolveStatus::time_limit);
  EXPECT_STRNE(bounded.detail, "");
  EXPECT_TRUE(mk::within_limits(arm, bounded.q));
  EXPECT_TRUE(std::isfinite(bounded.position_error));
  EXPECT_LT(bounded.iterations, unbounded.iterations);
  options.max_time = 0;
  EXPECT_EQ(mk::solve_position(arm, hard, arm.zero_joints(), options).status, mk::SolveStatus::invalid_input);
}

// The Levenberg-Marquardt's six residuals: their Jacobian against central differences of the residual
// itself, for a pose, an aim and an orientation, on a truncated model (whose R is not orthonormal) and
// an exact one, at targets up to 170 degrees away.
template <class Arm>
void expect_residual_jacobian(const Arm& arm, const char* name) {
  std::mt19937_64 rng(8);
  using Problem = mk::detail::PoseProblem<Arm>;
  for (const mk::PoseTask task : {mk::PoseTask::pose, mk::PoseTask::aim, mk::PoseTask::orientation}) {
    for (int n = 0; n < 20; ++n) {
      const auto target = mk::tip_pose(arm, mk::test::random_feasible(arm, rng));
      const typename Arm::Joints q = mk::test::random_feasible(arm, rng);
      Problem problem{arm,
                      Eigen::Vector3d(target.translation()),
                      Eigen::Matrix3d(target.linear()),
                      double(arm.num_sections()),
                      mk::JointFrame::after_offset,
                      task,
                      0.01,
                      q,
                      INFINITY,
                      0,
                      typename Arm::Jacobian(6, arm.num_joints()),
                      typename Arm::PoseDerivatives(12, arm.num_joints())};
      typename Problem::Residual r, r_plus, r_minus;
      typename Problem::ResidualJacobian Jr(6, arm.num_joints()), unused(6, arm.num_joints());
      ASSERT_TRUE(problem.residual(q, r, &Jr));
      for (int j = 0; j < arm.num_joints(); ++j) {
        const double h = 1e-7;  // truncation ~h^2 (the MSFs curve fast in the actuator lengths), rounding ~1e-16 / h
        typename Arm::Joints qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        ASSERT_TRUE(problem.residual(qp, r_plus, &unused) && problem.residual(qm, r_minus, &unused));
        const typename Problem::Residual numeric = (r_plus - r_minus) / (2 * h);
        EXPECT_LE((Jr.col(j) - numeric).norm(), 1e-6 * (1 + numeric.norm()))
            << name << " task " << int(task) << " q" << j;
      }
    }
  }
}

TEST(PoseResidual, ItsJacobianIsTheResidualsDerivative) {
  expect_residual_jacobian(mk::paper::prototype_arm<double, mk::Modal<11>>(), "prototype / msf11");
  using Tendon = mk::Arm<double, 2, mk::Exact, mk::TendonPairs>;
  expect_residual_jacobian(turned_arm<Tendon>(kTendon), "tendon_pairs / exact");
}

}  // namespace
