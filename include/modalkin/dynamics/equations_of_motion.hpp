#pragma once
// The equations of motion of any arm, M(q) q_ddot + h(q, q_dot) = tau (docs/dynamics.md):
//
//   try_mass_matrix(dyn, ws, q, M)                  M, symmetric positive definite
//   try_bias_forces(dyn, ws, q, v, h)               h: Coriolis, centrifugal, gravity, elastic, damping
//   try_inverse_dynamics(dyn, ws, q, v, a, tau)     tau = M a + h, O(N) in the sections
//   try_forward_dynamics(dyn, ws, q, v, tau, a)     a = M^-1 (tau - h), by Cholesky
//   try_coriolis_matrix(dyn, ws, q, v, C)           C(q, v) v = the velocity terms of h, with the
//                                                   Christoffel symbols, so that M_dot - 2C is skew
//
// tau is the generalised force conjugate to the arm's own joints (for the paper's extensors, the
// actuators' forces in N). The try_ forms are the hot path: noexcept, allocation-free given a
// DynamicsWorkspace, Status::invalid_input for wrong sizes or non-finite inputs (outputs untouched)
// or a non-finite result. The forms without try_ return the result and throw std::invalid_argument.

#include <stdexcept>

#include "modalkin/core/detail/hot_path.hpp"
#include "modalkin/core/status.hpp"
#include "modalkin/dynamics/detail/potential.hpp"
#include "modalkin/dynamics/detail/recursion.hpp"
#include "modalkin/dynamics/dynamics_workspace.hpp"

namespace modalkin {

namespace detail {
template <class A, class V>
bool valid_joint_vector(const ArmDynamics<A>& dyn, const V& x) noexcept {
  return x.size() == dyn.num_joints() && x.allFinite();
}

// The slices' and tip bodies' forces with the accelerations a (or none), into Q; M into ws.M if asked.
template <class A>
void inertial_forces(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                     const typename A::Joints& v, const typename A::Joints* a, bool mass,
                     typename A::Joints& Q) noexcept {
  constexpr int kDof = A::kDof;
  run_hot<typename A::Scalar>([&] {
    forward_frames(dyn, ws, q, &v, a, true);
    Eigen::Matrix<typename A::Scalar, kDof, 1> Qk;
    for (int k = 0; k < dyn.num_sections(); ++k) {
      section_pass(dyn, ws, k, q, &v, a, true, mass, Qk);
      Q.template segment<kDof>(kDof * k) = Qk;
    }
    backward_forces(dyn, ws, Q);
    add_potential_forces(dyn, q, &v, Q);
    if (mass) assemble_mass_matrix(dyn, ws);
  });
}

// The mass matrix alone into ws.M.
template <class A>
void mass_matrix_into_workspace(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws,
                                const typename A::Joints& q) noexcept {
  run_hot<typename A::Scalar>([&] {
    forward_frames(dyn, ws, q, nullptr, nullptr, false);
    Eigen::Matrix<typename A::Scalar, A::kDof, 1> unused;
    for (int k = 0; k < dyn.num_sections(); ++k) section_pass(dyn, ws, k, q, nullptr, nullptr, false, true, unused);
    assemble_mass_matrix(dyn, ws);
  });
}
}  // namespace detail

template <class A>
Status try_mass_matrix(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                       typename DynamicsWorkspace<A>::MassMatrix& M) noexcept {
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q)) return Status::invalid_input;
  detail::mass_matrix_into_workspace(dyn, ws, q);
  if (!ws.M.allFinite()) return Status::invalid_input;
  M = ws.M;
  return Status::ok;
}

namespace detail {
// Bias forces (a == nullptr) or inverse dynamics into out: checked inputs, ws.h, out only if finite.
template <class A>
Status joint_forces(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                    const typename A::Joints& v, const typename A::Joints* a, typename A::Joints& out) noexcept {
  if (!ws.fits(dyn) || !valid_joint_vector(dyn, q) || !valid_joint_vector(dyn, v) ||
      (a != nullptr && !valid_joint_vector(dyn, *a))) {
    return Status::invalid_input;
  }
  inertial_forces(dyn, ws, q, v, a, false, ws.h);
  if (!ws.h.allFinite()) return Status::invalid_input;
  out = ws.h;
  return Status::ok;
}
}  // namespace detail

template <class A>
Status try_bias_forces(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                       const typename A::Joints& v, typename A::Joints& h) noexcept {
  return detail::joint_forces(dyn, ws, q, v, nullptr, h);
}

template <class A>
Status try_inverse_dynamics(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                            const typename A::Joints& v, const typename A::Joints& a,
                            typename A::Joints& tau) noexcept {
  return detail::joint_forces(dyn, ws, q, v, &a, tau);
}

