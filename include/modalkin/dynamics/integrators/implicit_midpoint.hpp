#pragma once
// The implicit midpoint rule on (q, v) (docs/dynamics.md, "Integration"): with q_m = (q + q+) / 2 and
// v_m = (v + v+) / 2, q+ = q + dt v_m and the equations of motion hold at the midpoint,
//   M(q_m) (v+ - v) / dt + h(q_m, v_m) = tau.
// Second order, symmetric, A-stable, and no numerical damping: a linear mode keeps its energy exactly
// at any omega dt. The elastic force (springs, bending, the limit penalty) is its discrete gradient
// (Gonzalez): the midpoint's, corrected along dq = q+ - q so that it does exactly the work
// V(q+) - V(q); a kinked penalty crossed within a step then neither makes nor takes energy. Solved for
// v+ by Newton's method on the residual (inverse dynamics at the midpoint), its tangent
// M(q) + dt/2 D + dt^2/4 K(q_m) with the stiffness K (elastic and limit penalty) of the current
// midpoint, so a stiff penalty that the step reaches enters the step that reaches it.

#include <cmath>
#include <limits>

#include "modalkin/dynamics/equations_of_motion.hpp"
#include "modalkin/dynamics/integrators/step_status.hpp"

namespace modalkin::detail {

// Newton's iterations before a step is split (they converge in two to four where the forces are
// smooth), and how many times it may be halved: a step that crosses a stiff penalty's kink converges
// once its pieces resolve the penalty (omega dt of order 1).
inline constexpr int kMidpointIterations = 16;
inline constexpr int kMidpointHalvings = 8;

template <class A>
StepStatus implicit_midpoint_piece(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                                   typename A::Joints& v, const typename A::Joints& tau,
                                   const typename A::Scalar& dt) noexcept {
  using Scalar = typename A::Scalar;
  using std::abs;
  const Scalar half = Scalar(0.5) * dt;
  // The update's size at which the residual is at rounding: velocities to 1e-12 of their scale.
  const Scalar tolerance = Scalar(1e-12);
  mass_matrix_into_workspace(dyn, ws, q);
  damping_matrix(dyn, ws.D);
  const Scalar start_energy = elastic_energy(dyn, q);
  ws.v1 = v;  // the iterate for v+
  Scalar last_update = Scalar(std::numeric_limits<double>::infinity());
  for (int iteration = 0; iteration < kMidpointIterations; ++iteration) {
    ws.v2 = Scalar(0.5) * (v + ws.v1);
    ws.q2 = q + half * ws.v2;
    ws.a1 = (ws.v1 - v) / dt;
    inertial_forces(dyn, ws, ws.q2, ws.v2, &ws.a1, false, ws.rhs);  // M(q_m) a + h(q_m, v_m)
    ws.rhs -= tau;
    // The discrete gradient's correction c dq, c = (V(q+) - V(q) - grad V(q_m) . dq) / |dq|^2.
    ws.k1q = dt * ws.v2;  // dq
    ws.q1 = q + ws.k1q;
    ws.h.setZero();
    add_potential_forces(dyn, ws.q2, nullptr, ws.h);  // grad V(q_m)
    // Below rounding the correction is noise that grows as 1 / |dq|: left out.
    const Scalar end_energy = elastic_energy(dyn, ws.q1), work = ws.h.dot(ws.k1q);
    const Scalar defect = end_energy - start_energy - work;
    const Scalar rounding =
        Scalar(64 * std::numeric_limits<double>::epsilon()) * (abs(end_energy) + abs(start_energy) + abs(work));
    if (abs(defect) > rounding) ws.rhs += (defect / ws.k1q.squaredNorm()) * ws.k1q;
    elastic_stiffness(dyn, ws.q2, ws.K);
    ws.S = ws.M + half * ws.D + (half * half) * ws.K;
    // An iteration that fails (a tangent that is not positive definite, a non-finite iterate) is one
    // that the step's pieces may still converge in: the step says diverged only if all of them fail so.
    ws.implicit.compute(ws.S);
    if (ws.implicit.info() != Eigen::Success) return StepStatus::diverged;
    ws.implicit.solveInPlace(ws.rhs);
    ws.v1.noalias() -= dt * ws.rhs;
    if (!ws.v1.allFinite()) return StepStatus::diverged;
    const Scalar scale = Scalar(1) + ws.v1.cwiseAbs().maxCoeff(), update = dt * ws.rhs.cwiseAbs().maxCoeff();
    // Converged: an update at the tolerance; or one whose remaining error, rate / (1 - rate) times the
    // update for the contraction rate the last two updates show (Hairer and Wanner, IV.8), is; or one
    // that stopped shrinking a thousand times above it (the residual at its rounding).
    const Scalar rate = update / last_update;
    const bool contracted =
        iteration > 0 && rate < Scalar(1) && rate / (Scalar(1) - rate) * update <= tolerance * scale;
    const bool stalled = update <= Scalar(1000) * tolerance * scale && update > Scalar(0.5) * last_update;
    last_update = update;
    if (update <= tolerance * scale || contracted || stalled) {
      ws.q1 = q + dt * (Scalar(0.5) * (v + ws.v1));
      if (!ws.q1.allFinite()) return StepStatus::diverged;
      q = ws.q1;
      v = ws.v1;
      return StepStatus::ok;
    }
  }
  return StepStatus::not_converged;
}

// The step, split into 2, 4, ... equal pieces where a piece's iteration does not converge or fails.
template <class A>
StepStatus implicit_midpoint_step(const ArmDynamics<A>& dyn, DynamicsWorkspace<A>& ws, typename A::Joints& q,
                                  typename A::Joints& v, const typename A::Joints& tau,
                                  const typename A::Scalar& dt) noexcept {
  bool every_split_diverged = true;
  for (int halvings = 0, pieces = 1; halvings <= kMidpointHalvings; ++halvings, pieces *= 2) {
    ws.k3q = q;  // the pieces' state
    ws.k3v = v;
    StepStatus s = StepStatus::ok;
    for (int piece = 0; piece < pieces && s == StepStatus::ok; ++piece) {
      s = implicit_midpoint_piece(dyn, ws, ws.k3q, ws.k3v, tau, dt / typename A::Scalar(pieces));
    }
    if (s == StepStatus::ok) {
      q = ws.k3q;
      v = ws.k3v;
      return s;
    }
    every_split_diverged = every_split_diverged && s == StepStatus::diverged;
  }
  return every_split_diverged ? StepStatus::diverged : StepStatus::not_converged;
}

}  // namespace modalkin::detail
