#pragma once
// Classical fourth-order Runge-Kutta on (q, v) (docs/dynamics.md, "Integration"): four forward
// dynamics a step, stable for omega dt < 2.83; for accuracy studies where the step resolves every mode.

#include "modalkin/dynamics/equations_of_motion.hpp"
#include "modalkin/dynamics/integrators/step_status.hpp"

namespace modalkin::detail {

template <class A>
StepStatus rk4_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q, typename A::Joints& v,
                    const typename A::Joints& tau, const typename A::Scalar& dt) noexcept {
  using Scalar = typename A::Scalar;
  // k_i = (v_i, a_i) at (q_i, v_i); the stages' q and v in q2/v2.
  if (try_forward_dynamics(dyn, ws, q, v, tau, ws.k1v) != Status::ok) return StepStatus::diverged;
  ws.k1q = v;
  ws.q2 = q + Scalar(0.5) * dt * ws.k1q;
  ws.v2 = v + Scalar(0.5) * dt * ws.k1v;
  if (try_forward_dynamics(dyn, ws, ws.q2, ws.v2, tau, ws.k2v) != Status::ok) return StepStatus::diverged;
  ws.k2q = ws.v2;
  ws.q2 = q + Scalar(0.5) * dt * ws.k2q;
  ws.v2 = v + Scalar(0.5) * dt * ws.k2v;
  if (try_forward_dynamics(dyn, ws, ws.q2, ws.v2, tau, ws.k3v) != Status::ok) return StepStatus::diverged;
  ws.k3q = ws.v2;
  ws.q2 = q + dt * ws.k3q;
  ws.v2 = v + dt * ws.k3v;
  if (try_forward_dynamics(dyn, ws, ws.q2, ws.v2, tau, ws.a1) != Status::ok) return StepStatus::diverged;
  ws.q1 = q + (dt / Scalar(6)) * (ws.k1q + Scalar(2) * ws.k2q + Scalar(2) * ws.k3q + ws.v2);
  ws.v1 = v + (dt / Scalar(6)) * (ws.k1v + Scalar(2) * ws.k2v + Scalar(2) * ws.k3v + ws.a1);
  if (!ws.q1.allFinite() || !ws.v1.allFinite()) return StepStatus::diverged;
  q = ws.q1;
  v = ws.v1;
  return StepStatus::ok;
}

}  // namespace modalkin::detail
