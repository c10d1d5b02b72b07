#pragma once
// The implicit midpoint rule on (q, v) (docs/dynamics.md, "Integration"): with q_m = (q + q+) / 2 and
// v_m = (v + v+) / 2, q+ = q + dt v_m and the equations of motion hold at the midpoint,
//   M(q_m) (v+ - v) / dt + h(q_m, v_m) = tau.
// Second order, symmetric, A-stable, and no numerical damping: a linear mode keeps its energy exactly
// at any omega dt. Solved for v+ by Newton's method on the residual (inverse dynamics at the midpoint),
// its tangent M(q) + dt/2 D + dt^2/4 K(q_m) with the stiffness K (elastic and limit penalty) of the
// current midpoint, so a stiff penalty that the step reaches enters the step that reaches it.

#include <algorithm>

#include "modalkin/dynamics/equations_of_motion.hpp"
#include "modalkin/dynamics/integrators/step_status.hpp"

namespace modalkin::detail {

// Newton's iterations before the step gives up (not_converged); they converge in two to four.
inline constexpr int kMidpointIterations = 16;

template <class A>
StepStatus implicit_midpoint_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                                  typename A::Joints& v, const typename A::Joints& tau,
                                  const typename A::Scalar& dt) noexcept {
  using Scalar = typename A::Scalar;
  const Scalar half = Scalar(0.5) * dt;
  // The update's size at which the residual is at rounding: velocities to 1e-12 of their scale.
  const Scalar tolerance = Scalar(1e-12);
  mass_matrix_into_workspace(dyn, ws, q);
  damping_matrix(dyn, ws.D);
  ws.v1 = v;  // the iterate for v+
  for (int iteration = 0; iteration < kMidpointIterations; ++iteration) {
    ws.v2 = Scalar(0.5) * (v + ws.v1);
    ws.q2 = q + half * ws.v2;
    ws.a1 = (ws.v1 - v) / dt;
    inertial_forces(dyn, ws, ws.q2, ws.v2, &ws.a1, false, ws.rhs);  // M(q_m) a + h(q_m, v_m)
    ws.rhs -= tau;
    elastic_stiffness(dyn, ws.q2, ws.K);
    ws.S = ws.M + half * ws.D + (half * half) * ws.K;
    ws.implicit.compute(ws.S);
    if (ws.implicit.info() != Eigen::Success) return StepStatus::diverged;
    ws.implicit.solveInPlace(ws.rhs);
    ws.v1.noalias() -= dt * ws.rhs;
    if (!ws.v1.allFinite()) return StepStatus::diverged;
    const Scalar scale = Scalar(1) + ws.v1.cwiseAbs().maxCoeff();
    if (dt * ws.rhs.cwiseAbs().maxCoeff() <= tolerance * scale) {
      ws.q1 = q + dt * (Scalar(0.5) * (v + ws.v1));
      if (!ws.q1.allFinite()) return StepStatus::diverged;
      q = ws.q1;
      v = ws.v1;
      return StepStatus::ok;
    }
  }
  return StepStatus::not_converged;
}

}  // namespace modalkin::detail
