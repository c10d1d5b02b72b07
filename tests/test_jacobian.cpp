// Arm Jacobians (eq. 18 and 21) of every model and of arms of 1-4 sections against central finite
// differences of the same model's forward kinematics and against Eigen's AutoDiff, at the straight
// pose, within 1e-9 of it, at l = l_max on every actuator, at random points and along the arm.
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "jacobian_checks.hpp"
#include "test_support.hpp"

namespace mk = modalkin;

namespace {

template <class Arm>
std::vector<typename Arm::Joints> check_points(const Arm& arm, std::mt19937_64& rng) {
  using Joints = typename Arm::Joints;
  std::vector<Joints> points;
  for (double l : {0.0, 0.03, 0.06}) points.push_back(Joints::Constant(arm.num_joints(), l));  // straight
  Joints near = Joints::Constant(arm.num_joints(), 0.03);
  for (int j = 0; j < arm.num_joints(); ++j) near[j] += (j % 3 == 0 ? 1e-9 : (j % 3 == 1 ? -0.5e-9 : 0.2e-9));
  points.push_back(near);                   // within 1e-9 of straight
  points.push_back(mk::upper_limits(arm));  // l = l_max everywhere
  for (int n = 0; n < 6; ++n) points.push_back(mk::test::random_joints(arm, rng));
  return points;
}

using mk::test::autodiff_jacobian;
using mk::test::central_differences;

template <class Model, int Sections>
void check_model_and_size() {
  const auto arm = mk::paper::prototype_arm<double, Model, Sections>();
  std::mt19937_64 rng(100 + Sections);
  for (const auto& q : check_points(arm, rng)) {
    for (double xi : {double(Sections), Sections - 0.5, 0.7}) {
      const auto J = mk::jacobian(arm, q, xi);
      const auto J_fd = central_differences(arm, q, xi, 1e-6);
      const double scale = J.cwiseAbs().maxCoeff();
      EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << Model::name() << " N=" << Sections << " xi=" << xi << " q=" << q.transpose();
#ifndef MODALKIN_SANITIZED  // AutoDiff through the generated MSFs takes the sanitizers' compiler ~10 min
      const auto J_ad = autodiff_jacobian<12>(arm, q, xi);
      EXPECT_LT((J - J_ad).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << Model::name() << " N=" << Sections << " xi=" << xi << " q=" << q.transpose();
#endif
    }
  }
}

template <class Model>
void check_model() {
  check_model_and_size<Model, 1>();
  check_model_and_size<Model, 2>();
  check_model_and_size<Model, 3>();
  check_model_and_size<Model, 4>();
}

TEST(Jacobian, ExactMatchesFiniteDifferencesAndAutoDiff) { check_model<mk::Exact>(); }
TEST(Jacobian, Modal11MatchesFiniteDifferencesAndAutoDiff) { check_model<mk::Modal<11>>(); }
TEST(Jacobian, Modal3MatchesFiniteDifferencesAndAutoDiff) { check_model<mk::Modal<3>>(); }
TEST(Jacobian, ModalFullMatchesFiniteDifferencesAndAutoDiff) { check_model<mk::ModalFull>(); }

// The CP Jacobian is right where the model is (away from l1 = l2 = l3) and breaks next to the
// straight pose, where the modal and exact ones stay within 1e-12 of AutoDiff.
TEST(Jacobian, CurveParametricMatchesAwayFromStraightAndFailsNearIt) {
  const auto cp = mk::paper::prototype_arm<double, mk::CurveParametric>();
  const auto exact = mk::paper::prototype_arm<double, mk::Exact>();
  std::mt19937_64 rng(31);
  for (int n = 0; n < 20; ++n) {
    const auto q = mk::test::random_joints(cp, rng);
    const auto J = mk::jacobian(cp, q, 3.0);
#ifndef MODALKIN_SANITIZED
    EXPECT_LT((J - autodiff_jacobian<12>(cp, q, 3.0)).cwiseAbs().maxCoeff(), 1e-9 * J.cwiseAbs().maxCoeff());
#endif
    EXPECT_LT((J - mk::jacobian(exact, q, 3.0)).cwiseAbs().maxCoeff(), 1e-8 * J.cwiseAbs().maxCoeff());
  }
  // 1/32 m: u of eq. (2) is exactly 0 at h = 0 on any IEEE machine (no rounding in its products), and
  // at h = 1e-12 its rounding (~1e-19 in u^2 = 1e-24) leaves no correct digit; both are certain failures.
  // At h = 1e-9 the outcome depends on the last bits of u: printed, not asserted.
  int cp_failures = 0;
  for (double h : {0.0, 1e-12, 1e-9}) {
    decltype(cp)::Joints q = decltype(cp)::Joints::Constant(0.03125);
    q[0] += h;
    q[4] -= h;
    q[8] += 0.5 * h;
    const auto J_exact = mk::jacobian(exact, q, 3.0);
    decltype(cp)::Jacobian J_cp;
    const bool cp_ok = mk::try_jacobian(cp, q, 3.0, J_cp) == mk::Status::ok && J_cp.allFinite() &&
        (J_cp - J_exact).cwiseAbs().maxCoeff() < 1e-6 * J_exact.cwiseAbs().maxCoeff();
    cp_failures += cp_ok || h > 1e-10 ? 0 : 1;
    std::printf("h = %g: CP Jacobian %s (max |J_cp - J_exact| = %.3g)\n", h, cp_ok ? "ok" : "WRONG",
                (J_cp - J_exact).cwiseAbs().maxCoeff());
    EXPECT_TRUE(J_exact.allFinite());
    const auto modal = mk::paper::prototype_arm<double, mk::ModalFull>();
    EXPECT_LT((mk::jacobian(modal, q, 3.0) - J_exact).cwiseAbs().maxCoeff(), 1e-12 * J_exact.cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(cp_failures, 2);
}

TEST(Jacobian, SectionsBeyondXiDoNotMove) {
  const auto arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  std::mt19937_64 rng(37);
  const auto q = mk::test::random_joints(arm, rng);
  const auto J = mk::jacobian(arm, q, 1.5);
  EXPECT_EQ(J.rightCols<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(J.middleCols<3>(3).cwiseAbs().maxCoeff(), 0.0);
  Eigen::Matrix<double, 6, 9> J2;
  Eigen::Isometry3d T;
  ASSERT_EQ(mk::try_jacobian(arm, q, 1.5, J2, &T), mk::Status::ok);
  EXPECT_EQ(J2, J);
  EXPECT_EQ(T.matrix(), mk::pose(arm, q, 1.5).matrix());
}

}  // namespace
