#pragma once
// The elastic energy of docs/dynamics.md ("Potential energy") and its generalised force: bending and
// axial terms on each section's configuration (b, s), springs on its joints, the limit penalty; and
// damping. Written once for a double and for a dual number, so that the stiffness dF/dq along a
// direction is exact.

#include <Eigen/Core>

#include "modalkin/core/configuration.hpp"
#include "modalkin/dynamics/arm_dynamics.hpp"

namespace modalkin::detail {

// Beyond the box [lower, upper] by how much (0 inside).
template <class S, class Bound>
S beyond_limit(const S& q, const Bound& lower, const Bound& upper) noexcept {
  if (q > S(upper)) return q - S(upper);
  if (q < S(lower)) return q - S(lower);
  return S(0);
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
  for (int m = 0; m < kDof; ++m) {
    const int j = kDof * k + m;
    const S spring(p.joint_stiffness[m]), kl(p.limit_stiffness);
    const S dist = beyond_limit(qk[m], dyn.lower_limits()[j], dyn.upper_limits()[j]);
    energy += S(0.5) * spring * qk[m] * qk[m] + S(0.5) * kl * dist * dist;
    if (grad != nullptr) (*grad)[m] += spring * qk[m] + kl * dist;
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
