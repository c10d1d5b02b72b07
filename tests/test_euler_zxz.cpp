// ZXZ Euler angles (eq. 14) and back, including the straight arm (beta = 0) and beta = pi.
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace mk = modalkin;

TEST(EulerZxz, RoundTripAwayFromTheSingularity) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> angle(-EIGEN_PI, EIGEN_PI), beta(0.01, EIGEN_PI - 0.01);
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Vector3d a(angle(rng), beta(rng), angle(rng));
    const Eigen::Matrix3d R = mk::rotation_from_zxz(a);
    const Eigen::Vector3d back = mk::zxz_from_rotation(R);
    EXPECT_LT((back - a).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((mk::rotation_from_zxz(back) - R).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(EulerZxz, StraightArmAndHalfTurnGiveFiniteAnglesOfTheSameRotation) {
  for (double beta : {0.0, double(EIGEN_PI)}) {
    for (double sum : {-2.0, 0.0, 0.5, 3.0}) {
      const Eigen::Matrix3d R = mk::rotation_from_zxz(Eigen::Vector3d(sum, beta, 0.25));
      const Eigen::Vector3d a = mk::zxz_from_rotation(R);
      ASSERT_TRUE(a.allFinite());
      EXPECT_LT((mk::rotation_from_zxz(a) - R).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  // The arm straight: identity rotations up to the offsets, still finite.
  const auto arm = mk::prototype_arm<double, mk::Modal<11>>();
  const auto a = mk::zxz_from_rotation(arm.tip_pose(decltype(arm)::Joints::Constant(0.03)).linear());
  EXPECT_TRUE(a.allFinite());
  EXPECT_NEAR(a[1], 0.0, 1e-12);
}

TEST(EulerZxz, MatchesEquation14AsPrinted) {
  const Eigen::Vector3d a(0.3, 1.1, -0.7);
  const Eigen::Matrix3d R = mk::rotation_from_zxz(a);
  const double alpha = std::atan2(R(0, 2), -R(1, 2));
  const double beta = std::atan2(-R(1, 2) * std::cos(alpha) + R(0, 2) * std::sin(alpha), R(2, 2));
  const double gamma = std::atan2(R(2, 0), R(2, 1));
  EXPECT_NEAR(alpha, a[0], 1e-12);
  EXPECT_NEAR(beta, a[1], 1e-12);
  EXPECT_NEAR(gamma, a[2], 1e-12);
}
