// Seeded property test over 10^6 inputs: typical values, values at and beyond the limits, extreme
// magnitudes, denormals, points a hair from the straight pose. Forward kinematics and Jacobians are
// finite (or, past overflow, reported invalid), exact rotations orthonormal, IK statuses valid and every
// returned q within limits.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "modalkin/ik/pose.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

// One actuator value from a mixture of the cases the contract names.
double draw(std::mt19937_64& rng, double base) {
  std::uniform_int_distribution<int> kind(0, 9);
  const mk::test::Uniform u(0.0, 1.0);
  switch (kind(rng)) {
    case 0: return 0.0;                                                            // at l_min
    case 1: return 0.06;                                                           // at l_max
    case 2: return -0.05 + 0.2 * u(rng);                                           // beyond the limits
    case 3: return std::pow(10.0, -320 + 330 * u(rng)) * (u(rng) < 0.5 ? -1 : 1);  // denormals .. 1e10
    case 4: return std::numeric_limits<double>::denorm_min() * (1 + 1000 * u(rng));
    case 5: return base + 1e-12 * (u(rng) - 0.5);  // a hair from straight
    case 6: return base + 1e-9 * (u(rng) - 0.5);
    case 7: return std::pow(10.0, 300 * u(rng)) * (u(rng) < 0.5 ? -1 : 1);  // up to 1e300
    default: return 0.06 * u(rng);                                          // typical
  }
}

template <class Model>
void check_kinematics(int n, std::mt19937_64& rng, int& overflowed) {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  using Arm = std::decay_t<decltype(arm)>;
  typename Arm::Transform T;
  typename Arm::Jacobian J;
  const mk::test::Uniform uxi(0.0, 3.0);
  for (int i = 0; i < n; ++i) {
    typename Arm::Joints q;
    const double base = 0.06 * mk::test::Uniform(0, 1)(rng);
    for (int j = 0; j < 9; ++j) q[j] = draw(rng, base);
    const double xi = i % 3 == 0 ? 3.0 : uxi(rng);
    const mk::Status sp = mk::try_pose(arm, q, xi, T);
    const mk::Status sj = mk::try_jacobian(arm, q, xi, J);
    ASSERT_TRUE(sp == mk::Status::ok || sp == mk::Status::invalid_input);
    // The Jacobian has the higher powers and may overflow first; never the other way round.
    ASSERT_TRUE(sj == mk::Status::invalid_input || sp == mk::Status::ok) << q.transpose();
    if (sj != mk::Status::ok) {
      ++overflowed;
      ASSERT_GT(q.cwiseAbs().maxCoeff(), 1e3) << "only far-out q may overflow: " << q.transpose();
      if (sp != mk::Status::ok) continue;
    }
    ASSERT_TRUE(T.matrix().allFinite()) << q.transpose();
    if (sj == mk::Status::ok) {
      ASSERT_TRUE(J.allFinite()) << q.transpose();
    }
    if (q.cwiseAbs().maxCoeff() <= 0.2 && Model::name()[0] == 'e') {  // exact rotations are orthonormal
      ASSERT_LT((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(Property, MillionRandomInputsKinematics) {
  std::mt19937_64 rng(1000000);
  int overflow_modal = 0, overflow_exact = 0;
  check_kinematics<mk::Modal<11>>(500000, rng, overflow_modal);
  check_kinematics<mk::Exact>(500000, rng, overflow_exact);
  std::printf("10^6 inputs: %d (msf11) and %d (exact) overflowed and were reported invalid_input\n", overflow_modal,
              overflow_exact);
}

TEST(Property, RandomInputsSolvers) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  using Arm = std::decay_t<decltype(arm)>;
  std::mt19937_64 rng(77);
  const mk::test::Uniform u(-1.0, 1.0);
  int counts[6] = {0, 0, 0, 0, 0, 0};
  mk::PositionOptions options;
  options.restarts = 2;
  for (int i = 0; i < 20000; ++i) {
    Arm::Joints q0;
    for (int j = 0; j < 9; ++j) q0[j] = draw(rng, 0.03);
    Eigen::Vector3d target(u(rng), u(rng), u(rng));
    if (i % 7 == 0) target *= std::pow(10.0, 300 * (u(rng) + 1) / 2);  // up to 1e300 away
    if (i % 11 == 0) target[i % 3] = std::numeric_limits<double>::quiet_NaN();
    const auto r = mk::solve_position(arm, target, q0, options);
    ASSERT_TRUE(mk::within_limits(arm, r.q)) << r.q.transpose();
    ASSERT_LE(static_cast<int>(r.status), 5);
    ++counts[static_cast<int>(r.status)];
    if (r.status != mk::SolveStatus::invalid_input) {
      ASSERT_TRUE(std::isfinite(r.position_error));
      ASSERT_TRUE(q0.allFinite() && target.allFinite());
    }
  }
  std::printf(
      "position IK on 20000 random inputs: converged %d, iteration limit %d, unreachable %d, search exhausted %d, "
      "invalid %d\n",
      counts[0], counts[1], counts[3], counts[5], counts[4]);
  for (int i = 0; i < 300; ++i) {
    Arm::Joints q0;
    for (int j = 0; j < 9; ++j) q0[j] = draw(rng, 0.03);
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    mk::PoseOptions po;  // bounded by evaluations, not by the clock: every run takes the same path
    po.max_time = INFINITY;
    po.max_evaluations = 60;
    po.restarts = 2;
    const auto r = mk::solve_pose(arm, p, R, q0, po);
    ASSERT_TRUE(mk::within_limits(arm, r.q));
    ASSERT_TRUE(std::isfinite(r.position_error) && std::isfinite(r.orientation_error));
  }
}

}  // namespace
