// Pose IK with NLopt: random reachable poses, the position/orientation decoupling problems of
// section 5.4, orientation alone, unreachable and invalid targets.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "modalkin/batch/pose_solves.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/paper/scenarios.hpp"
#include "test_support.hpp"
#include "untimed.hpp"

namespace mk = modalkin;

namespace {

using ArmM = mk::Arm<double, 3, mk::Modal<11>>;

TEST(PoseIk, RandomReachablePosesColdStarted) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(2016);
  const mk::PoseOptions options = mk::test::untimed();  // 1e-7 m, 1e-6 rad, L-BFGS, 20 restarts
  int reached = 0, outside = 0, restarted = 0;
  double total_seconds = 0, worst_seconds = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const auto target = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
    const auto started = std::chrono::steady_clock::now();
    const auto r = mk::solve_pose(arm, target, arm.zero_joints(), options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    total_seconds += seconds;
    worst_seconds = std::max(worst_seconds, seconds);
    const bool ok = mk::test::reached(arm, r, target.translation(), target.linear(), 1e-6, 1e-5);
    mk::test::expect_converged_is_true(arm, r, target.translation(), target.linear());
    reached += ok ? 1 : 0;
    outside += mk::within_limits(arm, r.q) ? 0 : 1;
    restarted += r.restarts > 0 ? 1 : 0;
  }
  std::printf(
      "pose IK, %d random reachable poses from q = 0: %.1f %% within 1e-6 m and 1e-5 rad, "
      "%d needed restarts, mean %.0f us per solve, worst %.1f ms (no time limit)\n",
      n, 100.0 * reached / n, restarted, 1e6 * total_seconds / n, 1e3 * worst_seconds);
  EXPECT_GE(reached, 990);
  EXPECT_EQ(outside, 0);
}

// f of the solver's objective, for comparing a result with an independent search.
double objective(const ArmM& arm, const ArmM::Joints& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                 double weight) {
  const auto T = mk::tip_pose(arm, q);
  return (T.translation() - p).squaredNorm() + weight * weight * (T.linear() - R).squaredNorm() / 2;
}

// Independent multistart: seeded uniform starts (not the solver's Halton points), another NLopt
// algorithm (SLSQP), no restarts. Returns the best objective found.
double multistart_best(const ArmM& arm, const Eigen::Vector3d& p, const Eigen::Matrix3d& R, int starts) {
  std::mt19937_64 rng(777);
  mk::PoseOptions options = mk::test::untimed();
  options.algorithm = mk::PoseAlgorithm::slsqp;
  options.restarts = 0;
  options.max_evaluations = 300;
  double best = INFINITY;
  for (int s = 0; s < starts; ++s) {
    const auto r = mk::solve_pose(arm, p, R, mk::test::random_joints(arm, rng), options);
    best = std::min(best, objective(arm, r.q, p, R, options.orientation_weight));
  }
  return best;
}

// Section 5.4 with our reading of the frames: base frame {O}, tip frame = Theta_3 of eq. (22) with the
// three Rz(pi/3) offsets, target orientation R = Rz(alpha) Rx(beta) Rz(gamma) (eq. 14). Each point is
// either reached (1e-6 m, 1e-5 rad) or shown by an independent multistart to be no better reachable.
TEST(PoseIk, Section54LineWithFixedOrientationsAndOrientationSweep) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const mk::PoseOptions options = mk::test::untimed();
  const auto orientations = mk::paper::line_orientations();
  const int points = 20;
  for (int c = 0; c < 4; ++c) {
    int reached = 0, proven = 0;
    ArmM::Joints q = ArmM::Joints::Constant(0.03);
    for (double t : mk::paper::samples(points)) {
      const Eigen::Vector3d p = c < 3 ? mk::paper::line_point(t) : mk::paper::sweep_position();
      const Eigen::Matrix3d R =
          mk::rotation_from_zxz(c < 3 ? orientations[static_cast<std::size_t>(c)] : mk::paper::sweep_orientation(t));
      const auto r = mk::solve_pose(arm, p, R, q, options);
      EXPECT_TRUE(mk::within_limits(arm, r.q));
      if (mk::test::reached(arm, r, p, R, 1e-6, 1e-5)) {
        ++reached;
        q = r.q;  // warm start along the path
        continue;
      }
      const double ours = objective(arm, r.q, p, R, options.orientation_weight);
      const double independent = multistart_best(arm, p, R, 40);
      EXPECT_GE(independent, ours * (1 - 1e-3) - 1e-12) << "t = " << t;
      proven += independent >= ours * (1 - 1e-3) - 1e-12 ? 1 : 0;
      EXPECT_NE(r.status, mk::SolveStatus::converged);
    }
    if (c < 3) {
      const auto& a = orientations[static_cast<std::size_t>(c)];
      std::printf(
          "line, zxz = (%.3f, %.3f, %.3f): %d/%d points reached, %d/%d others confirmed closest by multistart\n", a[0],
          a[1], a[2], reached, points, proven, points - reached);
    } else {
      std::printf("orientation sweep at (0, -0.2, 0.3): %d/%d reached, %d/%d others confirmed by multistart\n", reached,
                  points, proven, points - reached);
    }
    if (c == 3) {
      EXPECT_EQ(reached, points);
    }
  }
}

