#pragma once
// Independent Jacobians of any arm (or RoutedArm) to check the library's against: central differences
// of its forward kinematics, and Eigen's AutoDiff through the arm cast to a dual-number scalar.
// Both give the spatial velocity: v = dp/dq on top, w = vee(dR/dq R^T) below.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "modalkin/kinematics/kinematics.hpp"

namespace modalkin::test {

template <class Arm>
typename Arm::Jacobian central_differences(const Arm& arm, const typename Arm::Joints& q, double xi, double h) {
  typename Arm::Jacobian J(6, arm.num_joints());
  const Eigen::Matrix3d R = modalkin::pose(arm, q, xi).linear();
  for (int j = 0; j < arm.num_joints(); ++j) {
    auto qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const auto Tp = modalkin::pose(arm, qp, xi), Tm = modalkin::pose(arm, qm, xi);
    J.col(j).template head<3>() = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::Matrix3d W = (Tp.linear() - Tm.linear()) / (2 * h) * R.transpose();
    J.col(j).template tail<3>() = 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
  }
  return J;
}

// Fixed-size derivatives (Derivatives >= the arm's joint count), so that constants carry zero
// derivatives of the right size; one size per test file, so that each model is instantiated once.
template <int Derivatives, class Arm>
typename Arm::Jacobian autodiff_jacobian(const Arm& arm, const typename Arm::Joints& q, double xi) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, Derivatives, 1>>;
  const auto arm_ad = arm.template cast<AD>();
  typename decltype(arm_ad)::Joints q_ad(arm.num_joints());
  for (int j = 0; j < arm.num_joints(); ++j) q_ad[j] = AD(q[j], Derivatives, j);
  const auto T = modalkin::pose(arm_ad, q_ad, AD(xi));
  typename Arm::Jacobian J(6, arm.num_joints());
  Eigen::Matrix3d R, dR;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = T.linear()(r, c).value();
  for (int j = 0; j < arm.num_joints(); ++j) {
    for (int r = 0; r < 3; ++r) {
      J(r, j) = T.translation()[r].derivatives()[j];
      for (int c = 0; c < 3; ++c) dR(r, c) = T.linear()(r, c).derivatives()[j];
    }
    const Eigen::Matrix3d W = dR * R.transpose();
    J.col(j).template tail<3>() = 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
  }
  return J;
}

}  // namespace modalkin::test