template <class A>
Status try_forward_dynamics(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                            const typename A::Joints& v, const typename A::Joints& tau,
                            typename A::Joints& a) noexcept {
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v) ||
      !detail::valid_joint_vector(dyn, tau)) {
    return Status::invalid_input;
  }
  detail::inertial_forces(dyn, ws, q, v, nullptr, true, ws.h);
  ws.cholesky.compute(ws.M);
  if (ws.cholesky.info() != Eigen::Success || !ws.h.allFinite()) return Status::invalid_input;
  ws.rhs = tau - ws.h;
  ws.cholesky.solveInPlace(ws.rhs);
  if (!ws.rhs.allFinite()) return Status::invalid_input;
  a = ws.rhs;
  return Status::ok;
}

// The velocity terms are a quadratic form in v, h_v(v) = Gamma(v, v) with Gamma symmetric bilinear;
// the Christoffel C(q, v) w = Gamma(v, w), and polarisation gives it exactly from two bias forces:
// C e_j = (h(v + e_j) - h(v - e_j) - 2 D e_j) / 4 (gravity and elasticity cancel). O(n N).
template <class A>
Status try_coriolis_matrix(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                           const typename A::Joints& v, typename DynamicsWorkspace<A>::MassMatrix& C) noexcept {
  using Scalar = typename A::Scalar;
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v)) {
    return Status::invalid_input;
  }
  if constexpr (A::kJoints == Eigen::Dynamic) C.resize(dyn.num_joints(), dyn.num_joints());
  for (int j = 0; j < dyn.num_joints(); ++j) {
    ws.v1 = v;
    ws.v1[j] += Scalar(1);
    detail::inertial_forces(dyn, ws, q, ws.v1, nullptr, false, ws.q1);
    ws.v1[j] -= Scalar(2);
    detail::inertial_forces(dyn, ws, q, ws.v1, nullptr, false, ws.q2);
    C.col(j) = (ws.q1 - ws.q2) / Scalar(4);
    C(j, j) -= dyn.physics(j / A::kDof).joint_damping[j % A::kDof] / Scalar(2);
  }
  return C.allFinite() ? Status::ok : Status::invalid_input;
}

namespace detail {
template <class A>
void require_dynamics_ok(Status s, const char* what) {
  if (s != Status::ok) {
    throw std::invalid_argument(
        std::string("modalkin: ") + what +
        ": the inputs are not finite joint vectors of the arm's size, or the result overflowed");
  }
}
}  // namespace detail

template <class A>
typename DynamicsWorkspace<A>::MassMatrix mass_matrix(const ArmDynamics<A>& dyn, const typename A::Joints& q) {
  DynamicsWorkspace<A> ws(dyn);
  typename DynamicsWorkspace<A>::MassMatrix M(dyn.num_joints(), dyn.num_joints());
  detail::require_dynamics_ok<A>(try_mass_matrix(dyn, ws, q, M), "mass_matrix");
  return M;
}

template <class A>
typename DynamicsWorkspace<A>::MassMatrix coriolis_matrix(const ArmDynamics<A>& dyn, const typename A::Joints& q,
                                                          const typename A::Joints& v) {
  DynamicsWorkspace<A> ws(dyn);
  typename DynamicsWorkspace<A>::MassMatrix C(dyn.num_joints(), dyn.num_joints());
  detail::require_dynamics_ok<A>(try_coriolis_matrix(dyn, ws, q, v, C), "coriolis_matrix");
  return C;
}

template <class A>
typename A::Joints bias_forces(const ArmDynamics<A>& dyn, const typename A::Joints& q, const typename A::Joints& v) {
  DynamicsWorkspace<A> ws(dyn);
  typename A::Joints h(dyn.num_joints());
  detail::require_dynamics_ok<A>(try_bias_forces(dyn, ws, q, v, h), "bias_forces");
  return h;
}

template <class A>
typename A::Joints inverse_dynamics(const ArmDynamics<A>& dyn, const typename A::Joints& q, const typename A::Joints& v,
                                    const typename A::Joints& a) {
  DynamicsWorkspace<A> ws(dyn);
  typename A::Joints tau(dyn.num_joints());
  detail::require_dynamics_ok<A>(try_inverse_dynamics(dyn, ws, q, v, a, tau), "inverse_dynamics");
  return tau;
}

template <class A>
typename A::Joints forward_dynamics(const ArmDynamics<A>& dyn, const typename A::Joints& q, const typename A::Joints& v,
                                    const typename A::Joints& tau) {
  DynamicsWorkspace<A> ws(dyn);
  typename A::Joints a(dyn.num_joints());
  detail::require_dynamics_ok<A>(try_forward_dynamics(dyn, ws, q, v, tau, a), "forward_dynamics");
  return a;
}

}  // namespace modalkin