TEST(PoseIk, OrientationAloneAndTargetForms) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(61);
  for (int n = 0; n < 50; ++n) {
    const auto T = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
    const auto r = mk::solve_orientation(arm, Eigen::Matrix3d(T.linear()), arm.zero_joints(), mk::test::untimed());
    EXPECT_EQ(r.status, mk::SolveStatus::converged);
    const double angle = mk::test::miss(arm, r.q, Eigen::Vector3d::Zero(), T.linear()).angle;
    EXPECT_LE(angle, 1e-6);
    EXPECT_TRUE(mk::test::orientations_agree(r.orientation_error, angle, T.linear(), mk::tip_pose(arm, r.q).linear()));
    EXPECT_EQ(r.position_error, 0.0);  // not asked for
    EXPECT_TRUE(mk::within_limits(arm, r.q));
  }
  // One target, stated three ways; each judged against the rotation the test builds itself (the
  // nearest rotation to the model's matrix: a quaternion or ZXZ angles can only state a rotation).
  const auto T = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
  const Eigen::Vector3d p = T.translation();
  const Eigen::Matrix3d R = mk::test::nearest_rotation(T.linear());
  const auto by_matrix = mk::solve_pose(arm, p, R, arm.zero_joints(), mk::test::untimed());
  const auto by_quaternion = mk::solve_pose(arm, p, Eigen::Quaterniond(R), arm.zero_joints(), mk::test::untimed());
  EXPECT_TRUE(mk::test::reached(arm, by_matrix, p, R, 1e-6, 1e-5));
  EXPECT_TRUE(mk::test::reached(arm, by_quaternion, p, R, 1e-6, 1e-5));
  EXPECT_LT((by_matrix.q - by_quaternion.q).norm(), 1e-6);
  // ZXZ angles (eq. 14) chosen here, the rotation Rz(alpha) Rx(beta) Rz(gamma) multiplied out here.
  const auto Rz = [](double a) {
    return (Eigen::Matrix3d() << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1).finished();
  };
  const auto Rx = [](double a) {
    return (Eigen::Matrix3d() << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)).finished();
  };
  const Eigen::Vector3d zxz = mk::zxz_from_rotation(R);
  const Eigen::Matrix3d by_hand = Rz(zxz[0]) * Rx(zxz[1]) * Rz(zxz[2]);
  ASSERT_LT((by_hand - R).cwiseAbs().maxCoeff(), 1e-14);
  const auto by_zxz = mk::solve_pose_zxz(arm, p, zxz, arm.zero_joints(), mk::test::untimed());
  EXPECT_TRUE(mk::test::reached(arm, by_zxz, p, by_hand, 1e-6, 1e-5)) << "zxz = " << zxz.transpose();
}

// Aim (section 5.5): the tip at a position with its z axis along a direction; judged by the angle
// between the tip's z axis and the direction, computed here.
TEST(PoseIk, AimReachesPositionAndDirection) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(62);
  int reached = 0;
  for (int n = 0; n < 100; ++n) {
    const auto T = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
    const Eigen::Vector3d p = T.translation(), direction = 2.5 * T.linear().col(2);
    const auto r = mk::solve_aim(arm, p, direction, arm.zero_joints(), mk::test::untimed());
    EXPECT_TRUE(mk::within_limits(arm, r.q));
    const auto at = mk::tip_pose(arm, r.q);
    const double position = (at.translation() - p).norm();
    const Eigen::Vector3d z = at.linear().col(2).normalized();  // a truncated model's z is not of unit length
    const double angle = 2 * std::asin(std::min(1.0, (z - direction.normalized()).norm() / 2));
    const bool ok = position <= 1e-6 && angle <= 1e-5;
    if (ok) {
      EXPECT_NEAR(r.position_error, position, 1e-12);
      EXPECT_NEAR(r.orientation_error, angle, 1e-9);
    }
    if (r.ok()) {
      EXPECT_TRUE(position <= 1e-7 && angle <= 1e-6 + 1e-12) << position << " m, " << angle << " rad";
    }
    reached += ok;
  }
  EXPECT_EQ(reached, 100);
}

