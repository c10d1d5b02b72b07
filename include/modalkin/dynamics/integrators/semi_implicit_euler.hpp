#pragma once
// Semi-implicit Euler (docs/dynamics.md, "Integration"): velocity first, then position, with the stiff
// forces (elasticity, the limit penalty, damping) taken implicitly to first order,
//   (M + dt D + dt^2 K) dv = dt (tau - h(q, v) - dt K v),  v+ = v + dv,  q+ = q + dt v+.
// Stable for any stiffness; first order, and it takes exp(-omega^2 dt t) of a mode's energy.

#include "modalkin/dynamics/equations_of_motion.hpp"
#include "modalkin/dynamics/integrators/step_status.hpp"

namespace modalkin::detail {

template <class A>
StepStatus semi_implicit_euler_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                                    typename A::Joints& v, const typename A::Joints& tau,
                                    const typename A::Scalar& dt) noexcept {
  inertial_forces(dyn, ws, q, v, nullptr, true, ws.h);
  elastic_stiffness(dyn, q, ws.K);
  damping_matrix(dyn, ws.D);
  ws.S = ws.M + dt * ws.D + dt * dt * ws.K;
  ws.implicit.compute(ws.S);
  if (ws.implicit.info() != Eigen::Success) return StepStatus::diverged;
  ws.rhs.noalias() = dt * (tau - ws.h);
  ws.rhs.noalias() -= (dt * dt) * (ws.K * v);
  ws.implicit.solveInPlace(ws.rhs);
  ws.v1 = v + ws.rhs;
  ws.q1 = q + dt * ws.v1;
  if (!ws.q1.allFinite() || !ws.v1.allFinite()) return StepStatus::diverged;
  q = ws.q1;
  v = ws.v1;
  return StepStatus::ok;
}

}  // namespace modalkin::detail
