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

#include <chrono>
#include <cmath>

#include <Eigen/Core>

#include "modalkin/arm/feasible_set.hpp"
#include "modalkin/ik/detail/position_newton.hpp"
#include "modalkin/ik/detail/unreachable.hpp"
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
  result.seconds = 0;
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
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto deadline = std::isfinite(options.max_time)
      ? started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.max_time))
      : Clock::time_point::max();
  const detail::PositionProblem<Arm> problem{arm, target, xi, options, ws, deadline};
  auto& q = ws.q;
  q = result.q;
  Scalar error(INFINITY);
  result.position_error = Scalar(INFINITY);
  detail::AttemptEnd end = detail::AttemptEnd::stalled;
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    if (attempt > 0) {
      if (problem.out_of_time()) {
        end = detail::AttemptEnd::time_limit;
        break;
      }
      q = result.q;  // the clamped start: joints beyond xi keep it
      detail::halton_start(arm, attempt, q, detail::joints_up_to(arm, double(xi)));
      ++result.restarts;
    }
    end = problem.run(q, error, result.iterations);
    if (error < result.position_error) {
      result.position_error = error;
      result.q = q;
    }
    if (end == detail::AttemptEnd::converged || end == detail::AttemptEnd::time_limit) break;
  }
  const char* beyond = nullptr;
  if (result.position_error <= Scalar(options.tolerance)) {
    result.status = SolveStatus::converged;
  } else if ((beyond = detail::shown_unreachable(arm, target, static_cast<const Eigen::Matrix<Scalar, 3, 3>*>(nullptr),
                                                 PoseTask::pose)) != nullptr) {
    result.status = SolveStatus::unreachable;
    result.detail = beyond;
  } else if (end == detail::AttemptEnd::time_limit) {
    result.status = SolveStatus::time_limit;
    result.detail = "options.max_time was spent before the position met the tolerance";
  } else if (end == detail::AttemptEnd::iteration_limit) {
    result.status = SolveStatus::iteration_limit;
    result.detail = "the last attempt spent options.max_iterations while still descending";
  } else {
    result.status = SolveStatus::search_exhausted;
    result.detail =
        "every start ended above tolerance at a local minimum within the limits (more restarts, "
        "or another start, may find the target)";
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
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