TEST(PoseIk, UnreachableAndInvalidTargets) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Straight up is the only way to 0.63 m; tilted by 90 degrees it cannot be had.
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(EIGEN_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto r = mk::solve_pose(arm, Eigen::Vector3d(0, 0, 0.63), tilted, arm.zero_joints(), mk::test::untimed());
  EXPECT_NE(r.status, mk::SolveStatus::converged);
  EXPECT_NE(r.status, mk::SolveStatus::invalid_input);
  EXPECT_TRUE(mk::within_limits(arm, r.q));
  const auto m = mk::test::miss(arm, r.q, Eigen::Vector3d(0, 0, 0.63), tilted);
  EXPECT_GT(m.position + m.angle, 1e-3);
  EXPECT_NEAR(r.position_error, m.position, 1e-12);
  EXPECT_NEAR(r.orientation_error, m.angle, 1e-9 + 1e-6 * m.angle);

  const double nan = std::nan("");
  EXPECT_EQ(mk::solve_pose(arm, Eigen::Vector3d(nan, 0, 0.3), I, arm.zero_joints()).status,
            mk::SolveStatus::invalid_input);
  EXPECT_EQ(mk::solve_pose(arm, Eigen::Vector3d(0, 0, 0.3), Eigen::Matrix3d(2 * I), arm.zero_joints()).status,
            mk::SolveStatus::invalid_input);
  EXPECT_EQ(mk::solve_pose(arm, Eigen::Vector3d(0, 0, 0.3), Eigen::Quaterniond(0, 0, 0, 0), arm.zero_joints()).status,
            mk::SolveStatus::invalid_input);
  ArmM::Joints bad = ArmM::Joints::Zero();
  bad[3] = nan;
  const auto rb = mk::solve_pose(arm, Eigen::Vector3d(0, 0, 0.3), I, bad);
  EXPECT_EQ(rb.status, mk::SolveStatus::invalid_input);
  EXPECT_TRUE(mk::within_limits(arm, rb.q));
}

}  // namespace

// batch_solve_pose (batch/pose_solves.hpp): each row is the scalar solver's result, bit for bit, for
// the three tasks, one start for all rows or one per row, single-threaded and on two threads.
TEST(PoseIk, BatchRowsAreTheScalarSolves) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const mk::PoseOptions options = mk::test::untimed();
  constexpr std::size_t M = 12, n = 9;
  std::mt19937_64 rng(31);
  std::vector<double> positions(3 * M), rotations(9 * M), starts(n * M);
  for (std::size_t r = 0; r < M; ++r) {
    const Eigen::Isometry3d T = mk::tip_pose(arm, mk::test::random_joints(arm, rng));
    const Eigen::VectorXd q0 = mk::test::random_joints(arm, rng);
    for (std::size_t i = 0; i < 3; ++i) {
      positions[3 * r + i] = T.translation()[static_cast<Eigen::Index>(i)];
      for (std::size_t c = 0; c < 3; ++c)
        rotations[9 * r + 3 * i + c] = T.linear()(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c));
    }
    for (std::size_t j = 0; j < n; ++j) starts[n * r + j] = q0[static_cast<Eigen::Index>(j)];
  }
  mk::Workers workers(2);
  for (const mk::PoseTask task : {mk::PoseTask::pose, mk::PoseTask::orientation, mk::PoseTask::aim}) {
    for (const std::size_t stride : {n, std::size_t(0)}) {
      const mk::BatchArray<const double> P = mk::BatchArray<const double>::rows(positions.data(), 3);
      const mk::BatchArray<const double> R = mk::BatchArray<const double>::rows(rotations.data(), 9);
      const mk::BatchArray<const double> Q0{starts.data(), static_cast<std::ptrdiff_t>(stride), 1};
      std::vector<double> single(n * M), threaded(n * M);
      std::vector<mk::BatchSolution> s1(M), s2(M);
      const std::size_t ok1 = mk::batch_solve_pose(arm, task, P, R, M, Q0,
                                                   mk::BatchArray<double>::rows(single.data(), n), s1.data(), options);
      const std::size_t ok2 = mk::batch_solve_pose(
          workers, arm, task, P, R, M, Q0, mk::BatchArray<double>::rows(threaded.data(), n), s2.data(), options);
      EXPECT_EQ(ok1, ok2);
      EXPECT_EQ(single, threaded) << "threads change no bit";
      std::size_t converged = 0;
      for (std::size_t r = 0; r < M; ++r) {
        Eigen::Map<const Eigen::Matrix<double, 9, 1>> q0(starts.data() + stride * r);
        const Eigen::Vector3d p(positions.data() + 3 * r);
        Eigen::Matrix3d Rr;
        for (int i = 0; i < 3; ++i)
          for (int c = 0; c < 3; ++c)
            Rr(i, c) = rotations[9 * r + 3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)];
        const auto scalar = task == mk::PoseTask::pose ? mk::solve_pose(arm, p, Rr, q0, options)
            : task == mk::PoseTask::orientation        ? mk::solve_orientation(arm, Rr, q0, options)
                                                       : mk::solve_aim(arm, p, Eigen::Vector3d(Rr.col(2)), q0, options);
        for (std::size_t j = 0; j < n; ++j)
          EXPECT_EQ(single[n * r + j], scalar.q[static_cast<Eigen::Index>(j)]) << "row " << r;
        EXPECT_EQ(s1[r].status, scalar.status);
        EXPECT_EQ(s1[r].position_error, scalar.position_error);
        EXPECT_EQ(s1[r].orientation_error, scalar.orientation_error);
        EXPECT_EQ(s1[r].iterations, scalar.iterations);
        EXPECT_EQ(s1[r].restarts, scalar.restarts);
        EXPECT_EQ(s2[r].status, scalar.status);
        converged += scalar.ok() ? 1 : 0;
      }
      EXPECT_EQ(ok1, converged);
      EXPECT_GT(converged, M / 2) << "reachable targets: most converge";
    }
  }
}
