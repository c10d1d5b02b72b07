#pragma once
// What the solvers need of the feasible set beyond arm/feasible_set.hpp: their coordinates, the size
// of a step, the gradient through the projection, and the active set at the limits.

#include <cmath>

#include <Eigen/Core>

#include "modalkin/arm/arm_traits.hpp"

namespace modalkin::detail {

// The solvers' coordinates: the arm's own joints x, or, where a mapped arm's feasible set is its
// chain's boxes (RoutedLimits::section_pulls), the chain's joints q = R^-1 x (R = motor_map(), unit
// lower-triangular), in which the set and its active set are the kinds' own. A Jacobian's columns
// dp/dx become dp/dq = (dp/dx) R, and a step dq in them moves the joints by dx = R dq.
template <class A>
bool solves_in_chain_joints(const A& arm) noexcept {
  if constexpr (kMapsJoints<A>) {
    return !arm.box_limits();
  } else {
    return false;
  }
}

// Section k's joints at x in the solvers' coordinates.
template <class A>
typename A::SectionJoints solver_section_joints(const A& arm, const typename A::Joints& x, int k) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (!arm.box_limits()) return arm.section_pulls(x, k);
  }
  return x.template segment<A::kDof>(A::kDof * k);
}

// J <- J R, in place: column c from the columns from c on.
template <class A, class Matrix>
void to_solver_columns(const A& arm, Matrix& J) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (arm.box_limits()) return;
    const auto& R = arm.motor_map();
    const int n = arm.num_joints();
    Eigen::Matrix<typename Matrix::Scalar, Matrix::RowsAtCompileTime, 1> column(J.rows());
    for (int c = 0; c < n; ++c) {
      column = J.col(c);
      for (int i = c + 1; i < n; ++i) column += J.col(i) * R(i, c);
      J.col(c) = column;
    }
  }
}

// g <- R^T g, in place (entry j from the entries from j on): a gradient in the joints as one in the
// solvers' coordinates.
template <class A, class Vector>
void to_solver_gradient(const A& arm, Vector& g) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (arm.box_limits()) return;
    const int n = arm.num_joints();
    for (int j = 0; j < n; ++j) g[j] = arm.motor_map().col(j).tail(n - j).dot(g.tail(n - j));
  }
}

// dq <- R dq, in place from the last entry up: a step in the solvers' coordinates as one of the joints.
template <class A, class Vector>
void to_arm_step(const A& arm, Vector& dq) noexcept {
  if constexpr (kMapsJoints<A>) {
    if (arm.box_limits()) return;
    const auto& R = arm.motor_map();
    for (int i = arm.num_joints() - 1; i > 0; --i) dq[i] += R.row(i).head(i).dot(dq.head(i));
  }
}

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
// In the chain's joints project(x) = R P(R^-1 x), so g <- R^-T D^T R^T g.
template <class A, class Gradient>
void pull_back_through_projection(const A& arm, const typename A::Joints& x, Gradient& g) noexcept {
  constexpr int kDof = A::kDof;
  using Scalar = typename A::Scalar;
  const auto& sections = chain_of(arm).sections();
  to_solver_gradient(arm, g);
  for (int k = 0; k < arm.num_sections(); ++k) {
    typename A::SectionJoints xk = solver_section_joints(arm, x, k);
    Eigen::Matrix<Scalar, kDof, kDof> D;
    A::Kind::project(sections[static_cast<std::size_t>(k)], xk, &D);
    const typename A::SectionJoints gk = D.transpose().lazyProduct(g.template segment<kDof>(kDof * k));
    g.template segment<kDof>(kDof * k) = gk;
  }
  if constexpr (kMapsJoints<A>) {
    if (solves_in_chain_joints(arm)) {  // g <- R^-T g by back substitution
      const int n = arm.num_joints();
      for (int j = n - 1; j >= 0; --j) g[j] -= arm.motor_map().col(j).tail(n - j - 1).dot(g.tail(n - j - 1));
    }
  }
}

// The active set of a solver at a feasible q (the arm's joints) moving along `descent`: each section's
// columns of M (rows x joints, a Jacobian) are multiplied by the projector onto the directions its
// kind leaves free (an actuator held on its bound, the tangent of the bending disk). M and descent
// are in the solvers' coordinates.
template <class A, class Matrix>
void hold_at_limits(const A& arm, const typename A::Joints& q, const typename A::Joints& descent, Matrix& M) noexcept {
  constexpr int kDof = A::kDof;
  using Scalar = typename A::Scalar;
  const auto& sections = chain_of(arm).sections();
  for (int k = 0; k < arm.num_sections(); ++k) {
    const Eigen::Matrix<Scalar, kDof, kDof> P =
        A::Kind::free_directions(sections[static_cast<std::size_t>(k)], solver_section_joints(arm, q, k),
                                 typename A::SectionJoints(descent.template segment<kDof>(kDof * k)));
    if (P.isIdentity(Scalar(0))) continue;
    auto block = M.template middleCols<kDof>(kDof * k);
    const Eigen::Matrix<Scalar, Matrix::RowsAtCompileTime, kDof> held = block.lazyProduct(P);
    block = held;
  }
}

}  // namespace modalkin::detail
