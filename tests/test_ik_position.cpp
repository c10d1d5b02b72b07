// Position IK: cold-start success on random reachable targets, the paper's tracking problems
// (section 5.3), unreachable targets, invalid input, determinism.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "modalkin/paper/scenarios.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

struct Rate {
  int converged = 0, total = 0, outside_limits = 0;
  double worst = 0;
  double percent() const { return 100.0 * converged / total; }
};

// 1000 seeded targets: forward kinematics of random q in limits, solved from `start` (q = 0, or random).
template <class Model>
Rate cold_start_rate(bool random_start, int targets = 1000) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  std::mt19937_64 rng(2015);
  Rate rate;
  for (int n = 0; n < targets; ++n) {
    const auto q_true = mk::test::random_joints(arm, rng);
    const auto start = random_start ? mk::test::random_joints(arm, rng) : arm.zero_joints();
    typename decltype(arm)::Transform T;
    if (mk::try_pose(arm, q_true, 3.0, T) != mk::Status::ok || !T.translation().allFinite()) {
      mk::try_pose(exact, q_true, 3.0, T);  // the CP model at a straight section: use the exact target
    }
    const auto r = mk::solve_position(arm, Eigen::Vector3d(T.translation()), start);
    ++rate.total;
    rate.outside_limits += mk::within_limits(arm, r.q) ? 0 : 1;
    // Success is judged on the model's own forward kinematics at the returned q (computed here), and
    // a converged status must be true by it.
    const Eigen::Vector3d target = T.translation();
    if (mk::test::reached_position(arm, r, target, 1e-6)) ++rate.converged;
    if (r.ok()) {
      EXPECT_LE(mk::test::miss(arm, r.q, target, Eigen::Matrix3d::Identity()).position, 1e-9 * (1 + 1e-9));
    }
    rate.worst = std::max(rate.worst, double(r.position_error));
  }
  return rate;
}

TEST(PositionIk, ColdStartOnRandomReachableTargets) {
  std::printf("cold-start position IK, 1000 seeded reachable targets, tolerance 1e-6 m:\n");
  for (bool random_start : {false, true}) {
    const Rate exact = cold_start_rate<mk::Exact>(random_start);
    const Rate modal = cold_start_rate<mk::Modal<11>>(random_start);
    const Rate cp = cold_start_rate<mk::CurveParametric>(random_start);
    std::printf("  from %-8s exact %.1f %%, msf11 %.1f %%, cp %.1f %%\n", random_start ? "random q" : "q = 0",
                exact.percent(), modal.percent(), cp.percent());
    EXPECT_GE(exact.percent(), 99.5);
    EXPECT_GE(modal.percent(), 99.5);
    EXPECT_EQ(exact.outside_limits + modal.outside_limits + cp.outside_limits, 0);
  }
}

template <class Model>
Rate track(Eigen::Vector3d (*trajectory)(double), mk::PositionOptions options = {}) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  std::mt19937_64 rng(18);  // the paper starts from a random point (Figure 18's first peak)
  typename decltype(arm)::Joints q = mk::test::random_joints(arm, rng);
  Rate rate;
  for (double t : mk::paper::samples(100)) {
    const Eigen::Vector3d target = trajectory(t);
    const auto r = mk::solve_position(arm, target, q, options);
    ++rate.total;
    rate.outside_limits += mk::within_limits(arm, r.q) ? 0 : 1;
    // A point counts when the solver says so and the true (exact) arm is there too.
    const double true_error = (mk::tip_pose(exact, r.q).translation() - target).norm();
    if (r.status == mk::SolveStatus::converged && true_error <= 1e-6 + 1e-9) ++rate.converged;
    rate.worst = std::max(rate.worst, double(r.position_error));
    q = r.q;  // warm start from the previous point
  }
  return rate;
}

TEST(PositionIk, TracksTheSpiralAndTheArcOfSection53) {
  for (const auto& [name, trajectory] :
       {std::pair{"spiral", &mk::paper::spiral_point}, std::pair{"arc", &mk::paper::arc_point}}) {
    const Rate modal_full = track<mk::ModalFull>(trajectory);
    const Rate exact = track<mk::Exact>(trajectory);
    const Rate cp = track<mk::CurveParametric>(trajectory);
    mk::PositionOptions paper;
    paper.method = mk::PositionMethod::pseudo_inverse;
    paper.restarts = 0;
    const Rate cp_paper = track<mk::CurveParametric>(trajectory, paper);
    // Modal<11> is judged against its own model: its truncation (about 4 mm at the tip, section 4.2)
    // keeps it from the exact arm's 1e-6 m.
    const auto modal11 = mk::paper::prototype_arm<double, mk::Modal<11>>();
    int modal11_ok = 0;
    std::mt19937_64 rng(18);
    decltype(modal11)::Joints q = mk::test::random_joints(modal11, rng);
    for (double t : mk::paper::samples(100)) {
      const auto r = mk::solve_position(modal11, trajectory(t), q);
      modal11_ok += mk::test::reached_position(modal11, r, trajectory(t), 1e-6) ? 1 : 0;
      EXPECT_TRUE(mk::within_limits(modal11, r.q));
      q = r.q;
    }
    std::printf(
        "%s, 100 points, warm-started: msf11 %d %%, msf%d %.0f %%, exact %.0f %%, cp %.0f %% "
        "(cp, paper's pseudo-inverse %.0f %%; paper: msf 98 %%, cp 55 %%)\n",
        name, modal11_ok, mk::generated::msf_full_precision_order, modal_full.percent(), exact.percent(), cp.percent(),
        cp_paper.percent());
    EXPECT_EQ(modal11_ok, 100);
    EXPECT_EQ(modal_full.converged, 100);
    EXPECT_EQ(exact.converged, 100);
    EXPECT_EQ(exact.outside_limits + modal_full.outside_limits + cp.outside_limits + cp_paper.outside_limits, 0);
  }
}

