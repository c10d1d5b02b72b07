#pragma once
// The arm's energies at a state (docs/dynamics.md): kinetic 1/2 v^T M v, gravitational, elastic (the
// sections' bending and axial terms, the joint springs and the limit penalty). For checks and plots:
// undamped, unforced motion keeps their sum constant; damping removes the integral of v^T D v.

#include "modalkin/dynamics/equations_of_motion.hpp"

namespace modalkin {

template <class Scalar>
struct Energies {
  Scalar kinetic = Scalar(0);
  Scalar gravity = Scalar(0);
  Scalar elastic = Scalar(0);
  Scalar total() const { return kinetic + gravity + elastic; }
};

template <class A>
Status try_energies(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, const typename A::Joints& q,
                    const typename A::Joints& v, Energies<typename A::Scalar>& out) noexcept {
  using Scalar = typename A::Scalar;
  if (!ws.fits(dyn) || !detail::valid_joint_vector(dyn, q) || !detail::valid_joint_vector(dyn, v)) {
    return Status::invalid_input;
  }
  if (try_mass_matrix(dyn, ws, q, ws.M) != Status::ok) return Status::invalid_input;
  Energies<Scalar> e;
  ws.rhs.noalias() = ws.M * v;  // into workspace storage: a product in an expression would allocate
  e.kinetic = Scalar(0.5) * v.dot(ws.rhs);
  for (int k = 0; k < dyn.num_sections(); ++k) {  // S0 e4 = (sum of m p, m): the section's first moment
    const Eigen::Matrix<Scalar, 4, 1> moment = ws.B[k] * ws.S0[k].col(3);
    e.gravity -= dyn.gravity().dot(moment.template head<3>());
  }
  e.elastic = detail::elastic_energy(dyn, q);
  out = e;
  return Status::ok;
}

template <class A>
Energies<typename A::Scalar> energies(const ArmDynamics<A>& dyn, const typename A::Joints& q,
                                      const typename A::Joints& v) {
  DynamicsWorkspace<A> ws(dyn);
  Energies<typename A::Scalar> e;
  detail::require_dynamics_ok<A>(try_energies(dyn, ws, q, v, e), "energies");
  return e;
}

}  // namespace modalkin
