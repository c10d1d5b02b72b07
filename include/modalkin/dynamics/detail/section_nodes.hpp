#pragma once
// One point of a section as the dynamics sees it (docs/dynamics.md): its 4 x 4 transform H in the
// section's base frame, dH/dq_m for the section's joints, and, given the joint velocities, H_dot and
// the velocity part of H_ddot (sum over m, n of d2H/dq_m dq_n v_m v_n), both exact: the model's first
// derivatives evaluated in dual numbers along v (core/dual.hpp) carry their own time derivatives.

#include <array>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/core/dual.hpp"
#include "modalkin/core/section_elements.hpp"
#include "modalkin/dynamics/arm_dynamics.hpp"

namespace modalkin::detail {

template <class Scalar, int Dof>
struct SectionNode {
  using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;
  Matrix4 H, H_dot, H_ddot;  // H_ddot: the velocity part only
  std::array<Matrix4, Dof> dH;
};

// The 4 x 4 matrix of nine elements (or of their derivatives, last = 0), via get(i).
template <class Scalar, class Get>
Eigen::Matrix<Scalar, 4, 4> frame_of_elements(Get&& get, const Scalar& last) noexcept {
  Eigen::Matrix<Scalar, 4, 4> T;
  T(0, 0) = get(kR11), T(0, 1) = get(kR12), T(0, 2) = get(kR13), T(0, 3) = get(kPx);
  T(1, 0) = get(kR12), T(1, 1) = get(kR22), T(1, 2) = get(kR23), T(1, 3) = get(kPy);
  T(2, 0) = -get(kR13), T(2, 1) = -get(kR23), T(2, 2) = get(kR33), T(2, 3) = get(kPz);
  T(3, 0) = T(3, 1) = T(3, 2) = Scalar(0);
  T(3, 3) = last;
  return T;
}

// Section k at local xi: H and dH always, H_dot and H_ddot only when v is given.
template <class A>
void section_node(const ArmDynamics<A>& dynamics, int k, const typename A::SectionJoints& qk,
                  const typename A::SectionJoints* vk, const typename A::Scalar& xi,
                  SectionNode<typename A::Scalar, A::kDof>& node) noexcept {
  using Scalar = typename A::Scalar;
  using Kind = typename A::Kind;
  using Model = typename A::Model;
  constexpr int kDof = A::kDof;
  const Scalar one(1), zero(0);
  const auto& map = dynamics.arm().configuration_map(k);
  ElementVector<Scalar> e;
  ElementPartials<Scalar, kDof> de;
  Model::evaluate(Kind::configuration(map, qk), xi, e, Kind::configuration_jacobian(map, qk), de);
  node.H = frame_of_elements<Scalar>([&](int i) { return e[i]; }, one);
  for (int m = 0; m < kDof; ++m) node.dH[m] = frame_of_elements<Scalar>([&](int i) { return de(i, m); }, zero);
  if (vk == nullptr) return;
  // Along v alone: one column of partials in dual numbers, whose value is H_dot and whose derivative
  // is H_ddot's velocity part (a third of the work of all three columns in duals).
  using D = Dual<Scalar>;
  Eigen::Matrix<D, kDof, 1> q;
  for (int m = 0; m < kDof; ++m) q[m] = D(qk[m], (*vk)[m]);
  const auto& dual_map = dynamics.dual_map(k);
  const ConfigurationJacobian<D, kDof> dc = Kind::configuration_jacobian(dual_map, q);
  ConfigurationJacobian<D, 1> along = ConfigurationJacobian<D, 1>::Zero();
  for (int m = 0; m < kDof; ++m) along += dc.col(m) * D((*vk)[m]);
  ElementVector<D> e_dual;
  ElementPartials<D, 1> de_dual;
  Model::evaluate(Kind::configuration(dual_map, q), D(xi), e_dual, along, de_dual);
  node.H_dot = frame_of_elements<Scalar>([&](int i) { return de_dual(i, 0).v; }, zero);
  node.H_ddot = frame_of_elements<Scalar>([&](int i) { return de_dual(i, 0).d; }, zero);
}

}  // namespace modalkin::detail
