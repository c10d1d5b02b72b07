#pragma once
// Position inverse kinematics (section 4.6): Newton-Raphson on the modal Jacobian with the joint
// limits (each section kind's feasible set) enforced on every iterate, so every returned q is realizable.
//
// Two methods:
//  - pseudo_inverse: the paper's update dq = gain * J^T (J J^T)^-1 e, projected onto the limits;
//  - damped_least_squares (default): dq = J_f^T (J_f J_f^T + mu I)^-1 e with adaptive damping mu
//    (Levenberg-Marquardt), a step limit, and the limits handled as an active set (a joint at a
//    bound whose gradient pushes outward leaves J_f; on the bending disk of a configuration-space
//    kind, the radial direction does). It converges from cold starts where the paper's
//    full steps are clamped away (docs/mathematics.md, "Position IK"), and gives the closest
//    realizable q for unreachable targets.
// An attempt that stalls is restarted from deterministic, well-spread start points (a Halton sequence),
// so the solver is deterministic. noexcept; no allocation for a compile-time section count.

#include <cmath>

#include <Eigen/Core>

#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/ik/detail/position_newton.hpp"
#include "modalkin/ik/position_options.hpp"
#include "modalkin/ik/position_workspace.hpp"
#include "modalkin/ik/result.hpp"
#include "modalkin/ik/start_points.hpp"

namespace modalkin {

// The tip (or options.xi) at `target`, from q0, within the feasible set; the result (in the workspace)
// holds the best point whatever the status. noexcept; allocation-free given the workspace.
template <class Arm>
const SolveResult<typename Arm::Joints, typename Arm::Scalar>& solve_position(
    const Arm& arm, PositionWorkspace<Arm>& ws, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& target,
    const typename Arm::Joints& q0, const PositionOptions& options = {}) noexcept {
  using Scalar = typename Arm::Scalar;
  auto& result = ws.result;
  if (!ws.fits(arm)) {  // made for another arm: nothing can be written safely but the status
    result.status = SolveStatus::invalid_input;
    result.position_error = result.orientation_error = Scalar(INFINITY);
    result.iterations = result.restarts = 0;
    result.detail = "the workspace was made for an arm of another size";
    return result;
  }
  // Every field reset but q, whose storage is kept (and written below).
  result.status = SolveStatus::invalid_input;
  result.position_error = result.orientation_error = Scalar(INFINITY);
  result.iterations = result.restarts = 0;
  result.detail = "";
  const bool start_ok = q0.size() == arm.num_joints() && q0.allFinite();
  if (start_ok) {
    result.q = q0;
  } else {
    result.q.setZero(arm.num_joints());
  }
  project_to_limits(arm, result.q);
  const Scalar xi = options.xi < 0 ? Scalar(arm.num_sections()) : Scalar(options.xi);
  const char* invalid = !start_ok ? "q0 must be finite with the arm's joint count"
      : !target.allFinite()       ? "target must be finite"
                                  : option_error(options);
  if (invalid == nullptr && xi > Scalar(arm.num_sections())) invalid = "options.xi must be <= the section count";
  if (invalid != nullptr) {
    result.status = SolveStatus::invalid_input;
    result.detail = invalid;
    return result;
  }
  result.orientation_error = Scalar(0);  // not asked for
  const detail::PositionProblem<Arm> problem{arm, target, xi, options, ws};
  auto& q = ws.q;
  q = result.q;
  Scalar error(INFINITY);
  result.position_error = Scalar(INFINITY);
  detail::AttemptEnd end = detail::AttemptEnd::stalled;
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    if (attempt > 0) {
      q = result.q;  // the clamped start: joints beyond xi keep it
      detail::halton_start(arm, attempt, q, detail::joints_up_to(arm, double(xi)));
      ++result.restarts;
    }
    end = problem.run(q, error, result.iterations);
    if (error < result.position_error) {
      result.position_error = error;
      result.q = q;
    }
    if (end == detail::AttemptEnd::converged) break;
  }
  if (result.position_error <= Scalar(options.tolerance)) {
    result.status = SolveStatus::converged;
  } else {
    result.status = end == detail::AttemptEnd::stalled ? SolveStatus::unreachable : SolveStatus::iteration_limit;
  }
  if (!(result.position_error < Scalar(INFINITY))) result.position_error = Scalar(INFINITY);
  return result;
}

template <class Arm>
SolveResult<typename Arm::Joints, typename Arm::Scalar> solve_position(
    const Arm& arm, const Eigen::Matrix<typename Arm::Scalar, 3, 1>& target, const typename Arm::Joints& q0,
    const PositionOptions& options = {}) noexcept {
  PositionWorkspace<Arm> ws(arm);
  return solve_position(arm, ws, target, q0, options);
}

}  // namespace modalkin
