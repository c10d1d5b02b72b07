// ZXZ Euler angles (eq. 14) and back, including the straight arm (beta = 0) and beta = pi.
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace mk = modalkin;

TEST(EulerZxz, RoundTripAwayFromTheSingularity) {
  std::mt19937_64 rng(21);
  const mk::test::Uniform angle(-EIGEN_PI, EIGEN_PI), beta(0.01, EIGEN_PI - 0.01);
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Vector3d a(angle(rng), beta(rng), angle(rng));
    const Eigen::Matrix3d R = mk::rotation_from_zxz(a);
    const Eigen::Vector3d back = mk::zxz_from_rotation(R);
    // alpha and gamma are conditioned as 1 / sin(beta): eps / sin(0.01) ~ 2e-14 at the least.
    EXPECT_LT((back - a).cwiseAbs().maxCoeff(), 1e-15 / std::sin(a[1]) * 10 + 1e-15) << a.transpose();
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
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const auto a = mk::zxz_from_rotation(mk::tip_pose(arm, decltype(arm)::Joints::Constant(0.03)).linear());
  EXPECT_TRUE(a.allFinite());
  EXPECT_NEAR(a[1], 0.0, 1e-12);
}

// R = Rz(alpha) Rx(beta) Rz(gamma) multiplied out by hand (eq. 14's matrix), and the angles read back
// from it by zxz_from_rotation, in every quadrant of alpha and gamma.
TEST(EulerZxz, MatchesEquation14AsPrinted) {
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(0.3, 1.1, -0.7), Eigen::Vector3d(-2.9, 0.2, 2.5),
                                   Eigen::Vector3d(1.9, 2.8, -1.6), Eigen::Vector3d(-0.4, 1.6, 3.0)}) {
    const double ca = std::cos(a[0]), sa = std::sin(a[0]), cb = std::cos(a[1]), sb = std::sin(a[1]);
    const double cg = std::cos(a[2]), sg = std::sin(a[2]);
    Eigen::Matrix3d printed;
    printed << ca * cg - sa * cb * sg, -ca * sg - sa * cb * cg, sa * sb, sa * cg + ca * cb * sg,
        -sa * sg + ca * cb * cg, -ca * sb, sb * sg, sb * cg, cb;
    EXPECT_LT((mk::rotation_from_zxz(a) - printed).cwiseAbs().maxCoeff(), 1e-15) << a.transpose();
    EXPECT_LT((mk::zxz_from_rotation(printed) - a).cwiseAbs().maxCoeff(), 1e-14) << a.transpose();
  }
}
