// Continuity through the straight pose: along lines that cross l1 = l2 = l3, forward kinematics and
// Jacobians of the modal and exact models change between neighbouring samples by no more than their
// local slope predicts (no jump where the CP model divides by zero).
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace mk = modalkin;

namespace {

template <class Model>
void sweep_through_straight() {
  const auto arm = mk::paper::prototype_arm<double, Model>();
  using Arm = std::decay_t<decltype(arm)>;
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double l : {0.0, 0.03, 0.06}) {
    for (int direction = 0; direction < 5; ++direction) {
      typename Arm::Joints d;
      for (int j = 0; j < 9; ++j) d[j] = n(rng);
      d.normalize();
      const typename Arm::Joints q0 = Arm::Joints::Constant(l);
      for (double span : {1e-3, 1e-6, 1e-9}) {
        const int steps = 200;
        const double h = 2 * span / steps;
        typename Arm::Transform T_prev = mk::tip_pose(arm, q0 - span * d);
        typename Arm::Jacobian J_prev = mk::jacobian(arm, q0 - span * d, 3.0);
        for (int k = 1; k <= steps; ++k) {
          const typename Arm::Joints q = q0 + (-span + k * h) * d;
          const auto T = mk::tip_pose(arm, q);
          const auto J = mk::jacobian(arm, q, 3.0);
          // |f(q + h d) - f(q)| <= h |J d| + O(h^2): slope from the Jacobian, a margin for curvature.
          const Eigen::Matrix<double, 6, 1> slope = J * d;
          const double dp = (T.translation() - T_prev.translation()).norm();
          ASSERT_LE(dp, h * slope.head<3>().norm() * 1.01 + 1e3 * h * h + 1e-15) << l << " " << span << " " << k;
          const double dR = (T.linear() - T_prev.linear()).norm();
          ASSERT_LE(dR, h * slope.tail<3>().norm() * 2.0 + 1e3 * h * h + 1e-15) << l << " " << span << " " << k;
          // The Jacobian itself: no jump beyond a second-derivative bound (|d2f| < 1e4 here).
          ASSERT_LE((J - J_prev).cwiseAbs().maxCoeff(), 1e4 * h + 1e-12) << l << " " << span << " " << k;
          T_prev = T;
          J_prev = J;
        }
      }
    }
  }
}

TEST(Continuity, ModalThroughTheStraightPose) { sweep_through_straight<mk::Modal<11>>(); }
TEST(Continuity, FullPrecisionThroughTheStraightPose) { sweep_through_straight<mk::ModalFull>(); }
TEST(Continuity, ExactThroughTheStraightPose) { sweep_through_straight<mk::Exact>(); }

}  // namespace