TEST(PositionIk, UnreachableTargetsGiveTheClosestRealizablePose) {
  const auto arm = mk::paper::prototype_arm<double, mk::Exact>();
  // Beyond the fully extended arm: the closest realizable point is the straight tip at 0.63 m.
  const auto r = mk::solve_position(arm, Eigen::Vector3d(0, 0, 0.7), arm.zero_joints());
  EXPECT_EQ(r.status, mk::SolveStatus::unreachable);
  EXPECT_TRUE(mk::within_limits(arm, r.q));
  EXPECT_NEAR(r.position_error, 0.07, 1e-6);
  EXPECT_LT((r.q - mk::upper_limits(arm)).cwiseAbs().maxCoeff(), 1e-4);
  // Far out to the side.
  const auto far = mk::solve_position(arm, Eigen::Vector3d(1.0, 0.2, 0.1), arm.zero_joints());
  EXPECT_EQ(far.status, mk::SolveStatus::unreachable);
  EXPECT_TRUE(mk::within_limits(arm, far.q));
  EXPECT_NEAR(far.position_error, (mk::tip_pose(arm, far.q).translation() - Eigen::Vector3d(1.0, 0.2, 0.1)).norm(),
              1e-12);
  // No realizable q among many random ones comes closer than the returned one.
  std::mt19937_64 rng(41);
  for (int n = 0; n < 20000; ++n) {
    const auto q = mk::test::random_joints(arm, rng);
    EXPECT_GE((mk::tip_pose(arm, q).translation() - Eigen::Vector3d(1.0, 0.2, 0.1)).norm(), far.position_error - 1e-9);
  }
}

TEST(PositionIk, InvalidInputIsReportedAtOnce) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  using Joints = decltype(arm)::Joints;
  const auto nan = std::nan("");
  auto r = mk::solve_position(arm, Eigen::Vector3d(nan, 0, 0.4), arm.zero_joints());
  EXPECT_EQ(r.status, mk::SolveStatus::invalid_input);
  EXPECT_EQ(r.iterations, 0);
  Joints q0 = Joints::Constant(0.03);
  q0[2] = INFINITY;
  r = mk::solve_position(arm, Eigen::Vector3d(0, 0, 0.5), q0);
  EXPECT_EQ(r.status, mk::SolveStatus::invalid_input);
  EXPECT_TRUE(mk::within_limits(arm, r.q));
  mk::PositionOptions bad;
  bad.tolerance = -1;
  EXPECT_EQ(mk::solve_position(arm, Eigen::Vector3d(0, 0, 0.5), arm.zero_joints(), bad).status,
            mk::SolveStatus::invalid_input);
  const auto dynamic = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(3);
  const auto rd = mk::solve_position(dynamic, Eigen::Vector3d(0, 0, 0.5), Eigen::VectorXd::Zero(5));
  EXPECT_EQ(rd.status, mk::SolveStatus::invalid_input);
  EXPECT_EQ(rd.q.size(), 9);
  // A start outside the limits is clamped, not rejected.
  const auto rc = mk::solve_position(arm, Eigen::Vector3d(0.1, 0.1, 0.4), Joints::Constant(0.5));
  EXPECT_EQ(rc.status, mk::SolveStatus::converged);
}

TEST(PositionIk, DeterministicAndWorksOnRuntimeSectionCounts) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const auto dynamic = mk::paper::prototype_arm_dynamic<double, mk::Modal<11>>(3);
  const Eigen::Vector3d target(0.2, -0.1, 0.35);
  const auto a = mk::solve_position(arm, target, arm.zero_joints());
  const auto b = mk::solve_position(arm, target, arm.zero_joints());
  const auto c = mk::solve_position(dynamic, target, Eigen::VectorXd::Zero(9));
  EXPECT_EQ(a.status, mk::SolveStatus::converged);
  EXPECT_EQ(a.q, b.q);
  EXPECT_LT((Eigen::VectorXd(a.q) - c.q).cwiseAbs().maxCoeff(), 1e-12);  // other Eigen kernels, same steps
  EXPECT_EQ(a.iterations, c.iterations);
}

}  // namespace
