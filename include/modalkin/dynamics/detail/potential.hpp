#pragma once
// The elastic energy of docs/dynamics.md ("Potential energy") and its generalised force: bending and
// axial terms on each section's configuration (b, s), springs on its joints, the limit penalty; and
// damping. Written once for a double and for a dual number, so that the stiffness dF/dq along a
// direction is exact.

#include <type_traits>

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/dynamics/arm_dynamics.hpp"

namespace modalkin::detail {

// x's value: x itself for the dynamics' own scalar, its value part for a dual number over it.
template <class Scalar, class S>
Scalar value_of(const S& x) noexcept {
  if constexpr (std::is_same_v<S, Scalar>) {
    return x;
  } else {
    return x.v;
  }
}

// q_k - P(q_k), P the projection onto section k's feasible set by its kind (a box of limits, a disk
// of bending: never the disk's bounding box): 0 inside. P is linearised about q_k's value, so that a
// dual q_k carries dP/dq along its direction.
template <class A, class S>
Eigen::Matrix<S, A::kDof, 1> beyond_feasible_set(const ArmDynamics<A>& dyn, int k,
                                                 const Eigen::Matrix<S, A::kDof, 1>& qk) noexcept {
  using Scalar = typename A::Scalar;
  constexpr int kDof = A::kDof;
  typename A::SectionJoints value, projected;
  for (int i = 0; i < kDof; ++i) value[i] = value_of<Scalar>(qk[i]);
  projected = value;
  Eigen::Matrix<Scalar, kDof, kDof> dP;
  A::Kind::project(dyn.arm().section(k), projected, &dP);
  Eigen::Matrix<S, kDof, 1> along;  // qk's derivative part: qk - value
  for (int i = 0; i < kDof; ++i) along[i] = qk[i] - S(value[i]);
  Eigen::Matrix<S, kDof, 1> beyond;
  for (int i = 0; i < kDof; ++i) {
    S moved = S(projected[i]);
    for (int j = 0; j < kDof; ++j) moved += S(dP(i, j)) * along[j];
    beyond[i] = qk[i] - moved;
  }
  return beyond;
}

// Section k's elastic energy and, when grad is given, dV/dq_k; q in S (double or Dual), map the kind's
// configuration map in S.
template <class A, class S, class Map>
S section_elastic(const ArmDynamics<A>& dyn, int k, const Map& map, const Eigen::Matrix<S, A::kDof, 1>& qk,
                  Eigen::Matrix<S, A::kDof, 1>* grad) noexcept {
  using Kind = typename A::Kind;
  constexpr int kDof = A::kDof;
  const auto& p = dyn.physics(k);
  const Configuration<S> c = Kind::configuration(map, qk);
  const S s = c.arc_length(), b2 = c.bx * c.bx + c.by * c.by, stretch = s - S(dyn.rest_arc_length(k));
  const S EI(p.bending_stiffness), ka(p.axial_stiffness);
  S energy = S(0.5) * EI * b2 / s + S(0.5) * ka * stretch * stretch;
  Eigen::Matrix<S, 4, 1> dc_energy;
  if (grad != nullptr) {
    const S along = -S(0.5) * EI * b2 / (s * s) + ka * stretch;
    dc_energy << EI * c.bx / s, EI * c.by / s, along, along;
    *grad = Kind::configuration_jacobian(map, qk).transpose() * dc_energy;
  }
  // The limit penalty kl |q_k - P(q_k)|^2 / 2 (docs/dynamics.md, "Potential energy"), its gradient
  // kl (q_k - P(q_k)) for a convex set; none where the limits are rigid (a step's stages may look
  // past them, where no state ends).
  const bool penalty = p.limit_stiffness != 0 && !p.has_rigid_limits();
  const Eigen::Matrix<S, kDof, 1> beyond =
      penalty ? beyond_feasible_set(dyn, k, qk) : Eigen::Matrix<S, kDof, 1>::Constant(S(0));
  for (int m = 0; m < kDof; ++m) {
    const S spring(p.joint_stiffness[m]), kl(p.limit_stiffness);
    energy += S(0.5) * spring * qk[m] * qk[m] + S(0.5) * kl * beyond[m] * beyond[m];
    if (grad != nullptr) (*grad)[m] += spring * qk[m] + kl * beyond[m];
  }
  return energy;
}

template <class A>
typename A::Scalar elastic_energy(const ArmDynamics<A>& dyn, const typename A::Joints& q) noexcept {
  typename A::Scalar V(0);
  for (int k = 0; k < dyn.num_sections(); ++k) {
    const typename A::SectionJoints qk = q.template segment<A::kDof>(A::kDof * k);
    V += section_elastic(dyn, k, dyn.arm().configuration_map(k), qk, static_cast<typename A::SectionJoints*>(nullptr));
  }
  return V;
}

// f += dV_e/dq (+ D v when v is given).
template <class A, class Out>
void add_potential_forces(const ArmDynamics<A>& dyn, const typename A::Joints& q, const typename A::Joints* v,
                          Out& f) noexcept {
  constexpr int kDof = A::kDof;
  for (int k = 0; k < dyn.num_sections(); ++k) {
    const typename A::SectionJoints qk = q.template segment<kDof>(kDof * k);
    typename A::SectionJoints grad;
    section_elastic(dyn, k, dyn.arm().configuration_map(k), qk, &grad);
    f.template segment<kDof>(kDof * k) += grad;
    if (v != nullptr) {
      f.template segment<kDof>(kDof * k) +=
          dyn.physics(k).joint_damping.cwiseProduct(v->template segment<kDof>(kDof * k));
    }
  }
}

// K = d2V_e/dq2: block diagonal (a section's elasticity is its own joints'), exact by dual numbers.
template <class A, class Stiffness>
void elastic_stiffness(const ArmDynamics<A>& dyn, const typename A::Joints& q, Stiffness& K) noexcept {
  using Scalar = typename A::Scalar;
  using D = Dual<Scalar>;
  constexpr int kDof = A::kDof;
  K.setZero();
  for (int k = 0; k < dyn.num_sections(); ++k) {
    for (int m = 0; m < kDof; ++m) {
      Eigen::Matrix<D, kDof, 1> qk, grad;
      for (int i = 0; i < kDof; ++i) qk[i] = D(q[kDof * k + i], i == m ? Scalar(1) : Scalar(0));
      section_elastic(dyn, k, dyn.dual_map(k), qk, &grad);
      for (int i = 0; i < kDof; ++i) K(kDof * k + i, kDof * k + m) = grad[i].d;
    }
  }
}

// The damping matrix D (diagonal).
template <class A, class Damping>
void damping_matrix(const ArmDynamics<A>& dyn, Damping& D) noexcept {
  constexpr int kDof = A::kDof;
  D.setZero();
  for (int k = 0; k < dyn.num_sections(); ++k) {
    for (int m = 0; m < kDof; ++m) D(kDof * k + m, kDof * k + m) = dyn.physics(k).joint_damping[m];
  }
}

}  // namespace modalkin::detail
