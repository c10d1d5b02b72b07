#pragma once
// What the solvers need of the feasible set beyond arm/feasible_set.hpp: the size of a step, the
// gradient through the projection, and the active set at the limits.

#include <cmath>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"

namespace modalkin::detail {

// The size of a solver step dq in metres, max_j |dq_j| * (joint j's metres per unit, kinds/kind.hpp):
// what options.max_step limits.
template <class A>
typename A::Scalar step_size(const A& arm, const typename A::Joints& dq) noexcept {
  using std::abs;
  using Scalar = typename A::Scalar;
  const auto& sections = chain_of(arm).sections();
  Scalar largest(0);
  for (int j = 0; j < arm.num_joints(); ++j) {
    const Scalar size = abs(dq[j]) * A::Kind::step_length(sections[static_cast<std::size_t>(j / A::kDof)], j % A::kDof);
    if (size > largest) largest = size;
  }
  return largest;
}

// g <- (d project / dq at x)^T g: the gradient of f(project(x)) from the gradient of f at project(x).
template <class A, class Gradient>
void pull_back_through_projection(const A& arm, const typename A::Joints& x, Gradient& g) noexcept {
  constexpr int kDof = A::kDof;
  using Scalar = typename A::Scalar;
  const auto& sections = chain_of(arm).sections();
  for (int k = 0; k < arm.num_sections(); ++k) {
    typename A::SectionJoints xk = x.template segment<kDof>(kDof * k);
    Eigen::Matrix<Scalar, kDof, kDof> D;
    A::Kind::project(sections[static_cast<std::size_t>(k)], xk, &D);
    const typename A::SectionJoints gk = D.transpose().lazyProduct(g.template segment<kDof>(kDof * k));
    g.template segment<kDof>(kDof * k) = gk;
  }
}

// The active set of a solver at a feasible q moving along `descent`: each section's columns of M
// (rows x joints, a Jacobian) are multiplied by the projector onto the directions its kind leaves
// free (an actuator held on its bound, the tangent of the bending disk).
template <class A, class Matrix>
void hold_at_limits(const A& arm, const typename A::Joints& q, const typename A::Joints& descent, Matrix& M) noexcept {
  constexpr int kDof = A::kDof;
  using Scalar = typename A::Scalar;
  const auto& sections = chain_of(arm).sections();
  for (int k = 0; k < arm.num_sections(); ++k) {
    const Eigen::Matrix<Scalar, kDof, kDof> P = A::Kind::free_directions(
        sections[static_cast<std::size_t>(k)], typename A::SectionJoints(q.template segment<kDof>(kDof * k)),
        typename A::SectionJoints(descent.template segment<kDof>(kDof * k)));
    if (P.isIdentity(Scalar(0))) continue;
    auto block = M.template middleCols<kDof>(kDof * k);
    const Eigen::Matrix<Scalar, Matrix::RowsAtCompileTime, kDof> held = block.lazyProduct(P);
    block = held;
  }
}

}  // namespace modalkin::detail
